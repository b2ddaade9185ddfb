//! Closed-loop tests of the plant: autopilot step responses (the future FMU acceptance tests),
//! wind, turbulence, stepping and validation. Commands are held 0.2 s, as the 5 Hz master does.

use super::autopilot::{AltitudeHold, SpeedProtection};
use super::*;
use crate::test_names::Named;
use std::f64::consts::{FRAC_PI_2, PI};

/// The master's communication step, s.
const COMM: f64 = 0.2;

fn config(wind: Vector3<f64>) -> PlantConfig {
    PlantConfig {
        steady_wind: wind,
        ..PlantConfig::default()
    }
}

/// Flies `seconds` with commands from `cmd(t)` sampled every 0.2 s; calls `check(t, out)` after
/// each communication step.
fn fly(
    plant: &mut UavPlant,
    seconds: f64,
    mut cmd: impl FnMut(f64) -> Commands,
    mut check: impl FnMut(f64, &PlantOutputs),
) {
    let steps = (seconds / COMM).round() as usize;
    for _ in 0..steps {
        let c = cmd(plant.time());
        plant.advance(&c, COMM);
        check(plant.time(), &plant.outputs());
    }
}

fn trim_commands() -> Commands {
    Commands {
        airspeed: 15.0,
        course: 0.0,
        altitude: 100.0,
    }
}

/// Last time at which |error| exceeded `band` (0 if never).
fn settling_time(samples: &[(f64, f64)], band: f64) -> f64 {
    samples
        .iter()
        .filter(|(_, e)| e.abs() > band)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max)
}

#[test]
fn level_flight_holds_altitude_for_60_s() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let mut worst: f64 = 0.0;
    fly(
        &mut p,
        60.0,
        |_| trim_commands(),
        |_, o| {
            worst = worst.max((o.altitude - 100.0).abs());
            assert!((o.airspeed - 15.0).abs() < 0.1);
        },
    );
    assert!(worst < 1.0, "altitude error {worst} m");
    assert!((p.time() - 60.0).abs() < 1e-9);
}

#[test]
fn course_step_of_90_degrees() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let cmd = Commands {
        course: FRAC_PI_2,
        ..trim_commands()
    };
    let mut errors = Vec::new();
    let mut max_roll: f64 = 0.0;
    fly(
        &mut p,
        40.0,
        |_| cmd,
        |t, o| {
            errors.push((t, wrap_angle(FRAC_PI_2 - o.course)));
            max_roll = max_roll.max(o.roll.abs());
        },
    );
    let ts = settling_time(&errors, 3f64.to_radians());
    let ts1 = settling_time(&errors, 1f64.to_radians());
    let overshoot = errors.iter().map(|(_, e)| -e).fold(0.0, f64::max);
    eprintln!(
        "course 90° step: settles within 3° at {ts:.1} s, within 1° at {ts1:.1} s, overshoot \
         {:.2}°, max |φ| {:.2}°",
        overshoot.to_degrees(),
        max_roll.to_degrees()
    );
    assert!(ts < 20.0, "settling time {ts}");
    assert!(max_roll <= 45f64.to_radians() + 1e-9, "max roll {max_roll}");
}

#[test]
fn altitude_step_of_20_m() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let cmd = Commands {
        altitude: 120.0,
        ..trim_commands()
    };
    let mut errors = Vec::new();
    let mut max_gamma: f64 = 0.0;
    let mut max_dv: f64 = 0.0;
    fly(
        &mut p,
        80.0,
        |_| cmd,
        |t, o| {
            errors.push((t, 120.0 - o.altitude));
            max_gamma = max_gamma.max(o.flight_path_angle.abs());
            max_dv = max_dv.max((o.airspeed - 15.0).abs());
        },
    );
    let ts = settling_time(&errors, 2.0);
    let ts05 = settling_time(&errors, 0.5);
    let overshoot = errors.iter().map(|(_, e)| -e).fold(0.0, f64::max);
    eprintln!(
        "altitude +20 m step: within 2 m at {ts:.1} s, within 0.5 m at {ts05:.1} s, overshoot \
         {overshoot:.2} m, max |γ| {:.2}°, max airspeed deviation {max_dv:.2} m/s",
        max_gamma.to_degrees()
    );
    assert!(ts < 40.0, "settling time {ts}");
    assert!(max_gamma <= 15f64.to_radians(), "max γ {max_gamma}");
}

