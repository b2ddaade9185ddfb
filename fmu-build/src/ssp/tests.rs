use std::path::Path;

use uav_track_fmu::fmu::{Model, Variable};
use uav_track_fmu::models::{TrackingControllerFmu, UavPlantFmu};

use super::*;
use crate::parameter_set::{read_scenario, SCENARIOS};

/// The system `build` makes of `scenarios/<file>`.
fn from_file(
    file: &str,
    build: fn(
        crate::parameter_set::Section,
        crate::parameter_set::Section,
    ) -> Result<SystemStructure, String>,
) -> SystemStructure {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(SCENARIOS)
        .join(file);
    let (controller, plant) = read_scenario(&path).unwrap();
    build(controller, plant).unwrap()
}

fn paper() -> SystemStructure {
    from_file("paper.json", paper_scenario)
}

/// The parameter set bound first to `component`.
fn set_of(s: &SystemStructure, component: &str) -> ParameterSet {
    s.bindings.iter().find(|(c, _)| *c == component).unwrap().1[0].clone()
}

#[test]
fn the_closed_loop_has_the_twelve_connections_by_name() {
    let s = paper();
    assert_eq!(s.connections.len(), 12);
    for g in ["position", "velocity", "wind"] {
        for a in ["north", "east", "down"] {
            let name = format!("{g}.{a}");
            assert!(s.connections.iter().any(|k| k.start_element == "plant"
                && k.end_element == "controller"
                && k.start_connector == name
                && k.end_connector == name));
        }
    }
    for name in ["command.airspeed", "command.course", "command.altitude"] {
        assert!(s.connections.iter().any(|k| k.start_element == "controller"
            && k.start_connector == name
            && k.end_connector == name));
    }
    let ssd = s.to_ssd().unwrap();
    assert_eq!(ssd.matches("<ssd:Connection ").count(), 12);
    assert!(ssd.contains("baseStepSize=\"0.2\"") && ssd.contains("stopTime=\"300.0\""));
}

#[test]
fn paper_sets_are_the_fmu_defaults_but_for_the_wind() {
    // The FMUs default to the paper's values; the set states them, so a master that applies
    // the set flies the paper whatever the defaults become.
    let check = |set: &ParameterSet, vars: &[Variable], differs: &[&str]| {
        for &(name, value) in &set.values {
            let v = vars.iter().find(|v| v.name == name).unwrap();
            assert_eq!(v.start == value, !differs.contains(&name), "{name}");
        }
    };
    let s = paper();
    check(
        &set_of(&s, "controller"),
        TrackingControllerFmu::VARIABLES,
        &[],
    );
    check(
        &set_of(&s, "plant"),
        UavPlantFmu::VARIABLES,
        &["environment.windEast"],
    );
    // light_turbulence.json extends paper.json: the paper's values, then the turbulence.
    let t = from_file("light_turbulence.json", light_turbulence_scenario);
    let (paper_plant, turbulent) = (set_of(&s, "plant"), set_of(&t, "plant"));
    assert_eq!(
        turbulent.values[..paper_plant.values.len()],
        paper_plant.values
    );
    assert_eq!(turbulent.values.len(), paper_plant.values.len() + 3);
    assert_eq!(
        set_of(&t, "controller").values,
        set_of(&s, "controller").values
    );
}

#[test]
fn parameter_sets_are_typed_by_the_declaration_and_checked() {
    let plant = Component::of::<UavPlantFmu>("plant");
    let turbulent = set_of(
        &from_file("light_turbulence.json", light_turbulence_scenario),
        "plant",
    );
    let ssv = turbulent.to_ssv(&plant).unwrap();
    assert!(ssv
        .contains("<ssv:Parameter name=\"environment.turbulence\"><ssv:Boolean value=\"true\"/>"));
    assert!(ssv.contains("<ssv:Integer value=\"1\"/>"));
    assert!(ssv.contains("<ssv:Real value=\"3.0\" unit=\"m/s\"/>"));
    assert!(ssv.contains("<ssc:Unit name=\"m/s\"><ssc:BaseUnit m=\"1\" s=\"-1\"/>"));
    let mut bad = set_of(&paper(), "plant");
    bad.values.push(("k1", 0.2));
    let e = bad.to_ssv(&plant).unwrap_err();
    assert!(e.contains("plant has no parameter \"k1\""), "{e}");
    let mut bad = set_of(&paper(), "plant");
    bad.values[1].1 = 1e9;
    let e = bad.to_ssv(&plant).unwrap_err();
    assert!(
        e.contains("environment.windEast") && e.contains("outside"),
        "{e}"
    );
    let mut s = paper();
    s.connections[0].end_connector = "command.airspeed";
    assert!(s.to_ssd().unwrap_err().contains("does not join"));
}

#[test]
fn the_6dof_scenario_joins_the_aerosonde_by_the_same_twelve_names() {
    let controller = vec![
        ("trajectory.radius".to_string(), 400.0),
        ("trajectory.groundSpeed".to_string(), 25.0),
    ];
    let plant = vec![
        ("environment.windEast".to_string(), 3.0),
        ("initial.north".to_string(), -600.0),
    ];
    let s = aerosonde_6dof_scenario(controller.clone(), plant).unwrap();
    assert_eq!(s.connections.len(), 12);
    assert_eq!(s.components[0].source, "resources/UavPlant6Dof.fmu");
    assert_eq!(s.experiment, (0.0, 400.0, 0.2));
    let docs = s.documents().unwrap();
    let ssv = |name: &str| &docs.iter().find(|(p, _)| p.ends_with(name)).unwrap().1;
    let plant_ssv = ssv("AerosondePlant.ssv");
    assert!(plant_ssv.contains(
        "<ssv:Parameter name=\"environment.windEast\"><ssv:Real value=\"3.0\" unit=\"m/s\"/>"
    ));
    assert!(plant_ssv.contains("name=\"initial.north\"><ssv:Real value=\"-600.0\""));
    assert!(ssv("AerosondeController.ssv").contains("name=\"trajectory.radius\""));
    let calm = vec![("environment.windEast".to_string(), 0.0)];
    let s = aerosonde_6dof_scenario(controller.clone(), calm).unwrap();
    assert_eq!(
        s.bindings[0].1[0].values,
        vec![("environment.windEast", 0.0)]
    );
    // A name the 6-DOF plant does not declare (the point-mass autopilot's) is refused.
    let e =
        aerosonde_6dof_scenario(controller, vec![("autopilot.kind".to_string(), 1.0)]).unwrap_err();
    assert!(
        e.contains("AerosondePlant") && e.contains("plant has no parameter \"autopilot.kind\""),
        "{e}"
    );
}
