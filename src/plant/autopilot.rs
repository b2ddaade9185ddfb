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

use crate::airframe::{Airframe, GRAVITY};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::dynamics::ActuatorCommands;
use super::wrap_angle;

/// Nominal airspeed the default gains are designed at, m/s (the paper's 15 m/s orbit).
pub const DESIGN_AIRSPEED: f64 = 15.0;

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

/// Airspeed hold with thrust (Beard & McLain ch. 6, "airspeed hold using throttle").
///
/// Model: V_a' = (u_τ − D)/m − g sinγ (eq. 20). The feed-forward D(V_a, u_n) + m g sinγ cancels
/// the drag and gravity terms, leaving V_a' = (k_p e + k_i ∫e)/m: ω² = k_i/m, 2ζω = k_p/m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirspeedHold {
    /// Proportional gain, N/(m/s).
    pub kp: f64,
    /// Integral gain, N/m.
    pub ki: f64,
    /// Airspeed commands below this are raised to it, m/s (stall margin).
    pub min_airspeed_command: f64,
    /// Airspeed commands above this are lowered to it, m/s.
    pub max_airspeed_command: f64,
}

impl AirspeedHold {
    /// Gains for natural frequency `omega` (rad/s) and damping `zeta` on an airframe of `mass`.
    pub fn tuned(mass: f64, omega: f64, zeta: f64) -> Self {
        Self {
            kp: 2.0 * zeta * omega * mass,
            ki: omega * omega * mass,
            min_airspeed_command: 10.0,
            max_airspeed_command: 25.0,
        }
    }

    /// Thrust command, N, in [0, airframe.max_thrust].
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &self,
        airframe: &Airframe,
        command: f64,
        airspeed: f64,
        load_factor: f64,
        flight_path_angle: f64,
        integrator: &mut f64,
        h: f64,
    ) -> f64 {
        let command = command.clamp(self.min_airspeed_command, self.max_airspeed_command);
        let feed_forward = airframe.drag(airspeed, load_factor)
            + airframe.mass * GRAVITY * flight_path_angle.sin();
        pi_step(
            self.kp,
            self.ki,
            (0.0, airframe.max_thrust),
            feed_forward,
            command - airspeed,
            integrator,
            h,
        )
    }
}

/// Altitude hold with flight-path angle (Beard & McLain ch. 6, "altitude hold using pitch", with
/// γ in place of pitch).
///
/// Model: h' = V_a sinγ ≈ V γ: ω² = k_i V, 2ζω = k_p V.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AltitudeHold {
    /// Proportional gain, rad/m.
    pub kp: f64,
    /// Integral gain, rad/(m s).
    pub ki: f64,
    /// Limit on the flight-path-angle command |γ_c|, rad.
    pub max_flight_path_angle: f64,
    /// Altitude commands below this are raised to it, m (a sanity envelope, not terrain).
    pub min_altitude_command: f64,
    /// Altitude commands above this are lowered to it, m.
    pub max_altitude_command: f64,
    /// Gain k_s of the speed protection, 1/s (0 disables it; see [`SpeedProtection`]).
    pub speed_protection_gain: f64,
    /// Airspeed band ΔV beyond the command that the speed protection tolerates, m/s.
    pub speed_protection_margin: f64,
}

impl AltitudeHold {
    /// Gains for natural frequency `omega` (rad/s) and damping `zeta` at airspeed `airspeed`.
    pub fn tuned(airspeed: f64, omega: f64, zeta: f64) -> Self {
        Self {
            kp: 2.0 * zeta * omega / airspeed,
            ki: omega * omega / airspeed,
            max_flight_path_angle: 15f64.to_radians(),
            min_altitude_command: -1_000.0,
            max_altitude_command: 10_000.0,
            speed_protection_gain: SPEED_PROTECTION_GAIN,
            speed_protection_margin: SPEED_PROTECTION_MARGIN,
        }
    }

