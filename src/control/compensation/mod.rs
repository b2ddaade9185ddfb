//! Link latency and autopilot lag, compensated inside the controller
//! (derivation: `docs/autopilot-compensation.md`, equations (C1)–(C14)).
//!
//! - latency τ: the design model runs τ ahead of the wall clock (it tracks η_r(t + τ), (C1)), and
//!   the observer compares η(t) with the model as it was τ ago, η̂(t − τ), read from a
//!   fixed-capacity [`History`] ((C2), (C3); [`history`]);
//! - first-order autopilot channels: each command is led by the exact inverse of its lag,
//!   y_c = ŷ + T ŷ′ with ŷ′ from the design model ((C5); for a heading-rate course hold
//!   χ_c = χ̂ + T ψ̂′, (C6)), to second order with T₂ ŷ″ (C11), see [`lead()`];
//! - the channel time constants can be estimated while flying ([`LagEstimator`], an
//!   instrumental-variable fit against the design model's own rates, (C7); [`estimator`]);
//! - an airspeed command's effect on the altitude, cancelled in the altitude command ((C14),
//!   [`cross`]);
//! - [`config`]: what the controller is told ([`Compensation`], [`Hold`], [`LagFit`]);
//! - [`Compensator`]: the whole pipeline, what the controller calls at its start, at both ends
//!   of a step and for its outputs.
//!
//! Everything here is plain `Copy` data: the FMU state stays a clone, nothing allocates.

pub mod config;
pub mod cross;
pub mod estimator;
pub mod history;
pub mod lead;

pub use config::{Compensation, Hold, LagFit};
pub use cross::{CrossCoupling, CrossEstimator, CrossState};
pub use estimator::{LagEstimator, Observed};
pub use history::{History, Sample};
pub use lead::{course_rate, full_course_rate, lead, lead_rates, reference_accelerations};

use super::design_model::FixedWingUav;
use super::envelope::Saturation;
use super::law::{evaluate, DelayedModel, Gains, Held, LawOutput, ModelState};
use super::reference::{RefPoint, Reference};
use cross::MAX_CROSS_CORRECTION;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Largest autopilot time constant, told or estimated, s.
pub const MAX_TIME_CONSTANT: f64 = 30.0;
/// Largest |T₂| of a second-order lead y_c = ŷ + T ŷ′ + T₂ ŷ″, s² (30 s squared).
pub const MAX_SECOND_ORDER: f64 = MAX_TIME_CONSTANT * MAX_TIME_CONSTANT;
/// Largest gain k of the altitude command's outer loop (`autopilot.altitudeFeedback`).
pub const MAX_ALTITUDE_FEEDBACK: f64 = 10.0;
/// Largest k_I of the altitude command's integral outer loop (`autopilot.altitudeIntegralGain`),
/// 1/s: a crossover near 0.1 rad/s, well below where a light aircraft's altitude hold rings.
pub const MAX_ALTITUDE_INTEGRAL_GAIN: f64 = 0.1;
/// Largest correction k_I ∫ (ĥ − h) dt of the integral outer loop, m: beyond it the integral
/// is held (anti-windup) and `saturated` reports it.
pub const MAX_ALTITUDE_INTEGRAL_CORRECTION: f64 = 50.0;
/// Samples kept by a [`History`].
pub const HISTORY_CAPACITY: usize = 16;
/// Largest course lead |χ_c − χ̂|, rad: beyond a quarter turn the autopilot's wrapped course
/// error would turn the aircraft the other way round.
pub const MAX_COURSE_LEAD: f64 = FRAC_PI_2;
/// Memory (time constant of the exponential forgetting) of the lag estimator, s.
pub const ESTIMATOR_MEMORY: f64 = 60.0;
/// Flying time before the first estimate is used, s.
pub const ESTIMATOR_SETTLING: f64 = 20.0;
/// Smallest RMS channel rate y′ per channel (airspeed m/s², course rad/s, altitude m/s) over
/// the estimator's memory for an estimate to be formed: below, the data cannot tell the lag
/// (the lag is seen only while the channel moves).
pub const ESTIMATOR_MIN_EXCITATION: [f64; 3] = [0.02, 0.005, 0.05];
/// Smallest ratio of an estimate to its standard error for it to be used: a lag the fit cannot
/// tell from 0 is not led.
pub const ESTIMATOR_MIN_CONFIDENCE: f64 = 3.0;
/// Smallest correlation Σrz/√(Σr² Σz²) of the measured channel rate r with the design model's
/// z for the instrumental fit: below, the aircraft does not follow the model's rate closely
/// enough for z to be an instrument (and |T̂| ≤ RMS(x)/(ρ RMS(r)) loosens).
pub const ESTIMATOR_MIN_CORRELATION: f64 = 0.3;

