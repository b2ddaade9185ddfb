//! What the C bodies of both version shells share, free of any version's C types: C arrays and
//! strings turned into slices (NULL refused, naming the argument), the instance handle resolved
//! and freed, and the parts of the bodies that FMI 2.0 and 3.0 define alike (debug logging, the
//! all-or-nothing set, strings, FMU states, the instantiation checks). Each shell passes its own
//! argument names and spelling, so its messages stay its own; the call-sequence tables, the C
//! signatures and what only one version has stay in `fmi2::abi` / `fmi3::abi`.

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::core::check_settable;
use super::instance::{Instance, Outcome, INSTANCE_MAGIC};
use super::model::{Model, LOG_CATEGORIES};
use super::status::Status;
use super::variables::{check_table, Kind, MAX_STRING_BYTES};
use super::{serialize, snapshot};

/// A slice from a C array, refusing NULL when elements are expected.
///
/// # Safety
/// `p` null or valid for `n` reads, for `'a`.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&[]),
        (true, _) => Err(format!("{what} is NULL but {n} elements were requested")),
        (false, _) => Ok(std::slice::from_raw_parts(p, n)),
    }
}

/// [`slice`] for an output array.
///
/// # Safety
/// `p` null or valid for `n` writes, for `'a`, and not aliased.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&mut []),
        (true, _) => Err(format!("{what} is NULL but {n} elements were requested")),
        (false, _) => Ok(std::slice::from_raw_parts_mut(p, n)),
    }
}

/// A C string, None for NULL.
///
/// # Safety
/// `p` null or NUL-terminated.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    (!p.is_null()).then(|| CStr::from_ptr(p))
}

/// A C string of at most `limit` bytes, read no further than its NUL or one byte past the
/// limit; None for a NULL pointer (refused later, naming the variable).
///
/// # Safety
/// `p` null, or readable up to its NUL or `limit + 1` bytes, whichever comes first.
pub unsafe fn bounded_c_str<'a>(
    p: *const c_char,
    limit: usize,
) -> Result<Option<&'a CStr>, String> {
    if p.is_null() {
        return Ok(None);
    }
    for n in 0..=limit {
        if *p.add(n) == 0 {
            return Ok(Some(CStr::from_ptr(p)));
        }
    }
    Err(format!(
        "the string is longer than the limit of {limit} bytes"
    ))
}

/// The category and the message as C strings for a master's logger (a NUL inside the message
/// is shown as `\0`, never cuts it short).
pub fn log_strings(category: &str, message: &str) -> (CString, CString) {
    (
        CString::new(category).unwrap_or_default(),
        CString::new(message.replace('\0', "\\0")).unwrap_or_default(),
    )
}

/// The instance behind a handle; None for NULL or a handle that is not (any more) an instance
/// (best effort: the magic is cleared when an instance is freed).
///
/// # Safety
/// `c` null or a handle that an instantiate function of this `M` returned.
pub unsafe fn resolve<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let instance = &mut *(c as *mut Instance<M>);
    (instance.magic == INSTANCE_MAGIC).then_some(instance)
}

/// A new instance as the handle a master keeps.
pub fn into_handle<M: Model>(instance: Instance<M>) -> *mut c_void {
    Box::into_raw(Box::new(instance)) as *mut c_void
}

/// Frees the instance behind a handle that the free function's checked call accepted; the
/// magic is cleared first so that a stale copy of the handle is refused.
///
/// # Safety
/// `c` a live handle from [`into_handle`], not used again.
pub unsafe fn free_handle<M: Model>(c: *mut c_void) {
    let instance = c as *mut Instance<M>;
    (*instance).magic = 0;
    let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(instance))));
}

/// The instance name an instantiate function was given: `Err((name to log under, message))`
/// when it is NULL or empty.
///
/// # Safety
/// `p` null or NUL-terminated.
pub unsafe fn instance_name<'a>(p: *const c_char) -> Result<&'a CStr, (&'a CStr, String)> {
    match c_str(p) {
        None => Err((c"", "instanceName must not be NULL".into())),
        Some(n) if n.to_bytes().is_empty() => Err((n, "instanceName must not be empty".into())),
        Some(n) => Ok(n),
    }
}

