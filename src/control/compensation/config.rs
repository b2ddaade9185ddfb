//! What the controller is told about the link and the autopilot: the compensation's
//! configuration, the link's hold and the estimator's fit, and their checks.

use super::cross::CrossCoupling;
use super::{COURSE_REFERENCE_AIRSPEED, MAX_SECOND_ORDER, MAX_TIME_CONSTANT};
use crate::control::{Field, Invalid};
use crate::link::MAX_LATENCY;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// When the plant flies the command the controller outputs at a communication point t_k, for
/// the compensation of the link's sample-and-hold (`link.hold`; docs/autopilot-compensation.md
/// §4, (C8)). The FMU cannot see the master's order, so it is told.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Hold {
    /// No compensation: the commands are the design model's outputs at t_k (the paper's law).
    #[default]
    Off,
    /// Held over the coming step [t_k, t_k + h]: parallel (Jacobi) masters such as libcosim and
    /// SSP runners, and a real link. The model runs h/2 further ahead, an added latency (C8).
    NextStep,
    /// Held over the step that ends at t_k, [t_k − h, t_k]: Gauss–Seidel masters that step the
    /// controller before the plant (`uav_track.master`). The commands are the model's outputs
    /// at the middle of that step, ŷ(t_k − h/2) (C9).
    SameStep,
}

impl Hold {
    /// The `link.hold` spellings, in [`Hold`] order.
    pub const NAMES: [&'static str; 3] = ["off", "nextStep", "sameStep"];

    /// The hold a `link.hold` value names.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "off" => Some(Self::Off),
            "nextStep" => Some(Self::NextStep),
            "sameStep" => Some(Self::SameStep),
            _ => None,
        }
    }
}

/// What the controller is told about the link and the autopilot (all 0/false = the law as in
/// the paper, bit for bit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Compensation {
    /// τ, s (`link.latency`).
    pub latency: f64,
    /// T_V, s (`autopilot.airspeedTimeConstant`).
    pub airspeed_time_constant: f64,
    /// T_χ, s (`autopilot.courseTimeConstant`).
    pub course_time_constant: f64,
    /// T_h, s (`autopilot.altitudeTimeConstant`).
    pub altitude_time_constant: f64,
    /// The course lag acts on the heading (`autopilot.headingRateForm`): the autopilot banks in
    /// proportion to the course error, φ_c = K (χ_c − χ), and turns at ψ′ = (g/V_a) tan φ, with
    /// K = V_ref/(g T_χ) (docs (C6)).
    pub heading_rate_form: bool,
    /// V_ref, the airspeed at which T_χ holds in heading-rate form, m/s
    /// (`autopilot.courseReferenceAirspeed`).
    pub course_reference_airspeed: f64,
    /// Estimate T_V, T_χ, T_h online (`autopilot.estimateLag`).
    pub estimate_lag: bool,
    /// With `estimate_lag` and no told G_p, estimate G_p of (C14) too
    /// (`autopilot.estimateAirspeedToAltitude`).
    pub estimate_coupling: bool,
    /// How the online estimate is fitted (not an FMU parameter: the earlier fits are kept for
    /// the comparison in `examples/lag_estimator_turbulence.rs`).
    pub lag_fit: LagFit,
    /// When the plant flies a command (`link.hold`).
    pub hold: Hold,
    /// T₂ of a second-order lead per channel (V, χ, h), s² (`autopilot.*SecondOrderLead`):
    /// y_c = ŷ + T ŷ′ + T₂ ŷ″, the exact inverse of 1/(1 + T s + T₂ s²), and for any channel
    /// the inverse at one frequency ω₀ when (T, T₂) are matched to its response there
    /// (docs/autopilot-compensation.md §2c, (C11)). 0 = first order, today's lead bit for bit.
    #[serde(default)]
    pub second_order: Vector3<f64>,
    /// k of the altitude command's outer loop h_c += k (ĥ(t − τ) − h), 1
    /// (`autopilot.altitudeFeedback`; docs (C12)); 0 = none, the paper's open-loop altitude
    /// command bit for bit.
    #[serde(default)]
    pub altitude_feedback: f64,
    /// k_I of the altitude command's integral outer loop h_c += k_I ∫ (ĥ(t − τ) − h) dt, 1/s
    /// (`autopilot.altitudeIntegralGain`; docs (C13)): removes what a slow, drifting altitude
    /// hold does by itself under constant commands, below the frequencies where a gain k of
    /// (C12) would ring. 0 = none, bit for bit.
    #[serde(default)]
    pub altitude_integral_gain: f64,
    /// C(s), the airspeed command's effect on the altitude, subtracted from the altitude command
    /// (`autopilot.airspeedToAltitude*`; docs (C14)); gain 0 = none, bit for bit.
    #[serde(default)]
    pub airspeed_to_altitude: CrossCoupling,
}

