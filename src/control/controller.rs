//! The flyable tracking controller: the augmented design model of Theorem 1 integrated with a
//! fixed-step RK4, its states sent to the autopilot as ŷ = (V̂_a, χ̂, −p̂_d) (Section III-A).
//!
//! Per communication step the measurement is held (η extrapolated linearly with the measured
//! velocity, see [`super::law`]); the internal step is at most [`ControllerConfig::step`]. The
//! controller is plain data (a waypoint spline is shared, not copied): cloning is the FMU state,
//! nothing allocates.

use super::compensation::{At, Compensator, Hold, Observed};
use super::design_model::{DesignModel, FixedWingUav};
use super::envelope::Saturation;
use super::law::{integrate_step, Held, LawOutput, ModelState};
use super::reference::{Blend, Blended, RefPoint, Reference};
use super::trajectory::{InputHold, Trajectory};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

mod config;
pub use config::{ControllerConfig, VelocitySource};

/// Airspeed the design model starts at when the measured airspeed is unusable, m/s.
pub const FALLBACK_AIRSPEED: f64 = crate::airframe::NOMINAL_AIRSPEED;
/// Default internal RK4 step (`integration.step`), s: the largest step whose design model stays
/// within 0.1 mm of a 0.5 ms reference over the paper's flight at 5 Hz, approach and envelope
/// included (4 RK4 steps per 0.2 s link step; 0.1 s gives 0.19 mm, 0.2 s 3.7 mm, against a
/// design-model error of 8 mm). The study: `cargo run --release --example integration_step`,
/// docs/integration-step.md; asserted in tests/closed_loop.rs.
pub const DEFAULT_STEP: f64 = 0.05;
/// Time constant of the low-pass filter on finite-difference velocity estimates, s.
pub const VELOCITY_FILTER_TIME_CONSTANT: f64 = 0.5;

/// The wind the design model flies in: the horizontal part (w_n, w_e, 0) of the estimate w_c.
///
/// The commands are ŷ = (V̂_a, χ̂, −p̂_d). Horizontal wind must be in the model: it decides which
/// *airspeed* and heading give the reference's ground velocity, and χ̂. Vertical air motion
/// decides none of the three: the autopilot holds the commanded altitude against it with its
/// own altitude loop (it measures altitude, not climb through the air), so a w_d in η̂' only
/// makes the design model fly a different γ̂ that is never commanded — and spend its thrust
/// envelope on it. Measured (light Dryden turbulence, seed 2, t ≈ 235 s): the 2 s low-pass of
/// the gust reached w_d = −1.9 m/s (an updraft); to hold its altitude the model had to sink
/// through the air at 1.9 m/s at V̂_a ≈ 12 m/s, γ̂ ≈ −9°, where idle thrust sinks only
/// V D/(m g) ≈ 0.8 m/s, so its thrust sat at 0 for 20 s, V̂_a rose to 16 m/s and η̂ ran 35 m
/// ahead of η_d, with the commanded airspeed taking the aircraft along. With the horizontal
/// wind only, ‖η̂ − η_d‖ stays below 3 m in the same flight; the aircraft's own reaction to the
/// updraft is the autopilot's job ([`crate::plant::autopilot::AltitudeHold::speed_protection`]
/// on the simulated plant) and shows up in Theorem 1 as part of the bounded disturbance N.
/// In a steady downdraft this costs ≈ 0.1–0.3 m of tracking (w_d = +1 to +1.5 m/s); in a
/// steady updraft it helps (w_d = −1 m/s: 20.3 m → 9.8 m).
pub fn horizontal(wind: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(wind[0], wind[1], 0.0)
}

/// One sample of the UAV as the controller receives it (NED, m, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// η.
    pub position: Vector3<f64>,
    /// η' (ground velocity).
    pub velocity: Vector3<f64>,
    /// w_c (wind estimate); the design model uses its horizontal part (see [`horizontal`]).
    pub wind: Vector3<f64>,
}

