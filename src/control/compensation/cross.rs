//! The airspeed command's effect on the altitude, cancelled in the altitude command
//! (docs/autopilot-compensation.md §2d, (C14)).
//!
//! An autopilot that holds altitude by elevator and airspeed by throttle is not two separate
//! channels on a light aircraft: a throttle change first climbs the aircraft, and a weak
//! altitude hold gives the height back only slowly. Seen from the commands, the altitude
//! answers the airspeed command through a band-pass,
//!
//! h = G_hh(s) h_c + C(s) V_c,   C(s) = G_p · 2ζω_n s / (s² + 2ζω_n s + ω_n²),
//!
//! zero at steady state (the hold wins in the end), largest (G_p, in phase) at ω_n. The
//! controller subtracts C's estimate of that effect from its altitude command,
//! h_c = (led ĥ) − C(s) V_c, with C measured against the altitude hold's own response
//! (the identify command fits C/G_hh), so that what reaches the aircraft's altitude is the
//! led design model.

use super::ESTIMATOR_MIN_CONFIDENCE;
use crate::control::Field;
use nalgebra::{Complex, Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Largest |G_p| of (C14), m per m/s: a 5 m/s airspeed swing may be told to move the altitude by
/// up to 500 m, beyond any aircraft whose hold is worth compensating.
pub const MAX_CROSS_GAIN: f64 = 100.0;
/// Natural frequencies ω_n of (C14) the controller accepts, rad/s: periods from 6 s to 1.7 h.
pub const CROSS_FREQUENCY_RANGE: (f64, f64) = (1e-3, 1.0);
/// Damping ratios ζ of (C14) the controller accepts.
pub const CROSS_DAMPING_RANGE: (f64, f64) = (0.05, 5.0);
/// Largest |C(s) V_c| subtracted from the altitude command, m: beyond it the correction is cut
/// and `saturated` reports it (an airspeed command stuck at an envelope limit must not walk the
/// altitude command away).
pub const MAX_CROSS_CORRECTION: f64 = 50.0;
/// Smallest |Ĝ_p| the online estimate corrects with, m per m/s: below, the coupling moves the
/// altitude by less than a metre per m/s of airspeed command, as on every plant whose altitude
/// hold holds (the identify command's floor too).
pub const MIN_ESTIMATED_CROSS_GAIN: f64 = 1.0;
/// Smallest RMS of the unit band-pass B(s) V_c over the memory for the online estimate, m/s:
/// below, the airspeed commands do not swing enough at ω_n to tell the coupling.
pub const CROSS_MIN_EXCITATION: f64 = 0.1;
/// Memory of the online estimate of G_p, s: two periods of a 0.05 rad/s band-pass.
pub const CROSS_ESTIMATOR_MEMORY: f64 = 250.0;
/// Smallest share of the altitude residual's variance the estimated coupling must explain.
pub const CROSS_MIN_EXPLAINED: f64 = 0.5;
/// Flying time before the online estimate of G_p is used, s.
pub const CROSS_SETTLING: f64 = 60.0;

/// C(s) of (C14) as told (`autopilot.airspeedToAltitude*`); gain 0 = none, the altitude command
/// of the law bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrossCoupling {
    /// G_p, m per m/s (`autopilot.airspeedToAltitudeGain`): |C(jω_n)|, positive when the
    /// aircraft climbs as its airspeed command rises.
    pub gain: f64,
    /// ω_n, rad/s (`autopilot.airspeedToAltitudeFrequency`).
    pub frequency: f64,
    /// ζ (`autopilot.airspeedToAltitudeDamping`).
    pub damping: f64,
}

impl CrossCoupling {
    /// None: gain 0, with the frequency and damping a parameter starts from.
    pub const NONE: Self = Self {
        gain: 0.0,
        frequency: 0.05,
        damping: 0.7,
    };
}

impl Default for CrossCoupling {
    fn default() -> Self {
        Self::NONE
    }
}

impl CrossCoupling {
    /// The same band-pass with gain `gain`.
    pub fn with_gain(&self, gain: f64) -> Self {
        Self { gain, ..*self }
    }