#[test]
fn airspeed_step_of_3_m_per_s() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let cmd = Commands {
        airspeed: 18.0,
        ..trim_commands()
    };
    let mut errors = Vec::new();
    let mut max_dh: f64 = 0.0;
    fly(
        &mut p,
        40.0,
        |_| cmd,
        |t, o| {
            errors.push((t, 18.0 - o.airspeed));
            max_dh = max_dh.max((o.altitude - 100.0).abs());
            assert!((0.0..=Airframe::ZAGI.max_thrust).contains(&o.thrust));
        },
    );
    let ts = settling_time(&errors, 0.5);
    let ts1 = settling_time(&errors, 0.1);
    let overshoot = errors.iter().map(|(_, e)| -e).fold(0.0, f64::max);
    eprintln!(
        "airspeed +3 m/s step: within 0.5 m/s at {ts:.1} s, within 0.1 m/s at {ts1:.1} s, \
         overshoot {overshoot:.3} m/s, max altitude deviation {max_dh:.2} m"
    );
    assert!(ts < 20.0, "settling time {ts}");
}

#[test]
fn climbing_turn_respects_the_envelope() {
    // Climb 40 m while reversing course at low airspeed: the roll-out of a 45° bank is where the
    // load-factor lag would make γ overshoot without the roll lead of the flight-path loop.
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let cmd = Commands {
        airspeed: 12.0,
        course: 3.0,
        altitude: 140.0,
    };
    let (mut max_gamma, mut max_roll, mut min_v) = (0.0f64, 0.0f64, f64::INFINITY);
    fly(
        &mut p,
        60.0,
        |_| cmd,
        |_, o| {
            max_gamma = max_gamma.max(o.flight_path_angle.abs());
            max_roll = max_roll.max(o.roll.abs());
            min_v = min_v.min(o.airspeed);
        },
    );
    eprintln!(
        "climbing turn at 12 m/s: max |γ| {:.2}°, max |φ| {:.2}°, min V_a {min_v:.2} m/s",
        max_gamma.to_degrees(),
        max_roll.to_degrees()
    );
    assert!(max_gamma < 15.5f64.to_radians(), "max γ {max_gamma}");
    assert!(max_roll <= 45f64.to_radians() + 1e-9);
    assert!(min_v > 11.0);
    let o = p.outputs();
    assert!((o.altitude - 140.0).abs() < 0.5 && wrap_angle(3.0 - o.course).abs() < 0.01);
}

