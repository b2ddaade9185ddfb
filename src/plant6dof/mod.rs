//! The Aerosonde UAV as a rigid-body 6-DOF aircraft flown by a successive-loop-closure
//! autopilot (Beard & McLain, *Small Unmanned Aircraft*, ch. 3–6), in pure Rust: the third
//! plant, one with attitude dynamics, sideslip and coupling the point-mass plant
//! ([`crate::plant`]) does not have.
//!
//! - [`aerosonde`]: the airframe as data;
//! - [`dynamics`]: quaternion rigid-body equations, forces and moments, stall, propeller;
//! - [`trim`]: level-flight trim, the book's transfer-function coefficients, the fastest mode;
//! - [`autopilot`]: the six loops, each a small type, designed by bandwidth separation.
//!
//! **Internal step.** [`Plant6Dof::new`] trims, then takes the largest |λ| of the open-loop
//! 13-state Jacobian at the trim (on the Aerosonde at 25 m/s: the roll subsidence,
//! λ ≈ −22.4 1/s) and sets h = 1/max(100, ⌈4|λ|⌉) s: |hλ| ≤ 0.25 keeps classical RK4 (stable
//! to |hλ| ≈ 2.8 on the real axis) accurate to ~1e-6 per step on that mode, and the closed roll
//! loop (ω_φ = 15 rad/s) alike; 100 Hz (the autopilot's rate, as in the point-mass plant) is
//! the slowest rate, and a whole number of steps per second keeps the usual communication
//! steps whole multiples of h (the command link needs that). The Aerosonde at 25 m/s gets
//! 100 Hz. The autopilot runs once per internal step and holds its outputs over it.
//!
//! **Link.** `link.latency` delays the three commands by d = round(τ/h) internal steps through
//! the same [`crate::link::TransportDelay`] as the point-mass plant ([`crate::plant::PlantConfig::link_latency`]).
//!
//! The state is fixed-size (no heap): cloning is a copy and stepping never allocates.

pub mod aerosonde;
pub mod autopilot;
pub mod dynamics;
pub mod trim;

/// A field of [`Plant6DofConfig`], as its checks report it ([`Invalid`](crate::invalid::Invalid));
/// the FMU adapter names each by its variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// What every plant has ([`crate::plant::Field`]: initial state, wind, link).
    Shared(crate::plant::Field),
    /// [`AutopilotGains`]' loops, in mavsim's names.
    RollKp,
    RollKd,
    CourseKp,
    CourseKi,
    YawDamperKr,
    YawDamperWashout,
    PitchKp,
    PitchKd,
    AltitudeKp,
    AltitudeKi,
    AirspeedKp,
    AirspeedKi,
    MaxRoll,
    MaxPitch,
    MinAirspeedCommand,
    MaxAirspeedCommand,
    /// [`Plant6DofConfig::wind_estimate_time_constant`].
    WindEstimateTimeConstant,
    /// The rigid airframe as a whole (its own message says which of its data).
    RigidAirframe,
}

/// What the 6-DOF plant's checks return.
pub type Invalid = crate::invalid::Invalid<Field>;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::airframe::GRAVITY;
use crate::angle::wrap_angle;
use crate::plant::shared::{self, validate_shared, Substep, Surroundings};
use crate::plant::turbulence::TurbulenceConfig;
use crate::plant::{Commands, InitialState, PlantOutputs};

pub use aerosonde::RigidAirframe;
pub use autopilot::{Autopilot6Dof, AutopilotDesign, AutopilotGains, Measured};
pub use dynamics::{RigidBodyState, Surfaces};
pub use trim::{TransferFunctions, Trim};

/// Accepted range of the initial airspeed, m/s (the trim decides within it).
pub const INITIAL_AIRSPEED_RANGE: (f64, f64) = (5.0, 60.0);
/// Ceiling of the internal step, s.
pub const MAX_STEP: f64 = 0.01;
/// |h λ_max| the internal step keeps on the fastest mode.
pub const STEP_TIMES_FASTEST_MODE: f64 = 0.25;

/// The internal step for a fastest mode |λ| (1/s): 1/max(100, ⌈|λ|/0.25⌉) s.
pub fn internal_step(fastest_mode: f64) -> f64 {
    let rate = (fastest_mode / STEP_TIMES_FASTEST_MODE).ceil();
    1.0 / if rate.is_finite() {
        rate.max(1.0 / MAX_STEP)
    } else {
        1.0 / MAX_STEP
    }
}