/// Default airspeed at which a heading-rate course time constant is given, m/s.
pub const COURSE_REFERENCE_AIRSPEED: f64 = crate::airframe::NOMINAL_AIRSPEED;

/// A reference evaluated τ ahead: η_r(t + τ) (C1).
pub struct Ahead<'a, R: Reference> {
    /// The reference in model time.
    pub base: &'a R,
    /// τ, s.
    pub by: f64,
}

impl<R: Reference> Reference for Ahead<'_, R> {
    fn at(&self, t: f64) -> RefPoint {
        self.base.at(t + self.by)
    }
}

/// The controller at one instant, as the compensation reads it.
pub struct At<'a, R: Reference> {
    /// What the controller is told.
    pub config: &'a Compensation,
    /// The design model (its envelope bounds the leads).
    pub model: FixedWingUav,
    /// k1, k2, k3, ℓ of the law.
    pub gains: &'a Gains,
    /// t, s.
    pub time: f64,
    /// τ, s ([`Compensation::tau`]).
    pub latency: f64,
    /// (η̂, ξ̂, φ̂) at t.
    pub state: &'a ModelState,
    /// The measurement held over the last step.
    pub held: &'a Held,
    /// η_r in model time (η_d with the initial offset faded out).
    pub reference: R,
}

impl<R: Reference> At<'_, R> {
    /// The tracked reference, τ ahead: η_r(t + τ) (C1).
    pub fn ahead(&self) -> Ahead<'_, R> {
        Ahead {
            base: &self.reference,
            by: self.latency,
        }
    }

    /// η_r(t + τ) and its derivatives.
    pub fn tracked(&self, t: f64) -> RefPoint {
        self.ahead().at(t)
    }

    /// The law's evaluation now with the held measurement.
    pub fn law(&self) -> LawOutput {
        evaluate(
            &self.model,
            self.gains,
            self.time,
            self.state,
            &self.tracked(self.time),
            self.held,
        )
    }
}

/// Warnings a controller reports once per instance (bit set).
const WARN_COMPENSATION_CUT: u8 = 1 << 0;
const WARN_DELAY_MARGIN: u8 = 1 << 1;
const WARN_ESTIMATE_CLIPPED: u8 = 1 << 2;
const WARNINGS: [(u8, Warning); 3] = [
    (WARN_COMPENSATION_CUT, Warning::CompensationCut),
    (WARN_DELAY_MARGIN, Warning::DelayMargin),
    (WARN_ESTIMATE_CLIPPED, Warning::EstimateClipped),
];

/// What the compensation warns of, once per instance; the FMU adapter says it in its
/// variables' names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Warning {
    /// A lead hit a limit (airspeed envelope, the course lead's 90°, the altitude lead's climb
    /// limit): the commands are not fully led while it lasts.
    CompensationCut,
    /// ℓ τ > 1/e: the observer bound N/ℓ of Theorem 1 no longer holds with this latency.
    DelayMargin,
    /// The estimator fitted a channel time constant over 30 s, and it is clipped.
    EstimateClipped,
}

/// The latency and lag compensation of one controller: what it keeps (all unused at the
/// defaults) and the whole pipeline. The controller calls it at its start ([`Self::start`]),
/// at both ends of each step ([`Self::measured`] before integrating, [`Self::sent`] after)
/// and for its outputs ([`Self::commands`], [`Self::delayed_model`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Compensator {
    /// (η̂, η̂′) and the commands sent at past communication points, for η̂(t − τ) and the
    /// estimator.
    history: History,
    estimator: LagEstimator,
    /// ∫ (ĥ(t − τ) − h) dt of the integral outer loop (C13), m s; k_I times it stays within
    /// ±[`MAX_ALTITUDE_INTEGRAL_CORRECTION`].
    altitude_integral: f64,
    /// C(s)'s state, driven by the airspeed commands sent (C14).
    #[serde(default)]
    cross: CrossState,
    /// G_p of (C14) estimated online (with `estimateLag` and no told gain).
    #[serde(default)]
    coupling: CrossEstimator,
    /// Warnings raised and not yet reported, and those reported.
    pending: u8,
    reported: u8,
}

