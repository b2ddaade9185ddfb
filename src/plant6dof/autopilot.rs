//! The 6-DOF aircraft's autopilot: successive loop closure (Beard & McLain ch. 6), each loop a
//! small type with named gains and limits, the gains designed by bandwidth separation from the
//! trim's transfer functions ([`TransferFunctions`]).
//!
//! | loop | law | design (book ch. 6) |
//! |---|---|---|
//! | [`RollFromAileron`] | δ_a = δ_a* + k_p(φ_c − φ) − k_d p | k_p = ω_φ²/a_φ2, k_d = (2ζ_φω_φ − a_φ1)/a_φ2 |
//! | [`CourseFromRoll`] | φ_c = k_p e_χ + k_i ∫e_χ, \|φ_c\| ≤ φ_max | ω_χ = ω_φ/W_χ; k_p = 2ζ_χω_χV/g, k_i = ω_χ²V/g |
//! | [`YawDamper`] | δ_r = δ_r* + k_r r_wo, r_wo = washout of r at p_wo | k_r puts the Dutch roll at ζ_dr |
//! | [`PitchFromElevator`] | δ_e = δ_e* + k_p(θ_c − θ) − k_d q | k_p = (ω_θ² − a_θ2)/a_θ3, k_d = (2ζ_θω_θ − a_θ1)/a_θ3 |
//! | [`AltitudeFromPitch`] | θ_c = θ* + k_p e_h + k_i ∫e_h, \|θ_c\| ≤ θ_max | ω_h = ω_θ/W_h; k_p = 2ζ_hω_h/(K_θDC V), k_i = ω_h²/(K_θDC V) |
//! | [`AirspeedFromThrottle`] | δ_t = δ_t* + k_p e_V + k_i ∫e_V, δ_t ∈ [0, 1] | k_p = (2ζ_Vω_V − a_V1)/a_V2, k_i = ω_V²/a_V2 |
//!
//! The trim values (starred) are feed-forwards, so the aircraft starts in equilibrium with every
//! integrator at zero; the PI loops have the clamping anti-windup of the point-mass plant's
//! autopilot ([`crate::plant::autopilot`]). Surfaces saturate at the airframe's limits.

use crate::airframe::GRAVITY;
use crate::angle::wrap_angle;
use crate::plant::autopilot::pi_step;
use serde::{Deserialize, Serialize};

use super::aerosonde::RigidAirframe;
use super::dynamics::Surfaces;
use super::trim::{TransferFunctions, Trim};

/// Roll attitude hold with the aileron (PD; the roll integrator of the book is left out: the
/// course loop's integrator removes the steady roll error the propeller torque leaves).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RollFromAileron {
    /// k_p, rad/rad.
    pub kp: f64,
    /// k_d, rad/(rad/s).
    pub kd: f64,
}

/// Course hold with the roll command (PI, type 2 with the χ' = (g/V) φ integrator: an orbit's
/// course ramp is followed without steady lag).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CourseFromRoll {
    /// k_p, rad/rad.
    pub kp: f64,
    /// k_i, 1/s.
    pub ki: f64,
    /// Largest |φ_c|, rad.
    pub max_roll: f64,
}

/// Yaw damper: the rudder against the washed-out yaw rate (a turn's steady r passes, the
/// Dutch-roll oscillation is damped).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct YawDamper {
    /// k_r, rad/(rad/s).
    pub kr: f64,
    /// Washout corner p_wo, rad/s.
    pub washout: f64,
}

/// Pitch attitude hold with the elevator (PD). On the Aerosonde both gains are negative (a
/// positive δ_e pitches the nose down, a_θ3 < 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PitchFromElevator {
    /// k_p, rad/rad.
    pub kp: f64,
    /// k_d, rad/(rad/s).
    pub kd: f64,
}