/// Checks the GUID (FMI 2.0) / instantiation token (FMI 3.0), named `what`, against the
/// binary's; gives the binary's.
pub fn check_token<M: Model>(what: &str, given: Option<&CStr>) -> Result<String, String> {
    let expected = M::guid();
    match given.map(|g| g.to_string_lossy()) {
        Some(g) if g == expected => Ok(expected),
        got => Err(format!(
            "{what} {} does not match this binary's {expected}: modelDescription.xml \
             and the shared library come from different builds",
            got.as_deref().unwrap_or("(NULL)")
        )),
    }
}

/// Refuses to instantiate a model whose declaration the layer cannot serve.
pub fn check_declaration<M: Model>() -> Result<(), String> {
    check_table(M::VARIABLES).map_err(|e| {
        format!(
            "{} declares its variables wrongly: {e}",
            M::MODEL_IDENTIFIER
        )
    })
}

/// `SetDebugLogging`: no names switches every category; names switch those.
///
/// # Safety
/// Each pointer in `names` null or NUL-terminated.
pub unsafe fn set_debug_logging<M: Model>(
    i: &mut Instance<M>,
    on: bool,
    names: &[*const c_char],
) -> Outcome {
    i.logging_on = on || i.logging_on;
    if names.is_empty() {
        i.categories = [on; LOG_CATEGORIES.len()];
        i.logging_on = on;
    }
    for &p in names {
        let name = c_str(p).ok_or("a category name is NULL")?.to_string_lossy();
        let index = LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == name)
            .ok_or_else(|| format!("unknown log category {name:?}"))?;
        i.categories[index] = on;
    }
    Ok(Status::OK)
}

/// Writes C values of `kind`, all or nothing. Converted on the stack in chunks: no allocation
/// on the per-step path; a refusal in a later chunk undoes the earlier ones.
pub fn set_converted<M: Model, T: Copy>(
    i: &mut Instance<M>,
    kind: Kind,
    vrs: &[u32],
    values: &[T],
    convert: impl Fn(T) -> f64,
) -> Outcome {
    let mut buffer = [0.0; 32];
    let outputs_current = i.core.outputs_current;
    i.rollback_values.0.copy_from_slice(&i.core.values.0);
    for (vr_chunk, value_chunk) in vrs.chunks(32).zip(values.chunks(32)) {
        for (b, &v) in buffer.iter_mut().zip(value_chunk) {
            *b = convert(v);
        }
        if let Err(e) = i.set(kind, vr_chunk, &buffer[..vr_chunk.len()]) {
            i.core.values.0.copy_from_slice(&i.rollback_values.0);
            i.core.outputs_current = outputs_current;
            return Err(e);
        }
    }
    Ok(Status::OK)
}

/// `SetString`, all or nothing. References are checked before any pointer is read, and each
/// string is read at most one byte past the limit, so a wild pointer for a refused variable is
/// never followed. Strings are parameters: copying them is the only allocation, before the
/// first step.
///
/// # Safety
/// Each pointer null or readable as for [`bounded_c_str`].
pub unsafe fn set_strings<M: Model>(
    i: &mut Instance<M>,
    vrs: &[u32],
    pointers: &[*const c_char],
) -> Outcome {
    i.check_references(Kind::String, vrs)?;
    let mut strings = Vec::with_capacity(vrs.len());
    for (&r, &p) in vrs.iter().zip(pointers) {
        let var = &M::VARIABLES[r as usize];
        check_settable(var, r, i.core.state)?;
        strings.push(
            bounded_c_str(p, MAX_STRING_BYTES)
                .map_err(|e| format!("{} (valueReference {r}) refused: {e}", var.name))?,
        );
    }
    i.set_strings(vrs, &strings)
}

/// `GetFMUState`: the instance core copied into `*state`. Messages spell the state as the
/// instance's version does (`FMUstate`, `FMUState`), here and below.
///
/// # Safety
/// `state` null or writable.
pub unsafe fn get_fmu_state<M: Model>(i: &Instance<M>, state: *mut *mut c_void) -> Outcome {
    if state.is_null() {
        return Err(format!("{} is NULL", i.spelling().fmu_state));
    }
    snapshot::store(state, i.core.clone());
    Ok(Status::OK)
}

/// `SetFMUState`: the instance core replaced by a snapshot of this FMU.
///
/// # Safety
/// `state` as for [`snapshot::get`].
pub unsafe fn set_fmu_state<M: Model>(i: &mut Instance<M>, state: *mut c_void) -> Outcome {
    i.core = snapshot::get::<M>(state, i.spelling().fmu_state)?
        .core
        .clone();
    Ok(Status::OK)
}