impl Compensator {
    /// Starts afresh at `at` (warnings reported stay reported): a history reaching back τ, the
    /// estimator from the told lags at `observed`, and a first sample with the model flying
    /// `velocity` (until the first command arrives the aircraft flies straight: f1 + w, no δ).
    /// Returns η̂(t − τ) for the held measurement.
    pub fn start<R: Reference>(
        &mut self,
        at: &At<R>,
        observed: Observed,
        velocity: Vector3<f64>,
    ) -> Option<DelayedModel> {
        *self = Self {
            reported: self.reported,
            ..Self::default()
        };
        let comp = at.config;
        if comp.needs_history() {
            self.history = History::new(at.latency);
            self.estimator = LagEstimator::new(&comp.time_constants());
            self.estimator.restart(observed);
            self.record(at, Some(velocity), None);
        }
        if Self::drives_cross(comp) {
            let airspeed = self.commands(at, &at.law()).0[0];
            self.cross = CrossState::at_rest(&comp.airspeed_to_altitude, airspeed);
        }
        if at.gains.ell * at.latency > (-1.0f64).exp() {
            self.pending |= WARN_DELAY_MARGIN;
        }
        self.delayed_model(at.time, at.latency)
    }

    /// The step from the held measurement's time to `time` has been flown (`at` is the
    /// controller before its next step): the estimator fits the commands the aircraft flew
    /// during it against `observe()`, the aircraft at `time` (C7). Returns η̂(time − τ) for the
    /// next held measurement, and whether an estimate is clipped.
    pub fn measured<R: Reference>(
        &mut self,
        at: &At<R>,
        time: f64,
        observe: impl FnOnce() -> Observed,
    ) -> (Option<DelayedModel>, Saturation) {
        let comp = at.config;
        let mut saturation = Saturation::NONE;
        let observed = (comp.estimate_lag || comp.altitude_integral_gain > 0.0).then(observe);
        if let Some(o) = observed.filter(|_| comp.altitude_integral_gain > 0.0) {
            saturation |= self.integrate_altitude(at, time, o.altitude);
        }
        if let Some(o) = observed.filter(|_| comp.estimate_lag) {
            // Flown on the commands sent τ before the step's middle (with a hold over the same
            // step: τ before its end).
            let flown = match comp.hold {
                Hold::SameStep => time,
                Hold::Off | Hold::NextStep => 0.5 * (at.held.time + time),
            };
            let (command, model_rate) = self.history.linear(flown - at.latency).unwrap_or_default();
            let altitude = self.estimator.update(
                o,
                &command,
                &model_rate,
                comp.heading_rate_airspeed(),
                comp.lag_fit,
            );
            if let Some((lag, rate)) = altitude.filter(|_| Self::estimates_coupling(comp)) {
                // The altitude missed by what the sent command asked (its lag is fitted beside).
                let missed = lag - self.correction(comp).0;
                let unit = comp.airspeed_to_altitude.with_gain(1.0);
                let b = self.cross.correction(&unit);
                let (step, flown) = (time - at.held.time, self.estimator.flown());
                self.coupling.update(&unit, (missed, rate, b), step, flown);
            }
            if self.estimator.clipped.iter().any(|&c| c) {
                saturation.set_if(true, Saturation::COMPENSATION);
                self.pending |= WARN_ESTIMATE_CLIPPED;
            }
        }
        (self.delayed_model(time, at.latency), saturation)
    }

    /// The model has been integrated to `at`: records it and the commands sent now (with a
    /// history), or only whether a lead is cut (the outputs lead the commands again).
    pub fn sent<R: Reference>(&mut self, at: &At<R>) {
        let cross = &at.config.airspeed_to_altitude;
        let drives = Self::drives_cross(at.config);
        let leads = self.leads(at.config);
        // The law at `at`, evaluated once for all that reads it (nothing at the defaults).
        let law = (drives || at.config.needs_history() || leads).then(|| at.law());
        if let Some(law) = law.filter(|_| drives) {
            // C(s) flies the airspeed command sent now over the step just integrated (the
            // Gauss–Seidel hold; with a hold over the coming step it is h early, a phase of
            // ω_n h, 0.01 rad at 0.05 rad/s and 5 Hz).
            let airspeed = self.commands(at, &law).0[0];
            self.cross.advance(cross, airspeed, at.time - at.held.time);
        }
        if at.config.needs_history() {
            self.record(at, None, law);
        } else if let Some(law) = law.filter(|_| leads) {
            let (_, cut) = self.commands(at, &law);
            if cut.any() {
                self.pending |= WARN_COMPENSATION_CUT;
            }
        }
    }

    /// Stores the design model's position and velocity η̂′ (`velocity`, or the law's) and the
    /// commands sent at `at` (the course unwrapped against the previous one), with `law` the
    /// law at `at` if already evaluated; raises the warning if a lead was cut.
    fn record<R: Reference>(
        &mut self,
        at: &At<R>,
        velocity: Option<Vector3<f64>>,
        law: Option<LawOutput>,
    ) {
        let law = law.unwrap_or_else(|| at.law());
        let model_rate = if at.config.estimate_lag || self.leads(at.config) {
            at.lead_rates(&law)
        } else {
            Vector3::zeros()
        };
        let (mut commands, cut) = self.commands_at(at, &law, &model_rate);
        if let Some(last) = self.history.newest() {
            commands[1] = last.command[1] + crate::angle::wrap_angle(commands[1] - last.command[1]);
        }
        self.history.push(Sample {
            time: at.time,
            value: at.state.position,
            rate: velocity.unwrap_or(law.position_dot),
            command: commands,
            model_rate,
        });
        if cut.any() {
            self.pending |= WARN_COMPENSATION_CUT;
        }
    }

