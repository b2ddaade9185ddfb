//! The paper's scenario (Section III) in plain Rust, plant and controller exchanged Gauss–Seidel
//! at the communication step: the targets of the closed-loop issue, after two orbits
//! (170 s–300 s). The same targets are asserted through the packaged FMUs in tests/python.

use uav_track_fmu::scenario::{fly, summarize, Scenario};

/// The paper's ultimate bound N̄/ℓ = 1 m/s / 0.1 1/s.
const ULTIMATE_BOUND: f64 = 10.0;

#[test]
fn at_5_hz_the_uav_stays_inside_the_papers_ultimate_bound() {
    let s = summarize(&Scenario::paper(), 170.0).unwrap();
    assert!(s.max_tracking_error <= ULTIMATE_BOUND, "{s:?}");
    assert!(s.max_model_error <= 0.5, "{s:?}");
    assert!(s.time_within_10m < 170.0, "{s:?}");
}

#[test]
fn at_50_hz_the_error_is_within_2_m() {
    let scenario = Scenario {
        step: 0.02,
        ..Scenario::paper()
    };
    let s = summarize(&scenario, 170.0).unwrap();
    assert!(s.max_tracking_error <= 2.0, "{s:?}");
    assert!(s.max_model_error <= 0.5, "{s:?}");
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
        summarize(
            &Scenario {
                step,
                ..Scenario::paper()
            },
            170.0,
        )
        .unwrap()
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
        let s = summarize(&scenario, 170.0).unwrap();
        eprintln!(
            "seed {seed}: max ‖η−η_d‖ {:.2} m, rms {:.2} m, max ‖η̂−η_d‖ {:.2} m",
            s.max_tracking_error, s.rms_tracking_error, s.max_model_error
        );
        assert!(s.max_tracking_error <= 20.0, "seed {seed}: {s:?}");
        assert!(s.max_model_error <= 5.0, "seed {seed}: {s:?}");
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
        let s = summarize(&scenario, 170.0).unwrap();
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
