//! The project's systems: the paper's closed loop, the same loop in light turbulence, and the
//! Aerosonde's 6-DOF loop. Their parameter values come from the scenario files
//! (`scenarios/*.json`, read by [`crate::parameter_set`]); here they are bound to the
//! components, each name resolved against the FMU's declaration and each value checked.

use uav_track_fmu::fmu::Model;
use uav_track_fmu::models::{TrackingControllerFmu, UavPlant6DofFmu, UavPlantFmu};

use super::components::{connections_by_name, Component};
use super::ssd::SystemStructure;
use super::ssv::ParameterSet;
use crate::parameter_set::Section;

/// The paper's experiment: 300 s at the 0.2 s link (Section III-A).
const PAPER_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

/// The closed loop of `P` and TrackingController: the two sections of a scenario file bound as
/// the parameter sets named `controller.0` and `plant.0` (name, description).
fn configured<P: Model>(
    (name, description): (&str, &str),
    controller: (&str, &str, Section),
    plant: (&str, &str, Section),
    experiment: (f64, f64, f64),
) -> Result<SystemStructure, String> {
    let p = Component::of::<P>("plant");
    let c = Component::of::<TrackingControllerFmu>("controller");
    let plant = ParameterSet::declared_by(plant.0, plant.1, &p, plant.2)?;
    let controller = ParameterSet::declared_by(controller.0, controller.1, &c, controller.2)?;
    Ok(closed_loop_of::<P>(
        name,
        description,
        plant,
        controller,
        experiment,
    ))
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

/// `PaperScenario.ssp`: the paper's Section III closed loop, from `scenarios/paper.json`.
pub fn paper_scenario(controller: Section, plant: Section) -> Result<SystemStructure, String> {
    configured::<UavPlantFmu>(
        (
            "PaperScenario",
            "Sun, Beard and Pack, Section III: TrackingController and UavPlant joined by name, \
             3 m/s wind from the west, 5 Hz",
        ),
        (
            "PaperController",
            "Gains and inclined orbit of Section III-A",
            controller,
        ),
        (
            "PaperPlant",
            "Steady 3 m/s wind from the west; start at (-60, -40) m, 100 m, 15 m/s",
            plant,
        ),
        PAPER_EXPERIMENT,
    )
}

/// `LightTurbulence.ssp`: the same system, the plant bound to the turbulence parameter set of
/// `scenarios/light_turbulence.json` (the paper's, extended).
pub fn light_turbulence_scenario(
    controller: Section,
    plant: Section,
) -> Result<SystemStructure, String> {
    configured::<UavPlantFmu>(
        (
            "LightTurbulence",
            "The paper's closed loop in light Dryden turbulence: the same FMUs and connections, \
             another plant parameter set",
        ),
        (
            "PaperController",
            "Gains and inclined orbit of Section III-A",
            controller,
        ),
        (
            "LightTurbulencePlant",
            "The paper's wind and start, plus light Dryden turbulence (W20 = 15 kt), seed 1",
            plant,
        ),
        PAPER_EXPERIMENT,
    )
}

/// Duration of the 6-DOF scenario, s: the main job's `--plant 6dof --duration 400` (two orbits
/// of R = 400 m at 25 m/s take 201 s; the figures are taken after them).
pub const AEROSONDE_6DOF_DURATION: f64 = 400.0;

/// `Aerosonde6Dof.ssp`: TrackingController configured for the Aerosonde flying UavPlant6Dof on
/// its R = 400 m orbit, the main job's `--plant 6dof`: `controller` and `plant` are the two
/// sections of `scenarios/aerosonde_6dof.json`. 400 s at 0.2 s.
pub fn aerosonde_6dof_scenario(
    controller: Section,
    plant: Section,
) -> Result<SystemStructure, String> {
    configured::<UavPlant6DofFmu>(
        (
            "Aerosonde6Dof",
            "TrackingController configured for the Aerosonde and UavPlant6Dof joined by name, \
             3 m/s wind from the west, 5 Hz (uav-track fly --plant 6dof)",
        ),
        (
            "AerosondeController",
            "scenarios/aerosonde_6dof.json, controller: the Aerosonde's airframe and envelope, \
             the R = 400 m orbit at 25 m/s",
            controller,
        ),
        (
            "AerosondePlant",
            "scenarios/aerosonde_6dof.json, plant: the far start (-600, -400) m trimmed at \
             25 m/s, 3 m/s wind from the west",
            plant,
        ),
        (0.0, AEROSONDE_6DOF_DURATION, 0.2),
    )
}
