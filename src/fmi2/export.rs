//! [`export_fmi2!`](crate::export_fmi2): the C entry points of one FMU, each a single call into
//! [`abi`](super::abi).

/// Expands every FMI 2.0 common and Co-Simulation function for the model type `$model`, with
/// the exact C signatures of `fmi2Functions.h`. Use once, in the `cdylib` of one FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod fmi2_exports {
            use super::*;
            use $crate::fmi2::abi;
            use $crate::fmi2::ffi::*;
            use $crate::fmi2::state::Function;
            use $crate::fmu::Kind;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                abi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                abi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                logging_on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                abi::set_debug_logging::<M>(c, logging_on, n, categories)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: fmi2String,
                fmu_type: fmi2Type,
                guid: fmi2String,
                resource_location: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                abi::instantiate::<M>(
                    instance_name,
                    fmu_type,
                    guid,
                    resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                abi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start_time: fmi2Real,
                stop_time_defined: fmi2Boolean,
                stop_time: fmi2Real,
            ) -> fmi2Status {
                abi::setup_experiment::<M>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
            // The calls that take the instance alone.
            $crate::fmi_instance_calls! {
                fmi2Component => fmi2Status;
                fmi2EnterInitializationMode => enter_initialization_mode;
                fmi2ExitInitializationMode => exit_initialization_mode;
                fmi2Terminate => terminate;
                fmi2Reset => reset;
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                abi::get_values::<M, _>(c, Kind::Float64, vr, nvr, value, |x| x)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                abi::get_values::<M, _>(c, Kind::Int32, vr, nvr, value, |x| x as fmi2Integer)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                abi::get_values::<M, _>(c, Kind::Boolean, vr, nvr, value, |x| {
                    if x != 0.0 {
                        FMI2_TRUE
                    } else {
                        FMI2_FALSE
                    }
                })
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                abi::get_strings::<M>(c, vr, nvr, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                abi::set_values::<M, _>(c, Kind::Float64, vr, nvr, value, |x| x)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                abi::set_values::<M, _>(c, Kind::Int32, vr, nvr, value, |x| x as f64)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                abi::set_values::<M, _>(c, Kind::Boolean, vr, nvr, value, |x| {
                    if x != FMI2_FALSE {
                        1.0
                    } else {
                        0.0
                    }
                })
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                abi::set_strings::<M>(c, vr, nvr, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                abi::get_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
            ) -> fmi2Status {
                abi::set_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                abi::free_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                state: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                abi::serialized_fmu_state_size::<M>(c, state, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                abi::serialize_fmu_state::<M>(c, state, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                abi::deserialize_fmu_state::<M>(c, bytes, size, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknown: *const fmi2ValueReference,
                _n_unknown: usize,
                _known: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                abi::unsupported::<M>(
                    c,
                    Function::GetDirectionalDerivative,
                    "providesDirectionalDerivative = false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                abi::unsupported::<M>(
                    c,
                    Function::SetRealInputDerivatives,
                    "canInterpolateInputs = false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                abi::unsupported::<M>(
                    c,
                    Function::GetRealOutputDerivatives,
                    "maxOutputDerivativeOrder = 0",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                current: fmi2Real,
                step: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                abi::do_step::<M>(c, current, step, no_set_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                abi::unsupported::<M>(
                    c,
                    Function::CancelStep,
                    "steps run synchronously (canRunAsynchronuously = false)",
                )
            }
            // The status queries: which Function each is, its value type and its answer.
            $crate::fmi2_status_calls! {
                fmi2GetStatus(fmi2Status) => GetStatus, abi::status_answer::<M>;
                fmi2GetRealStatus(fmi2Real) => GetRealStatus, abi::real_status_answer::<M>;
                fmi2GetIntegerStatus(fmi2Integer) => GetIntegerStatus, |_, _| None;
                fmi2GetBooleanStatus(fmi2Boolean) => GetBooleanStatus, abi::boolean_status_answer::<M>;
                fmi2GetStringStatus(fmi2String) => GetStringStatus, |_, _| None;
            }
        }
    };
}

/// The `fmi2Get<Type>Status` functions of [`export_fmi2!`](crate::export_fmi2) as one table:
/// each row `fmi2Get<Type>Status(value type) => its Function, its answer;` expands to
/// `(instance, kind, *mut value) -> fmi2Status`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_status_calls {
    ($( $f:ident($t:ty) => $function:ident, $answer:expr; )*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $f(
                c: $crate::fmi2::ffi::fmi2Component,
                kind: $crate::fmi2::ffi::fmi2StatusKind,
                value: *mut $t,
            ) -> $crate::fmi2::ffi::fmi2Status {
                let function = $crate::fmi2::state::Function::$function;
                $crate::fmi2::abi::get_status::<M, _>(c, function, kind, value, $answer)
            }
        )*
    };
}