/// Altitude hold with the pitch command (PI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AltitudeFromPitch {
    /// k_p, rad/m.
    pub kp: f64,
    /// k_i, rad/(m s).
    pub ki: f64,
    /// Largest |θ_c|, rad.
    pub max_pitch: f64,
}

/// Airspeed hold with the throttle (PI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirspeedFromThrottle {
    /// k_p, 1/(m/s).
    pub kp: f64,
    /// k_i, 1/m.
    pub ki: f64,
    /// Airspeed commands are clamped to [min, max], m/s.
    pub min_airspeed_command: f64,
    pub max_airspeed_command: f64,
}

/// Every loop's gains and limits: the FMU's `autopilot.*` parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AutopilotGains {
    pub roll_from_aileron: RollFromAileron,
    pub course_from_roll: CourseFromRoll,
    pub yaw_damper: YawDamper,
    pub pitch_from_elevator: PitchFromElevator,
    pub altitude_from_pitch: AltitudeFromPitch,
    pub airspeed_from_throttle: AirspeedFromThrottle,
}

/// The design choices of the bandwidth-separation method: natural frequencies ω (rad/s),
/// damping ratios ζ and separations W between an inner loop and the loop around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotDesign {
    pub roll_frequency: f64,
    pub roll_damping: f64,
    pub course_separation: f64,
    pub course_damping: f64,
    pub dutch_roll_damping: f64,
    pub washout: f64,
    pub pitch_frequency: f64,
    pub pitch_damping: f64,
    pub altitude_separation: f64,
    pub altitude_damping: f64,
    pub airspeed_frequency: f64,
    pub airspeed_damping: f64,
    pub max_roll: f64,
    pub max_pitch: f64,
    pub min_airspeed_command: f64,
    pub max_airspeed_command: f64,
}

impl AutopilotDesign {
    /// The choices behind the default gains: roll at 15 rad/s (ζ 0.9: the airframe's own roll
    /// damping a_φ1 ≈ 23 1/s already supplies most of it), course 15× slower; pitch at 15
    /// rad/s, altitude 20× slower; airspeed at 0.8 rad/s; Dutch roll raised to ζ 0.5; bank
    /// ±45° (the controller's envelope), pitch ±15°, airspeed commands in [15, 32] m/s (stall 11.3 m/s, elevator-limited trim ≈ 13 m/s; top speed ≈ 33 m/s).
    pub const AEROSONDE: AutopilotDesign = AutopilotDesign {
        roll_frequency: 15.0,
        roll_damping: 0.9,
        course_separation: 15.0,
        course_damping: 1.0,
        dutch_roll_damping: 0.5,
        washout: 0.45,
        pitch_frequency: 15.0,
        pitch_damping: 0.8,
        altitude_separation: 20.0,
        altitude_damping: 1.0,
        airspeed_frequency: 0.8,
        airspeed_damping: 1.0,
        max_roll: std::f64::consts::FRAC_PI_4,
        max_pitch: std::f64::consts::PI / 12.0,
        min_airspeed_command: 15.0,
        max_airspeed_command: 32.0,
    };

