use super::*;
use crate::plant::Commands;
use crate::test_names::Named;
use approx::assert_relative_eq;

fn aerosonde() -> Plant6Dof {
    Plant6Dof::new(&Plant6DofConfig::aerosonde()).unwrap()
}

#[test]
fn trim_at_25_m_s_reaches_rounding_level_and_the_default_gains_are_its_design() {
    let a = RigidAirframe::AEROSONDE;
    let t = trim::trim_level(&a, 25.0).unwrap();
    assert!(t.residual < 1e-12, "residual {:e}", t.residual);
    // Plausible Aerosonde cruise: a few degrees of α, the propeller pulling at ~3/4 throttle.
    assert!((0.02..0.1).contains(&t.alpha), "{t:?}");
    assert!((0.5..0.95).contains(&t.surfaces.throttle), "{t:?}");
    let tf = TransferFunctions::at(&a, &t);
    let designed = AutopilotDesign::AEROSONDE.gains(&tf, 25.0);
    let pairs = [
        (
            DEFAULT_GAINS.roll_from_aileron.kp,
            designed.roll_from_aileron.kp,
        ),
        (
            DEFAULT_GAINS.roll_from_aileron.kd,
            designed.roll_from_aileron.kd,
        ),
        (
            DEFAULT_GAINS.course_from_roll.kp,
            designed.course_from_roll.kp,
        ),
        (
            DEFAULT_GAINS.course_from_roll.ki,
            designed.course_from_roll.ki,
        ),
        (DEFAULT_GAINS.yaw_damper.kr, designed.yaw_damper.kr),
        (
            DEFAULT_GAINS.pitch_from_elevator.kp,
            designed.pitch_from_elevator.kp,
        ),
        (
            DEFAULT_GAINS.pitch_from_elevator.kd,
            designed.pitch_from_elevator.kd,
        ),
        (
            DEFAULT_GAINS.altitude_from_pitch.kp,
            designed.altitude_from_pitch.kp,
        ),
        (
            DEFAULT_GAINS.altitude_from_pitch.ki,
            designed.altitude_from_pitch.ki,
        ),
        (
            DEFAULT_GAINS.airspeed_from_throttle.kp,
            designed.airspeed_from_throttle.kp,
        ),
        (
            DEFAULT_GAINS.airspeed_from_throttle.ki,
            designed.airspeed_from_throttle.ki,
        ),
    ];
    for (kept, design) in pairs {
        assert_relative_eq!(kept, design, max_relative = 1e-6);
    }
    assert_eq!(
        designed.yaw_damper.washout,
        DEFAULT_GAINS.yaw_damper.washout
    );
}