#[test]
fn absurd_commands_are_clamped_to_the_envelope() {
    let mut p = UavPlant::new(&config(Vector3::new(0.0, 3.0, 0.0))).unwrap();
    let cmd = Commands {
        airspeed: 1e9,
        course: -1e9,
        altitude: -1e9,
    };
    let a = Airframe::ZAGI;
    // 25 m/s is the airspeed clamp, but in a 15° dive at idle the Zagi's drag at 25 m/s is less
    // than m g sin 15°: without a limit the aircraft would speed up towards its terminal dive
    // speed, where D(V, cos 15°) = m g sin 15°. The altitude hold's speed protection now
    // flattens the dive near 25 + 1.5 m/s (see `descent_at_idle_does_not_overspeed`); the
    // bound kept here is the physical one, the terminal speed.
    let (s15, c15) = 15f64.to_radians().sin_cos();
    let (mut lo, mut hi) = (25.0, 60.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if a.drag(mid, c15) < a.mass * crate::airframe::GRAVITY * s15 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let terminal = hi;
    let mut max_v: f64 = 0.0;
    fly(
        &mut p,
        120.0,
        |_| cmd,
        |_, o| {
            max_v = max_v.max(o.airspeed);
            assert!(
                o.airspeed < terminal && o.airspeed > 14.0,
                "V = {}",
                o.airspeed
            );
            assert!(o.flight_path_angle.abs() <= 15.5f64.to_radians());
            assert!((0.0..=a.max_thrust).contains(&o.thrust));
            assert!(o.course.is_finite() && o.course.abs() <= PI);
        },
    );
    eprintln!("absurd commands: max V_a {max_v:.2} m/s in the 15° dive (terminal {terminal:.2})");
    let mut q = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let cmd = Commands {
        airspeed: -5.0,
        course: f64::MAX,
        altitude: 1e9,
    };
    fly(
        &mut q,
        120.0,
        |_| cmd,
        |_, o| {
            assert!(o.airspeed > 9.5, "V = {}", o.airspeed);
            assert!(o.position.iter().all(|x| x.is_finite()));
        },
    );
}

#[test]
fn crosswind_course_hold_crabs() {
    // 3 m/s from the west, course north: the aircraft must crab left into the wind.
    let mut p = UavPlant::new(&config(Vector3::new(0.0, 3.0, 0.0))).unwrap();
    let mut worst: f64 = 0.0;
    let mut heading = 0.0;
    fly(
        &mut p,
        80.0,
        |_| trim_commands(),
        |t, o| {
            if t >= 20.0 {
                worst = worst.max(o.course.abs());
                heading = o.heading;
            }
        },
    );
    let crab = (-(3.0f64 / 15.0).asin()).to_degrees();
    eprintln!(
        "crosswind: max |course| after 20 s {:.3}°, heading {:.2}° (theory {crab:.2}°)",
        worst.to_degrees(),
        heading.to_degrees()
    );
    assert!(worst < 2f64.to_radians(), "course error {worst}");
    assert!(
        (heading.to_degrees() - crab).abs() < 0.5,
        "heading {heading}"
    );
    assert_eq!(p.outputs().wind_estimate, Vector3::new(0.0, 3.0, 0.0));
}

/// Flies a course ramp of `rate` rad/s; returns the largest error (rad) after `settle` s against
/// the held command and against the continuous ramp, and the mean error against the ramp.
fn course_ramp(
    plant: &mut UavPlant,
    airspeed: impl Fn(f64) -> f64,
    settle: f64,
) -> (f64, f64, f64) {
    let rate = 0.075;
    let chi0 = plant.outputs().course;
    let (mut held_worst, mut ramp_worst, mut sum, mut count) = (0.0f64, 0.0f64, 0.0, 0usize);
    fly(
        plant,
        settle + 2.0 * PI / rate,
        |t| Commands {
            airspeed: airspeed(t),
            course: chi0 + rate * t,
            altitude: 100.0,
        },
        |t, o| {
            if t >= settle {
                // The command held over the step that just ended was sampled at t − 0.2 s.
                let held = wrap_angle(chi0 + rate * (t - COMM) - o.course);
                let ramp = wrap_angle(chi0 + rate * t - o.course);
                held_worst = held_worst.max(held.abs());
                ramp_worst = ramp_worst.max(ramp.abs());
                sum += ramp;
                count += 1;
            }
        },
    );
    (held_worst, ramp_worst, sum / count as f64)
}

#[test]
fn course_ramp_is_followed_without_steady_lag() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let (held, ramp, mean) = course_ramp(&mut p, |_| 15.0, 30.0);
    eprintln!(
        "course ramp 0.075 rad/s, no wind, 15 m/s: max error {:.3}° vs held command, {:.3}° vs \
         continuous ramp, mean lag {:.3}°",
        held.to_degrees(),
        ramp.to_degrees(),
        mean.to_degrees()
    );
    assert!(ramp < 5f64.to_radians());
    // Type-2 loop: only the 0.2 s sample-and-hold is left (0.075 × 0.1 s on average ≈ 0.43°).
    assert!(mean.abs() < 1f64.to_radians());
}

#[test]
fn course_ramp_in_wind_with_varying_airspeed() {
    // The paper's orbit as the autopilot sees it: 3 m/s wind, airspeed 15 ± 3 m/s at 0.075 rad/s.
    let mut p = UavPlant::new(&config(Vector3::new(0.0, 3.0, 0.0))).unwrap();
    let (held, ramp, mean) = course_ramp(&mut p, |t| 15.0 + 3.0 * (0.075 * t).sin(), 30.0);
    eprintln!(
        "course ramp in 3 m/s wind, airspeed 12–18 m/s: max error {:.3}° vs held command, \
         {:.3}° vs continuous ramp, mean lag {:.3}°",
        held.to_degrees(),
        ramp.to_degrees(),
        mean.to_degrees()
    );
    assert!(ramp < 5f64.to_radians());
}

