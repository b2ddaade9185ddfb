//! System Structure and Parameterization (SSP 1.0): the closed loop as one archive that a
//! co-simulation engine opens — `SystemStructure.ssd` (components, connectors, connections by
//! name, parameter bindings, the default experiment), the FMUs in `resources/`, and each
//! parameter set as an `.ssv` file beside them.
//!
//! Everything is derived from the FMUs' variable declarations: connectors are the declared
//! inputs and outputs, connections join equal names (plant `position.north` → controller
//! `position.north`, controller `command.*` → plant `command.*`), a parameter's SSV type is its
//! declared type, and a name that an FMU does not declare as a parameter is refused.
//!
//! Two readers shaped the choices (evidence in `tests/python/test_ssp.py`): libcosim takes the
//! step size only from its own annotation (`osp:FixedStepAlgorithm`, allowed by the standard
//! inside `ssd:Annotations`) and uses the *first* parameter binding of a component; fmpy
//! validates the archive against the SSP 1.0 schemas. Parameter sets are therefore bound by
//! `source` (an `.ssv` file), names relative to the component, the scenario's own set first.

use std::fmt::Write as _;

use uav_track_fmu::fmu::variables::format_float;
use uav_track_fmu::fmu::{Causality, Kind, Model, Variable};

/// One FMU inside the system.
#[derive(Debug, Clone)]
pub struct Component {
    /// Element name in the system (`plant`, `controller`), the prefix masters show.
    pub name: &'static str,
    /// Path of the `.fmu` inside the archive (`resources/UavPlant.fmu`).
    pub source: String,
    /// The FMU's variable table.
    pub variables: &'static [Variable],
}

impl Component {
    pub fn of<M: Model>(name: &'static str) -> Self {
        Component {
            name,
            source: format!("resources/{}.fmu", M::MODEL_IDENTIFIER),
            variables: M::VARIABLES,
        }
    }

    fn variable(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// A connection from an output of one component to an input of another.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub start_element: &'static str,
    pub start_connector: &'static str,
    pub end_element: &'static str,
    pub end_connector: &'static str,
}

/// Every output of `from` that `to` has as an input of the same name and type.
pub fn connections_by_name(from: &Component, to: &Component) -> Vec<Connection> {
    from.variables
        .iter()
        .filter(|o| o.causality == Causality::Output)
        .filter_map(|o| {
            to.variable(o.name)
                .filter(|i| i.causality == Causality::Input && i.kind == o.kind)
                .map(|i| Connection {
                    start_element: from.name,
                    start_connector: o.name,
                    end_element: to.name,
                    end_connector: i.name,
                })
        })
        .collect()
}

/// A named set of parameter values for one component (one `.ssv` file).
#[derive(Debug, Clone)]
pub struct ParameterSet {
    /// `ssv:ParameterSet name`, also the file stem (`resources/<name>.ssv`).
    pub name: String,
    pub description: String,
    /// Parameter name (as the FMU declares it) and value; booleans as 0/1.
    pub values: Vec<(&'static str, f64)>,
}

impl ParameterSet {
    pub fn source(&self) -> String {
        format!("resources/{}.ssv", self.name)
    }

