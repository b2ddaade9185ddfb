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

/// A field of [`ControllerConfig`] (flattened: the gains, the trajectory's, the envelope's,
/// the compensation's, the airframe's), as the controller's checks report it
/// ([`Invalid`](crate::invalid::Invalid)); the FMU adapter names each by its variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// [`Gains`]: k1, k2, k3, ℓ.
    K1,
    K2,
    K3,
    Ell,
    /// The trajectory as a whole (which kind, a restored sample or spline).
    TrajectoryKind,
    /// The trajectory kinds' parameters ([`trajectory`]).
    Radius,
    GroundSpeed,
    Altitude,
    AltitudeAmplitude,
    CenterNorth,
    CenterEast,
    Course,
    ClimbRate,
    Length,
    Width,
    Period,
    /// The waypoint file ([`trajectory::Waypoints`]) and whether it is flown in a loop.
    File,
    Loop,
    /// [`ControllerConfig::blend_time`].
    BlendTime,
    /// [`ControllerConfig::step`].
    Step,
    /// [`Envelope`]'s fields.
    MinAirspeed,
    MaxAirspeed,
    MaxRoll,
    MaxFlightPathAngle,
    MinLoadFactor,
    MaxLoadFactor,
    MaxRollRate,
    AirspeedRecoveryRate,
    FlightPathRecoveryRate,
    RollRecoveryRate,
    /// [`Compensation`]'s fields.
    CourseReferenceAirspeed,
    Latency,
    AirspeedTimeConstant,
    CourseTimeConstant,
    AltitudeTimeConstant,
    AirspeedSecondOrderLead,
    CourseSecondOrderLead,
    AltitudeSecondOrderLead,
    /// [`compensation::CrossCoupling`]'s fields (C14).
    AirspeedToAltitudeGain,
    AirspeedToAltitudeFrequency,
    AirspeedToAltitudeDamping,
    /// [`ControllerConfig::airframe`]'s fields.
    Airframe(crate::airframe::AirframeField),
}

/// What the controller's checks return.
pub type Invalid = crate::invalid::Invalid<Field>;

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
