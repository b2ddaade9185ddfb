//! Step and ramp responses of UavPlant's two autopilots (`autopilot.kind` 0 and 1), the table in
//! docs/plants.md: `cargo run --release --example autopilot_responses`.
//! The measurements are `uav_track_fmu::plant::responses::measure`, the same the tests assert.

use uav_track_fmu::airframe::GRAVITY;
use uav_track_fmu::plant::autopilot::{AutopilotKind, GeneralAviation};
use uav_track_fmu::plant::responses::{self, measure};
use uav_track_fmu::plant::PlantConfig;

fn main() {
    let mut ga = PlantConfig::default();
    ga.autopilot.kind = AutopilotKind::GeneralAviation;
    let slc = measure(&PlantConfig::default());
    let gen = measure(&ga);
    let k = GeneralAviation::default().course.bank_per_course_error;
    let t = 15.0 / (GRAVITY * k);
    println!(
        "Calm air, 15 m/s, commands refreshed every {} s. General aviation: K = {k:.4}, \
         T = V/(g K) = {t:.2} s, T·ω = {:.2}°.\n",
        responses::REFRESH,
        (t * responses::TURN_RATE).to_degrees()
    );
    println!("| response | autopilot.kind = 0 (default) | autopilot.kind = 1 (general aviation) |");
    println!("|---|---|---|");
    let rows: [(&str, f64, f64, &str); 9] = [
        (
            "course step 30°: time to 63 %",
            slc.course_step_rise,
            gen.course_step_rise,
            "s",
        ),
        (
            "course step 30°: overshoot",
            slc.course_step_overshoot.to_degrees(),
            gen.course_step_overshoot.to_degrees(),
            "°",
        ),
        (
            "steady turn 0.075 rad/s (200 m orbit): course lag",
            slc.course_ramp_lag.to_degrees(),
            gen.course_ramp_lag.to_degrees(),
            "°",
        ),
        (
            "steady turn: bank",
            slc.turn_bank.to_degrees(),
            gen.turn_bank.to_degrees(),
            "°",
        ),
        (
            "altitude step 20 m: settled within 2 m",
            slc.altitude_step_settling,
            gen.altitude_step_settling,
            "s",
        ),
        (
            "altitude step 20 m: largest climb rate",
            slc.altitude_step_max_climb_rate,
            gen.altitude_step_max_climb_rate,
            "m/s",
        ),
        (
            "altitude step 20 m: overshoot",
            slc.altitude_step_overshoot,
            gen.altitude_step_overshoot,
            "m",
        ),
        (
            "climb ramp 1 m/s: altitude lag",
            slc.altitude_ramp_lag,
            gen.altitude_ramp_lag,
            "m",
        ),
        (
            "airspeed step 3 m/s: time to 63 %",
            slc.airspeed_step_rise,
            gen.airspeed_step_rise,
            "s",
        ),
    ];
    for (name, a, b, unit) in rows {
        println!("| {name} | {a:.2} {unit} | {b:.2} {unit} |");
    }
}
