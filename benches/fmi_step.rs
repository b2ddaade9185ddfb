//! Cost of one `fmi2DoStep` of each FMU (the 6-DOF plant on an orbit of its own) at the paper's 0.2 s and at 0.02 s communication steps,
//! through the generic FMI layer (the same code the exported C functions run), timed along the
//! paper's closed loop after a 100 s transient — also with a 1.6 s command link (UavPlant
//! `link.latency`) compensated by the controller (its `link.latency`); and the whole 300 s
//! scenario in plain Rust.
//! `cargo bench --bench fmi_step`.

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::{Duration, Instant};

use uav_track_fmu::fmu::{Instance, Kind, Model};
use uav_track_fmu::models::tracking_controller::CtrlVar;
use uav_track_fmu::models::uav_plant::PlantVar;
use uav_track_fmu::models::{TrackingControllerFmu, UavPlant6DofFmu, UavPlantFmu};
use uav_track_fmu::scenario::{summarize, Scenario};

/// The two FMUs exchanging values along the paper's scenario, as a master drives them; the
/// benchmark times only the `fmi2DoStep` of one of them, so its inputs are realistic.
struct ClosedLoop {
    plant: Instance<UavPlantFmu>,
    controller: Instance<TrackingControllerFmu>,
    t: f64,
    h: f64,
}

impl ClosedLoop {
    fn new(h: f64, latency: f64) -> Self {
        ClosedLoop {
            plant: support::initialized::<UavPlantFmu, PlantVar>(&[
                (PlantVar::EnvironmentWindEast, 3.0),
                (PlantVar::LinkLatency, latency),
            ]),
            controller: support::initialized::<TrackingControllerFmu, CtrlVar>(&[(
                CtrlVar::LinkLatency,
                latency,
            )]),
            t: 0.0,
            h,
        }
    }

    /// [`Self::new`] with the controller's online lag estimator at work as well
    /// (`autopilot.estimateLag`, heading-rate form, docs (C7)).
    fn estimating(h: f64, latency: f64) -> Self {
        let mut run = Self::new(h, latency);
        run.controller = support::initialized_with::<TrackingControllerFmu, CtrlVar>(
            &[(CtrlVar::LinkLatency, latency)],
            &[
                CtrlVar::AutopilotHeadingRateForm,
                CtrlVar::AutopilotEstimateLag,
            ],
        );
        run
    }

    /// One communication step; returns the time spent in the selected FMU's `fmi2DoStep`.
    fn step(&mut self, time_controller: bool) -> Duration {
        let from_plant: [u32; 9] = std::array::from_fn(|k| PlantVar::PositionNorth.vr() + k as u32);
        let to_controller: [u32; 9] =
            std::array::from_fn(|k| CtrlVar::PositionNorth.vr() + k as u32);
        let commands: [u32; 3] = std::array::from_fn(|k| CtrlVar::CommandAirspeed.vr() + k as u32);
        let plant_inputs: [u32; 3] =
            std::array::from_fn(|k| PlantVar::CommandAirspeed.vr() + k as u32);
        let (mut measured, mut command) = ([0.0; 9], [0.0; 3]);
        let (plant, controller) = (&mut self.plant, &mut self.controller);
        pass(
            plant,
            &from_plant,
            controller,
            &to_controller,
            &mut measured,
        );
        let controller_time = timed(|| controller.do_step(self.t, self.h).unwrap());
        pass(controller, &commands, plant, &plant_inputs, &mut command);
        let plant_time = timed(|| plant.do_step(self.t, self.h).unwrap());
        self.t += self.h;
        if time_controller {
            controller_time
        } else {
            plant_time
        }
    }
}