    /// Gains for the transfer functions `tf` at airspeed `airspeed` (the book's ch. 6 formulas).
    pub fn gains(&self, tf: &TransferFunctions, airspeed: f64) -> AutopilotGains {
        let w_phi = self.roll_frequency;
        let roll = RollFromAileron {
            kp: w_phi * w_phi / tf.a_phi2,
            kd: (2.0 * self.roll_damping * w_phi - tf.a_phi1) / tf.a_phi2,
        };
        let w_chi = w_phi / self.course_separation;
        let course = CourseFromRoll {
            kp: 2.0 * self.course_damping * w_chi * airspeed / GRAVITY,
            ki: w_chi * w_chi * airspeed / GRAVITY,
            max_roll: self.max_roll,
        };
        // Dutch roll (v, r): s² − (Y_v + N_r) s + (Y_v N_r + V N_v); the damper adds N_δr k_r
        // to N_r. k_r brings 2ζω to 2 ζ_dr ω_dr at the open-loop ω_dr.
        let w_dr = (tf.y_v * tf.n_r + airspeed * tf.n_v).max(0.0).sqrt();
        let yaw = YawDamper {
            kr: (-2.0 * self.dutch_roll_damping * w_dr - tf.y_v - tf.n_r) / tf.n_delta_r,
            washout: self.washout,
        };
        let w_theta = self.pitch_frequency;
        let pitch = PitchFromElevator {
            kp: (w_theta * w_theta - tf.a_theta2) / tf.a_theta3,
            kd: (2.0 * self.pitch_damping * w_theta - tf.a_theta1) / tf.a_theta3,
        };
        let k_theta_dc = pitch.kp * tf.a_theta3 / (tf.a_theta2 + pitch.kp * tf.a_theta3);
        let w_h = w_theta / self.altitude_separation;
        let altitude = AltitudeFromPitch {
            kp: 2.0 * self.altitude_damping * w_h / (k_theta_dc * airspeed),
            ki: w_h * w_h / (k_theta_dc * airspeed),
            max_pitch: self.max_pitch,
        };
        let w_v = self.airspeed_frequency;
        let speed = AirspeedFromThrottle {
            kp: (2.0 * self.airspeed_damping * w_v - tf.a_v1) / tf.a_v2,
            ki: w_v * w_v / tf.a_v2,
            min_airspeed_command: self.min_airspeed_command,
            max_airspeed_command: self.max_airspeed_command,
        };
        AutopilotGains {
            roll_from_aileron: roll,
            course_from_roll: course,
            yaw_damper: yaw,
            pitch_from_elevator: pitch,
            altitude_from_pitch: altitude,
            airspeed_from_throttle: speed,
        }
    }
}

impl AutopilotGains {
    /// The first gain or limit that is not usable.
    pub fn validate(&self) -> Result<(), super::Invalid> {
        use super::{Field::*, Invalid};
        let finite = [
            (RollKp, self.roll_from_aileron.kp),
            (RollKd, self.roll_from_aileron.kd),
            (CourseKp, self.course_from_roll.kp),
            (CourseKi, self.course_from_roll.ki),
            (YawDamperKr, self.yaw_damper.kr),
            (PitchKp, self.pitch_from_elevator.kp),
            (PitchKd, self.pitch_from_elevator.kd),
            (AltitudeKp, self.altitude_from_pitch.kp),
            (AltitudeKi, self.altitude_from_pitch.ki),
            (AirspeedKp, self.airspeed_from_throttle.kp),
            (AirspeedKi, self.airspeed_from_throttle.ki),
        ];
        crate::invalid::require_finite(&finite)?;
        let positive = [
            (YawDamperWashout, self.yaw_damper.washout),
            (MaxRoll, self.course_from_roll.max_roll),
            (MaxPitch, self.altitude_from_pitch.max_pitch),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(Invalid::new(
                    field,
                    format!(" must be finite and > 0, got {value}"),
                ));
            }
        }
        let s = &self.airspeed_from_throttle;
        if !(s.min_airspeed_command > 0.0 && s.min_airspeed_command <= s.max_airspeed_command) {
            return Err(Invalid::new(MinAirspeedCommand, " must be in (0, ")
                .field(MaxAirspeedCommand)
                .text(format!(
                    " = {}], got {}",
                    s.max_airspeed_command, s.min_airspeed_command
                )));
        }
        Ok(())
    }
}

/// What the autopilot measures (true values: the sensors are ideal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub airspeed: f64,
    /// Ground-track course χ, rad.
    pub course: f64,
    pub altitude: f64,
    pub roll: f64,
    pub pitch: f64,
    /// Body rates p, q, r, rad/s.
    pub p: f64,
    pub q: f64,
    pub r: f64,
}

