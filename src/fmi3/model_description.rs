//! The FMI 3.0 `modelDescription.xml` and documentation, from the same declaration as FMI 2.0's.

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::fmu::variables::{format_float, unit, Causality, Kind, Variable};
use crate::fmu::{Model, LOG_CATEGORIES};

const GENERATION_TOOL: &str = concat!("uav-track-fmu ", env!("CARGO_PKG_VERSION"));

/// The FMI 3.0 model description of `M`.
pub fn model_description<M: Model>() -> String {
    write::<M>().expect("writing XML to memory cannot fail")
}

fn units_used(variables: &[Variable]) -> Vec<&'static str> {
    let mut used: Vec<&'static str> = vec!["s"]; // the independent variable's
    for v in variables {
        if v.kind == Kind::Float64 && !v.unit.is_empty() && !used.contains(&v.unit) {
            used.push(v.unit);
        }
    }
    used
}

fn write<M: Model>() -> io::Result<String> {
    let variables = M::VARIABLES;
    let token = M::guid();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let (start, stop, step) = M::DEFAULT_EXPERIMENT;
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "3.0"),
            ("modelName", M::MODEL_IDENTIFIER),
            ("instantiationToken", token.as_str()),
            ("description", M::DESCRIPTION),
            ("generationTool", GENERATION_TOOL),
            ("version", env!("CARGO_PKG_VERSION")),
            ("variableNamingConvention", "structured"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", M::MODEL_IDENTIFIER),
                    ("needsExecutionTool", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canGetAndSetFMUState", "true"),
                    ("canSerializeFMUState", "true"),
                    ("providesDirectionalDerivatives", "false"),
                    ("providesAdjointDerivatives", "false"),
                    ("providesPerElementDependencies", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("providesIntermediateUpdate", "false"),
                    ("mightReturnEarlyFromDoStep", "false"),
                    ("canReturnEarlyAfterIntermediateUpdate", "false"),
                    ("hasEventMode", "false"),
                    ("providesEvaluateDiscreteStates", "false"),
                ])
                .write_empty()?;
            w.create_element("UnitDefinitions")
                .write_inner_content(|w| {
                    for name in units_used(variables) {
                        let u =
                            unit(name).unwrap_or_else(|| panic!("unit {name:?} is not in UNITS"));
                        let exps: Vec<(&str, String)> =
                            [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)]
                                .iter()
                                .filter(|(_, e)| *e != 0)
                                .map(|(n, e)| (*n, e.to_string()))
                                .collect();
                        w.create_element("Unit")
                            .with_attribute(("name", name))
                            .write_inner_content(|w| {
                                w.create_element("BaseUnit")
                                    .with_attributes(exps.iter().map(|(n, e)| (*n, e.as_str())))
                                    .write_empty()?;
                                Ok::<_, io::Error>(())
                            })?;
                    }
                    Ok::<_, io::Error>(())
                })?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for (name, description) in LOG_CATEGORIES {
                    w.create_element("Category")
                        .with_attributes([("name", *name), ("description", *description)])
                        .write_empty()?;
                }
                Ok::<_, io::Error>(())
            })?;
            w.create_element("DefaultExperiment")
                .with_attributes([
                    ("startTime", format_float(start).as_str()),
                    ("stopTime", format_float(stop).as_str()),
                    ("stepSize", format_float(step).as_str()),
                ])
                .write_empty()?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    // FMI 3.0 requires the independent variable; it takes the first value
                    // reference after the declared ones (see `abi::time_reference`).
                    w.create_element("Float64")
                        .with_attributes([
                            ("name", "time"),
                            (
                                "valueReference",
                                super::abi::time_reference::<M>().to_string().as_str(),
                            ),
                            ("description", "Simulation time"),
                            ("causality", "independent"),
                            ("variability", "continuous"),
                            ("unit", "s"),
                        ])
                        .write_empty()?;
                    for (vr, v) in variables.iter().enumerate() {
                        write_variable(w, vr, v)?;
                    }
                    Ok::<_, io::Error>(())
                })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    // FMI 3.0 names value references here (FMI 2.0: indices from 1).
                    for element in ["Output", "InitialUnknown"] {
                        for (vr, v) in variables.iter().enumerate() {
                            if v.causality != Causality::Output {
                                continue;
                            }
                            let deps: Vec<String> =
                                v.depends_on.iter().map(|d| d.to_string()).collect();
                            let kinds = vec!["dependent"; deps.len()].join(" ");
                            let mut attributes = vec![("valueReference", vr.to_string())];
                            attributes.push(("dependencies", deps.join(" ")));
                            if !deps.is_empty() {
                                attributes.push(("dependenciesKind", kinds));
                            }
                            w.create_element(element)
                                .with_attributes(attributes.iter().map(|(k, v)| (*k, v.as_str())))
                                .write_empty()?;
                        }
                    }
                    Ok::<_, io::Error>(())
                })?;
            Ok::<_, io::Error>(())
        })?;
    let mut xml = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    xml.push('\n');
    Ok(xml)
}

fn write_variable(w: &mut Writer<Vec<u8>>, vr: usize, v: &Variable) -> io::Result<()> {
    let vr_text = vr.to_string();
    // FMI 3.0: only Float variables may be continuous.
    let variability = match (v.variability_name(), v.kind) {
        ("continuous", Kind::Float64) | (_, Kind::Float64) => v.variability_name(),
        ("continuous", _) => "discrete",
        (other, _) => other,
    };
    let mut attributes: Vec<(&str, String)> = vec![
        ("name", v.name.into()),
        ("valueReference", vr_text),
        ("description", v.description.into()),
        ("causality", v.causality_name().into()),
        ("variability", variability.into()),
    ];
    match v.causality {
        Causality::Parameter => attributes.push(("initial", "exact".into())),
        Causality::Output => attributes.push(("initial", "calculated".into())),
        Causality::Input => {}
    }
    let bound = |x: f64| {
        if v.kind == Kind::Int32 {
            format!("{}", x as i64)
        } else {
            format_float(x)
        }
    };
    if v.kind == Kind::Float64 && !v.unit.is_empty() {
        attributes.push(("unit", v.unit.into()));
    }
    if matches!(v.kind, Kind::Float64 | Kind::Int32) {
        if v.min.is_finite() {
            attributes.push(("min", bound(v.min)));
        }
        if v.max.is_finite() {
            attributes.push(("max", bound(v.max)));
        }
    }
    if v.has_start() && v.kind != Kind::String {
        attributes.push(("start", v.start_text()));
    }
    let element = w
        .create_element(v.kind.name())
        .with_attributes(attributes.iter().map(|(k, x)| (*k, x.as_str())));
    if v.kind == Kind::String && v.has_start() {
        let start = v.start_text();
        element.write_inner_content(|w| {
            w.create_element("Start")
                .with_attribute(("value", start.as_str()))
                .write_empty()?;
            Ok::<_, io::Error>(())
        })?;
    } else {
        element.write_empty()?;
    }
    Ok(())
}

/// `documentation/index.html` of the FMI 3.0 file: the FMI 2.0 page with its version line.
pub fn documentation_html<M: Model>() -> String {
    crate::fmi2::model_description::documentation_html::<M>().replace(
        "FMI 2.0 Co-Simulation, GUID",
        "FMI 3.0 Co-Simulation, instantiationToken",
    )
}