#[test]
fn orbit_like_commands_are_tracked() {
    // Airspeed and altitude sinusoids at the orbit's 0.075 rad/s: report the tracking lags.
    let mut p = UavPlant::new(&config(Vector3::new(0.0, 3.0, 0.0))).unwrap();
    let w = 0.075;
    let cmd = |t: f64| Commands {
        airspeed: 15.0 + 3.0 * (w * t).sin(),
        course: w * t,
        altitude: 100.0 + 5.0 * (w * t).sin(),
    };
    let (mut dv, mut dh) = (0.0f64, 0.0f64);
    fly(&mut p, 30.0 + 2.0 * PI / w, cmd, |t, o| {
        if t > 30.0 {
            let c = cmd(t);
            dv = dv.max((c.airspeed - o.airspeed).abs());
            dh = dh.max((c.altitude - o.altitude).abs());
        }
    });
    eprintln!("orbit-like commands: max airspeed error {dv:.3} m/s, max altitude error {dh:.3} m");
    assert!(dv < 0.5 && dh < 1.0);
}

#[test]
fn wind_estimate_equals_steady_wind_without_turbulence() {
    let wind = Vector3::new(-1.0, 3.0, 0.5);
    let mut p = UavPlant::new(&config(wind)).unwrap();
    fly(
        &mut p,
        20.0,
        |_| trim_commands(),
        |_, o| {
            assert_eq!(o.wind_estimate, wind);
        },
    );
    // The ground velocity is the air velocity plus the wind (eqs. 17–19).
    let o = p.outputs();
    let s = p.state();
    assert!((o.velocity - s.air_velocity() - wind).norm() < 1e-12);
}

fn turbulent(seed: u64) -> UavPlant {
    UavPlant::new(&PlantConfig {
        turbulence: Some(TurbulenceConfig {
            seed,
            ..TurbulenceConfig::default()
        }),
        steady_wind: Vector3::new(0.0, 3.0, 0.0),
        ..PlantConfig::default()
    })
    .unwrap()
}

#[test]
fn turbulence_is_deterministic_per_seed_and_estimated_with_lag() {
    let (mut a, mut b, mut c) = (turbulent(5), turbulent(5), turbulent(6));
    let mut worst_alt: f64 = 0.0;
    for _ in 0..600 {
        let cmd = trim_commands();
        a.advance(&cmd, COMM);
        b.advance(&cmd, COMM);
        c.advance(&cmd, COMM);
        let o = a.outputs();
        assert_eq!(o.position, b.outputs().position);
        assert_eq!(o.wind_estimate, b.outputs().wind_estimate);
        worst_alt = worst_alt.max((o.altitude - 100.0).abs());
    }
    assert!((a.outputs().position - c.outputs().position).norm() > 0.1);
    // The estimate is a smoothed copy of the gusty wind, not the steady wind.
    let est = a.outputs().wind_estimate;
    assert!((est - Vector3::new(0.0, 3.0, 0.0)).norm() > 1e-3);
    assert!((est - a.wind_at_aircraft()).norm() < 3.0);
    eprintln!("light turbulence, 120 s level flight: max altitude deviation {worst_alt:.2} m");
    assert!(worst_alt < 10.0);
}

#[test]
fn advance_accepts_any_duration() {
    let mut p = UavPlant::new(&config(Vector3::zeros())).unwrap();
    let mut q = p.clone();
    let cmd = Commands {
        course: 1.0,
        ..trim_commands()
    };
    // 0.215 s is not a multiple of the step: 22 substeps of 0.00977 s.
    for _ in 0..10 {
        p.advance(&cmd, 0.215);
    }
    assert!((p.time() - 2.15).abs() < 1e-12);
    // One 0.2 s call equals twenty 0.01 s calls.
    let mut r = q.clone();
    q.advance(&cmd, 0.2);
    for _ in 0..20 {
        r.advance(&cmd, 0.01);
    }
    assert!((q.outputs().position - r.outputs().position).norm() < 1e-9);
    assert!((q.outputs().roll - r.outputs().roll).abs() < 1e-12);
    // A tiny step still advances, a non-positive one is ignored.
    q.advance(&cmd, 1e-6);
    q.advance(&cmd, 0.0);
    q.advance(&cmd, -1.0);
    assert!((q.time() - 0.200001).abs() < 1e-12);
}

