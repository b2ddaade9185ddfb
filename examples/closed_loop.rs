//! Flies the paper's scenario in plain Rust (no FMI) and prints the summary:
//! `cargo run --release --example closed_loop -- [step] [wind_east] [ell]`.

use uav_track_fmu::scenario::{summarize, Scenario};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let mut scenario = Scenario::paper();
    if let Some(&h) = args.first() {
        scenario.step = h;
    }
    if let Some(&w) = args.get(1) {
        scenario.plant.steady_wind.y = w;
    }
    if let Some(&ell) = args.get(2) {
        scenario.controller.gains.ell = ell;
    }
    match summarize(&scenario, 170.0) {
        Ok(s) => println!("{s:#?}"),
        Err(e) => eprintln!("{e}"),
    }
}
