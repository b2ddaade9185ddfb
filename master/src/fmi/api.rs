//! The FMI 2.0 and 3.0 functions a master calls, as tables of C function pointers looked up
//! once in the loaded binary, and the callbacks FMI 2.0 is given.

use std::ffi::{c_char, c_int, c_void};

use crate::description::Version;

extern "C" {
    pub(super) fn uav_master_fmi2_logger(
        environment: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

pub(super) extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc with any sizes is defined (NULL on failure).
    unsafe { libc::calloc(n, size) }
}

pub(super) extern "C" fn release(p: *mut c_void) {
    // SAFETY: p was allocated by `allocate` (or is NULL).
    unsafe { libc::free(p) }
}

type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

#[repr(C)]
pub(super) struct Fmi2Callbacks {
    pub(super) logger: Fmi2Logger,
    pub(super) allocate: extern "C" fn(usize, usize) -> *mut c_void,
    pub(super) free: extern "C" fn(*mut c_void),
    pub(super) step_finished: Option<extern "C" fn(*mut c_void, c_int)>,
    pub(super) environment: *mut c_void,
}

pub(super) type Component = *mut c_void;
pub(super) type Status = unsafe extern "C" fn(Component) -> c_int;

pub(super) struct Fmi2 {
    pub(super) instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2Callbacks,
        c_int,
        c_int,
    ) -> Component,
    pub(super) free_instance: unsafe extern "C" fn(Component),
    pub(super) setup_experiment:
        unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int,
    pub(super) enter_initialization_mode: Status,
    pub(super) exit_initialization_mode: Status,
    pub(super) terminate: Status,
    pub(super) reset: Status,
    pub(super) do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int,
    pub(super) get_real: unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int,
    pub(super) set_real: unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int,
    pub(super) get_integer: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    pub(super) set_integer:
        unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    pub(super) get_boolean: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    pub(super) set_boolean:
        unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    pub(super) get_string:
        unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char) -> c_int,
    pub(super) set_string:
        unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char) -> c_int,
}

type Fmi3Logger = extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

pub(super) struct Fmi3 {
    pub(super) instantiate: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const u32,
        usize,
        *mut c_void,
        Option<Fmi3Logger>,
        *const c_void,
    ) -> Component,
    pub(super) free_instance: unsafe extern "C" fn(Component),
    pub(super) enter_initialization_mode:
        unsafe extern "C" fn(Component, bool, f64, f64, bool, f64) -> c_int,
    pub(super) exit_initialization_mode: Status,
    pub(super) terminate: Status,
    pub(super) reset: Status,
    pub(super) do_step: unsafe extern "C" fn(
        Component,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int,
    pub(super) get_float64:
        unsafe extern "C" fn(Component, *const u32, usize, *mut f64, usize) -> c_int,
    pub(super) set_float64:
        unsafe extern "C" fn(Component, *const u32, usize, *const f64, usize) -> c_int,
    pub(super) get_int32:
        unsafe extern "C" fn(Component, *const u32, usize, *mut i32, usize) -> c_int,
    pub(super) set_int32:
        unsafe extern "C" fn(Component, *const u32, usize, *const i32, usize) -> c_int,
    pub(super) get_boolean:
        unsafe extern "C" fn(Component, *const u32, usize, *mut bool, usize) -> c_int,
    pub(super) set_boolean:
        unsafe extern "C" fn(Component, *const u32, usize, *const bool, usize) -> c_int,
    pub(super) get_string:
        unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char, usize) -> c_int,
    pub(super) set_string:
        unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char, usize) -> c_int,
}

pub(super) enum Api {
    V2(Box<Fmi2>),
    V3(Box<Fmi3>),
}

macro_rules! symbol {
    ($lib:expr, $name:literal) => {
        // SAFETY: the FMI standard fixes the signature of each function; the pointer stays
        // valid while the library (kept in the Unit) is loaded.
        *unsafe { $lib.get(concat!($name, "\0").as_bytes()) }
            .map_err(|e| format!("the binary does not export {}: {e}", $name))?
    };
}

impl Api {
    /// Looks up every function of `version` that the master calls.
    pub(super) fn resolve(library: &libloading::Library, version: Version) -> Result<Self, String> {
        Ok(match version {
            Version::Fmi2 => Api::V2(Box::new(Fmi2 {
                instantiate: symbol!(library, "fmi2Instantiate"),
                free_instance: symbol!(library, "fmi2FreeInstance"),
                setup_experiment: symbol!(library, "fmi2SetupExperiment"),
                enter_initialization_mode: symbol!(library, "fmi2EnterInitializationMode"),
                exit_initialization_mode: symbol!(library, "fmi2ExitInitializationMode"),
                terminate: symbol!(library, "fmi2Terminate"),
                reset: symbol!(library, "fmi2Reset"),
                do_step: symbol!(library, "fmi2DoStep"),
                get_real: symbol!(library, "fmi2GetReal"),
                set_real: symbol!(library, "fmi2SetReal"),
                get_integer: symbol!(library, "fmi2GetInteger"),
                set_integer: symbol!(library, "fmi2SetInteger"),
                get_boolean: symbol!(library, "fmi2GetBoolean"),
                set_boolean: symbol!(library, "fmi2SetBoolean"),
                get_string: symbol!(library, "fmi2GetString"),
                set_string: symbol!(library, "fmi2SetString"),
            })),
            Version::Fmi3 => Api::V3(Box::new(Fmi3 {
                instantiate: symbol!(library, "fmi3InstantiateCoSimulation"),
                free_instance: symbol!(library, "fmi3FreeInstance"),
                enter_initialization_mode: symbol!(library, "fmi3EnterInitializationMode"),
                exit_initialization_mode: symbol!(library, "fmi3ExitInitializationMode"),
                terminate: symbol!(library, "fmi3Terminate"),
                reset: symbol!(library, "fmi3Reset"),
                do_step: symbol!(library, "fmi3DoStep"),
                get_float64: symbol!(library, "fmi3GetFloat64"),
                set_float64: symbol!(library, "fmi3SetFloat64"),
                get_int32: symbol!(library, "fmi3GetInt32"),
                set_int32: symbol!(library, "fmi3SetInt32"),
                get_boolean: symbol!(library, "fmi3GetBoolean"),
                set_boolean: symbol!(library, "fmi3SetBoolean"),
                get_string: symbol!(library, "fmi3GetString"),
                set_string: symbol!(library, "fmi3SetString"),
            })),
        })
    }
}
