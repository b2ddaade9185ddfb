//! Property tests of the law and the controller (derive first, then check numerically).

use super::design_model::tests::{NanRate, PointMass};
use super::design_model::{DesignModel, FixedWingUav};
use super::law::{
    evaluate, evaluate_with, integrate_step, integrate_step_with, Gains, Held, LawOutput,
    ModelState,
};
use super::reference::{InclinedOrbit, RefPoint, Reference};
use super::*;
use crate::airframe::Airframe;
use crate::test_names::Named;
use nalgebra::Vector3;

fn uav() -> FixedWingUav {
    FixedWingUav::new(Airframe::ZAGI, Envelope::default())
}

fn gains(ell: f64) -> Gains {
    Gains {
        ell,
        ..Gains::default()
    }
}

/// The UAV with a roll-rate limit wide enough for the unmodified law near the orbit: the
/// backstepping cross term zᵀ L_g f1 I₃ alone asks ≈ k1 g_c |e| ≈ 2 rad/s per metre of position
/// error, above the default 1 rad/s (the blend keeps |e| small in flight).
fn agile_uav() -> FixedWingUav {
    FixedWingUav::new(
        Airframe::ZAGI,
        Envelope {
            max_roll_rate: 4.0,
            roll_recovery_rate: 20.0,
            ..Envelope::default()
        },
    )
}

fn held(wind: Vector3<f64>) -> Held {
    Held {
        wind,
        ..Held::default()
    }
}

/// A state `outward` m radially outside and `up` m above η_d(t), flying with the orbit's ground
/// velocity, rolled to the bank the law wants (z_φ = 0). Offsets across the track need no
/// deceleration (thrust ≥ 0 allows only ≈ 0.9 m/s² at 15 m/s), so no limit acts.
fn near_orbit(
    orbit: &InclinedOrbit,
    t: f64,
    outward: f64,
    up: f64,
    wind: Vector3<f64>,
    g: &Gains,
) -> ModelState {
    let r = orbit.at(t);
    let radial = Vector3::new(
        r.position[0] - orbit.center_north,
        r.position[1] - orbit.center_east,
        0.0,
    )
    .normalize();
    let offset = radial * outward + Vector3::new(0.0, 0.0, -up);
    let air = r.velocity - wind;
    let v = air.norm();
    let mut x = ModelState {
        position: r.position + offset,
        xi: Vector3::new(v, (-air[2] / v).asin(), air[1].atan2(air[0])),
        phi: 0.0,
    };
    settle_roll(&mut x, t, orbit, &held(wind), g);
    x
}

/// Rolls the model to the bank the law wants: α̂₃ at φ̂ = 0 is tan φ_w (α̂₃ = cos φ̂ tan φ_w).
fn settle_roll(x: &mut ModelState, t: f64, orbit: &InclinedOrbit, hold: &Held, g: &Gains) {
    x.phi = 0.0;
    x.phi = evaluate(&uav(), g, t, x, &orbit.at(t), hold).alpha[2].atan();
}

/// Least-squares slope of (x, y).
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let num: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    num / den
}

/// Runs the design model alone (held measurement) and returns (t, law output) at every step.
#[allow(clippy::too_many_arguments)]
fn simulate<M: DesignModel, R: Reference>(
    model: &M,
    g: &Gains,
    reference: &R,
    held: &Held,
    x0: ModelState,
    t0: f64,
    h: f64,
    steps: usize,
    cancel: bool,
) -> Vec<(f64, LawOutput)> {
    let mut x = x0;
    let mut out = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = t0 + i as f64 * h;
        let o = evaluate_with(model, g, t, &x, &reference.at(t), held, cancel);
        out.push((t, o));
        let (next, s) = integrate_step_with(model, g, t, h, &x, reference, held, cancel);
        assert!(
            !s.any(),
            "a limit acted at t = {t}: {:?}",
            s.names().collect::<Vec<_>>()
        );
        x = next;
    }
    out
}

/// Largest |FD dV3/dt − formula| relative to max(|formula|, floor) over interior points
/// (fourth-order central difference, error ~ h⁴ V3⁽⁵⁾/30).
fn lyapunov_mismatch(run: &[(f64, LawOutput)], h: f64, floor: f64) -> f64 {
    run.windows(5)
        .map(|w| {
            let v = |i: usize| w[i].1.lyapunov;
            let fd = (v(0) - 8.0 * v(1) + 8.0 * v(3) - v(4)) / (12.0 * h);
            let f = w[2].1.lyapunov_dot;
            (fd - f).abs() / f.abs().max(floor)
        })
        .fold(0.0, f64::max)
}

/// Lemma 1: along the design model alone, V3' = −k1|e|² − k2|z|² − k3 z_φ² (eq. 12),
/// V3 decays at least at 2 min(k1, k2, k3), and e → 0 exponentially.
#[test]
fn lemma1_lyapunov_derivative_and_rate() {
    let orbit = InclinedOrbit::default();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let g = gains(0.0);
    let x0 = near_orbit(&orbit, 0.0, 2.0, 1.0, wind, &g);
    let h = 0.002;
    let run = simulate(
        &agile_uav(),
        &g,
        &orbit,
        &held(wind),
        x0,
        0.0,
        h,
        30_000,
        true,
    );
    let v30 = run[0].1.lyapunov;
    assert!(v30 > 1.0, "V3(0) = {v30}");
    // FD of V3 (error ~ h² V3'''/6) against the formula.
    let mismatch = lyapunov_mismatch(&run[..10_000], h, 1e-6 * v30);
    assert!(mismatch < 1e-4, "relative V3' mismatch {mismatch}");
    // Guaranteed rate: V3(t+h) ≤ V3(t) e^{−2μh}, μ = min k = 0.2.
    let mu = 0.2;
    for w in run.windows(2).take(20_000) {
        assert!(w[1].1.lyapunov <= w[0].1.lyapunov * (-2.0 * mu * h).exp() * (1.0 + 1e-9));
    }
    // Measured rates: ln V3 over [5, 40] s, and the 5-s peaks of |e| over [0, 50] s.
    let pts: Vec<_> = run
        .iter()
        .filter(|(t, _)| (5.0..40.0).contains(t))
        .map(|(t, o)| (*t, o.lyapunov.ln()))
        .collect();
    let v3_rate = -slope(&pts);
    let peaks: Vec<_> = (0..10)
        .map(|k| {
            let lo = 5.0 * k as f64;
            let m = run
                .iter()
                .filter(|(t, _)| (lo..lo + 5.0).contains(t))
                .map(|(_, o)| o.e.norm())
                .fold(0.0, f64::max);
            (lo, m.ln())
        })
        .collect();
    let e_rate = -slope(&peaks);
    eprintln!(
        "lemma1: V3' FD mismatch {mismatch:.2e}; V3 rate {v3_rate:.3}/s; |e| rate {e_rate:.3}/s"
    );
    assert!(v3_rate >= 2.0 * mu, "V3 rate {v3_rate}");
    assert!(e_rate >= mu, "|e| rate {e_rate}");
    assert!(run[25_000].1.e.norm() < 1e-4 * run[0].1.e.norm());
}