/// What the controller reports at its current time.
#[derive(Debug, Clone, Copy)]
pub struct ControllerOutputs {
    /// V̂_a, m/s.
    pub command_airspeed: f64,
    /// χ̂ = atan2(V̂_a sinψ̂ cosγ̂ + w_e, V̂_a cosψ̂ cosγ̂ + w_n), rad.
    pub command_course: f64,
    /// −p̂_d, m.
    pub command_altitude: f64,
    /// η_d(t): the paper's orbit (not the blended reference), m.
    pub reference: Vector3<f64>,
    /// η̂, m.
    pub model_position: Vector3<f64>,
    /// η̂' = f1(ξ̂) + w_c + δ, m/s.
    pub model_velocity: Vector3<f64>,
    /// V̂_a, m/s.
    pub model_airspeed: f64,
    /// γ̂, rad.
    pub model_flight_path_angle: f64,
    /// ψ̂, rad in (−π, π].
    pub model_heading: f64,
    /// φ̂, rad.
    pub model_roll: f64,
    /// ‖η − η_d‖, m.
    pub error_tracking: f64,
    /// ‖η̂ − η_d‖, m.
    pub error_model: f64,
    /// ‖η − η̂‖, m.
    pub error_observer: f64,
    /// V3 of eq. (11) with respect to the tracked (blended) reference.
    pub lyapunov: f64,
    /// True if any envelope limit or guard acted now or during the last step.
    pub saturated: bool,
    /// Which limits acted (see [`Saturation::names`]).
    pub saturation: Saturation,
    /// û1 = thrust, N.
    pub thrust: f64,
    /// û2 = load factor, 1.
    pub load_factor: f64,
    /// û3 = roll rate, rad/s.
    pub roll_rate: f64,
    /// (T_V, T_χ, T_h) the commands are led with now (told, or estimated), s.
    pub time_constants: Vector3<f64>,
    /// G_p of (C14) the altitude command is corrected with now (told, or estimated), m per m/s.
    pub airspeed_to_altitude_gain: f64,
}

/// Finite-difference velocity estimate (used with [`VelocitySource::FiniteDifference`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct VelocityEstimate {
    time: f64,
    position: Vector3<f64>,
    velocity: Vector3<f64>,
}

/// The trajectory-tracking controller of Theorem 1 for the fixed-wing UAV.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrackingController {
    config: ControllerConfig,
    started: bool,
    time: f64,
    state: ModelState,
    blend: Blend,
    estimate: VelocityEstimate,
    /// The measurement held over the last step (start: the start measurement).
    held: Held,
    /// Limits that acted during the last `advance`.
    step_saturation: Saturation,
    compensator: Compensator,
    /// The communication step h the master steps with (its first step), s; 0 until known.
    communication_step: f64,
}

impl TrackingController {
    /// A controller with a validated configuration; not started.
    pub fn new(config: &ControllerConfig) -> Result<Self, String> {
        config.validate()?;
        Ok(Self {
            config: config.clone(),
            started: false,
            time: 0.0,
            state: ModelState::default(),
            blend: Blend::default(),
            estimate: VelocityEstimate::default(),
            held: Held::default(),
            step_saturation: Saturation::NONE,
            compensator: Compensator::default(),
            communication_step: 0.0,
        })
    }

