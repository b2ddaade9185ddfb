//! The parts of the model descriptions and the documentation that FMI 2.0 and 3.0 write alike,
//! from the declaration: the XML document, `UnitDefinitions`, `LogCategories`,
//! `DefaultExperiment`, the text of a variable's range, the HTML page and the Markdown table.
//! Each shell's `model_description.rs` keeps only what its version writes differently (the root
//! and `CoSimulation` attributes, the variable elements, `ModelStructure`) and its type names.

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::model::{Model, LOG_CATEGORIES};
use super::units::unit;
use super::variables::{format_float, Kind, Variable};

/// The `generationTool` of both model descriptions.
pub const GENERATION_TOOL: &str = concat!("uav-track-fmu ", env!("CARGO_PKG_VERSION"));

/// The XML writer the descriptions are written with (two-space indent, into memory).
pub type XmlWriter = Writer<Vec<u8>>;

/// An XML document: the declaration, what `body` writes, a final newline.
pub fn xml_document(body: impl FnOnce(&mut XmlWriter) -> io::Result<()>) -> String {
    let write = || -> io::Result<String> {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        body(&mut w)?;
        let mut xml = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
        xml.push('\n');
        Ok(xml)
    };
    write().expect("writing XML to memory cannot fail")
}

/// The attributes of `fmiModelDescription` that both versions write, in their order; `token` is
/// the version's name of the GUID with its value (`guid`, `instantiationToken`).
pub fn root_attributes<'a, M: Model>(
    fmi_version: &'a str,
    token: (&'a str, &'a str),
) -> Vec<(&'a str, &'a str)> {
    vec![
        ("fmiVersion", fmi_version),
        ("modelName", M::MODEL_IDENTIFIER),
        token,
        ("description", M::DESCRIPTION),
        ("generationTool", GENERATION_TOOL),
        ("version", env!("CARGO_PKG_VERSION")),
        ("variableNamingConvention", "structured"),
    ]
}

/// `UnitDefinitions` of `units` (each in [`UNITS`](super::units::UNITS)), in that order,
/// each by its SI base-unit exponents.
pub fn write_unit_definitions(w: &mut XmlWriter, units: &[&'static str]) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for &name in units {
                let u = unit(name).unwrap_or_else(|| panic!("unit {name:?} is not in UNITS"));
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
    Ok(())
}

/// What both versions write alike after their interface element: `UnitDefinitions` (of
/// `units`), `LogCategories`, `DefaultExperiment`, then `ModelVariables` with what `variables`
/// writes in it.
pub fn write_units_to_variables<M: Model>(
    w: &mut XmlWriter,
    units: &[&'static str],
    variables: impl FnOnce(&mut XmlWriter) -> io::Result<()>,
) -> io::Result<()> {
    write_unit_definitions(w, units)?;
    write_log_categories(w)?;
    write_default_experiment::<M>(w)?;
    w.create_element("ModelVariables")
        .write_inner_content(variables)?;
    Ok(())
}

/// `LogCategories`: [`LOG_CATEGORIES`] with their descriptions.
pub fn write_log_categories(w: &mut XmlWriter) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in LOG_CATEGORIES {
            w.create_element("Category")
                .with_attributes([("name", *name), ("description", *description)])
                .write_empty()?;
        }
        Ok::<_, io::Error>(())
    })?;
    Ok(())
}

/// `DefaultExperiment` of `M` (start, stop, step size in s).
pub fn write_default_experiment<M: Model>(w: &mut XmlWriter) -> io::Result<()> {
    let (start, stop, step) = M::DEFAULT_EXPERIMENT;
    w.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", format_float(start).as_str()),
            ("stopTime", format_float(stop).as_str()),
            ("stepSize", format_float(step).as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// A bound of `v`'s declared range as its type writes it (an integer without a decimal point).
pub fn bound_text(v: &Variable, x: f64) -> String {
    if v.kind == Kind::Int32 {
        format!("{}", x as i64)
    } else {
        format_float(x)
    }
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

/// `documentation/index.html`: what the FMU is and the table of its variables. `version_line`
/// names the standard and the token (`FMI 2.0 Co-Simulation, GUID`); `type_name` spells the
/// types as that version does.
pub fn documentation_html<M: Model>(
    version_line: &str,
    type_name: fn(Kind) -> &'static str,
) -> String {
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
         </head>\n<body>\n<h1>{id}</h1>\n<p>{desc}</p>\n<p>{version_line} <code>{guid}</code>, \
         generated by {tool}.</p>\n<table>\n<tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body>\n</html>\n",
        id = M::MODEL_IDENTIFIER,
        desc = escape_html(M::DESCRIPTION),
        guid = M::guid(),
        tool = GENERATION_TOOL,
    )
}

/// The variable table in Markdown, types spelled by `type_name`.
pub fn variable_table_markdown<M: Model>(type_name: fn(Kind) -> &'static str) -> String {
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
