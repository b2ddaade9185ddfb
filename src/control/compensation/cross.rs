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