/// The law is generic: the same code drives a different vehicle with V3' = eq. (12).
#[test]
fn lemma1_holds_for_another_vehicle() {
    let run = point_mass_obeys_eq12(&gains(0.0), 5_000);
    assert!(run[5_000].1.lyapunov < 1e-3 * run[0].1.lyapunov);
}

/// The point mass flying the orbit from 3.7 m off it, `steps` steps of 2 ms with gains `g`
/// (cancelling the cross terms): V3' along the run is eq. (12) (relative mismatch < 1e-4).
/// Returns the run.
fn point_mass_obeys_eq12(g: &Gains, steps: usize) -> Vec<(f64, LawOutput)> {
    let orbit = InclinedOrbit::default();
    let x0 = ModelState {
        position: orbit.at(0.0).position + Vector3::new(3.0, -2.0, 1.0),
        xi: Vector3::new(14.0, 1.0, 0.0),
        phi: 0.1,
    };
    let h = 0.002;
    let run = simulate(
        &PointMass,
        g,
        &orbit,
        &held(Vector3::zeros()),
        x0,
        0.0,
        h,
        steps,
        true,
    );
    let mismatch = lyapunov_mismatch(&run, h, 1e-6 * run[0].1.lyapunov);
    assert!(mismatch < 1e-4, "relative V3' mismatch {mismatch}");
    run
}

/// Eq. (12) with gains other than the paper's: k2 = 1 there, so a law with k1/k2 for k1·k2 in
/// the e-term of α̂ (eq. 4, via z of eq. 9) flies the paper's case unchanged; with k2 ≠ 1 it
/// breaks V3' = −k1|e|² − k2|z|² − k3 z_φ².
#[test]
fn lemma1_holds_for_gains_other_than_the_papers() {
    let g = Gains {
        k1: 0.5,
        k2: 2.0,
        k3: 4.0,
        ell: 0.0,
    };
    let run = point_mass_obeys_eq12(&g, 2_000);
    assert!(run[2_000].1.lyapunov < run[0].1.lyapunov * (-2.0 * 0.5 * 4.0f64).exp());
}

/// α̂₃' (dual numbers, including δ'' and the implicit û3 dependence) against a central
/// difference of α̂₃ along the closed-loop trajectory with ℓ > 0 and a moving measurement.
#[test]
fn alpha3_dot_matches_central_difference() {
    let orbit = InclinedOrbit::default();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let g = gains(0.1);
    let t0 = 10.0;
    let x_start = near_orbit(&orbit, t0, 1.5, -1.0, wind, &gains(0.0));
    // Both observers: δ against the current η̂, and against a delayed model (latency, (C3)).
    let delayed = DelayedModel {
        position: x_start.position + Vector3::new(-1.0, 2.0, 0.5),
        velocity: orbit.at(t0).velocity + Vector3::new(-0.2, 0.4, 0.1),
    };
    for delayed_model in [None, Some(delayed)] {
        let mut x = x_start;
        let hold = Held {
            time: t0,
            position: x.position + Vector3::new(2.0, -1.0, 1.0),
            velocity: orbit.at(t0).velocity + Vector3::new(0.3, -0.2, 0.1),
            wind,
            delayed_model,
        };
        settle_roll(&mut x, t0, &orbit, &hold, &g);
        let m = agile_uav();
        let advance = |x: &ModelState, t: f64, dt: f64, n: usize| {
            let mut y = *x;
            for i in 0..n {
                y = integrate_step(&m, &g, t + i as f64 * dt, dt, &y, &orbit, &hold).0;
            }
            y
        };
        let mut worst: f64 = 0.0;
        let mut t = t0;
        for k in 0..6 {
            let dt = if k == 0 { 0.05 } else { 0.3 };
            x = advance(&x, t, dt / 100.0, 100);
            t += dt;
            let o = evaluate(&m, &g, t, &x, &orbit.at(t), &hold);
            let a = |y: &ModelState, s: f64| evaluate(&m, &g, s, y, &orbit.at(s), &hold).alpha[2];
            // Truncation error ~ h² α̂₃'''/6, checked to fall as h² (1e-3 gives 1.6e-4, 1e-4 gives 1.6e-6).
            let hf = 1e-4;
            let fwd = advance(&x, t, hf / 10.0, 10);
            let bwd = advance(&x, t, -hf / 10.0, 10);
            let fd = (a(&fwd, t + hf) - a(&bwd, t - hf)) / (2.0 * hf);
            assert!(
                o.alpha3_dot.abs() > 1e-3,
                "α̂₃' = {} too small to test",
                o.alpha3_dot
            );
            assert!(
                !o.saturation.any(),
                "{:?}",
                o.saturation.names().collect::<Vec<_>>()
            );
            let rel = (fd - o.alpha3_dot).abs() / o.alpha3_dot.abs();
            worst = worst.max(rel);
        }
        eprintln!("alpha3_dot: worst relative error vs central difference {worst:.2e}");
        assert!(worst < 1e-5, "relative error {worst}");
    }
}

