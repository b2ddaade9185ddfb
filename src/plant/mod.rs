//! The UAV with its autopilot: the "real aircraft" of the paper's Fig. 1, in pure Rust.
//!
//! - [`dynamics`]: point-mass coordinated flight, eqs. (17)–(23) of Sun, Beard & Pack, with
//!   thrust and load-factor lags and a roll-rate limit the design model does not have;
//! - [`autopilot`]: successive loop closure (Beard & McLain, *Small Unmanned Aircraft*, ch. 6)
//!   holding airspeed, ground-track course and altitude, plus the wind estimate it reports;
//! - [`turbulence`]: Dryden gusts (MIL-F-8785C low altitude, Beard & McLain ch. 4, atmospheric disturbances), off by
//!   default.
//!
//! [`UavPlant::advance`] integrates with classical RK4 at a fixed internal step (default 0.01 s,
//! 100 Hz); the autopilot runs once per internal step and holds its outputs over it, like a
//! 100 Hz flight computer. The state is a handful of `f64`s and the command link's fixed ring
//! ([`crate::link::TransportDelay`]): cloning is a copy and stepping never allocates.
//!
//! The link (`link.latency` = τ, default 0) delays the three commands on their way to the
//! autopilot: see [`PlantConfig::link_latency`].

pub mod autopilot;
pub mod dynamics;
pub mod responses;
pub mod shared;
pub mod turbulence;

use crate::airframe::Airframe;
use crate::link::{TransportDelay, MAX_LATENCY};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub use autopilot::{Autopilot, AutopilotConfig, Measurements};

/// A field of a plant's configuration ([`PlantConfig`], and what the 6-DOF plant shares with
/// it), as the plant's checks report it ([`Invalid`](crate::invalid::Invalid)); the FMU
/// adapters name each by its variable, and no variable sets some of them (the point-mass
/// autopilot's loop gains and the lags keep their built-in values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// [`InitialState`].
    InitialNorth,
    InitialEast,
    InitialAltitude,
    InitialAirspeed,
    InitialHeading,
    /// The steady wind (w_n, w_e, w_d) and the Dryden gusts' w20.
    WindNorth,
    WindEast,
    WindDown,
    TurbulenceW20,
    /// [`PlantConfig::link_latency`], [`PlantConfig::step`].
    LinkLatency,
    Step,
    /// [`DynamicsConfig`].
    ThrustTimeConstant,
    LoadFactorTimeConstant,
    DynamicsMaxRollRate,
    /// [`AutopilotConfig::kind`].
    AutopilotKind,
    /// [`AutopilotConfig`]'s successive loops.
    AirspeedKp,
    AirspeedKi,
    AltitudeKp,
    AltitudeKi,
    CourseKp,
    CourseKi,
    RollLeadTime,
    FlightPathGain,
    RollKp,
    RollMaxRollRate,
    FlightPathMaxLoadFactor,
    WindEstimateTimeConstant,
    AltitudeMaxFlightPathAngle,
    CourseMaxRoll,
    AirspeedCommandLimits,
    AltitudeCommandLimits,
    /// [`autopilot::GeneralAviation`].
    BankPerCourseError,
    MaxBank,
    ClimbRatePerAltitudeError,
    MaxClimbRate,
    AirspeedGain,
    /// [`PlantConfig::airframe`].
    Airframe(crate::airframe::AirframeField),
}

/// What the plants' checks return.
pub type Invalid = crate::invalid::Invalid<Field>;
pub use dynamics::{ActuatorCommands, AirframeState, DynamicsConfig, StateTrig};
pub use shared::{validate_shared, Substep, Surroundings};
pub use turbulence::{DrydenTurbulence, TurbulenceConfig};

/// Largest |coordinate| accepted for the initial position, m.
pub const MAX_POSITION: f64 = 1e6;
/// Accepted range of the initial airspeed, m/s.
pub const INITIAL_AIRSPEED_RANGE: (f64, f64) = (8.0, 40.0);
/// Largest |component| accepted for the steady wind, m/s.
pub const MAX_WIND: f64 = 50.0;
/// Largest internal integration step, s (the airframe's fastest lag is 0.2 s).
pub const MAX_STEP: f64 = 0.05;
/// Samples the command link holds: a latency of up to 511 internal steps (5.11 s at 100 Hz).
pub const LINK_CAPACITY: usize = 512;

