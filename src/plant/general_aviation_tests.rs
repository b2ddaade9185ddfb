//! The general-aviation autopilot (`autopilot.kind` = 1) against its first-order design: course
//! time constant T = V/(g K), steady-turn lag T·ω, rate-limited climb, airspeed by throttle; and
//! the default autopilot's responses beside it.

use super::autopilot::{AutopilotKind, GeneralAviation, GENERAL_AVIATION_COURSE_TIME_CONSTANT};
use super::responses::{self, measure, Responses};
use super::*;
use crate::airframe::GRAVITY;
use crate::test_names::Named;

fn general_aviation() -> PlantConfig {
    let mut c = PlantConfig::default();
    c.autopilot.kind = AutopilotKind::GeneralAviation;
    c
}

fn report(name: &str, r: &Responses) {
    eprintln!(
        "{name}: course step rise {:.2} s, turn lag {:.2}° at {:.1}° bank, altitude step settles \
         {:.1} s (max climb {:.2} m/s, overshoot {:.2} m), altitude ramp lag {:.2} m, airspeed \
         rise {:.2} s",
        r.course_step_rise,
        r.course_ramp_lag.to_degrees(),
        r.turn_bank.to_degrees(),
        r.altitude_step_settling,
        r.altitude_step_max_climb_rate,
        r.altitude_step_overshoot,
        r.altitude_ramp_lag,
        r.airspeed_step_rise
    );
}

#[test]
fn default_gains_give_a_five_second_course_time_constant_at_15_m_per_s() {
    let ga = GeneralAviation::default();
    let t = ga.course.time_constant(15.0);
    assert!((t - 5.0).abs() < 1e-12, "{t}");
    assert!((ga.course.bank_per_course_error - 15.0 / (GRAVITY * 5.0)).abs() < 1e-15);
    assert!((ga.course.max_bank - 30f64.to_radians()).abs() < 1e-15);
}

#[test]
fn general_aviation_course_loop_is_first_order_with_time_constant_t() {
    let r = measure(&general_aviation());
    report("general aviation", &r);
    let t = GENERAL_AVIATION_COURSE_TIME_CONSTANT;
    // First order: 63 % at T. The roll loop (1/k_φ = 0.2 s) delays it a little, tan φ > φ
    // speeds it up a little (4.99 s measured); no overshoot (no integral).
    assert!(
        (r.course_step_rise - t).abs() < 0.05 * t,
        "rise {}",
        r.course_step_rise
    );
    assert!(
        r.course_step_overshoot < 1e-3,
        "{}",
        r.course_step_overshoot
    );
}

#[test]
fn general_aviation_lags_a_steady_turn_by_t_omega() {
    let r = measure(&general_aviation());
    let t = GENERAL_AVIATION_COURSE_TIME_CONSTANT;
    let predicted = t * responses::TURN_RATE;
    // Exactly, e = atan(V ω/g)/K (the bank the turn needs over K): T ω to 0.4 % at 6.5° bank.
    let exact = (15.0 * responses::TURN_RATE / GRAVITY).atan()
        / GeneralAviation::default().course.bank_per_course_error;
    eprintln!(
        "steady turn at {} rad/s: lag {:.3}°, T·ω = {:.3}°, atan(Vω/g)/K = {:.3}°",
        responses::TURN_RATE,
        r.course_ramp_lag.to_degrees(),
        predicted.to_degrees(),
        exact.to_degrees()
    );
    assert!(
        (r.course_ramp_lag - predicted).abs() < 0.02 * predicted,
        "lag {}° vs T·ω {}°",
        r.course_ramp_lag.to_degrees(),
        predicted.to_degrees()
    );
    assert!((r.course_ramp_lag - exact).abs() < 0.01 * exact);
    assert!((r.turn_bank - (15.0 * responses::TURN_RATE / GRAVITY).atan()).abs() < 0.01);
}

#[test]
fn default_autopilot_follows_the_same_turn_without_steady_lag() {
    let r = measure(&PlantConfig::default());
    report("successive loop closure", &r);
    assert!(
        r.course_ramp_lag.abs() < 0.2f64.to_radians(),
        "{}",
        r.course_ramp_lag
    );
    assert!(r.altitude_ramp_lag.abs() < 0.2, "{}", r.altitude_ramp_lag);
    assert!(r.course_step_rise < 2.0);
}

#[test]
fn general_aviation_climbs_at_its_rate_limit_then_settles_without_overshoot() {
    let r = measure(&general_aviation());
    let ga = GeneralAviation::default().altitude;
    assert!(r.altitude_step_max_climb_rate <= ga.max_climb_rate * 1.02);
    assert!(r.altitude_step_max_climb_rate >= ga.max_climb_rate * 0.95);
    assert!(
        r.altitude_step_overshoot < 0.05,
        "{}",
        r.altitude_step_overshoot
    );
    // 10 m at 2 m/s, then 5 s · ln(10/2) to within 2 m: ≈ 13 s, plus the flight-path lag.
    assert!(
        (12.0..16.0).contains(&r.altitude_step_settling),
        "{}",
        r.altitude_step_settling
    );
    // Proportional climb command: a ramp of ḣ is lagged by ḣ / K_h = 5 m.
    let lag = responses::CLIMB_RAMP / ga.climb_rate_per_altitude_error;
    assert!(
        (r.altitude_ramp_lag - lag).abs() < 0.05 * lag,
        "{}",
        r.altitude_ramp_lag
    );
}

#[test]
fn general_aviation_airspeed_is_first_order_by_throttle() {
    let r = measure(&general_aviation());
    // 1/k_V = 2 s plus the 0.2 s motor lag.
    assert!(
        (2.0..2.5).contains(&r.airspeed_step_rise),
        "{}",
        r.airspeed_step_rise
    );
}

#[test]
fn kind_values_and_general_aviation_parameters_are_checked_by_name() {
    assert_eq!(
        AutopilotKind::from_value(0.0),
        Ok(AutopilotKind::SuccessiveLoopClosure)
    );
    assert_eq!(
        AutopilotKind::from_value(1.0),
        Ok(AutopilotKind::GeneralAviation)
    );
    for bad in [2.0, -1.0, 0.5, f64::NAN] {
        assert!(AutopilotKind::from_value(bad)
            .unwrap_err()
            .n()
            .starts_with("autopilot.kind"));
    }
    type Mutation = fn(&mut GeneralAviation);
    let cases: [(Mutation, &str); 5] = [
        (
            |g| g.course.bank_per_course_error = 0.0,
            "bankPerCourseError",
        ),
        (|g| g.course.max_bank = 1.2, "maxBank"),
        (
            |g| g.altitude.climb_rate_per_altitude_error = f64::NAN,
            "climbRatePerAltitudeError",
        ),
        (|g| g.altitude.max_climb_rate = -1.0, "maxClimbRate"),
        (|g| g.airspeed.airspeed_gain = 1e3, "airspeedGain"),
    ];
    for (mutate, name) in cases {
        let mut c = general_aviation();
        mutate(&mut c.autopilot.general_aviation);
        let e = c.validate().unwrap_err().n();
        assert!(
            e.starts_with(&format!("autopilot.generalAviation.{name}")),
            "{e}"
        );
    }
}
