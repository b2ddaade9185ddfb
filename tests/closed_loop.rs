//! The paper's scenario (Section III) in plain Rust, plant and controller exchanged Gauss–Seidel
//! at the communication step: the targets of the closed-loop issue, after two orbits
//! (170 s–300 s). The same targets are asserted through the packaged FMUs in tests/python.

//!
//! Every distance to the reference is measured against η_d(t) of eq. (16) written here
//! ([`eta_d`]), never against the controller's own `reference` output (which is checked against
//! it), so a wrong reference inside the controller fails these tests too. Besides the paper's
//! ultimate bound, each figure has a bound at what the law really does, with a stated margin
//! (`docs/closed-loop-bounds.md`).

use nalgebra::Vector3;
use uav_track_fmu::control::compensation::Hold;
use uav_track_fmu::scenario::{fly, Scenario};

/// The paper's ultimate bound N̄/ℓ = 1 m/s / 0.1 1/s.
const ULTIMATE_BOUND: f64 = 10.0;
/// After two orbits (2 · 2π R/V_g ≈ 168 s): the figures of the paper's Fig. 3.
const TWO_ORBITS: f64 = 170.0;

/// η_d(t) of eq. (16), NED, with the paper's Section III values (R = 200 m, V_g = 15 m/s,
/// h0 = 100 m, h_c = 5 m): (R sin ω0 t, R cos ω0 t, −h0 + h_c sin ω0 t), ω0 = V_g/R.
fn eta_d(t: f64) -> Vector3<f64> {
    let (radius, ground_speed, h0, hc) = (200.0, 15.0, 100.0, 5.0);
    let (s, c) = (ground_speed / radius * t).sin_cos();
    Vector3::new(radius * s, radius * c, -h0 + hc * s)
}

/// The figures of one flight, every distance to [`eta_d`]; maxima and RMS from [`TWO_ORBITS`].
#[derive(Debug, Clone, Copy)]
struct Figures {
    max_tracking_error: f64,
    rms_tracking_error: f64,
    /// ‖η̂ − η_d‖.
    max_model_error: f64,
    /// ‖η − η̂‖.
    max_observer_error: f64,
    /// From when on ‖η − η_d‖ ≤ 10 m to the end, s (NaN if it ends outside).
    time_within_10m: f64,
    /// Whole flight, s.
    saturation_time: f64,
    min_airspeed_command: f64,
    max_airspeed_command: f64,
}

fn figures(scenario: &Scenario) -> Figures {
    let mut f = Figures {
        max_tracking_error: 0.0,
        rms_tracking_error: 0.0,
        max_model_error: 0.0,
        max_observer_error: 0.0,
        time_within_10m: 0.0,
        saturation_time: 0.0,
        min_airspeed_command: f64::INFINITY,
        max_airspeed_command: f64::NEG_INFINITY,
    };
    let (mut sum_sq, mut n, mut inside) = (0.0, 0usize, false);
    fly(scenario, |x| {
        let reference = eta_d(x.time);
        // The controller's own reference output is eq. (16) too.
        assert!(
            (x.reference - reference).norm() < 1e-9,
            "t = {}: controller reference {:?}, eq. (16) {reference:?}",
            x.time,
            x.reference
        );
        let e = (x.position - reference).norm();
        if e > 10.0 {
            f.time_within_10m = x.time + scenario.step;
        }
        inside = e <= 10.0;
        if x.saturated {
            f.saturation_time += scenario.step;
        }
        f.min_airspeed_command = f.min_airspeed_command.min(x.commands.airspeed);
        f.max_airspeed_command = f.max_airspeed_command.max(x.commands.airspeed);
        if x.time >= TWO_ORBITS {
            f.max_tracking_error = f.max_tracking_error.max(e);
            f.max_model_error = f.max_model_error.max((x.model_position - reference).norm());
            f.max_observer_error = f
                .max_observer_error
                .max((x.position - x.model_position).norm());
            sum_sq += e * e;
            n += 1;
        }
    })
    .unwrap();
    f.rms_tracking_error = (sum_sq / n as f64).sqrt();
    if !inside {
        f.time_within_10m = f64::NAN;
    }
    f
}

