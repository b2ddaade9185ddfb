//! The general-aviation autopilot (`autopilot.kind` = 1): proportional course hold with a bank
//! limit, climb-rate altitude hold, proportional airspeed hold.

use crate::airframe::{Polar, GRAVITY};
use serde::{Deserialize, Serialize};

use super::*;

/// Course hold of a general-aviation autopilot: bank in proportion to the wrapped course error,
/// φ_c = clamp(K · wrap(χ_c − χ), ±φ_max). No integral, no turn-rate feed-forward.
///
/// With χ' ≈ (g/V) φ (coordinated turn, small bank) the loop is first order,
/// χ' = (g K / V)(χ_c − χ): time constant **T = V/(g K)**. In a steady turn at rate ω it lags
/// its command by the constant angle e = atan(V ω/g)/K ≈ T ω (the bank the turn needs, over K).
/// The course is the GPS ground track, but what the bank turns is the *heading*
/// (ψ' = g tanφ/V_a, eq. 21): in a steady wind χ' = (g/V_g) cos(χ − ψ) tanφ, so the gain from
/// course error to course rate, and T = V_g/(g K cos(χ − ψ)), vary with the ground speed V_g
/// around an orbit; T = V_a/(g K) holds in calm air.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProportionalCourseHold {
    /// K, rad of bank per rad of course error (FMU `autopilot.generalAviation.bankPerCourseError`).
    pub bank_per_course_error: f64,
    /// Bank limit |φ_c|, rad (FMU `autopilot.generalAviation.maxBank`).
    pub max_bank: f64,
}

impl ProportionalCourseHold {
    /// The gain K = V/(g T) that gives course time constant `time_constant` (s) at `airspeed`.
    pub const fn with_time_constant(time_constant: f64, airspeed: f64, max_bank: f64) -> Self {
        Self {
            bank_per_course_error: airspeed / (GRAVITY * time_constant),
            max_bank,
        }
    }

    /// Course time constant T = V/(g K) at `airspeed`, s.
    pub fn time_constant(&self, airspeed: f64) -> f64 {
        airspeed / (GRAVITY * self.bank_per_course_error)
    }

    /// Bank command φ_c, rad. `command` may be any real; the error is wrapped to (−π, π].
    pub fn update(&self, command: f64, course: f64) -> f64 {
        (self.bank_per_course_error * wrap_angle(command - course))
            .clamp(-self.max_bank, self.max_bank)
    }
}

/// Altitude hold of a general-aviation autopilot through a climb-rate command:
/// ḣ_c = clamp(K_h (h_c − h), ±ḣ_max), flown as the flight-path angle γ_c = asin(ḣ_c/V_a).
///
/// Time constant 1/K_h for small errors; a large step is flown at the rate limit first (the
/// "vertical speed" of a light aircraft's altitude preselect). No integral.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClimbRateAltitudeHold {
    /// K_h, 1/s: m/s of climb per m of altitude error
    /// (FMU `autopilot.generalAviation.climbRatePerAltitudeError`).
    pub climb_rate_per_altitude_error: f64,
    /// ḣ_max, m/s (FMU `autopilot.generalAviation.maxClimbRate`), for climbs and descents.
    pub max_climb_rate: f64,
}

impl ClimbRateAltitudeHold {
    /// Climb-rate command ḣ_c, m/s, for an altitude `command` already clamped to the envelope.
    pub fn climb_rate(&self, command: f64, altitude: f64) -> f64 {
        (self.climb_rate_per_altitude_error * (command - altitude))
            .clamp(-self.max_climb_rate, self.max_climb_rate)
    }
}

/// Airspeed by throttle of a general-aviation autopilot: u_τ = D + m g sinγ + m k_V (V_c − V_a),
/// in [0, T_max]. With the drag and gravity terms cancelled, V_a' = k_V (V_c − V_a): first order
/// with time constant 1/k_V (plus the motor lag). No integral.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProportionalAirspeedHold {
    /// k_V, 1/s (FMU `autopilot.generalAviation.airspeedGain`).
    pub airspeed_gain: f64,
}

impl ProportionalAirspeedHold {
    /// Thrust command, N, for an airspeed `command` already clamped to the envelope.
    pub fn update(
        &self,
        airframe: &Polar,
        command: f64,
        airspeed: f64,
        load_factor: f64,
        sin_flight_path: f64,
    ) -> f64 {
        let feed_forward =
            airframe.drag(airspeed, load_factor) + airframe.mass * GRAVITY * sin_flight_path;
        (feed_forward + airframe.mass * self.airspeed_gain * (command - airspeed))
            .clamp(0.0, airframe.max_thrust)
    }
}

/// The general-aviation autopilot's outer loops. The inner loops (roll rate, flight path and
/// load factor), the command envelope, the 15° flight-path limit and the speed protection are
/// those of [`AutopilotConfig`], shared with the default autopilot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeneralAviation {
    pub course: ProportionalCourseHold,
    pub altitude: ClimbRateAltitudeHold,
    pub airspeed: ProportionalAirspeedHold,
}

/// Course time constant of the default general-aviation autopilot at [`DESIGN_AIRSPEED`], s.
pub const GENERAL_AVIATION_COURSE_TIME_CONSTANT: f64 = 5.0;

impl Default for GeneralAviation {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Largest gain of the general-aviation autopilot (K, K_h, k_V), 1, 1/s, 1/s.
pub const MAX_GAIN: f64 = 100.0;
/// Largest limit of its climb- and descent-rate command, m/s.
pub const MAX_CLIMB_RATE_LIMIT: f64 = 50.0;

impl GeneralAviation {
    /// T = V/(g K) = 5 s at 15 m/s (K = 0.306), bank limit 30°; altitude K_h = 0.2 1/s (5 s)
    /// limited to ±2 m/s; airspeed k_V = 0.5 1/s (2 s).
    pub const DEFAULT: Self = Self {
        course: ProportionalCourseHold::with_time_constant(
            GENERAL_AVIATION_COURSE_TIME_CONSTANT,
            DESIGN_AIRSPEED,
            30f64.to_radians(),
        ),
        altitude: ClimbRateAltitudeHold {
            climb_rate_per_altitude_error: 0.2,
            max_climb_rate: 2.0,
        },
        airspeed: ProportionalAirspeedHold { airspeed_gain: 0.5 },
    };

    /// Names the first parameter that is not meaningful.
    pub fn validate(&self) -> Result<(), crate::plant::Invalid> {
        use crate::plant::Field::*;
        let checks = [
            (
                BankPerCourseError,
                self.course.bank_per_course_error,
                MAX_GAIN,
                "",
            ),
            (MaxBank, self.course.max_bank, MAX_BANK_LIMIT, " rad"),
            (
                ClimbRatePerAltitudeError,
                self.altitude.climb_rate_per_altitude_error,
                MAX_GAIN,
                " 1/s",
            ),
            (
                MaxClimbRate,
                self.altitude.max_climb_rate,
                MAX_CLIMB_RATE_LIMIT,
                " m/s",
            ),
            (AirspeedGain, self.airspeed.airspeed_gain, MAX_GAIN, " 1/s"),
        ];
        for (field, value, max, unit) in checks {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(crate::plant::Invalid::new(
                    field,
                    format!(" must be in (0, {max:.4}]{unit}, got {value}"),
                ));
            }
        }
        Ok(())
    }
}