#[test]
fn starts_trimmed_at_the_initial_state() {
    let p = UavPlant::new(&PlantConfig::default()).unwrap();
    let o = p.outputs();
    assert_eq!(o.position, Vector3::new(-60.0, -40.0, -100.0));
    assert_eq!(o.velocity, Vector3::new(15.0, 0.0, 0.0));
    assert_eq!(
        (o.roll, o.flight_path_angle, o.load_factor),
        (0.0, 0.0, 1.0)
    );
    assert_eq!(o.thrust, Airframe::ZAGI.drag(15.0, 1.0));
    assert_eq!(p.hold_commands(), trim_commands());
    // Outputs are wrapped.
    let p = UavPlant::new(&PlantConfig {
        initial: InitialState {
            heading: 3.0 * PI,
            ..InitialState::default()
        },
        ..PlantConfig::default()
    })
    .unwrap();
    assert!((p.outputs().heading - PI).abs() < 1e-12);
    assert!(p.outputs().course > 0.0);
}

#[test]
fn validate_rejects_bad_values_naming_the_parameter() {
    assert_eq!(PlantConfig::default().validate(), Ok(()));
    type Mutation = fn(&mut PlantConfig);
    let cases: [(Mutation, &str); 10] = [
        (|c| c.initial.airspeed = 2.0, "initial.airspeed"),
        (|c| c.initial.airspeed = f64::NAN, "initial.airspeed"),
        (|c| c.initial.north = f64::INFINITY, "initial.north"),
        (|c| c.initial.east = 2e6, "initial.east"),
        (|c| c.initial.altitude = f64::NAN, "initial.altitude"),
        (|c| c.initial.heading = f64::NEG_INFINITY, "initial.heading"),
        (|c| c.steady_wind.y = f64::NAN, "environment.windEast"),
        (|c| c.step = 0.0, "the built-in Step"),
        (|c| c.airframe.mass = -1.0, "airframe.mass"),
        (
            |c| c.turbulence = Some(TurbulenceConfig { seed: 0, w20: -1.0 }),
            "environment.turbulenceW20",
        ),
    ];
    for (mutate, name) in cases {
        let mut c = PlantConfig::default();
        mutate(&mut c);
        let e = c.validate().expect_err(name).n();
        assert!(e.starts_with(name), "{name}: {e}");
        assert!(UavPlant::new(&c).is_err());
    }
    let mut c = PlantConfig::default();
    c.initial.airspeed = 2.0;
    assert_eq!(
        c.validate().unwrap_err().n(),
        "initial.airspeed must be in [8, 40] m/s, got 2"
    );
}

#[test]
fn clone_reproduces_the_run() {
    // A clone (what the FMU keeps for fmi2GetFMUstate) continues the run bit for bit.
    let mut a = turbulent(9);
    let cmd = Commands {
        course: 2.0,
        ..trim_commands()
    };
    a.advance(&cmd, 3.0);
    let mut b = a.clone();
    a.advance(&cmd, 3.0);
    b.advance(&cmd, 3.0);
    assert_eq!(a.outputs(), b.outputs());
}

/// A 40 m descent at a 12 m/s command: steeper than the idle glide path (≈ −4.5°), so at idle
/// the altitude loop alone would speed the aircraft up. The speed protection holds V_a within
/// the margin of the command, and the descent still completes.
#[test]
fn descent_at_idle_does_not_overspeed() {
    let ap = AutopilotConfig::default();
    let margin = ap.altitude.speed_protection_margin;
    for protected in [true, false] {
        let mut c = config(Vector3::zeros());
        if !protected {
            c.autopilot.altitude.speed_protection_gain = 0.0;
        }
        let mut p = UavPlant::new(&c).unwrap();
        let cmd = Commands {
            airspeed: 12.0,
            altitude: 60.0,
            ..trim_commands()
        };
        // Settle at 12 m/s first (the deceleration from 15 m/s is not the point).
        fly(
            &mut p,
            20.0,
            |_| Commands {
                altitude: 100.0,
                ..cmd
            },
            |_, _| {},
        );
        let mut errors = Vec::new();
        let mut max_v: f64 = 0.0;
        fly(
            &mut p,
            120.0,
            |_| cmd,
            |t, o| {
                errors.push((t, 60.0 - o.altitude));
                max_v = max_v.max(o.airspeed);
            },
        );
        let ts = settling_time(&errors, 1.0) - 20.0;
        eprintln!(
            "descent of 40 m at 12 m/s, speed protection {protected}: max V_a {max_v:.2} m/s, \
             within 1 m at {ts:.1} s"
        );
        if protected {
            assert!(max_v <= 12.0 + margin + 0.3, "max V_a {max_v}");
            assert!(ts < 100.0, "settling time {ts}");
        } else {
            // The overspeed the protection removes (so this test is not vacuous).
            assert!(max_v > 12.0 + margin + 2.0, "max V_a {max_v}");
        }
    }
}

