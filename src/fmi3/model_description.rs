//! The FMI 3.0 `modelDescription.xml` and documentation, from the same declaration as FMI 2.0's.

use std::io;

use crate::fmu::description::{self, bound_text, root_attributes, xml_document, XmlWriter};
use crate::fmu::variables::{Causality, Kind, Variable};
use crate::fmu::Model;

/// The FMI 3.0 model description of `M`.
pub fn model_description<M: Model>() -> String {
    xml_document(write::<M>)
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

fn write<M: Model>(w: &mut XmlWriter) -> io::Result<()> {
    let variables = M::VARIABLES;
    let token = M::guid();
    w.create_element("fmiModelDescription")
        .with_attributes(root_attributes::<M>("3.0", ("instantiationToken", &token)))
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
            description::write_units_to_variables::<M>(w, &units_used(variables), |w| {
                // FMI 3.0 requires the independent variable; it takes the first value
                // reference after the declared ones (see `values::time_reference`).
                w.create_element("Float64")
                    .with_attributes([
                        ("name", super::values::TIME),
                        (
                            "valueReference",
                            super::values::time_reference::<M>().to_string().as_str(),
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
                Ok(())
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
    Ok(())
}

fn write_variable(w: &mut XmlWriter, vr: usize, v: &Variable) -> io::Result<()> {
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
    if v.kind == Kind::Float64 && !v.unit.is_empty() {
        attributes.push(("unit", v.unit.into()));
    }
    if matches!(v.kind, Kind::Float64 | Kind::Int32) {
        if v.min.is_finite() {
            attributes.push(("min", bound_text(v, v.min)));
        }
        if v.max.is_finite() {
            attributes.push(("max", bound_text(v, v.max)));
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

/// `documentation/index.html` of the FMI 3.0 file: the version line, the instantiation token and
/// the FMI 3.0 type names (`Float64`, `Int32`).
pub fn documentation_html<M: Model>() -> String {
    description::documentation_html::<M>("FMI 3.0 Co-Simulation, instantiationToken", Kind::name)
}
