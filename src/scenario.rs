//! The paper's closed loop (Section III) flown in plain Rust, exchanging values the way a
//! Gauss–Seidel co-simulation master does at a fixed communication step. Used by tests and
//! benchmarks to measure the law with the plant without any FMI in between; the Python tests fly
//! the same loop through the packaged FMUs.

use nalgebra::Vector3;

use crate::control::{ControllerConfig, Measurement, TrackingController};
use crate::plant::{Commands, PlantConfig, UavPlant};

/// One scenario: both configurations, the communication step and the duration.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub plant: PlantConfig,
    pub controller: ControllerConfig,
    /// Communication step, s (the paper: 0.2).
    pub step: f64,
    /// Flight time, s.
    pub duration: f64,
    /// Extra latency of the command link, in communication steps (0: commands reach the plant
    /// in the step they are computed, as in a Gauss–Seidel master).
    pub link_delay: usize,
}

impl Scenario {
    /// The paper's scenario: wind 3 m/s from the west, 5 Hz link, 300 s.
    pub fn paper() -> Self {
        Scenario {
            plant: PlantConfig {
                steady_wind: Vector3::new(0.0, 3.0, 0.0),
                ..PlantConfig::default()
            },
            controller: ControllerConfig::default(),
            step: 0.2,
            duration: 300.0,
            link_delay: 0,
        }
    }
}

/// One communication point of a flight.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub time: f64,
    pub position: Vector3<f64>,
    pub reference: Vector3<f64>,
    pub model_position: Vector3<f64>,
    pub commands: Commands,
    pub airspeed: f64,
    pub course: f64,
    pub saturated: bool,
    /// (T_V, T_χ, T_h) the controller leads its commands with (told or estimated), s.
    pub time_constants: Vector3<f64>,
}

impl Sample {
    /// ‖η − η_d‖, m.
    pub fn tracking_error(&self) -> f64 {
        (self.position - self.reference).norm()
    }
    /// ‖η̂ − η_d‖, m.
    pub fn model_error(&self) -> f64 {
        (self.model_position - self.reference).norm()
    }
    /// ‖η − η̂‖, m.
    pub fn observer_error(&self) -> f64 {
        (self.position - self.model_position).norm()
    }
}

/// Flies `scenario`, calling `record` at every communication point (t = 0 included).
pub fn fly(scenario: &Scenario, mut record: impl FnMut(&Sample)) -> Result<(), String> {
    let mut plant = UavPlant::new(&scenario.plant)?;
    let mut controller = TrackingController::new(&scenario.controller)?;
    let steps = (scenario.duration / scenario.step).round() as usize;
    let mut commands = plant.hold_commands();
    let mut in_flight = std::collections::VecDeque::from(vec![commands; scenario.link_delay]);
    for k in 0..=steps {
        let t = k as f64 * scenario.step;
        let o = plant.outputs();
        let measured = Measurement {
            position: o.position,
            velocity: o.velocity,
            wind: o.wind_estimate,
        };
        if k == 0 {
            controller.start(t, &measured);
        }
        let c = controller.outputs(&measured);
        record(&Sample {
            time: t,
            position: o.position,
            reference: c.reference,
            model_position: c.model_position,
            commands,
            airspeed: o.airspeed,
            course: o.course,
            saturated: c.saturated,
            time_constants: c.time_constants,
        });
        if k == steps {
            break;
        }
        // Gauss–Seidel: the controller steps first on the measurement at t, the plant then flies
        // the commands the controller holds at t + h.
        controller.advance(t, scenario.step, &measured);
        let c = controller.outputs(&measured);
        in_flight.push_back(Commands {
            airspeed: c.command_airspeed,
            course: c.command_course,
            altitude: c.command_altitude,
        });
        commands = in_flight
            .pop_front()
            .expect("one command is always in flight");
        plant.advance(&commands, scenario.step);
    }
    Ok(())
}

/// The figures the paper reports, over `[from, end]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Summary {
    pub max_tracking_error: f64,
    pub rms_tracking_error: f64,
    pub max_model_error: f64,
    pub max_observer_error: f64,
    /// First time after which ‖η − η_d‖ stays within 10 m, s (NaN if never).
    pub time_within_10m: f64,
    /// Time with an envelope limit of the design model active, s.
    pub saturation_time: f64,
    pub min_airspeed_command: f64,
    pub max_airspeed_command: f64,
}

/// Flies `scenario` and summarises it from `from` seconds on.
pub fn summarize(scenario: &Scenario, from: f64) -> Result<Summary, String> {
    let mut s = Summary {
        min_airspeed_command: f64::INFINITY,
        max_airspeed_command: f64::NEG_INFINITY,
        time_within_10m: f64::NAN,
        ..Summary::default()
    };
    let (mut sum_sq, mut n) = (0.0, 0usize);
    let mut last_outside = f64::NAN;
    let mut within = false;
    fly(scenario, |x| {
        let e = x.tracking_error();
        within = e <= 10.0;
        if !within {
            last_outside = x.time;
        }
        if x.saturated {
            s.saturation_time += scenario.step;
        }
        s.min_airspeed_command = s.min_airspeed_command.min(x.commands.airspeed);
        s.max_airspeed_command = s.max_airspeed_command.max(x.commands.airspeed);
        if x.time >= from {
            s.max_tracking_error = s.max_tracking_error.max(e);
            s.max_model_error = s.max_model_error.max(x.model_error());
            s.max_observer_error = s.max_observer_error.max(x.observer_error());
            sum_sq += e * e;
            n += 1;
        }
    })?;
    s.rms_tracking_error = (sum_sq / n.max(1) as f64).sqrt();
    if within {
        s.time_within_10m = if last_outside.is_nan() {
            0.0
        } else {
            last_outside + scenario.step
        };
    }
    Ok(s)
}

