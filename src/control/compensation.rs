//! Link latency and autopilot lag, compensated inside the controller
//! (derivation: `docs/autopilot-compensation.md`, equations (C1)–(C7)).
//!
//! - latency τ: the design model runs τ ahead of the wall clock (it tracks η_r(t + τ), (C1)), and
//!   the observer compares η(t) with the model as it was τ ago, η̂(t − τ), read from a
//!   fixed-capacity [`History`] ((C2), (C3));
//! - first-order autopilot channels: each command is led by the exact inverse of its lag,
//!   y_c = ŷ + T ŷ′ with ŷ′ from the design model ((C5); for a heading-rate course hold
//!   χ_c = χ̂ + T ψ̂′, (C6)), see [`lead`];
//! - the channel time constants can be estimated while flying ([`LagEstimator`], an
//!   instrumental-variable fit against the design model's own rates, (C7)).
//!
//! Everything here is plain `Copy` data: the FMU state stays a clone, nothing allocates.

use super::design_model::DesignModel;
use super::envelope::{Envelope, Saturation};
use super::law::{LawOutput, ModelState};
use super::reference::{RefPoint, Reference};
use crate::airframe::GRAVITY;
use crate::angle::wrap_angle as wrap;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Largest latency the controller compensates, s (`link.latency`).
pub const MAX_LATENCY: f64 = 5.0;
/// Largest autopilot time constant, told or estimated, s.
pub const MAX_TIME_CONSTANT: f64 = 30.0;
/// Largest |T₂| of a second-order lead y_c = ŷ + T ŷ′ + T₂ ŷ″, s² (30 s squared).
pub const MAX_SECOND_ORDER: f64 = MAX_TIME_CONSTANT * MAX_TIME_CONSTANT;
/// Largest gain k of the altitude command's outer loop (`autopilot.altitudeFeedback`).
pub const MAX_ALTITUDE_FEEDBACK: f64 = 10.0;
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
pub const COURSE_REFERENCE_AIRSPEED: f64 = 15.0;

/// When the plant flies the command the controller outputs at a communication point t_k, for
/// the compensation of the link's sample-and-hold (`link.hold`; docs/autopilot-compensation.md
/// §4, (C8)). The FMU cannot see the master's order, so it is told.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Hold {
    /// No compensation: the commands are the design model's outputs at t_k (the paper's law).
    #[default]
    Off,
    /// Held over the coming step [t_k, t_k + h]: parallel (Jacobi) masters such as libcosim and
    /// SSP runners, and a real link. The model runs h/2 further ahead, an added latency (C8).
    NextStep,
    /// Held over the step that ends at t_k, [t_k − h, t_k]: Gauss–Seidel masters that step the
    /// controller before the plant (`uav_track.master`). The commands are the model's outputs
    /// at the middle of that step, ŷ(t_k − h/2) (C9).
    SameStep,
}

impl Hold {
    /// The `link.hold` spellings, in [`Hold`] order.
    pub const NAMES: [&'static str; 3] = ["off", "nextStep", "sameStep"];

    /// The hold a `link.hold` value names.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "off" => Some(Self::Off),
            "nextStep" => Some(Self::NextStep),
            "sameStep" => Some(Self::SameStep),
            _ => None,
        }
    }
}

/// What the controller is told about the link and the autopilot (all 0/false = the law as in
/// the paper, bit for bit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Compensation {
    /// τ, s (`link.latency`).
    pub latency: f64,
    /// T_V, s (`autopilot.airspeedTimeConstant`).
    pub airspeed_time_constant: f64,
    /// T_χ, s (`autopilot.courseTimeConstant`).
    pub course_time_constant: f64,
    /// T_h, s (`autopilot.altitudeTimeConstant`).
    pub altitude_time_constant: f64,
    /// The course lag acts on the heading (`autopilot.headingRateForm`): the autopilot banks in
    /// proportion to the course error, φ_c = K (χ_c − χ), and turns at ψ′ = (g/V_a) tan φ, with
    /// K = V_ref/(g T_χ) (docs (C6)).
    pub heading_rate_form: bool,
    /// V_ref, the airspeed at which T_χ holds in heading-rate form, m/s
    /// (`autopilot.courseReferenceAirspeed`).
    pub course_reference_airspeed: f64,
    /// Estimate T_V, T_χ, T_h online (`autopilot.estimateLag`).
    pub estimate_lag: bool,
    /// How the online estimate is fitted (not an FMU parameter: the earlier fits are kept for
    /// the comparison in `examples/lag_estimator_turbulence.rs`).
    pub lag_fit: LagFit,
    /// When the plant flies a command (`link.hold`).
    pub hold: Hold,
    /// T₂ of a second-order lead per channel (V, χ, h), s² (`autopilot.*SecondOrderLead`):
    /// y_c = ŷ + T ŷ′ + T₂ ŷ″, the exact inverse of 1/(1 + T s + T₂ s²), and for any channel
    /// the inverse at one frequency ω₀ when (T, T₂) are matched to its response there
    /// (docs/autopilot-compensation.md §2c, (C11)). 0 = first order, today's lead bit for bit.
    #[serde(default)]
    pub second_order: Vector3<f64>,
    /// k of the altitude command's outer loop h_c += k (ĥ(t − τ) − h), 1
    /// (`autopilot.altitudeFeedback`; docs (C12)); 0 = none, the paper's open-loop altitude
    /// command bit for bit.
    #[serde(default)]
    pub altitude_feedback: f64,
}

/// The regression [`LagEstimator`] fits per channel, with x = u − ȳ the lag behind the command,
/// r the measured channel rate and z the design model's own rate (docs §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LagFit {
    /// T̂ = Σxz/Σrz: r instrumented by z, which the gusts do not reach (docs (C7)).
    #[default]
    Instrumental,
    /// T̂ = Σxz/Σz²: x regressed on z directly.
    ModelRate,
    /// T̂ = Σxr/Σr² (issue 8's final fit): biased towards 0 by noise in r (turbulence).
    LeastSquares,
    /// T̂ = Σx²/Σxr, 1/â of r ≈ â x (issue 8's first fit): runs away on loops with integral
    /// action.
    InverseRate,
}

impl Default for Compensation {
    fn default() -> Self {
        Self {
            latency: 0.0,
            airspeed_time_constant: 0.0,
            course_time_constant: 0.0,
            altitude_time_constant: 0.0,
            heading_rate_form: false,
            course_reference_airspeed: COURSE_REFERENCE_AIRSPEED,
            estimate_lag: false,
            lag_fit: LagFit::default(),
            hold: Hold::Off,
            second_order: Vector3::zeros(),
            altitude_feedback: 0.0,
        }
    }
}

impl Compensation {
    /// V_ref in heading-rate form, `None` in course form.
    pub fn heading_rate_airspeed(&self) -> Option<f64> {
        self.heading_rate_form
            .then_some(self.course_reference_airspeed)
    }