/// The autopilot: gains, the trim feed-forwards, three integrators and the washout state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Autopilot6Dof {
    pub gains: AutopilotGains,
    /// Trim inputs and pitch, the feed-forwards.
    trim_surfaces: Surfaces,
    trim_pitch: f64,
    course_integrator: f64,
    altitude_integrator: f64,
    airspeed_integrator: f64,
    /// Low-pass of r at p_wo; r − it is the washed-out yaw rate.
    yaw_rate_low_pass: f64,
}

impl Autopilot6Dof {
    /// Starts at `trim` with every integrator at zero.
    pub fn new(gains: &AutopilotGains, trim: &Trim) -> Self {
        Self {
            gains: *gains,
            trim_surfaces: trim.surfaces,
            trim_pitch: trim.alpha,
            course_integrator: 0.0,
            altitude_integrator: 0.0,
            airspeed_integrator: 0.0,
            yaw_rate_low_pass: 0.0,
        }
    }

    /// Integrators and filter finite.
    pub fn check_consistency(&self) -> Result<(), String> {
        self.gains.validate()?;
        let t = &self.trim_surfaces;
        let all = [
            self.course_integrator,
            self.altitude_integrator,
            self.airspeed_integrator,
            self.yaw_rate_low_pass,
            self.trim_pitch,
            t.elevator,
            t.aileron,
            t.rudder,
            t.throttle,
        ];
        if all.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err("6-DOF autopilot integrators or trim are not finite".into())
        }
    }

    /// One update over `h` seconds: surface and throttle commands (not yet saturated) for the
    /// airspeed, course and altitude commands.
    pub fn update(
        &mut self,
        airframe: &RigidAirframe,
        commands: &crate::plant::Commands,
        m: &Measured,
        h: f64,
    ) -> Surfaces {
        let g = &self.gains;
        let t = &self.trim_surfaces;
        let limits = &airframe.limits;

        // Lateral: course → roll → aileron; yaw damper on the rudder.
        let c = &g.course_from_roll;
        let course_error = wrap_angle(commands.course - m.course);
        let roll_command = pi_step(
            c.kp,
            c.ki,
            (-c.max_roll, c.max_roll),
            0.0,
            course_error,
            &mut self.course_integrator,
            h,
        );
        let r = &g.roll_from_aileron;
        let aileron = t.aileron + r.kp * (roll_command - m.roll) - r.kd * m.p;
        let y = &g.yaw_damper;
        // Exact discretisation of the first-order low-pass over h.
        self.yaw_rate_low_pass += (m.r - self.yaw_rate_low_pass) * (1.0 - (-y.washout * h).exp());
        let rudder = t.rudder + y.kr * (m.r - self.yaw_rate_low_pass);

        // Longitudinal: altitude → pitch → elevator; airspeed → throttle.
        let a = &g.altitude_from_pitch;
        let altitude_error = commands.altitude - m.altitude;
        let pitch_command = pi_step(
            a.kp,
            a.ki,
            (-a.max_pitch, a.max_pitch),
            self.trim_pitch,
            altitude_error,
            &mut self.altitude_integrator,
            h,
        );
        let p = &g.pitch_from_elevator;
        let elevator_unsat = t.elevator + p.kp * (pitch_command - m.pitch) - p.kd * m.q;
        let s = &g.airspeed_from_throttle;
        let airspeed_command = if commands.airspeed.is_finite() {
            commands
                .airspeed
                .clamp(s.min_airspeed_command, s.max_airspeed_command)
        } else {
            s.min_airspeed_command
        };
        let throttle = pi_step(
            s.kp,
            s.ki,
            (0.0, 1.0),
            t.throttle,
            airspeed_command - m.airspeed,
            &mut self.airspeed_integrator,
            h,
        );
        Surfaces {
            elevator: elevator_unsat.clamp(-limits.elevator, limits.elevator),
            aileron: aileron.clamp(-limits.aileron, limits.aileron),
            rudder: rudder.clamp(-limits.rudder, limits.rudder),
            throttle,
        }
    }
}