/// The command link: a transport delay of the three commands, one sample per internal step.
pub type CommandLink = TransportDelay<Commands, LINK_CAPACITY>;

pub use crate::angle::wrap_angle;

/// Where and how the aircraft starts: trimmed, level, wings level, γ = φ = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialState {
    /// p_n, m (FMU `initial.north`).
    pub north: f64,
    /// p_e, m (FMU `initial.east`).
    pub east: f64,
    /// −p_d, m (FMU `initial.altitude`).
    pub altitude: f64,
    /// V_a, m/s (FMU `initial.airspeed`).
    pub airspeed: f64,
    /// ψ, rad (FMU `initial.heading`).
    pub heading: f64,
}

impl Default for InitialState {
    /// The paper's start, (p_n, p_e) ≈ (−60, −40) m, at 100 m and 15 m/s heading north.
    fn default() -> Self {
        Self {
            north: -60.0,
            east: -40.0,
            altitude: 100.0,
            airspeed: 15.0,
            heading: 0.0,
        }
    }
}

impl InitialState {
    /// Checks the position (|coordinate| ≤ [`MAX_POSITION`]) and the heading (|ψ| ≤ 1000 rad);
    /// each plant checks the airspeed against its own airframe. The message names the
    /// `initial.*` parameter.
    pub fn validate_position_and_heading(&self) -> Result<(), Invalid> {
        let position = [
            (Field::InitialNorth, self.north),
            (Field::InitialEast, self.east),
            (Field::InitialAltitude, self.altitude),
        ];
        for (field, value) in position {
            if !(value.is_finite() && value.abs() <= MAX_POSITION) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in [-{MAX_POSITION:e}, {MAX_POSITION:e}] m, got {value}"),
                ));
            }
        }
        if !(self.heading.is_finite() && self.heading.abs() <= 1e3) {
            return Err(Invalid::new(
                Field::InitialHeading,
                format!(" must be in [-1000, 1000] rad, got {}", self.heading),
            ));
        }
        Ok(())
    }
}

/// Checks a steady wind (w_n, w_e, w_d), NED, m/s: each component finite and within
/// ±[`MAX_WIND`]; the message names the `environment.wind*` parameter.
pub fn validate_steady_wind(wind: &Vector3<f64>) -> Result<(), Invalid> {
    let components = [
        (Field::WindNorth, wind.x),
        (Field::WindEast, wind.y),
        (Field::WindDown, wind.z),
    ];
    for (field, value) in components {
        if !(value.is_finite() && value.abs() <= MAX_WIND) {
            return Err(Invalid::new(
                field,
                format!(" must be in [-{MAX_WIND}, {MAX_WIND}] m/s, got {value}"),
            ));
        }
    }
    Ok(())
}

/// Checks a command-link latency τ (s): finite, in [0, [`MAX_LATENCY`]].
pub fn validate_link_latency(latency: f64) -> Result<(), Invalid> {
    if !(latency.is_finite() && (0.0..=MAX_LATENCY).contains(&latency)) {
        return Err(Invalid::new(
            Field::LinkLatency,
            format!(" must be in [0, {MAX_LATENCY}] s, got {latency}"),
        ));
    }
    Ok(())
}