    /// Starts the design model at the measured position, with V̂_a, γ̂, ψ̂ from the measured
    /// velocity minus wind (level flight north at [`FALLBACK_AIRSPEED`] if that airspeed is
    /// below the envelope or unavailable), φ̂ = 0, and records the blend offsets.
    pub fn start(&mut self, time: f64, measured: &Measurement) {
        let time = if time.is_finite() { time } else { 0.0 };
        let (m, bad) = self.sanitize(measured);
        let env = self.config.envelope;
        let air = m.velocity - horizontal(&m.wind);
        let speed = air.norm();
        let use_measured = self.config.velocity_source == VelocitySource::Input
            && speed.is_finite()
            && speed >= env.min_airspeed;
        let xi = if use_measured {
            Vector3::new(
                speed,
                (-air[2] / speed).clamp(-1.0, 1.0).asin(),
                air[1].atan2(air[0]),
            )
        } else {
            Vector3::new(FALLBACK_AIRSPEED, 0.0, 0.0)
        };
        let model = self.model();
        let mut state = ModelState {
            position: m.position,
            xi,
            phi: 0.0,
        };
        let projected = model.project(&mut state.xi, &mut state.phi);
        let velocity = model.f1(&state.xi) + horizontal(&m.wind);
        let tau = self.latency();
        if tau > 0.0 {
            // The model runs τ ahead (C1): it starts where the aircraft will be when the first
            // command arrives, flying straight on its hold commands until then.
            state.position += velocity * tau;
        }
        let base = self.config.trajectory.at(time + tau);
        self.state = state;
        self.time = time;
        self.started = true;
        self.blend = Blend {
            start_time: time + tau,
            duration: self.config.blend_time,
            offset: state.position - base.position,
            velocity_offset: velocity - base.velocity,
        };
        self.estimate = VelocityEstimate {
            time,
            position: m.position,
            velocity,
        };
        self.held = self.hold(time, &m);
        self.step_saturation = bad | projected;
        let observed = Observed::new(time, &m.position, &m.velocity, &horizontal(&m.wind));
        let (at, compensator) = self.split();
        self.held.delayed_model = compensator.start(&at, observed, velocity);
    }

    /// Integrates the augmented design model over [time, time + duration] with the measurement
    /// held; starts first if not started. A duration that is not finite and positive, or needs
    /// more than [`crate::steps::MAX_SUBSTEPS`] internal steps, leaves the state unchanged.
    pub fn advance(&mut self, time: f64, duration: f64, measured: &Measurement) {
        if self.communication_step == 0.0 && duration.is_finite() && duration > 0.0 {
            let restart = self.started
                && self.time == self.held.time
                && self.config.compensation.hold == Hold::NextStep;
            self.communication_step = duration;
            if restart {
                // The first step tells h, and with it the latency the model runs ahead by.
                let held = self.held;
                let start = Measurement {
                    position: held.position,
                    velocity: held.velocity,
                    wind: held.wind,
                };
                self.start(self.time, &start);
            }
        }
        if !self.started {
            self.start(time, measured);
        }
        // Too many internal steps: refused (crate::steps); the FMU reports it before calling.
        if !(time.is_finite() && duration.is_finite() && duration > 0.0)
            || crate::steps::substep_count(duration, self.config.step) > crate::steps::MAX_SUBSTEPS
        {
            return;
        }
        let (m, mut saturation) = self.sanitize(measured);
        if self.config.velocity_source == VelocitySource::FiniteDifference {
            self.update_estimate(time, &m.position);
        }
        let (at, compensator) = self.split();
        let observe = || Observed::new(time, &m.position, &m.velocity, &horizontal(&m.wind));
        let (delayed_model, estimated) = compensator.measured(&at, time, observe);
        saturation |= estimated;
        let mut held = self.hold(time, &m);
        held.delayed_model = delayed_model;
        let n = crate::steps::substep_count(duration, self.config.step);
        let h = duration / n;
        let mut x = self.state;
        let now = self.at();
        let reference = now.ahead();
        // Count steps in integers so that t stays exact.
        for i in 0..(n as u64) {
            let t = time + i as f64 * h;
            let (next, s) = integrate_step(&now.model, now.gains, t, h, &x, &reference, &held);
            x = next;
            saturation |= s;
        }
        self.state = x;
        self.time = time + duration;
        self.held = held;
        self.step_saturation = saturation;
        let (at, compensator) = self.split();
        compensator.sent(&at);
    }

    /// τ, s ([`Compensation::tau`](super::Compensation::tau)): h is known once the first [`Self::advance`] tells it (it
    /// restarts the model then, so that it runs ahead by the whole τ; later steps keep that h).
    pub fn latency(&self) -> f64 {
        self.config.compensation.tau(self.communication_step)
    }

    /// Changes `link.hold` of a running controller (tests compare holds from one state).
    #[cfg(test)]
    pub(crate) fn set_hold_for_tests(&mut self, hold: Hold) {
        self.config.compensation.hold = hold;
    }

    /// The time constants the commands are led with now (told, or estimated), s.
    pub fn time_constants(&self) -> Vector3<f64> {
        self.compensator.time_constants(&self.config.compensation)
    }

