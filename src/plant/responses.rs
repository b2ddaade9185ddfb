//! Step and ramp responses of the plant's autopilots, measured one way for the tests and for the
//! docs/plants.md table (`cargo run --release --example autopilot_responses`).
//!
//! Every response starts trimmed at 15 m/s, 100 m, heading north, in calm air, and commands are
//! refreshed every internal step (0.01 s) so that what is measured is the autopilot, not a
//! master's sample-and-hold.

use super::{wrap_angle, Commands, PlantConfig, PlantOutputs, UavPlant};
use std::f64::consts::E;

/// Command refresh period of the measurements, s (the plant's internal step).
pub const REFRESH: f64 = 0.01;
/// Course step, rad (30°: below the general-aviation bank limit, a linear response).
pub const COURSE_STEP: f64 = std::f64::consts::FRAC_PI_6;
/// Course ramp rate ω, rad/s: the paper's orbit, 15 m/s on a 200 m radius.
pub const TURN_RATE: f64 = 0.075;
/// Altitude step, m.
pub const ALTITUDE_STEP: f64 = 20.0;
/// Altitude ramp rate, m/s.
pub const CLIMB_RAMP: f64 = 1.0;
/// Airspeed step, m/s.
pub const AIRSPEED_STEP: f64 = 3.0;

/// What [`measure`] reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Responses {
    /// Time for the course to cover 1 − 1/e of [`COURSE_STEP`], s.
    pub course_step_rise: f64,
    /// Largest course overshoot beyond the step, rad.
    pub course_step_overshoot: f64,
    /// Mean course lag behind a ramp of [`TURN_RATE`] in the steady turn (40–60 s), rad.
    pub course_ramp_lag: f64,
    /// Bank in that steady turn, rad.
    pub turn_bank: f64,
    /// Time until the altitude stays within 10 % of [`ALTITUDE_STEP`], s.
    pub altitude_step_settling: f64,
    /// Largest climb rate during the step, m/s.
    pub altitude_step_max_climb_rate: f64,
    /// Largest altitude overshoot, m.
    pub altitude_step_overshoot: f64,
    /// Mean altitude lag behind a climb ramp of [`CLIMB_RAMP`] (30–40 s), m.
    pub altitude_ramp_lag: f64,
    /// Time for the airspeed to cover 1 − 1/e of [`AIRSPEED_STEP`], s.
    pub airspeed_step_rise: f64,
}

/// Flies `seconds` from the trimmed start with `command(t)` refreshed every [`REFRESH`] s;
/// `record(t, outputs)` after each refresh.
pub fn fly(
    config: &PlantConfig,
    seconds: f64,
    mut command: impl FnMut(f64) -> Commands,
    mut record: impl FnMut(f64, &PlantOutputs),
) {
    let mut plant = UavPlant::new(config).expect("a valid plant configuration");
    for _ in 0..(seconds / REFRESH).round() as usize {
        let c = command(plant.time());
        plant.advance(&c, REFRESH);
        record(plant.time(), &plant.outputs());
    }
}

/// The time at which `samples` (t, y) first covers the fraction `fraction` of a step from `from`
/// to `to` (infinite if never).
pub fn rise_time(samples: &[(f64, f64)], from: f64, to: f64, fraction: f64) -> f64 {
    samples
        .iter()
        .find(|(_, y)| (y - from) / (to - from) >= fraction)
        .map_or(f64::INFINITY, |(t, _)| *t)
}

fn trim() -> Commands {
    Commands {
        airspeed: 15.0,
        course: 0.0,
        altitude: 100.0,
    }
}

/// Measures the responses of the autopilot of `config` (its initial state is replaced by the
/// trimmed start above, its wind by calm air).
pub fn measure(config: &PlantConfig) -> Responses {
    let config = PlantConfig {
        initial: Default::default(),
        steady_wind: Default::default(),
        turbulence: None,
        ..*config
    };
    let rise = 1.0 - 1.0 / E;

    let mut course = Vec::new();
    fly(
        &config,
        40.0,
        |_| Commands {
            course: COURSE_STEP,
            ..trim()
        },
        |t, o| course.push((t, o.course)),
    );
    let course_step_rise = rise_time(&course, 0.0, COURSE_STEP, rise);
    let course_step_overshoot = course
        .iter()
        .map(|(_, c)| c - COURSE_STEP)
        .fold(0.0, f64::max);

    let (mut lag, mut bank, mut n) = (0.0, 0.0, 0usize);
    fly(
        &config,
        60.0,
        |t| Commands {
            course: TURN_RATE * t,
            ..trim()
        },
        |t, o| {
            if t > 40.0 {
                lag += wrap_angle(TURN_RATE * t - o.course);
                bank += o.roll;
                n += 1;
            }
        },
    );
    let course_ramp_lag = lag / n as f64;
    let turn_bank = bank / n as f64;

    let (mut altitude, mut climb) = (Vec::new(), 0.0f64);
    fly(
        &config,
        60.0,
        |_| Commands {
            altitude: 100.0 + ALTITUDE_STEP,
            ..trim()
        },
        |t, o| {
            altitude.push((t, o.altitude));
            climb = climb.max(-o.velocity.z);
        },
    );
    let target = 100.0 + ALTITUDE_STEP;
    let altitude_step_settling = altitude
        .iter()
        .filter(|(_, h)| (h - target).abs() > 0.1 * ALTITUDE_STEP)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max);
    let altitude_step_overshoot = altitude.iter().map(|(_, h)| h - target).fold(0.0, f64::max);

    let (mut lag, mut n) = (0.0, 0usize);
    fly(
        &config,
        40.0,
        |t| Commands {
            altitude: 100.0 + CLIMB_RAMP * t,
            ..trim()
        },
        |t, o| {
            if t > 30.0 {
                lag += 100.0 + CLIMB_RAMP * t - o.altitude;
                n += 1;
            }
        },
    );
    let altitude_ramp_lag = lag / n as f64;

    let mut airspeed = Vec::new();
    fly(
        &config,
        20.0,
        |_| Commands {
            airspeed: 15.0 + AIRSPEED_STEP,
            ..trim()
        },
        |t, o| airspeed.push((t, o.airspeed)),
    );
    let airspeed_step_rise = rise_time(&airspeed, 15.0, 15.0 + AIRSPEED_STEP, rise);

    Responses {
        course_step_rise,
        course_step_overshoot,
        course_ramp_lag,
        turn_bank,
        altitude_step_settling,
        altitude_step_max_climb_rate: climb,
        altitude_step_overshoot,
        altitude_ramp_lag,
        airspeed_step_rise,
    }
}