/// One row of the `integration.step` convergence study ([`integration_step_study`]).
#[derive(Debug, Clone, Copy)]
pub struct StepError {
    /// The requested `integration.step`, s.
    pub step: f64,
    /// max ‖η̂_h − η̂_ref‖ over the whole flight (approach included), m.
    pub max_position_error: f64,
    /// max ‖η̂_h − η̂_ref‖ during the approach (t < `trajectory.blendTime`), m.
    pub max_approach_position_error: f64,
    /// max |V̂_a,h − V̂_a,ref| (the airspeed command), m/s.
    pub max_airspeed_error: f64,
    /// max |χ̂_h − χ̂_ref| (the course command, wrapped), rad.
    pub max_course_error: f64,
    /// Time with an envelope limit active in the run at this step, s.
    pub saturation_time: f64,
}

/// Convergence of the design model's RK4 in `integration.step`, with the envelope acting.
///
/// The measurements are recorded once from the closed loop of `scenario` flown with a fine
/// controller step `reference_step`; the controller is then replayed open loop on that same
/// sequence at each of `steps` and at `reference_step`, so the differences come from the
/// integrator alone (in closed loop the plant would feed them back and mix them with the
/// link's sampling). The run includes the approach, where the airspeed floor and the rate
/// governors of the envelope act; a clamp inside an RK4 stage is not smooth, so the error there
/// need not fall as h⁴.
pub fn integration_step_study(
    scenario: &Scenario,
    reference_step: f64,
    steps: &[f64],
) -> Result<Vec<StepError>, String> {
    let fine = Scenario {
        controller: ControllerConfig {
            step: reference_step,
            ..scenario.controller.clone()
        },
        ..scenario.clone()
    };
    let mut measurements = Vec::new();
    {
        let mut plant = UavPlant::new(&fine.plant)?;
        let mut controller = TrackingController::new(&fine.controller)?;
        let n = (fine.duration / fine.step).round() as usize;
        for k in 0..=n {
            let o = plant.outputs();
            let m = Measurement {
                position: o.position,
                velocity: o.velocity,
                wind: o.wind_estimate,
            };
            measurements.push(m);
            if k == n {
                break;
            }
            let t = k as f64 * fine.step;
            if k == 0 {
                controller.start(t, &m);
            }
            controller.advance(t, fine.step, &m);
            let c = controller.outputs(&m);
            plant.advance(
                &Commands {
                    airspeed: c.command_airspeed,
                    course: c.command_course,
                    altitude: c.command_altitude,
                },
                fine.step,
            );
        }
    }
    // (η̂, V̂_a, χ̂, saturated) at every communication point of an open-loop replay.
    type Replayed = Vec<(Vector3<f64>, f64, f64, bool)>;
    let replay = |step: f64| -> Result<Replayed, String> {
        let mut controller = TrackingController::new(&ControllerConfig {
            step,
            ..scenario.controller.clone()
        })?;
        let mut out = Vec::with_capacity(measurements.len());
        for (k, m) in measurements.iter().enumerate() {
            let t = k as f64 * scenario.step;
            if k == 0 {
                controller.start(t, m);
            } else {
                controller.advance(t - scenario.step, scenario.step, &measurements[k - 1]);
            }
            let c = controller.outputs(m);
            out.push((
                c.model_position,
                c.command_airspeed,
                c.command_course,
                c.saturated,
            ));
        }
        Ok(out)
    };
    let reference = replay(reference_step)?;
    let approach_end = scenario.controller.blend_time;
    steps
        .iter()
        .map(|&step| {
            let run = replay(step)?;
            let mut row = StepError {
                step,
                max_position_error: 0.0,
                max_approach_position_error: 0.0,
                max_airspeed_error: 0.0,
                max_course_error: 0.0,
                saturation_time: 0.0,
            };
            for (k, (a, b)) in run.iter().zip(&reference).enumerate() {
                let e = (a.0 - b.0).norm();
                row.max_position_error = row.max_position_error.max(e);
                if (k as f64) * scenario.step < approach_end {
                    row.max_approach_position_error = row.max_approach_position_error.max(e);
                }
                row.max_airspeed_error = row.max_airspeed_error.max((a.1 - b.1).abs());
                row.max_course_error = row
                    .max_course_error
                    .max(crate::plant::wrap_angle(a.2 - b.2).abs());
                if a.3 {
                    row.saturation_time += scenario.step;
                }
            }
            Ok(row)
        })
        .collect()
}
