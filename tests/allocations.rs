//! A communication step allocates nothing: `fmi2SetReal` of the inputs, `fmi2DoStep` and
//! `fmi2GetReal` of the outputs, counted by a global allocator around a closed-loop exchange.

mod support;

use support::allocations;

use uav_track_fmu::fmu::{Instance, Kind, Model, VariableId};
use uav_track_fmu::models::tracking_controller::CtrlVar;
use uav_track_fmu::models::uav_plant::PlantVar;
use uav_track_fmu::models::uav_plant_6dof::Plant6DofVar;
use uav_track_fmu::models::{TrackingControllerFmu, UavPlant6DofFmu, UavPlantFmu};

/// What a plant enum `$P` exchanges with the controller: its 9 outputs (position, velocity,
/// wind) and its 3 command inputs.
macro_rules! exchanged {
    ($P:ident) => {
        (
            [
                $P::PositionNorth,
                $P::PositionEast,
                $P::PositionDown,
                $P::VelocityNorth,
                $P::VelocityEast,
                $P::VelocityDown,
                $P::WindNorth,
                $P::WindEast,
                $P::WindDown,
            ],
            [$P::CommandAirspeed, $P::CommandCourse, $P::CommandAltitude],
        )
    };
}

#[global_allocator]
static GLOBAL: support::Counting = support::Counting;

#[test]
fn closed_loop_steps_allocate_nothing() {
    closed_loop_allocates_nothing(
        &[(PlantVar::EnvironmentWindEast, 3.0)],
        support::initialized::<TrackingControllerFmu, CtrlVar>(&[]),
    );
}

#[test]
fn closed_loop_steps_through_a_full_command_link_allocate_nothing() {
    // 1.6 s = 160 samples in the plant's link ring, copied with the model on every step.
    closed_loop_allocates_nothing(
        &[
            (PlantVar::EnvironmentWindEast, 3.0),
            (PlantVar::LinkLatency, 1.6),
        ],
        support::initialized::<TrackingControllerFmu, CtrlVar>(&[]),
    );
}

#[test]
fn compensated_closed_loop_steps_allocate_nothing() {
    // The controller's latency history, course lead and online estimator all at work.
    let controller = support::initialized_with::<TrackingControllerFmu, CtrlVar>(
        &[
            (CtrlVar::LinkLatency, 1.6),
            (CtrlVar::AutopilotCourseTimeConstant, 5.0),
        ],
        &[
            CtrlVar::AutopilotHeadingRateForm,
            CtrlVar::AutopilotEstimateLag,
        ],
    );
    closed_loop_allocates_nothing(
        &[
            (PlantVar::EnvironmentWindEast, 3.0),
            (PlantVar::LinkLatency, 1.6),
        ],
        controller,
    );
}

#[test]
fn closed_loop_steps_with_the_6dof_plant_allocate_nothing() {
    use Plant6DofVar as P;
    closed_loop_with::<UavPlant6DofFmu, P>(
        &[(P::EnvironmentWindEast, 3.0), (P::LinkLatency, 0.4)],
        exchanged!(P),
        support::initialized::<TrackingControllerFmu, CtrlVar>(&[]),
    );
}

fn closed_loop_allocates_nothing(
    plant_start: &[(PlantVar, f64)],
    controller: Instance<TrackingControllerFmu>,
) {
    use PlantVar as P;
    closed_loop_with::<UavPlantFmu, P>(plant_start, exchanged!(P), controller);
}