/// Theorem 1: with δ in the disturbance and ν = −(L_g f1)⁻¹ δ' folded into α̂, eq. (12) still holds
/// along the augmented model over a communication step; without ν it does not.
#[test]
fn nu_cancels_delta_dot_in_the_lyapunov_derivative() {
    let orbit = InclinedOrbit::default();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let g = gains(0.1);
    let t0 = 5.0;
    let x_start = near_orbit(&orbit, t0, 2.0, 0.5, wind, &gains(0.0));
    let delayed = DelayedModel {
        position: x_start.position + Vector3::new(1.0, 1.0, -0.5),
        velocity: orbit.at(t0).velocity + Vector3::new(0.3, -0.3, 0.0),
    };
    for delayed_model in [None, Some(delayed)] {
        let mut x0 = x_start;
        let hold = Held {
            time: t0,
            position: x0.position + Vector3::new(3.0, -2.0, 1.5),
            velocity: orbit.at(t0).velocity + Vector3::new(0.4, 0.3, -0.1),
            wind,
            delayed_model,
        };
        settle_roll(&mut x0, t0, &orbit, &hold, &g);
        let h = 0.001;
        let with_nu = simulate(&agile_uav(), &g, &orbit, &hold, x0, t0, h, 1_000, true);
        let floor = 1e-6 * with_nu[0].1.lyapunov;
        let mismatch = lyapunov_mismatch(&with_nu, h, floor);
        let without_nu = simulate(&agile_uav(), &g, &orbit, &hold, x0, t0, h, 1_000, false);
        let mismatch_without = lyapunov_mismatch(&without_nu, h, floor);
        eprintln!("nu: V3' mismatch with ν {mismatch:.2e}, without ν {mismatch_without:.2e}");
        assert!(mismatch < 1e-4, "with ν: {mismatch}");
        assert!(mismatch_without > 1e-2, "without ν: {mismatch_without}");
    }
}

/// Angular rate of the test disturbance N(t) = (cos ω t, sin ω t, 0), |N| = 1 m/s, rad/s.
const ROTATING_N: f64 = 0.05;

/// N(t), m/s.
fn rotating_n(t: f64) -> Vector3<f64> {
    Vector3::new((ROTATING_N * t).cos(), (ROTATING_N * t).sin(), 0.0)
}

/// ∫ₐᵇ N, m.
fn rotating_n_integral(a: f64, b: f64) -> Vector3<f64> {
    let w = ROTATING_N;
    Vector3::new(
        (w * b).sin() - (w * a).sin(),
        (w * a).cos() - (w * b).cos(),
        0.0,
    ) / w
}

/// Closed loop with a fake UAV that flies the commanded ξ̂ exactly (Assumption 1) plus a bounded
/// velocity disturbance |N| ≤ 1 m/s: ẽ stays within N̄/ℓ = 10 m, and η̂ still converges.
#[test]
fn observer_error_stays_within_the_ultimate_bound() {
    let cfg = ControllerConfig {
        blend_time: 0.0,
        ..ControllerConfig::default()
    };
    let ell = cfg.gains.ell;
    let orbit = InclinedOrbit::default();
    assert_eq!(cfg.trajectory, Trajectory::InclinedOrbit(orbit));
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let x0 = near_orbit(&orbit, 0.0, 1.0, 0.5, wind, &gains(0.0));
    let mut c = TrackingController::new(&cfg).unwrap();
    let (n_at, n_int) = (rotating_n, rotating_n_integral);
    let mut m = Measurement {
        position: x0.position,
        velocity: uav().f1(&x0.xi) + wind,
        wind,
    };
    c.start(0.0, &m);
    let big_h = 0.2;
    let mut max_obs: f64 = 0.0;
    let mut late_obs: f64 = 0.0;
    let mut last = None;
    for k in 0..2_000 {
        let t = k as f64 * big_h;
        let before = *c.state();
        c.advance(t, big_h, &m);
        let after = *c.state();
        // The fake UAV: η' = f1(ξ̂) + w + N = η̂' − δ_used + N, δ_used trapezoid over the step.
        let d0 = (m.position - before.position) * ell;
        let d1 = (m.position + m.velocity * big_h - after.position) * ell;
        let position = m.position + (after.position - before.position) - (d0 + d1) * (0.5 * big_h)
            + n_int(t, t + big_h);
        let velocity = uav().f1(&after.xi) + wind + n_at(t + big_h);
        m = Measurement {
            position,
            velocity,
            wind,
        };
        let o = c.outputs(&m);
        assert!(
            !o.saturated || t < 5.0,
            "limit at t = {t}: {:?}",
            o.saturation.names().collect::<Vec<_>>()
        );
        (max_obs, late_obs) = observed(max_obs, late_obs, t, o.error_observer);
        last = Some(o);
    }
    let o = last.unwrap();
    eprintln!(
        "theorem1: max ‖η−η̂‖ {max_obs:.2} m (bound {:.1}), late {late_obs:.2} m, final ‖η̂−η_d‖ {:.2e} m",
        1.0 / ell,
        o.error_model
    );
    assert!(max_obs <= 1.0 / ell, "ẽ = {max_obs}");
    // Close to the analytic steady state 1/√(ℓ² + ω²) = 8.9 m: the bound is not vacuous.
    assert!(late_obs > 8.0, "late ẽ = {late_obs}");
    assert!(o.error_model < 0.05, "e = {}", o.error_model);
}

/// The largest observer error so far, over the whole flight and after t = 200 s, with `error`
/// at time `t` taken in.
fn observed(max: f64, late: f64, t: f64, error: f64) -> (f64, f64) {
    (
        max.max(error),
        if t > 200.0 { late.max(error) } else { late },
    )
}

