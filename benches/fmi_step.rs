//! Cost of one `fmi2DoStep` of each FMU at the paper's 0.2 s and at 0.02 s communication steps,
//! through the generic FMI layer (the same code the exported C functions run), inputs set and
//! outputs read as a master does. `cargo bench --bench fmi_step`.

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use uav_track_fmu::fmi2::Kind;
use uav_track_fmu::models::tracking_controller::CtrlVar;
use uav_track_fmu::models::uav_plant::PlantVar;
use uav_track_fmu::models::{TrackingControllerFmu, UavPlantFmu};
use uav_track_fmu::scenario::{summarize, Scenario};

fn controller_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("TrackingController fmi2DoStep");
    for h in [0.2, 0.02] {
        let mut fmu = support::initialized::<TrackingControllerFmu, CtrlVar>(&[
            (CtrlVar::PositionNorth, 1.0),
            (CtrlVar::PositionEast, 190.0),
        ]);
        let inputs: Vec<u32> = (CtrlVar::PositionNorth.vr()..=CtrlVar::WindDown.vr()).collect();
        let commands = [
            CtrlVar::CommandAirspeed.vr(),
            CtrlVar::CommandCourse.vr(),
            CtrlVar::CommandAltitude.vr(),
        ];
        let mut t = 0.0;
        let mut out = [0.0; 3];
        group.bench_function(BenchmarkId::from_parameter(h), |b| {
            b.iter(|| {
                let measured = [1.0 + t, 190.0, -100.0, 15.0, 0.0, 0.0, 0.0, 3.0, 0.0];
                fmu.set(Kind::Real, &inputs, &measured).unwrap();
                fmu.do_step(t, h).unwrap();
                fmu.read(Kind::Real, &commands, |k, v| out[k] = v).unwrap();
                t += h;
                out[0]
            })
        });
    }
    group.finish();
}

fn plant_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("UavPlant fmi2DoStep");
    for h in [0.2, 0.02] {
        let mut fmu =
            support::initialized::<UavPlantFmu, PlantVar>(&[(PlantVar::EnvironmentWindEast, 3.0)]);
        let inputs = [
            PlantVar::CommandAirspeed.vr(),
            PlantVar::CommandCourse.vr(),
            PlantVar::CommandAltitude.vr(),
        ];
        let outputs: Vec<u32> = (PlantVar::PositionNorth.vr()..=PlantVar::WindDown.vr()).collect();
        let mut t = 0.0;
        let mut out = [0.0; 9];
        group.bench_function(BenchmarkId::from_parameter(h), |b| {
            b.iter(|| {
                fmu.set(Kind::Real, &inputs, &[15.0, 0.075 * t, 100.0])
                    .unwrap();
                fmu.do_step(t, h).unwrap();
                fmu.read(Kind::Real, &outputs, |k, v| out[k] = v).unwrap();
                t += h;
                out[0]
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

criterion_group!(benches, controller_step, plant_step, paper_scenario);
criterion_main!(benches);