/// `M`'s plant (outputs `from_plant`, inputs `plant_inputs`) in the closed loop with
/// `controller`: no allocation in 500 communication steps at each step size.
fn closed_loop_with<M: Model, V: VariableId>(
    plant_start: &[(V, f64)],
    (from_plant, plant_inputs): ([V; 9], [V; 3]),
    mut controller: Instance<TrackingControllerFmu>,
) {
    let mut plant = support::initialized::<M, V>(plant_start);
    let from_plant: Vec<u32> = from_plant.iter().map(|v| v.vr()).collect();
    let to_controller: Vec<u32> = (CtrlVar::PositionNorth.vr()..=CtrlVar::WindDown.vr()).collect();
    let commands: Vec<u32> = [
        CtrlVar::CommandAirspeed,
        CtrlVar::CommandCourse,
        CtrlVar::CommandAltitude,
    ]
    .iter()
    .map(|v| v.vr())
    .collect();
    let plant_inputs: Vec<u32> = plant_inputs.iter().map(|v| v.vr()).collect();
    let mut measured = [0.0; 9];
    let mut command = [0.0; 3];
    let mut exchange = |t: f64, h: f64| {
        plant
            .read(Kind::Float64, &from_plant, |k, v| measured[k] = v)
            .unwrap();
        controller
            .set(Kind::Float64, &to_controller, &measured)
            .unwrap();
        controller.do_step(t, h).unwrap();
        controller
            .read(Kind::Float64, &commands, |k, v| command[k] = v)
            .unwrap();
        plant.set(Kind::Float64, &plant_inputs, &command).unwrap();
        plant.do_step(t, h).unwrap();
    };
    // The counter sees this thread's allocations.
    let before = allocations();
    let probe = std::hint::black_box(vec![0u8; 16]);
    assert!(allocations() > before && probe.len() == 16);
    let mut t = 0.0;
    for h in [0.2, 0.02] {
        // Warm up, then count over many steps (the first steps start the design model).
        for _ in 0..10 {
            exchange(t, h);
            t += h;
        }
        let before = allocations();
        for _ in 0..500 {
            exchange(t, h);
            t += h;
        }
        let allocated = allocations() - before;
        assert_eq!(
            allocated, 0,
            "{allocated} allocations in 500 steps of {h} s"
        );
    }
}

#[test]
fn an_instance_is_small_and_its_serialized_state_too() {
    // The models hold no heap data (nalgebra fixed-size types), which is what lets a failed
    // step be rolled back by a stack copy; both fit in a kilobyte, besides the plant's command
    // link (a fixed ring of 512 commands, 12 KiB, that `link.latency` fills) and the
    // controller's 16-sample history of the latency compensation and its trajectory (at most
    // the racetrack's laid-out lap, ~0.4 KiB; a waypoint spline is shared, not held).
    let link = std::mem::size_of::<uav_track_fmu::plant::CommandLink>();
    let history = std::mem::size_of::<uav_track_fmu::control::compensation::History>();
    let trajectory = std::mem::size_of::<uav_track_fmu::control::Trajectory>();
    assert!(trajectory <= 512, "{trajectory}");
    assert!(std::mem::size_of::<UavPlantFmu>() <= 1024 + link);
    // The sums of the online coupling estimate (docs (C14)) come on top, 64 bytes.
    let coupling = std::mem::size_of::<uav_track_fmu::control::compensation::CrossEstimator>();
    let controller = std::mem::size_of::<TrackingControllerFmu>();
    assert!(
        controller <= 1024 + history + trajectory + coupling,
        "{controller} B: {history} B of history, {trajectory} B of trajectory, {coupling} B of coupling estimate"
    );
    // The 6-DOF plant: two kilobytes besides the same link (it keeps its trim and transfer
    // functions for its outputs).
    assert!(std::mem::size_of::<UavPlant6DofFmu>() <= 2048 + link);
    let plant = support::initialized::<UavPlantFmu, PlantVar>(&[]);
    let controller = support::initialized::<TrackingControllerFmu, CtrlVar>(&[]);
    let plant_6dof = support::initialized::<UavPlant6DofFmu, Plant6DofVar>(&[]);
    let sizes = [
        plant.serialize_state().unwrap().len(),
        controller.serialize_state().unwrap().len(),
        plant_6dof.serialize_state().unwrap().len(),
    ];
    println!(
        "serialized FMU state: UavPlant {} bytes, TrackingController {} bytes, UavPlant6Dof {} \
         bytes",
        sizes[0], sizes[1], sizes[2]
    );
    assert!(sizes.iter().all(|&n| n < 2048), "{sizes:?}");
}
