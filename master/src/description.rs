//! The parts of an FMI 2.0 or 3.0 `modelDescription.xml` a co-simulation master needs: the
//! version, the GUID / instantiation token, the Co-Simulation model identifier and the
//! variables (name, value reference, causality, base type, start value), in file order.

use std::collections::HashMap;
use std::path::Path;

use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

/// The FMI versions this master drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

/// The base types the master sets and reads (FMI 3.0 `Float64` is `Real`, `Int32` is `Integer`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// `"input"`, `"output"`, `"parameter"`, `"local"` (the default), ...
    pub causality: String,
    /// The element's type name as written (`Real`, `Float64`, `Enumeration`, ...).
    pub type_name: String,
    /// `None` for a type the master does not handle (FMI 3.0 `Float32`, `Binary`, arrays, ...).
    pub kind: Option<Kind>,
    /// The `start` attribute (FMI 3.0 `String`: the first `<Start value>`), as written.
    pub start: Option<String>,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub version: Version,
    pub model_name: String,
    /// FMI 2.0 `guid`, FMI 3.0 `instantiationToken`.
    pub token: String,
    pub generation_tool: String,
    /// `<CoSimulation modelIdentifier>`.
    pub model_identifier: String,
    pub variables: Vec<Variable>,
    index: HashMap<String, usize>,
}