    /// True if the altitude command is corrected.
    pub fn is_active(&self) -> bool {
        self.gain != 0.0
    }

    /// The field outside its range, if any (the FMU's declaration already refuses these; this
    /// keeps the filter finite when the Rust API is used directly).
    pub fn invalid_field(&self) -> Option<Field> {
        let within = |x: f64, (lo, hi): (f64, f64)| x.is_finite() && (lo..=hi).contains(&x);
        if !within(self.gain, (-MAX_CROSS_GAIN, MAX_CROSS_GAIN)) {
            Some(Field::AirspeedToAltitudeGain)
        } else if !within(self.frequency, CROSS_FREQUENCY_RANGE) {
            Some(Field::AirspeedToAltitudeFrequency)
        } else if !within(self.damping, CROSS_DAMPING_RANGE) {
            Some(Field::AirspeedToAltitudeDamping)
        } else {
            None
        }
    }

    /// C(jω), for tests and the docs' frequency responses.
    pub fn response(&self, omega: f64) -> Complex<f64> {
        let (w, z) = (self.frequency, self.damping);
        let s = Complex::new(0.0, omega);
        self.gain * 2.0 * z * w * s / (s * s + 2.0 * z * w * s + w * w)
    }

    fn system(&self) -> Matrix2<f64> {
        let (w, z) = (self.frequency, self.damping);
        Matrix2::new(0.0, 1.0, -w * w, -2.0 * z * w)
    }
}

/// The state of C(s): x = (y, y′) of y″ + 2ζω_n y′ + ω_n² y = V_c, whose output is
/// G_p 2ζω_n y′. Advanced exactly over each step with the command held (zero-order hold).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CrossState {
    x: Vector2<f64>,
}

impl CrossState {
    /// At rest under the command `airspeed` (no correction): y = V_c/ω_n², y′ = 0.
    pub fn at_rest(c: &CrossCoupling, airspeed: f64) -> Self {
        Self {
            x: Vector2::new(airspeed / (c.frequency * c.frequency), 0.0),
        }
    }

    /// Flies `dt` seconds with the command `airspeed` held: x ← x_ss + e^{A dt} (x − x_ss), with
    /// x_ss = (V_c/ω_n², 0) the rest state of that command (exact for a held input).
    pub fn advance(&mut self, c: &CrossCoupling, airspeed: f64, dt: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        let rest = Self::at_rest(c, airspeed).x;
        self.x = rest + (c.system() * dt).exp() * (self.x - rest);
    }

    /// C(s) V_c now, m, before the correction limit.
    pub fn correction(&self, c: &CrossCoupling) -> f64 {
        c.gain * 2.0 * c.damping * c.frequency * self.x[1]
    }

    /// True if the state is finite (a check for deserialized FMU states).
    pub fn is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite())
    }
}

/// Online estimate of G_p of (C14) with `autopilot.estimateLag` (docs §3): per step, the
/// altitude the aircraft missed its sent command by, e = (h_c − C V_c) − h̄, against its rate
/// r = h′ and the unit band-pass b = B(s) V_c: the hold holds h_c + G_p b behind its lag T_h,
/// so e ≈ T_h r − G_p b, fitted by least squares in both (forgotten exponentially) so that a
/// lag not yet estimated is not taken for a coupling. Ĝ_p is used when b swung (RMS ≥
/// [`CROSS_MIN_EXCITATION`]), it is [`ESTIMATOR_MIN_CONFIDENCE`] standard errors from 0,
/// explains at least [`CROSS_MIN_EXPLAINED`] of what the lag leaves, and is a climb with the
/// airspeed command of at least [`MIN_ESTIMATED_CROSS_GAIN`]; otherwise 0, the law's altitude
/// command.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CrossEstimator {
    /// Σe², Σr², Σb², Σre, Σbe, Σrb, Σ1.
    sums: [f64; 7],
    /// Ĝ_p in use, m per m/s (0: none).
    pub gain: f64,
}