    /// The commands (V_c, χ_c, h_c) at `at` for its law evaluation `law`, and whether a lead
    /// was cut.
    pub fn commands<R: Reference>(
        &self,
        at: &At<R>,
        law: &LawOutput,
    ) -> (Vector3<f64>, Saturation) {
        let rates = if self.leads(at.config) {
            at.lead_rates(law)
        } else {
            Vector3::zeros()
        };
        self.decoupled(at.config, self.commands_at(at, law, &rates))
    }

    /// [`Self::commands`] led at the model rates `rates` ([`lead_rates`]), plus the altitude
    /// command's outer loops (C12) and (C13): the commands the lag estimator compares the
    /// aircraft with (what the channels are asked once (C14) has removed the coupling).
    fn commands_at<R: Reference>(
        &self,
        at: &At<R>,
        law: &LawOutput,
        rates: &Vector3<f64>,
    ) -> (Vector3<f64>, Saturation) {
        let (mut c, s) = if self.leads(at.config) {
            at.led_commands(law, rates, &self.time_constants(at.config))
        } else {
            (at.plain_commands(law), Saturation::NONE)
        };
        c[2] +=
            self.altitude_feedback(at) + at.config.altitude_integral_gain * self.altitude_integral;
        (c, s)
    }

    /// The altitude command less the airspeed command's effect on the altitude, C(s) V_c (C14),
    /// the correction held within ±[`MAX_CROSS_CORRECTION`] (beyond, `COMPENSATION` is set).
    fn decoupled(
        &self,
        config: &Compensation,
        (mut c, mut s): (Vector3<f64>, Saturation),
    ) -> (Vector3<f64>, Saturation) {
        let (correction, cut) = self.correction(config);
        c[2] -= correction;
        s.set_if(cut, Saturation::COMPENSATION);
        (c, s)
    }

    /// C(s) V_c now within ±[`MAX_CROSS_CORRECTION`], m, and whether it was cut: with the told
    /// C, or with the estimated gain (0 until it is used).
    fn correction(&self, config: &Compensation) -> (f64, bool) {
        let cross = self.coupling(config);
        if !cross.is_active() {
            return (0.0, false);
        }
        let correction = self.cross.correction(&cross);
        (
            correction.clamp(-MAX_CROSS_CORRECTION, MAX_CROSS_CORRECTION),
            correction.abs() > MAX_CROSS_CORRECTION,
        )
    }

    /// C(s) of (C14) in use: the told one, or with `estimateLag` the told band-pass with the
    /// estimated gain.
    pub fn coupling(&self, config: &Compensation) -> CrossCoupling {
        let told = config.airspeed_to_altitude;
        if Self::estimates_coupling(config) {
            told.with_gain(self.coupling.gain)
        } else {
            told
        }
    }

    /// True if C(s)'s state follows the airspeed commands: (C14) told, or estimated.
    fn drives_cross(config: &Compensation) -> bool {
        config.airspeed_to_altitude.is_active() || Self::estimates_coupling(config)
    }

    /// True if G_p of (C14) is estimated (with the lags, and not told).
    fn estimates_coupling(config: &Compensation) -> bool {
        config.estimate_lag && config.estimate_coupling && !config.airspeed_to_altitude.is_active()
    }

    /// The altitude command's outer loop (C12), k (ĥ(t − τ) − h(t)) with h the held
    /// measurement extrapolated to now and ĥ(t − τ) the design model as the aircraft flies it
    /// (τ = 0: now); 0 with k = 0 (`autopilot.altitudeFeedback`).
    fn altitude_feedback<R: Reference>(&self, at: &At<R>) -> f64 {
        let k = at.config.altitude_feedback;
        if k == 0.0 {
            return 0.0;
        }
        let h = at.held;
        let measured = -(h.position[2] + h.velocity[2] * (at.time - h.time));
        k * (-self.flown_position(at)[2] - measured)
    }