/// Everything that defines a plant run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantConfig {
    pub airframe: Airframe,
    /// Lags and rate limit of the airframe's response.
    pub dynamics: DynamicsConfig,
    pub autopilot: AutopilotConfig,
    /// Steady wind (w_n, w_e, w_d), NED, m/s (FMU `environment.wind*`).
    pub steady_wind: Vector3<f64>,
    /// Dryden turbulence on top of the steady wind; `None` (default) for none.
    pub turbulence: Option<TurbulenceConfig>,
    pub initial: InitialState,
    /// Internal fixed RK4 step, s.
    pub step: f64,
    /// Transport delay τ of the commands, s (FMU `link.latency`; 0 = none, the default).
    ///
    /// What is delayed: the three commands (airspeed, course, altitude) between the plant's
    /// inputs and its autopilot, as by a radio link. Nothing else is: the outputs (position,
    /// velocity, ...) are reported without delay, and the wind estimate is the autopilot's own.
    ///
    /// How: the link is sampled once per internal step h ([`Self::step`]). The autopilot's
    /// update at the start of internal step k uses the command the plant held at the start of
    /// step k − d, with d = round(τ/h): a τ that is not a multiple of h is rounded to the
    /// nearest multiple (the effective delay d·h is within h/2 of τ). Before the first d steps
    /// have passed, the autopilot receives the commands that hold the initial trim
    /// ([`UavPlant::hold_commands`] at t = 0). With τ > 0, [`UavPlant::advance`] must be
    /// called with whole multiples of h so that d steps are d·h seconds
    /// ([`UavPlant::check_step`]; the FMU refuses other communication steps). τ = 0 bypasses
    /// the link: the plant is then bit for bit the plant without one.
    pub link_latency: f64,
}

impl Default for PlantConfig {
    /// Zagi airframe, default autopilot, no wind (the FMU sets the paper's 3 m/s east through its
    /// parameters), no turbulence, the paper's start, 100 Hz.
    fn default() -> Self {
        Self {
            airframe: Airframe::ZAGI,
            dynamics: DynamicsConfig::default(),
            autopilot: AutopilotConfig::default(),
            steady_wind: Vector3::zeros(),
            turbulence: None,
            initial: InitialState::default(),
            step: 0.01,
            link_latency: 0.0,
        }
    }
}

impl PlantConfig {
    /// Checks every field; the error names the first that is not usable.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.airframe
            .validate()
            .map_err(|e| e.map(Field::Airframe))?;
        self.dynamics.validate()?;
        self.autopilot.validate()?;
        validate_shared(
            &self.steady_wind,
            self.turbulence.as_ref(),
            &self.initial,
            INITIAL_AIRSPEED_RANGE,
            self.link_latency,
        )?;
        let i = &self.initial;
        if self.airframe.max_load_factor(i.airspeed) < 1.0 {
            return Err(Invalid::new(
                Field::InitialAirspeed,
                format!(
                    " = {} m/s is below the stall speed of the airframe",
                    i.airspeed
                ),
            ));
        }
        let trim_thrust = self.airframe.drag(i.airspeed, 1.0);
        if trim_thrust > self.airframe.max_thrust {
            return Err(Invalid::new(
                Field::InitialAirspeed,
                format!(
                    " = {} m/s needs {trim_thrust:.2} N of thrust, more than ",
                    i.airspeed
                ),
            )
            .field(Field::Airframe(crate::airframe::AirframeField::MaxThrust))
            .text(format!(" = {} N", self.airframe.max_thrust)));
        }
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= MAX_STEP) {
            return Err(Invalid::new(
                Field::Step,
                format!(" must be in (0, {MAX_STEP}] s, got {}", self.step),
            ));
        }
        CommandLink::samples_for(Field::LinkLatency, self.link_latency, self.step)?;
        Ok(())
    }
}

/// Autopilot commands, the paper's ŷ = (V̂_a, χ̂, −p̂_d).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Commands {
    /// Airspeed command, m/s (clamped by the autopilot to its envelope).
    pub airspeed: f64,
    /// Ground-track course command, rad, any real (the error is wrapped to ±π).
    pub course: f64,
    /// Altitude command, m (clamped by the autopilot to its envelope).
    pub altitude: f64,
}

