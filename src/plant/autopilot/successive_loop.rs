//! The loops of the successive-loop-closure autopilot (`autopilot.kind` = 0), outer to inner:
//! airspeed, altitude (with its speed protection), flight path, course, roll. Each is its gains
//! and limits as plain data; the integrators live in [`Autopilot`].

use crate::airframe::{Polar, GRAVITY};
use serde::{Deserialize, Serialize};

use super::*;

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
        airframe: &Polar,
        command: f64,
        airspeed: f64,
        load_factor: f64,
        sin_flight_path: f64,
        integrator: &mut f64,
        h: f64,
    ) -> f64 {
        let command = command.clamp(self.min_airspeed_command, self.max_airspeed_command);
        let feed_forward =
            airframe.drag(airspeed, load_factor) + airframe.mass * GRAVITY * sin_flight_path;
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
        airframe: &Polar,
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
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &self,
        airframe: &Polar,
        command: f64,
        airspeed: f64,
        flight_path_angle: f64,
        flight_path: SinCos,
        roll: SinCos,
        roll_rate: f64,
    ) -> f64 {
        let cos_roll = roll.cos.max(MIN_COS_ROLL);
        let level = (flight_path.cos
            + airspeed / GRAVITY * self.k_gamma * (command - flight_path_angle))
            / cos_roll;
        // ∂/∂φ (N / cosφ) = (N / cosφ) tanφ.
        let lead = self.roll_lead_time * level * roll.sin / cos_roll * roll_rate;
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
