//! The controller's parameters: [`ControllerConfig`] (gains, design model, trajectory,
//! integration, compensation), its defaults and its check.

use super::DEFAULT_STEP;
use crate::airframe::Airframe;
use crate::control::compensation::Compensation;
use crate::control::envelope::Envelope;
use crate::control::law::Gains;
use crate::control::trajectory::Trajectory;
use crate::control::{Field, Invalid};
use serde::{Deserialize, Serialize};

/// Where δ' = ℓ(η' − η̂') gets the UAV's ground velocity η' from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum VelocitySource {
    /// The measured ground-velocity input (`velocity.*`).
    #[default]
    Input,
    /// Finite differences of successive sampled positions, low-pass filtered with
    /// [`VELOCITY_FILTER_TIME_CONSTANT`](super::VELOCITY_FILTER_TIME_CONSTANT) (for plants that
    /// give no velocity; the velocity input is then ignored, also at start).
    FiniteDifference,
}

/// Every parameter of the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerConfig {
    /// k1, k2, k3, ℓ.
    pub gains: Gains,
    /// Airframe of the design model (mass, drag polar, stall, thrust limit).
    pub airframe: Airframe,
    /// Flight envelope of the design model.
    pub envelope: Envelope,
    /// η_d: the paper's orbit of eq. (16) by default, or any other kind.
    pub trajectory: Trajectory,
    /// T_b of the initial-offset fade, s (0 = track η_d from the start).
    pub blend_time: f64,
    /// Internal RK4 step, s.
    pub step: f64,
    /// Source of η' for δ'.
    pub velocity_source: VelocitySource,
    /// Link latency and autopilot lags to compensate (docs/autopilot-compensation.md).
    pub compensation: Compensation,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            gains: Gains::default(),
            airframe: Airframe::ZAGI,
            envelope: Envelope::default(),
            trajectory: Trajectory::default(),
            blend_time: 60.0,
            step: DEFAULT_STEP,
            velocity_source: VelocitySource::Input,
            compensation: Compensation::default(),
        }
    }
}

impl ControllerConfig {
    /// Checks every field; the error names the first that is not usable.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.gains.validate()?;
        self.trajectory.validate()?;
        self.airframe
            .validate()
            .map_err(|e| e.map(Field::Airframe))?;
        self.envelope.validate()?;
        self.compensation.validate()?;
        if !(self.blend_time.is_finite() && self.blend_time >= 0.0) {
            return Err(Invalid::new(
                Field::BlendTime,
                format!(" must be >= 0, got {}", self.blend_time),
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= 1.0) {
            return Err(Invalid::new(
                Field::Step,
                format!(" must be in (0, 1], got {}", self.step),
            ));
        }
        Ok(())
    }
}