    /// The `.ssv` document, each value typed as `component` declares it; refuses a name the
    /// component has no parameter of, or a value outside the declared range.
    pub fn to_ssv(&self, component: &Component) -> Result<String, String> {
        let mut xml = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <ssv:ParameterSet xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
             xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
             version=\"1.0\" name=\"{}\">\n  <ssv:Parameters>\n",
            escape(&self.name)
        );
        for &(name, value) in &self.values {
            let v = component
                .variable(name)
                .filter(|v| v.causality == Causality::Parameter)
                .ok_or_else(|| {
                    format!(
                        "parameter set {}: {} has no parameter {name:?}",
                        self.name, component.name
                    )
                })?;
            v.check_value(value)
                .map_err(|e| format!("parameter set {}: {e}", self.name))?;
            let typed = match v.kind {
                Kind::Float64 if v.unit.is_empty() => {
                    format!("<ssv:Real value=\"{}\"/>", format_float(value))
                }
                Kind::Float64 => format!(
                    "<ssv:Real value=\"{}\" unit=\"{}\"/>",
                    format_float(value),
                    escape(v.unit)
                ),
                Kind::Int32 => format!("<ssv:Integer value=\"{}\"/>", value as i64),
                Kind::Boolean => format!("<ssv:Boolean value=\"{}\"/>", value != 0.0),
                Kind::String => {
                    return Err(format!(
                        "parameter set {}: {name} is a String; give it as text",
                        self.name
                    ))
                }
            };
            let _ = writeln!(
                xml,
                "    <ssv:Parameter name=\"{}\">{typed}</ssv:Parameter>",
                escape(name)
            );
        }
        xml.push_str("  </ssv:Parameters>\n");
        xml.push_str(&units_xml(
            "ssv",
            self.values
                .iter()
                .filter_map(|(n, _)| component.variable(n))
                .filter(|v| v.kind == Kind::Float64),
        ));
        xml.push_str("</ssv:ParameterSet>\n");
        Ok(xml)
    }
}

/// A system of components, their connections, and the parameter sets bound to each component
/// (the first one binds by default).
#[derive(Debug, Clone)]
pub struct SystemStructure {
    pub name: String,
    pub description: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// (component name, parameter sets in binding order).
    pub bindings: Vec<(&'static str, Vec<ParameterSet>)>,
    /// Default experiment: start, stop and communication step, s.
    pub experiment: (f64, f64, f64),
}

impl SystemStructure {
    fn component(&self, name: &str) -> Result<&Component, String> {
        self.components
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| format!("no component named {name:?}"))
    }

    /// `SystemStructure.ssd`.
    pub fn to_ssd(&self) -> Result<String, String> {
        let (start, stop, step) = self.experiment;
        if !(step > 0.0 && stop > start) {
            return Err(format!(
                "default experiment start {start} s, stop {stop} s, step {step} s is empty"
            ));
        }
        let mut xml = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <ssd:SystemStructureDescription \
             xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
             xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
             xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
             xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" \
             version=\"1.0\" name=\"{name}\" generationTool=\"uav-track-fmu fmu-build\">\n\
             \x20 <ssd:System name=\"{name}\" description=\"{desc}\">\n    <ssd:Elements>\n",
            name = escape(&self.name),
            desc = escape(&self.description),
        );
        for c in &self.components {
            let _ = writeln!(
                xml,
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" \
                 source=\"{}\">\n        <ssd:Connectors>",
                escape(c.name),
                escape(&c.source)
            );
            for v in c
                .variables
                .iter()
                .filter(|v| matches!(v.causality, Causality::Input | Causality::Output))
            {
                let _ = writeln!(
                    xml,
                    "          <ssd:Connector name=\"{}\" kind=\"{}\">{}</ssd:Connector>",
                    escape(v.name),
                    v.causality_name(),
                    connector_type(v)
                );
            }
            xml.push_str("        </ssd:Connectors>\n");
            let sets = self
                .bindings
                .iter()
                .filter(|(name, _)| *name == c.name)
                .flat_map(|(_, sets)| sets);
            let mut bound = String::new();
            for set in sets {
                set.to_ssv(c)?; // refuse a set that does not fit the component
                let _ = writeln!(
                    bound,
                    "          <ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" \
                     source=\"{}\"/>",
                    escape(&set.source())
                );
            }
            if !bound.is_empty() {
                let _ = write!(
                    xml,
                    "        <ssd:ParameterBindings>\n{bound}        </ssd:ParameterBindings>\n"
                );
            }
            xml.push_str("      </ssd:Component>\n");
        }
        xml.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
        for k in &self.connections {
            let (from, to) = (
                self.component(k.start_element)?,
                self.component(k.end_element)?,
            );
            let (o, i) = (
                from.variable(k.start_connector),
                to.variable(k.end_connector),
            );
            match (o, i) {
                (Some(o), Some(i))
                    if o.causality == Causality::Output
                        && i.causality == Causality::Input
                        && o.kind == i.kind => {}
                _ => {
                    return Err(format!(
                        "connection {}.{} -> {}.{} does not join an output to an input of its type",
                        k.start_element, k.start_connector, k.end_element, k.end_connector
                    ))
                }
            }
            let _ = writeln!(
                xml,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" \
                 endElement=\"{}\" endConnector=\"{}\"/>",
                escape(k.start_element),
                escape(k.start_connector),
                escape(k.end_element),
                escape(k.end_connector)
            );
        }
        xml.push_str("    </ssd:Connections>\n  </ssd:System>\n");
        let reals = self
            .components
            .iter()
            .flat_map(|c| c.variables.iter())
            .filter(|v| {
                v.kind == Kind::Float64
                    && matches!(v.causality, Causality::Input | Causality::Output)
            });
        xml.push_str(&units_xml("ssd", reals));
        let _ = write!(
            xml,
            "  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">\n\
             \x20   <ssd:Annotations>\n\
             \x20     <ssc:Annotation type=\"com.opensimulationplatform\">\n\
             \x20       <osp:Algorithm>\n\
             \x20         <osp:FixedStepAlgorithm baseStepSize=\"{}\"/>\n\
             \x20       </osp:Algorithm>\n\
             \x20     </ssc:Annotation>\n\
             \x20   </ssd:Annotations>\n\
             \x20 </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
            format_float(start),
            format_float(stop),
            format_float(step)
        );
        Ok(xml)
    }