fn fmu_steps(c: &mut Criterion) {
    for (name, time_controller) in [
        ("TrackingController fmi2DoStep", true),
        ("UavPlant fmi2DoStep", false),
    ] {
        let mut group = c.benchmark_group(name);
        for (h, latency) in [(0.2, 0.0), (0.02, 0.0), (0.2, 1.6)] {
            let id = if latency == 0.0 {
                BenchmarkId::from_parameter(h.to_string())
            } else {
                BenchmarkId::from_parameter(format!("{h} latency {latency} s"))
            };
            group.bench_function(id, |b| {
                b.iter_custom(|iters| {
                    // A fresh flight per batch, so the benchmark flies the paper's orbit and
                    // never runs past the plant's declared input ranges.
                    let mut run = ClosedLoop::new(h, latency);
                    let mut total = Duration::ZERO;
                    for k in 0..iters {
                        if run.t > 600.0 || k == 0 {
                            run = ClosedLoop::new(h, latency);
                            for _ in 0..(100.0 / h) as usize {
                                run.step(time_controller);
                            }
                        }
                        total += run.step(time_controller);
                    }
                    total
                })
            });
        }
        if time_controller {
            // The online lag estimator on top of the 1.6 s link.
            group.bench_function(
                BenchmarkId::from_parameter("0.2 latency 1.6 s estimateLag"),
                |b| {
                    b.iter_custom(|iters| {
                        let mut run = ClosedLoop::estimating(0.2, 1.6);
                        let mut total = Duration::ZERO;
                        for k in 0..iters {
                            if run.t > 600.0 || k == 0 {
                                run = ClosedLoop::estimating(0.2, 1.6);
                                for _ in 0..500 {
                                    run.step(true);
                                }
                            }
                            total += run.step(true);
                        }
                        total
                    })
                },
            );
        }
        group.finish();
    }
}

/// `UavPlant6Dof`'s `fmi2DoStep` flying the orbit of the Aerosonde parameter set (R = 400 m at
/// 25 m/s: a course ramp of 1/16 rad/s) in 3 m/s of wind, after a 20 s transient.
fn plant_6dof_steps(c: &mut Criterion) {
    use uav_track_fmu::models::uav_plant_6dof::Plant6DofVar as P;
    let mut group = c.benchmark_group("UavPlant6Dof fmi2DoStep");
    for h in [0.2, 0.02] {
        group.bench_function(BenchmarkId::from_parameter(h), |b| {
            b.iter_custom(|iters| {
                let fresh =
                    || support::initialized::<UavPlant6DofFmu, P>(&[(P::EnvironmentWindEast, 3.0)]);
                let mut plant = fresh();
                let mut t = 0.0;
                let mut total = Duration::ZERO;
                for k in 0..iters {
                    if k == 0 || t > 600.0 {
                        plant = fresh();
                        t = 0.0;
                    }
                    let course = t / 16.0;
                    plant
                        .set(Kind::Float64, &[P::CommandCourse.vr()], &[course])
                        .unwrap();
                    let started = Instant::now();
                    plant.do_step(t, h).unwrap();
                    total += started.elapsed();
                    t += h;
                }
                total
            })
        });
    }
    group.finish();
}

fn paper_scenario(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper scenario, 300 s, plain Rust loop");
    group.sample_size(10);
    for h in [0.2, 0.02] {
        let scenario = Scenario {
            step: h,
            ..Scenario::paper()
        };
        group.bench_function(BenchmarkId::from_parameter(h), |b| {
            b.iter(|| summarize(&scenario, 170.0).unwrap().max_tracking_error)
        });
    }
    group.finish();
}

/// How long `f` takes.
fn timed<T>(f: impl FnOnce() -> T) -> Duration {
    let started = Instant::now();
    let _ = f();
    started.elapsed()
}

/// The Float64 values `from_vrs` of `from` set as `to_vrs` of `to`, through `buffer`.
fn pass<A: Model, B: Model>(
    from: &mut Instance<A>,
    from_vrs: &[u32],
    to: &mut Instance<B>,
    to_vrs: &[u32],
    buffer: &mut [f64],
) {
    from.read(Kind::Float64, from_vrs, |k, v| buffer[k] = v)
        .unwrap();
    to.set(Kind::Float64, to_vrs, buffer).unwrap();
}

criterion_group!(benches, fmu_steps, plant_6dof_steps, paper_scenario);
criterion_main!(benches);
