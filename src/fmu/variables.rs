//! One declaration per FMU variable. Value references, start values, the model description,
//! the documentation table and the GUID are all derived from the table built here.

use std::ffi::CString;
use std::fmt::Write as _;

/// The type of a variable, named as FMI 3.0 names it. Numbers are held as `f64` inside the
/// layer (integers are exact up to 2^53), strings beside them ([`Values`]); the type decides
/// which get/set functions may touch it. Each shell maps these to its version's names (FMI 2.0:
/// `Real`, `Integer`, `Boolean`, `String`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Float64,
    Int32,
    Boolean,
    /// Parameters only (a file name, a mode): set during initialization, never per step.
    String,
}

impl Kind {
    /// The FMI 3.0 type name (`Float64`, `Int32`, `Boolean`, `String`).
    pub const fn name(self) -> &'static str {
        match self {
            Kind::Float64 => "Float64",
            Kind::Int32 => "Int32",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        }
    }

    /// The type's tag in the text that [`interface_guid`] hashes. Frozen at the names the GUIDs
    /// were first computed with (FMI 2.0's), so that naming the types after FMI 3.0 changed no
    /// GUID: a GUID changes when the interface does, not when the code's spelling does.
    const fn guid_tag(self) -> &'static str {
        match self {
            Kind::Float64 => "Real",
            Kind::Int32 => "Integer",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        }
    }
}

/// Longest `String` value accepted, in bytes (without the terminating NUL): `PATH_MAX` on Linux,
/// so any path a user can open fits, and a runaway pointer is refused instead of copied.
pub const MAX_STRING_BYTES: usize = 4096;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// A model variable as declared by a model: everything the layer needs to check a call and to
/// describe the variable. Value reference = position in the model's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `position.north`.
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit symbol (one of [`UNITS`](super::units::UNITS)), empty when dimensionless-without-unit.
    pub unit: &'static str,
    /// Start value of inputs and parameters (outputs are calculated and have none).
    pub start: f64,
    /// Start value of a `String` parameter.
    pub start_string: &'static str,
    /// Declared range; the setters (`fmi2SetReal`, `fmi3SetFloat64`, ...) refuse values outside it.
    pub min: f64,
    pub max: f64,
    pub description: &'static str,
    /// For outputs: value references of the inputs they depend on *directly* (within one
    /// communication point). Empty: no direct feed-through.
    pub depends_on: &'static [u32],
}

impl Variable {
    const fn base(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        unit: &'static str,
        start: f64,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            kind: Kind::Float64,
            causality,
            variability,
            unit,
            start,
            start_string: "",
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            description,
            depends_on: &[],
        }
    }

    /// A continuous `Float64` input with a start value.
    pub const fn input(
        name: &'static str,
        unit: &'static str,
        start: f64,
        description: &'static str,
    ) -> Self {
        Self::base(
            name,
            Causality::Input,
            Variability::Continuous,
            unit,
            start,
            description,
        )
    }

    /// A fixed `Float64` parameter: set before initialization mode is left, then constant.
    pub const fn parameter(
        name: &'static str,
        unit: &'static str,
        start: f64,
        description: &'static str,
    ) -> Self {
        Variable {
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ..Self::input(name, unit, start, description)
        }
    }

    /// A continuous `Float64` output, calculated by the model.
    pub const fn output(name: &'static str, unit: &'static str, description: &'static str) -> Self {
        Self::base(
            name,
            Causality::Output,
            Variability::Continuous,
            unit,
            0.0,
            description,
        )
    }

    /// The same variable as an `Int32` (outputs become discrete).
    pub const fn int32(self) -> Self {
        Variable {
            kind: Kind::Int32,
            variability: self.discrete_variability(),
            ..self
        }
    }

    /// The same variable as a `Boolean` (outputs become discrete); start 0 = false.
    pub const fn boolean(self) -> Self {
        Variable {
            kind: Kind::Boolean,
            variability: self.discrete_variability(),
            unit: "",
            ..self
        }
    }

    /// The same parameter as a `String` with start value `start` (its numeric start is unused).
    /// Only parameters may be strings: the layer refuses to build a table with a String input
    /// or output (see [`check_table`]).
    pub const fn string(self, start: &'static str) -> Self {
        Variable {
            kind: Kind::String,
            unit: "",
            start: 0.0,
            start_string: start,
            ..self
        }
    }

    const fn discrete_variability(&self) -> Variability {
        match self.variability {
            Variability::Continuous => Variability::Discrete,
            v => v,
        }
    }

    /// Declares the range `[min, max]` checked by the setters and written to the model descriptions.
    pub const fn range(self, min: f64, max: f64) -> Self {
        Variable { min, max, ..self }
    }

    /// Declares the inputs an output depends on directly.
    pub const fn depends_on(self, inputs: &'static [u32]) -> Self {
        Variable {
            depends_on: inputs,
            ..self
        }
    }

    pub fn has_start(&self) -> bool {
        self.causality != Causality::Output
    }

    pub fn causality_name(&self) -> &'static str {
        match self.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }

    pub fn variability_name(&self) -> &'static str {
        match self.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }

    /// The start value as written in XML (`true`/`false` for booleans).
    pub fn start_text(&self) -> String {
        match self.kind {
            Kind::Boolean => (if self.start != 0.0 { "true" } else { "false" }).to_string(),
            Kind::Int32 => format!("{}", self.start as i64),
            Kind::Float64 => format_float(self.start),
            Kind::String => self.start_string.to_string(),
        }
    }

    /// Why `text` may not be stored in this `String` variable, if it may not.
    pub fn check_string(&self, text: &[u8]) -> Result<(), String> {
        if text.len() > MAX_STRING_BYTES {
            return Err(format!(
                "{} refused: the string is {} bytes long, the limit is {MAX_STRING_BYTES}",
                self.name,
                text.len()
            ));
        }
        if std::str::from_utf8(text).is_err() {
            return Err(format!(
                "{} refused: the string is not valid UTF-8",
                self.name
            ));
        }
        Ok(())
    }

    /// Why `value` may not be stored in this variable, if it may not.
    pub fn check_value(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!(
                "{} = {value} refused: value must be finite",
                self.name
            ));
        }
        if value < self.min || value > self.max {
            return Err(format!(
                "{} = {} refused: outside the declared range [{}, {}] {}",
                self.name,
                format_float(value),
                format_float(self.min),
                format_float(self.max),
                self.unit
            ));
        }
        Ok(())
    }
}

