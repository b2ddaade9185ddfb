//! `modelDescription.xml`, the HTML documentation and the Markdown variable table, all written
//! from a model's variable declaration so that none of them can drift from the binary.

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::ffi::type_name;
use super::variables::{format_float, unit, Causality, Kind, Variable};
use super::{Model, LOG_CATEGORIES};

const GENERATION_TOOL: &str = concat!("uav-track-fmu ", env!("CARGO_PKG_VERSION"));

fn units_used(variables: &[Variable]) -> Vec<&'static str> {
    let mut used: Vec<&'static str> = Vec::new();
    for v in variables {
        if !v.unit.is_empty() && !used.contains(&v.unit) {
            used.push(v.unit);
        }
    }
    used
}

/// The FMI 2.0 model description of `M`.
pub fn model_description<M: Model>() -> String {
    write_model_description::<M>().expect("writing XML to memory cannot fail")
}

fn write_model_description<M: Model>() -> io::Result<String> {
    let variables = M::VARIABLES;
    let guid = M::guid();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let (start, stop, step) = M::DEFAULT_EXPERIMENT;
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", M::MODEL_IDENTIFIER),
            ("guid", guid.as_str()),
            ("description", M::DESCRIPTION),
            ("generationTool", GENERATION_TOOL),
            ("version", env!("CARGO_PKG_VERSION")),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", M::MODEL_IDENTIFIER),
                    ("needsExecutionTool", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "false"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("canRunAsynchronuously", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canNotUseMemoryManagementFunctions", "true"),
                    ("canGetAndSetFMUstate", "true"),
                    ("canSerializeFMUstate", "true"),
                    ("providesDirectionalDerivative", "false"),
                ])
                .write_empty()?;
            w.create_element("UnitDefinitions")
                .write_inner_content(|w| {
                    for name in units_used(variables) {
                        let u =
                            unit(name).unwrap_or_else(|| panic!("unit {name:?} is not in UNITS"));
                        let exps = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
                        let exps: Vec<(&str, String)> = exps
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
                    for (vr, v) in variables.iter().enumerate() {
                        write_variable(w, vr, v)?;
                    }
                    Ok::<_, io::Error>(())
                })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    let outputs: Vec<(usize, &Variable)> = variables
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.causality == Causality::Output)
                        .collect();
                    w.create_element("Outputs").write_inner_content(|w| {
                        for (vr, v) in &outputs {
                            // Indices in ModelStructure count ModelVariables from 1.
                            let deps: Vec<String> =
                                v.depends_on.iter().map(|d| (d + 1).to_string()).collect();
                            let kinds = vec!["dependent"; deps.len()].join(" ");
                            w.create_element("Unknown")
                                .with_attributes([
                                    ("index", (vr + 1).to_string().as_str()),
                                    ("dependencies", deps.join(" ").as_str()),
                                    ("dependenciesKind", kinds.as_str()),
                                ])
                                .write_empty()?;
                        }
                        Ok::<_, io::Error>(())
                    })?;
                    w.create_element("InitialUnknowns")
                        .write_inner_content(|w| {
                            for (vr, _) in &outputs {
                                w.create_element("Unknown")
                                    .with_attribute(("index", (vr + 1).to_string().as_str()))
                                    .write_empty()?;
                            }
                            Ok::<_, io::Error>(())
                        })?;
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
    let mut attributes = vec![
        ("name", v.name),
        ("valueReference", vr_text.as_str()),
        ("description", v.description),
        ("causality", v.causality_name()),
        ("variability", v.variability_name()),
    ];
    match v.causality {
        Causality::Parameter => attributes.push(("initial", "exact")),
        Causality::Output => attributes.push(("initial", "calculated")),
        Causality::Input => {}
    }
    let start = v.start_text();
    let bound = |x: f64| {
        if v.kind == Kind::Int32 {
            format!("{}", x as i64)
        } else {
            format_float(x)
        }
    };
    let (min, max) = (bound(v.min), bound(v.max));
    let mut type_attributes: Vec<(&str, &str)> = Vec::new();
    if v.kind == Kind::Float64 && !v.unit.is_empty() {
        type_attributes.push(("unit", v.unit));
    }
    if !matches!(v.kind, Kind::Boolean | Kind::String) {
        if v.min.is_finite() {
            type_attributes.push(("min", &min));
        }
        if v.max.is_finite() {
            type_attributes.push(("max", &max));
        }
    }
    if v.has_start() {
        type_attributes.push(("start", &start));
    }
    w.create_element("ScalarVariable")
        .with_attributes(attributes)
        .write_inner_content(|w| {
            w.create_element(type_name(v.kind))
                .with_attributes(type_attributes)
                .write_empty()?;
            Ok::<_, io::Error>(())
        })?;
    Ok(())
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn start_column(v: &Variable) -> String {
    if v.has_start() {
        v.start_text()
    } else {
        String::new()
    }
}

/// `documentation/index.html` of the FMU: what it is and the table of its variables.
pub fn documentation_html<M: Model>() -> String {
    let mut rows = String::new();
    for (vr, v) in M::VARIABLES.iter().enumerate() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{vr}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape_html(v.name),
            v.causality_name(),
            type_name(v.kind),
            escape_html(v.unit),
            start_column(v),
            escape_html(v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{id}</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.2em .5em;text-align:left}}</style>\n\
         </head>\n<body>\n<h1>{id}</h1>\n<p>{desc}</p>\n<p>FMI 2.0 Co-Simulation, GUID <code>{guid}</code>, \
         generated by {tool}.</p>\n<table>\n<tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body>\n</html>\n",
        id = M::MODEL_IDENTIFIER,
        desc = escape_html(M::DESCRIPTION),
        guid = M::guid(),
        tool = GENERATION_TOOL,
    )
}

/// The variable table in Markdown, as in the README.
pub fn variable_table_markdown<M: Model>() -> String {
    let mut out = String::from("| name | vr | causality | type | unit | start | description |\n|---|---|---|---|---|---|---|\n");
    for (vr, v) in M::VARIABLES.iter().enumerate() {
        out.push_str(&format!(
            "| `{}` | {vr} | {} | {} | {} | {} | {} |\n",
            v.name,
            v.causality_name(),
            type_name(v.kind),
            v.unit,
            start_column(v),
            v.description.replace('|', "\\|")
        ));
    }
    out
}