/// Theorem 1 with a link latency τ told to the controller (docs (C4)): a fake UAV that flies
/// the design model's velocity commands τ late, η′(t) = f1(ξ̂(t − τ)) + w + N(t), |N| = 1 m/s.
/// The observer error ẽ = η − η̂(t − τ) obeys ẽ′ = N − ℓ ẽ(t − τ), whose bound is still N̄/ℓ for
/// ℓτ ≤ 1/e (here 0.16).
#[test]
fn with_a_told_latency_the_observer_error_keeps_the_ultimate_bound() {
    let tau = 1.6;
    let mut cfg = ControllerConfig {
        blend_time: 0.0,
        ..ControllerConfig::default()
    };
    cfg.compensation.latency = tau;
    let ell = cfg.gains.ell;
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let x0 = near_orbit(&InclinedOrbit::default(), tau, 1.0, 0.5, wind, &gains(0.0));
    let mut c = TrackingController::new(&cfg).unwrap();
    let w_n = ROTATING_N;
    let (n_at, n_int) = (rotating_n, rotating_n_integral);
    // The aircraft starts τ behind the start state of the model (which runs τ ahead).
    let v0 = uav().f1(&x0.xi) + wind;
    let mut m = Measurement {
        position: x0.position - v0 * tau,
        velocity: v0,
        wind,
    };
    c.start(0.0, &m);
    let h = 0.2;
    let delay = (tau / h).round() as usize;
    // Velocities the model commanded at the communication points t − τ, …, t (before the
    // start: the start state), oldest first.
    let mut commanded = std::collections::VecDeque::from(vec![v0; delay + 1]);
    let (mut max_obs, mut late_obs): (f64, f64) = (0.0, 0.0);
    let mut last = None;
    for k in 0..2_000 {
        let t = k as f64 * h;
        c.advance(t, h, &m);
        commanded.push_back(uav().f1(&c.state().xi) + wind);
        // Over [t, t + h] the aircraft flies what the model commanded over [t − τ, t + h − τ].
        let (v_a, v_b) = (commanded[0], commanded[1]);
        commanded.pop_front();
        let position = m.position + (v_a + v_b) * (0.5 * h) + n_int(t, t + h);
        m = Measurement {
            position,
            velocity: v_b + n_at(t + h),
            wind,
        };
        let o = c.outputs(&m);
        assert!(!o.saturated || t < 5.0, "limit at t = {t}");
        (max_obs, late_obs) = observed(max_obs, late_obs, t, o.error_observer);
        last = Some(o);
    }
    let o = last.unwrap();
    eprintln!(
        "theorem1 with tau = {tau} s: max ‖η−η̂(t−τ)‖ {max_obs:.2} m (bound {:.1}), late {late_obs:.2} m, \
         final ‖η̂−η_d(t+τ)‖ {:.2e} m",
        1.0 / ell,
        o.error_model
    );
    assert!(ell * tau <= (-1.0f64).exp());
    assert!(max_obs <= 1.0 / ell, "ẽ = {max_obs}");
    // The steady state of (C4) for N rotating at w_n: |N| / |i w_n + ℓ e^(−i w_n τ)| = 9.24 m
    // (8.94 m without the delay): the bound is not vacuous and the loop is the one derived.
    let (re, im) = (ell * (w_n * tau).cos(), w_n - ell * (w_n * tau).sin());
    let predicted = 1.0 / (re * re + im * im).sqrt();
    assert!(
        (late_obs - predicted).abs() < 0.02 * predicted,
        "late ẽ = {late_obs}, (C4) predicts {predicted}"
    );
    assert!(o.error_model < 0.05, "e = {}", o.error_model);
}

/// Runs the controller in the loop with an ideal autopilot (the measurement is the design model
/// itself); returns (time after which error_model < tol, min airspeed, max airspeed).
fn ideal_autopilot(
    cfg: &ControllerConfig,
    m0: Measurement,
    seconds: f64,
    tol: f64,
) -> (Option<f64>, f64, f64) {
    let mut c = TrackingController::new(cfg).unwrap();
    let mut m = m0;
    c.start(0.0, &m);
    let env = cfg.envelope;
    let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut reached: Option<f64> = None;
    let big_h = 0.2;
    for k in 0..=((seconds / big_h).round() as usize) {
        let t = k as f64 * big_h;
        if k > 0 {
            c.advance(t - big_h, big_h, &m);
        }
        let o = c.outputs(&m);
        let values = [
            o.command_airspeed,
            o.command_course,
            o.command_altitude,
            o.model_roll,
            o.model_flight_path_angle,
            o.error_model,
            o.lyapunov,
            o.thrust,
            o.load_factor,
            o.roll_rate,
        ];
        assert!(
            values.iter().all(|v| v.is_finite()),
            "non-finite output at t = {t}"
        );
        assert!((env.min_airspeed..=env.max_airspeed).contains(&o.command_airspeed));
        assert!(o.model_roll.abs() <= env.max_roll + 1e-12);
        assert!(o.model_flight_path_angle.abs() <= env.max_flight_path_angle + 1e-12);
        vmin = vmin.min(o.command_airspeed);
        vmax = vmax.max(o.command_airspeed);
        if o.error_model < tol {
            reached.get_or_insert(t);
        } else {
            reached = None;
        }
        m = Measurement {
            position: o.model_position,
            velocity: o.model_velocity,
            wind: m.wind,
        };
    }
    (reached, vmin, vmax)
}

#[test]
fn ideal_autopilot_from_12_m_off_the_orbit() {
    let orbit = InclinedOrbit::default();
    let r = orbit.at(0.0);
    // 12 m outside the orbit (radially), flying along it.
    let m0 = Measurement {
        position: r.position + Vector3::new(0.0, 12.0, 0.0),
        velocity: r.velocity,
        wind: Vector3::zeros(),
    };
    for blend_time in [60.0, 0.0] {
        let cfg = ControllerConfig {
            gains: gains(0.0),
            blend_time,
            ..ControllerConfig::default()
        };
        let (reached, vmin, vmax) = ideal_autopilot(&cfg, m0, 90.0, 0.05);
        eprintln!("12 m start, T_b = {blend_time}: error_model < 0.05 m from t = {reached:?} s, V in [{vmin:.2}, {vmax:.2}]");
        assert!(reached.is_some_and(|t| t <= 60.0), "{reached:?}");
    }
}

#[test]
fn ideal_autopilot_from_the_papers_far_start() {
    for wind in [Vector3::zeros(), Vector3::new(0.0, 3.0, 0.0)] {
        let m0 = Measurement {
            position: Vector3::new(-60.0, -40.0, -100.0),
            velocity: Vector3::new(15.0, 0.0, 0.0) + wind,
            wind,
        };
        let cfg = ControllerConfig {
            gains: gains(0.0),
            ..ControllerConfig::default()
        };
        let (reached, vmin, vmax) = ideal_autopilot(&cfg, m0, 200.0, 0.5);
        eprintln!(
            "far start, wind {:?}: error_model < 0.5 m from t = {reached:?} s, V in [{vmin:.2}, {vmax:.2}]",
            wind.as_slice()
        );
        assert!(reached.is_some_and(|t| t <= 150.0), "{reached:?}");
    }
}

/// No velocity input: finite differences of the sampled positions give η' (exact for constant
/// velocity after the filter settles), and the loop still converges.
#[test]
fn finite_difference_velocity_source() {
    let cfg = ControllerConfig {
        velocity_source: VelocitySource::FiniteDifference,
        ..ControllerConfig::default()
    };
    let mut c = TrackingController::new(&cfg).unwrap();
    let v = Vector3::new(12.0, 5.0, -1.0);
    let garbage = Vector3::new(f64::NAN, 0.0, 0.0);
    for k in 0..50 {
        let t = 0.2 * k as f64;
        let m = Measurement {
            position: Vector3::new(-60.0, -40.0, -100.0) + v * t,
            velocity: garbage,
            wind: Vector3::zeros(),
        };
        c.advance(t, 0.2, &m);
    }
    assert!(
        (c.estimated_velocity() - v).norm() < 1e-6,
        "{:?}",
        c.estimated_velocity()
    );
    // Ideal loop without velocity input, ℓ > 0.
    let (reached, _, _) = ideal_autopilot(
        &cfg,
        Measurement {
            position: Vector3::new(-60.0, -40.0, -100.0),
            velocity: Vector3::zeros(),
            wind: Vector3::zeros(),
        },
        200.0,
        0.5,
    );
    assert!(reached.is_some_and(|t| t <= 150.0), "{reached:?}");
}