/// Shortest text that reads back as the same `f64`.
pub fn format_float(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{x:.1}")
    } else {
        format!("{x:?}")
    }
}

/// The GUID of an interface: a hash of the model identifier and every variable's name, type,
/// causality, variability, unit, start and range, so it changes whenever the interface does.
pub fn interface_guid(model_identifier: &str, variables: &[Variable]) -> String {
    let mut text = String::from(model_identifier);
    for (vr, v) in variables.iter().enumerate() {
        let _ = write!(
            text,
            "|{vr}:{}:{}:{}:{}:{}:{}:{:?}:{:?}:{:?}",
            v.name,
            v.kind.guid_tag(),
            v.causality_name(),
            v.variability_name(),
            v.unit,
            if v.has_start() {
                v.start_text()
            } else {
                String::new()
            },
            v.min,
            v.max,
            v.depends_on
        );
    }
    let h = super::hash::fnv1a_128(text.as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Why a variable table cannot be served by the layer, if it cannot: a `String` that is not a
/// parameter, or a `String` start value the layer would refuse from a master.
pub fn check_table(variables: &[Variable]) -> Result<(), String> {
    for v in variables.iter().filter(|v| v.kind == Kind::String) {
        if v.causality != Causality::Parameter {
            return Err(format!(
                "{}: String variables must be parameters, not {}s",
                v.name,
                v.causality_name()
            ));
        }
        if v.start_string.contains('\0') {
            return Err(format!("{}: the start value contains a NUL", v.name));
        }
        v.check_string(v.start_string.as_bytes())?;
    }
    Ok(())
}

/// The values of all variables of one instance, indexed by value reference: numbers in `.0`,
/// strings in `.1` (empty for every variable that is not a `String`). Strings are kept
/// NUL-terminated so that `fmi2GetString`/`fmi3GetString` hand out pointers without copying.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Values(pub Vec<f64>, pub Vec<CString>);

impl Values {
    /// The start values of a table (outputs start at 0 until first calculated).
    pub fn from_start(variables: &[Variable]) -> Self {
        Values(
            variables
                .iter()
                .map(|v| if v.has_start() { v.start } else { 0.0 })
                .collect(),
            variables
                .iter()
                .map(|v| match v.kind {
                    // A start value is a literal of the declaration; one with a NUL is a
                    // programming error caught by check_table's test.
                    Kind::String => CString::new(v.start_string).unwrap_or_default(),
                    _ => CString::default(),
                })
                .collect(),
        )
    }

    /// The value of a `String` variable (empty for any other).
    pub fn string<I: VariableId>(&self, id: I) -> &str {
        self.1
            .get(id.vr() as usize)
            .and_then(|s| s.to_str().ok())
            .unwrap_or("")
    }

    pub fn set_string<I: VariableId>(&mut self, id: I, value: &str) {
        if let Ok(s) = CString::new(value) {
            self.1[id.vr() as usize] = s;
        }
    }

    pub fn get<I: VariableId>(&self, id: I) -> f64 {
        self.0[id.vr() as usize]
    }

    pub fn set<I: VariableId>(&mut self, id: I, value: f64) {
        self.0[id.vr() as usize] = value;
    }

    pub fn get_bool<I: VariableId>(&self, id: I) -> bool {
        self.get(id) != 0.0
    }

    pub fn set_bool<I: VariableId>(&mut self, id: I, value: bool) {
        self.set(id, if value { 1.0 } else { 0.0 });
    }

    /// The three variables of a group, as a vector.
    pub fn get3<I: VariableId>(&self, group: &Vector3Vars<I>) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(
            self.get(group.0[0]),
            self.get(group.0[1]),
            self.get(group.0[2]),
        )
    }

    /// Writes a vector into the three variables of a group.
    pub fn set3<I: VariableId>(&mut self, group: &Vector3Vars<I>, v: &nalgebra::Vector3<f64>) {
        for (&id, &x) in group.0.iter().zip(v.iter()) {
            self.set(id, x);
        }
    }

    /// Three consecutive variables as a vector (e.g. `position.north/east/down`). Prefer a
    /// [`Vector3Vars`] group, which names each variable.
    pub fn vector3<I: VariableId>(&self, first: I) -> nalgebra::Vector3<f64> {
        let i = first.vr() as usize;
        nalgebra::Vector3::new(self.0[i], self.0[i + 1], self.0[i + 2])
    }

    pub fn set_vector3<I: VariableId>(&mut self, first: I, v: &nalgebra::Vector3<f64>) {
        let i = first.vr() as usize;
        self.0[i..i + 3].copy_from_slice(v.as_slice());
    }
}

/// A 3-vector of variables (north, east, down; or x, y, z), each found by its own identifier,
/// never by its position after the first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Vector3Vars<I>(pub [I; 3]);

impl<I: VariableId> Vector3Vars<I> {
    /// The value references of the group, in component order.
    pub fn vrs(&self) -> [u32; 3] {
        self.0.map(|id| id.vr())
    }
}

/// Implemented by the enum that [`fmu_variables!`](crate::fmu_variables) generates.
pub trait VariableId: Copy {
    /// The value reference.
    fn vr(self) -> u32;
}

/// Declares the variables of one FMU, once: generates a `#[repr(u32)]` enum whose discriminants
/// are the value references and a `const` table of [`Variable`]s in the same order.
///
/// ```ignore
/// fmu_variables! {
///     pub enum Var in VARIABLES {
///         Gain = Variable::parameter("gain", "1", 2.0, "Amplification"),
///         Out = Variable::output("y", "m", "Output"),
///     }
/// }
/// ```
#[macro_export]
macro_rules! fmu_variables {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident in $table:ident {
            $( $(#[$vmeta:meta])* $var:ident = $decl:expr ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u32)]
        $vis enum $name { $( $(#[$vmeta])* $var ),+ }

        impl $crate::fmu::VariableId for $name {
            fn vr(self) -> u32 {
                self as u32
            }
        }

        impl $name {
            /// Value reference of this variable.
            pub const fn vr(self) -> u32 {
                self as u32
            }
        }

        /// The variable table, in value-reference order.
        $vis const $table: &[$crate::fmu::Variable] = &[ $( $decl ),+ ];
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    fmu_variables! {
        enum TestVar in TEST_VARIABLES {
            U = Variable::input("u", "m", 1.5, "an input"),
            K = Variable::parameter("k", "1/s", 2.0, "a gain").range(0.0, 10.0),
            Y = Variable::output("y", "m", "an output").depends_on(&[TestVar::U as u32]),
            On = Variable::parameter("on", "", 1.0, "a switch").boolean(),
        }
    }

    #[test]
    fn value_references_follow_declaration_order() {
        assert_eq!(TestVar::U.vr(), 0);
        assert_eq!(TestVar::On.vr(), 3);
        assert_eq!(TEST_VARIABLES[TestVar::Y as usize].name, "y");
        assert_eq!(TEST_VARIABLES[TestVar::On as usize].kind, Kind::Boolean);
        let values = Values::from_start(TEST_VARIABLES);
        assert_eq!(values.get(TestVar::K), 2.0);
        assert!(values.get_bool(TestVar::On));
    }

    #[test]
    fn guid_changes_with_the_interface() {
        let g1 = interface_guid("M", TEST_VARIABLES);
        assert_eq!(g1, interface_guid("M", TEST_VARIABLES), "stable");
        assert_eq!(g1.len(), 38);
        let mut changed = TEST_VARIABLES.to_vec();
        changed[1].start = 3.0;
        assert_ne!(g1, interface_guid("M", &changed));
        changed[1] = TEST_VARIABLES[1];
        changed[0].unit = "m/s";
        assert_ne!(g1, interface_guid("M", &changed));
        assert_ne!(g1, interface_guid("N", TEST_VARIABLES));
    }

    #[test]
    fn check_value_refuses_non_finite_and_out_of_range() {
        let k = TEST_VARIABLES[1];
        assert!(k.check_value(5.0).is_ok());
        assert!(k.check_value(f64::NAN).unwrap_err().contains("finite"));
        assert!(k.check_value(f64::INFINITY).is_err());
        assert!(k.check_value(11.0).unwrap_err().contains("range"));
    }

    #[test]
    fn start_text_reads_back() {
        assert_eq!(format_float(0.1), "0.1");
        assert_eq!(format_float(200.0), "200.0");
        assert_eq!("-1.234e-7".parse::<f64>().unwrap(), -1.234e-7);
        assert_eq!(format_float(-1.234e-7).parse::<f64>().unwrap(), -1.234e-7);
    }
}