/// `FreeFMUState`.
///
/// # Safety
/// `state` as for [`snapshot::free`].
pub unsafe fn free_fmu_state<M: Model>(i: &Instance<M>, state: *mut *mut c_void) -> Outcome {
    snapshot::free::<M>(state, i.spelling().fmu_state)?;
    Ok(Status::OK)
}

/// `SerializedFMUStateSize`.
///
/// # Safety
/// `state` as for [`snapshot::get`]; `size` null or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    i: &Instance<M>,
    state: *mut c_void,
    size: *mut usize,
) -> Outcome {
    if size.is_null() {
        return Err("size is NULL".into());
    }
    let snapshot = snapshot::get::<M>(state, i.spelling().fmu_state)?;
    *size = serialize::encode(&i.guid, &snapshot.core)?.len();
    Ok(Status::OK)
}

/// `SerializeFMUState` into a buffer of `size` bytes.
///
/// # Safety
/// `state` as for [`snapshot::get`]; `bytes` null or writable for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    i: &Instance<M>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Outcome {
    let snapshot = snapshot::get::<M>(state, i.spelling().fmu_state)?;
    let encoded = serialize::encode(&i.guid, &snapshot.core)?;
    if size < encoded.len() {
        return Err(format!(
            "buffer of {size} bytes is too small: {} needed",
            encoded.len()
        ));
    }
    let out = slice_mut(bytes, encoded.len(), "serializedState")?;
    out.copy_from_slice(&encoded);
    Ok(Status::OK)
}

/// `DeserializeFMUState` into `*state`, messages in the instance's spelling of the types.
///
/// # Safety
/// `bytes` null or readable for `size` bytes; `state` null or writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    i: &Instance<M>,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Outcome {
    if state.is_null() {
        return Err(format!("{} is NULL", i.spelling().fmu_state));
    }
    let input = slice(bytes, size, "serializedState")?;
    let core = serialize::decode::<M>(&i.guid, input, i.spelling().type_name)?;
    snapshot::store(state, core);
    Ok(Status::OK)
}

/// The exported calls that take the instance alone, for either version's export macro
/// ([`export_fmi2!`](crate::export_fmi2), [`export_fmi3!`](crate::export_fmi3)): each row
/// `fmiXName => body;` becomes `fmiXName(instance) -> status`, a call of `abi::body::<M>`, with
/// `abi` and `M` as the export module names them.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi_instance_calls {
    ($instance:ty => $status:ty; $( $f:ident => $body:ident; )*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $f(c: $instance) -> $status {
                abi::$body::<M>(c)
            }
        )*
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::UavPlantFmu;

    #[test]
    fn fmu_state_messages_follow_the_instance_spelling() {
        // A standalone instance speaks FMI 3.0 (`FMUState`); fmi2/tests.rs checks `FMUstate`.
        let mut i = Instance::<UavPlantFmu>::standalone("spelling");
        let e = unsafe { set_fmu_state(&mut i, std::ptr::null_mut()) }.unwrap_err();
        assert_eq!(e, "FMUState is NULL");
        let mut not_a_state = [0u64; 4];
        let p = not_a_state.as_mut_ptr() as *mut c_void;
        let e = unsafe { set_fmu_state(&mut i, p) }.unwrap_err();
        assert_eq!(
            e,
            "FMUState was not created by this FMU or was already freed"
        );
        let e = unsafe { get_fmu_state(&i, std::ptr::null_mut()) }.unwrap_err();
        assert_eq!(e, "FMUState is NULL");
        let mut slot = p;
        let e = unsafe { free_fmu_state(&i, &mut slot) }.unwrap_err();
        assert!(e.starts_with("FMUState was not created"), "{e}");
    }

    #[test]
    fn null_arrays_are_refused_only_when_elements_are_expected() {
        let empty: Result<&[u32], String> = unsafe { slice(std::ptr::null(), 0, "vr") };
        assert_eq!(empty.unwrap().len(), 0);
        let e = unsafe { slice::<u32>(std::ptr::null(), 2, "valueReferences") }.unwrap_err();
        assert_eq!(e, "valueReferences is NULL but 2 elements were requested");
        let long = vec![b'x' as c_char; MAX_STRING_BYTES + 1];
        let e = unsafe { bounded_c_str(long.as_ptr(), MAX_STRING_BYTES) }.unwrap_err();
        assert!(e.contains("longer than the limit"), "{e}");
    }
}
