//! Parameter sets: the values bound to one component, checked against its declaration, and
//! their `.ssv` documents.

use std::fmt::Write as _;

use uav_track_fmu::fmu::variables::format_float;
use uav_track_fmu::fmu::{Causality, Kind};

use super::components::Component;
use super::xml::{escape, units_xml};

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
