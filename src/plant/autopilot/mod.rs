//! Successive-loop-closure autopilot (Beard & McLain, *Small Unmanned Aircraft*, ch. 6), standing
//! in for the paper's Kestrel autopilot: it holds airspeed, ground-track course and altitude
//! commands by producing the airframe inputs (thrust, load factor, roll rate) of eqs. (20)–(23).
//!
//! Loops, outer to inner (each a small type: its gains and limits are plain data, its integrator
//! lives in [`Autopilot`]):
//!
//! | loop | law | output, limit |
//! |---|---|---|
//! | [`AirspeedHold`] | PI on V_a error + feed-forward of D + m g sinγ | thrust ∈ [0, T_max] |
//! | [`AltitudeHold`] | PI on h error | γ_c, \|γ_c\| ≤ 15°, within the speed-protection band |
//! | [`FlightPathHold`] | n_c = (cosγ + (V/g) k_γ (γ_c − γ))/cosφ + roll lead | n_c ∈ [0, min(n_max, n_stall(V))] |
//! | [`CourseHold`] | PI on wrapped χ error | φ_c, \|φ_c\| ≤ 45° |
//! | [`RollHold`] | P on φ error | p_c, \|p_c\| ≤ 2 rad/s |
//!
//! Every integrator has clamping anti-windup: it stops integrating while its loop's output is
//! saturated in the direction the error pushes. The course loop is PI on purpose: the plant's
//! χ' ≈ (g/V) φ is an integrator, so PI makes the loop type 2 and a course ramp (an orbit) is
//! followed with zero steady lag.
//!
//! A second autopilot, [`AutopilotKind::GeneralAviation`] ([`GeneralAviation`]), flies the way a
//! light aircraft's autopilot does: bank in proportion to the course error with a bank limit,
//! no integral and no feed-forward, so in a steady turn it lags its command by T·ω; altitude
//! through a proportional, rate-limited climb command; airspeed by throttle. It is selected by
//! [`AutopilotConfig::kind`] (FMU `autopilot.kind` = 1); the default stays the loops above.
//!
//! The default gains follow the book's recipe (ch. 6, lateral and longitudinal autopilots): pick a natural frequency ω and a
//! damping ζ for each loop's dominant second-order model and solve for k_p, k_i; the inner loops
//! are kept 3–5× faster than the loops they serve.

use crate::airframe::{Airframe, Polar};
use crate::angle::SinCos;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::dynamics::ActuatorCommands;
use super::wrap_angle;

/// Nominal airspeed the default gains are designed at, m/s (the paper's 15 m/s orbit).
pub const DESIGN_AIRSPEED: f64 = crate::airframe::NOMINAL_AIRSPEED;
/// Largest bank limit either autopilot accepts, rad (60°: a 2 g level turn).
pub const MAX_BANK_LIMIT: f64 = 60f64.to_radians();

/// Smallest cos φ the flight-path loop divides by (|φ| ≤ 60°): the course loop limits bank to
/// 45°, this only guards the division.
const MIN_COS_ROLL: f64 = 0.5;

/// One PI step with clamping anti-windup.
///
/// `u = clamp(ff + k_p e + k_i I, lower, upper)`; `I` integrates `e` over `h` unless the output
/// is saturated and `e` would drive it further into saturation.
pub(crate) fn pi_step(
    kp: f64,
    ki: f64,
    (lower, upper): (f64, f64),
    feed_forward: f64,
    error: f64,
    integrator: &mut f64,
    h: f64,
) -> f64 {
    let candidate = *integrator + error * h;
    let unsaturated = feed_forward + kp * error + ki * candidate;
    let winding_up = (unsaturated > upper && error > 0.0) || (unsaturated < lower && error < 0.0);
    if !winding_up {
        *integrator = candidate;
    }
    (feed_forward + kp * error + ki * *integrator).clamp(lower, upper)
}

mod general_aviation;
mod successive_loop;

pub use general_aviation::*;
pub use successive_loop::*;

