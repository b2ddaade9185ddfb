//! The system: components, connections, parameter bindings and the default experiment, and
//! its `SystemStructure.ssd` with the `.ssv` documents beside it.

use std::fmt::Write as _;

use uav_track_fmu::fmu::variables::format_float;
use uav_track_fmu::fmu::{Causality, Kind, Variable};

use super::components::{Component, Connection};
use super::ssv::ParameterSet;
use super::xml::{escape, units_xml};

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