impl CrossEstimator {
    /// Adds a step of `dt` s with the altitude residual `e`, m, its rate `r`, m/s, and the unit
    /// band-pass `b`, m/s, after `flown` s of estimation (the lag estimator's clock: nothing is
    /// used before [`CROSS_SETTLING`]).
    pub fn update(
        &mut self,
        band: &CrossCoupling,
        (e, r, b): (f64, f64, f64),
        dt: f64,
        flown: f64,
    ) {
        if !([e, r, b].iter().all(|x| x.is_finite()) && dt > 0.0 && dt.is_finite()) {
            return;
        }
        let forget = (-dt / CROSS_ESTIMATOR_MEMORY).exp();
        for (sum, x) in self
            .sums
            .iter_mut()
            .zip([e * e, r * r, b * b, r * e, b * e, r * b, 1.0])
        {
            *sum = forget * *sum + x;
        }
        // Samples of b closer than its correlation time 1/(2ζω_n) are not independent: the
        // standard error counts one per correlation time.
        let per_sample = (1.0 / (2.0 * band.damping * band.frequency * dt)).max(1.0);
        self.gain = if flown < CROSS_SETTLING {
            0.0
        } else {
            self.fit(per_sample)
        };
    }

    /// Ĝ_p if the data tell it, else 0.
    fn fit(&self, per_sample: f64) -> f64 {
        let [see, srr, sbb, sre, sbe, srb, n] = self.sums;
        let excited = n > 3.0 && sbb / n >= CROSS_MIN_EXCITATION * CROSS_MIN_EXCITATION;
        if !excited {
            return 0.0;
        }
        // e = T r + a b, a = −G_p: the normal equations, or b alone if r never moved.
        let det = srr * sbb - srb * srb;
        let (a, variance, left_by_lag, residual) = if srr > 0.0 && det > 1e-9 * srr * sbb {
            let t = (sre * sbb - srb * sbe) / det;
            let a = (srr * sbe - srb * sre) / det;
            let residual = (see - t * sre - a * sbe).max(0.0);
            (
                a,
                residual / (n - 2.0) * srr / det,
                see - sre * sre / srr,
                residual,
            )
        } else {
            let a = sbe / sbb;
            let residual = (see - a * sbe).max(0.0);
            (a, residual / (n - 1.0) / sbb, see, residual)
        };
        let gain = -a;
        let se = (variance * per_sample).sqrt();
        let confident = se == 0.0 || gain.abs() >= ESTIMATOR_MIN_CONFIDENCE * se;
        let explained = if left_by_lag > 0.0 {
            1.0 - residual / left_by_lag
        } else {
            0.0
        };
        if confident && explained >= CROSS_MIN_EXPLAINED && gain >= MIN_ESTIMATED_CROSS_GAIN {
            gain.min(MAX_CROSS_GAIN)
        } else {
            0.0
        }
    }