/// Extreme states and inputs give finite outputs, and the limit that acts is reported.
#[test]
fn singularity_guards() {
    let orbit = InclinedOrbit::default();
    let m = uav();
    let g = Gains::default();
    let half_pi = std::f64::consts::FRAC_PI_2;
    let hold = Held {
        time: 0.0,
        position: Vector3::new(1e7, -1e7, 1e5),
        velocity: Vector3::new(300.0, 0.0, 0.0),
        wind: Vector3::new(0.0, 3.0, 0.0),
        delayed_model: None,
    };
    for &(v, gam, phi) in &[
        (1e-9, 0.0, 0.0),
        (0.0, half_pi, 0.0),
        (15.0, -half_pi, 0.0),
        (15.0, 0.0, half_pi),
        (15.0, 0.0, -half_pi),
        (-5.0, 3.0, 2.0),
    ] {
        for &t in &[0.0, 1e9] {
            let x = ModelState {
                position: Vector3::new(-60.0, -40.0, -100.0),
                xi: Vector3::new(v, gam, 0.3),
                phi,
            };
            let o = evaluate(&m, &g, t, &x, &orbit.at(t), &hold);
            let all = [o.position_dot, o.xi_dot, o.inputs, o.alpha, o.e, o.z];
            assert!(
                all.iter().all(|w| w.iter().all(|c| c.is_finite())),
                "{v} {gam} {phi}: {o:?}"
            );
            assert!(o.phi_dot.is_finite() && o.lyapunov.is_finite() && o.alpha3_dot.is_finite());
            assert!(o.saturation.any(), "{v} {gam} {phi}");
            let (next, s) = integrate_step(&m, &g, t, 0.01, &x, &orbit, &hold);
            assert!(next.xi.iter().all(|c| c.is_finite()) && next.phi.is_finite() && s.any());
            assert!((10.0..=25.0).contains(&next.xi[0]));
        }
    }
    // The controller: absurd measurements, huge errors, huge times, NaN.
    let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
    let cases = [
        Measurement {
            position: Vector3::new(1e7, 1e7, -1e6),
            velocity: Vector3::new(0.0, 0.0, -40.0),
            wind: Vector3::zeros(),
        },
        Measurement {
            position: Vector3::new(f64::NAN, 0.0, 0.0),
            velocity: Vector3::new(f64::INFINITY, 0.0, 0.0),
            wind: Vector3::new(f64::NAN, 1.0, 1.0),
        },
        Measurement {
            position: Vector3::new(-1e6, 5e5, 1e4),
            velocity: Vector3::new(-200.0, 150.0, 90.0),
            wind: Vector3::new(20.0, -20.0, 5.0),
        },
    ];
    let mut t = 1e9;
    for m in cases.iter().cycle().take(300) {
        c.advance(t, 0.2, m);
        t += 0.2;
        let o = c.outputs(m);
        let values = [
            o.command_airspeed,
            o.command_course,
            o.command_altitude,
            o.lyapunov,
            o.error_tracking,
            o.thrust,
            o.load_factor,
            o.roll_rate,
            o.model_roll,
        ];
        assert!(values.iter().all(|v| v.is_finite()), "{o:?}");
        assert!(o.saturated);
        assert!((10.0..=25.0).contains(&o.command_airspeed));
    }
    let o = c.outputs(&cases[1]);
    assert!(o.saturation.contains(Saturation::INVALID_INPUT));
}

/// The law's last line of defence: when its own arithmetic overflows (finite but absurd held
/// values, which the controller's input guards never pass on), it holds still and says so — the
/// model flies on at f1(ξ̂) + w_c (eq. 1 with δ = 0), every input is zero, and SINGULAR is set.
#[test]
fn an_overflowing_evaluation_holds_still_and_reports_a_singularity() {
    let orbit = InclinedOrbit::default();
    let m = uav();
    let g = Gains::default();
    let wind = Vector3::new(2.0, -3.0, 0.5);
    let hold = Held {
        time: 0.0,
        position: Vector3::new(f64::MAX, -f64::MAX, 0.0),
        velocity: Vector3::new(f64::MAX, 0.0, 0.0),
        wind,
        delayed_model: None,
    };
    let x = ModelState {
        position: Vector3::new(-60.0, -40.0, -100.0),
        xi: Vector3::new(15.0, 0.05, 0.3),
        phi: 0.2,
    };
    let o = evaluate(&m, &g, 1.0, &x, &orbit.at(1.0), &hold);
    let expected = m.f1(&x.xi) + wind;
    assert!((o.position_dot - expected).norm() < 1e-12, "{o:?}");
    assert!(o.saturation.contains(Saturation::SINGULAR), "{o:?}");
    assert_eq!(o.inputs, Vector3::zeros());
    assert_eq!(o.phi_dot, 0.0);
    assert_eq!(o.xi_dot, Vector3::zeros());
}