    /// Checks every value; the message names the FMU parameter.
    pub fn validate(&self) -> Result<(), String> {
        let v = self.course_reference_airspeed;
        if !(v.is_finite() && v > 0.0 && v <= 1e3) {
            return Err(format!(
                "autopilot.courseReferenceAirspeed must be in (0, 1000] m/s, got {v}"
            ));
        }
        if !(self.latency.is_finite() && (0.0..=MAX_LATENCY).contains(&self.latency)) {
            return Err(format!(
                "link.latency must be in [0, {MAX_LATENCY}] s, got {}",
                self.latency
            ));
        }
        for (name, value) in [
            (
                "autopilot.airspeedTimeConstant",
                self.airspeed_time_constant,
            ),
            ("autopilot.courseTimeConstant", self.course_time_constant),
            (
                "autopilot.altitudeTimeConstant",
                self.altitude_time_constant,
            ),
        ] {
            if !(value.is_finite() && (0.0..=MAX_TIME_CONSTANT).contains(&value)) {
                return Err(format!(
                    "{name} must be in [0, {MAX_TIME_CONSTANT}] s, got {value}"
                ));
            }
        }
        for (name, value) in ["airspeed", "course", "altitude"]
            .iter()
            .zip(self.second_order.iter())
        {
            if !(value.is_finite() && value.abs() <= MAX_SECOND_ORDER) {
                return Err(format!(
                    "autopilot.{name}SecondOrderLead must be in [-{MAX_SECOND_ORDER}, {MAX_SECOND_ORDER}] s2, got {value}"
                ));
            }
        }
        Ok(())
    }

    /// The told time constants (T_V, T_χ, T_h), s.
    pub fn time_constants(&self) -> Vector3<f64> {
        Vector3::new(
            self.airspeed_time_constant,
            self.course_time_constant,
            self.altitude_time_constant,
        )
    }

    /// True if any channel is led to second order (T₂ ≠ 0).
    pub fn has_second_order(&self) -> bool {
        self.second_order != Vector3::zeros()
    }

    /// True if the controller must keep histories (latency, a hold over the coming step, or
    /// estimation).
    pub fn needs_history(&self) -> bool {
        self.latency > 0.0 || self.estimate_lag || self.hold == Hold::NextStep
    }
}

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

/// One stored communication point: the design model's position and velocity, and the commands
/// sent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Sample {
    /// Wall time, s.
    pub time: f64,
    /// η̂, m (read by [`History::hermite`]).
    pub value: Vector3<f64>,
    /// η̂′, m/s.
    pub rate: Vector3<f64>,
    /// (V_c, χ_c unwrapped, h_c) sent (read by [`History::linear`]).
    pub command: Vector3<f64>,
    /// The design model's channel rates the commands were led with, [`lead_rates`] (read by
    /// [`History::linear`]; the lag estimator's instrument).
    pub model_rate: Vector3<f64>,
}

/// A fixed-capacity record of the design model and its commands over the last `span` seconds.
///
/// A sample is kept when at least `span / (HISTORY_CAPACITY − 2)` has passed since the last kept
/// one, so the record always reaches back more than `span` whatever the communication step:
/// the capacity can never be exceeded. Reads interpolate between the two samples around the
/// wanted time; before the first sample they extrapolate it linearly.
///
/// Serialized (FMU state) as its spacing and the live samples only, oldest first, so an unused
/// history costs a few bytes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct History {
    samples: [Sample; HISTORY_CAPACITY],
    len: usize,
    /// Index of the newest sample.
    newest: usize,
    spacing: f64,
}

impl History {
    /// An empty history that must reach back `span` seconds.
    pub fn new(span: f64) -> Self {
        Self {
            spacing: span.max(0.0) / (HISTORY_CAPACITY - 2) as f64,
            ..Self::default()
        }
    }

    /// Number of samples kept.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// True if the record could have come from [`Self::push`]: in bounds, finite, in time order
    /// (a check for deserialized FMU states).
    pub fn is_consistent(&self) -> bool {
        self.len <= HISTORY_CAPACITY
            && self.newest < HISTORY_CAPACITY
            && self.spacing.is_finite()
            && self.spacing >= 0.0
            && (0..self.len).all(|i| {
                let s = self.get(i);
                s.time.is_finite()
                    && s.value
                        .iter()
                        .chain(&s.rate)
                        .chain(&s.command)
                        .chain(&s.model_rate)
                        .all(|x| x.is_finite())
                    && (i == 0 || self.get(i - 1).time < s.time)
            })
    }

    /// The i-th sample, oldest first.
    fn get(&self, i: usize) -> &Sample {
        let oldest = (self.newest + HISTORY_CAPACITY + 1 - self.len) % HISTORY_CAPACITY;
        &self.samples[(oldest + i) % HISTORY_CAPACITY]
    }

    /// The newest sample, if any.
    pub fn newest(&self) -> Option<&Sample> {
        (self.len > 0).then(|| &self.samples[self.newest])
    }

    /// Records `sample` if it is far enough from the newest one (see the type). A sample older
    /// than the newest (time went back) starts the record afresh.
    pub fn push(&mut self, sample: Sample) {
        if let Some(last) = self.newest() {
            if sample.time < last.time {
                self.len = 0;
            } else if sample.time - last.time < self.spacing * (1.0 - 1e-9)
                || sample.time == last.time
            {
                return;
            }
        }
        self.newest = if self.len == 0 {
            0
        } else {
            (self.newest + 1) % HISTORY_CAPACITY
        };
        self.samples[self.newest] = sample;
        self.len = (self.len + 1).min(HISTORY_CAPACITY);
    }

    /// The two samples around `t` (equal at the ends).
    fn bracket(&self, t: f64) -> Option<(&Sample, &Sample)> {
        if self.len == 0 {
            return None;
        }
        let first = self.get(0);
        if t <= first.time {
            return Some((first, first));
        }
        // Newest first: the reads the controller makes are near the old end only when τ is
        // close to the span, so either direction is a few comparisons at 16 samples.
        for i in (0..self.len - 1).rev() {
            let a = self.get(i);
            if a.time <= t {
                return Some((a, self.get(i + 1)));
            }
        }
        Some((first, first))
    }

    /// Value and rate at `t` by cubic Hermite interpolation (C¹, exact for cubics); linear
    /// extrapolation outside the record.
    pub fn hermite(&self, t: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (a, b) = self.bracket(t)?;
        let d = b.time - a.time;
        if d <= 0.0 || t >= b.time {
            let s = if t >= b.time { b } else { a };
            return Some((s.value + s.rate * (t - s.time), s.rate));
        }
        let u = (t - a.time) / d;
        let (u2, u3) = (u * u, u * u * u);
        let value = a.value * (2.0 * u3 - 3.0 * u2 + 1.0)
            + a.rate * (d * (u3 - 2.0 * u2 + u))
            + b.value * (3.0 * u2 - 2.0 * u3)
            + b.rate * (d * (u3 - u2));
        let rate = (a.value - b.value) * ((6.0 * u2 - 6.0 * u) / d)
            + a.rate * (3.0 * u2 - 4.0 * u + 1.0)
            + b.rate * (3.0 * u2 - 2.0 * u);
        Some((value, rate))
    }

    /// The command and the model rates at `t` by linear interpolation; the end samples outside
    /// the record.
    pub fn linear(&self, t: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (a, b) = self.bracket(t)?;
        let d = b.time - a.time;
        if d <= 0.0 || t <= a.time {
            return Some((a.command, a.model_rate));
        }
        if t >= b.time {
            return Some((b.command, b.model_rate));
        }
        let u = (t - a.time) / d;
        Some((
            a.command + (b.command - a.command) * u,
            a.model_rate + (b.model_rate - a.model_rate) * u,
        ))
    }
}

/// The serialized form of a [`History`].
#[derive(Serialize)]
struct HistoryOut<'a> {
    spacing: f64,
    samples: LiveSamples<'a>,
}

struct LiveSamples<'a>(&'a History);

impl Serialize for LiveSamples<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq((0..self.0.len).map(|i| self.0.get(i)))
    }
}

