//! The generic bodies of the exported FMI 3.0 functions: resolve the instance, check the call
//! sequence ([`state`](super::state)) and the C arguments, then delegate to the
//! version-independent [`Instance`]. Each `extern "C"` function of
//! [`export_fmi3!`](crate::export_fmi3) is one call into this module.

use std::ffi::{c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::ptr;

use super::ffi::*;
use super::state::Function;
use super::values::time_reference;
use crate::fmu::c_api::{self, c_str, slice, slice_mut};
use crate::fmu::instance::{Api, Emit, Logger, Outcome};
use crate::fmu::variables::Causality;
use crate::fmu::{Instance, Model};

/// The core's messages in FMI 3.0's words, which are the core's own (`Float64`, `Int32`).
pub const API: Api = Api::FMI3;

/// The FMI 3.0 logger: environment, status, category, message (no format string).
unsafe fn emit(logger: &Logger, _name: &CStr, status: fmi3Status, category: &str, message: &str) {
    // SAFETY: `callback` was stored from a non-null `fmi3LogMessageCallback` by `logger_of`.
    let f: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String) =
        std::mem::transmute(logger.callback);
    let (category, message) = c_api::log_strings(category, message);
    f(
        logger.environment,
        status,
        category.as_ptr(),
        message.as_ptr(),
    )
}

fn logger_of(callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment) -> Logger {
    match callback {
        Some(f) => Logger {
            callback: f as *const c_void,
            environment,
            emit: Some(emit as Emit),
        },
        None => Logger::NONE,
    }
}

/// Resolves an instance handle, checks the call sequence, runs `body` with unwinding caught,
/// logs a failure and updates the state: `fmi3Error` enters `Error`, a panic enters `Fatal`.
///
/// # Safety
/// `c` must be null or a handle returned by `instantiate_co_simulation::<M>` and not yet freed.
pub(super) unsafe fn call<M: Model>(
    c: fmi3Instance,
    function: Function,
    name: &str,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi3Status {
    let Some(instance) = c_api::resolve::<M>(c) else {
        return fmi3Status::Error;
    };
    instance.run_checked(name, |state| function.is_allowed_in(state), body)
}

// ---- the generic bodies behind the exported symbols ----

pub fn get_version() -> fmi3String {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: the instantiation token is checked like the FMI 2.0 GUID;
/// event mode, early return and intermediate variables are refused (the model description
/// declares none of them).
///
/// # Safety
/// Pointers as in FMI 3.0.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let logger = logger_of(log_message, environment);
        let refuse = |name: &CStr, message: String| {
            logger.log(
                name,
                fmi3Status::Error,
                "logStatusError",
                &format!("fmi3InstantiateCoSimulation: {message}"),
            );
            ptr::null_mut()
        };
        let name = match c_api::instance_name(instance_name) {
            Ok(n) => n,
            Err((n, message)) => return refuse(n, message),
        };
        let expected =
            match c_api::check_token::<M>("instantiationToken", c_str(instantiation_token)) {
                Ok(token) => token,
                Err(message) => return refuse(name, message),
            };
        if event_mode_used {
            return refuse(
                name,
                "eventModeUsed = true, but this FMU has no event mode (hasEventMode=\"false\")"
                    .into(),
            );
        }
        if early_return_allowed {
            // Allowed by the standard and harmless: this FMU never returns early.
        }
        if n_required_intermediate > 0 {
            return refuse(
                name,
                "requiredIntermediateVariables given, but this FMU provides no intermediate \
                 update"
                    .into(),
            );
        }
        if let Err(message) = c_api::check_declaration::<M>() {
            return refuse(name, message);
        }
        // FMI 3.0 passes a plain path (with a trailing separator), not a URI.
        let resources = c_str(resource_path)
            .and_then(|l| l.to_str().ok())
            .filter(|p| !p.is_empty())
            .map(PathBuf::from);
        let instance = Instance::<M>::new(name, logger, API, logging_on, expected, resources);
        instance.log_call(|| format!("fmi3InstantiateCoSimulation({})", name.to_string_lossy()));
        c_api::into_handle(instance)
    }));
    result.unwrap_or(ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: refused (NULL), the
/// reason logged when the master gave a logger.
///
/// # Safety
/// Pointers as in FMI 3.0.
pub unsafe fn instantiate_other<M: Model>(
    interface: &str,
    instance_name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = c_str(instance_name).unwrap_or(c"");
        logger_of(log_message, environment).log(
            name,
            fmi3Status::Error,
            "logStatusError",
            &format!(
                "fmi3Instantiate{interface}: {} is a Co-Simulation FMU only",
                M::MODEL_IDENTIFIER
            ),
        );
    }));
    ptr::null_mut()
}

/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    let mut free = false;
    call::<M>(c, Function::FreeInstance, "FreeInstance", |i| {
        i.log_call(|| "fmi3FreeInstance".into());
        free = true;
        Ok(fmi3Status::OK)
    });
    if free {
        c_api::free_handle::<M>(c);
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call::<M>(c, Function::SetDebugLogging, "SetDebugLogging", |i| {
        let names = slice(categories, n_categories, "categories")?;
        c_api::set_debug_logging(i, logging_on, names)
    })
}