#[test]
fn at_5_hz_the_uav_stays_inside_the_papers_ultimate_bound_and_at_what_the_law_does() {
    let f = figures(&Scenario::paper());
    eprintln!("5 Hz: {f:?}");
    assert!(f.max_tracking_error <= ULTIMATE_BOUND, "{f:?}");
    assert!(f.time_within_10m < TWO_ORBITS, "{f:?}");
    // What the law does (1.01 m, 0.97 m RMS, 8 mm, 44.2 s): ~30 % margin on the tracking error,
    // which the link's sampling sets, and 0.02 m on the design model,
    // 2.5 times its 8 mm (numerical effects are 0.1 mm, see the integration-step test).
    assert!(f.max_tracking_error <= 1.3, "{f:?}");
    assert!(f.rms_tracking_error <= 1.25, "{f:?}");
    assert!(f.max_model_error <= 0.02, "{f:?}");
    assert!(f.time_within_10m <= 50.0, "{f:?}");
}

#[test]
fn at_50_hz_the_error_is_within_0_35_m() {
    let scenario = Scenario {
        step: 0.02,
        ..Scenario::paper()
    };
    let f = figures(&scenario);
    eprintln!("50 Hz: {f:?}");
    assert!(f.max_tracking_error <= 2.0, "{f:?}");
    // Measured 0.225 m, RMS 0.190 m, design model 4 mm.
    assert!(f.max_tracking_error <= 0.35, "{f:?}");
    assert!(f.rms_tracking_error <= 0.3, "{f:?}");
    assert!(f.max_model_error <= 0.02, "{f:?}");
}

#[test]
fn the_readme_headline_figures_hold_within_their_rounding() {
    // docs/results.md "Results: the paper's scenario" (and the README), 5 Hz and 50 Hz columns (the same loop in plain
    // Rust gives the fmpy figures to the millimetre): each within ±1 in its last printed digit.
    let near = |value: f64, printed: f64, last_digit: f64| (value - printed).abs() <= last_digit;
    let f = figures(&Scenario::paper());
    assert!(near(f.max_tracking_error, 1.01, 0.01), "{f:?}");
    assert!(near(f.rms_tracking_error, 0.97, 0.01), "{f:?}");
    assert!(near(f.time_within_10m, 44.0, 1.0), "{f:?}");
    assert!(near(f.max_model_error, 0.008, 0.001), "{f:?}");
    assert!(near(f.max_observer_error, 1.00, 0.01), "{f:?}");
    assert!(near(f.saturation_time, 5.4, 0.1), "{f:?}");
    assert!(near(f.min_airspeed_command, 10.0, 0.1), "{f:?}");
    assert!(near(f.max_airspeed_command, 17.9, 0.1), "{f:?}");
    let f = figures(&Scenario {
        step: 0.02,
        ..Scenario::paper()
    });
    assert!(near(f.max_tracking_error, 0.23, 0.01), "{f:?}");
    assert!(near(f.rms_tracking_error, 0.19, 0.01), "{f:?}");
    assert!(near(f.time_within_10m, 44.0, 1.0), "{f:?}");
    assert!(near(f.max_model_error, 0.004, 0.001), "{f:?}");
    assert!(near(f.max_observer_error, 0.22, 0.01), "{f:?}");
    assert!(near(f.saturation_time, 4.1, 0.1), "{f:?}");
}