#[derive(Deserialize)]
struct HistoryIn {
    spacing: f64,
    samples: Vec<Sample>,
}

impl Serialize for History {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        HistoryOut {
            spacing: self.spacing,
            samples: LiveSamples(self),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for History {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let repr = HistoryIn::deserialize(deserializer)?;
        if repr.samples.len() > HISTORY_CAPACITY {
            return Err(serde::de::Error::custom(format!(
                "a history holds at most {HISTORY_CAPACITY} samples, got {}",
                repr.samples.len()
            )));
        }
        let mut h = History {
            spacing: repr.spacing,
            ..History::default()
        };
        for (i, sample) in repr.samples.iter().enumerate() {
            h.samples[i] = *sample;
        }
        h.len = repr.samples.len();
        h.newest = h.len.saturating_sub(1);
        Ok(h)
    }
}

/// The design model's channel rates ŷ′ that the leads multiply, at the design-model state `x`
/// with its law evaluation `law` and the model's wind `wind`: (V̂_a′ (m/s²), the course lead's
/// rate (rad/s), ĥ′ (m/s)), so that each lead is T ŷ′ (C5). The course rate is the heading's
/// share of χ̂′ ([`course_rate`]) in course form and, in heading-rate form with V_ref,
/// (g/V_ref) atan(V̂_a ψ̂′/g) (C6). They are also the lag estimator's instrument (C7).
pub fn lead_rates<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
    heading_rate_airspeed: Option<f64>,
) -> Vector3<f64> {
    let course = match heading_rate_airspeed {
        // (C6): the course error whose bank K·e turns the heading at ψ̂′,
        // e = atan(V̂_a ψ̂′/g)/K with 1/K = g T/V_ref.
        Some(v_ref) => GRAVITY / v_ref * (x.xi[0] * law.xi_dot[2] / GRAVITY).atan(),
        None => course_rate(model, x, law, wind),
    };
    // ĥ′ = −η̂′₃, δ included.
    Vector3::new(law.xi_dot[0], course, -law.position_dot[2])
}

/// The commands (V_c, χ_c, h_c) led by the exact inverse of first-order channels with time
/// constants `lags` = (T_V, T_χ, T_h), y_c = ŷ + T ŷ′ with `rates` = ŷ′ from [`lead_rates`]
/// ((C5)/(C6)), at the design-model state `x`. `plain` are the unled commands (V̂_a, χ̂, ĥ).
/// With `second` = Some((T₂, ŷ″)) a channel with T₂ ≠ 0 is led to second order,
/// y_c = ŷ + T ŷ′ + T₂ ŷ″ ((C11), ŷ″ the rates' derivative along the design model's flow).
/// A channel with T = 0 and T₂ = 0 is returned unchanged (bit for bit). Limits: airspeed within
/// the envelope, |course lead| ≤ [`MAX_COURSE_LEAD`], |altitude lead| ≤ (T_h + √|T₂|) V̂_a
/// sin γ_max; a cut lead is reported as [`Saturation::COMPENSATION`].
pub fn lead(
    envelope: &Envelope,
    x: &ModelState,
    rates: &Vector3<f64>,
    plain: &Vector3<f64>,
    lags: &Vector3<f64>,
    second: Option<(&Vector3<f64>, &Vector3<f64>)>,
) -> (Vector3<f64>, Saturation) {
    let (t2, accel) = second.map_or((Vector3::zeros(), Vector3::zeros()), |(t2, a)| (*t2, *a));
    let led = |i: usize| {
        let first = lags[i] * rates[i];
        if t2[i] != 0.0 {
            first + t2[i] * accel[i]
        } else {
            first
        }
    };
    let mut out = *plain;
    let mut cut = false;
    if lags[0] > 0.0 || t2[0] != 0.0 {
        let wanted = plain[0] + led(0);
        out[0] = wanted.clamp(envelope.airspeed_min, envelope.airspeed_max);
        cut |= out[0] != wanted;
    }
    if lags[1] > 0.0 || t2[1] != 0.0 {
        let wanted = led(1);
        let limited = wanted.clamp(-MAX_COURSE_LEAD, MAX_COURSE_LEAD);
        cut |= limited != wanted;
        out[1] = wrap(plain[1] + limited);
    }
    if lags[2] > 0.0 || t2[2] != 0.0 {
        let span = if t2[2] != 0.0 {
            lags[2] + t2[2].abs().sqrt()
        } else {
            lags[2]
        };
        let bound = span * x.xi[0].abs() * envelope.flight_path_max.sin();
        let wanted = led(2);
        let limited = wanted.clamp(-bound, bound);
        cut |= limited != wanted;
        out[2] = plain[2] + limited;
    }
    let mut saturation = Saturation::NONE;
    saturation.set_if(cut, Saturation::COMPENSATION);
    (out, saturation)
}

/// The second time derivatives of the commands (airspeed, course, altitude) on a reference
/// point `r` flown in the horizontal wind `wind`, for the second-order lead (C11): with the air
/// velocity a = η_r′ − w, b = η_r″, c = η_r‴, V = ‖a‖, V′ = a·b/V, V″ = (b·b + a·c − V′²)/V;
/// the ground track χ = atan2(v_e, v_n) of v = η_r′, χ′ = N/G with N = v_n b_e − v_e b_n,
/// G = v_n² + v_e², χ″ = (N′ G − N G′)/G²; h″ = −b₃. 0 where a speed vanishes.
pub fn reference_accelerations(r: &RefPoint, wind: &Vector3<f64>) -> Vector3<f64> {
    let (v, b, c) = (r.velocity, r.acceleration, r.jerk);
    let a = v - wind;
    let speed = a.norm();
    let airspeed = if speed > 1e-3 {
        let rate = a.dot(&b) / speed;
        (b.dot(&b) + a.dot(&c) - rate * rate) / speed
    } else {
        0.0
    };
    let g = v[0] * v[0] + v[1] * v[1];
    let course = if g > 1e-6 {
        let n = v[0] * b[1] - v[1] * b[0];
        let dn = v[0] * c[1] - v[1] * c[0];
        let dg = 2.0 * (v[0] * b[0] + v[1] * b[1]);
        (dn * g - n * dg) / (g * g)
    } else {
        0.0
    };
    Vector3::new(airspeed, course, -b[2])
}

/// The part of the design model's course rate that its heading produces,
/// (∂χ̂/∂ψ̂) ψ̂′: v̂ = f1(ξ̂) + w (horizontal), v̂_ψ′ = (∂f1/∂ψ) ψ̂′,
/// χ̂_ψ′ = (v̂_n v̂_ψe′ − v̂_e v̂_ψn′)/(v̂_n² + v̂_e²); 0 where the ground speed vanishes.
///
/// What airspeed and flight-path changes do to the course in wind is kinematics, not the
/// autopilot's course loop, so it is not led: including it counts it twice and feeds the law's
/// thrust jitter (V̂_a′) into the course command (measured in `tests/compensation.rs`: 2.7 m
/// instead of 1.3 m on a first-order course channel with T = 5 s).
pub fn course_rate<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
) -> f64 {
    let v = model.f1(&x.xi) + wind;
    ground_track_rate(&v, &(model.df1(&x.xi).column(2) * law.xi_dot[2]))
}

/// The full rate of the design model's course command, χ̂′ = d/dt atan2(v̂_e, v̂_n) with
/// v̂ = f1(ξ̂) + w and v̂′ = (∂f1/∂ξ) ξ̂′ (the wind held): what a time shift of the command needs
/// (C9), unlike the lead's heading share ([`course_rate`]); 0 where the ground speed vanishes.
pub fn full_course_rate<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
) -> f64 {
    let v = model.f1(&x.xi) + wind;
    ground_track_rate(&v, &(model.df1(&x.xi) * law.xi_dot))
}

