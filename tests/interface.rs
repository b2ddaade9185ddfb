//! The public interface of the FMUs: the names of `docs/interface.md` are a contract, the
//! kept model descriptions are current, and start values are the Rust defaults.

use uav_track_fmu::control::ControllerConfig;
use uav_track_fmu::fmi2::model_description::model_description;
use uav_track_fmu::fmi3;
use uav_track_fmu::fmu::{Causality, Model, Values, Variable};
use uav_track_fmu::models::tracking_controller::controller_config;
use uav_track_fmu::models::uav_plant::plant_config;
use uav_track_fmu::models::uav_plant_6dof::plant_6dof_config;
use uav_track_fmu::models::{
    TrackingControllerFmu, TrajectoryGeneratorFmu, UavPlant6DofFmu, UavPlantFmu,
};
use uav_track_fmu::plant::PlantConfig;
use uav_track_fmu::plant6dof::Plant6DofConfig;

fn find<'a>(vars: &'a [Variable], name: &str) -> &'a Variable {
    vars.iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is missing"))
}

fn assert_contract(vars: &[Variable], causality: Causality, unit: &str, names: &[&str]) {
    for name in names {
        let v = find(vars, name);
        assert_eq!(v.causality, causality, "{name}");
        assert_eq!(v.unit, unit, "{name}");
    }
}

#[test]
fn controller_has_the_contracted_names_and_units() {
    let v = TrackingControllerFmu::VARIABLES;
    use Causality::*;
    assert_contract(
        v,
        Input,
        "m",
        &["position.north", "position.east", "position.down"],
    );
    assert_contract(
        v,
        Input,
        "m/s",
        &["velocity.north", "velocity.east", "velocity.down"],
    );
    assert_contract(v, Input, "m/s", &["wind.north", "wind.east", "wind.down"]);
    assert_contract(v, Output, "m/s", &["command.airspeed", "model.airspeed"]);
    assert_contract(
        v,
        Output,
        "rad",
        &[
            "command.course",
            "model.flightPathAngle",
            "model.heading",
            "model.roll",
        ],
    );
    assert_contract(
        v,
        Output,
        "m",
        &[
            "command.altitude",
            "reference.north",
            "reference.east",
            "reference.down",
            "model.north",
            "model.east",
            "model.down",
            "error.tracking",
            "error.model",
            "error.observer",
        ],
    );
    assert_contract(v, Output, "1", &["lyapunov"]);
    assert_contract(v, Parameter, "1/s", &["k1", "k2", "k3", "ell"]);
    assert_contract(
        v,
        Parameter,
        "m",
        &[
            "trajectory.radius",
            "trajectory.altitude",
            "trajectory.altitudeAmplitude",
            "trajectory.centerNorth",
            "trajectory.centerEast",
        ],
    );
    assert_contract(v, Parameter, "m/s", &["trajectory.groundSpeed"]);
    for (name, start) in [
        ("k1", 0.2),
        ("k2", 1.0),
        ("k3", 10.0),
        ("ell", 0.1),
        ("trajectory.radius", 200.0),
        ("trajectory.groundSpeed", 15.0),
        ("trajectory.altitude", 100.0),
        ("trajectory.altitudeAmplitude", 5.0),
    ] {
        assert_eq!(find(v, name).start, start, "{name}");
    }
}

#[test]
fn plant_has_the_contracted_names_and_units() {
    assert_plant_contract(UavPlantFmu::VARIABLES, 15.0);
}

#[test]
fn plant_6dof_has_the_plant_contract_and_its_own_outputs() {
    // docs/interface.md, UavPlant6Dof: the same names as UavPlant (Aerosonde cruise 25 m/s
    // as the initial airspeed), plus attitude, rates, angles, surfaces and throttle.
    let v = UavPlant6DofFmu::VARIABLES;
    assert_plant_contract(v, 25.0);
    use Causality::*;
    assert_contract(
        v,
        Output,
        "rad",
        &[
            "roll",
            "pitch",
            "yaw",
            "angleOfAttack",
            "sideslip",
            "surface.elevator",
            "surface.aileron",
            "surface.rudder",
        ],
    );
    assert_contract(v, Output, "rad/s", &["rollRate", "pitchRate", "yawRate"]);
    assert_contract(v, Output, "1", &["throttle"]);
    assert_contract(v, Parameter, "s", &["link.latency"]);
    assert_eq!(find(v, "link.latency").start, 0.0);
}

