//! FMU states held in memory (`GetFMUstate`): a boxed copy of the instance core behind an opaque
//! pointer, tagged so that a pointer that is not one of ours, or belongs to another FMU, is
//! refused before its layout is trusted.

use std::ffi::c_void;

use super::core::Core;
use super::model::Model;

const SNAPSHOT_MAGIC: u64 = u64::from_le_bytes(*b"FMISNAP\0");

#[repr(C)]
pub struct Snapshot<M: Model> {
    magic: u64,
    /// [`owner_tag`] of the FMU that made it: both FMUs share `SNAPSHOT_MAGIC`, and a state of
    /// one handed to the other must be refused, not read with the wrong layout.
    owner: u64,
    pub core: Core<M>,
}

/// Identifies the FMU a snapshot belongs to: the layer's hash of its GUID (which covers the
/// model identifier and every variable).
fn owner_tag<M: Model>() -> u64 {
    super::hash::fnv1a_128(M::guid().as_bytes()) as u64
}

/// Puts `core` into `*state`: into the snapshot it already points to, if that is one of ours
/// (the standard lets a master pass a previous state to be overwritten), else a new one.
///
/// # Safety
/// `state` points to a writable pointer that is null or any value a master passed.
pub unsafe fn store<M: Model>(state: *mut *mut c_void, core: Core<M>) {
    if get::<M>(*state, "").is_ok() {
        (*(*state as *mut Snapshot<M>)).core = core;
    } else {
        let snapshot = Snapshot {
            magic: SNAPSHOT_MAGIC,
            owner: owner_tag::<M>(),
            core,
        };
        *state = Box::into_raw(Box::new(snapshot)) as *mut c_void;
    }
}

/// The snapshot behind `state`, if it is one of this FMU's; `what` is the version's name of
/// the argument in messages (`FMUstate`, `FMUState`).
///
/// # Safety
/// `state` is null or points to at least 16 readable bytes.
pub unsafe fn get<'a, M: Model>(state: *mut c_void, what: &str) -> Result<&'a Snapshot<M>, String> {
    let s = state as *const Snapshot<M>;
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // Read as plain u64 fields first: only when both match is the rest of the layout known.
    let header = state as *const u64;
    if *header != SNAPSHOT_MAGIC || *header.add(1) != owner_tag::<M>() {
        return Err(format!(
            "{what} was not created by this FMU or was already freed"
        ));
    }
    Ok(&*s)
}

/// Frees the snapshot behind `*state` and nulls the pointer (a null state is fine).
///
/// # Safety
/// `state` null or pointing to a pointer as for [`get`].
pub unsafe fn free<M: Model>(state: *mut *mut c_void, what: &str) -> Result<(), String> {
    if state.is_null() || (*state).is_null() {
        return Ok(());
    }
    get::<M>(*state, what)?;
    let snapshot = *state as *mut Snapshot<M>;
    // Cleared in place, before the memory is released, so that a stale copy of the handle is
    // refused (best effort, as for instances).
    (*snapshot).magic = 0;
    drop(Box::from_raw(snapshot));
    *state = std::ptr::null_mut();
    Ok(())
}