/// `fmi3EnterInitializationMode`: FMI 2.0's setup and enter in one call.
///
/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    call::<M>(
        c,
        Function::EnterInitializationMode,
        "EnterInitializationMode",
        |i| {
            i.log_call(|| format!("fmi3EnterInitializationMode(startTime = {start_time})"));
            i.setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
            i.enter_initialization_mode()
        },
    )
}

/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(
        c,
        Function::ExitInitializationMode,
        "ExitInitializationMode",
        |i| i.exit_initialization_mode(),
    )
}

/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Function::Terminate, "Terminate", |i| i.terminate())
}

/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Function::Reset, "Reset", |i| i.reset())
}

fn output_dependencies<M: Model>(vr: fmi3ValueReference) -> Result<&'static [u32], String> {
    if vr == time_reference::<M>() {
        return Ok(&[]); // the independent variable depends on nothing
    }
    match M::VARIABLES.get(vr as usize) {
        None => Err(Api::FMI3.unknown_reference(vr, M::MODEL_IDENTIFIER, M::VARIABLES.len())),
        Some(v) if v.causality == Causality::Output => Ok(v.depends_on),
        Some(_) => Ok(&[]),
    }
}

/// `fmi3GetNumberOfVariableDependencies`: the declared direct dependencies of an output.
///
/// # Safety
/// `n` writable.
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    call::<M>(
        c,
        Function::GetNumberOfVariableDependencies,
        "GetNumberOfVariableDependencies",
        |_| {
            if n.is_null() {
                return Err("nDependencies is NULL".into());
            }
            *n = output_dependencies::<M>(vr)?.len();
            Ok(fmi3Status::OK)
        },
    )
}

/// `fmi3GetVariableDependencies`: each dependency is `dependent` on a scalar input.
///
/// # Safety
/// Arrays of at least `n` elements.
pub unsafe fn get_variable_dependencies<M: Model>(
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    call::<M>(
        c,
        Function::GetVariableDependencies,
        "GetVariableDependencies",
        |_| {
            let deps = output_dependencies::<M>(dependent)?;
            if n != deps.len() {
                return Err(format!(
                    "nDependencies = {n}, but valueReference {dependent} has {}",
                    deps.len()
                ));
            }
            let a = slice_mut(element_indices_of_dependent, n, "elementIndicesOfDependent")?;
            let b = slice_mut(independents, n, "independents")?;
            let c = slice_mut(
                element_indices_of_independents,
                n,
                "elementIndicesOfIndependents",
            )?;
            let d = slice_mut(kinds, n, "dependencyKinds")?;
            for (k, &vr) in deps.iter().enumerate() {
                a[k] = 0;
                b[k] = vr;
                c[k] = 0;
                d[k] = FMI3_DEPENDENT;
            }
            Ok(fmi3Status::OK)
        },
    )
}

/// # Safety
/// `state` points to a writable `fmi3FMUState`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    call::<M>(c, Function::GetFMUState, "GetFMUState", |i| {
        c_api::get_fmu_state(i, state)
    })
}

/// # Safety
/// `state` as returned by `get_fmu_state::<M>`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    call::<M>(c, Function::SetFMUState, "SetFMUState", |i| {
        c_api::set_fmu_state(i, state)
    })
}

/// # Safety
/// `state` points to an `fmi3FMUState` returned by `get_fmu_state::<M>`, or to null.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    call::<M>(c, Function::FreeFMUState, "FreeFMUState", |i| {
        c_api::free_fmu_state(i, state)
    })
}

/// # Safety
/// `state` as returned by `get_fmu_state::<M>`; `size` writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    call::<M>(
        c,
        Function::SerializedFMUStateSize,
        "SerializedFMUStateSize",
        |i| c_api::serialized_fmu_state_size(i, state, size),
    )
}

/// # Safety
/// `state` as returned by `get_fmu_state::<M>`; `bytes` writable for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    call::<M>(c, Function::SerializeFMUState, "SerializeFMUState", |i| {
        c_api::serialize_fmu_state(i, state, bytes, size)
    })
}

/// # Safety
/// `bytes` readable for `size` bytes; `state` writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    call::<M>(
        c,
        Function::DeserializeFMUState,
        "DeserializeFMUState",
        |i| c_api::deserialize_fmu_state(i, bytes, size, state),
    )
}

/// `fmi3DoStep`: the whole step or nothing (a failed step is rolled back); never returns early
/// and never asks for event handling.
///
/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`; the four out-pointers writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    current: fmi3Float64,
    step: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(c, Function::DoStep, "DoStep", |i| {
        i.log_call(|| format!("fmi3DoStep(t = {current}, h = {step})"));
        for (p, what) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if p.is_null() {
                return Err(format!("{what} is NULL"));
            }
        }
        if last_successful_time.is_null() {
            return Err("lastSuccessfulTime is NULL".into());
        }
        let status = i.do_step(current, step);
        *event_handling_needed = false;
        *terminate_simulation = false;
        *early_return = false;
        *last_successful_time = i.time();
        status
    })
}

/// A function this Co-Simulation unit without events does not provide.
///
/// # Safety
/// `c` as returned by `instantiate_co_simulation::<M>`, or null.
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    call::<M>(c, Function::Unsupported, name, |_| {
        Err(format!("not supported: {why}"))
    })
}