/// Which autopilot flies the aircraft (FMU `autopilot.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AutopilotKind {
    /// 0: the successive-loop-closure autopilot of the table above (PI loops, type-2 course
    /// hold that follows a course ramp without steady lag). The default.
    SuccessiveLoopClosure,
    /// 1: the general-aviation autopilot ([`GeneralAviation`]).
    GeneralAviation,
}

impl AutopilotKind {
    /// The kind of FMU value `value` (0 or 1); `Err` is about the field `AutopilotKind`.
    pub fn from_value(value: f64) -> Result<Self, crate::plant::Invalid> {
        if value == 0.0 {
            Ok(Self::SuccessiveLoopClosure)
        } else if value == 1.0 {
            Ok(Self::GeneralAviation)
        } else {
            Err(crate::plant::Invalid::new(
                crate::plant::Field::AutopilotKind,
                format!(
                    " must be 0 (successive loop closure) or 1 (general aviation), got {value}"
                ),
            ))
        }
    }
}

/// All autopilot parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AutopilotConfig {
    /// Which autopilot flies: the loops below, or [`Self::general_aviation`]'s outer loops.
    pub kind: AutopilotKind,
    /// Outer loops of [`AutopilotKind::GeneralAviation`] (unused by the default kind).
    pub general_aviation: GeneralAviation,
    pub airspeed: AirspeedHold,
    pub altitude: AltitudeHold,
    pub flight_path: FlightPathHold,
    pub course: CourseHold,
    pub roll: RollHold,
    /// Time constant τ_w of the wind estimator's low-pass filter, s.
    pub wind_estimate_time_constant: f64,
}

impl Default for AutopilotConfig {
    /// Bandwidths: roll 5 rad/s > course 0.6 rad/s; load factor (τ_n = 0.3 s) > flight path
    /// (k_γ = 0.8 ≈ 1/(4 τ_n), critically damped) > altitude 0.5 rad/s; thrust (τ_T = 0.2 s) >
    /// airspeed 1 rad/s. The damping ratios (1.0–1.2) are above the book's 0.7 because the PI
    /// zero of a type-2 loop adds overshoot; they cost little on the slow orbit commands.
    fn default() -> Self {
        let mass = Airframe::ZAGI.mass;
        Self {
            kind: AutopilotKind::SuccessiveLoopClosure,
            general_aviation: GeneralAviation::default(),
            airspeed: AirspeedHold::tuned(mass, 1.0, 1.2),
            altitude: AltitudeHold::tuned(DESIGN_AIRSPEED, 0.5, 1.0),
            flight_path: FlightPathHold {
                k_gamma: 0.8,
                max_load_factor: 2.5,
                roll_lead_time: 0.3,
            },
            course: CourseHold::tuned(DESIGN_AIRSPEED, 0.6, 1.2),
            roll: RollHold {
                kp: 5.0,
                max_roll_rate: 2.0,
            },
            wind_estimate_time_constant: 2.0,
        }
    }
}

