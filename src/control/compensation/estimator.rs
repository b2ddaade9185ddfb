//! The online lag estimator: the channel time constants fitted while flying (docs §3, (C7)).

use super::{
    LagFit, ESTIMATOR_MEMORY, ESTIMATOR_MIN_CONFIDENCE, ESTIMATOR_MIN_CORRELATION,
    ESTIMATOR_MIN_EXCITATION, ESTIMATOR_SETTLING, MAX_TIME_CONSTANT,
};
use crate::airframe::GRAVITY;
use crate::angle::wrap_angle as wrap;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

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
    /// flying `command` = (V_c, χ_c, h_c) led at the model rates `model_rate`
    /// ([`super::lead_rates`]). Returns the altitude channel's x = h_c − h̄ and rate h′ over
    /// the step (for the coupling estimate, [`super::cross::CrossEstimator`]).
    pub fn update(
        &mut self,
        now: Observed,
        command: &Vector3<f64>,
        model_rate: &Vector3<f64>,
        heading_rate_airspeed: Option<f64>,
        how: LagFit,
    ) -> Option<(f64, f64)> {
        let before = self.previous.replace(now)?;
        let dt = now.time - before.time;
        if dt.is_nan() || dt <= 0.0 {
            return None;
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
        Some((lags[2], rates[2]))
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

    /// Time flown since the estimator started, s.
    pub fn flown(&self) -> f64 {
        self.flown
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

    /// An estimator told `told` that has flown 30 s of an airspeed ramp of `slope` m/s², the
    /// command `ahead` m/s ahead of the airspeed: the lag behind the step's mean airspeed is
    /// x = ahead + slope · 0.1 s, so T = x / slope exactly. The design model's rate is
    /// `instrument` · slope.
    fn ramp_flown(told: f64, ahead: f64, slope: f64, instrument: f64, how: LagFit) -> LagEstimator {
        let mut est = LagEstimator::new(&Vector3::new(told, 0.0, 0.0));
        est.restart(flying_north(0.0, 15.0));
        for k in 1..=150 {
            let t = k as f64 * 0.2;
            est.update(
                flying_north(t, 15.0 + slope * t),
                &Vector3::new(15.0 + ahead + slope * t, 0.0, 100.0),
                &Vector3::new(instrument * slope, 0.0, 0.0),
                None,
                how,
            );
        }
        est
    }

    /// [`ramp_flown`] with T = 2.1 s, instrumental (every sum non-zero).
    fn after_a_ramp() -> LagEstimator {
        ramp_flown(0.0, 0.1, 0.05, 1.0, LagFit::Instrumental)
    }

    /// Issue 8's first fit (kept for comparison), T̂ = 1/â with â = Σxr/Σx²: on a ramp exact,
    /// clipped to [`MAX_TIME_CONSTANT`] and reported beyond it, and the last estimate held (not
    /// dropped to 0) while the lag is too small to excite it (RMS x < 0.1 m/s) or of the wrong
    /// sign.
    #[test]
    fn the_inverse_rate_fit_is_exact_on_a_ramp_clipped_beyond_the_limit_and_held_unexcited() {
        let inverse =
            |ahead: f64, slope: f64| ramp_flown(7.0, ahead, slope, 1.0, LagFit::InverseRate);
        let fitted = inverse(0.1, 0.05);
        assert_relative_eq!(fitted.estimate[0], 2.1, max_relative = 1e-9);
        assert!(!fitted.clipped[0]);
        let long = inverse(5.99, 0.1);
        assert_eq!(long.estimate[0], MAX_TIME_CONSTANT);
        assert!(long.clipped[0]);
        // x = 0.025 m/s: RMS below 0.1 m/s. x = −0.105 m/s: â < 0. x = 0.5 m/s at a constant
        // airspeed: â = 0 (no 1/0). All hold the told 7 s.
        for (ahead, slope) in [(0.02, 0.05), (-0.11, 0.05), (0.5, 0.0)] {
            let held = inverse(ahead, slope);
            assert_eq!((held.estimate[0], held.clipped[0]), (7.0, false));
        }
    }

    /// The first update flies the step from the observation the estimator was restarted at;
    /// without a restart it only starts the clock.
    #[test]
    fn the_first_step_is_flown_from_the_restarts_observation() {
        let mut fresh = LagEstimator::new(&Vector3::zeros());
        let mut restarted = fresh;
        restarted.restart(flying_north(2.0, 15.0));
        for e in [&mut fresh, &mut restarted] {
            e.update(
                flying_north(2.2, 15.01),
                &Vector3::new(15.1, 0.0, 100.0),
                &Vector3::new(0.05, 0.0, 0.0),
                None,
                LagFit::Instrumental,
            );
        }
        assert_eq!((fresh.flown, fresh.weight), (0.0, [0.0; 3]));
        assert_relative_eq!(restarted.flown, 0.2, epsilon = 1e-12);
        // One step of weight 1 in every channel.
        assert_eq!(restarted.weight, [1.0; 3]);
    }

    /// An observation earlier than the previous one (time went back), at the same time or
    /// without a time (NaN) adds nothing: the estimator is unchanged bit for bit but for the
    /// observation it remembers.
    #[test]
    fn a_step_back_in_time_of_no_length_or_without_a_time_adds_nothing() {
        let est = after_a_ramp();
        let forgetting_previous = |e: &LagEstimator| LagEstimator {
            previous: None,
            ..*e
        };
        for t in [29.0, 30.0, f64::NAN] {
            let mut e = est;
            e.update(
                flying_north(t, 16.0),
                &Vector3::new(16.2, 0.1, 101.0),
                &Vector3::new(0.05, 0.01, 0.2),
                None,
                LagFit::Instrumental,
            );
            assert_eq!(
                forgetting_previous(&e),
                forgetting_previous(&est),
                "t = {t}"
            );
        }
    }

    /// An airspeed ramp of 0.05 m/s² flown 0.105 m/s behind its command: x = T r exactly with
    /// T = 2.1 s, fitted with no residual, used and not reported clipped; the course and the
    /// altitude never move and are refused, led with 0.
    #[test]
    fn a_lag_inside_the_clip_is_used_and_not_reported_clipped() {
        let est = after_a_ramp();
        assert_relative_eq!(est.estimate[0], 2.1, max_relative = 1e-9);
        assert_eq!((est.refused[0], est.clipped[0]), (false, false));
        assert_eq!([est.estimate[1], est.estimate[2]], [0.0, 0.0]);
        assert!(est.refused[1] && est.refused[2] && !est.clipped[1] && !est.clipped[2]);
    }

    /// The same ramp with a command that also alternates ±1 m/s from step to step: the fit is
    /// still T̂ ≈ 2.1 s > 0, but its standard error is ≈ 1/(√n · 0.05 m/s²) ≈ 1.8 s with the
    /// n ≈ 118 steps the forgetting leaves, so T̂ is ≈ 1.2 < [`ESTIMATOR_MIN_CONFIDENCE`]
    /// standard errors from 0: refused, led with 0 (docs (C7)).
    #[test]
    fn a_positive_lag_the_fit_cannot_tell_from_zero_is_refused() {
        let mut est = LagEstimator::new(&Vector3::zeros());
        est.restart(flying_north(0.0, 15.0));
        for k in 1..=150 {
            let t = k as f64 * 0.2;
            let wobble = if k % 2 == 0 { 1.0 } else { -1.0 };
            est.update(
                flying_north(t, 15.0 + 0.05 * t),
                &Vector3::new(15.1 + 0.05 * t + wobble, 0.0, 100.0),
                &Vector3::new(0.05, 0.0, 0.0),
                None,
                LagFit::Instrumental,
            );
        }
        let (fit, confidence) = est.fit(0, LagFit::Instrumental);
        assert!(fit > 1.5 && fit < 2.7, "fit {fit}");
        assert!(
            confidence < ESTIMATOR_MIN_CONFIDENCE,
            "confidence {confidence}"
        );
        assert!(est.refused[0] && !est.clipped[0]);
        assert_eq!(est.estimate[0], 0.0);
    }

    /// A step with a non-finite lag (a NaN command) or a non-finite instrument (a NaN model
    /// rate) in one channel adds nothing to that channel — its sums stay bit for bit — while
    /// the other channels take the step; the estimator stays consistent.
    #[test]
    fn a_non_finite_channel_skips_the_step_and_leaves_the_others_to_take_it() {
        let before = after_a_ramp();
        let sums = |e: &LagEstimator, i: usize| {
            [
                e.sxy[i],
                e.syy[i],
                e.sxx[i],
                e.sxz[i],
                e.syz[i],
                e.szz[i],
                e.weight[i],
            ]
        };
        let (good_command, good_rate) =
            (Vector3::new(16.7, 0.0, 100.0), Vector3::new(0.05, 0.0, 0.0));
        for (i, command, rate) in [
            (0, Vector3::new(f64::NAN, 0.0, 100.0), good_rate),
            (0, good_command, Vector3::new(f64::NAN, 0.0, 0.0)),
            (2, Vector3::new(16.7, 0.0, f64::INFINITY), good_rate),
            (1, good_command, Vector3::new(0.05, f64::NAN, 0.0)),
        ] {
            let mut e = before;
            e.update(
                flying_north(30.2, 16.51),
                &command,
                &rate,
                None,
                LagFit::Instrumental,
            );
            assert_eq!(sums(&e, i), sums(&before, i), "channel {i}");
            for j in (0..3).filter(|&j| j != i) {
                assert_relative_eq!(
                    e.weight[j],
                    before.weight[j] * (-0.2 / ESTIMATOR_MEMORY).exp() + 1.0,
                    max_relative = 1e-12
                );
            }
            assert!(e.is_consistent());
        }
    }

    /// A channel flown exactly on its command (x ≡ 0 while its rate swings ±5 m/s² with the
    /// model's: T̂ = 0 with no residual) has no lag to lead: refused and led with 0, and no
    /// time of use is counted towards the memory that keeps a later fit.
    #[test]
    fn a_channel_flown_exactly_on_its_command_is_refused_and_counts_no_use() {
        let mut est = LagEstimator::new(&Vector3::zeros());
        est.restart(flying_north(0.0, 15.0));
        for k in 1..=150 {
            let (v, r) = if k % 2 == 0 {
                (15.0, -5.0)
            } else {
                (16.0, 5.0)
            };
            est.update(
                flying_north(k as f64 * 0.2, v),
                &Vector3::new(15.5, 0.0, 100.0),
                &Vector3::new(r, 0.0, 0.0),
                None,
                LagFit::Instrumental,
            );
        }
        assert_eq!(est.fit(0, LagFit::Instrumental).0, 0.0);
        assert!(est.refused[0]);
        assert_eq!((est.estimate[0], est.used_for[0]), (0.0, 0.0));
    }

    /// Least squares Σxr/Σr² needs only the measured rate: on the T = 2.1 s ramp with a design
    /// model that does not move (z ≡ 0) it still finds T, where the instrumental and the
    /// model-rate fits have no instrument and refuse.
    #[test]
    fn least_squares_needs_only_the_measured_rate_to_be_excited() {
        let fitted = |how| ramp_flown(0.0, 0.1, 0.05, 0.0, how);
        let least_squares = fitted(LagFit::LeastSquares);
        assert_relative_eq!(least_squares.estimate[0], 2.1, max_relative = 1e-9);
        assert!(!least_squares.refused[0]);
        for how in [LagFit::Instrumental, LagFit::ModelRate] {
            let e = fitted(how);
            assert!(e.refused[0], "{how:?}");
            assert_eq!(e.estimate[0], 0.0);
        }
    }

    /// A flown estimator is consistent (with the unused channels' times of use at 0, and before
    /// any observation); each single number that flying could not have made — a non-finite
    /// remembered observation, flown time, time of use or sum, a negative time of use, an
    /// estimate outside [0, MAX_TIME_CONSTANT] — makes it inconsistent (a restored FMU state).
    #[test]
    fn an_estimator_that_flying_could_not_have_made_is_inconsistent() {
        let flown = after_a_ramp();
        assert!(flown.is_consistent());
        assert!(flown.used_for[0] > 0.0 && flown.used_for[1] == 0.0);
        assert!(LagEstimator::new(&Vector3::new(0.0, MAX_TIME_CONSTANT, 1.0)).is_consistent());
        type Fault = fn(&mut LagEstimator, f64);
        fn previous(e: &mut LagEstimator) -> &mut Observed {
            e.previous.as_mut().unwrap()
        }
        let faults: [(&str, Fault); 15] = [
            ("previous time", |e, x| previous(e).time = x),
            ("previous airspeed", |e, x| previous(e).airspeed = x),
            ("previous course", |e, x| previous(e).course = x),
            ("previous heading", |e, x| previous(e).heading = x),
            ("previous altitude", |e, x| previous(e).altitude = x),
            ("flown", |e, x| e.flown = x),
            ("used_for", |e, x| e.used_for[2] = x),
            ("sxy", |e, x| e.sxy[1] = x),
            ("syy", |e, x| e.syy[2] = x),
            ("sxx", |e, x| e.sxx[0] = x),
            ("sxz", |e, x| e.sxz[1] = x),
            ("syz", |e, x| e.syz[2] = x),
            ("szz", |e, x| e.szz[0] = x),
            ("weight", |e, x| e.weight[1] = x),
            ("estimate", |e, x| e.estimate[1] = x),
        ];
        for (what, fault) in faults {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut e = flown;
                fault(&mut e, x);
                assert!(!e.is_consistent(), "{what} = {x}: taken as consistent");
            }
        }
        for (what, fault, x) in [
            ("a negative time of use", faults[6].1, -1e-9),
            ("a negative estimate", faults[14].1, -1e-9),
            (
                "an estimate beyond the clip",
                faults[14].1,
                MAX_TIME_CONSTANT + 1e-9,
            ),
        ] {
            let mut e = flown;
            fault(&mut e, x);
            assert!(!e.is_consistent(), "{what}: taken as consistent");
        }
    }

    /// Each fit's T̂ and confidence T̂/se(T̂), from the exponentially forgotten sums, against
    /// the same computed directly from the steps' lags x, measured rates r and model rates z
    /// (weights e^{−(t_N − t_k)/memory}): instrumental T̂ = Σxz/Σrz with se² = Σ(x − T̂r)²/(n − 1)
    /// · Σz²/(Σrz)², model rate T̂ = Σxz/Σz² with se² = Σ(x − T̂z)²/(n − 1)/Σz², least squares
    /// T̂ = Σxr/Σr² with se² = Σ(x − T̂r)²/(n − 1)/Σr², n = Σ weights. The airspeed swings, the
    /// command lags it by ≈ 2.1 s plus an irregular error, and the model's rate is not the
    /// measured one, so the three fits and their residuals all differ.
    #[test]
    fn each_fit_and_its_confidence_are_those_of_its_weighted_residuals() {
        let (dt, steps) = (0.2, 150);
        let airspeed = |k: usize| 15.0 + 0.5 * (0.3 * k as f64).sin() + 0.01 * k as f64;
        let lag = |k: usize, r: f64| 2.1 * r + 0.3 * (1.7 * k as f64).sin();
        let model_rate = |k: usize, r: f64| 0.8 * r + 0.2 * (0.9 * k as f64).cos();
        for how in [
            LagFit::Instrumental,
            LagFit::ModelRate,
            LagFit::LeastSquares,
        ] {
            let mut est = LagEstimator::new(&Vector3::zeros());
            est.restart(flying_north(0.0, airspeed(0)));
            let mut steps_taken = Vec::new();
            for k in 1..=steps {
                let now = flying_north(k as f64 * dt, airspeed(k));
                let before = flying_north((k - 1) as f64 * dt, airspeed(k - 1));
                let r = (now.airspeed - before.airspeed) / dt;
                let mean = 0.5 * (now.airspeed + before.airspeed);
                let (x, z) = (lag(k, r), model_rate(k, r));
                est.update(
                    now,
                    &Vector3::new(mean + x, 0.0, 100.0),
                    &Vector3::new(z, 0.0, 0.0),
                    None,
                    how,
                );
                steps_taken.push((k, x, r, z));
            }
            let forget = (-dt / ESTIMATOR_MEMORY).exp();
            let w = |k: usize| forget.powi((steps - k) as i32);
            let sum = |f: &dyn Fn(f64, f64, f64) -> f64| -> f64 {
                steps_taken
                    .iter()
                    .map(|&(k, x, r, z)| w(k) * f(x, r, z))
                    .sum()
            };
            let n = sum(&|_, _, _| 1.0);
            let (t, se2) = match how {
                LagFit::Instrumental => {
                    let t = sum(&|x, _, z| x * z) / sum(&|_, r, z| r * z);
                    let res = sum(&|x, r, _| (x - t * r).powi(2));
                    let rz = sum(&|_, r, z| r * z);
                    (t, res / (n - 1.0) * sum(&|_, _, z| z * z) / (rz * rz))
                }
                LagFit::ModelRate => {
                    let t = sum(&|x, _, z| x * z) / sum(&|_, _, z| z * z);
                    let res = sum(&|x, _, z| (x - t * z).powi(2));
                    (t, res / (n - 1.0) / sum(&|_, _, z| z * z))
                }
                _ => {
                    let t = sum(&|x, r, _| x * r) / sum(&|_, r, _| r * r);
                    let res = sum(&|x, r, _| (x - t * r).powi(2));
                    (t, res / (n - 1.0) / sum(&|_, r, _| r * r))
                }
            };
            let (fit, confidence) = est.fit(0, how);
            assert_relative_eq!(fit, t, max_relative = 1e-9);
            assert_relative_eq!(confidence, t.abs() / se2.sqrt(), max_relative = 1e-6);
            // An informative case: a lag well inside the clip, told apart from 0, and used.
            assert!(fit > 1.0 && fit < 4.0, "{how:?}: {fit}");
            assert!(
                confidence > ESTIMATOR_MIN_CONFIDENCE,
                "{how:?}: {confidence}"
            );
            assert_eq!(est.estimate[0], fit, "{how:?}");
        }
    }
}