    /// A warning raised since the last call, once per instance (for the master's logger).
    pub fn take_warning(&mut self) -> Option<super::compensation::Warning> {
        self.compensator.take_warning()
    }

    /// Outputs at the controller's current time.
    ///
    /// Only `error_tracking` and `error_observer` use `measured` (its position: direct
    /// feedthrough); everything else is a function of the controller state and of the
    /// measurement held over the last step (δ with η extrapolated to the current time, w_c in χ̂),
    /// so the commands have no direct feedthrough and cannot close an algebraic loop.
    pub fn outputs(&self, measured: &Measurement) -> ControllerOutputs {
        if !self.started {
            let mut started = self.clone();
            started.start(self.time, measured);
            return started.outputs(measured);
        }
        let (m, bad) = self.sanitize(measured);
        let at = self.at();
        let law = at.law();
        let x = &self.state;
        let (v, gam, psi) = (x.xi[0], x.xi[1], x.xi[2]);
        let (commands, cut) = self.compensator.commands(&at, &law);
        let eta_d = self.config.trajectory.at(self.time).position;
        // With a latency the model tracks η_d(t + τ) and the aircraft flies η̂(t − τ).
        let model_target = if at.latency > 0.0 {
            self.config.trajectory.at(self.time + at.latency).position
        } else {
            eta_d
        };
        let compared = self.compensator.flown_position(&at);
        let saturation = law.saturation | self.step_saturation | bad | cut;
        ControllerOutputs {
            command_airspeed: commands[0],
            command_course: commands[1],
            command_altitude: commands[2],
            reference: eta_d,
            model_position: x.position,
            model_velocity: law.position_dot,
            model_airspeed: v,
            model_flight_path_angle: gam,
            model_heading: psi,
            model_roll: x.phi,
            error_tracking: (m.position - eta_d).norm(),
            error_model: (x.position - model_target).norm(),
            error_observer: (m.position - compared).norm(),
            lyapunov: law.lyapunov,
            saturated: saturation.any(),
            saturation,
            thrust: law.inputs[0],
            load_factor: law.inputs[1],
            roll_rate: law.inputs[2],
            time_constants: self.time_constants(),
            airspeed_to_altitude_gain: self.compensator.coupling(&self.config.compensation).gain,
        }
    }

    /// The full law evaluation at the current time with the held measurement (diagnostics).
    pub fn law_output(&self) -> LawOutput {
        self.at().law()
    }

    /// The measurement held over the last step.
    pub fn held(&self) -> &Held {
        &self.held
    }

    /// The controller's current time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// True once [`Self::start`] ran.
    pub fn is_started(&self) -> bool {
        self.started
    }

    /// Checks a controller that did not come from [`Self::new`] (a deserialized FMU state): the
    /// configuration is valid and the design model, the blend and the held measurement are
    /// finite, with a positive airspeed.
    pub fn check_consistency(&self) -> Result<(), String> {
        self.config.validate()?;
        let (st, b, e, h) = (&self.state, &self.blend, &self.estimate, &self.held);
        let vectors = [
            st.position,
            st.xi,
            b.offset,
            b.velocity_offset,
            e.position,
            e.velocity,
            h.position,
            h.velocity,
            h.wind,
        ];
        let scalars = [
            st.phi,
            self.time,
            b.start_time,
            b.duration,
            e.time,
            h.time,
            self.communication_step,
        ];
        let finite = vectors
            .iter()
            .flat_map(|v| v.iter())
            .chain(&scalars)
            .all(|x| x.is_finite());
        if !finite || st.xi.x <= 0.0 || self.communication_step < 0.0 {
            return Err(format!(
                "design-model state is not finite or not physical: {st:?}"
            ));
        }
        if !self.compensator.is_consistent(h) {
            return Err("latency/lag compensation state is not finite or not ordered".into());
        }
        Ok(())
    }