/// Everything that defines a 6-DOF plant run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plant6DofConfig {
    pub airframe: RigidAirframe,
    pub autopilot: AutopilotGains,
    /// Steady wind (w_n, w_e, w_d), NED, m/s (FMU `environment.wind*`).
    pub steady_wind: Vector3<f64>,
    /// Dryden turbulence on top of the steady wind; `None` (default) for none.
    pub turbulence: Option<TurbulenceConfig>,
    pub initial: InitialState,
    /// Time constant of the reported wind estimate (first-order low-pass of the wind at the
    /// aircraft), s.
    pub wind_estimate_time_constant: f64,
    /// Transport delay τ of the commands, s (FMU `link.latency`; 0 = none).
    pub link_latency: f64,
}

impl Plant6DofConfig {
    /// The Aerosonde with the default gains ([`DEFAULT_GAINS`]) at 25 m/s, 100 m, heading north,
    /// from the point-mass plant's start position, still air.
    pub fn aerosonde() -> Self {
        Self {
            airframe: RigidAirframe::AEROSONDE,
            autopilot: DEFAULT_GAINS,
            steady_wind: Vector3::zeros(),
            turbulence: None,
            initial: InitialState {
                airspeed: 25.0,
                ..InitialState::default()
            },
            wind_estimate_time_constant: 2.0,
            link_latency: 0.0,
        }
    }

    /// Checks every field; the error names the first that is not usable. The trim is checked
    /// by [`Plant6Dof::new`].
    pub fn validate(&self) -> Result<(), Invalid> {
        self.airframe
            .validate()
            .map_err(|why| Invalid::new(Field::RigidAirframe, format!(": {why}")))?;
        self.autopilot.validate()?;
        validate_shared(
            &self.steady_wind,
            self.turbulence.as_ref(),
            &self.initial,
            INITIAL_AIRSPEED_RANGE,
            self.link_latency,
        )
        .map_err(|e| e.map(Field::Shared))?;
        let tau = self.wind_estimate_time_constant;
        if !(tau.is_finite() && tau > 0.0) {
            return Err(Invalid::new(
                Field::WindEstimateTimeConstant,
                format!(" must be finite and > 0, got {tau}"),
            ));
        }
        Ok(())
    }
}

/// The default gains: [`AutopilotDesign::AEROSONDE`] applied to the transfer functions of the
/// Aerosonde's trim at 25 m/s (a test checks these figures against the design).
pub const DEFAULT_GAINS: AutopilotGains = AutopilotGains {
    roll_from_aileron: autopilot::RollFromAileron {
        kp: 1.719084,
        kd: 0.03339721,
    },
    course_from_roll: autopilot::CourseFromRoll {
        kp: 5.098581,
        ki: 2.549291,
        max_roll: std::f64::consts::FRAC_PI_4,
    },
    yaw_damper: autopilot::YawDamper {
        kr: 0.1015472,
        washout: 0.45,
    },
    pitch_from_elevator: autopilot::PitchFromElevator {
        kp: -3.462872,
        kd: -0.5179735,
    },
    altitude_from_pitch: autopilot::AltitudeFromPitch {
        kp: 0.1079546,
        ki: 0.04048297,
        max_pitch: std::f64::consts::PI / 12.0,
    },
    airspeed_from_throttle: autopilot::AirspeedFromThrottle {
        kp: 0.1375162,
        ki: 0.06750157,
        min_airspeed_command: 15.0,
        max_airspeed_command: 32.0,
    },
};

/// What the 6-DOF plant reports (FMU outputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs6Dof {
    /// What every plant reports: position, ground velocity, wind estimate, airspeed, course,
    /// heading (= yaw ψ), air-mass flight-path angle γ_a = asin(−v_air,down/V_a), roll,
    /// altitude, propeller thrust (N), load factor lift/(m g).
    pub common: PlantOutputs,
    pub pitch: f64,
    /// Body rates (p, q, r), rad/s.
    pub rates: Vector3<f64>,
    pub alpha: f64,
    pub beta: f64,
    pub surfaces: Surfaces,
}

/// The Aerosonde with its autopilot.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant6Dof {
    airframe: RigidAirframe,
    autopilot: Autopilot6Dof,
    state: RigidBodyState,
    /// Surfaces applied over the last internal step (after saturation).
    surfaces: Surfaces,
    wind_estimate: Vector3<f64>,
    wind_estimate_time_constant: f64,
    trim: Trim,
    transfer_functions: TransferFunctions,
    /// Wind, gusts, command link, internal step and clock.
    surroundings: Surroundings,
}

impl Plant6Dof {
    /// Makes `other` this plant from now on, copying the command link's live samples, not its
    /// whole ring: the rollback copy of a step ([`crate::fmu::Model::copy_to`]).
    pub fn copy_to(&self, other: &mut Self) {
        let Self {
            airframe,
            autopilot,
            state,
            surfaces,
            wind_estimate,
            wind_estimate_time_constant,
            trim,
            transfer_functions,
            surroundings,
        } = self;
        other.airframe.clone_from(airframe);
        other.autopilot.clone_from(autopilot);
        other.state.clone_from(state);
        other.surfaces.clone_from(surfaces);
        other.wind_estimate = *wind_estimate;
        other.wind_estimate_time_constant = *wind_estimate_time_constant;
        other.trim.clone_from(trim);
        other.transfer_functions.clone_from(transfer_functions);
        surroundings.copy_to(&mut other.surroundings);
    }

