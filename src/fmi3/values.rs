//! The value calls of FMI 3.0 (`fmi3Get<type>`/`fmi3Set<type>`, strings, and the types no
//! variable of this FMU has), with the independent variable `time` every FMI 3.0 unit declares:
//! the C arguments checked, then the version-independent [`Instance`] reads or writes.

use super::abi::call;
use super::ffi::*;
use super::state::Function;
use crate::fmu::c_api::{self, slice, slice_mut};
use crate::fmu::instance::{Api, Outcome};
use crate::fmu::variables::Kind;
use crate::fmu::{Instance, Model};

/// All variables here are scalars: one value per value reference.
fn check_scalar_count(nvr: usize, n_values: usize) -> Result<(), String> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} but nvr = {nvr}: every variable of this FMU is a scalar"
        ))
    }
}

/// The name of the independent variable FMI 3.0 requires, which this shell declares for every
/// model (`model_description.rs`) and names in its refusals.
pub const TIME: &str = "time";

/// The value reference of the independent variable `time` (FMI 3.0 requires one): the first
/// after the declared variables. Readable with `fmi3GetFloat64`, never settable.
pub fn time_reference<M: Model>() -> fmi3ValueReference {
    M::VARIABLES.len() as fmi3ValueReference
}

/// The refusal of `function` (`GetInt32`, `SetFloat64`, ...) on `time`: the model description
/// declares it, so it is named, not called an unknown value reference.
fn time_refusal<M: Model>(function: &str) -> String {
    let r = time_reference::<M>();
    match function.strip_prefix("Get") {
        Some(wanted) => format!("valueReference {r} ({TIME}) is of type Float64, not {wanted}"),
        None => {
            format!("valueReference {r} ({TIME}) is the independent variable: it cannot be set")
        }
    }
}

/// The arguments of one `fmi3Get*`/`fmi3Set*` call.
pub struct Values<P> {
    pub vr: *const fmi3ValueReference,
    pub nvr: usize,
    pub values: P,
    pub n_values: usize,
}

/// One `fmi3Get*`/`fmi3Set*` call (a setter by its name): the call sequence, one value per
/// reference, the arrays (NULL refused unless empty; `values` makes the value array of `nvr`
/// elements), a setter's call logged, `time` refused unless `time_allowed`; then `body` with the
/// instance, the references and the values.
///
/// # Safety
/// Arrays of at least `nvr` / `n_values` elements, or null when empty.
unsafe fn value_call<M: Model, P, S>(
    c: fmi3Instance,
    name: &str,
    args: Values<P>,
    time_allowed: bool,
    values: impl FnOnce(P, usize) -> Result<S, String>,
    body: impl FnOnce(&mut Instance<M>, &[fmi3ValueReference], S) -> Outcome,
) -> fmi3Status {
    let Values {
        vr,
        nvr,
        values: pointer,
        n_values,
    } = args;
    let setter = name.starts_with("Set");
    let function = if setter { Function::Set } else { Function::Get };
    call::<M>(c, function, name, |i| {
        check_scalar_count(nvr, n_values)?;
        let vrs = slice(vr, nvr, "valueReferences")?;
        let values = values(pointer, nvr)?;
        if setter {
            i.log_call(|| format!("fmi3{name}(nvr = {nvr})"));
        }
        if !time_allowed && vrs.contains(&time_reference::<M>()) {
            return Err(time_refusal::<M>(name));
        }
        body(i, vrs, values)
    })
}

/// `fmi3Get<type>` for a type the declaration uses (`Float64`, `Int32`, `Boolean`); `time` is
/// read with `Float64`.
///
/// # Safety
/// Arrays of at least `nvr` / `n_values` elements, or null when empty.
pub unsafe fn get_values<M: Model, T>(
    c: fmi3Instance,
    name: &str,
    args: Values<*mut T>,
    kind: Kind,
    convert: impl Fn(f64) -> T,
) -> fmi3Status {
    let time_allowed = kind == Kind::Float64;
    let values = |p, n| slice_mut(p, n, "values");
    value_call::<M, _, _>(c, name, args, time_allowed, values, |i, vrs, out| {
        let time = time_reference::<M>();
        if !vrs.contains(&time) {
            return i.read(kind, vrs, |k, v| out[k] = convert(v));
        }
        for (k, &r) in vrs.iter().enumerate() {
            if r == time {
                out[k] = convert(i.time());
            } else {
                i.read(kind, &[r], |_, v| out[k] = convert(v))?;
            }
        }
        Ok(fmi3Status::OK)
    })
}

/// `fmi3Set<type>`, all or nothing.
///
/// # Safety
/// Arrays of at least `nvr` / `n_values` elements, or null when empty.
pub unsafe fn set_values<M: Model, T: Copy>(
    c: fmi3Instance,
    name: &str,
    args: Values<*const T>,
    kind: Kind,
    convert: impl Fn(T) -> f64,
) -> fmi3Status {
    let values = |p, n| slice(p, n, "values");
    value_call::<M, _, _>(c, name, args, false, values, |i, vrs, values| {
        c_api::set_converted(i, kind, vrs, values, convert)
    })
}

/// `fmi3Get`/`fmi3Set` of a type no variable of this FMU has (`Float32`, `Int8`, …, `Binary`,
/// `Clock`): an empty call is OK, any value reference is refused, naming its real type.
///
/// # Safety
/// `vr` an array of at least `nvr` elements, or null when `nvr` is 0.
pub unsafe fn wrong_type<M: Model>(
    c: fmi3Instance,
    name: &str,
    wanted: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    let function = if name.starts_with("Get") {
        Function::Get
    } else {
        Function::Set
    };
    call::<M>(c, function, name, |_| {
        let vrs = slice(vr, nvr, "valueReferences")?;
        match vrs.first() {
            None => Ok(fmi3Status::OK),
            Some(&r) if r == time_reference::<M>() => Err(time_refusal::<M>(name)),
            Some(&r) => Err(match M::VARIABLES.get(r as usize) {
                None => Api::FMI3.unknown_reference(r, M::MODEL_IDENTIFIER, M::VARIABLES.len()),
                Some(v) => format!(
                    "valueReference {r} ({}) is of type {}, not {wanted}",
                    v.name,
                    v.kind.name()
                ),
            }),
        }
    })
}

/// `fmi3GetString`: pointers to the instance's own copies.
///
/// # Safety
/// Arrays of at least `nvr` elements, or null when `nvr` is 0.
pub unsafe fn get_strings<M: Model>(
    c: fmi3Instance,
    name: &str,
    args: Values<*mut fmi3String>,
) -> fmi3Status {
    let values = |p, n| slice_mut(p, n, "values");
    value_call::<M, _, _>(c, name, args, false, values, |i, vrs, out| {
        i.read_strings(vrs, |k, s| out[k] = s.as_ptr())
    })
}

/// `fmi3SetString`, all or nothing, each string read at most one byte past the limit.
///
/// # Safety
/// Arrays of at least `nvr` elements, or null when `nvr` is 0.
pub unsafe fn set_strings<M: Model>(
    c: fmi3Instance,
    name: &str,
    args: Values<*const fmi3String>,
) -> fmi3Status {
    let values = |p, n| slice(p, n, "values");
    value_call::<M, _, _>(c, name, args, false, values, |i, vrs, pointers| {
        c_api::set_strings(i, vrs, pointers)
    })
}
