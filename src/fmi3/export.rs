//! [`export_fmi3!`](crate::export_fmi3): the FMI 3.0 C entry points of one FMU, each a single call
//! into [`abi`](super::abi).

/// Expands every function of `fmi3Functions.h` for the model type `$model`, with the exact C
/// signatures. Co-Simulation functions have bodies; those of Model Exchange, Scheduled
/// Execution, event mode, clocks, configuration mode and derivatives return `fmi3Error` with a
/// message (or NULL for the other instantiate functions). Use once per `cdylib`, beside
/// `export_fmi2!`: the symbol sets do not overlap.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod fmi3_exports {
            use super::*;
            use $crate::fmi3::abi;
            use $crate::fmi3::ffi::*;
            use $crate::fmu::Kind;
            type M = $model;
            const NO_EVENTS: &str =
                "a Co-Simulation FMU without event mode (hasEventMode=\"false\")";
            const NO_CLOCKS: &str = "this FMU has no clocks";

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> fmi3String {
                abi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                logging_on: fmi3Boolean,
                n: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                abi::set_debug_logging::<M>(c, logging_on, n, categories)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: fmi3String,
                _token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                _logging_on: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                abi::instantiate_other::<M>(
                    "ModelExchange",
                    instance_name,
                    environment,
                    log_message,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: fmi3String,
                token: fmi3String,
                resource_path: fmi3String,
                visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                required: *const fmi3ValueReference,
                n_required: usize,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                intermediate_update: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                abi::instantiate_co_simulation::<M>(
                    instance_name,
                    token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required,
                    n_required,
                    environment,
                    log_message,
                    intermediate_update,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instance_name: fmi3String,
                _token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                _logging_on: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                abi::instantiate_other::<M>(
                    "ScheduledExecution",
                    instance_name,
                    environment,
                    log_message,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                abi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tolerance_defined: fmi3Boolean,
                tolerance: fmi3Float64,
                start_time: fmi3Float64,
                stop_time_defined: fmi3Boolean,
                stop_time: fmi3Float64,
            ) -> fmi3Status {
                abi::enter_initialization_mode::<M>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
            $crate::fmi3_values! {
                fmi3GetFloat64(*mut fmi3Float64) => get_values::<M, _>(Kind::Float64, |x| x);
                fmi3GetInt32(*mut fmi3Int32) => get_values::<M, _>(Kind::Int32, |x| x as fmi3Int32);
                fmi3GetBoolean(*mut fmi3Boolean) => get_values::<M, _>(Kind::Boolean, |x| x != 0.0);
                fmi3GetString(*mut fmi3String) => get_strings::<M>();
                fmi3SetFloat64(*const fmi3Float64) => set_values::<M, _>(Kind::Float64, |x: fmi3Float64| x);
                fmi3SetInt32(*const fmi3Int32) => set_values::<M, _>(Kind::Int32, |x: fmi3Int32| x as f64);
                // Read as bytes: a C `bool` array from a careless master may hold 2 or 255,
                // which a Rust `bool` must never (any nonzero byte is true, as in C).
                fmi3SetBoolean(*const u8) => set_values::<M, _>(Kind::Boolean, |x: u8| if x != 0 { 1.0 } else { 0.0 });
                fmi3SetString(*const fmi3String) => set_strings::<M>();
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance,
                vr: fmi3ValueReference,
                n: *mut usize,
            ) -> fmi3Status {
                abi::get_number_of_variable_dependencies::<M>(c, vr, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                dependent: fmi3ValueReference,
                element_indices_of_dependent: *mut usize,
                independents: *mut fmi3ValueReference,
                element_indices_of_independents: *mut usize,
                kinds: *mut fmi3DependencyKind,
                n: usize,
            ) -> fmi3Status {
                abi::get_variable_dependencies::<M>(
                    c,
                    dependent,
                    element_indices_of_dependent,
                    independents,
                    element_indices_of_independents,
                    kinds,
                    n,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: fmi3Instance,
                state: *mut fmi3FMUState,
            ) -> fmi3Status {
                abi::get_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: fmi3Instance,
                state: fmi3FMUState,
            ) -> fmi3Status {
                abi::set_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: fmi3Instance,
                state: *mut fmi3FMUState,
            ) -> fmi3Status {
                abi::free_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                state: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                abi::serialized_fmu_state_size::<M>(c, state, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                state: fmi3FMUState,
                bytes: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                abi::serialize_fmu_state::<M>(c, state, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                bytes: *const fmi3Byte,
                size: usize,
                state: *mut fmi3FMUState,
            ) -> fmi3Status {
                abi::deserialize_fmu_state::<M>(c, bytes, size, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                current: fmi3Float64,
                step: fmi3Float64,
                no_set_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean,
                terminate_simulation: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean,
                last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                abi::do_step::<M>(
                    c,
                    current,
                    step,
                    no_set_prior,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
            }
            // The calls that take the instance alone.
            $crate::fmi_instance_calls! {
                fmi3Instance => fmi3Status;
                fmi3ExitInitializationMode => exit_initialization_mode;
                fmi3Terminate => terminate;
                fmi3Reset => reset;
            }
            $crate::fmi3_refusals! {
                M;
                // Types this FMU does not declare: refused naming the variable's type.
                wrong_type {
                fmi3GetFloat32(c, vr, nvr, _values: *mut fmi3Float32, _n_values: usize) => "Float32";
                fmi3SetFloat32(c, vr, nvr, _values: *const fmi3Float32, _n_values: usize) => "Float32";
                fmi3GetInt8(c, vr, nvr, _values: *mut fmi3Int8, _n_values: usize) => "Int8";
                fmi3SetInt8(c, vr, nvr, _values: *const fmi3Int8, _n_values: usize) => "Int8";
                fmi3GetUInt8(c, vr, nvr, _values: *mut fmi3UInt8, _n_values: usize) => "UInt8";
                fmi3SetUInt8(c, vr, nvr, _values: *const fmi3UInt8, _n_values: usize) => "UInt8";
                fmi3GetInt16(c, vr, nvr, _values: *mut fmi3Int16, _n_values: usize) => "Int16";
                fmi3SetInt16(c, vr, nvr, _values: *const fmi3Int16, _n_values: usize) => "Int16";
                fmi3GetUInt16(c, vr, nvr, _values: *mut fmi3UInt16, _n_values: usize) => "UInt16";
                fmi3SetUInt16(c, vr, nvr, _values: *const fmi3UInt16, _n_values: usize) => "UInt16";
                fmi3GetUInt32(c, vr, nvr, _values: *mut fmi3UInt32, _n_values: usize) => "UInt32";
                fmi3SetUInt32(c, vr, nvr, _values: *const fmi3UInt32, _n_values: usize) => "UInt32";
                fmi3GetInt64(c, vr, nvr, _values: *mut fmi3Int64, _n_values: usize) => "Int64";
                fmi3SetInt64(c, vr, nvr, _values: *const fmi3Int64, _n_values: usize) => "Int64";
                fmi3GetUInt64(c, vr, nvr, _values: *mut fmi3UInt64, _n_values: usize) => "UInt64";
                fmi3SetUInt64(c, vr, nvr, _values: *const fmi3UInt64, _n_values: usize) => "UInt64";
                fmi3GetBinary(
                    c, vr, nvr,
                    _sizes: *mut usize,
                    _values: *mut fmi3Binary,
                    _n_values: usize,
                ) => "Binary";
                fmi3SetBinary(
                    c, vr, nvr,
                    _sizes: *const usize,
                    _values: *const fmi3Binary,
                    _n_values: usize,
                ) => "Binary";
                fmi3GetClock(c, vr, nvr, _values: *mut fmi3Clock) => "Clock";
                fmi3SetClock(c, vr, nvr, _values: *const fmi3Clock) => "Clock";
                }
                // Interface types and modes it does not provide: refused naming why.
                unsupported {
                fmi3EnterEventMode(c) => NO_EVENTS;
                fmi3EnterConfigurationMode(c) => "this FMU has no structural parameters";
                fmi3ExitConfigurationMode(c) => "this FMU has no structural parameters";
                fmi3GetIntervalDecimal(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _intervals: *mut fmi3Float64,
                    _qualifiers: *mut fmi3IntervalQualifier,
                ) => NO_CLOCKS;
                fmi3GetIntervalFraction(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _counters: *mut fmi3UInt64,
                    _resolutions: *mut fmi3UInt64,
                    _qualifiers: *mut fmi3IntervalQualifier,
                ) => NO_CLOCKS;
                fmi3GetShiftDecimal(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _shifts: *mut fmi3Float64,
                ) => NO_CLOCKS;
                fmi3GetShiftFraction(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _counters: *mut fmi3UInt64,
                    _resolutions: *mut fmi3UInt64,
                ) => NO_CLOCKS;
                fmi3SetIntervalDecimal(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _intervals: *const fmi3Float64,
                ) => NO_CLOCKS;
                fmi3SetIntervalFraction(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _counters: *const fmi3UInt64,
                    _resolutions: *const fmi3UInt64,
                ) => NO_CLOCKS;
                fmi3SetShiftDecimal(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _shifts: *const fmi3Float64,
                ) => NO_CLOCKS;
                fmi3SetShiftFraction(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _counters: *const fmi3UInt64,
                    _resolutions: *const fmi3UInt64,
                ) => NO_CLOCKS;
                fmi3EvaluateDiscreteStates(c) => NO_EVENTS;
                fmi3UpdateDiscreteStates(
                    c,
                    _discrete_states_need_update: *mut fmi3Boolean,
                    _terminate_simulation: *mut fmi3Boolean,
                    _nominals_changed: *mut fmi3Boolean,
                    _values_changed: *mut fmi3Boolean,
                    _next_event_time_defined: *mut fmi3Boolean,
                    _next_event_time: *mut fmi3Float64,
                ) => NO_EVENTS;
                fmi3EnterContinuousTimeMode(c) => "Model Exchange is not provided";
                fmi3CompletedIntegratorStep(
                    c,
                    _no_set_prior: fmi3Boolean,
                    _enter_event_mode: *mut fmi3Boolean,
                    _terminate_simulation: *mut fmi3Boolean,
                ) => "Model Exchange is not provided";
                fmi3SetTime(c, _time: fmi3Float64) => "Model Exchange is not provided";
                fmi3SetContinuousStates(
                    c,
                    _x: *const fmi3Float64,
                    _nx: usize,
                ) => "Model Exchange is not provided";
                fmi3GetContinuousStateDerivatives(
                    c,
                    _derivatives: *mut fmi3Float64,
                    _nx: usize,
                ) => "Model Exchange is not provided";
                fmi3GetEventIndicators(
                    c,
                    _indicators: *mut fmi3Float64,
                    _n: usize,
                ) => "Model Exchange is not provided";
                fmi3GetContinuousStates(
                    c,
                    _x: *mut fmi3Float64,
                    _nx: usize,
                ) => "Model Exchange is not provided";
                fmi3GetNominalsOfContinuousStates(
                    c,
                    _nominals: *mut fmi3Float64,
                    _nx: usize,
                ) => "Model Exchange is not provided";
                fmi3GetNumberOfEventIndicators(c, _n: *mut usize) => "Model Exchange is not provided";
                fmi3GetNumberOfContinuousStates(c, _n: *mut usize) => "Model Exchange is not provided";
                fmi3EnterStepMode(
                    c,
                ) => "without event mode the FMU is in step mode after fmi3ExitInitializationMode";
                fmi3GetOutputDerivatives(
                    c,
                    _vr: *const fmi3ValueReference,
                    _nvr: usize,
                    _orders: *const fmi3Int32,
                    _values: *mut fmi3Float64,
                    _n_values: usize,
                ) => "maxOutputDerivativeOrder=\"0\"";
                fmi3ActivateModelPartition(
                    c,
                    _clock: fmi3ValueReference,
                    _activation_time: fmi3Float64,
                ) => "Scheduled Execution is not provided";
                }
                // The two derivatives, of one signature.
                derivatives {
                fmi3GetDirectionalDerivative => "providesDirectionalDerivatives=\"false\"";
                fmi3GetAdjointDerivative => "providesAdjointDerivatives=\"false\"";
                }
            }
        }
    };
}

/// The refusals of [`export_fmi3!`](crate::export_fmi3) as one table: each row is a C signature
/// and what the function answers. `wrong_type` rows (`fmi3Get<T>`/`fmi3Set<T>` of a type no
/// variable has) take the instance, the value references and their count first and refuse
/// naming the referenced variable's type; `unsupported` rows refuse with `not supported: why`,
/// and so do the `derivatives` rows (`fmi3GetDirectionalDerivative`'s signature, written once).
/// The function's name in the message is the C name without its `fmi3` prefix.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_refusals {
    (
        $M:ty;
        wrong_type { $( $wf:ident($wc:ident, $vr:ident, $nvr:ident $(, $wa:ident: $wt:ty)* $(,)?) => $wanted:literal; )* }
        unsupported { $( $uf:ident($uc:ident $(, $ua:ident: $ut:ty)* $(,)?) => $why:expr; )* }
        derivatives { $( $df:ident => $dwhy:expr; )* }
    ) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $wf(
                $wc: $crate::fmi3::ffi::fmi3Instance,
                $vr: *const $crate::fmi3::ffi::fmi3ValueReference,
                $nvr: usize,
                $($wa: $wt),*
            ) -> $crate::fmi3::ffi::fmi3Status {
                $crate::fmi3::values::wrong_type::<$M>($wc, &stringify!($wf)[4..], $wanted, $vr, $nvr)
            }
        )*
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $uf(
                $uc: $crate::fmi3::ffi::fmi3Instance,
                $($ua: $ut),*
            ) -> $crate::fmi3::ffi::fmi3Status {
                $crate::fmi3::abi::unsupported::<$M>($uc, &stringify!($uf)[4..], $why)
            }
        )*
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $df(
                c: $crate::fmi3::ffi::fmi3Instance,
                _unknowns: *const $crate::fmi3::ffi::fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const $crate::fmi3::ffi::fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const $crate::fmi3::ffi::fmi3Float64,
                _n_seed: usize,
                _sensitivity: *mut $crate::fmi3::ffi::fmi3Float64,
                _n_sensitivity: usize,
            ) -> $crate::fmi3::ffi::fmi3Status {
                $crate::fmi3::abi::unsupported::<$M>(c, &stringify!($df)[4..], $dwhy)
            }
        )*
    };
}

/// The value calls of [`export_fmi3!`](crate::export_fmi3) as one table: each row is
/// `fmi3Get<T>(values pointer) => function of fmi3::values::<generics>(arguments after the
/// call's name and its arrays)`, expanded to the C signature `(instance, valueReferences,
/// nValueReferences, values, nValues)`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_values {
    ($( $f:ident($p:ty) => $body:ident::<$($g:ty),*>($($extra:expr),*); )*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $f(
                c: $crate::fmi3::ffi::fmi3Instance,
                vr: *const $crate::fmi3::ffi::fmi3ValueReference,
                nvr: usize,
                values: $p,
                n_values: usize,
            ) -> $crate::fmi3::ffi::fmi3Status {
                let args = $crate::fmi3::values::Values { vr, nvr, values, n_values };
                $crate::fmi3::values::$body::<$($g),*>(c, &stringify!($f)[4..], args $(, $extra)*)
            }
        )*
    };
}