    /// Validates `config`, trims for level flight at the initial airspeed (an `Err` names the
    /// condition that prevents it), chooses the internal step and starts trimmed at time 0.
    pub fn new(config: &Plant6DofConfig) -> Result<Self, Invalid> {
        config.validate()?;
        let i = &config.initial;
        let trim = trim::trim_level(&config.airframe, i.airspeed).map_err(|why| {
            Invalid::starting(
                "no trim: ",
                Field::Shared(crate::plant::Field::InitialAirspeed),
            )
            .text(format!(" = {why}"))
        })?;
        let step = internal_step(trim::fastest_mode(&config.airframe, &trim));
        let state = trim.state(
            Vector3::new(i.north, i.east, -i.altitude),
            wrap_angle(i.heading),
            &config.steady_wind,
        );
        let mut plant = Self {
            airframe: config.airframe,
            autopilot: Autopilot6Dof::new(&config.autopilot, &trim),
            state,
            surfaces: trim.surfaces,
            wind_estimate: config.steady_wind,
            wind_estimate_time_constant: config.wind_estimate_time_constant,
            trim,
            transfer_functions: TransferFunctions::at(&config.airframe, &trim),
            surroundings: Surroundings::new(
                config.steady_wind,
                config.turbulence.as_ref(),
                step,
                config.link_latency,
                Commands {
                    airspeed: i.airspeed,
                    course: wrap_angle(i.heading),
                    altitude: i.altitude,
                },
            )
            .map_err(|e| e.map(Field::Shared))?,
        };
        // Before the first command crosses the link, the autopilot holds the trim.
        let hold = plant.hold_commands();
        plant.surroundings.hold(hold).map_err(|why| {
            Invalid::new(
                Field::Shared(crate::plant::Field::LinkLatency),
                format!(": {why}"),
            )
        })?;
        Ok(plant)
    }

    /// The transport delay of the commands in internal steps, d = round(τ/h).
    pub fn link_delay_steps(&self) -> usize {
        self.surroundings.link_delay_steps()
    }

    /// Whether [`Self::advance`] may take `duration` ([`Surroundings::check_step`]): with a
    /// link latency it must be a whole number of internal steps.
    pub fn check_step(&self, duration: f64) -> Result<(), Invalid> {
        self.surroundings
            .check_step(duration, "6-DOF plant")
            .map_err(|e| e.map(Field::Shared))
    }

    /// The trim solved at initialization.
    pub fn trim(&self) -> &Trim {
        &self.trim
    }

    /// The transfer-function coefficients at that trim.
    pub fn transfer_functions(&self) -> &TransferFunctions {
        &self.transfer_functions
    }

    /// The internal RK4 step, s.
    pub fn step(&self) -> f64 {
        self.surroundings.step()
    }

    /// Advances by `duration` (s) with `commands` held: n = ⌈duration/step⌉ equal RK4 substeps,
    /// the autopilot updated at the start of each, on the commands as they leave the link
    /// ([`shared::advance`]). Ignores non-positive or non-finite durations and those needing
    /// more than [`crate::steps::MAX_SUBSTEPS`] substeps.
    pub fn advance(&mut self, commands: &Commands, duration: f64) {
        shared::advance(self, commands, duration);
    }

    /// Advances with the surfaces and throttle held at `surfaces` (no autopilot), for tests
    /// of the bare airframe.
    pub fn advance_open_loop(&mut self, surfaces: &Surfaces, duration: f64) {
        let Some(n) = self.surroundings.substeps(duration) else {
            return;
        };
        let h = duration / n;
        self.surfaces = surfaces.saturated(&self.airframe);
        for _ in 0..n as u64 {
            let wind = self.wind_at_aircraft();
            self.fly_surfaces(&wind, h);
        }
        self.surroundings.elapse(duration);
    }

    /// One RK4 step of `h` s with the surfaces held in this wind, then the gusts and the wind
    /// estimate.
    fn fly_surfaces(&mut self, wind: &Vector3<f64>, h: f64) {
        let inertia = dynamics::Inertia::of(&self.airframe);
        self.state = dynamics::rk4_step(
            &self.airframe,
            &inertia,
            &self.state,
            &self.surfaces,
            wind,
            h,
        );
        self.after_substep(h);
    }

    fn after_substep(&mut self, h: f64) {
        let (state, surroundings) = (&self.state, &mut self.surroundings);
        let steady_wind = *surroundings.steady_wind();
        surroundings.step_gusts_with(
            || dynamics::air_velocity(state, &steady_wind).norm(),
            -state.position.z,
            h,
        );
        let wind = self.wind_at_aircraft();
        let alpha = 1.0 - (-h / self.wind_estimate_time_constant).exp();
        self.wind_estimate += (wind - self.wind_estimate) * alpha;
    }