#[test]
fn the_readme_headline_figures_with_the_hold_told_hold_within_their_rounding() {
    // docs/results.md "Results: the paper's scenario" (and the README), the main job's column: the same loop told that
    // its master holds each command over the step it was computed for (link.hold = sameStep).
    let near = |value: f64, printed: f64, last_digit: f64| (value - printed).abs() <= last_digit;
    let mut scenario = Scenario::paper();
    scenario.controller.compensation.hold = Hold::SameStep;
    let f = figures(&scenario);
    assert!(near(f.max_tracking_error, 0.20, 0.01), "{f:?}");
    assert!(near(f.rms_tracking_error, 0.14, 0.01), "{f:?}");
    assert!(near(f.time_within_10m, 44.0, 1.0), "{f:?}");
    assert!(near(f.max_model_error, 0.008, 0.001), "{f:?}");
    assert!(near(f.max_observer_error, 0.20, 0.01), "{f:?}");
    assert!(near(f.saturation_time, 4.6, 0.1), "{f:?}");
    assert!(near(f.min_airspeed_command, 10.1, 0.1), "{f:?}");
    assert!(near(f.max_airspeed_command, 18.0, 0.1), "{f:?}");
    scenario.step = 1.0;
    let f = figures(&scenario);
    assert!(near(f.max_tracking_error, 0.24, 0.01), "{f:?}");
    assert!(near(f.rms_tracking_error, 0.13, 0.01), "{f:?}");
}

#[test]
fn steady_winds_from_four_directions_are_tracked_as_the_readme_says() {
    // docs/results.md: 0 and 3 m/s from the four directions ≤ 1.02 m; at 6 m/s the airspeed floor
    // saturates the envelope and the error is 8.1–8.3 m, inside 10 m.
    for speed in [0.0, 3.0, 6.0] {
        for from_deg in [0.0f64, 90.0, 180.0, 270.0] {
            let to = from_deg.to_radians() + std::f64::consts::PI;
            let mut scenario = Scenario::paper();
            scenario.plant.steady_wind = Vector3::new(speed * to.cos(), speed * to.sin(), 0.0);
            let f = figures(&scenario);
            eprintln!("{speed} m/s from {from_deg}°: {f:?}");
            assert!(f.max_tracking_error <= ULTIMATE_BOUND, "{f:?}");
            // At 6 m/s the design model itself is held off the orbit by its airspeed floor
            // (measured ‖η̂ − η_d‖ 7.9 m), so both bounds are the measured maxima + ~10 %.
            let (bound, model_bound) = if speed < 5.0 { (1.3, 0.02) } else { (9.0, 8.7) };
            assert!(
                f.max_tracking_error <= bound,
                "{speed} m/s from {from_deg}°: {f:?}"
            );
            assert!(
                f.max_model_error <= model_bound,
                "{speed} m/s from {from_deg}°: {f:?}"
            );
        }
    }
}

#[test]
fn commands_stay_inside_the_plant_envelope_and_finite() {
    let mut count = 0;
    fly(&Scenario::paper(), |x| {
        count += 1;
        let c = x.commands;
        assert!(
            c.airspeed.is_finite() && c.course.is_finite() && c.altitude.is_finite(),
            "{x:?}"
        );
        assert!(
            (10.0..=25.0).contains(&c.airspeed),
            "t = {}: airspeed command {}",
            x.time,
            c.airspeed
        );
        assert!(
            (50.0..=150.0).contains(&c.altitude),
            "t = {}: altitude command {}",
            x.time,
            c.altitude
        );
    })
    .unwrap();
    assert_eq!(count, 1501);
}

#[test]
fn a_faster_link_tracks_closer() {
    // The paper blames its 15 m on the 5 Hz link; the error must shrink as the link speeds up.
    let error = |step| {
        figures(&Scenario {
            step,
            ..Scenario::paper()
        })
        .rms_tracking_error
    };
    let (slow, fast) = (error(0.2), error(0.02));
    assert!(fast < 0.5 * slow, "rms {slow} m at 5 Hz, {fast} m at 50 Hz");
}