impl AutopilotConfig {
    /// The first field that is not meaningful.
    pub fn validate(&self) -> Result<(), crate::plant::Invalid> {
        use crate::plant::{Field::*, Invalid};
        self.general_aviation.validate()?;
        let non_negative = [
            (AirspeedKp, self.airspeed.kp),
            (AirspeedKi, self.airspeed.ki),
            (AltitudeKp, self.altitude.kp),
            (AltitudeKi, self.altitude.ki),
            (CourseKp, self.course.kp),
            (CourseKi, self.course.ki),
            (RollLeadTime, self.flight_path.roll_lead_time),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && (0.0..=1e3).contains(&value)) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in [0, 1000], got {value}"),
                ));
            }
        }
        let positive = [
            (FlightPathGain, self.flight_path.k_gamma, 1e3),
            (RollKp, self.roll.kp, 1e3),
            (RollMaxRollRate, self.roll.max_roll_rate, 100.0),
            (
                FlightPathMaxLoadFactor,
                self.flight_path.max_load_factor,
                20.0,
            ),
            (
                WindEstimateTimeConstant,
                self.wind_estimate_time_constant,
                1e4,
            ),
        ];
        for (field, value, max) in positive {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in (0, {max}], got {value}"),
                ));
            }
        }
        let angles = [
            (
                AltitudeMaxFlightPathAngle,
                self.altitude.max_flight_path_angle,
                std::f64::consts::FRAC_PI_4,
            ),
            (CourseMaxRoll, self.course.max_roll, MAX_BANK_LIMIT),
        ];
        for (field, value, max) in angles {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in (0, {max:.4}] rad, got {value}"),
                ));
            }
        }
        let ranges = [
            (
                AirspeedCommandLimits,
                self.airspeed.min_airspeed_command,
                self.airspeed.max_airspeed_command,
                (1.0, 100.0),
            ),
            (
                AltitudeCommandLimits,
                self.altitude.min_altitude_command,
                self.altitude.max_altitude_command,
                (-1e6, 1e6),
            ),
        ];
        for (field, lo, hi, (min, max)) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo < hi && hi <= max) {
                return Err(Invalid::new(
                    field,
                    format!(" must satisfy {min} <= min < max <= {max}, got [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }
}

/// What the autopilot measures (ideal sensors).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurements {
    /// V_a, m/s.
    pub airspeed: f64,
    /// Ground-track course χ = atan2(v_e, v_n), rad.
    pub course: f64,
    /// Altitude −p_d, m.
    pub altitude: f64,
    /// γ_a, rad.
    pub flight_path_angle: f64,
    /// φ, rad.
    pub roll: f64,
    /// Load factor u_n (accelerometer), 1.
    pub load_factor: f64,
    /// sin and cos of γ_a (computed once with the plant's state).
    pub flight_path_trig: SinCos,
    /// sin and cos of φ.
    pub roll_trig: SinCos,
}

/// The autopilot: its parameters, the three integrators and the wind estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Autopilot {
    pub config: AutopilotConfig,
    airspeed_integrator: f64,
    altitude_integrator: f64,
    course_integrator: f64,
    wind_estimate: Vector3<f64>,
}

impl Autopilot {
    /// Every integrator and the wind estimate finite (see [`super::UavPlant::check_consistency`]).
    pub fn check_consistency(&self) -> Result<(), String> {
        let states = [
            self.airspeed_integrator,
            self.altitude_integrator,
            self.course_integrator,
        ];
        if states
            .iter()
            .chain(self.wind_estimate.iter())
            .all(|x| x.is_finite())
        {
            Ok(())
        } else {
            Err("autopilot integrators or wind estimate are not finite".into())
        }
    }

    /// Integrators at trim: with the thrust feed-forward, level wings-level flight needs zero
    /// integrator state in every loop. The wind estimate starts at `initial_wind`.
    pub fn new(config: &AutopilotConfig, initial_wind: Vector3<f64>) -> Self {
        Self {
            config: *config,
            airspeed_integrator: 0.0,
            altitude_integrator: 0.0,
            course_integrator: 0.0,
            wind_estimate: initial_wind,
        }
    }

    /// Wind estimate (NED, m/s): what the autopilot would report as w_c.
    pub fn wind_estimate(&self) -> Vector3<f64> {
        self.wind_estimate
    }

    /// One control update over a step of `h` seconds; returns the airframe inputs to hold.
    pub fn update(
        &mut self,
        airframe: &Polar,
        commands: &super::Commands,
        m: &Measurements,
        h: f64,
    ) -> ActuatorCommands {
        if self.config.kind == AutopilotKind::GeneralAviation {
            return self.update_general_aviation(airframe, commands, m);
        }
        let c = &self.config;
        let thrust = c.airspeed.update(
            airframe,
            commands.airspeed,
            m.airspeed,
            m.load_factor,
            m.flight_path_trig.sin,
            &mut self.airspeed_integrator,
            h,
        );
        let speed = c.altitude.speed_protection(
            airframe,
            commands.airspeed.clamp(
                c.airspeed.min_airspeed_command,
                c.airspeed.max_airspeed_command,
            ),
            m.airspeed,
            m.load_factor,
        );
        let gamma_c = c.altitude.update(
            commands.altitude,
            m.altitude,
            &speed,
            &mut self.altitude_integrator,
            h,
        );
        let roll_c = c
            .course
            .update(commands.course, m.course, &mut self.course_integrator, h);
        self.inner_loops(airframe, m, thrust, gamma_c, roll_c)
    }

    /// [`Self::update`] of [`AutopilotKind::GeneralAviation`]: its three outer loops, then the
    /// shared inner loops. Stateless (no integrators).
    fn update_general_aviation(
        &self,
        airframe: &Polar,
        commands: &super::Commands,
        m: &Measurements,
    ) -> ActuatorCommands {
        let c = &self.config;
        let ga = &c.general_aviation;
        let airspeed_command = commands.airspeed.clamp(
            c.airspeed.min_airspeed_command,
            c.airspeed.max_airspeed_command,
        );
        let thrust = ga.airspeed.update(
            airframe,
            airspeed_command,
            m.airspeed,
            m.load_factor,
            m.flight_path_trig.sin,
        );
        let altitude_command = commands.altitude.clamp(
            c.altitude.min_altitude_command,
            c.altitude.max_altitude_command,
        );
        let climb_rate = ga.altitude.climb_rate(altitude_command, m.altitude);
        let speed =
            c.altitude
                .speed_protection(airframe, airspeed_command, m.airspeed, m.load_factor);
        let limit = c.altitude.max_flight_path_angle;
        let lower = speed.lower.clamp(-limit, limit);
        let upper = speed.upper.clamp(lower, limit);
        let gamma_c = (climb_rate / m.airspeed.max(1.0))
            .clamp(-1.0, 1.0)
            .asin()
            .clamp(lower, upper);
        let roll_c = ga.course.update(commands.course, m.course);
        self.inner_loops(airframe, m, thrust, gamma_c, roll_c)
    }

    /// The inner loops both autopilots share: the roll loop on the outer loops' bank `roll_c`,
    /// then the flight-path loop's load factor for `gamma_c` at that roll rate; `thrust` as the
    /// airspeed loop chose it.
    fn inner_loops(
        &self,
        airframe: &Polar,
        m: &Measurements,
        thrust: f64,
        gamma_c: f64,
        roll_c: f64,
    ) -> ActuatorCommands {
        let c = &self.config;
        let roll_rate = c.roll.update(roll_c, m.roll);
        let load_factor = c.flight_path.update(
            airframe,
            gamma_c,
            m.airspeed,
            m.flight_path_angle,
            m.flight_path_trig,
            m.roll_trig,
            roll_rate,
        );
        ActuatorCommands {
            thrust,
            load_factor,
            roll_rate,
        }
    }

    /// First-order low-pass of the wind at the aircraft, exact for a wind held over `h`:
    /// ŵ ← ŵ + (1 − e^(−h/τ_w)) (w − ŵ). A constant wind equal to ŵ leaves ŵ bit-for-bit unchanged.
    pub fn update_wind_estimate(&mut self, wind: &Vector3<f64>, h: f64) {
        self.update_wind_estimate_with_gain(wind, self.wind_estimate_gain(h));
    }

    /// The gain 1 − e^(−h/τ_w) of [`Self::update_wind_estimate`] for a step of `h` s.
    pub fn wind_estimate_gain(&self, h: f64) -> f64 {
        1.0 - (-h / self.config.wind_estimate_time_constant).exp()
    }

    /// [`Self::update_wind_estimate`] with its gain for the step computed before.
    pub fn update_wind_estimate_with_gain(&mut self, wind: &Vector3<f64>, alpha: f64) {
        self.wind_estimate += (wind - self.wind_estimate) * alpha;
    }
}

#[cfg(test)]
mod tests;