    /// With `trajectory.kind = "input"`: the reference sample (η_d and its derivatives) taken
    /// at `time`, held as its Taylor polynomial until the next one. Ignored for other kinds.
    pub fn hold_trajectory_input(&mut self, time: f64, sample: &RefPoint) {
        if let Trajectory::Input(hold) = &mut self.config.trajectory {
            *hold = InputHold::new(time, sample);
        }
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The design-model state (η̂, ξ̂, φ̂).
    pub fn state(&self) -> &ModelState {
        &self.state
    }

    /// The tracked reference η_r(t) (η_d with the initial offset faded out) and its derivatives.
    pub fn tracked_reference(&self, t: f64) -> RefPoint {
        self.at().tracked(t)
    }

    /// The velocity estimate in use with [`VelocitySource::FiniteDifference`], m/s.
    pub fn estimated_velocity(&self) -> Vector3<f64> {
        self.estimate.velocity
    }

    fn model(&self) -> FixedWingUav {
        FixedWingUav::new(self.config.airframe, self.config.envelope)
    }

    /// The controller now, as the compensation reads it.
    fn at(&self) -> At<'_, Blended<'_, Trajectory>> {
        let (c, b, s, h) = (&self.config, &self.blend, &self.state, &self.held);
        at(c, b, s, h, self.time, self.communication_step)
    }

    /// [`Self::at`] beside the compensator, for the pipeline's calls that change it.
    fn split(&mut self) -> (At<'_, Blended<'_, Trajectory>>, &mut Compensator) {
        let (c, b, s, h) = (&self.config, &self.blend, &self.state, &self.held);
        let now = at(c, b, s, h, self.time, self.communication_step);
        (now, &mut self.compensator)
    }

    fn hold(&self, time: f64, m: &Measurement) -> Held {
        let velocity = match self.config.velocity_source {
            VelocitySource::Input => m.velocity,
            VelocitySource::FiniteDifference => self.estimate.velocity,
        };
        Held {
            time,
            position: m.position,
            velocity,
            wind: horizontal(&m.wind),
            delayed_model: None,
        }
    }

    /// Replaces non-finite measurements: position → η̂ (δ = 0), velocity → η̂' without δ,
    /// wind → 0; reported as [`Saturation::INVALID_INPUT`].
    fn sanitize(&self, measured: &Measurement) -> (Measurement, Saturation) {
        let finite = |v: &Vector3<f64>| v.iter().all(|c| c.is_finite() && c.abs() < 1e12);
        let mut m = *measured;
        let mut bad = Saturation::NONE;
        if !finite(&m.wind) {
            m.wind = Vector3::zeros();
            bad |= Saturation::INVALID_INPUT;
        }
        if !finite(&m.position) {
            m.position = if self.started {
                self.state.position
            } else {
                Vector3::zeros()
            };
            bad |= Saturation::INVALID_INPUT;
        }
        if !finite(&m.velocity) {
            m.velocity = if self.started {
                self.model().f1(&self.state.xi) + horizontal(&m.wind)
            } else {
                Vector3::new(FALLBACK_AIRSPEED, 0.0, 0.0) + horizontal(&m.wind)
            };
            bad |= Saturation::INVALID_INPUT;
        }
        (m, bad)
    }

    fn update_estimate(&mut self, time: f64, position: &Vector3<f64>) {
        let e = &mut self.estimate;
        let dt = time - e.time;
        if dt > 1e-9 {
            let raw = (position - e.position) / dt;
            let a = dt / (VELOCITY_FILTER_TIME_CONSTANT + dt);
            e.velocity += (raw - e.velocity) * a;
        }
        if dt.abs() > 1e-9 {
            e.time = time;
            e.position = *position;
        }
    }
}

/// The controller's parts the compensation reads ([`TrackingController::at`]).
fn at<'a>(
    config: &'a ControllerConfig,
    blend: &'a Blend,
    state: &'a ModelState,
    held: &'a Held,
    time: f64,
    communication_step: f64,
) -> At<'a, Blended<'a, Trajectory>> {
    At {
        config: &config.compensation,
        model: FixedWingUav::new(config.airframe, config.envelope),
        gains: &config.gains,
        time,
        latency: config.compensation.tau(communication_step),
        state,
        held,
        reference: Blended {
            base: &config.trajectory,
            blend,
        },
    }
}