    /// Flight-path-angle command γ_c, rad, within ±[`Self::max_flight_path_angle`] and the
    /// `speed` band (see [`SpeedProtection`]); the integrator does not wind up against either.
    pub fn update(
        &self,
        command: f64,
        altitude: f64,
        speed: &SpeedProtection,
        integrator: &mut f64,
        h: f64,
    ) -> f64 {
        let command = command.clamp(self.min_altitude_command, self.max_altitude_command);
        let limit = self.max_flight_path_angle;
        let lower = speed.lower.clamp(-limit, limit);
        let upper = speed.upper.clamp(lower, limit);
        pi_step(
            self.kp,
            self.ki,
            (lower, upper),
            0.0,
            command - altitude,
            integrator,
            h,
        )
    }

    /// The flight-path band in which the thrust limits can still hold the airspeed.
    ///
    /// At idle thrust V_a' = −D/m − g sinγ: a path steeper than the idle glide path speeds the
    /// aircraft up whatever the airspeed loop does (an updraft it must descend through, a dive
    /// the altitude loop asks for). Without a limit the altitude loop wins and the airspeed runs
    /// away from its command (measured in light turbulence: 17–21 m/s against a 10–13 m/s
    /// command, the aircraft 40 m ahead of where it was told to be). This is the standard fix
    /// of real autopilots — the descend/climb zones of Beard & McLain ch. 6 and the speed
    /// priority of total-energy control under a saturated throttle: the flight path may not be
    /// steeper than the one along which idle thrust brings the airspeed back to within
    /// ΔV of the command at rate k_s, V_a' = k_s (V_c + ΔV − V_a), i.e.
    ///
    /// ```text
    /// sin γ_lo = (0 − D)/(m g) − k_s (V_c + ΔV − V_a)/g
    /// sin γ_hi = (T_max − D)/(m g) − k_s (V_c − ΔV − V_a)/g
    /// ```
    ///
    /// (γ_hi is the same protection against underspeed at full thrust). Inside the band the
    /// altitude loop is unchanged; at its edge altitude yields (the aircraft rides the updraft
    /// and gives the height back when it can), which costs far less position error than an
    /// airspeed excess does, because along-track error integrates the airspeed error. With
    /// ΔV > 0 the band always contains the flight path of steady flight at the command.
    pub fn speed_protection(
        &self,
        airframe: &Airframe,
        airspeed_command: f64,
        airspeed: f64,
        load_factor: f64,
    ) -> SpeedProtection {
        let k = self.speed_protection_gain;
        if k <= 0.0 {
            return SpeedProtection::NONE;
        }
        let mg = airframe.mass * GRAVITY;
        let drag = airframe.drag(airspeed, load_factor);
        let dv = self.speed_protection_margin;
        let sin_lo = -drag / mg - k * (airspeed_command + dv - airspeed) / GRAVITY;
        let sin_hi =
            (airframe.max_thrust - drag) / mg - k * (airspeed_command - dv - airspeed) / GRAVITY;
        SpeedProtection {
            lower: sin_lo.clamp(-1.0, 1.0).asin(),
            upper: sin_hi.clamp(-1.0, 1.0).asin(),
        }
    }
}

/// Default gain k_s of the altitude hold's speed protection, 1/s: slower than the flight-path
/// loop (k_γ = 0.8 1/s) that realises it, so the protection does not excite the γ loop.
pub const SPEED_PROTECTION_GAIN: f64 = 0.3;
/// Default airspeed band of the speed protection, m/s.
pub const SPEED_PROTECTION_MARGIN: f64 = 1.5;

/// Flight-path limits from the airspeed ([`AltitudeHold::speed_protection`]), rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProtection {
    /// Lowest γ_c along which idle thrust still controls the airspeed, rad.
    pub lower: f64,
    /// Highest γ_c along which full thrust still controls the airspeed, rad.
    pub upper: f64,
}

impl SpeedProtection {
    /// No limit.
    pub const NONE: Self = Self {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
    };
}

