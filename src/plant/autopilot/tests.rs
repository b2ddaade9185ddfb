use super::*;

#[test]
fn pi_anti_windup_stops_integrating_in_saturation() {
    let mut i = 0.0;
    // Large positive error saturates the output: the integrator must not grow.
    for _ in 0..1000 {
        let u = pi_step(1.0, 1.0, (-1.0, 1.0), 0.0, 5.0, &mut i, 0.01);
        assert_eq!(u, 1.0);
    }
    assert_eq!(i, 0.0);
    // An error that pulls out of saturation is integrated.
    let u = pi_step(1.0, 1.0, (-1.0, 1.0), 0.0, 0.5, &mut i, 0.01);
    assert!(i > 0.0 && u < 1.0);
}

#[test]
fn course_error_is_wrapped() {
    let hold = AutopilotConfig::default().course;
    let mut i = 0.0;
    // Command 350°, course 10°: a 20° left turn, not a 340° right turn.
    let phi = hold.update(350f64.to_radians(), 10f64.to_radians(), &mut i, 0.01);
    assert!(phi < 0.0);
    // Any multiple of 2π in the command changes nothing.
    let mut j = 0.0;
    let phi2 = hold.update(
        350f64.to_radians() + 6.0 * std::f64::consts::PI,
        10f64.to_radians(),
        &mut j,
        0.01,
    );
    assert!((phi - phi2).abs() < 1e-9);
}

#[test]
fn commands_outside_the_envelope_are_clamped() {
    let a = Airframe::ZAGI;
    let c = AutopilotConfig::default();
    let mut i1 = 0.0;
    let mut i2 = 0.0;
    let t1 = c
        .airspeed
        .update(&a.polar(), 1000.0, 15.0, 1.0, 0.0, &mut i1, 0.01);
    let t2 = c
        .airspeed
        .update(&a.polar(), 25.0, 15.0, 1.0, 0.0, &mut i2, 0.01);
    assert_eq!(t1, t2);
    assert!(t1 <= a.max_thrust);
    let level = crate::angle::SinCos::of(0.0);
    let n = c
        .flight_path
        .update(&a.polar(), 1.0, 12.0, 0.0, level, level, 0.0);
    assert!(n <= a.max_load_factor(12.0).min(c.flight_path.max_load_factor));
    let n = c
        .flight_path
        .update(&a.polar(), -1.0, 15.0, 0.0, level, level, 0.0);
    assert_eq!(n, 0.0);
}

#[test]
fn default_config_is_valid_and_validation_names_the_parameter() {
    assert_eq!(AutopilotConfig::default().validate(), Ok(()));
    let mut c = AutopilotConfig::default();
    c.course.ki = f64::NAN;
    // No variable of UavPlant sets the successive-loop gains: the error names the field.
    let e = c.validate().unwrap_err();
    assert_eq!(e.subject(), crate::plant::Field::CourseKi, "{e}");
    let c = AutopilotConfig {
        wind_estimate_time_constant: 0.0,
        ..AutopilotConfig::default()
    };
    let e = c.validate().unwrap_err();
    assert_eq!(
        e.subject(),
        crate::plant::Field::WindEstimateTimeConstant,
        "{e}"
    );
}