    /// True if every number is finite and the gain in range (deserialized FMU states).
    pub fn is_consistent(&self) -> bool {
        self.sums.iter().all(|x| x.is_finite()) && self.gain.abs() <= MAX_CROSS_GAIN
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const COUPLING: CrossCoupling = CrossCoupling {
        gain: 9.45,
        frequency: 0.054,
        damping: 0.4,
    };

    /// Drives the state with a sine u = a sin(ωt) held over steps `dt` and returns the complex
    /// gain of the correction against u, from the last `periods` periods (a discrete Fourier
    /// coefficient ratio).
    fn measured_gain(c: &CrossCoupling, omega: f64, dt: f64) -> Complex<f64> {
        let period = std::f64::consts::TAU / omega;
        let settle = (20.0 / (c.damping * c.frequency)).max(period);
        let per = (period / dt).round() as usize;
        let total = (settle / dt).ceil() as usize + 4 * per;
        let mut state = CrossState::at_rest(c, 0.0);
        let mut num = Complex::<f64>::new(0.0, 0.0);
        for k in 0..total {
            // The input held over a step is its value at the step's middle: no half-step delay.
            let t_mid = (k as f64 + 0.5) * dt;
            state.advance(c, (omega * t_mid).sin(), dt);
            if k >= total - 4 * per {
                let t = (k + 1) as f64 * dt;
                let e = Complex::from_polar(1.0, -omega * t);
                num += state.correction(c) * e;
            }
        }
        // u = sin(ωt) has Fourier coefficient 1/(2j) against e^{−jωt}: gain = 2j·num/N.
        num * Complex::new(0.0, 2.0) / (4 * per) as f64
    }

    #[test]
    fn the_filter_has_the_band_pass_response_of_c14() {
        for omega in [0.01, 0.027, 0.054, 0.1, 0.3] {
            let measured = measured_gain(&COUPLING, omega, 0.2);
            let exact = COUPLING.response(omega);
            // The zero-order hold of a sine sampled every 0.2 s: within 1 % up to 0.3 rad/s.
            assert_relative_eq!(measured.norm(), exact.norm(), max_relative = 0.01);
            assert!(
                (measured.arg() - exact.arg()).abs() < 0.01,
                "phase at {omega}"
            );
        }
        // At ω_n the gain is G_p, in phase.
        let at_peak = COUPLING.response(COUPLING.frequency);
        assert_relative_eq!(at_peak.re, COUPLING.gain, max_relative = 1e-12);
        assert!(at_peak.im.abs() < 1e-12);
    }

    #[test]
    fn a_held_command_leaves_no_correction_at_steady_state() {
        let mut state = CrossState::at_rest(&COUPLING, 45.0);
        assert_eq!(state.correction(&COUPLING), 0.0);
        // A 2 m/s step: the correction rises, then decays to 0 (the band-pass has no DC gain).
        let mut largest: f64 = 0.0;
        for _ in 0..20_000 {
            state.advance(&COUPLING, 47.0, 0.2);
            largest = largest.max(state.correction(&COUPLING).abs());
        }
        assert!(largest > 2.0 * COUPLING.gain * 0.3, "peak {largest}");
        assert!(state.correction(&COUPLING).abs() < 1e-9 * largest);
    }

    #[test]
    fn one_long_step_equals_many_short_ones() {
        // Exact discretization: the state does not depend on how a held command is cut.
        let (mut one, mut many) = (
            CrossState::at_rest(&COUPLING, 40.0),
            CrossState::at_rest(&COUPLING, 40.0),
        );
        one.advance(&COUPLING, 50.0, 10.0);
        for _ in 0..1000 {
            many.advance(&COUPLING, 50.0, 0.01);
        }
        assert_relative_eq!(one.x, many.x, max_relative = 1e-9);
    }

    #[test]
    fn invalid_fields_are_named() {
        let bad = |f: fn(&mut CrossCoupling)| {
            let mut c = COUPLING;
            f(&mut c);
            c.invalid_field()
        };
        assert_eq!(COUPLING.invalid_field(), None);
        assert_eq!(
            bad(|c| c.gain = f64::NAN),
            Some(Field::AirspeedToAltitudeGain)
        );
        assert_eq!(
            bad(|c| c.gain = -2.0 * MAX_CROSS_GAIN),
            Some(Field::AirspeedToAltitudeGain)
        );
        assert_eq!(
            bad(|c| c.frequency = 0.0),
            Some(Field::AirspeedToAltitudeFrequency)
        );
        assert_eq!(
            bad(|c| c.damping = f64::INFINITY),
            Some(Field::AirspeedToAltitudeDamping)
        );
    }

    /// Feeds `seconds` of e = T r − G b + w at 5 Hz: b = a sin(0.05 t), the aircraft's climb
    /// rate r a sine of the same frequency 1 rad out of phase (a lag the fit must not take for
    /// the coupling), T = 4 s, and a slower wander w of amplitude `wander`.
    fn estimated(gain: f64, a: f64, wander: f64, seconds: f64) -> CrossEstimator {
        let mut estimator = CrossEstimator::default();
        let dt = 0.2;
        for k in 0..(seconds / dt) as usize {
            let t = k as f64 * dt;
            let (b, r) = (a * (0.05 * t).sin(), 0.5 * (0.05 * t + 1.0).sin());
            let e = 4.0 * r - gain * b + wander * (0.013 * t).sin();
            estimator.update(&CrossCoupling::NONE, (e, r, b), dt, t + dt);
        }
        estimator
    }

    #[test]
    fn the_online_estimate_finds_the_gain_beside_a_lag_and_through_a_wander() {
        for gain in [6.0, 9.45, 25.0] {
            let e = estimated(gain, 2.0, 5.0, 900.0);
            assert_relative_eq!(e.gain, gain, max_relative = 0.1);
            assert!(e.is_consistent());
        }
    }

    #[test]
    fn the_online_estimate_uses_nothing_it_cannot_tell() {
        // Below the floor, a descent with the airspeed command, unexcited, buried in the
        // wander, or before the settling time: 0.
        assert_eq!(
            estimated(0.9 * MIN_ESTIMATED_CROSS_GAIN, 2.0, 0.0, 900.0).gain,
            0.0
        );
        assert_eq!(estimated(-9.45, 2.0, 0.0, 900.0).gain, 0.0);
        assert_eq!(
            estimated(9.45, 0.5 * CROSS_MIN_EXCITATION, 0.0, 900.0).gain,
            0.0
        );
        assert_eq!(estimated(2.0, 0.3, 20.0, 900.0).gain, 0.0);
        assert_eq!(estimated(9.45, 2.0, 0.0, 0.9 * CROSS_SETTLING).gain, 0.0);
        assert_relative_eq!(
            estimated(9.45, 2.0, 0.0, 1.1 * CROSS_SETTLING).gain,
            9.45,
            max_relative = 1e-6
        );
        // A gain beyond the declared range is clipped to it.
        assert_eq!(
            estimated(3.0 * MAX_CROSS_GAIN, 2.0, 0.0, 900.0).gain,
            MAX_CROSS_GAIN
        );
    }

    #[test]
    fn the_online_estimate_skips_steps_it_cannot_use() {
        let before = estimated(9.45, 2.0, 5.0, 300.0);
        let band = CrossCoupling::NONE;
        for (x, dt) in [
            ((f64::NAN, 0.0, 1.0), 0.2),
            ((1.0, f64::INFINITY, 1.0), 0.2),
            ((1.0, 0.0, f64::NEG_INFINITY), 0.2),
            ((1.0, 0.0, 1.0), 0.0),
            ((1.0, 0.0, 1.0), -0.2),
        ] {
            let mut after = before;
            after.update(&band, x, dt, 300.0);
            assert_eq!(after, before);
        }
        let mut broken = before;
        broken.gain = 2.0 * MAX_CROSS_GAIN;
        assert!(!broken.is_consistent());
    }

    /// A step that is not a finite positive length — none, backwards, unbounded, NaN — flies
    /// nothing: the state is left bit for bit (it is not run backwards, or to NaN), and the
    /// next real step goes on from it.
    #[test]
    fn a_step_of_no_finite_positive_length_leaves_the_state_as_it_was() {
        // A state partway through the answer to a step from 0.1 to 50 m/s.
        let mut state = CrossState::at_rest(&COUPLING, 0.1);
        state.advance(&COUPLING, 50.0, 7.0);
        assert!(state.correction(&COUPLING).abs() > 1.0);
        for dt in [
            0.0,
            -0.0,
            -0.2,
            -1e3,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NAN,
        ] {
            let mut s = state;
            s.advance(&COUPLING, 50.0, dt);
            assert_eq!(s, state, "dt = {dt}");
        }
    }

    /// A state that flying finite commands makes is finite; one with a non-finite y or y′ (a
    /// corrupted FMU state) is not, and the controller refuses it.
    #[test]
    fn a_state_with_a_non_finite_component_is_not_finite() {
        let mut state = CrossState::at_rest(&COUPLING, 45.0);
        assert!(state.is_finite());
        state.advance(&COUPLING, 47.0, 3.0);
        assert!(state.is_finite() && state.x[1] != 0.0);
        for i in 0..2 {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut s = state;
                s.x[i] = bad;
                assert!(!s.is_finite(), "x[{i}] = {bad}");
            }
        }
    }
}
