//! Variables of one unit grouped by base type, each group one FMI call, and the buffers reused
//! between calls.

use super::error::{FmiError, SetError};
use super::unit::Unit;
use crate::description::{Kind, ModelDescription};
use crate::value::Value;

/// Variables of one unit grouped by base type in order of first appearance, each group one
/// FMI call: what cosim.py's `Slave.get_many` / `set_many` do for a list of names.
#[derive(Clone, Debug)]
pub struct Plan {
    groups: Vec<Group>,
    len: usize,
}

#[derive(Clone, Debug)]
struct Group {
    kind: Kind,
    vrs: Vec<u32>,
    positions: Vec<usize>,
}

impl Plan {
    /// A plan for `names` (variables of `unit`), an error naming the first unknown or
    /// unsupported one.
    pub fn new(description: &ModelDescription, names: &[&str]) -> Result<Self, String> {
        let mut groups: Vec<Group> = Vec::new();
        for (position, name) in names.iter().enumerate() {
            let v = description.variable(name).ok_or_else(|| {
                format!("{} has no variable {name:?}", description.model_identifier)
            })?;
            let kind = v.kind.ok_or_else(|| {
                format!(
                    "{name} is of type {}, which this master does not handle",
                    v.type_name
                )
            })?;
            match groups.iter_mut().find(|g| g.kind == kind) {
                Some(g) => {
                    g.vrs.push(v.value_reference);
                    g.positions.push(position);
                }
                None => groups.push(Group {
                    kind,
                    vrs: vec![v.value_reference],
                    positions: vec![position],
                }),
            }
        }
        Ok(Self {
            groups,
            len: names.len(),
        })
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Reads the variables into `out` (resized to the plan's length), one call per type.
    pub fn get(
        &self,
        unit: &mut Unit,
        out: &mut Vec<Value>,
        scratch: &mut Scratch,
    ) -> Result<(), FmiError> {
        out.resize(self.len, Value::Real(0.0));
        for g in &self.groups {
            let n = g.vrs.len();
            match g.kind {
                Kind::Real => {
                    scratch.real.resize(n, 0.0);
                    unit.get_real(&g.vrs, &mut scratch.real[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.real) {
                        out[p] = Value::Real(v);
                    }
                }
                Kind::Integer => {
                    scratch.int.resize(n, 0);
                    unit.get_integer(&g.vrs, &mut scratch.int[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.int) {
                        out[p] = Value::Integer(v as i64);
                    }
                }
                Kind::Boolean => {
                    scratch.boolean.resize(n, false);
                    unit.get_boolean(&g.vrs, &mut scratch.boolean[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.boolean) {
                        out[p] = Value::Boolean(v);
                    }
                }
                Kind::String => {
                    for (&p, v) in g.positions.iter().zip(unit.get_string(&g.vrs)?) {
                        out[p] = Value::String(v);
                    }
                }
            }
        }
        Ok(())
    }

    /// Sets `values` (one per planned variable), converted to each variable's type as
    /// cosim.py's `set_many` does (`float()`, `int()`, truth value, `str()`).
    pub fn set(
        &self,
        unit: &mut Unit,
        values: &[Value],
        scratch: &mut Scratch,
    ) -> Result<(), SetError> {
        for g in &self.groups {
            match g.kind {
                Kind::Real => {
                    scratch.real.clear();
                    for &p in &g.positions {
                        scratch
                            .real
                            .push(values[p].as_real().map_err(SetError::Value)?);
                    }
                    unit.set_real(&g.vrs, &scratch.real)?;
                }
                Kind::Integer => {
                    scratch.int.clear();
                    for &p in &g.positions {
                        scratch
                            .int
                            .push(values[p].as_integer().map_err(SetError::Value)?);
                    }
                    unit.set_integer(&g.vrs, &scratch.int)?;
                }
                Kind::Boolean => {
                    scratch.boolean.clear();
                    scratch
                        .boolean
                        .extend(g.positions.iter().map(|&p| values[p].truth()));
                    unit.set_boolean(&g.vrs, &scratch.boolean)?;
                }
                Kind::String => {
                    let strings: Vec<String> =
                        g.positions.iter().map(|&p| values[p].as_text()).collect();
                    unit.set_string(&g.vrs, &strings)?;
                }
            }
        }
        Ok(())
    }
}

/// Reused buffers of [`Plan::get`] / [`Plan::set`].
#[derive(Default, Debug)]
pub struct Scratch {
    real: Vec<f64>,
    int: Vec<i32>,
    boolean: Vec<bool>,
}
