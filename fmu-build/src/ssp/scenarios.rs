//! The project's systems: the paper's closed loop, and the same loop in light turbulence.

use uav_track_fmu::fmu::Model;
use uav_track_fmu::models::{TrackingControllerFmu, UavPlant6DofFmu, UavPlantFmu};

use super::components::{connections_by_name, Component};
use super::ssd::SystemStructure;
use super::ssv::ParameterSet;

/// The controller's parameters in the paper's scenario (Section III-A): gains and the inclined
/// orbit of eq. (16).
pub fn paper_controller_parameters() -> ParameterSet {
    ParameterSet {
        name: "PaperController".into(),
        description: "Gains and inclined orbit of Section III-A".into(),
        values: vec![
            ("k1", 0.2),
            ("k2", 1.0),
            ("k3", 10.0),
            ("ell", 0.1),
            ("trajectory.radius", 200.0),
            ("trajectory.groundSpeed", 15.0),
            ("trajectory.altitude", 100.0),
            ("trajectory.altitudeAmplitude", 5.0),
            ("trajectory.centerNorth", 0.0),
            ("trajectory.centerEast", 0.0),
        ],
    }
}

/// The plant in the paper's scenario: 3 m/s wind from the west, the start near (−60, −40) m.
pub fn paper_plant_parameters() -> ParameterSet {
    ParameterSet {
        name: "PaperPlant".into(),
        description: "Steady 3 m/s wind from the west; start at (-60, -40) m, 100 m, 15 m/s".into(),
        values: vec![
            ("environment.windNorth", 0.0),
            ("environment.windEast", 3.0),
            ("environment.windDown", 0.0),
            ("initial.north", -60.0),
            ("initial.east", -40.0),
            ("initial.altitude", 100.0),
            ("initial.airspeed", 15.0),
            ("initial.heading", 0.0),
        ],
    }
}

/// The paper's plant in light Dryden turbulence (W20 = 15 kt, MIL-F-8785C low altitude),
/// seed 1.
pub fn light_turbulence_plant_parameters() -> ParameterSet {
    let mut set = paper_plant_parameters();
    set.name = "LightTurbulencePlant".into();
    set.description =
        "The paper's wind and start, plus light Dryden turbulence (W20 = 15 kt), seed 1".into();
    set.values.extend([
        ("environment.turbulence", 1.0),
        ("environment.turbulenceSeed", 1.0),
        ("environment.turbulenceW20", 7.716),
    ]);
    set
}

/// The closed loop: plant and controller joined by name (twelve connections), the controller's
/// and the plant's parameter sets bound, 300 s at 0.2 s.
pub fn closed_loop(name: &str, description: &str, plant: ParameterSet) -> SystemStructure {
    closed_loop_of::<UavPlantFmu>(
        name,
        description,
        plant,
        paper_controller_parameters(),
        (0.0, 300.0, 0.2),
    )
}

/// The closed loop of any plant `P` that has the plants' shared interface with
/// TrackingController, joined by name, each bound to its parameter set.
pub fn closed_loop_of<P: Model>(
    name: &str,
    description: &str,
    plant: ParameterSet,
    controller: ParameterSet,
    experiment: (f64, f64, f64),
) -> SystemStructure {
    let p = Component::of::<P>("plant");
    let c = Component::of::<TrackingControllerFmu>("controller");
    let mut connections = connections_by_name(&p, &c);
    connections.extend(connections_by_name(&c, &p));
    SystemStructure {
        name: name.into(),
        description: description.into(),
        components: vec![p, c],
        connections,
        bindings: vec![("plant", vec![plant]), ("controller", vec![controller])],
        experiment,
    }
}

/// `PaperScenario.ssp`: the paper's Section III closed loop.
pub fn paper_scenario() -> SystemStructure {
    closed_loop(
        "PaperScenario",
        "Sun, Beard and Pack, Section III: TrackingController and UavPlant joined by name, \
         3 m/s wind from the west, 5 Hz",
        paper_plant_parameters(),
    )
}

/// `LightTurbulence.ssp`: the same system, the plant bound to the turbulence parameter set.
pub fn light_turbulence_scenario() -> SystemStructure {
    closed_loop(
        "LightTurbulence",
        "The paper's closed loop in light Dryden turbulence: the same FMUs and connections, \
         another plant parameter set",
        light_turbulence_plant_parameters(),
    )
}

/// Duration of the 6-DOF scenario, s: the main job's `--plant 6dof --duration 400` (two orbits
/// of R = 400 m at 25 m/s take 201 s; the figures are taken after them).
pub const AEROSONDE_6DOF_DURATION: f64 = 400.0;

/// `Aerosonde6Dof.ssp`: TrackingController configured for the Aerosonde flying UavPlant6Dof on
/// its R = 400 m orbit, the main job's `--plant 6dof`: `controller` and `plant` are the two
/// sections of `examples/aerosonde_6dof.json` (read by fmu-build), and the plant gets the main
/// job's wind, 3 m/s from the west, unless its section sets one. 400 s at 0.2 s.
pub fn aerosonde_6dof_scenario(
    controller: Vec<(String, f64)>,
    plant: Vec<(String, f64)>,
) -> Result<SystemStructure, String> {
    let mut plant = plant;
    if !plant.iter().any(|(n, _)| n.starts_with("environment.wind")) {
        plant.extend([
            ("environment.windNorth".to_string(), 0.0),
            ("environment.windEast".to_string(), 3.0),
        ]);
    }
    let p = Component::of::<UavPlant6DofFmu>("plant");
    let c = Component::of::<TrackingControllerFmu>("controller");
    let plant = ParameterSet::declared_by(
        "AerosondePlant",
        "examples/aerosonde_6dof.json, plant: the far start (-600, -400) m trimmed at 25 m/s, \
         3 m/s wind from the west",
        &p,
        plant,
    )?;
    let controller = ParameterSet::declared_by(
        "AerosondeController",
        "examples/aerosonde_6dof.json, controller: the Aerosonde's airframe and envelope, the \
         R = 400 m orbit at 25 m/s",
        &c,
        controller,
    )?;
    Ok(closed_loop_of::<UavPlant6DofFmu>(
        "Aerosonde6Dof",
        "TrackingController configured for the Aerosonde and UavPlant6Dof joined by name, \
         3 m/s wind from the west, 5 Hz (fly_paper_scenario.py --plant 6dof)",
        plant,
        controller,
        (0.0, AEROSONDE_6DOF_DURATION, 0.2),
    ))
}