#[test]
fn start_uses_the_measured_air_velocity_or_falls_back() {
    let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let m = Measurement {
        position: Vector3::new(-60.0, -40.0, -100.0),
        velocity: Vector3::new(0.0, 18.0, -1.0) + wind,
        wind,
    };
    assert!(!c.is_started());
    c.start(3.0, &m);
    assert!(c.is_started() && c.time() == 3.0);
    let o = c.outputs(&m);
    assert!((o.model_airspeed - 18.0f64.hypot(1.0)).abs() < 1e-12);
    assert!((o.model_heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!((o.model_flight_path_angle - (1.0 / 18.0f64.hypot(1.0)).asin()).abs() < 1e-12);
    assert_eq!(o.model_roll, 0.0);
    assert_eq!(o.model_position, m.position);
    // Blend: the tracked reference starts on the model, with its velocity.
    let r = c.tracked_reference(3.0);
    assert!(
        (r.position - m.position).norm() < 1e-9 && (r.velocity - o.model_velocity).norm() < 1e-9
    );
    assert!(o.lyapunov < 1e-2, "V3 only from z_φ(0): {}", o.lyapunov);
    // Course includes the wind: χ̂ = atan2(V sinψ cosγ + w_e, V cosψ cosγ + w_n).
    assert!((o.command_course - (18.0 + 3.0f64).atan2(0.0)).abs() < 1e-12);
    // Too slow (hovering in the wind): level, 15 m/s, north.
    let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
    c.advance(
        0.0,
        0.2,
        &Measurement {
            velocity: wind,
            ..m
        },
    );
    let s = c.state();
    assert!(
        s.xi[1].abs() < 0.2
            && (s.xi[0] - 15.0).abs() < 1.0
            && s.xi[2].abs() < 0.2
            && c.time() == 0.2
    );
}

#[test]
fn validate_refuses_bad_parameters() {
    let ok = ControllerConfig::default();
    assert_eq!(ok.validate(), Ok(()));
    let with = |f: &dyn Fn(&mut ControllerConfig)| {
        let mut c = ok.clone();
        f(&mut c);
        c.validate().unwrap_err().n()
    };
    assert_eq!(with(&|c| c.gains.k1 = -1.0), "k1 must be > 0, got -1");
    assert!(with(&|c| c.gains.k2 = 0.0).starts_with("k2 must be > 0"));
    assert!(with(&|c| c.gains.k3 = f64::NAN).starts_with("k3 must be > 0"));
    assert!(with(&|c| c.gains.ell = -0.1).starts_with("ell must be >= 0"));
    assert!(with(&|c| c.gains.ell = f64::INFINITY).starts_with("ell must be >= 0"));
    let orbit = |f: &dyn Fn(&mut InclinedOrbit)| {
        let mut o = InclinedOrbit::default();
        f(&mut o);
        with(&|c| c.trajectory = Trajectory::InclinedOrbit(o))
    };
    assert!(orbit(&|o| o.radius = 0.0).starts_with("trajectory.radius must be > 0"));
    assert!(orbit(&|o| o.ground_speed = -15.0).starts_with("trajectory.groundSpeed must be > 0"));
    assert!(orbit(&|o| o.altitude = f64::NAN).starts_with("trajectory.altitude must be finite"));
    assert!(with(&|c| c.airframe.mass = 0.0).starts_with("airframe.mass must be"));
    assert!(with(&|c| c.blend_time = -1.0).starts_with("trajectory.blendTime"));
    assert!(with(&|c| c.step = 0.0).starts_with("integration.step"));
    assert!(TrackingController::new(&ControllerConfig {
        gains: gains(-1.0),
        ..ok.clone()
    })
    .is_err());
    // ell = 0 is allowed (Lemma 1 exactly).
    assert!(TrackingController::new(&ControllerConfig {
        gains: gains(0.0),
        ..ok
    })
    .is_ok());
}

/// The internal step does not depend on how the master slices time, and a cloned controller
/// (the FMU state) continues identically.
#[test]
fn communication_step_independence_and_clone() {
    let cfg = ControllerConfig::default();
    let m = Measurement {
        position: Vector3::new(-60.0, -40.0, -100.0),
        velocity: Vector3::new(15.0, 3.0, 0.0),
        wind: Vector3::new(0.0, 3.0, 0.0),
    };
    let mut a = TrackingController::new(&cfg).unwrap();
    let mut b = a.clone();
    a.advance(0.0, 1.0, &m);
    b.start(0.0, &m);
    let snapshot = b.clone();
    for k in 0..5 {
        // The same held measurement (its extrapolation base is re-set at each call, so
        // compare with a measurement that moves with its own velocity).
        let mk = Measurement {
            position: m.position + m.velocity * (0.2 * k as f64),
            ..m
        };
        b.advance(0.2 * k as f64, 0.2, &mk);
    }
    assert!((a.state().position - b.state().position).norm() < 1e-9);
    assert!((a.time() - b.time()).abs() < 1e-12);
    let mut c = snapshot.clone();
    let mut d = snapshot;
    c.advance(0.0, 0.37, &m);
    d.advance(0.0, 0.37, &m);
    assert_eq!(c.state(), d.state());
}

/// The design model flies in the horizontal wind only (`controller::horizontal`): a vertical
/// wind estimate (a gust the autopilot's altitude hold rejects by itself) changes no command.
#[test]
fn vertical_wind_estimate_changes_no_command() {
    let run = |w_d: f64| {
        let mut c = TrackingController::new(&ControllerConfig::default()).unwrap();
        let wind = Vector3::new(0.5, 3.0, w_d);
        let mut m = Measurement {
            position: Vector3::new(-60.0, -40.0, -100.0),
            velocity: Vector3::new(15.0, 0.0, 0.0) + Vector3::new(0.5, 3.0, 0.0),
            wind,
        };
        c.start(0.0, &m);
        for k in 0..50 {
            c.advance(k as f64 * 0.2, 0.2, &m);
            m.position += m.velocity * 0.2;
        }
        let o = c.outputs(&m);
        (
            o.command_airspeed,
            o.command_course,
            o.command_altitude,
            o.model_position,
        )
    };
    assert_eq!(run(0.0), run(-2.0));
    assert_eq!(run(0.0), run(1.5));
}

/// The paper's start flown for 40 s at `h` (blend on), then one more step from the same state:
/// the controller after that step and the measurement it held.
fn after_one_step(hold: compensation::Hold, h: f64) -> (TrackingController, Measurement) {
    let mut cfg = ControllerConfig::default();
    cfg.compensation.hold = hold;
    let mut c = TrackingController::new(&cfg).unwrap();
    let orbit = InclinedOrbit::default();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let at = |t: f64| {
        // An aircraft 2 m outside the orbit, flying its velocity.
        let r = orbit.at(t);
        Measurement {
            position: r.position + Vector3::new(2.0, 0.0, 0.0),
            velocity: r.velocity,
            wind,
        }
    };
    c.start(0.0, &at(0.0));
    let n = (40.0 / h).round() as usize;
    for k in 0..n {
        c.advance(k as f64 * h, h, &at(k as f64 * h));
    }
    (c, at(n as f64 * h))
}

/// (C9): with `link.hold = sameStep` the commands sent at t_k + h are the design model's at the
/// middle of the step just taken, to second order in h: an unshifted controller stepped only
/// h/2 from the same state with the same held measurement gives ŷ(t_k + h/2); the difference
/// shrinks 4x per halving of h.
#[test]
fn same_step_hold_commands_the_middle_of_the_step_to_second_order() {
    use compensation::Hold;
    let mut errors = Vec::new();
    for h in [0.8, 0.4, 0.2] {
        let (before, m) = after_one_step(Hold::Off, 0.1);
        let t = before.time();
        let mut mid = before.clone();
        mid.advance(t, 0.5 * h, &m);
        let mut end = before.clone();
        end.advance(t, h, &m);
        let want = mid.outputs(&m);
        // The sameStep command at t + h: the end state's commands shifted back by h/2.
        let mut same = end.clone();
        same.set_hold_for_tests(Hold::SameStep);
        let got = same.outputs(&m);
        let plain = end.outputs(&m);
        let err = Vector3::new(
            got.command_airspeed - want.command_airspeed,
            crate::angle::wrap_angle(got.command_course - want.command_course) * 15.0,
            got.command_altitude - want.command_altitude,
        )
        .norm();
        let unshifted = Vector3::new(
            plain.command_airspeed - want.command_airspeed,
            crate::angle::wrap_angle(plain.command_course - want.command_course) * 15.0,
            plain.command_altitude - want.command_altitude,
        )
        .norm();
        // The shift removes the first-order part: far closer than the end-of-step command.
        assert!(
            err < 0.2 * unshifted,
            "h = {h}: {err} vs unshifted {unshifted}"
        );
        errors.push(err);
    }
    // Measured: 8.6, 2.9, 0.74 mm-equivalent (orders 1.5, 2.0): second order as h shrinks.
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            order > 1.4,
            "convergence order {order:.2} (errors {errors:?})"
        );
    }
    let overall = (errors[0] / errors[2]).log2() / 2.0;
    assert!(
        overall > 1.7,
        "convergence order {overall:.2} (errors {errors:?})"
    );
}

