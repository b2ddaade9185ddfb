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
    let scenario = Scenario { step: 0.02, ..Scenario::paper() };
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
        assert!(c.airspeed.is_finite() && c.course.is_finite() && c.altitude.is_finite(), "{x:?}");
        assert!((10.0..=25.0).contains(&c.airspeed), "t = {}: airspeed command {}", x.time, c.airspeed);
        assert!((50.0..=150.0).contains(&c.altitude), "t = {}: altitude command {}", x.time, c.altitude);
    })
    .unwrap();
    assert_eq!(count, 1501);
}

#[test]
fn a_faster_link_tracks_closer() {
    // The paper blames its 15 m on the 5 Hz link; the error must shrink as the link speeds up.
    let error = |step| summarize(&Scenario { step, ..Scenario::paper() }, 170.0).unwrap().rms_tracking_error;
    let (slow, fast) = (error(0.2), error(0.02));
    assert!(fast < 0.5 * slow, "rms {slow} m at 5 Hz, {fast} m at 50 Hz");
}
