//! Where the paper's ~15 m (and our ~1 m) come from: the paper's scenario at 5 Hz with a slower
//! command link and a lagging altitude loop (the paper reports an altitude lag of ~10 s), in
//! plain Rust. `cargo run --release --example where_the_error_comes_from`.

use uav_track_fmu::plant::autopilot::AltitudeHold;
use uav_track_fmu::scenario::{summarize, Scenario};

fn report(label: &str, scenario: &Scenario) {
    let s = summarize(scenario, 170.0).expect("valid scenario");
    let mut told = scenario.clone();
    told.controller.compensation.latency = scenario.link_delay as f64 * scenario.step;
    let c = summarize(&told, 170.0).expect("valid scenario");
    println!(
        "{label:42} max {:6.2} m   rms {:6.2} m   design model {:6.3} m   \
         | latency told: max {:6.2} m   rms {:6.2} m",
        s.max_tracking_error,
        s.rms_tracking_error,
        s.max_model_error,
        c.max_tracking_error,
        c.rms_tracking_error
    );
}

fn main() {
    println!("after two orbits (170-300 s), 5 Hz, wind 3 m/s from the west:");
    for delay in [0, 1, 2, 5, 8, 10] {
        let scenario = Scenario {
            link_delay: delay,
            ..Scenario::paper()
        };
        report(
            &format!("command link latency {:.1} s", delay as f64 * 0.2),
            &scenario,
        );
    }
    for ell in [0.2, 0.4] {
        let mut scenario = Scenario {
            link_delay: 8,
            ..Scenario::paper()
        };
        scenario.controller.gains.ell = ell;
        report(&format!("latency 1.6 s with ell = {ell}"), &scenario);
    }
    let nominal = Scenario::paper().plant.autopilot.altitude;
    for omega in [0.5, 0.2, 0.1, 0.05] {
        let mut scenario = Scenario::paper();
        scenario.plant.autopilot.altitude = AltitudeHold::tuned(15.0, omega, 1.0);
        scenario.plant.autopilot.altitude.max_flight_path_angle = nominal.max_flight_path_angle;
        report(&format!("altitude loop bandwidth {omega} rad/s"), &scenario);
    }
    let mut scenario = Scenario {
        link_delay: 2,
        ..Scenario::paper()
    };
    scenario.plant.autopilot.altitude = AltitudeHold::tuned(15.0, 0.1, 1.0);
    scenario.plant.autopilot.altitude.max_flight_path_angle = nominal.max_flight_path_angle;
    report("latency 0.4 s and altitude loop 0.1 rad/s", &scenario);
}
