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
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                abi::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(c, "EnterEventMode", NO_EVENTS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                abi::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                abi::reset::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3Float32,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetFloat32", "Float32", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3Float32,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetFloat32", "Float32", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *mut fmi3Float64,
                n_values: usize,
            ) -> fmi3Status {
                abi::get_values::<M, _>(
                    c,
                    "GetFloat64",
                    Kind::Float64,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x| x,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *const fmi3Float64,
                n_values: usize,
            ) -> fmi3Status {
                abi::set_values::<M, _>(
                    c,
                    "SetFloat64",
                    Kind::Float64,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x: fmi3Float64| x,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3Int8,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetInt8", "Int8", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3Int8,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetInt8", "Int8", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3UInt8,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetUInt8", "UInt8", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3UInt8,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetUInt8", "UInt8", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3Int16,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetInt16", "Int16", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3Int16,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetInt16", "Int16", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3UInt16,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetUInt16", "UInt16", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3UInt16,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetUInt16", "UInt16", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *mut fmi3Int32,
                n_values: usize,
            ) -> fmi3Status {
                abi::get_values::<M, _>(
                    c,
                    "GetInt32",
                    Kind::Int32,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x| x as fmi3Int32,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *const fmi3Int32,
                n_values: usize,
            ) -> fmi3Status {
                abi::set_values::<M, _>(
                    c,
                    "SetInt32",
                    Kind::Int32,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x: fmi3Int32| x as f64,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3UInt32,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetUInt32", "UInt32", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3UInt32,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetUInt32", "UInt32", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3Int64,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetInt64", "Int64", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3Int64,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetInt64", "Int64", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3UInt64,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetUInt64", "UInt64", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3UInt64,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetUInt64", "UInt64", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *mut fmi3Boolean,
                n_values: usize,
            ) -> fmi3Status {
                abi::get_values::<M, _>(
                    c,
                    "GetBoolean",
                    Kind::Boolean,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x| x != 0.0,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                // Read as bytes: a C `bool` array from a careless master may hold 2 or 255,
                // which a Rust `bool` must never (any nonzero byte is true, as in C).
                values: *const u8,
                n_values: usize,
            ) -> fmi3Status {
                abi::set_values::<M, _>(
                    c,
                    "SetBoolean",
                    Kind::Boolean,
                    abi::Values {
                        vr,
                        nvr,
                        values,
                        n_values,
                    },
                    |x: u8| if x != 0 { 1.0 } else { 0.0 },
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *mut fmi3String,
                n_values: usize,
            ) -> fmi3Status {
                abi::get_strings::<M>(c, vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                values: *const fmi3String,
                n_values: usize,
            ) -> fmi3Status {
                abi::set_strings::<M>(c, vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _sizes: *mut usize,
                _values: *mut fmi3Binary,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetBinary", "Binary", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _sizes: *const usize,
                _values: *const fmi3Binary,
                _n_values: usize,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetBinary", "Binary", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *mut fmi3Clock,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "GetClock", "Clock", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _values: *const fmi3Clock,
            ) -> fmi3Status {
                abi::wrong_type::<M>(c, "SetClock", "Clock", vr, nvr)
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
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const fmi3Float64,
                _n_seed: usize,
                _sensitivity: *mut fmi3Float64,
                _n_sensitivity: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetDirectionalDerivative",
                    "providesDirectionalDerivatives=\"false\"",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const fmi3Float64,
                _n_seed: usize,
                _sensitivity: *mut fmi3Float64,
                _n_sensitivity: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetAdjointDerivative",
                    "providesAdjointDerivatives=\"false\"",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "EnterConfigurationMode",
                    "this FMU has no structural parameters",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "ExitConfigurationMode",
                    "this FMU has no structural parameters",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _intervals: *mut fmi3Float64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetIntervalDecimal", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetIntervalFraction", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetShiftDecimal", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetShiftFraction", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _intervals: *const fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetIntervalDecimal", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetIntervalFraction", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _shifts: *const fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetShiftDecimal", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetShiftFraction", NO_CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(c, "EvaluateDiscreteStates", NO_EVENTS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                _discrete_states_need_update: *mut fmi3Boolean,
                _terminate_simulation: *mut fmi3Boolean,
                _nominals_changed: *mut fmi3Boolean,
                _values_changed: *mut fmi3Boolean,
                _next_event_time_defined: *mut fmi3Boolean,
                _next_event_time: *mut fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "UpdateDiscreteStates", NO_EVENTS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "EnterContinuousTimeMode",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: fmi3Instance,
                _no_set_prior: fmi3Boolean,
                _enter_event_mode: *mut fmi3Boolean,
                _terminate_simulation: *mut fmi3Boolean,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "CompletedIntegratorStep",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(
                c: fmi3Instance,
                _time: fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetTime", "Model Exchange is not provided")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: fmi3Instance,
                _x: *const fmi3Float64,
                _nx: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "SetContinuousStates", "Model Exchange is not provided")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: fmi3Instance,
                _derivatives: *mut fmi3Float64,
                _nx: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetContinuousStateDerivatives",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: fmi3Instance,
                _indicators: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetEventIndicators", "Model Exchange is not provided")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: fmi3Instance,
                _x: *mut fmi3Float64,
                _nx: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetContinuousStates", "Model Exchange is not provided")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: fmi3Instance,
                _nominals: *mut fmi3Float64,
                _nx: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetNominalsOfContinuousStates",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: fmi3Instance,
                _n: *mut usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetNumberOfEventIndicators",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: fmi3Instance,
                _n: *mut usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "GetNumberOfContinuousStates",
                    "Model Exchange is not provided",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "EnterStepMode",
                    "without event mode the FMU is in step mode after fmi3ExitInitializationMode",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _orders: *const fmi3Int32,
                _values: *mut fmi3Float64,
                _n_values: usize,
            ) -> fmi3Status {
                abi::unsupported::<M>(c, "GetOutputDerivatives", "maxOutputDerivativeOrder=\"0\"")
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
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance,
                _clock: fmi3ValueReference,
                _activation_time: fmi3Float64,
            ) -> fmi3Status {
                abi::unsupported::<M>(
                    c,
                    "ActivateModelPartition",
                    "Scheduled Execution is not provided",
                )
            }
        }
    };
}
