//! Tracking figures of the paper's scenario over a sweep of steady winds, in plain Rust:
//! `cargo run --release --example wind_sweep [-- step]`.

use nalgebra::Vector3;
use uav_track_fmu::plant::turbulence::TurbulenceConfig;
use uav_track_fmu::scenario::{summarize, Scenario};

fn main() {
    let step = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.2);
    println!(
        "speed  from   max|eta-eta_d|  rms     within10m  max|eta_hat-eta_d|  sat(s)  Va range"
    );
    for speed in [0.0, 3.0, 6.0] {
        for from in [0.0f64, 90.0, 180.0, 270.0] {
            let to = from.to_radians() + std::f64::consts::PI;
            let mut s = Scenario {
                step,
                ..Scenario::paper()
            };
            s.plant.steady_wind = Vector3::new(speed * to.cos(), speed * to.sin(), 0.0);
            let r = summarize(&s, 170.0).unwrap();
            println!(
                "{speed:5.1} {from:5.0}   {:8.3}        {:6.3}  {:8.1}   {:10.4}          {:5.1}   {:.1}..{:.1}",
                r.max_tracking_error, r.rms_tracking_error, r.time_within_10m, r.max_model_error,
                r.saturation_time, r.min_airspeed_command, r.max_airspeed_command
            );
        }
    }
    for seed in 1..=10 {
        let mut s = Scenario {
            step,
            ..Scenario::paper()
        };
        s.plant.turbulence = Some(TurbulenceConfig {
            seed,
            ..TurbulenceConfig::default()
        });
        let r = summarize(&s, 170.0).unwrap();
        println!(
            "dryden seed {seed}: max {:.3} m rms {:.3} m, model {:.4} m, within 10 m from {:.1} s",
            r.max_tracking_error, r.rms_tracking_error, r.max_model_error, r.time_within_10m
        );
    }
}