/// The band contains steady level flight at the command, and tightens from below as the
/// airspeed exceeds the command (at idle, only a shallower path can slow the aircraft; well
/// above the band, only a climb).
#[test]
fn speed_protection_band() {
    let a = Airframe::ZAGI;
    let hold = AutopilotConfig::default().altitude;
    let at = |v: f64| hold.speed_protection(&a.polar(), 15.0, v, 1.0);
    let trim = at(15.0);
    assert!(
        trim.lower < -3f64.to_radians() && trim.upper > 15f64.to_radians(),
        "{trim:?}"
    );
    assert!(at(17.0).lower > trim.lower && at(22.0).lower > 0.0);
    assert!(at(13.0).upper < trim.upper);
    let off = AltitudeHold {
        speed_protection_gain: 0.0,
        ..hold
    };
    assert_eq!(
        off.speed_protection(&a.polar(), 15.0, 30.0, 1.0),
        SpeedProtection::NONE
    );
}

// ---- kinematics: the position is the integral of the ground velocity (eqs. 17–19) ----------

/// Orbit-like commands: a course ramp at the paper's ω0 = 0.075 rad/s, a slow altitude wave and
/// an airspeed step, so that every velocity component varies.
fn manoeuvring(t: f64) -> Commands {
    Commands {
        airspeed: if t < 30.0 { 15.0 } else { 17.0 },
        course: 0.075 * t,
        altitude: 100.0 + 5.0 * (0.075 * t).sin(),
    }
}

/// Flies `seconds` with [`manoeuvring`] commands, stepping at the plant's internal step h, and
/// returns (Δp, ∫ v dt, ∫ v_air dt): v the `velocity` output, v_air = V_a (cosψ cosγ_a,
/// sinψ cosγ_a, −sinγ_a) from the `airspeed`, `heading` and `flightPathAngle` outputs, both
/// integrated by the trapezoidal rule.
fn integrate_outputs(plant: &mut UavPlant, seconds: f64) -> [Vector3<f64>; 3] {
    let h = PlantConfig::default().step;
    let air = |o: &PlantOutputs| {
        let (sg, cg) = o.flight_path_angle.sin_cos();
        let (sp, cp) = o.heading.sin_cos();
        o.airspeed * Vector3::new(cp * cg, sp * cg, -sg)
    };
    let start = plant.outputs();
    let (mut ground, mut through_air) = (Vector3::zeros(), Vector3::zeros());
    let mut last = start;
    for k in 0..(seconds / h).round() as usize {
        plant.advance(&manoeuvring(k as f64 * h), h);
        let o = plant.outputs();
        ground += 0.5 * h * (last.velocity + o.velocity);
        through_air += 0.5 * h * (air(&last) + air(&o));
        last = o;
    }
    [last.position - start.position, ground, through_air]
}

#[test]
fn the_position_moves_by_the_integrated_velocity_in_steady_wind() {
    // w_n ≠ w_e, so a north/east swap anywhere between the wind and η' shows. The trapezoidal
    // rule's error over 120 s at h = 0.01 s is below h²/12 ∫|v''| dt ≈ 1e-5 · 120 · 1 m/s³ ≈ 1 mm
    // (measured 9e-6 m over 266 m); a swap moves Δp by 5 m/s · 120 s.
    let wind = Vector3::new(2.0, -3.0, 0.0);
    let mut p = UavPlant::new(&config(wind)).unwrap();
    let [moved, integrated, _] = integrate_outputs(&mut p, 120.0);
    let error = (moved - integrated).norm();
    eprintln!(
        "steady wind: |Δp − ∫v dt| = {error:.2e} m over |Δp| = {:.0} m",
        moved.norm()
    );
    assert!(error < 1e-3, "Δp {moved:?}, ∫v dt {integrated:?}");
}