/// The regression [`super::LagEstimator`] fits per channel, with x = u − ȳ the lag behind the command,
/// r the measured channel rate and z the design model's own rate (docs §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LagFit {
    /// T̂ = Σxz/Σrz: r instrumented by z, which the gusts do not reach (docs (C7)).
    #[default]
    Instrumental,
    /// T̂ = Σxz/Σz²: x regressed on z directly.
    ModelRate,
    /// T̂ = Σxr/Σr² (issue 8's final fit): biased towards 0 by noise in r (turbulence).
    LeastSquares,
    /// T̂ = Σx²/Σxr, 1/â of r ≈ â x (issue 8's first fit): runs away on loops with integral
    /// action.
    InverseRate,
}

impl Default for Compensation {
    fn default() -> Self {
        Self {
            latency: 0.0,
            airspeed_time_constant: 0.0,
            course_time_constant: 0.0,
            altitude_time_constant: 0.0,
            heading_rate_form: false,
            course_reference_airspeed: COURSE_REFERENCE_AIRSPEED,
            estimate_lag: false,
            estimate_coupling: true,
            lag_fit: LagFit::default(),
            hold: Hold::Off,
            second_order: Vector3::zeros(),
            altitude_feedback: 0.0,
            altitude_integral_gain: 0.0,
            airspeed_to_altitude: CrossCoupling::default(),
        }
    }
}

impl Compensation {
    /// V_ref in heading-rate form, `None` in course form.
    pub fn heading_rate_airspeed(&self) -> Option<f64> {
        self.heading_rate_form
            .then_some(self.course_reference_airspeed)
    }