fn assert_plant_contract(v: &[Variable], initial_airspeed: f64) {
    use Causality::*;
    assert_contract(v, Input, "m/s", &["command.airspeed"]);
    assert_contract(v, Input, "rad", &["command.course"]);
    assert_contract(v, Input, "m", &["command.altitude"]);
    assert_contract(
        v,
        Output,
        "m",
        &[
            "position.north",
            "position.east",
            "position.down",
            "altitude",
        ],
    );
    assert_contract(
        v,
        Output,
        "m/s",
        &[
            "velocity.north",
            "velocity.east",
            "velocity.down",
            "wind.north",
            "wind.east",
            "wind.down",
            "airspeed",
        ],
    );
    assert_contract(
        v,
        Output,
        "rad",
        &["course", "heading", "flightPathAngle", "roll"],
    );
    assert_contract(
        v,
        Parameter,
        "m/s",
        &[
            "environment.windNorth",
            "environment.windEast",
            "environment.windDown",
            "initial.airspeed",
        ],
    );
    assert_contract(
        v,
        Parameter,
        "m",
        &["initial.north", "initial.east", "initial.altitude"],
    );
    assert_contract(v, Parameter, "rad", &["initial.heading"]);
    for (name, start) in [
        ("initial.north", -60.0),
        ("initial.east", -40.0),
        ("initial.altitude", 100.0),
        ("initial.airspeed", initial_airspeed),
        ("initial.heading", 0.0),
    ] {
        assert_eq!(find(v, name).start, start, "{name}");
    }
}

#[test]
fn start_values_are_the_rust_defaults() {
    assert_eq!(
        plant_config(&Values::from_start(UavPlantFmu::VARIABLES)),
        PlantConfig::default()
    );
    assert_eq!(
        controller_config(&Values::from_start(TrackingControllerFmu::VARIABLES)),
        ControllerConfig::default()
    );
    assert_eq!(
        plant_6dof_config(&Values::from_start(UavPlant6DofFmu::VARIABLES)),
        Plant6DofConfig::aerosonde()
    );
}

fn assert_kept_description_is_current<M: Model>() {
    for (folder, written) in [
        ("", model_description::<M>()),
        ("fmi3/", fmi3::model_description::model_description::<M>()),
    ] {
        let path = format!(
            "{}/modelDescription/{folder}{}.xml",
            env!("CARGO_MANIFEST_DIR"),
            M::MODEL_IDENTIFIER
        );
        let kept = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            kept == written,
            "{path} is stale: run `cargo run -p fmu-build -- --update-model-descriptions`"
        );
    }
}

#[test]
fn kept_model_descriptions_are_current() {
    assert_kept_description_is_current::<UavPlantFmu>();
    assert_kept_description_is_current::<UavPlant6DofFmu>();
    assert_kept_description_is_current::<TrackingControllerFmu>();
    assert_kept_description_is_current::<TrajectoryGeneratorFmu>();
}

#[test]
fn every_kept_model_description_belongs_to_an_fmu() {
    // A renamed or removed FMU must not leave its old description behind.
    let identifiers = [
        UavPlantFmu::MODEL_IDENTIFIER,
        UavPlant6DofFmu::MODEL_IDENTIFIER,
        TrackingControllerFmu::MODEL_IDENTIFIER,
        TrajectoryGeneratorFmu::MODEL_IDENTIFIER,
    ];
    for folder in ["modelDescription", "modelDescription/fmi3"] {
        let dir = format!("{}/{folder}", env!("CARGO_MANIFEST_DIR"));
        let mut kept: Vec<String> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        kept.sort();
        let mut expected: Vec<String> = identifiers.iter().map(|i| format!("{i}.xml")).collect();
        expected.sort();
        assert_eq!(kept, expected, "{dir}");
    }
}

#[test]
fn the_two_fmus_connect_by_name() {
    // Every plant output the controller takes, and every controller command the plant takes,
    // exists on the other side with the same unit.
    let controller = TrackingControllerFmu::VARIABLES;
    for plant in [UavPlantFmu::VARIABLES, UavPlant6DofFmu::VARIABLES] {
        let mut connections = 0;
        for (from, to) in [(plant, controller), (controller, plant)] {
            // The trajectory.* inputs come from a trajectory generator, not from the plant.
            for input in to
                .iter()
                .filter(|v| v.causality == Causality::Input && !v.name.starts_with("trajectory."))
            {
                let output = find(from, input.name);
                assert_eq!(output.causality, Causality::Output, "{}", input.name);
                assert_eq!(output.unit, input.unit, "{}", input.name);
                connections += 1;
            }
        }
        assert_eq!(connections, 12);
    }
}
