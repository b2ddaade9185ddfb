//! `modelDescription.xml`, the HTML documentation and the Markdown variable table, all written
//! from a model's variable declaration so that none of them can drift from the binary.

use std::io;

use super::ffi::type_name;
use crate::fmu::description::{self, bound_text, root_attributes, xml_document, XmlWriter};
use crate::fmu::variables::{Causality, Kind, Variable};
use crate::fmu::Model;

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
    xml_document(write_model_description::<M>)
}

fn write_model_description<M: Model>(w: &mut XmlWriter) -> io::Result<()> {
    let variables = M::VARIABLES;
    let guid = M::guid();
    let mut root = root_attributes::<M>("2.0", ("guid", &guid));
    root.push(("numberOfEventIndicators", "0"));
    w.create_element("fmiModelDescription")
        .with_attributes(root)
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
            description::write_units_to_variables::<M>(w, &units_used(variables), |w| {
                for (vr, v) in variables.iter().enumerate() {
                    write_variable(w, vr, v)?;
                }
                Ok(())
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
    Ok(())
}

fn write_variable(w: &mut XmlWriter, vr: usize, v: &Variable) -> io::Result<()> {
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
    let (min, max) = (bound_text(v, v.min), bound_text(v, v.max));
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

/// `documentation/index.html` of the FMI 2.0 file: what it is and the table of its variables.
pub fn documentation_html<M: Model>() -> String {
    description::documentation_html::<M>("FMI 2.0 Co-Simulation, GUID", type_name)
}

/// The variable table in Markdown, as in `docs/variables.md` (FMI 2.0 type names).
pub fn variable_table_markdown<M: Model>() -> String {
    description::variable_table_markdown::<M>(type_name)
}