/// (C8): with `link.hold = nextStep` the model runs τ + h/2 ahead, h from the first step, and
/// keeps it when a master changes its step; `off` and `sameStep` add nothing.
#[test]
fn next_step_hold_adds_half_the_first_step_to_the_latency() {
    use compensation::Hold;
    for (hold, want) in [
        (Hold::NextStep, 0.6 + 0.25),
        (Hold::SameStep, 0.6),
        (Hold::Off, 0.6),
    ] {
        let mut cfg = ControllerConfig::default();
        cfg.compensation.latency = 0.6;
        cfg.compensation.hold = hold;
        let mut c = TrackingController::new(&cfg).unwrap();
        let m = Measurement {
            position: Vector3::new(-60.0, -40.0, -100.0),
            velocity: Vector3::new(15.0, 3.0, 0.0),
            wind: Vector3::new(0.0, 3.0, 0.0),
        };
        c.start(0.0, &m);
        assert_eq!(
            c.latency(),
            0.6,
            "{hold:?}: h is not known before the first step"
        );
        c.advance(0.0, 0.5, &m);
        assert_eq!(c.latency(), want, "{hold:?}");
        c.advance(0.5, 0.13, &m);
        assert_eq!(
            c.latency(),
            want,
            "{hold:?}: a changed step keeps the first"
        );
        assert!(c.outputs(&m).command_airspeed.is_finite());
        // The first step restarted the model τ + h/2 ahead: the same as telling the latency.
        if hold == Hold::NextStep {
            let mut told = cfg.clone();
            told.compensation.hold = Hold::Off;
            told.compensation.latency = want;
            let mut d = TrackingController::new(&told).unwrap();
            d.start(0.0, &m);
            d.advance(0.0, 0.5, &m);
            let mut e = TrackingController::new(&cfg).unwrap();
            e.start(0.0, &m);
            e.advance(0.0, 0.5, &m);
            assert!((d.state().position - e.state().position).norm() < 1e-9);
        }
    }
}

/// The held measurement is extrapolated with its own velocity, η(t) = η_k + v_k (t − t_k):
/// `Held::position_at` is that line (η_k at t_k, slope v_k, before and after t_k), and δ of the
/// law is ℓ(η(t) − η̂) with that η(t) — δ' = ℓ(v_k − η̂') then differentiates the same δ.
#[test]
fn the_held_measurement_is_extrapolated_on_its_own_velocity_line() {
    let hold = Held {
        time: 7.5,
        position: Vector3::new(-60.0, 40.0, -100.0),
        velocity: Vector3::new(12.0, -5.0, 1.5),
        wind: Vector3::new(0.0, 3.0, 0.0),
        delayed_model: None,
    };
    assert_eq!(hold.position_at(hold.time), hold.position);
    for t in [0.0, 7.0, 8.25, 30.0] {
        let expected = hold.position + hold.velocity * (t - hold.time);
        assert!((hold.position_at(t) - expected).norm() < 1e-12, "t = {t}");
        // The slope is the held velocity (a central difference of the line is exact).
        let d = (hold.position_at(t + 0.5) - hold.position_at(t - 0.5)) / 1.0;
        assert!((d - hold.velocity).norm() < 1e-12, "t = {t}: {d:?}");
    }
    let orbit = InclinedOrbit::default();
    let g = gains(0.1);
    let x = near_orbit(&orbit, 9.0, 2.0, 1.0, hold.wind, &gains(0.0));
    for t in [7.5, 9.0, 10.3] {
        let o = evaluate(&uav(), &g, t, &x, &orbit.at(t), &hold);
        let want = (hold.position_at(t) - x.position) * g.ell;
        assert!((o.delta - want).norm() < 1e-12, "t = {t}: {:?}", o.delta);
    }
}