    /// The integral outer loop (C13) over the step just flown, from the held measurement's
    /// time to `time` where the aircraft is at `altitude`: ∫ += (ĥ(time − τ) − h) Δt, held
    /// within the correction limit (then `COMPENSATION` is reported saturated).
    fn integrate_altitude<R: Reference>(
        &mut self,
        at: &At<R>,
        time: f64,
        altitude: f64,
    ) -> Saturation {
        let model = self
            .delayed_model(time, at.latency)
            .map_or(at.state.position, |d| d.position);
        let step = (time - at.held.time).max(0.0);
        let limit = MAX_ALTITUDE_INTEGRAL_CORRECTION / at.config.altitude_integral_gain;
        let integral = self.altitude_integral + (-model[2] - altitude) * step;
        self.altitude_integral = integral.clamp(-limit, limit);
        let mut saturation = Saturation::NONE;
        saturation.set_if(integral.abs() > limit, Saturation::COMPENSATION);
        saturation
    }

    /// The design model as the aircraft flies it now: η̂(t − τ), or η̂ without a latency.
    pub fn flown_position<R: Reference>(&self, at: &At<R>) -> Vector3<f64> {
        self.delayed_model(at.time, at.latency)
            .map_or(at.state.position, |d| d.position)
    }

    /// η̂(t − τ), η̂′(t − τ) from the history (C2); `None` without a latency τ.
    pub fn delayed_model(&self, t: f64, latency: f64) -> Option<DelayedModel> {
        if latency <= 0.0 {
            return None;
        }
        let (position, velocity) = self.history.hermite(t - latency)?;
        Some(DelayedModel { position, velocity })
    }

    /// The time constants the commands are led with now (told, or estimated), s.
    pub fn time_constants(&self, comp: &Compensation) -> Vector3<f64> {
        if comp.estimate_lag {
            self.estimator.time_constants()
        } else {
            comp.time_constants()
        }
    }

    /// True if any command is led (a time constant, told or estimated, or a told T₂).
    fn leads(&self, comp: &Compensation) -> bool {
        self.time_constants(comp) != Vector3::zeros() || comp.has_second_order()
    }

    /// A warning raised since the last call, once per instance (for the master's logger).
    pub fn take_warning(&mut self) -> Option<Warning> {
        let new = self.pending & !self.reported;
        self.pending = 0;
        let (flag, message) = WARNINGS.iter().find(|(flag, _)| new & flag != 0)?;
        self.reported |= flag;
        // Any other new warning stays pending for the next call.
        self.pending = new & !flag;
        Some(*message)
    }

