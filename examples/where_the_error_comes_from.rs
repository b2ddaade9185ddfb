//! Where the paper's ~15 m (and our ~1 m) come from: the paper's scenario at 5 Hz with a slower
//! command link and a lagging altitude loop (the paper reports an altitude lag of ~10 s), in
//! plain Rust, each beside the controller told the latency (docs/autopilot-compensation.md);
//! then the general-aviation autopilot, told, estimated online and with a latency, and light
//! turbulence at 1.6 s of latency. `cargo run --release --example where_the_error_comes_from`.

use uav_track_fmu::control::Compensation;
use uav_track_fmu::plant::autopilot::{AltitudeHold, AutopilotKind};
use uav_track_fmu::plant::turbulence::TurbulenceConfig;
use uav_track_fmu::scenario::{summarize, Scenario};

/// UavPlant's general-aviation autopilot (`autopilot.kind = 1`): T_V = 2 s, T_χ = 5 s at
/// 15 m/s (bank ∝ course error), T_h = 5 s.
fn general_aviation(link_delay: usize, told: Compensation) -> Scenario {
    let mut s = Scenario {
        link_delay,
        ..Scenario::paper()
    };
    s.plant.autopilot.kind = AutopilotKind::GeneralAviation;
    s.controller.compensation = told;
    s
}

fn told_lags(latency: f64, heading_rate_form: bool) -> Compensation {
    Compensation {
        latency,
        airspeed_time_constant: 2.0,
        course_time_constant: 5.0,
        altitude_time_constant: 5.0,
        heading_rate_form,
        ..Compensation::default()
    }
}

fn report_from(label: &str, scenario: &Scenario, from: f64) {
    let s = summarize(scenario, from).expect("valid scenario");
    println!(
        "{label:58} max {:6.2} m   rms {:6.2} m   (from {from} s)",
        s.max_tracking_error, s.rms_tracking_error
    );
}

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

    println!(
        "\ngeneral-aviation autopilot (T_V 2 s, T_chi 5 s at 15 m/s, T_h 5 s), 5 Hz, 3 m/s wind:"
    );
    let none = Compensation::default();
    report_from("nothing told", &general_aviation(0, none), 170.0);
    let told = told_lags(0.0, true);
    report_from(
        "all three told, heading-rate form (C6)",
        &general_aviation(0, told),
        170.0,
    );
    let course_only = Compensation {
        airspeed_time_constant: 0.0,
        altitude_time_constant: 0.0,
        ..told
    };
    report_from(
        "course told only, heading-rate form",
        &general_aviation(0, course_only),
        170.0,
    );
    let course = told_lags(0.0, false);
    report_from(
        "all three told, course form",
        &general_aviation(0, course),
        170.0,
    );
    let estimating = Compensation {
        heading_rate_form: true,
        estimate_lag: true,
        ..Compensation::default()
    };
    let mut s = general_aviation(0, estimating);
    s.duration = 420.0;
    report_from("nothing told, estimated online", &s, 300.0);
    report_from(
        "latency 1.0 s, nothing told",
        &general_aviation(5, none),
        170.0,
    );
    let both = told_lags(1.0, true);
    report_from(
        "latency 1.0 s and the lags, all told",
        &general_aviation(5, both),
        170.0,
    );

    println!("\ngeneral-aviation autopilot in light Dryden turbulence, 300-420 s:");
    for seed in 1..=3 {
        let mut row = format!("seed {seed:2}:");
        for (label, c) in [("told", told), ("estimated online", estimating)] {
            let mut s = general_aviation(0, c);
            s.duration = 420.0;
            s.plant.turbulence = Some(TurbulenceConfig {
                seed,
                ..TurbulenceConfig::default()
            });
            let r = summarize(&s, 300.0).expect("valid scenario");
            row += &format!(
                "   {label} max {:6.2} m rms {:5.2} m",
                r.max_tracking_error, r.rms_tracking_error
            );
        }
        println!("{row}");
    }

    println!("\nlight Dryden turbulence, latency 1.6 s (seeds 1-10):");
    for seed in 1..=10 {
        let mut s = Scenario {
            link_delay: 8,
            ..Scenario::paper()
        };
        s.plant.turbulence = Some(TurbulenceConfig {
            seed,
            ..TurbulenceConfig::default()
        });
        let plain = summarize(&s, 170.0).expect("valid scenario");
        s.controller.compensation.latency = 1.6;
        let told = summarize(&s, 170.0).expect("valid scenario");
        println!(
            "seed {seed:2}: not told max {:6.2} m rms {:5.2} m   told max {:6.2} m rms {:5.2} m",
            plain.max_tracking_error,
            plain.rms_tracking_error,
            told.max_tracking_error,
            told.rms_tracking_error
        );
    }
}