/// Flight-path-angle loop: the load factor that makes eq. (22) read γ' = k_γ (γ_c − γ).
///
/// Solving (g/V)(n cosφ − cosγ) = k_γ (γ_c − γ) for n gives the law in the table above. With the
/// airframe's short-period lag τ_n the loop is s² + s/τ_n + k_γ/τ_n; k_γ = 1/(4 τ_n) makes it
/// critically damped, so a saturated γ_c is approached without overshooting the 15° limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightPathHold {
    /// Gain k_γ, 1/s.
    pub k_gamma: f64,
    /// Structural load-factor limit n_max, 1 (the stall limit is applied on top of it).
    pub max_load_factor: f64,
    /// Lead time of the roll feed-forward, s (0 disables it). The 1/cosφ factor changes as fast
    /// as the aircraft rolls, while the load factor lags by τ_n: without a lead, rolling out of
    /// a 45° bank leaves surplus lift for a moment and γ overshoots by several degrees. The lead
    /// adds τ·d(n_c)/dt along the commanded roll rate, ∂n_c/∂φ · p_c, which cancels the lag for
    /// that part of the command. Zero in wings-level flight and in steady turns.
    pub roll_lead_time: f64,
}

impl FlightPathHold {
    /// Load-factor command n_c, 1, in [0, min(n_max, C_L,max q S/(m g))], given the roll-rate
    /// command `roll_rate` (rad/s) of the roll loop for the lead term.
    pub fn update(
        &self,
        airframe: &Airframe,
        command: f64,
        airspeed: f64,
        flight_path_angle: f64,
        roll: f64,
        roll_rate: f64,
    ) -> f64 {
        let cos_roll = roll.cos().max(MIN_COS_ROLL);
        let level = (flight_path_angle.cos()
            + airspeed / GRAVITY * self.k_gamma * (command - flight_path_angle))
            / cos_roll;
        // ∂/∂φ (N / cosφ) = (N / cosφ) tanφ.
        let lead = self.roll_lead_time * level * roll.sin() / cos_roll * roll_rate;
        let n = level + lead;
        let upper = self.max_load_factor.min(airframe.max_load_factor(airspeed));
        n.clamp(0.0, upper.max(0.0))
    }
}

/// Course hold with roll (Beard & McLain ch. 6, "course hold"), on the ground-track course χ that a GPS-based
/// autopilot like the Kestrel measures.
///
/// Model: χ' ≈ (g/V) φ: ω² = k_i g/V, 2ζω = k_p g/V. Type 2: a ramp in χ_c leaves no steady error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CourseHold {
    /// Proportional gain, rad of bank per rad of course error.
    pub kp: f64,
    /// Integral gain, 1/s.
    pub ki: f64,
    /// Limit on the bank command |φ_c|, rad.
    pub max_roll: f64,
}

impl CourseHold {
    /// Gains for natural frequency `omega` (rad/s) and damping `zeta` at airspeed `airspeed`.
    pub fn tuned(airspeed: f64, omega: f64, zeta: f64) -> Self {
        Self {
            kp: 2.0 * zeta * omega * airspeed / GRAVITY,
            ki: omega * omega * airspeed / GRAVITY,
            max_roll: 45f64.to_radians(),
        }
    }

    /// Bank command φ_c, rad. `command` may be any real; the error is wrapped to (−π, π].
    pub fn update(&self, command: f64, course: f64, integrator: &mut f64, h: f64) -> f64 {
        pi_step(
            self.kp,
            self.ki,
            (-self.max_roll, self.max_roll),
            0.0,
            wrap_angle(command - course),
            integrator,
            h,
        )
    }
}

/// Roll hold: a proportional roll-rate command, φ' = k_φ (φ_c − φ) (time constant 1/k_φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RollHold {
    /// Gain k_φ, 1/s.
    pub kp: f64,
    /// Limit on the roll-rate command |p_c|, rad/s.
    pub max_roll_rate: f64,
}