/// What the plant reports (FMU outputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantOutputs {
    /// η = (p_n, p_e, p_d), NED, m.
    pub position: Vector3<f64>,
    /// Ground velocity η', NED, m/s (air velocity + total wind, eqs. 17–19).
    pub velocity: Vector3<f64>,
    /// The autopilot's wind estimate, NED, m/s.
    pub wind_estimate: Vector3<f64>,
    /// V_a, m/s.
    pub airspeed: f64,
    /// Ground-track course χ = atan2(v_e, v_n), rad, in (−π, π].
    pub course: f64,
    /// ψ, rad, in (−π, π].
    pub heading: f64,
    /// γ_a, rad.
    pub flight_path_angle: f64,
    /// φ, rad.
    pub roll: f64,
    /// −p_d, m.
    pub altitude: f64,
    /// Thrust u_τ, N.
    pub thrust: f64,
    /// Load factor u_n, 1.
    pub load_factor: f64,
}

/// The UAV with its autopilot.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UavPlant {
    airframe: Airframe,
    dynamics: DynamicsConfig,
    autopilot: Autopilot,
    state: AirframeState,
    /// Wind, gusts, command link, internal step and clock.
    surroundings: Surroundings,
}

impl UavPlant {
    /// Makes `other` this plant from now on (the same outputs and steps, the same serialized
    /// state), copying the command link's live samples, not its whole ring: the rollback copy
    /// of `fmi2DoStep` / `fmi3DoStep` ([`crate::fmu::Model::copy_to`]).
    pub fn copy_to(&self, other: &mut Self) {
        let Self {
            airframe,
            dynamics,
            autopilot,
            state,
            surroundings,
        } = self;
        other.airframe = *airframe;
        other.dynamics = *dynamics;
        other.autopilot.clone_from(autopilot);
        other.state.clone_from(state);
        surroundings.copy_to(&mut other.surroundings);
    }

    /// Validates `config` and starts trimmed at its initial state, at time 0.
    pub fn new(config: &PlantConfig) -> Result<Self, String> {
        config.validate()?;
        let i = &config.initial;
        let position = Vector3::new(i.north, i.east, -i.altitude);
        let trim = Commands {
            airspeed: i.airspeed,
            course: 0.0,
            altitude: i.altitude,
        };
        let mut plant = Self {
            airframe: config.airframe,
            dynamics: config.dynamics,
            autopilot: Autopilot::new(&config.autopilot, config.steady_wind),
            state: AirframeState::trimmed(
                &config.airframe,
                position,
                i.airspeed,
                wrap_angle(i.heading),
            ),
            surroundings: Surroundings::new(
                config.steady_wind,
                config.turbulence.as_ref(),
                config.step,
                config.link_latency,
                trim,
            )?,
        };
        let hold = plant.hold_commands();
        plant.surroundings.hold(hold)?;
        Ok(plant)
    }

    /// The transport delay of the commands in internal steps, d = round(τ/h).
    pub fn link_delay_steps(&self) -> usize {
        self.surroundings.link_delay_steps()
    }

    /// Whether [`Self::advance`] may take `duration` ([`Surroundings::check_step`]): with a
    /// link latency the duration must be a whole number of internal steps.
    pub fn check_step(&self, duration: f64) -> Result<(), Invalid> {
        self.surroundings.check_step(duration, "plant")
    }

    /// Advances by `duration` (s) with `commands` held: n = ⌈duration/step⌉ equal RK4 substeps,
    /// the autopilot updated at the start of each, on the commands as they leave the link
    /// ([`PlantConfig::link_latency`], [`shared::advance`]). Ignores non-positive or non-finite
    /// durations and those needing more than [`crate::steps::MAX_SUBSTEPS`] substeps.
    pub fn advance(&mut self, commands: &Commands, duration: f64) {
        shared::advance(self, commands, duration);
    }

    /// Total wind at the aircraft (steady + gust), NED, m/s.
    pub fn wind_at_aircraft(&self) -> Vector3<f64> {
        self.surroundings.wind_at(self.state.heading)
    }