/// d/dt atan2(v_e, v_n) for a ground velocity `v` changing at `dv`, rad/s; 0 where the ground
/// speed vanishes.
fn ground_track_rate(v: &Vector3<f64>, dv: &Vector3<f64>) -> f64 {
    let g2 = v[0] * v[0] + v[1] * v[1];
    if g2 < 1e-6 {
        0.0
    } else {
        (v[0] * dv[1] - v[1] * dv[0]) / g2
    }
}

/// What the lag estimator observes at one communication point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Observed {
    /// t, s.
    pub time: f64,
    /// V_a = ‖v − w_c‖, m/s.
    pub airspeed: f64,
    /// χ = atan2(v_e, v_n), rad.
    pub course: f64,
    /// ψ = atan2(v_e − w_e, v_n − w_n), rad.
    pub heading: f64,
    /// h = −p_d, m.
    pub altitude: f64,
}

impl Observed {
    /// From the measured position, ground velocity and the model's (horizontal) wind.
    pub fn new(
        time: f64,
        position: &Vector3<f64>,
        velocity: &Vector3<f64>,
        wind: &Vector3<f64>,
    ) -> Self {
        let air = velocity - wind;
        Self {
            time,
            airspeed: air.norm(),
            course: velocity[1].atan2(velocity[0]),
            heading: air[1].atan2(air[0]),
            altitude: -position[2],
        }
    }
}

/// Online estimate of the three channel time constants (docs §3, (C7)).
///
/// Per communication step and channel, x = u − ȳ ≈ T r with u the command the aircraft was
/// flying (read from the command history at the middle of the step minus τ), ȳ the mean of the
/// channel over the step, and r its change over the step divided by the step (the heading's in
/// heading-rate form). The default fit ([`LagFit::Instrumental`]) is T̂ = Σxz/Σrz with z the
/// design model's rate that the lead multiplies, stored beside the command: gusts are noise in
/// r, which attenuates least squares Σxr/Σr² towards 0, but reach z only through the observer.
/// On a loop with integral action x ≈ 0 while r ≠ 0 and T̂ ≈ 0, bounded by Cauchy–Schwarz
/// (|T̂| ≤ RMS(x)/(ρ RMS(r)), ρ the correlation of r and z), where 1/T fitted from r ≈ x/T
/// divides by a vanishing regressor and runs away. An estimate is used once the estimator has
/// flown [`ESTIMATOR_SETTLING`] s, the model rate carried enough signal, ρ ≥
/// [`ESTIMATOR_MIN_CORRELATION`] and T̂ is at least [`ESTIMATOR_MIN_CONFIDENCE`] standard errors
/// from 0; otherwise the channel is led with 0. A fitted T above [`MAX_TIME_CONSTANT`] is
/// clipped and reported in [`LagEstimator::clipped`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LagEstimator {
    previous: Option<Observed>,
    flown: f64,
    /// With x = u − ȳ, r = y′ measured, z = ŷ′ of the model: Σxr, Σr², Σx², Σxz, Σrz, Σz²,
    /// Σ 1, forgotten exponentially.
    sxy: [f64; 3],
    syy: [f64; 3],
    sxx: [f64; 3],
    sxz: [f64; 3],
    syz: [f64; 3],
    szz: [f64; 3],
    weight: [f64; 3],
    /// (T_V, T_χ, T_h) in use, s.
    pub estimate: [f64; 3],
    /// Per channel: the last fit was refused (too little excitation or confidence) after the
    /// settling time, so the channel is led with 0.
    pub refused: [bool; 3],
    /// Per channel: the last fit exceeded [`MAX_TIME_CONSTANT`] and was clipped.
    pub clipped: [bool; 3],
    /// Per channel: how long the fit has been used without a refusal, s.
    used_for: [f64; 3],
}

impl LagEstimator {
    /// Starts from the told time constants.
    pub fn new(told: &Vector3<f64>) -> Self {
        Self {
            estimate: [told[0], told[1], told[2]],
            ..Self::default()
        }
    }

    /// Forgets the previous observation (a new start).
    pub fn restart(&mut self, at: Observed) {
        self.previous = Some(at);
    }

