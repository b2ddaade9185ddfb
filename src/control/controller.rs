//! The flyable tracking controller: the augmented design model of Theorem 1 integrated with a
//! fixed-step RK4, its states sent to the autopilot as ŷ = (V̂_a, χ̂, −p̂_d) (Section III-A).
//!
//! Per communication step the measurement is held (η extrapolated linearly with the measured
//! velocity, see [`super::law`]); the internal step is at most [`ControllerConfig::step`]. The
//! controller is plain data (a waypoint spline is shared, not copied): cloning is the FMU state,
//! nothing allocates.

use super::compensation::{
    full_course_rate, lead, lead_rates, reference_accelerations, Ahead, Compensation, History,
    Hold, LagEstimator, Observed, Sample,
};
use super::design_model::{DesignModel, FixedWingUav};
use super::envelope::{Envelope, Saturation};
use super::law::{evaluate, integrate_step, DelayedModel, Gains, Held, LawOutput, ModelState};
use super::reference::{Blend, Blended, RefPoint, Reference};
use super::trajectory::{InputHold, Trajectory};
use crate::airframe::Airframe;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Airspeed the design model starts at when the measured airspeed is unusable, m/s.
pub const FALLBACK_AIRSPEED: f64 = 15.0;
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

/// Where δ' = ℓ(η' − η̂') gets the UAV's ground velocity η' from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum VelocitySource {
    /// The measured ground-velocity input (`velocity.*`).
    #[default]
    Input,
    /// Finite differences of successive sampled positions, low-pass filtered with
    /// [`VELOCITY_FILTER_TIME_CONSTANT`] (for plants that give no velocity; the velocity input
    /// is then ignored, also at start).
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
    /// Checks every parameter; the message names the FMU parameter.
    pub fn validate(&self) -> Result<(), String> {
        self.gains.validate()?;
        self.trajectory.validate()?;
        self.airframe.validate()?;
        self.envelope.validate()?;
        self.compensation.validate()?;
        if !(self.blend_time.is_finite() && self.blend_time >= 0.0) {
            return Err(format!(
                "trajectory.blendTime must be >= 0, got {}",
                self.blend_time
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= 1.0) {
            return Err(format!(
                "integration.step must be in (0, 1], got {}",
                self.step
            ));
        }
        Ok(())
    }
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
}

/// Warnings a controller reports once per instance (bit set).
const WARN_COMPENSATION_CUT: u8 = 1 << 0;
const WARN_DELAY_MARGIN: u8 = 1 << 1;
const WARN_ESTIMATE_CLIPPED: u8 = 1 << 2;
const WARNINGS: [(u8, &str); 3] = [
    (
        WARN_COMPENSATION_CUT,
        "a latency/autopilot-lag compensation hit a limit (airspeed envelope, course lead of \
         90 deg or the altitude lead's climb limit): the commands are not fully led and \
         'saturated' is true while it lasts",
    ),
    (
        WARN_DELAY_MARGIN,
        "ell * link.latency > 1/e: the observer bound N/ell of Theorem 1 no longer holds with \
         this latency (the error loop oscillates; unstable at pi/2), see \
         docs/autopilot-compensation.md (C4)",
    ),
    (
        WARN_ESTIMATE_CLIPPED,
        "autopilot.estimateLag: a fitted channel time constant exceeds 30 s and is clipped \
         (the commands are led with 30 s; 'saturated' is true while it lasts): the lag model \
         does not fit this autopilot, see docs/autopilot-compensation.md section 3",
    ),
];

/// What the controller keeps for latency and lag compensation (all unused at the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Compensator {
    /// (η̂, η̂′) and the commands sent at past communication points, for η̂(t − τ) and the
    /// estimator.
    history: History,
    estimator: LagEstimator,
    /// Warnings raised and not yet reported, and those reported.
    pending: u8,
    reported: u8,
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
            && speed >= env.airspeed_min;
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
        let comp = self.config.compensation;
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
        let c = &mut self.compensator;
        let reported = c.reported;
        *c = Compensator::default();
        c.reported = reported;
        if comp.needs_history() {
            c.history = History::new(tau);
            c.estimator = LagEstimator::new(&comp.time_constants());
            c.estimator.restart(Observed::new(
                time,
                &m.position,
                &m.velocity,
                &horizontal(&m.wind),
            ));
            // Until the first command arrives the aircraft flies straight (f1 + w, no δ).
            self.record(Some(velocity));
            if tau > 0.0 {
                self.held.delayed_model = self.delayed_model(time);
            }
        }
        if self.config.gains.ell * tau > (-1.0f64).exp() {
            self.compensator.pending |= WARN_DELAY_MARGIN;
        }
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
        let comp = self.config.compensation;
        if comp.estimate_lag {
            // The step that just ended was flown on the commands sent τ before its middle (with
            // a hold over the same step: the commands sent at its end, τ before).
            let previous = self.held.time;
            let flown = match comp.hold {
                Hold::SameStep => time,
                Hold::Off | Hold::NextStep => 0.5 * (previous + time),
            };
            let (command, model_rate) = self
                .compensator
                .history
                .linear(flown - self.latency())
                .unwrap_or_default();
            let now = Observed::new(time, &m.position, &m.velocity, &horizontal(&m.wind));
            self.compensator.estimator.update(
                now,
                &command,
                &model_rate,
                comp.heading_rate_airspeed(),
                comp.lag_fit,
            );
            if self.compensator.estimator.clipped.iter().any(|&c| c) {
                saturation.set_if(true, Saturation::COMPENSATION);
                self.compensator.pending |= WARN_ESTIMATE_CLIPPED;
            }
        }
        let mut held = self.hold(time, &m);
        if self.latency() > 0.0 {
            held.delayed_model = self.delayed_model(time);
        }
        let model = self.model();
        let gains = self.config.gains;
        let n = crate::steps::substep_count(duration, self.config.step);
        let h = duration / n;
        let mut x = self.state;
        let blend = self.blend;
        let blended = Blended {
            base: &self.config.trajectory,
            blend: &blend,
        };
        let reference = Ahead {
            base: &blended,
            by: self.latency(),
        };
        // Count steps in integers so that t stays exact.
        for i in 0..(n as u64) {
            let t = time + i as f64 * h;
            let (next, s) = integrate_step(&model, &gains, t, h, &x, &reference, &held);
            x = next;
            saturation |= s;
        }
        self.state = x;
        self.time = time + duration;
        self.held = held;
        self.step_saturation = saturation;
        if comp.needs_history() {
            self.record(None);
        } else if self.leads() {
            // Only to see whether a lead is cut (the outputs lead the commands again).
            let (_, cut) = self.commands(&self.law_output());
            if cut.any() {
                self.compensator.pending |= WARN_COMPENSATION_CUT;
            }
        }
    }

    /// η̂(t − τ), η̂′(t − τ) from the history (C2).
    fn delayed_model(&self, t: f64) -> Option<DelayedModel> {
        let (position, velocity) = self.compensator.history.hermite(t - self.latency())?;
        Some(DelayedModel { position, velocity })
    }

    /// Stores the design model's position and velocity η̂′ now (`velocity`, or the law's) and
    /// the commands sent now (the course unwrapped against the previous one); raises the
    /// warning if a lead was cut.
    fn record(&mut self, velocity: Option<Vector3<f64>>) {
        let law = self.law_output();
        let lags = self.time_constants();
        let estimating = self.config.compensation.estimate_lag;
        let model_rate = if estimating || self.leads() {
            self.lead_rates(&law)
        } else {
            Vector3::zeros()
        };
        let (mut commands, cut) = if !self.leads() {
            (self.plain_commands(&law), Saturation::NONE)
        } else {
            self.led_commands(&law, &model_rate, &lags)
        };
        commands[2] += self.altitude_feedback();
        if let Some(last) = self.compensator.history.newest() {
            commands[1] = last.command[1] + crate::angle::wrap_angle(commands[1] - last.command[1]);
        }
        self.compensator.history.push(Sample {
            time: self.time,
            value: self.state.position,
            rate: velocity.unwrap_or(law.position_dot),
            command: commands,
            model_rate,
        });
        if cut.any() {
            self.compensator.pending |= WARN_COMPENSATION_CUT;
        }
    }

    /// τ: how far the design model runs ahead and the observer looks back, s — the told
    /// `link.latency`, plus h/2 with a hold over the coming step (`link.hold = nextStep`,
    /// docs (C8)) once the first [`Self::advance`] has told h (it restarts the model then, so
    /// that the model runs ahead by the whole τ from the start; later steps keep that h).
    pub fn latency(&self) -> f64 {
        let comp = &self.config.compensation;
        match comp.hold {
            Hold::NextStep => comp.latency + 0.5 * self.communication_step,
            Hold::Off | Hold::SameStep => comp.latency,
        }
    }

    /// Changes `link.hold` of a running controller (tests compare holds from one state).
    #[cfg(test)]
    pub(crate) fn set_hold_for_tests(&mut self, hold: Hold) {
        self.config.compensation.hold = hold;
    }

    /// The time constants the commands are led with now (told, or estimated), s.
    pub fn time_constants(&self) -> Vector3<f64> {
        let comp = &self.config.compensation;
        if comp.estimate_lag {
            self.compensator.estimator.time_constants()
        } else {
            comp.time_constants()
        }
    }

    /// True if any command is led (a time constant, told or estimated, or a told T₂).
    fn leads(&self) -> bool {
        self.time_constants() != Vector3::zeros() || self.config.compensation.has_second_order()
    }

    /// The commands (V_c, χ_c, h_c) at the current time for a law evaluation `law` there, and
    /// whether a lead was cut.
    fn commands(&self, law: &LawOutput) -> (Vector3<f64>, Saturation) {
        let lags = self.time_constants();
        let (mut c, s) = if !self.leads() {
            (self.plain_commands(law), Saturation::NONE)
        } else {
            self.led_commands(law, &self.lead_rates(law), &lags)
        };
        c[2] += self.altitude_feedback();
        (c, s)
    }

    /// The altitude command's outer loop (C12), k (ĥ(t − τ) − h(t)) with h the held
    /// measurement extrapolated to now and ĥ(t − τ) the design model as the aircraft flies it
    /// (τ = 0: now); 0 with k = 0 (`autopilot.altitudeFeedback`).
    fn altitude_feedback(&self) -> f64 {
        let k = self.config.compensation.altitude_feedback;
        if k == 0.0 {
            return 0.0;
        }
        let h = &self.held;
        let measured = -(h.position[2] + h.velocity[2] * (self.time - h.time));
        let model = if self.latency() > 0.0 {
            self.delayed_model(self.time)
                .map_or(self.state.position[2], |d| d.position[2])
        } else {
            self.state.position[2]
        };
        k * (-model - measured)
    }

    /// The unled commands (V̂_a, χ̂, ĥ); with a hold over the step just taken, at its middle:
    /// ŷ − (h/2) ŷ′ with the full rates ŷ′ (C9).
    fn plain_commands(&self, law: &LawOutput) -> Vector3<f64> {
        let x = &self.state;
        let (v, gam, psi) = (x.xi[0], x.xi[1], x.xi[2]);
        let w = self.held.wind;
        let course = (v * psi.sin() * gam.cos() + w[1]).atan2(v * psi.cos() * gam.cos() + w[0]);
        let plain = Vector3::new(v, course, -x.position[2]);
        let h = self.time - self.held.time;
        if self.config.compensation.hold != Hold::SameStep || h.is_nan() || h <= 0.0 {
            return plain;
        }
        let rates = Vector3::new(
            law.xi_dot[0],
            full_course_rate(&self.model(), x, law, &w),
            -law.position_dot[2],
        );
        let mut shifted = plain - 0.5 * h * rates;
        // The model's airspeed at mid-step was inside the envelope; its first-order estimate
        // can step past it (JSBSim c172x: 55.01 m/s for 55): clamped, as the true value is.
        let env = &self.config.envelope;
        shifted[0] = shifted[0].clamp(env.airspeed_min, env.airspeed_max);
        shifted
    }

    /// The commands led with `lags` at the model rates `rates`, and whether a lead was cut.
    fn led_commands(
        &self,
        law: &LawOutput,
        rates: &Vector3<f64>,
        lags: &Vector3<f64>,
    ) -> (Vector3<f64>, Saturation) {
        let comp = &self.config.compensation;
        let accel = comp.has_second_order().then(|| self.lead_accelerations());
        lead(
            &self.config.envelope,
            &self.state,
            rates,
            &self.plain_commands(law),
            lags,
            accel.as_ref().map(|a| (&comp.second_order, a)),
        )
    }

    /// The second derivatives of the three commands on the tracked reference, y_r″ (airspeed
    /// m/s³, course rad/s², altitude m/s²), for the second-order lead (C11): the design model
    /// converges onto the reference (Lemma 1), so these are what its ŷ″ tends to, without the
    /// observer's δ″ = ℓ (η″ − η̂″) — the aircraft's own acceleration, which a lead T₂ ŷ″ would
    /// feed back into its command with the gain T₂ ℓ ([`reference_accelerations`]).
    fn lead_accelerations(&self) -> Vector3<f64> {
        reference_accelerations(&self.tracked_reference(self.time), &self.held.wind)
    }

    /// The design model's channel rates ŷ′ now ([`lead_rates`]).
    fn lead_rates(&self, law: &LawOutput) -> Vector3<f64> {
        lead_rates(
            &self.model(),
            &self.state,
            law,
            &self.held.wind,
            self.config.compensation.heading_rate_airspeed(),
        )
    }

    /// A warning raised since the last call, once per instance (for the master's logger).
    pub fn take_warning(&mut self) -> Option<&'static str> {
        let c = &mut self.compensator;
        let new = c.pending & !c.reported;
        c.pending = 0;
        let (flag, message) = WARNINGS.iter().find(|(flag, _)| new & flag != 0)?;
        c.reported |= flag;
        // Any other new warning stays pending for the next call.
        c.pending = new & !flag;
        Some(message)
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
        let law = self.law_output();
        let x = &self.state;
        let (v, gam, psi) = (x.xi[0], x.xi[1], x.xi[2]);
        let (commands, cut) = self.commands(&law);
        let tau = self.latency();
        let eta_d = self.config.trajectory.at(self.time).position;
        // With a latency the model tracks η_d(t + τ) and the aircraft flies η̂(t − τ).
        let (model_target, compared) = if tau > 0.0 {
            let delayed = self
                .delayed_model(self.time)
                .map_or(x.position, |d| d.position);
            (self.config.trajectory.at(self.time + tau).position, delayed)
        } else {
            (eta_d, x.position)
        };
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
        }
    }

    /// The full law evaluation at the current time with the held measurement (diagnostics).
    pub fn law_output(&self) -> LawOutput {
        evaluate(
            &self.model(),
            &self.config.gains,
            self.time,
            &self.state,
            &self.tracked_reference(self.time),
            &self.held,
        )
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
        let c = &self.compensator;
        let delayed_finite = h
            .delayed_model
            .is_none_or(|d| d.position.iter().chain(&d.velocity).all(|x| x.is_finite()));
        if !(delayed_finite && c.history.is_consistent() && c.estimator.is_consistent()) {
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
        let model_time = t + self.latency();
        self.blend
            .apply(model_time, self.config.trajectory.at(model_time))
    }

    /// The velocity estimate in use with [`VelocitySource::FiniteDifference`], m/s.
    pub fn estimated_velocity(&self) -> Vector3<f64> {
        self.estimate.velocity
    }

    fn model(&self) -> FixedWingUav {
        FixedWingUav::new(self.config.airframe, self.config.envelope)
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