    /// True if the history, the estimator and η̂(t − τ) in the `held` measurement could have
    /// come from flying (a check for deserialized FMU states).
    pub fn is_consistent(&self, held: &Held) -> bool {
        let delayed_finite = held
            .delayed_model
            .is_none_or(|d| d.position.iter().chain(&d.velocity).all(|x| x.is_finite()));
        delayed_finite
            && self.altitude_integral.is_finite()
            && self.cross.is_finite()
            && self.coupling.is_consistent()
            && self.history.is_consistent()
            && self.estimator.is_consistent()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_names::Named;

    #[test]
    fn the_course_reference_airspeed_must_be_positive_and_at_most_1000() {
        for v in [0.0, -1.0, 1000.5, f64::NAN, f64::INFINITY] {
            let c = Compensation {
                course_reference_airspeed: v,
                ..Compensation::default()
            };
            assert!(c.validate().is_err(), "{v} accepted");
        }
        for v in [1e-3, 15.0, 1000.0] {
            let c = Compensation {
                course_reference_airspeed: v,
                ..Compensation::default()
            };
            assert!(c.validate().is_ok(), "{v} refused");
        }
    }

    #[test]
    fn every_hold_name_parses_to_its_own_hold_and_nothing_else_does() {
        let holds = [Hold::Off, Hold::NextStep, Hold::SameStep];
        for (name, hold) in Hold::NAMES.iter().zip(holds) {
            assert_eq!(Hold::parse(name), Some(hold), "{name}");
        }
        for other in ["", "Off", "nextstep", "same_step", "everyStep", " off"] {
            assert_eq!(Hold::parse(other), None, "{other:?}");
        }
        // Only a hold over the coming step adds a latency, so only it needs the histories.
        let told = |hold| Compensation {
            hold,
            ..Compensation::default()
        };
        assert!(told(Hold::NextStep).needs_history());
        assert!(!told(Hold::SameStep).needs_history() && !told(Hold::Off).needs_history());
    }

    #[test]
    fn validation_names_the_parameter() {
        assert_eq!(Compensation::default().validate(), Ok(()));
        let c = Compensation {
            latency: 5.5,
            ..Compensation::default()
        };
        assert!(c.validate().unwrap_err().n().contains("link.latency"));
        let c = Compensation {
            course_time_constant: f64::NAN,
            ..Compensation::default()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .n()
            .contains("autopilot.courseTimeConstant"));
        let c = Compensation {
            altitude_time_constant: -1.0,
            ..Compensation::default()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .n()
            .contains("autopilot.altitudeTimeConstant"));
    }

    /// The design model (banked for the turn) and the held measurement at `t` (1 m below it),
    /// on the paper's orbit in a 3 m/s wind.
    fn on_orbit(t: f64) -> (ModelState, Held) {
        let r = crate::control::InclinedOrbit::default().at(t);
        let wind = Vector3::new(0.0, 3.0, 0.0);
        let air = r.velocity - wind;
        let v = air.norm();
        // Banked for the orbit's turn, tan φ = V χ′/g.
        let (g, a) = (r.velocity, r.acceleration);
        let turn = (g[0] * a[1] - g[1] * a[0]) / (g[0] * g[0] + g[1] * g[1]);
        let state = ModelState {
            position: r.position,
            xi: Vector3::new(v, (-air[2] / v).asin(), air[1].atan2(air[0])),
            phi: (v * turn / crate::airframe::GRAVITY).atan(),
        };
        let held = Held {
            time: t,
            // The aircraft 1 m below the model.
            position: r.position + Vector3::new(0.0, 0.0, 1.0),
            velocity: r.velocity,
            wind,
            delayed_model: None,
        };
        (state, held)
    }

    /// The controller at `time` told `config`, its design model in `state` and `held` the
    /// measurement held over the last step.
    fn at<'a>(
        config: &'a Compensation,
        gains: &'a Gains,
        time: f64,
        state: &'a ModelState,
        held: &'a Held,
    ) -> At<'a, crate::control::InclinedOrbit> {
        At {
            config,
            model: FixedWingUav::new(
                crate::airframe::Airframe::ZAGI,
                crate::control::Envelope::default(),
            ),
            gains,
            time,
            latency: config.tau(0.2),
            state,
            held,
            reference: crate::control::InclinedOrbit::default(),
        }
    }

    fn observed(h: &Held) -> Observed {
        Observed::new(h.time, &h.position, &h.velocity, &h.wind)
    }

    /// Flies a compensator told `config` for 10 s of 0.2 s steps on the paper's orbit (the
    /// design model on the reference, the aircraft on the model), calling it as the controller
    /// does.
    fn flown(config: &Compensation) -> Compensator {
        let gains = Gains::default();
        let mut c = Compensator::default();
        let (state, mut held) = on_orbit(0.0);
        c.start(
            &at(config, &gains, 0.0, &state, &held),
            observed(&held),
            held.velocity,
        );
        for k in 0..50 {
            // As `TrackingController::advance(t, h)`: the step to t flown, the measurement at t
            // held, the model integrated to t + h, the commands sent.
            let t = k as f64 * 0.2;
            let (state, now) = on_orbit(t);
            c.measured(&at(config, &gains, t, &state, &held), t, || observed(&now));
            held = now;
            let (next, _) = on_orbit(t + 0.2);
            c.sent(&at(config, &gains, t + 0.2, &next, &held));
        }
        c
    }

    /// Everything the compensator keeps is unused at the defaults, and told a coupling C(s) of
    /// gain 0 (none, whatever its frequency and damping): flown, it is still the default one —
    /// no history, no fit, no integral, C(s) at rest, no warning.
    #[test]
    fn at_the_defaults_the_compensator_keeps_nothing() {
        assert_eq!(flown(&Compensation::default()), Compensator::default());
        let zero_gain = Compensation {
            airspeed_to_altitude: CrossCoupling {
                gain: 0.0,
                frequency: 0.2,
                damping: 0.3,
            },
            ..Compensation::default()
        };
        assert_eq!(flown(&zero_gain), Compensator::default());
        // Told a gain, C(s) runs.
        let coupled = Compensation {
            airspeed_to_altitude: CrossCoupling {
                gain: 5.0,
                ..zero_gain.airspeed_to_altitude
            },
            ..zero_gain
        };
        let c = flown(&coupled);
        // Told a gain, C(s) is driven by the airspeed commands (which swing in the wind): its
        // correction is no longer the 0 of its rest state.
        let correction = c.cross.correction(&coupled.airspeed_to_altitude);
        assert!(correction != 0.0 && correction.is_finite(), "{correction}");
        // Estimating alone keeps no altitude integral (k_I = 0: none).
        let estimating = Compensation {
            estimate_lag: true,
            ..Compensation::default()
        };
        assert_eq!(flown(&estimating).altitude_integral, 0.0);
    }

    /// ℓ τ > 1/e (the observer bound of Theorem 1 no longer holds with the latency): a start
    /// warns of the delay margin, once per instance — not again after a restart; at ℓ τ below
    /// 1/e it does not warn.
    #[test]
    fn the_delay_margin_is_warned_of_once_when_ell_tau_exceeds_one_over_e() {
        let gains = Gains {
            ell: 1.0,
            ..Gains::default()
        };
        let (state, held) = on_orbit(0.0);
        for (latency, warned) in [
            (0.3, false),
            (0.36, false),
            (0.37, true),
            (0.5, true),
            (3.0, true),
        ] {
            let config = Compensation {
                latency,
                ..Compensation::default()
            };
            let mut c = Compensator::default();
            let at = at(&config, &gains, 0.0, &state, &held);
            c.start(&at, observed(&held), held.velocity);
            let want = warned.then_some(Warning::DelayMargin);
            assert_eq!(c.take_warning(), want, "ℓτ = {latency}");
            assert_eq!(c.take_warning(), None);
            c.start(&at, observed(&held), held.velocity);
            assert_eq!(c.take_warning(), None, "ℓτ = {latency}, restarted");
        }
    }

    /// The three warnings are distinct: raised together, each is reported once, one per call
    /// (in the order of [`WARNINGS`]); raised again, none is reported again.
    #[test]
    fn each_warning_is_reported_once_one_per_call() {
        let mut c = Compensator::default();
        let all = WARN_COMPENSATION_CUT | WARN_DELAY_MARGIN | WARN_ESTIMATE_CLIPPED;
        c.pending = all;
        let reported: Vec<_> = std::iter::from_fn(|| c.take_warning()).collect();
        assert_eq!(
            reported,
            [
                Warning::CompensationCut,
                Warning::DelayMargin,
                Warning::EstimateClipped
            ]
        );
        c.pending = all;
        assert_eq!(c.take_warning(), None);
    }

    /// A course lead past its quarter turn (T_χ = 30 s on the orbit's turn) is cut, and the cut
    /// is warned of whether the compensator keeps a history (a latency) or not; a lead inside
    /// its limits is not.
    #[test]
    fn a_cut_lead_is_warned_of_with_or_without_a_history() {
        for latency in [0.0, 0.5] {
            let config = Compensation {
                latency,
                course_time_constant: 30.0,
                ..Compensation::default()
            };
            assert_eq!(config.needs_history(), latency > 0.0);
            let mut c = flown(&config);
            assert_eq!(
                c.take_warning(),
                Some(Warning::CompensationCut),
                "τ = {latency}"
            );
        }
        let within = Compensation {
            course_time_constant: 0.5,
            ..Compensation::default()
        };
        assert_eq!(flown(&within).take_warning(), None);
    }

    /// C(s) V_c is taken out of the altitude command as it is within ±[`MAX_CROSS_CORRECTION`]
    /// and nothing reported; beyond, the command moves by the limit only, with the sign of the
    /// correction, and `COMPENSATION` is reported.
    #[test]
    fn the_coupling_correction_is_cut_at_its_limit_and_reported() {
        let coupling = CrossCoupling {
            gain: 100.0,
            frequency: 0.1,
            damping: 0.5,
        };
        let config = Compensation {
            airspeed_to_altitude: coupling,
            ..Compensation::default()
        };
        let commands = (Vector3::new(15.0, 0.3, 100.0), Saturation::NONE);
        let mut seen = [false; 3];
        for (to, dt) in [(15.3, 1.0), (14.7, 1.0), (25.0, 3.0), (5.0, 3.0)] {
            let mut cross = CrossState::at_rest(&coupling, 15.0);
            cross.advance(&coupling, to, dt);
            let correction = cross.correction(&coupling);
            let c = Compensator {
                cross,
                ..Compensator::default()
            };
            let (got, s) = c.decoupled(&config, commands);
            assert_eq!((got[0], got[1]), (15.0, 0.3));
            if correction.abs() <= MAX_CROSS_CORRECTION {
                assert_eq!((got[2], s), (100.0 - correction, Saturation::NONE));
                seen[0] = true;
            } else {
                let cut = MAX_CROSS_CORRECTION.copysign(correction);
                assert_eq!((got[2], s), (100.0 - cut, Saturation::COMPENSATION));
                seen[if correction > 0.0 { 1 } else { 2 }] = true;
            }
        }
        assert_eq!(seen, [true; 3], "inside, above and below the limit");
    }

    /// A compensator flown with every part in use (a latency, estimation, the integral loop,
    /// C(s)) is consistent with η̂(t − τ) held, or none; a single non-finite number in η̂(t − τ),
    /// the integral or C(s), an impossible history sample or estimate, makes it inconsistent
    /// (a restored FMU state).
    #[test]
    fn a_compensator_that_flying_could_not_have_made_is_inconsistent() {
        let coupling = CrossCoupling {
            gain: 5.0,
            ..CrossCoupling::NONE
        };
        let config = Compensation {
            latency: 0.5,
            estimate_lag: true,
            altitude_integral_gain: 0.01,
            airspeed_to_altitude: coupling,
            ..Compensation::default()
        };
        let flown = flown(&config);
        let mut held = on_orbit(10.0).1;
        held.delayed_model = flown.delayed_model(10.0, config.tau(0.2));
        assert!(held.delayed_model.is_some());
        assert!(flown.is_consistent(&held));
        assert!(flown.is_consistent(&Held {
            delayed_model: None,
            ..held
        }));
        type Fault = fn(&mut Compensator, &mut Held);
        let faults: [(&str, Fault); 7] = [
            ("η̂(t − τ)", |_, h| {
                h.delayed_model.as_mut().unwrap().position[1] = f64::NAN
            }),
            ("η̂′(t − τ)", |_, h| {
                h.delayed_model.as_mut().unwrap().velocity[2] = f64::INFINITY
            }),
            ("the integral", |c, _| c.altitude_integral = f64::NAN),
            ("C(s)", |c, _| {
                c.cross = CrossState::at_rest(&CrossCoupling::NONE, f64::INFINITY)
            }),
            ("a history sample", |c, _| {
                let mut s = *c.history.newest().unwrap();
                s.time += 1.0;
                s.command[0] = f64::NAN;
                c.history.push(s);
            }),
            ("an estimate", |c, _| c.estimator.estimate[1] = -1.0),
            ("nothing", |_, _| ()),
        ];
        for (what, fault) in faults {
            let (mut c, mut h) = (flown, held);
            fault(&mut c, &mut h);
            assert_eq!(c.is_consistent(&h), what == "nothing", "{what}");
        }
    }

    /// (C12): the outer loop adds k (ĥ − h) with h the held measurement extrapolated along its
    /// climb rate to now (here 0.3 s after it, climbing at 2 m/s, 4 m below the model); 0 at
    /// k = 0.
    #[test]
    fn the_altitude_feedback_compares_the_model_with_the_measurement_extrapolated_to_now() {
        let gains = Gains::default();
        let (state, mut held) = on_orbit(10.0);
        held.time = 9.7;
        held.position[2] = state.position[2] + 4.0;
        held.velocity[2] = -2.0;
        let c = Compensator::default();
        let measured = -(held.position[2] - 2.0 * 0.3);
        for k in [0.0, 0.5, 2.0] {
            let config = Compensation {
                altitude_feedback: k,
                ..Compensation::default()
            };
            let at = at(&config, &gains, 10.0, &state, &held);
            let want = k * (-state.position[2] - measured);
            assert!((c.altitude_feedback(&at) - want).abs() < 1e-9, "k = {k}");
        }
    }

    /// (C13): over each step flown, from the held measurement's time to the new one, the
    /// integral grows by (ĥ − h) Δt exactly (here 3 m for 0.2 s, then −1 m for 0.5 s), and is
    /// held at ± the correction limit over k_I (reported) rather than beyond it.
    #[test]
    fn the_altitude_integral_adds_the_model_less_the_aircraft_times_the_step() {
        let gains = Gains::default();
        let config = Compensation {
            altitude_integral_gain: 0.01,
            ..Compensation::default()
        };
        let (state, mut held) = on_orbit(10.0);
        let model_altitude = -state.position[2];
        let mut c = Compensator::default();
        held.time = 9.8;
        let s = c.integrate_altitude(
            &at(&config, &gains, 9.8, &state, &held),
            10.0,
            model_altitude - 3.0,
        );
        assert_eq!(s, Saturation::NONE);
        assert!(
            (c.altitude_integral - 0.6).abs() < 1e-12,
            "{}",
            c.altitude_integral
        );
        held.time = 10.0;
        c.integrate_altitude(
            &at(&config, &gains, 10.0, &state, &held),
            10.5,
            model_altitude + 1.0,
        );
        assert!(
            (c.altitude_integral - 0.1).abs() < 1e-12,
            "{}",
            c.altitude_integral
        );
        // 600 m below the model for 10 s: 6000 m s, beyond 50 m / 0.01 1/s = 5000 m s.
        let limit = MAX_ALTITUDE_INTEGRAL_CORRECTION / config.altitude_integral_gain;
        let s = c.integrate_altitude(
            &at(&config, &gains, 10.0, &state, &held),
            20.0,
            model_altitude - 600.0,
        );
        assert_eq!((c.altitude_integral, s), (limit, Saturation::COMPENSATION));
        let s = c.integrate_altitude(
            &at(&config, &gains, 10.0, &state, &held),
            40.0,
            model_altitude + 600.0,
        );
        assert_eq!((c.altitude_integral, s), (-limit, Saturation::COMPENSATION));
    }
}