    /// Adds the step from the previous observation to `now`, during which the aircraft was
    /// flying `command` = (V_c, χ_c, h_c) led at the model rates `model_rate` ([`lead_rates`]).
    pub fn update(
        &mut self,
        now: Observed,
        command: &Vector3<f64>,
        model_rate: &Vector3<f64>,
        heading_rate_airspeed: Option<f64>,
        how: LagFit,
    ) {
        let Some(before) = self.previous.replace(now) else {
            return;
        };
        let dt = now.time - before.time;
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let d_course = wrap(now.course - before.course);
        let d_heading = wrap(now.heading - before.heading);
        let lags = [
            command[0] - 0.5 * (now.airspeed + before.airspeed),
            wrap(command[1] - (before.course + 0.5 * d_course)),
            command[2] - 0.5 * (now.altitude + before.altitude),
        ];
        let rates = [
            (now.airspeed - before.airspeed) / dt,
            match heading_rate_airspeed {
                // (g/V_ref) atan(V_a ψ′/g) = (g/V_ref) K e = e/T (docs (C6)).
                Some(v_ref) => {
                    let v = 0.5 * (now.airspeed + before.airspeed);
                    GRAVITY / v_ref * (v * d_heading / dt / GRAVITY).atan()
                }
                None => d_course / dt,
            },
            (now.altitude - before.altitude) / dt,
        ];
        let forget = (-dt / ESTIMATOR_MEMORY).exp();
        self.flown += dt;
        for i in 0..3 {
            let (x, y, z) = (lags[i], rates[i], model_rate[i]);
            if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                continue;
            }
            self.sxy[i] = forget * self.sxy[i] + x * y;
            self.syy[i] = forget * self.syy[i] + y * y;
            self.sxx[i] = forget * self.sxx[i] + x * x;
            self.sxz[i] = forget * self.sxz[i] + x * z;
            self.syz[i] = forget * self.syz[i] + y * z;
            self.szz[i] = forget * self.szz[i] + z * z;
            self.weight[i] = forget * self.weight[i] + 1.0;
            if self.flown < ESTIMATOR_SETTLING {
                continue;
            }
            if how == LagFit::InverseRate {
                // Issue 8's first fit, kept for comparison: no confidence test, the last
                // estimate is held while the regressor is not excited.
                let e = [0.1, 0.01, 0.1][i];
                let a = self.sxy[i] / self.sxx[i];
                if self.sxx[i] / self.weight[i] >= e * e && a > 0.0 {
                    let fit = 1.0 / a;
                    self.clipped[i] = fit > MAX_TIME_CONSTANT;
                    self.estimate[i] = fit.min(MAX_TIME_CONSTANT);
                }
                continue;
            }
            let (fit, confidence) = self.fit(i, how);
            let used = confidence >= ESTIMATOR_MIN_CONFIDENCE && fit > 0.0;
            let was_clipped = self.clipped[i];
            self.refused[i] = !used;
            self.clipped[i] = used && fit > MAX_TIME_CONSTANT;
            if used {
                self.used_for[i] += dt;
                self.estimate[i] = fit.min(MAX_TIME_CONSTANT);
            } else if self.used_for[i] < ESTIMATOR_MEMORY || was_clipped {
                // A fit that ran to the clip is a lag model that broke down, not one to keep.
                // A lag seen for less than a memory is not trusted: led with 0.
                self.used_for[i] = 0.0;
                self.estimate[i] = 0.0;
            }
            // A lag fitted without a refusal for a whole memory, and inside the clip, is kept
            // when the fit later loses confidence (docs §3): dropping it to 0 is the untold
            // controller's error again.
        }
    }

    /// Channel `i`'s fitted T, s, and its ratio to its standard error (0 without excitation).
    fn fit(&self, i: usize, how: LagFit) -> (f64, f64) {
        let (sxy, syy, sxx, n) = (self.sxy[i], self.syy[i], self.sxx[i], self.weight[i]);
        let (sxz, syz, szz) = (self.sxz[i], self.syz[i], self.szz[i]);
        let e = ESTIMATOR_MIN_EXCITATION[i];
        let excitation = match how {
            LagFit::LeastSquares => syy,
            _ => szz,
        };
        if !(n > 2.0 && excitation / n >= e * e) {
            return (0.0, 0.0);
        }
        let (t, se2) = match how {
            LagFit::Instrumental => {
                if syz <= ESTIMATOR_MIN_CORRELATION * (syy * szz).sqrt() {
                    return (0.0, 0.0);
                }
                let t = sxz / syz;
                // Σ (x − T r)² = Σx² − 2T Σxr + T² Σr²; se(T)² = residual/(n − 1) Σz²/(Σrz)².
                let residual = (sxx - 2.0 * t * sxy + t * t * syy).max(0.0);
                (t, residual / (n - 1.0) * szz / (syz * syz))
            }
            LagFit::ModelRate => {
                let t = sxz / szz;
                let residual = (sxx - t * sxz).max(0.0);
                (t, residual / (n - 1.0) / szz)
            }
            _ => {
                let t = sxy / syy;
                // Residual Σ (x − T y)² = Σx² − T Σxy ≥ 0; se(T)² = residual/(n − 1)/Σy².
                let residual = (sxx - t * sxy).max(0.0);
                (t, residual / (n - 1.0) / syy)
            }
        };
        let se = se2.sqrt();
        let confidence = if se > 0.0 {
            t.abs() / se
        } else {
            f64::INFINITY
        };
        (t, confidence)
    }

    /// True if every number is finite and the estimates are in [0, MAX_TIME_CONSTANT].
    pub fn is_consistent(&self) -> bool {
        let previous = self.previous.is_none_or(|o| {
            [o.time, o.airspeed, o.course, o.heading, o.altitude]
                .iter()
                .all(|x| x.is_finite())
        });
        previous
            && self.flown.is_finite()
            && self.used_for.iter().all(|t| t.is_finite() && *t >= 0.0)
            && self
                .sxy
                .iter()
                .chain(&self.syy)
                .chain(&self.sxx)
                .chain(&self.sxz)
                .chain(&self.syz)
                .chain(&self.szz)
                .chain(&self.weight)
                .all(|x| x.is_finite())
            && self
                .estimate
                .iter()
                .all(|t| (0.0..=MAX_TIME_CONSTANT).contains(t))
    }

    /// (T_V, T_χ, T_h) in use, s.
    pub fn time_constants(&self) -> Vector3<f64> {
        Vector3::new(self.estimate[0], self.estimate[1], self.estimate[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample(t: f64) -> Sample {
        // A cubic and its derivative: Hermite interpolation must reproduce it exactly.
        let p = |t: f64| Vector3::new(t * t * t - 2.0 * t, 3.0 * t * t, -t);
        let dp = |t: f64| Vector3::new(3.0 * t * t - 2.0, 6.0 * t, -1.0);
        Sample {
            time: t,
            value: p(t),
            rate: dp(t),
            command: Vector3::zeros(),
            model_rate: Vector3::zeros(),
        }
    }

    #[test]
    fn the_record_keeps_a_sample_a_spacing_and_restarts_when_time_goes_back() {
        // span 14 s over 14 gaps: one sample a second.
        let mut h = History::new((HISTORY_CAPACITY - 2) as f64);
        assert!(h.is_empty() && h.newest().is_none());
        h.push(sample(0.0));
        assert!(!h.is_empty());
        h.push(sample(0.5)); // closer than the spacing: not kept
        h.push(sample(0.0)); // the same time again: not kept, and not a restart
        assert_eq!((h.len(), h.newest().unwrap().time), (1, 0.0));
        // Exactly the spacing, up to the 1e-9 tolerance the comparison allows: kept.
        let t = 1.0 * (1.0 - 1e-9);
        h.push(sample(t));
        assert_eq!((h.len(), h.newest().unwrap().time), (2, t));
        h.push(sample(t)); // equal time: ignored
        assert_eq!(h.len(), 2);
        for k in 2..40 {
            h.push(sample(k as f64));
        }
        // Full: the newest 16, oldest first, in order.
        assert_eq!(h.len(), HISTORY_CAPACITY);
        let times: Vec<f64> = (0..h.len()).map(|i| h.get(i).time).collect();
        let want: Vec<f64> = (24..40).map(f64::from).collect();
        assert_eq!(times, want);
        assert!(h.is_consistent());
        // Time went back: a new record with only that sample.
        h.push(sample(5.0));
        assert_eq!((h.len(), h.get(0).time), (1, 5.0));
    }

    #[test]
    fn a_record_that_push_could_not_have_made_is_inconsistent() {
        // 33 samples: the ring wrapped twice and the newest is at index 0, so a `newest` of
        // exactly the capacity would read the same samples — only the bound refuses it.
        let mut full = History::new(3.0);
        for k in 0..33 {
            full.push(sample(0.25 * k as f64));
        }
        assert_eq!((full.len(), full.newest), (HISTORY_CAPACITY, 0));
        assert!(full.is_consistent(), "a full record is consistent");
        type Break = fn(&mut History);
        let broken: [(&str, Break); 9] = [
            ("len beyond the capacity", |h| h.len = HISTORY_CAPACITY + 1),
            ("newest beyond the capacity", |h| {
                h.newest = HISTORY_CAPACITY
            }),
            ("spacing NaN", |h| h.spacing = f64::NAN),
            ("spacing negative", |h| h.spacing = -1.0),
            ("a time NaN", |h| h.samples[h.newest].time = f64::NAN),
            ("a value infinite", |h| h.samples[0].value.x = f64::INFINITY),
            ("a model rate NaN", |h| h.samples[3].model_rate.z = f64::NAN),
            ("two samples at one time", |h| {
                let i = (h.newest + HISTORY_CAPACITY - 1) % HISTORY_CAPACITY;
                h.samples[h.newest].time = h.samples[i].time;
            }),
            ("time out of order", |h| {
                let i = (h.newest + HISTORY_CAPACITY - 1) % HISTORY_CAPACITY;
                h.samples[h.newest].time = h.samples[i].time - 1.0;
            }),
        ];
        for (what, break_it) in broken {
            let mut h = full;
            break_it(&mut h);
            assert!(!h.is_consistent(), "{what}: taken as consistent");
        }
    }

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
    fn hermite_is_exact_for_cubics_and_extrapolates_before_the_record() {
        let mut h = History::new(3.0);
        for k in 0..40 {
            h.push(sample(0.2 * k as f64));
        }
        assert_eq!(h.len(), HISTORY_CAPACITY);
        let newest = h.newest().unwrap().time;
        for t in [newest - 3.0, newest - 1.37, newest - 0.05, newest] {
            let (v, r) = h.hermite(t).unwrap();
            let want = sample(t);
            for i in 0..3 {
                assert_relative_eq!(v[i], want.value[i], epsilon = 1e-9, max_relative = 1e-12);
                assert_relative_eq!(r[i], want.rate[i], epsilon = 1e-9, max_relative = 1e-12);
            }
        }
        // Before the first sample: the first sample flown straight.
        let mut h = History::new(1.6);
        h.push(sample(10.0));
        let (v, r) = h.hermite(8.4).unwrap();
        let s = sample(10.0);
        assert_relative_eq!(v, s.value - s.rate * 1.6, epsilon = 1e-12);
        assert_relative_eq!(r, s.rate, epsilon = 1e-12);
    }

    #[test]
    fn the_record_always_reaches_back_its_span() {
        // Communication steps from much finer to much coarser than span / capacity.
        for step in [0.001, 0.01, 0.05, 0.2, 1.0] {
            let span = 5.0;
            let mut h = History::new(span);
            let mut t = 0.0;
            while t < 20.0 {
                h.push(sample(t));
                t += step;
                let newest = h.newest().unwrap().time;
                let oldest = h.get(0).time;
                if newest >= span + step {
                    assert!(
                        newest - oldest >= span,
                        "step {step}: record {oldest}..{newest} shorter than {span}"
                    );
                }
            }
        }
    }

    #[test]
    fn serialization_keeps_the_live_samples_only_and_restores_the_same_reads() {
        let mut h = History::new(1.6);
        for k in 0..50 {
            h.push(sample(0.2 * k as f64));
        }
        let bytes = bincode::serialize(&h).unwrap();
        let back: History = bincode::deserialize(&bytes).unwrap();
        assert!(back.is_consistent());
        for t in [8.0, 8.55, 9.3, 9.8] {
            assert_eq!(back.hermite(t), h.hermite(t));
            assert_eq!(back.linear(t), h.linear(t));
        }
        // The restored record keeps its spacing, so it goes on reaching back `span`: at 0.2 s
        // steps a 5 s record keeps every second sample, before and after a restore alike.
        let mut long = History::new(5.0);
        for k in 0..10 {
            long.push(sample(0.2 * k as f64));
        }
        let mut restored: History =
            bincode::deserialize(&bincode::serialize(&long).unwrap()).unwrap();
        for k in 10..60 {
            long.push(sample(0.2 * k as f64));
            restored.push(sample(0.2 * k as f64));
        }
        let times = |h: &History| (0..h.len()).map(|i| h.get(i).time).collect::<Vec<_>>();
        assert_eq!(times(&restored), times(&long));
        assert!(
            long.get(0).time <= 11.8 - 5.0,
            "the record reaches back the span"
        );
        let empty = bincode::serialize(&History::new(0.0)).unwrap();
        assert!(empty.len() <= 16, "{} bytes", empty.len());
        // More samples than the capacity: refused, not truncated.
        #[derive(Serialize)]
        struct Forged {
            spacing: f64,
            samples: Vec<Sample>,
        }
        let forged = Forged {
            spacing: 0.1,
            samples: vec![Sample::default(); HISTORY_CAPACITY + 1],
        };
        let bytes = bincode::serialize(&forged).unwrap();
        assert!(bincode::deserialize::<History>(&bytes).is_err());
    }

    #[test]
    fn linear_interpolates_and_holds_the_ends() {
        let mut h = History::new(1.0);
        for (t, v) in [(0.0, 0.0), (0.5, 1.0), (1.0, 3.0)] {
            h.push(Sample {
                time: t,
                command: Vector3::repeat(v),
                model_rate: Vector3::repeat(-2.0 * v),
                ..Sample::default()
            });
        }
        for (t, want) in [(0.25, 0.5), (0.75, 2.0), (-1.0, 0.0), (2.0, 3.0)] {
            let (command, model_rate) = h.linear(t).unwrap();
            assert_relative_eq!(command[0], want);
            assert_relative_eq!(model_rate[2], -2.0 * want);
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
    fn the_ground_track_rate_is_that_of_atan2_and_zero_without_ground_speed() {
        // A velocity turning at 0.1 rad/s: v = 15 (cos, sin) of 0.3 rad, v' = 0.1 x v rotated.
        let (s, c) = 0.3f64.sin_cos();
        let v = Vector3::new(15.0 * c, 15.0 * s, -1.0);
        let dv = Vector3::new(-1.5 * s, 1.5 * c, 0.4);
        assert_relative_eq!(ground_track_rate(&v, &dv), 0.1, epsilon = 1e-12);
        // No ground speed (a hover in the wind): no course to turn, 0 rather than 0/0.
        assert_eq!(ground_track_rate(&Vector3::zeros(), &dv), 0.0);
        assert_eq!(ground_track_rate(&Vector3::new(1e-4, 0.0, 0.0), &dv), 0.0);
    }

    #[test]
    fn validation_names_the_parameter() {
        assert_eq!(Compensation::default().validate(), Ok(()));
        let c = Compensation {
            latency: 5.5,
            ..Compensation::default()
        };
        assert!(c.validate().unwrap_err().contains("link.latency"));
        let c = Compensation {
            course_time_constant: f64::NAN,
            ..Compensation::default()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .contains("autopilot.courseTimeConstant"));
        let c = Compensation {
            altitude_time_constant: -1.0,
            ..Compensation::default()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .contains("autopilot.altitudeTimeConstant"));
    }

    /// The fits that must agree on noise-free data.
    const FITS: [LagFit; 2] = [LagFit::Instrumental, LagFit::LeastSquares];

    /// A first-order course hold (heading-rate form) in a steady turn, flown exactly: the
    /// estimator recovers its time constant whatever lead the commands carry.
    #[test]
    fn estimator_recovers_a_first_order_lag_in_a_steady_turn() {
        for (form, t_true) in [(true, 5.0), (false, 2.0)] {
            let mut estimators = [LagEstimator::new(&Vector3::zeros()); 2];
            let (v, w, h) = (15.0, Vector3::new(0.0, 3.0, 0.0), 0.2);
            let (mut psi, omega) = (0.3_f64, 0.075);
            let observe = |t: f64, psi: f64| {
                let vel = Vector3::new(v * psi.cos(), v * psi.sin(), 0.0) + w;
                Observed::new(t, &Vector3::new(0.0, 0.0, -100.0 - 0.5 * t), &vel, &w)
            };
            for e in &mut estimators {
                e.restart(observe(0.0, psi));
            }
            for k in 0..1500 {
                let t = k as f64 * h;
                let o = observe(t, psi);
                // The command carries some lead of its own (here T·ω exactly, but the
                // estimate must not depend on it); altitude climbs at 0.5 m/s.
                let chi_c = o.course + t_true * omega;
                // Integrate the channel over the step with a fine Euler.
                for _ in 0..20 {
                    let vel = Vector3::new(v * psi.cos(), v * psi.sin(), 0.0) + w;
                    let chi = vel[1].atan2(vel[0]);
                    let rate = if form {
                        // Bank K e, ψ′ = (g/V) tan(K e), K = V_ref/(g T) at V = V_ref.
                        let k = v / (GRAVITY * t_true);
                        GRAVITY / v * (k * wrap(chi_c - chi)).tan()
                    } else {
                        // χ′ = (χ_c − χ)/T, mapped to ψ′ through dχ/dψ = V (v·e_ψ)/V_g².
                        let dchi_dpsi =
                            v * (vel[0] * psi.cos() + vel[1] * psi.sin()) / vel.norm_squared();
                        wrap(chi_c - chi) / t_true / dchi_dpsi
                    };
                    psi += rate * h / 20.0;
                }
                let now = observe(t + h, psi);
                let cmd = Vector3::new(v, chi_c, 100.0 + 0.5 * (t + 0.5 * h) + 0.5 * 3.0);
                // The model's rates: the turn (in the regressand's units) and the climb.
                let turn = if form {
                    GRAVITY / v * (v * omega / GRAVITY).atan()
                } else {
                    omega
                };
                let model_rate = Vector3::new(0.0, turn, 0.5);
                for (e, fit) in estimators.iter_mut().zip(FITS) {
                    e.update(now, &cmd, &model_rate, form.then_some(v), fit);
                }
            }
            for (e, fit) in estimators.iter().zip(FITS) {
                let got = e.time_constants();
                assert_relative_eq!(got[1], t_true, max_relative = 0.05);
                // Altitude: h′ = 0.5 m/s with h_c − h = 1.5 m: T = 3 s.
                assert_relative_eq!(got[2], 3.0, max_relative = 0.05);
                // Airspeed never excited: stays at the told 0.
                assert_eq!(got[0], 0.0, "{fit:?}");
            }
        }
    }

    /// Flies a type-2 course loop with the estimate `fit` fed back as a lead; the largest
    /// course estimate and the estimator at the end.
    fn fly_type_2_course_loop(fit: LagFit) -> (f64, LagEstimator) {
        let mut est = LagEstimator::new(&Vector3::zeros());
        let (v, w, h) = (20.0, Vector3::zeros(), 0.2);
        let (kp, ki) = (0.8, 0.15);
        let (mut chi, mut integral) = (0.0_f64, 0.0_f64);
        let reference = |t: f64| {
            (
                0.05 * t + 3.0 * (0.02 * t).sin(),
                0.05 + 0.06 * (0.02 * t).cos(),
            )
        };
        let observe = |t: f64, chi: f64| {
            let vel = Vector3::new(v * chi.cos(), v * chi.sin(), 0.0);
            Observed::new(t, &Vector3::new(0.0, 0.0, -100.0), &vel, &w)
        };
        est.restart(observe(0.0, chi));
        let mut worst = 0.0_f64;
        for k in 0..2000 {
            let t = k as f64 * h;
            let (r, r_dot) = reference(t + 0.5 * h);
            let chi_c = r + est.estimate[1] * r_dot;
            for _ in 0..20 {
                let e = chi_c - chi;
                integral += e * h / 20.0;
                chi += (kp * e + ki * integral) * h / 20.0;
            }
            let model_rate = Vector3::new(0.0, r_dot, 0.0);
            est.update(
                observe(t + h, chi),
                &Vector3::new(v, chi_c, 100.0),
                &model_rate,
                None,
                fit,
            );
            worst = worst.max(est.estimate[1]);
        }
        (worst, est)
    }

    /// A type-2 course loop (PI on the course error: no steady lag behind a ramp) in a turn
    /// whose rate varies, with the estimate fed back as a lead as the controller does: the
    /// fitted lag stays near 0 instead of running to [`MAX_TIME_CONSTANT`] (issue 8's first 1/â
    /// fit does run away).
    #[test]
    fn estimator_sees_no_lag_on_a_loop_with_integral_action() {
        for fit in [
            LagFit::Instrumental,
            LagFit::LeastSquares,
            LagFit::ModelRate,
        ] {
            let (worst, est) = fly_type_2_course_loop(fit);
            assert!(worst < 1.0, "{fit:?}: course estimate reached {worst} s");
            assert!(!est.clipped.iter().any(|&c| c));
            // Airspeed and altitude never move: refused, led with 0.
            assert_eq!([est.estimate[0], est.estimate[2]], [0.0, 0.0]);
            assert!(est.refused[0] && est.refused[2]);
        }
        let (worst, _) = fly_type_2_course_loop(LagFit::InverseRate);
        assert!(worst > 5.0, "1/a fit: {worst} s");
    }

    /// Level flight north at airspeed `v`, 100 m, no wind.
    fn flying_north(t: f64, v: f64) -> Observed {
        let w = Vector3::zeros();
        Observed::new(
            t,
            &Vector3::new(0.0, 0.0, -100.0),
            &Vector3::new(v, 0.0, 0.0),
            &w,
        )
    }

    /// An airspeed channel of T = 2 s following a design model that ramps at 0.05 m/s² for `ramp`
    /// s; then for 200 s either the model holds (`contradicted = false`: the channel goes quiet,
    /// the fit loses its excitation) or it ramps on while the aircraft slows at the same rate
    /// (it no longer follows the model: the correlation test refuses the fit). The estimator at
    /// the end, its airspeed fit refused.
    fn airspeed_channel_after_its_ramp(ramp: f64, contradicted: bool) -> LagEstimator {
        let (t_true, h, a) = (2.0, 0.2, 0.05);
        let mut est = LagEstimator::new(&Vector3::zeros());
        est.restart(flying_north(0.0, 15.0));
        let mut y = 15.0;
        for k in 0..((ramp + 200.0) / h).round() as usize {
            let t = k as f64 * h;
            let rate = if t < ramp || contradicted { a } else { 0.0 };
            let model = 15.0 + a * if contradicted { t } else { t.min(ramp) };
            if t < ramp || !contradicted {
                for _ in 0..20 {
                    y += (model - y) / t_true * h / 20.0;
                }
            } else {
                y -= a * h;
            }
            est.update(
                flying_north(t + h, y),
                &Vector3::new(model + 0.5 * h * rate, 0.0, 100.0),
                &Vector3::new(rate, 0.0, 0.0),
                None,
                LagFit::Instrumental,
            );
        }
        assert!(
            est.refused[0],
            "ramp {ramp} s, contradicted {contradicted}: the fit must be refused"
        );
        est
    }

    /// docs §3: a fit used without a refusal for a whole memory is kept when the fit then loses
    /// confidence; one used for less is dropped to 0.
    #[test]
    fn a_lag_fitted_for_a_memory_is_kept_when_the_fit_loses_confidence() {
        // Fitted for 20 s, then contradicted: refused before a memory of use, dropped.
        let early = airspeed_channel_after_its_ramp(40.0, true);
        assert_eq!((early.estimate[0], early.used_for[0]), (0.0, 0.0));
        // Fitted for 60 s, then contradicted: the fit runs to the clip before it is refused,
        // so it is not kept either (a lag model that broke down).
        assert_eq!(airspeed_channel_after_its_ramp(80.0, true).estimate[0], 0.0);
        // Fitted for 100 s, then the channel goes quiet: refused for want of excitation, kept.
        let kept = airspeed_channel_after_its_ramp(ESTIMATOR_SETTLING + 80.0, false);
        assert_relative_eq!(kept.estimate[0], 2.0, max_relative = 0.1);
    }

    /// One estimator per fit of [`FITS`], started in level flight at `v`.
    fn started_at(v: f64) -> [LagEstimator; 2] {
        let mut estimators = [LagEstimator::new(&Vector3::zeros()); 2];
        for e in &mut estimators {
            e.restart(flying_north(0.0, v));
        }
        estimators
    }

    /// A first-order airspeed channel, T = 2 s, pushed by gusts (a random acceleration, new
    /// every step) that the design model does not see, led with the instrumental estimate as
    /// the controller does. The gusts are noise in the measured rate r: least squares Σxr/Σr²
    /// is attenuated towards 0, the instrumental fit Σxz/Σrz with the model's rate z is not
    /// (docs (C7)). Both are averaged over the last 300 s (the 60 s memory leaves each estimate
    /// a few percent of scatter).
    #[test]
    fn the_instrumental_fit_is_not_attenuated_by_gusts_in_the_measured_rate() {
        use crate::plant::turbulence::Rng;
        let (t_true, h, sub) = (2.0, 0.2, 20);
        let mut rng = Rng::new(7);
        let mut v = 15.0_f64;
        let model = |t: f64| (15.0 + 3.0 * (0.3 * t).sin(), 0.9 * (0.3 * t).cos());
        let mut estimators = started_at(v);
        let (mut signal, mut noise, mut mean, mut refused) = (0.0, 0.0, [0.0; 2], false);
        let steps = 3000;
        for k in 0..steps {
            let t = k as f64 * h;
            let (v_hat, v_hat_dot) = model(t + 0.5 * h);
            let u = v_hat + estimators[0].estimate[0] * v_hat_dot;
            let v_before = v;
            let gust = 1.2 * rng.gaussian();
            for _ in 0..sub {
                v += ((u - v) / t_true + gust) * (h / sub as f64);
            }
            signal += v_hat_dot * v_hat_dot;
            noise += ((v - v_before) / h - v_hat_dot).powi(2);
            let model_rate = Vector3::new(v_hat_dot, 0.0, 0.0);
            let command = Vector3::new(u, 0.0, 100.0);
            for (e, fit) in estimators.iter_mut().zip(FITS) {
                e.update(flying_north(t + h, v), &command, &model_rate, None, fit);
            }
            if k >= steps / 2 {
                for (m, e) in mean.iter_mut().zip(&estimators) {
                    *m += e.estimate[0] / (steps / 2) as f64;
                }
                refused |= estimators[0].refused[0];
            }
        }
        // The gusts dominate the measured rate.
        assert!(noise > 2.0 * signal, "noise {noise}, signal {signal}");
        let [instrumental, least_squares] = mean;
        assert_relative_eq!(instrumental, t_true, max_relative = 0.1);
        assert!(!refused);
        // Attenuation as errors-in-variables predicts: T Σz²/(Σz² + Σ(r − z)²).
        let attenuated = t_true * signal / (signal + noise);
        assert!(least_squares < 0.5 * t_true);
        assert_relative_eq!(least_squares, attenuated, max_relative = 0.15);
    }

    /// An aircraft that does not follow the model's rate (its airspeed swings at a frequency the
    /// model's does not have): the instrument is not relevant, ρ ≈ 0, and the fit is refused
    /// rather than dividing by a vanishing Σrz; least squares on the same data finds the lag.
    #[test]
    fn the_instrumental_fit_is_refused_when_the_aircraft_does_not_follow_the_model() {
        let (t_true, h, sub) = (2.0, 0.2, 20);
        let mut v = 15.0_f64;
        let mut estimators = started_at(v);
        for k in 0..1500 {
            let t = k as f64 * h;
            let u = 15.0 + 2.0 * (0.2 * t).sin();
            for _ in 0..sub {
                v += (u - v) / t_true * (h / sub as f64);
            }
            let model_rate = Vector3::new(0.5 * (0.37 * t).cos(), 0.0, 0.0);
            let command = Vector3::new(u, 0.0, 100.0);
            for (e, fit) in estimators.iter_mut().zip(FITS) {
                e.update(flying_north(t + h, v), &command, &model_rate, None, fit);
            }
        }
        let [instrumental, least_squares] = estimators;
        assert!(instrumental.refused[0]);
        assert_eq!(instrumental.estimate[0], 0.0);
        assert_relative_eq!(least_squares.estimate[0], t_true, max_relative = 0.05);
    }

    /// A lag longer than [`MAX_TIME_CONSTANT`] (an altitude climbing 0.1 m/s, 6 m behind its
    /// command: T = 60 s) is clipped to the limit and reported.
    #[test]
    fn estimator_clips_a_lag_beyond_its_limit_and_says_so() {
        let mut est = LagEstimator::new(&Vector3::zeros());
        let w = Vector3::zeros();
        let observe = |t: f64| {
            Observed::new(
                t,
                &Vector3::new(0.0, 0.0, -100.0 - 0.1 * t),
                &Vector3::new(20.0, 0.0, 0.0),
                &w,
            )
        };
        est.restart(observe(0.0));
        for k in 0..500 {
            let t = k as f64 * 0.2;
            let h_c = 100.0 + 0.1 * (t + 0.1) + 6.0;
            let model_rate = Vector3::new(0.0, 0.0, 0.1);
            est.update(
                observe(t + 0.2),
                &Vector3::new(20.0, 0.0, h_c),
                &model_rate,
                None,
                LagFit::Instrumental,
            );
        }
        assert_eq!(est.estimate[2], MAX_TIME_CONSTANT);
        assert!(est.clipped[2] && !est.refused[2]);
        assert!(est.is_consistent());
    }

    #[test]
    fn reference_accelerations_are_the_second_derivatives_of_the_commands_on_the_reference() {
        use crate::control::InclinedOrbit;
        let orbit = InclinedOrbit::default();
        let wind = Vector3::new(1.0, 3.0, 0.0);
        let commands = |t: f64| {
            let r = orbit.at(t);
            let a = r.velocity - wind;
            Vector3::new(a.norm(), r.velocity[1].atan2(r.velocity[0]), -r.position[2])
        };
        for t in [3.0, 17.0, 40.0] {
            let e = 1e-3;
            let (m, c, p) = (commands(t - e), commands(t), commands(t + e));
            let mut d2 = (p - 2.0 * c + m) / (e * e);
            d2[1] = (wrap(p[1] - c[1]) - wrap(c[1] - m[1])) / (e * e);
            let exact = reference_accelerations(&orbit.at(t), &wind);
            for i in 0..3 {
                assert!(
                    (exact[i] - d2[i]).abs() < 1e-4 * (1.0 + d2[i].abs()),
                    "t = {t}, channel {i}: {} vs finite difference {}",
                    exact[i],
                    d2[i]
                );
            }
        }
    }

    #[test]
    fn a_second_order_lead_adds_t2_times_the_acceleration_and_nothing_at_t2_zero() {
        let envelope = Envelope::default();
        let x = ModelState {
            position: Vector3::zeros(),
            xi: Vector3::new(15.0, 0.0, 0.0),
            phi: 0.0,
        };
        let rates = Vector3::new(0.1, 0.02, 0.3);
        let plain = Vector3::new(15.0, 0.5, 100.0);
        let lags = Vector3::new(2.0, 5.0, 3.0);
        let accel = Vector3::new(0.01, 0.001, 0.02);
        let (first, _) = lead(&envelope, &x, &rates, &plain, &lags, None);
        let zero = Vector3::zeros();
        let (same, _) = lead(&envelope, &x, &rates, &plain, &lags, Some((&zero, &accel)));
        assert_eq!(first, same);
        let t2 = Vector3::new(100.0, 20.0, 80.0);
        let (second, cut) = lead(&envelope, &x, &rates, &plain, &lags, Some((&t2, &accel)));
        assert!(!cut.any());
        for i in 0..3 {
            assert_relative_eq!(second[i], first[i] + t2[i] * accel[i], epsilon = 1e-12);
        }
        // A channel with T = 0 is led by its T₂ alone.
        let (only, _) = lead(&envelope, &x, &rates, &plain, &zero, Some((&t2, &accel)));
        assert_relative_eq!(only[2], plain[2] + t2[2] * accel[2], epsilon = 1e-12);
    }
}