#[test]
fn the_position_moves_by_the_integrated_velocity_in_turbulence() {
    // The gust is held over each internal step and the velocity output uses the gust after the
    // step, so the trapezoid differs from the exact Δp by h (w_end − w_start)/2 — telescoping,
    // a few cm at most (measured 9e-3 and 1e-2 m) — besides the 1 mm of the rule itself.
    for seed in [3, 7] {
        let mut p = turbulent(seed);
        let [moved, integrated, _] = integrate_outputs(&mut p, 120.0);
        let error = (moved - integrated).norm();
        eprintln!("turbulence seed {seed}: |Δp − ∫v dt| = {error:.2e} m");
        assert!(
            error < 0.05,
            "seed {seed}: Δp {moved:?}, ∫v dt {integrated:?}"
        );
    }
}

#[test]
fn a_plant_in_steady_wind_drifts_with_it() {
    // Relative to the air mass the aircraft flies V_a (cosψ cosγ_a, sinψ cosγ_a, −sinγ_a); over
    // T seconds the air mass itself carries it by w T (eqs. 17–19). Also with a vertical wind.
    let seconds = 120.0;
    for wind in [
        Vector3::new(2.0, -3.0, 0.0),
        Vector3::new(-4.0, 1.0, 0.5),
        Vector3::zeros(),
    ] {
        let mut p = UavPlant::new(&config(wind)).unwrap();
        let [moved, _, through_air] = integrate_outputs(&mut p, seconds);
        let drift = moved - through_air;
        eprintln!(
            "wind {wind:?}: drift {drift:?} m, w T = {:?} m",
            wind * seconds
        );
        assert!(
            (drift - wind * seconds).norm() < 1e-3,
            "wind {wind:?}: drift {drift:?}, expected {:?}",
            wind * seconds
        );
    }
}

/// The rollback copy (`copy_to`, used before every FMU step) makes any other plant this one from
/// then on: outputs and serialized state bit for bit, with the command link's live samples only
/// copied -- with and without a link latency, and with turbulence.
#[test]
fn a_rollback_copy_flies_on_as_the_original() {
    let turbulent = TurbulenceConfig {
        seed: 7,
        ..TurbulenceConfig::default()
    };
    for (latency, turbulence) in [
        (0.0, None),
        (1.6, None),
        (0.37, Some(turbulent)),
        (5.0, None),
    ] {
        let mut a = UavPlant::new(&PlantConfig {
            link_latency: latency,
            turbulence,
            ..config(Vector3::new(0.0, 3.0, 0.0))
        })
        .unwrap();
        // A stale copy of another plant (no latency, other wind), flown elsewhere first.
        let mut stale = UavPlant::new(&config(Vector3::new(1.0, 0.0, 0.0))).unwrap();
        let command = |t: f64| Commands {
            airspeed: 14.0 + (t * 0.3).sin(),
            course: 0.2 * t,
            altitude: 100.0 + t,
        };
        fly(&mut stale, 3.0, command, |_, _| {});
        for k in 0..40 {
            let c = command(a.time());
            a.advance(&c, COMM);
            if k % 13 == 0 {
                let mut b = stale.clone();
                a.copy_to(&mut b);
                assert_eq!(
                    bincode::serialize(&b).unwrap(),
                    bincode::serialize(&a).unwrap()
                );
                let mut a2 = a.clone();
                for _ in 0..30 {
                    let c = command(a2.time());
                    a2.advance(&c, COMM);
                    b.advance(&c, COMM);
                    assert_eq!(format!("{:?}", a2.outputs()), format!("{:?}", b.outputs()));
                }
                assert_eq!(
                    bincode::serialize(&b).unwrap(),
                    bincode::serialize(&a2).unwrap()
                );
                stale = b;
            }
        }
    }
}