    /// Every file of the archive but the FMUs: `SystemStructure.ssd` and one `.ssv` per
    /// parameter set (a set bound to several components is written once).
    pub fn documents(&self) -> Result<Vec<(String, String)>, String> {
        let mut out = vec![("SystemStructure.ssd".to_string(), self.to_ssd()?)];
        for (component, sets) in &self.bindings {
            let c = self.component(component)?;
            for set in sets {
                if !out.iter().any(|(path, _)| *path == set.source()) {
                    out.push((set.source(), set.to_ssv(c)?));
                }
            }
        }
        Ok(out)
    }
}

/// `ssc:Real` with its unit, or the type element of another kind.
fn connector_type(v: &Variable) -> String {
    match v.kind {
        Kind::Float64 if v.unit.is_empty() => "<ssc:Real/>".into(),
        Kind::Float64 => format!("<ssc:Real unit=\"{}\"/>", escape(v.unit)),
        Kind::Int32 => "<ssc:Integer/>".into(),
        Kind::Boolean => "<ssc:Boolean/>".into(),
        Kind::String => "<ssc:String/>".into(),
    }
}

/// The `<prefix:Units>` block for the units `variables` use (SSP requires every unit attribute
/// to name a unit defined in the same document), SI exponents from the layer's unit table.
fn units_xml<'a>(prefix: &str, variables: impl Iterator<Item = &'a Variable>) -> String {
    let mut names: Vec<&str> = variables
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    names.sort_unstable();
    names.dedup();
    if names.is_empty() {
        return String::new();
    }
    let mut xml = format!("  <{prefix}:Units>\n");
    for name in names {
        let Some(u) = uav_track_fmu::fmu::variables::unit(name) else {
            continue;
        };
        let mut base = String::new();
        for (symbol, exponent) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if exponent != 0 {
                let _ = write!(base, " {symbol}=\"{exponent}\"");
            }
        }
        let _ = writeln!(
            xml,
            "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{base}/></ssc:Unit>",
            escape(name)
        );
    }
    let _ = writeln!(xml, "  </{prefix}:Units>");
    xml
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

// The project's systems: the paper's closed loop, and the same loop in light turbulence.

use uav_track_fmu::models::{TrackingControllerFmu, UavPlant6DofFmu, UavPlantFmu};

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