/// The roll singularity of eq. (7): û3 = N/(∇σ − ∂α̂₃/∂φ̂) divides by ∇σ − B = cos(φ̂ − φ_w)/cos φ_w
/// (φ_w the wanted bank), which vanishes at φ̂ = φ_w − 90°. The guard bounds the denominator
/// away from 0 (and reports SINGULAR) only inside a narrow band, keeping its sign: on either side
/// the roll rate commanded inside the band has the sign of the one just outside it and joins the
/// one at the band's edge continuously; outside the band nothing is reported.
#[test]
fn the_roll_singularity_guard_keeps_the_sign_of_the_roll_rate() {
    // A level turn wanted at φ_w = 45° (lateral acceleration g_c tan φ_w, e = e' = 0, ℓ = 0),
    // the roll and roll-rate limits out of the way.
    let m = FixedWingUav::new(
        Airframe::ZAGI,
        Envelope {
            max_roll: 60f64.to_radians(),
            max_roll_rate: 1e9,
            roll_recovery_rate: 1e9,
            ..Envelope::default()
        },
    );
    let g = gains(0.0);
    let phi_w = 45f64.to_radians();
    let xi: Vector3<f64> = Vector3::new(18.0, 0.0, 0.4);
    let lateral = Vector3::new(-xi[2].sin(), xi[2].cos(), 0.0);
    let reference = RefPoint {
        position: Vector3::new(-60.0, -40.0, -100.0),
        velocity: m.f1(&xi),
        acceleration: lateral * (crate::airframe::GRAVITY * phi_w.tan()),
        jerk: Vector3::zeros(),
    };
    let hold = held(Vector3::zeros());
    let at = |phi: f64| {
        let x = ModelState {
            position: reference.position,
            xi,
            phi,
        };
        evaluate(&m, &g, 0.0, &x, &reference, &hold)
    };
    // The denominator, ∇σ − ∂α̂₃/∂φ̂ by a central difference (checks the construction).
    let den = |phi: f64| {
        let d = 1e-6;
        phi.cos() - (at(phi + d).alpha[2] - at(phi - d).alpha[2]) / (2.0 * d)
    };
    let singular = phi_w - std::f64::consts::FRAC_PI_2;
    let scale = phi_w.cos();
    for side in [1.0, -1.0] {
        // Inside the band (|den| ≈ 3e-4), at its edge (≈ 1.02e-3) and outside (≈ 3e-3).
        let [inside, edge, outside] =
            [3e-4, 1.02e-3, 3e-3].map(|d: f64| singular + side * d * scale);
        for (phi, want) in [(inside, 3e-4), (edge, 1.02e-3), (outside, 3e-3)] {
            let got = den(phi);
            assert!(
                (got - side * want).abs() < 0.02 * want,
                "side {side}: den({phi}) = {got}, not {}",
                side * want
            );
        }
        let (o_in, o_edge, o_out) = (at(inside), at(edge), at(outside));
        assert!(
            o_in.saturation.contains(Saturation::SINGULAR),
            "side {side}"
        );
        for o in [&o_edge, &o_out] {
            assert!(!o.saturation.any(), "side {side}: {:?}", o.saturation);
        }
        let (u_in, u_edge, u_out) = (o_in.phi_dot, o_edge.phi_dot, o_out.phi_dot);
        assert!(
            u_in.is_finite() && u_in.abs() > 1.0,
            "side {side}: û3 {u_in}"
        );
        assert!(
            u_in.signum() == u_out.signum() && u_in.signum() == u_edge.signum(),
            "side {side}: û3 {u_in} inside the band, {u_edge} at its edge, {u_out} outside"
        );
        assert!(
            (u_in - u_edge).abs() < 0.05 * u_edge.abs(),
            "side {side}: û3 {u_in} inside the band, {u_edge} at its edge"
        );
    }
}

/// A limit that acts at the start of an integration step is reported by that step, whatever
/// happens later in it: along a flight from far off the orbit, with limits engaging and
/// releasing (here within steps, h = 0.05 s), the step's report always contains the report of
/// the law evaluated at the step's start (the first RK4 stage).
#[test]
fn every_limit_acting_at_the_start_of_a_step_is_reported_by_the_step() {
    let orbit = InclinedOrbit::default();
    let m = uav();
    let g = Gains::default();
    let wind = Vector3::new(1.0, 3.0, 0.0);
    let hold = Held {
        time: 0.0,
        position: Vector3::new(-40.0, 150.0, -95.0),
        velocity: Vector3::new(14.0, 4.0, 0.0),
        wind,
        delayed_model: None,
    };
    let mut x = ModelState {
        position: Vector3::new(-40.0, 150.0, -95.0),
        xi: Vector3::new(13.0, 0.1, 0.2),
        phi: 0.5,
    };
    let h = 0.05;
    let (mut engaged, mut released) = (0, 0);
    let mut before = Saturation::NONE;
    for k in 0..1200 {
        let t = k as f64 * h;
        let start = evaluate(&m, &g, t, &x, &orbit.at(t), &hold).saturation;
        let (next, s) = integrate_step(&m, &g, t, h, &x, &orbit, &hold);
        assert!(
            s.contains(start),
            "t = {t}: the step reports {:?}, its start {:?}",
            s.names().collect::<Vec<_>>(),
            start.names().collect::<Vec<_>>()
        );
        engaged += (start.0 & !before.0).count_ones();
        released += (before.0 & !start.0).count_ones();
        before = start;
        x = next;
    }
    // The flight exercised the property: limits engaged and released many times.
    assert!(
        engaged >= 5 && released >= 5,
        "engaged {engaged}, released {released}"
    );
}

/// The law's last line of defence holds for any design model, whichever single output goes
/// non-finite: a model whose state rate ξ̂' is NaN (everything else it supplies finite, its α̂ a
/// constant, so δ, e, z, z_φ, V3, û and α̂₃' all stay finite) gets the fallback — the model
/// flies on at f1(ξ̂) + w_c, every input zero, SINGULAR set — never the NaN.
#[test]
fn a_single_non_finite_output_of_any_design_model_is_never_passed_on() {
    let orbit = InclinedOrbit::default();
    let wind = Vector3::new(0.0, 3.0, 0.0);
    let hold = Held {
        time: 0.0,
        position: Vector3::new(-58.0, -41.0, -99.0),
        velocity: Vector3::new(14.0, 1.0, 0.0),
        wind,
        delayed_model: None,
    };
    let x = ModelState {
        position: Vector3::new(-60.0, -40.0, -100.0),
        xi: Vector3::new(14.0, 2.0, -0.5),
        phi: 0.2,
    };
    let o = evaluate(&NanRate, &gains(0.1), 1.0, &x, &orbit.at(1.0), &hold);
    let fields = [
        o.position_dot,
        o.xi_dot,
        o.inputs,
        o.alpha,
        o.e,
        o.z,
        o.delta,
        o.delta_dot,
    ];
    let scalars = [o.phi_dot, o.alpha3_dot, o.z_phi, o.lyapunov, o.lyapunov_dot];
    assert!(
        fields.iter().all(|f| f.iter().all(|c| c.is_finite()))
            && scalars.iter().all(|c| c.is_finite()),
        "{o:?}"
    );
    assert!((o.position_dot - (x.xi + wind)).norm() < 1e-12, "{o:?}");
    assert!(o.saturation.contains(Saturation::SINGULAR), "{o:?}");
    assert_eq!(o.inputs, Vector3::zeros());
}