    /// Total wind at the aircraft (steady + gust), NED, m/s. The Dryden gusts are generated in
    /// heading axes (u along the horizontal projection of the body x axis).
    pub fn wind_at_aircraft(&self) -> Vector3<f64> {
        self.surroundings.wind_with_heading(|| self.euler().2)
    }

    /// (roll φ, pitch θ, yaw ψ), rad.
    pub fn euler(&self) -> (f64, f64, f64) {
        dynamics::rotation(&self.state.attitude).euler_angles()
    }

    fn measured(&self, wind: &Vector3<f64>) -> Measured {
        let air = dynamics::air_velocity(&self.state, wind);
        let ground =
            dynamics::rotation(&self.state.attitude).transform_vector(&self.state.velocity);
        let (roll, pitch, _) = self.euler();
        Measured {
            airspeed: air.norm(),
            course: ground.y.atan2(ground.x),
            altitude: -self.state.position.z,
            roll,
            pitch,
            p: self.state.rates.x,
            q: self.state.rates.y,
            r: self.state.rates.z,
        }
    }

    /// Current outputs.
    pub fn outputs(&self) -> Outputs6Dof {
        let s = &self.state;
        let wind = self.wind_at_aircraft();
        let rot = dynamics::rotation(&s.attitude);
        let velocity = rot.transform_vector(&s.velocity);
        let air_body = s.velocity - rot.inverse_transform_vector(&wind);
        let air = dynamics::AirData::from_air_velocity(&air_body);
        let air_ned = velocity - wind;
        let (roll, pitch, yaw) = rot.euler_angles();
        let loads = dynamics::aero_loads(&self.airframe, &air_body, &s.rates, &self.surfaces);
        Outputs6Dof {
            common: PlantOutputs {
                position: s.position,
                velocity,
                wind_estimate: self.wind_estimate,
                airspeed: air.airspeed,
                course: wrap_angle(velocity.y.atan2(velocity.x)),
                heading: wrap_angle(yaw),
                flight_path_angle: if air.airspeed > 0.0 {
                    (-air_ned.z / air.airspeed).clamp(-1.0, 1.0).asin()
                } else {
                    0.0
                },
                roll,
                altitude: -s.position.z,
                thrust: loads.thrust,
                load_factor: loads.lift / (self.airframe.mass * GRAVITY),
            },
            pitch,
            rates: s.rates,
            alpha: air.alpha,
            beta: air.beta,
            surfaces: self.surfaces,
        }
    }

    /// Commands that hold the current flight condition.
    pub fn hold_commands(&self) -> Commands {
        let o = self.outputs().common;
        Commands {
            airspeed: o.airspeed,
            course: o.course,
            altitude: o.altitude,
        }
    }

    /// The rigid-body state.
    pub fn state(&self) -> &RigidBodyState {
        &self.state
    }

    /// Simulated time since [`Plant6Dof::new`], s.
    pub fn time(&self) -> f64 {
        self.surroundings.time()
    }

    /// Checks a plant restored from a serialized state: valid configuration, finite states, a
    /// unit quaternion, a usable step.
    pub fn check_consistency(&self) -> Result<(), String> {
        self.airframe
            .validate()
            .map_err(|why| format!("RigidAirframe: {why}"))?;
        self.autopilot.check_consistency()?;
        self.surroundings.check_consistency(MAX_STEP)?;
        let s = &self.state;
        let q = s.attitude;
        let finite = s
            .position
            .iter()
            .chain(s.velocity.iter())
            .chain(s.rates.iter())
            .chain(self.wind_estimate.iter())
            .chain(&[q.w, q.i, q.j, q.k, self.wind_estimate_time_constant])
            .all(|x| x.is_finite());
        if !(finite && (q.norm() - 1.0).abs() < 1e-6 && self.wind_estimate_time_constant > 0.0) {
            return Err(format!(
                "6-DOF plant state is not finite or not physical: {s:?}"
            ));
        }
        Ok(())
    }
}

impl Substep for Plant6Dof {
    fn surroundings_mut(&mut self) -> &mut Surroundings {
        &mut self.surroundings
    }

    type Shared = ();
    fn shared(&self, _h: f64) {}

    fn substep(&mut self, commands: &Commands, h: f64, _shared: &()) {
        let wind = self.wind_at_aircraft();
        let measured = self.measured(&wind);
        self.surfaces = self
            .autopilot
            .update(&self.airframe, commands, &measured, h)
            .saturated(&self.airframe);
        self.fly_surfaces(&wind, h);
    }
}

#[cfg(test)]
mod tests;