    /// Checks every field; the error names the first that is not usable.
    pub fn validate(&self) -> Result<(), Invalid> {
        use Field::*;
        let v = self.course_reference_airspeed;
        if !(v.is_finite() && v > 0.0 && v <= 1e3) {
            return Err(Invalid::new(
                CourseReferenceAirspeed,
                format!(" must be in (0, 1000] m/s, got {v}"),
            ));
        }
        if !(self.latency.is_finite() && (0.0..=MAX_LATENCY).contains(&self.latency)) {
            return Err(Invalid::new(
                Latency,
                format!(" must be in [0, {MAX_LATENCY}] s, got {}", self.latency),
            ));
        }
        for (field, value) in [
            (AirspeedTimeConstant, self.airspeed_time_constant),
            (CourseTimeConstant, self.course_time_constant),
            (AltitudeTimeConstant, self.altitude_time_constant),
        ] {
            if !(value.is_finite() && (0.0..=MAX_TIME_CONSTANT).contains(&value)) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in [0, {MAX_TIME_CONSTANT}] s, got {value}"),
                ));
            }
        }
        for (field, value) in [
            AirspeedSecondOrderLead,
            CourseSecondOrderLead,
            AltitudeSecondOrderLead,
        ]
        .into_iter()
        .zip(self.second_order.iter())
        {
            if !(value.is_finite() && value.abs() <= MAX_SECOND_ORDER) {
                return Err(Invalid::new(
                    field,
                    format!(
                        " must be in [-{MAX_SECOND_ORDER}, {MAX_SECOND_ORDER}] s2, got {value}"
                    ),
                ));
            }
        }
        if let Some(field) = self.airspeed_to_altitude.invalid_field() {
            let c = &self.airspeed_to_altitude;
            return Err(Invalid::new(
                field,
                format!(
                    " is out of range (gain {}, frequency {}, damping {})",
                    c.gain, c.frequency, c.damping
                ),
            ));
        }
        Ok(())
    }

    /// The told time constants (T_V, T_χ, T_h), s.
    pub fn time_constants(&self) -> Vector3<f64> {
        Vector3::new(
            self.airspeed_time_constant,
            self.course_time_constant,
            self.altitude_time_constant,
        )
    }

    /// True if any channel is led to second order (T₂ ≠ 0).
    pub fn has_second_order(&self) -> bool {
        self.second_order != Vector3::zeros()
    }

    /// True if the controller must keep histories (latency, a hold over the coming step, or
    /// estimation).
    pub fn needs_history(&self) -> bool {
        self.latency > 0.0 || self.estimate_lag || self.hold == Hold::NextStep
    }

    /// τ: how far the design model runs ahead and the observer looks back, s — the told
    /// `link.latency`, plus h/2 of the `communication_step` h with a hold over the coming step
    /// (`link.hold = nextStep`, docs (C8)).
    pub fn tau(&self, communication_step: f64) -> f64 {
        match self.hold {
            Hold::NextStep => self.latency + 0.5 * communication_step,
            Hold::Off | Hold::SameStep => self.latency,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::compensation::cross::{
        CROSS_DAMPING_RANGE, CROSS_FREQUENCY_RANGE, MAX_CROSS_GAIN,
    };

    /// The field a configuration is refused for, or `None` if accepted.
    fn refused(c: Compensation) -> Option<Field> {
        c.validate().err().map(|e| e.subject())
    }

    /// Every numeric field at each edge of its range is accepted and just beyond it, NaN or
    /// ±∞ refused naming that field.
    #[test]
    fn each_field_is_accepted_at_its_edges_and_refused_beyond_them() {
        use Field::*;
        type Set = fn(&mut Compensation, f64);
        let fields: [(Field, Set, f64, f64); 9] = [
            (Latency, |c, x| c.latency = x, 0.0, MAX_LATENCY),
            (
                AirspeedTimeConstant,
                |c, x| c.airspeed_time_constant = x,
                0.0,
                MAX_TIME_CONSTANT,
            ),
            (
                CourseTimeConstant,
                |c, x| c.course_time_constant = x,
                0.0,
                MAX_TIME_CONSTANT,
            ),
            (
                AltitudeTimeConstant,
                |c, x| c.altitude_time_constant = x,
                0.0,
                MAX_TIME_CONSTANT,
            ),
            (
                AirspeedSecondOrderLead,
                |c, x| c.second_order[0] = x,
                -MAX_SECOND_ORDER,
                MAX_SECOND_ORDER,
            ),
            (
                CourseSecondOrderLead,
                |c, x| c.second_order[1] = x,
                -MAX_SECOND_ORDER,
                MAX_SECOND_ORDER,
            ),
            (
                AltitudeSecondOrderLead,
                |c, x| c.second_order[2] = x,
                -MAX_SECOND_ORDER,
                MAX_SECOND_ORDER,
            ),
            (
                AirspeedToAltitudeFrequency,
                |c, x| c.airspeed_to_altitude.frequency = x,
                CROSS_FREQUENCY_RANGE.0,
                CROSS_FREQUENCY_RANGE.1,
            ),
            (
                AirspeedToAltitudeGain,
                |c, x| c.airspeed_to_altitude.gain = x,
                -MAX_CROSS_GAIN,
                MAX_CROSS_GAIN,
            ),
        ];
        let with = |set: Set, x: f64| {
            let mut c = Compensation::default();
            set(&mut c, x);
            c
        };
        for (field, set, lo, hi) in fields {
            for x in [lo, hi, 0.5 * (lo + hi)] {
                assert_eq!(refused(with(set, x)), None, "{field:?} = {x}");
            }
            let beyond = 1e-9 * (hi - lo);
            for x in [
                lo - beyond,
                hi + beyond,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ] {
                assert_eq!(refused(with(set, x)), Some(field), "{field:?} = {x}");
            }
        }
        let damping = |x: f64| {
            let mut c = Compensation::default();
            c.airspeed_to_altitude.damping = x;
            refused(c)
        };
        assert_eq!(damping(CROSS_DAMPING_RANGE.0), None);
        assert_eq!(damping(f64::NAN), Some(AirspeedToAltitudeDamping));
    }

    /// The derived quantities: V_ref only in heading-rate form; T₂ in use if any channel has
    /// one; histories kept for a latency, an estimate or a hold over the coming step; τ adds h/2
    /// only for that hold; the told time constants in channel order.
    #[test]
    fn what_the_configuration_implies() {
        let told = Compensation {
            airspeed_time_constant: 2.0,
            course_time_constant: 5.0,
            altitude_time_constant: 3.0,
            course_reference_airspeed: 22.0,
            ..Compensation::default()
        };
        assert_eq!(told.time_constants(), Vector3::new(2.0, 5.0, 3.0));
        assert_eq!(told.heading_rate_airspeed(), None);
        let heading_rate = Compensation {
            heading_rate_form: true,
            ..told
        };
        assert_eq!(heading_rate.heading_rate_airspeed(), Some(22.0));
        assert!(!told.has_second_order() && !told.needs_history());
        for i in 0..3 {
            let mut c = told;
            c.second_order[i] = -0.5;
            assert!(c.has_second_order(), "channel {i}");
        }
        for c in [
            Compensation {
                latency: 1e-3,
                ..told
            },
            Compensation {
                estimate_lag: true,
                ..told
            },
        ] {
            assert!(c.needs_history());
        }
        for (hold, tau) in [
            (Hold::Off, 0.7),
            (Hold::SameStep, 0.7),
            (Hold::NextStep, 0.8),
        ] {
            let c = Compensation {
                latency: 0.7,
                hold,
                ..told
            };
            assert!((c.tau(0.2) - tau).abs() < 1e-15, "{hold:?}");
        }
    }
}