#[test]
fn light_turbulence_is_tracked_and_the_design_model_does_not_limit_cycle() {
    // MIL-F-8785C light Dryden gusts on the paper's scenario, ten seeds. Before the fix (the
    // design model flying the gusty w_d, the γ-row pulling the along-track share of the law at
    // idle thrust, an altitude hold that dived at idle) seeds 2, 4, 5 reached 53–66 m, with
    // ‖η̂ − η_d‖ 43–56 m: the design model itself limit-cycled between its ±15° limits.
    use uav_track_fmu::plant::turbulence::TurbulenceConfig;
    let mut worst = (0.0f64, 0.0f64);
    for seed in 1..=10 {
        let mut scenario = Scenario::paper();
        scenario.plant.turbulence = Some(TurbulenceConfig {
            seed,
            ..TurbulenceConfig::default()
        });
        let s = figures(&scenario);
        eprintln!(
            "seed {seed}: max ‖η−η_d‖ {:.2} m, rms {:.2} m, max ‖η̂−η_d‖ {:.2} m",
            s.max_tracking_error, s.rms_tracking_error, s.max_model_error
        );
        assert!(s.max_tracking_error <= 20.0, "seed {seed}: {s:?}");
        assert!(s.max_model_error <= 5.0, "seed {seed}: {s:?}");
        // What the law does over seeds 1–10: max 4.9–16.5 m, RMS 2.2–5.3 m, design model
        // ≤ 2.9 m; RMS and design model with ~15–20 % margin.
        assert!(s.rms_tracking_error <= 6.0, "seed {seed}: {s:?}");
        assert!(s.max_model_error <= 3.5, "seed {seed}: {s:?}");
        worst = (
            worst.0.max(s.max_tracking_error),
            worst.1.max(s.max_model_error),
        );
    }
    eprintln!(
        "worst over 10 seeds: ‖η−η_d‖ {:.2} m, ‖η̂−η_d‖ {:.2} m",
        worst.0, worst.1
    );
}

#[test]
fn link_latency_explains_the_papers_15_m() {
    // A command latency τ turns the commanded velocity by ω0·τ, a velocity error N = V_g ω0 τ
    // that the δ-loop (gain ℓ, rotating at ω0) turns into a position error N / √(ℓ² + ω0²):
    // 9 m per second of latency with the paper's numbers, 15 m at about 1.6 s.
    let (vg, omega, ell) = (15.0, 15.0 / 200.0, 0.1);
    for delay_steps in [5, 8, 10] {
        let scenario = Scenario {
            link_delay: delay_steps,
            ..Scenario::paper()
        };
        let tau = delay_steps as f64 * scenario.step;
        let predicted = vg * omega * tau / (ell * ell + omega * omega).sqrt();
        let s = figures(&scenario);
        let relative = (s.rms_tracking_error - predicted).abs() / predicted;
        assert!(
            relative < 0.1,
            "τ = {tau} s: rms {} m, predicted {predicted} m",
            s.rms_tracking_error
        );
        assert!(
            s.max_model_error <= 0.5,
            "the design model stays on the reference: {s:?}"
        );
    }
}

#[test]
fn the_default_integration_step_is_the_largest_within_0_1_mm_of_a_fine_reference() {
    // docs/integration-step.md: the design model replayed on one flight's measurements (the
    // approach with its airspeed floor included) against a 1 ms reference step. The criterion,
    // 0.1 mm, is 1/80 of the design model's own error ‖η̂ − η_d‖ (8 mm) and 1/10⁴ of the
    // tracking error. Measured: 0.05 s → 2.6e-5 m, 0.1 s → 1.9e-4 m, 0.2 s → 3.7e-3 m.
    use uav_track_fmu::control::controller::DEFAULT_STEP;
    use uav_track_fmu::control::ControllerConfig;
    use uav_track_fmu::scenario::integration_step_study;
    assert_eq!(ControllerConfig::default().step, DEFAULT_STEP);
    let rows = integration_step_study(
        &Scenario::paper(),
        0.001,
        &[DEFAULT_STEP, 2.0 * DEFAULT_STEP],
    )
    .unwrap();
    let (default, twice) = (rows[0], rows[1]);
    assert!(
        default.saturation_time > 1.0,
        "envelope inactive: {default:?}"
    );
    assert!(default.max_position_error <= 1e-4, "{default:?}");
    assert!(
        twice.max_position_error > 1e-4,
        "a larger default would do: {twice:?}"
    );
    // RK4 with clamps in its stages: still better than second order between the two.
    assert!(
        twice.max_position_error > 4.0 * default.max_position_error,
        "{default:?} {twice:?}"
    );
}