impl RollHold {
    /// Roll-rate command p_c, rad/s.
    pub fn update(&self, command: f64, roll: f64) -> f64 {
        (self.kp * (command - roll)).clamp(-self.max_roll_rate, self.max_roll_rate)
    }
}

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
    /// The kind of FMU value `value` (0 or 1); `Err` names `autopilot.kind`.
    pub fn from_value(value: f64) -> Result<Self, String> {
        if value == 0.0 {
            Ok(Self::SuccessiveLoopClosure)
        } else if value == 1.0 {
            Ok(Self::GeneralAviation)
        } else {
            Err(format!(
                "autopilot.kind must be 0 (successive loop closure) or 1 (general aviation), \
                 got {value}"
            ))
        }
    }
}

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
        airframe: &Airframe,
        command: f64,
        airspeed: f64,
        load_factor: f64,
        flight_path_angle: f64,
    ) -> f64 {
        let feed_forward = airframe.drag(airspeed, load_factor)
            + airframe.mass * GRAVITY * flight_path_angle.sin();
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
    pub fn validate(&self) -> Result<(), String> {
        let checks = [
            (
                "autopilot.generalAviation.bankPerCourseError",
                self.course.bank_per_course_error,
                100.0,
                "",
            ),
            (
                "autopilot.generalAviation.maxBank",
                self.course.max_bank,
                60f64.to_radians(),
                " rad",
            ),
            (
                "autopilot.generalAviation.climbRatePerAltitudeError",
                self.altitude.climb_rate_per_altitude_error,
                100.0,
                " 1/s",
            ),
            (
                "autopilot.generalAviation.maxClimbRate",
                self.altitude.max_climb_rate,
                50.0,
                " m/s",
            ),
            (
                "autopilot.generalAviation.airspeedGain",
                self.airspeed.airspeed_gain,
                100.0,
                " 1/s",
            ),
        ];
        for (name, value, max, unit) in checks {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(format!(
                    "{name} must be in (0, {max:.4}]{unit}, got {value}"
                ));
            }
        }
        Ok(())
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
    /// Names the first parameter that is not meaningful.
    pub fn validate(&self) -> Result<(), String> {
        self.general_aviation.validate()?;
        let non_negative = [
            ("autopilot.airspeed.kp", self.airspeed.kp),
            ("autopilot.airspeed.ki", self.airspeed.ki),
            ("autopilot.altitude.kp", self.altitude.kp),
            ("autopilot.altitude.ki", self.altitude.ki),
            ("autopilot.course.kp", self.course.kp),
            ("autopilot.course.ki", self.course.ki),
            (
                "autopilot.flightPath.rollLeadTime",
                self.flight_path.roll_lead_time,
            ),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && (0.0..=1e3).contains(&value)) {
                return Err(format!("{name} must be in [0, 1000], got {value}"));
            }
        }
        let positive = [
            ("autopilot.flightPath.kGamma", self.flight_path.k_gamma, 1e3),
            ("autopilot.roll.kp", self.roll.kp, 1e3),
            ("autopilot.roll.maxRollRate", self.roll.max_roll_rate, 100.0),
            (
                "autopilot.flightPath.maxLoadFactor",
                self.flight_path.max_load_factor,
                20.0,
            ),
            (
                "autopilot.windEstimateTimeConstant",
                self.wind_estimate_time_constant,
                1e4,
            ),
        ];
        for (name, value, max) in positive {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(format!("{name} must be in (0, {max}], got {value}"));
            }
        }
        let angles = [
            (
                "autopilot.altitude.maxFlightPathAngle",
                self.altitude.max_flight_path_angle,
                std::f64::consts::FRAC_PI_4,
            ),
            (
                "autopilot.course.maxRoll",
                self.course.max_roll,
                60f64.to_radians(),
            ),
        ];
        for (name, value, max) in angles {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(format!("{name} must be in (0, {max:.4}] rad, got {value}"));
            }
        }
        let ranges = [
            (
                "autopilot.airspeed",
                self.airspeed.min_airspeed_command,
                self.airspeed.max_airspeed_command,
                (1.0, 100.0),
            ),
            (
                "autopilot.altitude",
                self.altitude.min_altitude_command,
                self.altitude.max_altitude_command,
                (-1e6, 1e6),
            ),
        ];
        for (name, lo, hi, (min, max)) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo < hi && hi <= max) {
                return Err(format!(
                    "{name} command limits must satisfy {min} <= min < max <= {max}, got [{lo}, {hi}]"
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
        airframe: &Airframe,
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
            m.flight_path_angle,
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
        let roll_rate = c.roll.update(roll_c, m.roll);
        let load_factor = c.flight_path.update(
            airframe,
            gamma_c,
            m.airspeed,
            m.flight_path_angle,
            m.roll,
            roll_rate,
        );
        ActuatorCommands {
            thrust,
            load_factor,
            roll_rate,
        }
    }

    /// [`Self::update`] of [`AutopilotKind::GeneralAviation`]: its three outer loops, then the
    /// shared inner loops. Stateless (no integrators).
    fn update_general_aviation(
        &self,
        airframe: &Airframe,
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
            m.flight_path_angle,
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
        let roll_rate = c.roll.update(roll_c, m.roll);
        let load_factor = c.flight_path.update(
            airframe,
            gamma_c,
            m.airspeed,
            m.flight_path_angle,
            m.roll,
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
        let alpha = 1.0 - (-h / self.config.wind_estimate_time_constant).exp();
        self.wind_estimate += (wind - self.wind_estimate) * alpha;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pi_anti_windup_stops_integrating_in_saturation() {
        let mut i = 0.0;
        // Large positive error saturates the output: the integrator must not grow.
        for _ in 0..1000 {
            let u = pi_step(1.0, 1.0, (-1.0, 1.0), 0.0, 5.0, &mut i, 0.01);
            assert_eq!(u, 1.0);
        }
        assert_eq!(i, 0.0);
        // An error that pulls out of saturation is integrated.
        let u = pi_step(1.0, 1.0, (-1.0, 1.0), 0.0, 0.5, &mut i, 0.01);
        assert!(i > 0.0 && u < 1.0);
    }

    #[test]
    fn course_error_is_wrapped() {
        let hold = AutopilotConfig::default().course;
        let mut i = 0.0;
        // Command 350°, course 10°: a 20° left turn, not a 340° right turn.
        let phi = hold.update(350f64.to_radians(), 10f64.to_radians(), &mut i, 0.01);
        assert!(phi < 0.0);
        // Any multiple of 2π in the command changes nothing.
        let mut j = 0.0;
        let phi2 = hold.update(
            350f64.to_radians() + 6.0 * std::f64::consts::PI,
            10f64.to_radians(),
            &mut j,
            0.01,
        );
        assert!((phi - phi2).abs() < 1e-9);
    }

    #[test]
    fn commands_outside_the_envelope_are_clamped() {
        let a = Airframe::ZAGI;
        let c = AutopilotConfig::default();
        let mut i1 = 0.0;
        let mut i2 = 0.0;
        let t1 = c.airspeed.update(&a, 1000.0, 15.0, 1.0, 0.0, &mut i1, 0.01);
        let t2 = c.airspeed.update(&a, 25.0, 15.0, 1.0, 0.0, &mut i2, 0.01);
        assert_eq!(t1, t2);
        assert!(t1 <= a.max_thrust);
        let n = c.flight_path.update(&a, 1.0, 12.0, 0.0, 0.0, 0.0);
        assert!(n <= a.max_load_factor(12.0).min(c.flight_path.max_load_factor));
        let n = c.flight_path.update(&a, -1.0, 15.0, 0.0, 0.0, 0.0);
        assert_eq!(n, 0.0);
    }

    #[test]
    fn default_config_is_valid_and_validation_names_the_parameter() {
        assert_eq!(AutopilotConfig::default().validate(), Ok(()));
        let mut c = AutopilotConfig::default();
        c.course.ki = f64::NAN;
        let e = c.validate().unwrap_err();
        assert!(e.contains("autopilot.course.ki"), "{e}");
        let c = AutopilotConfig {
            wind_estimate_time_constant: 0.0,
            ..AutopilotConfig::default()
        };
        let e = c.validate().unwrap_err();
        assert!(e.contains("autopilot.windEstimateTimeConstant"), "{e}");
    }
}
