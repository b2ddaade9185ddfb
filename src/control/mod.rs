//! The controller of Sun, Beard & Pack: the backstepping trajectory-tracking law of Lemma 1 on a
//! generalized design model, augmented for an unmodifiable autopilot in the loop (Theorem 1),
//! for the fixed-wing UAV of Section III, kept inside a flight envelope (pure Rust, no FFI,
//! no allocation per step).
//!
//! - [`dual`]: forward-mode dual numbers (exact α̂₃');
//! - [`design_model`]: the Lemma 1 model as a trait, and the UAV of eqs. (17)–(23);
//! - [`reference`](mod@reference): reference trajectories (the inclined orbit of eq. (16), the initial-offset fade);
//! - [`trajectory`]: the trajectory kinds (orbit, line, racetrack, figure-eight, waypoint file,
//!   input port) and the feasibility check before flight;
//! - [`law`]: eqs. (4)–(7) with δ and ν of Theorem 1, and one RK4 step of the augmented model;
//! - [`envelope`]: flight-envelope parameters and the saturation report;
//! - [`compensation`]: link latency and autopilot lag compensated inside the controller
//!   (`docs/autopilot-compensation.md`);
//! - [`controller`]: [`TrackingController`], what the FMU adapter drives.

pub mod compensation;
pub mod controller;
pub mod design_model;
pub mod dual;
pub mod envelope;
pub mod law;
pub mod reference;
pub mod trajectory;

#[cfg(test)]
mod tests;

/// The first of `values` (FMU name, value) that is not a finite number > 0, as a message.
pub(crate) fn require_positive(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        Some((name, value)) => Err(format!("{name} must be > 0, got {value}")),
        None => Ok(()),
    }
}

/// The first of `values` (FMU name, value) that is not finite, as a message.
pub(crate) fn require_finite(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, value)) => Err(format!("{name} must be finite, got {value}")),
        None => Ok(()),
    }
}

pub use compensation::Compensation;
pub use controller::{
    ControllerConfig, ControllerOutputs, Measurement, TrackingController, VelocitySource,
    FALLBACK_AIRSPEED, VELOCITY_FILTER_TIME_CONSTANT,
};
pub use design_model::{DesignModel, FixedWingUav};
pub use envelope::{Envelope, Saturation};
pub use law::{DelayedModel, Gains, Held, LawOutput, ModelState};
pub use reference::{Blend, InclinedOrbit, RefPoint, Reference};
pub use trajectory::{Trajectory, KINDS as TRAJECTORY_KINDS};