impl ModelDescription {
    /// The variable of that name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.index.get(name).map(|&i| &self.variables[i])
    }

    /// Position of the variable of that name in [`Self::variables`].
    pub fn position(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// Reads `modelDescription.xml` of an extracted FMU folder.
    pub fn read(folder: &Path) -> Result<Self, String> {
        let path = folder.join("modelDescription.xml");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses the text of a model description.
    pub fn parse(xml: &str) -> Result<Self, String> {
        let mut reader = Reader::from_str(xml);
        reader.config_mut().trim_text(true);
        let mut version = None;
        let mut model_name = String::new();
        let mut token = None;
        let mut generation_tool = String::new();
        let mut model_identifier = None;
        let mut variables: Vec<Variable> = Vec::new();
        // Element names from the root down to the current one.
        let mut stack: Vec<String> = Vec::new();
        // The FMI 2.0 ScalarVariable being read, or the FMI 3.0 variable element.
        let mut open: Option<Variable> = None;
        loop {
            let event = reader
                .read_event()
                .map_err(|e| format!("not XML at byte {}: {e}", reader.error_position()))?;
            let (element, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    let name = stack.pop().unwrap_or_default();
                    if let Some(v) = open.take() {
                        if is_variable_element(&name, stack.last().map(String::as_str)) {
                            variables.push(v);
                        } else {
                            open = Some(v);
                        }
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = String::from_utf8_lossy(element.local_name().as_ref()).into_owned();
            let attrs = attributes(element)?;
            let get = |key: &str| attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
            let parent = stack.last().map(String::as_str);
            match (parent, name.as_str()) {
                (None, "fmiModelDescription") => {
                    version = Some(match get("fmiVersion").as_deref() {
                        Some("2.0") => Version::Fmi2,
                        Some(v) if v.starts_with("3.") => Version::Fmi3,
                        Some(v) => {
                            return Err(format!(
                                "fmiVersion {v:?}: this master runs FMI 2.0 and 3.0"
                            ))
                        }
                        None => return Err("fmiModelDescription has no fmiVersion".into()),
                    });
                    model_name = get("modelName").unwrap_or_default();
                    token = get("guid").or_else(|| get("instantiationToken"));
                    generation_tool = get("generationTool").unwrap_or_default();
                }
                (None, other) => {
                    return Err(format!(
                        "the root element is <{other}>, not <fmiModelDescription>"
                    ))
                }
                (Some("fmiModelDescription"), "CoSimulation") => {
                    model_identifier = get("modelIdentifier")
                }
                (Some("ModelVariables"), element_name) => {
                    let v = Variable {
                        name: get("name")
                            .ok_or_else(|| format!("a <{element_name}> without a name"))?,
                        value_reference: match get("valueReference") {
                            Some(text) => text.trim().parse().map_err(|_| {
                                format!("valueReference {text:?} is not an unsigned 32-bit number")
                            })?,
                            None => return Err(format!("<{element_name}> has no valueReference")),
                        },
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        type_name: element_name.to_string(),
                        kind: fmi3_kind(element_name),
                        start: get("start"),
                    };
                    if empty {
                        if element_name != "ScalarVariable" {
                            variables.push(v);
                        } else {
                            return Err(format!("ScalarVariable {:?} has no type element", v.name));
                        }
                    } else {
                        open = Some(v);
                    }
                }
                (Some("ScalarVariable"), type_name) => {
                    if let Some(v) = open.as_mut() {
                        v.type_name = type_name.to_string();
                        v.kind = match type_name {
                            "Real" => Some(Kind::Real),
                            "Integer" => Some(Kind::Integer),
                            "Boolean" => Some(Kind::Boolean),
                            "String" => Some(Kind::String),
                            _ => None, // Enumeration: set and read as Integer by other masters; not here
                        };
                        v.start = get("start");
                    }
                }
                (Some(variable), "Start") if fmi3_kind(variable) == Some(Kind::String) => {
                    if let Some(v) = open.as_mut() {
                        if v.start.is_none() {
                            v.start = get("value");
                        }
                    }
                }
                (Some(_), "Dimension") => {
                    if let Some(v) = open.as_mut() {
                        v.kind = None; // an array: not a scalar this master exchanges
                    }
                }
                _ => {}
            }
            if !empty {
                stack.push(name);
            }
        }
        let version = version.ok_or("no <fmiModelDescription> element")?;
        let model_identifier =
            model_identifier.ok_or("not a Co-Simulation FMU (no <CoSimulation> element)")?;
        let token = token.ok_or(match version {
            Version::Fmi2 => "fmiModelDescription has no guid",
            Version::Fmi3 => "fmiModelDescription has no instantiationToken",
        })?;
        let mut index = HashMap::with_capacity(variables.len());
        for (i, v) in variables.iter().enumerate() {
            if index.insert(v.name.clone(), i).is_some() {
                return Err(format!("two variables are named {:?}", v.name));
            }
        }
        Ok(Self {
            version,
            model_name,
            token,
            generation_tool,
            model_identifier,
            variables,
            index,
        })
    }
}

fn is_variable_element(name: &str, parent: Option<&str>) -> bool {
    parent == Some("ModelVariables") && (name == "ScalarVariable" || fmi3_type(name))
}

fn fmi3_type(name: &str) -> bool {
    matches!(
        name,
        "Float32"
            | "Float64"
            | "Int8"
            | "UInt8"
            | "Int16"
            | "UInt16"
            | "Int32"
            | "UInt32"
            | "Int64"
            | "UInt64"
            | "Boolean"
            | "String"
            | "Binary"
            | "Enumeration"
            | "Clock"
    )
}

fn fmi3_kind(element: &str) -> Option<Kind> {
    match element {
        "Float64" => Some(Kind::Real),
        "Int32" => Some(Kind::Integer),
        "Boolean" => Some(Kind::Boolean),
        "String" => Some(Kind::String),
        _ => None,
    }
}

fn attributes(element: &BytesStart) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    for a in element.attributes() {
        let a = a.map_err(|e| format!("a bad attribute: {e}"))?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|e| format!("attribute {key}: {e}"))?
            .into_owned();
        out.push((key, value));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI2: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Plant" guid="{abc}" generationTool="PythonFMU 0.7">
  <CoSimulation modelIdentifier="plant_id" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="3" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="u &amp; v" valueReference="7" causality="input">
      <Real start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="8" causality="parameter"><Integer start="4"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="9" causality="parameter"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="kind" valueReference="10" causality="parameter"><String start="orbit"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="11"><Enumeration declaredType="M" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    const FMI3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="C" instantiationToken="{tok}">
  <CoSimulation modelIdentifier="C3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Float64 name="k" valueReference="1" causality="parameter" variability="fixed" start="0.2"/>
    <Int32 name="n" valueReference="2" causality="input" start="3"/>
    <Boolean name="saturated" valueReference="3" causality="output"/>
    <String name="trajectory.kind" valueReference="4" causality="parameter"><Start value="inclinedOrbit"/></String>
    <Float32 name="f" valueReference="5"/>
    <Float64 name="arr" valueReference="6"><Dimension start="3"/></Float64>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    #[test]
    fn reads_an_fmi2_description() {
        let md = ModelDescription::parse(FMI2).unwrap();
        assert_eq!(md.version, Version::Fmi2);
        assert_eq!(
            (md.token.as_str(), md.model_identifier.as_str()),
            ("{abc}", "plant_id")
        );
        assert!(md.generation_tool.starts_with("PythonFMU"));
        let names: Vec<_> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["x", "u & v", "seed", "on", "kind", "mode"]);
        let u = md.variable("u & v").unwrap();
        assert_eq!(
            (u.value_reference, u.causality.as_str(), u.kind),
            (7, "input", Some(Kind::Real))
        );
        assert_eq!(u.start.as_deref(), Some("1.5"));
        assert_eq!(md.variable("x").unwrap().start, None);
        assert_eq!(md.variable("seed").unwrap().kind, Some(Kind::Integer));
        assert_eq!(md.variable("on").unwrap().kind, Some(Kind::Boolean));
        assert_eq!(md.variable("kind").unwrap().start.as_deref(), Some("orbit"));
        assert_eq!(md.variable("mode").unwrap().kind, None);
        assert_eq!(md.variable("mode").unwrap().causality, "local");
        assert_eq!(md.position("seed"), Some(2));
    }

    #[test]
    fn reads_an_fmi3_description() {
        let md = ModelDescription::parse(FMI3).unwrap();
        assert_eq!(md.version, Version::Fmi3);
        assert_eq!(
            (md.token.as_str(), md.model_identifier.as_str()),
            ("{tok}", "C3")
        );
        assert_eq!(md.variables.len(), 7);
        assert_eq!(md.variable("k").unwrap().start.as_deref(), Some("0.2"));
        assert_eq!(md.variable("n").unwrap().kind, Some(Kind::Integer));
        assert_eq!(md.variable("saturated").unwrap().kind, Some(Kind::Boolean));
        let kind = md.variable("trajectory.kind").unwrap();
        assert_eq!(
            (kind.kind, kind.start.as_deref()),
            (Some(Kind::String), Some("inclinedOrbit"))
        );
        assert_eq!(md.variable("f").unwrap().kind, None);
        assert_eq!(md.variable("arr").unwrap().kind, None);
    }

    #[test]
    fn refuses_what_it_cannot_run() {
        let err = |xml: &str| ModelDescription::parse(xml).unwrap_err();
        assert!(
            err("<fmiModelDescription fmiVersion=\"1.0\" guid=\"g\"/>").contains("FMI 2.0 and 3.0")
        );
        assert!(err("<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\"/>")
            .contains("not a Co-Simulation FMU"));
        assert!(err("<other/>").contains("<other>"));
        assert!(err(&FMI2.replace("guid=\"{abc}\"", "")).contains("no guid"));
        assert!(err(&FMI2.replace("valueReference=\"7\"", "valueReference=\"-7\"")).contains("-7"));
        assert!(err(&FMI2.replace("name=\"seed\"", "name=\"x\"")).contains("two variables"));
        assert!(
            err("<fmiModelDescription fmiVersion=\"2.0\"><a></b></fmiModelDescription>")
                .contains("not XML")
        );
        assert!(err("").contains("no <fmiModelDescription>"));
    }
}
