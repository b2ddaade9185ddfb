//! The `integration.step` convergence study (docs/integration-step.md):
//! `cargo run --release --example integration_step`.
//!
//! Part 1: the design model replayed open loop on the measurements of one closed-loop flight,
//! at each step, against a fine reference step (0.5 ms): the error the integrator alone makes,
//! the approach (envelope active) included. Part 2: the closed-loop figures of the paper's
//! scenario at each step, at 5 Hz and 50 Hz.

use uav_track_fmu::plant::turbulence::TurbulenceConfig;
use uav_track_fmu::scenario::{integration_step_study, summarize, Scenario};

const REFERENCE_STEP: f64 = 0.0005;
const STEPS: [f64; 7] = [0.2, 0.1, 0.05, 0.04, 0.02, 0.01, 0.005];

fn main() -> Result<(), String> {
    for link in [0.2, 0.02] {
        let scenario = Scenario {
            step: link,
            ..Scenario::paper()
        };
        println!(
            "link step {link} s: design model vs a {} ms reference step, whole flight (approach)",
            REFERENCE_STEP * 1e3
        );
        println!(
            "| integration.step (s) | RK4 steps per link step | max ‖η̂ − η̂_ref‖ (m) | during the approach (m) | max ΔV̂_a, abs (m/s) | max Δχ̂, abs (rad) | saturated (s) |"
        );
        println!("|---|---|---|---|---|---|---|");
        for r in integration_step_study(&scenario, REFERENCE_STEP, &STEPS)? {
            println!(
                "| {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.1} |",
                r.step,
                (link / r.step - 1e-9).ceil().max(1.0),
                r.max_position_error,
                r.max_approach_position_error,
                r.max_airspeed_error,
                r.max_course_error,
                r.saturation_time
            );
        }
        println!();
        println!("closed loop, after two orbits (170–300 s):");
        println!("| integration.step (s) | max ‖η − η_d‖ (m) | RMS (m) | max ‖η̂ − η_d‖ (m) |");
        println!("|---|---|---|---|");
        for step in STEPS {
            let mut s = scenario.clone();
            s.controller.step = step;
            let r = summarize(&s, 170.0)?;
            println!(
                "| {step} | {:.3} | {:.3} | {:.4} |",
                r.max_tracking_error, r.rms_tracking_error, r.max_model_error
            );
        }
        println!();
    }
    // Harder cases at 5 Hz: the envelope saturating for a minute (6 m/s wind), and gusts.
    let mut windy = Scenario::paper();
    windy.plant.steady_wind.y = 6.0;
    let mut gusty = Scenario::paper();
    gusty.plant.turbulence = Some(TurbulenceConfig {
        seed: 2,
        ..TurbulenceConfig::default()
    });
    for (name, scenario) in [("6 m/s wind", windy), ("light turbulence, seed 2", gusty)] {
        println!("{name}, link step 0.2 s:");
        println!("| integration.step (s) | max ‖η̂ − η̂_ref‖ (m) | during the approach (m) | saturated (s) |");
        println!("|---|---|---|---|");
        for r in integration_step_study(&scenario, REFERENCE_STEP, &STEPS)? {
            println!(
                "| {} | {:.2e} | {:.2e} | {:.1} |",
                r.step, r.max_position_error, r.max_approach_position_error, r.saturation_time
            );
        }
        println!();
    }
    Ok(())
}