impl ParameterSet {
    /// A set whose values come from elsewhere (a JSON `ParameterSet` of `uav_track.master`):
    /// each name is resolved against the parameters `component` declares (the set then holds
    /// the declaration's names) and each value checked against its range; an unknown name or a
    /// bad value is refused, naming the set and the parameter.
    pub fn declared_by(
        name: &str,
        description: &str,
        component: &Component,
        values: impl IntoIterator<Item = (String, f64)>,
    ) -> Result<Self, String> {
        let mut resolved = Vec::new();
        for (parameter, value) in values {
            let v = component
                .variable(&parameter)
                .filter(|v| v.causality == Causality::Parameter)
                .ok_or_else(|| {
                    format!(
                        "parameter set {name}: {} has no parameter {parameter:?}",
                        component.name
                    )
                })?;
            v.check_value(value)
                .map_err(|e| format!("parameter set {name}: {e}"))?;
            resolved.push((v.name, value));
        }
        Ok(ParameterSet {
            name: name.into(),
            description: description.into(),
            values: resolved,
        })
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_loop_has_the_twelve_connections_by_name() {
        let s = paper_scenario();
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
        check(
            &paper_controller_parameters(),
            TrackingControllerFmu::VARIABLES,
            &[],
        );
        check(
            &paper_plant_parameters(),
            UavPlantFmu::VARIABLES,
            &["environment.windEast"],
        );
    }

    #[test]
    fn parameter_sets_are_typed_by_the_declaration_and_checked() {
        let plant = Component::of::<UavPlantFmu>("plant");
        let ssv = light_turbulence_plant_parameters().to_ssv(&plant).unwrap();
        assert!(ssv.contains(
            "<ssv:Parameter name=\"environment.turbulence\"><ssv:Boolean value=\"true\"/>"
        ));
        assert!(ssv.contains("<ssv:Integer value=\"1\"/>"));
        assert!(ssv.contains("<ssv:Real value=\"3.0\" unit=\"m/s\"/>"));
        assert!(ssv.contains("<ssc:Unit name=\"m/s\"><ssc:BaseUnit m=\"1\" s=\"-1\"/>"));
        let mut bad = paper_plant_parameters();
        bad.values.push(("k1", 0.2));
        let e = bad.to_ssv(&plant).unwrap_err();
        assert!(e.contains("plant has no parameter \"k1\""), "{e}");
        let mut bad = paper_plant_parameters();
        bad.values[1].1 = 1e9;
        let e = bad.to_ssv(&plant).unwrap_err();
        assert!(
            e.contains("environment.windEast") && e.contains("outside"),
            "{e}"
        );
        let mut s = paper_scenario();
        s.connections[0].end_connector = "command.airspeed";
        assert!(s.to_ssd().unwrap_err().contains("does not join"));
    }

    #[test]
    fn the_6dof_scenario_joins_the_aerosonde_by_the_same_twelve_names() {
        let controller = vec![
            ("trajectory.radius".to_string(), 400.0),
            ("trajectory.groundSpeed".to_string(), 25.0),
        ];
        let plant = vec![("initial.north".to_string(), -600.0)];
        let s = aerosonde_6dof_scenario(controller.clone(), plant).unwrap();
        assert_eq!(s.connections.len(), 12);
        assert_eq!(s.components[0].source, "resources/UavPlant6Dof.fmu");
        assert_eq!(s.experiment, (0.0, 400.0, 0.2));
        let docs = s.documents().unwrap();
        let ssv = |name: &str| &docs.iter().find(|(p, _)| p.ends_with(name)).unwrap().1;
        // The main job's wind is added when the file sets none.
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
        let e = aerosonde_6dof_scenario(controller, vec![("autopilot.kind".to_string(), 1.0)])
            .unwrap_err();
        assert!(
            e.contains("AerosondePlant") && e.contains("plant has no parameter \"autopilot.kind\""),
            "{e}"
        );
    }
}