    fn measurements(
        &self,
        polar: &crate::airframe::Polar,
        wind: &Vector3<f64>,
        trig: &StateTrig,
    ) -> Measurements {
        let v = self.state.air_velocity_with(trig) + wind;
        Measurements {
            airspeed: self.state.airspeed,
            course: v.y.atan2(v.x),
            altitude: -self.state.position.z,
            flight_path_angle: self.state.flight_path_angle,
            roll: self.state.roll,
            load_factor: self.state.effective_load_factor(polar),
            flight_path_trig: trig.flight_path,
            roll_trig: trig.roll,
        }
    }

    /// Current outputs.
    pub fn outputs(&self) -> PlantOutputs {
        let s = &self.state;
        let velocity = s.air_velocity() + self.wind_at_aircraft();
        PlantOutputs {
            position: s.position,
            velocity,
            wind_estimate: self.autopilot.wind_estimate(),
            airspeed: s.airspeed,
            course: wrap_angle(velocity.y.atan2(velocity.x)),
            heading: wrap_angle(s.heading),
            flight_path_angle: s.flight_path_angle,
            roll: s.roll,
            altitude: -s.position.z,
            thrust: s.thrust,
            load_factor: s.effective_load_factor(&self.airframe.polar()),
        }
    }

    /// Commands that hold the current flight condition: current airspeed, ground course and
    /// altitude (useful as FMU start values).
    pub fn hold_commands(&self) -> Commands {
        let o = self.outputs();
        Commands {
            airspeed: o.airspeed,
            course: o.course,
            altitude: o.altitude,
        }
    }

    /// Simulated time since [`UavPlant::new`], s.
    pub fn time(&self) -> f64 {
        self.surroundings.time()
    }

    /// The airframe state (for inspection and tests).
    pub fn state(&self) -> &AirframeState {
        &self.state
    }

    /// Checks a plant that did not come from [`UavPlant::new`] (a deserialized FMU state): the
    /// configuration is valid and every state is finite and physical, so that a well-formed but
    /// inconsistent blob is refused instead of tripping an assertion in a later step.
    pub fn check_consistency(&self) -> Result<(), String> {
        self.airframe.validate()?;
        self.dynamics.validate()?;
        self.autopilot.config.validate()?;
        self.autopilot.check_consistency()?;
        self.surroundings.check_consistency(MAX_STEP)?;
        let s = &self.state;
        let scalars = [
            s.airspeed,
            s.flight_path_angle,
            s.heading,
            s.roll,
            s.thrust,
            s.load_factor,
        ];
        let finite = s.position.iter().chain(&scalars).all(|x| x.is_finite());
        if !(finite && s.airspeed > 0.0) {
            return Err(format!("plant state is not finite or not physical: {s:?}"));
        }
        Ok(())
    }
}

impl Substep for UavPlant {
    fn surroundings_mut(&mut self) -> &mut Surroundings {
        &mut self.surroundings
    }

    /// The airframe's polar constants (for the autopilot and the four RK4 stages) and the wind
    /// estimate's gain 1 − e^(−h/τ_w), once a communication step.
    type Shared = (crate::airframe::Polar, f64);
    fn shared(&self, h: f64) -> (crate::airframe::Polar, f64) {
        (self.airframe.polar(), self.autopilot.wind_estimate_gain(h))
    }

    fn substep(&mut self, commands: &Commands, h: f64, &(polar, wind_gain): &Self::Shared) {
        let wind = self.wind_at_aircraft();
        // The sines and cosines of the state, once for the measurements and the first stage.
        let trig = StateTrig::of(&self.state);
        let measured = self.measurements(&polar, &wind, &trig);
        let actuators = self.autopilot.update(&polar, commands, &measured, h);
        let held = dynamics::Held {
            airframe: polar,
            config: self.dynamics,
            commands: actuators,
            wind,
        };
        self.state = dynamics::rk4_step_with(&held, &self.state, &trig, h);
        self.surroundings
            .step_gusts(self.state.airspeed, -self.state.position.z, h);
        let wind = self.wind_at_aircraft();
        self.autopilot
            .update_wind_estimate_with_gain(&wind, wind_gain);
    }
}

#[cfg(test)]
mod general_aviation_tests;
#[cfg(test)]
mod link_tests;
#[cfg(test)]
mod tests;