#[test]
fn the_design_places_the_inner_loops_where_asked() {
    // Closed roll loop s² + (a_φ1 + a_φ2 k_d) s + a_φ2 k_p: ω² = 225, 2ζω = 27.
    let a = RigidAirframe::AEROSONDE;
    let t = trim::trim_level(&a, 25.0).unwrap();
    let tf = TransferFunctions::at(&a, &t);
    let g = AutopilotDesign::AEROSONDE.gains(&tf, 25.0);
    let r = g.roll_from_aileron;
    assert_relative_eq!(tf.a_phi2 * r.kp, 225.0, max_relative = 1e-12);
    assert_relative_eq!(tf.a_phi1 + tf.a_phi2 * r.kd, 27.0, max_relative = 1e-12);
    let p = g.pitch_from_elevator;
    assert_relative_eq!(
        tf.a_theta2 + tf.a_theta3 * p.kp,
        225.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(tf.a_theta1 + tf.a_theta3 * p.kd, 24.0, max_relative = 1e-12);
    // The roll-mode coefficient matches the Jacobian's fastest mode within the one-DOF
    // approximation's accuracy (10 %), and the step follows from it.
    let fastest = trim::fastest_mode(&a, &t);
    assert!(
        (fastest / tf.a_phi1 - 1.0).abs() < 0.1,
        "{fastest} vs {}",
        tf.a_phi1
    );
    assert_eq!(internal_step(fastest), 0.01);
    assert_eq!(aerosonde().step(), 0.01);
    assert_eq!(internal_step(50.0), 1.0 / 200.0);
}

#[test]
fn no_trim_names_the_condition() {
    let a = RigidAirframe::AEROSONDE;
    let e = trim::trim_level(&a, 10.0).unwrap_err();
    assert!(e.contains("below the stall speed"), "{e}");
    let e = trim::trim_level(&a, 12.0).unwrap_err();
    assert!(e.contains("elevator saturated"), "{e}");
    let e = trim::trim_level(&a, 40.0).unwrap_err();
    assert!(e.contains("throttle saturated"), "{e}");
    let mut c = Plant6DofConfig::aerosonde();
    c.initial.airspeed = 40.0;
    let e = Plant6Dof::new(&c).unwrap_err().n();
    assert!(
        e.contains("initial.airspeed = 40") && e.contains("throttle"),
        "{e}"
    );
}

#[test]
fn trimmed_level_flight_holds_for_60_s() {
    for wind in [Vector3::zeros(), Vector3::new(0.0, 3.0, 0.0)] {
        let mut p = Plant6Dof::new(&Plant6DofConfig {
            steady_wind: wind,
            ..Plant6DofConfig::aerosonde()
        })
        .unwrap();
        let hold = p.hold_commands();
        let (mut dh, mut dv) = (0.0f64, 0.0f64);
        for _ in 0..300 {
            p.advance(&hold, 0.2);
            let o = p.outputs();
            dh = dh.max((o.common.altitude - 100.0).abs());
            dv = dv.max((o.common.airspeed - 25.0).abs());
        }
        assert!(
            dh <= 0.5 && dv <= 0.2,
            "wind {wind:?}: altitude {dh} m, airspeed {dv} m/s"
        );
        // In fact it stays at rounding level: the trim is an equilibrium of the closed loop.
        assert!(
            dh < 1e-6 && dv < 1e-6,
            "wind {wind:?}: altitude {dh} m, airspeed {dv} m/s"
        );
    }
}

#[test]
fn quaternion_norm_stays_one_through_manoeuvres() {
    let mut p = Plant6Dof::new(&Plant6DofConfig {
        turbulence: Some(TurbulenceConfig::default()),
        steady_wind: Vector3::new(2.0, -3.0, 0.0),
        ..Plant6DofConfig::aerosonde()
    })
    .unwrap();
    let mut worst = 0.0f64;
    for k in 0..1500 {
        // A course reversal, a climb and a speed change every 30 s.
        let phase = (k / 150) % 3;
        let commands = Commands {
            airspeed: [25.0, 30.0, 20.0][phase],
            course: [3.0, -1.0, 1.5][phase],
            altitude: [100.0, 130.0, 90.0][phase],
        };
        p.advance(&commands, 0.2);
        worst = worst.max((p.state().attitude.norm() - 1.0).abs());
    }
    assert!(worst < 1e-9, "|q| deviates by {worst:e}");
    p.check_consistency().unwrap();
}

#[test]
fn without_wind_ground_and_air_velocity_agree_and_with_wind_they_differ_by_it() {
    for wind in [Vector3::zeros(), Vector3::new(1.0, 3.0, -0.5)] {
        let mut p = Plant6Dof::new(&Plant6DofConfig {
            steady_wind: wind,
            ..Plant6DofConfig::aerosonde()
        })
        .unwrap();
        let mut c = p.hold_commands();
        c.course += 1.0;
        for _ in 0..50 {
            p.advance(&c, 0.2);
            let o = p.outputs();
            let air = dynamics::rotation(&p.state().attitude)
                .transform_vector(&dynamics::air_velocity(p.state(), &wind));
            assert!((o.common.velocity - air - wind).norm() < 1e-12);
            assert_relative_eq!(air.norm(), o.common.airspeed, max_relative = 1e-12);
            if wind == Vector3::zeros() {
                assert_relative_eq!(
                    o.common.velocity.norm(),
                    o.common.airspeed,
                    max_relative = 1e-12
                );
            }
        }
    }
}

#[test]
fn engine_off_glide_sinks_at_the_polar_rate() {
    // Symmetric glide: from the level trim with sideslip and lateral inputs zeroed, the
    // aircraft stays in its plane of symmetry; throttle 0 (engine off, propeller folded) and the
    // trim elevator held. It settles into the steady glide at the α the elevator balances.
    let mut p = aerosonde();
    let t = *p.trim();
    p.state = Trim { beta: 0.0, ..t }.state(p.state.position, 0.0, &Vector3::zeros());
    let glide = Surfaces {
        throttle: 0.0,
        aileron: 0.0,
        rudder: 0.0,
        ..t.surfaces
    };
    // 300 s lets the lightly damped phugoid die out.
    p.advance_open_loop(&glide, 300.0);
    let (h0, time0) = (p.outputs().common.altitude, p.time());
    p.advance_open_loop(&glide, 20.0);
    let o = p.outputs();
    let sink = (h0 - o.common.altitude) / (p.time() - time0);
    // The polar at that α: tan γ = C_D/C_L, V = √(2 m g cos γ/(ρ S C_L)), sink = V sin γ.
    let a = RigidAirframe::AEROSONDE;
    let lo = &a.longitudinal;
    let cl = dynamics::lift_coefficient(&a, o.alpha) + lo.c_l_delta_e * glide.elevator;
    let cd = dynamics::drag_coefficient(&a, o.alpha) + lo.c_d_delta_e * glide.elevator;
    let gamma = (cd / cl).atan();
    let v = (2.0 * a.mass * GRAVITY * gamma.cos() / (a.air_density * a.wing_area * cl)).sqrt();
    let expected = v * gamma.sin();
    println!(
        "engine-off glide: sink {sink:.4} m/s, polar {expected:.4} m/s, V {:.3} m/s, L/D {:.2}",
        o.common.airspeed,
        cl / cd
    );
    assert_eq!(o.common.thrust, 0.0);
    assert!(o.common.roll.abs() < 1e-9 && o.beta.abs() < 1e-9, "{o:?}");
    assert!(
        (sink / expected - 1.0).abs() < 0.01,
        "sink {sink} m/s, polar {expected} m/s (V {v}, L/D {})",
        cl / cd
    );
    assert_relative_eq!(o.common.airspeed, v, max_relative = 0.01);
}

#[test]
fn steps_respect_the_limits_and_settle() {
    // Course +90°, altitude +20 m, airspeed +5 m/s from the trim at 25 m/s: every response
    // settles within 2 % (course 2°) inside 30 s, never beyond the bank, pitch or surface limits.
    let g = DEFAULT_GAINS;
    let a = RigidAirframe::AEROSONDE;
    for (dv, dchi, dh) in [(0.0, FRAC_PI_2, 0.0), (0.0, 0.0, 20.0), (5.0, 0.0, 0.0)] {
        let mut p = aerosonde();
        let mut c = p.hold_commands();
        c.airspeed += dv;
        c.course += dchi;
        c.altitude += dh;
        for _ in 0..300 {
            p.advance(&c, 0.1);
            let o = p.outputs();
            let s = o.surfaces;
            assert!(
                o.common.roll.abs() <= g.course_from_roll.max_roll + 0.05,
                "{o:?}"
            );
            assert!(
                o.pitch.abs() <= g.altitude_from_pitch.max_pitch + 0.05,
                "{o:?}"
            );
            assert!(s.elevator.abs() <= a.limits.elevator && s.aileron.abs() <= a.limits.aileron);
            assert!(s.rudder.abs() <= a.limits.rudder && (0.0..=1.0).contains(&s.throttle));
        }
        let o = p.outputs();
        assert!((o.common.airspeed - c.airspeed).abs() < 0.1, "{o:?}");
        assert!(
            crate::angle::wrap_angle(o.common.course - c.course).abs() < 2f64.to_radians(),
            "{o:?}"
        );
        assert!((o.common.altitude - c.altitude).abs() < 0.4, "{o:?}");
    }
}

#[test]
fn the_link_delays_the_commands_by_whole_internal_steps() {
    let mut delayed = Plant6Dof::new(&Plant6DofConfig {
        link_latency: 0.5,
        ..Plant6DofConfig::aerosonde()
    })
    .unwrap();
    let mut direct = aerosonde();
    assert_eq!(delayed.link_delay_steps(), 50);
    assert!(delayed.check_step(0.2).is_ok() && delayed.check_step(0.015).is_err());
    let mut c = direct.hold_commands();
    c.course += 1.0;
    let hold = direct.hold_commands();
    // The delayed plant flies the hold command for 0.5 s, then what the direct one flew.
    for _ in 0..5 {
        delayed.advance(&c, 0.1);
    }
    let mut reference = aerosonde();
    reference.advance(&hold, 0.5);
    assert_eq!(delayed.state(), reference.state());
    // Then it flies, 0.5 s late, exactly what the direct plant flies (up to the position the
    // extra 0.5 s added).
    for _ in 0..20 {
        delayed.advance(&c, 0.1);
        direct.advance(&c, 0.1);
        let (d, r) = (delayed.outputs(), direct.outputs());
        assert!(
            (d.common.course - r.common.course).abs() < 1e-9
                && (d.common.roll - r.common.roll).abs() < 1e-9
        );
        assert!((d.common.velocity - r.common.velocity).norm() < 1e-9);
    }
    assert!(direct.outputs().common.course > 0.3, "the turn has begun");
}

use crate::airframe::GRAVITY;
use crate::plant::turbulence::TurbulenceConfig;
use std::f64::consts::FRAC_PI_2;

#[test]
fn a_restored_state_with_commands_in_the_link_that_are_not_finite_is_refused() {
    // The shared check_consistency (plant::shared) covers the command link for both plants;
    // before, only the point-mass plant looked at it.
    let mut config = Plant6DofConfig::aerosonde();
    config.link_latency = 0.4;
    let plant = Plant6Dof::new(&config).unwrap();
    assert!(plant.check_consistency().is_ok());
    let nan = Commands {
        airspeed: f64::NAN,
        course: 0.0,
        altitude: 100.0,
    };
    let poisoned = Plant6Dof {
        surroundings: Surroundings::new(config.steady_wind, None, plant.step(), 0.4, nan).unwrap(),
        ..plant
    };
    let e = poisoned.check_consistency().unwrap_err();
    assert!(e.contains("link"), "{e}");
}

/// The rollback copy (`copy_to`) of the 6-DOF plant: a stale plant made this one flies on
/// bit for bit, with a link latency (only the live samples of the link are copied).
#[test]
fn a_rollback_copy_flies_on_as_the_original() {
    let mut a = Plant6Dof::new(&Plant6DofConfig {
        link_latency: 0.8,
        ..Plant6DofConfig::aerosonde()
    })
    .unwrap();
    let mut stale = aerosonde();
    let command = |t: f64| Commands {
        airspeed: 25.0,
        course: 0.05 * t,
        altitude: 100.0 + 0.5 * t,
    };
    for _ in 0..10 {
        let c = command(stale.time());
        stale.advance(&c, 0.2);
    }
    for _ in 0..25 {
        let c = command(a.time());
        a.advance(&c, 0.2);
    }
    a.copy_to(&mut stale);
    assert_eq!(
        bincode::serialize(&stale).unwrap(),
        bincode::serialize(&a).unwrap()
    );
    for _ in 0..40 {
        let c = command(a.time());
        a.advance(&c, 0.2);
        stale.advance(&c, 0.2);
        assert_eq!(
            format!("{:?}", a.outputs()),
            format!("{:?}", stale.outputs())
        );
    }
    assert_eq!(
        bincode::serialize(&stale).unwrap(),
        bincode::serialize(&a).unwrap()
    );
}
