//! One FMU instance, version-independent: the operations of the standard (setup, initialization,
//! get/set with their checks, the step with rollback, FMU state serialization) on the instance
//! core, free of raw pointers and of any FMI version's C types. The version shells
//! (`fmi2::abi`, `fmi3::abi`) resolve handles, check the call sequence and convert arguments.

use std::ffi::{c_void, CStr, CString};
use std::path::PathBuf;

use super::core::{check_settable, Core};
use super::model::{Model, LOG_CATEGORIES};
use super::serialize;
use super::state::State;
use super::status::Status;
use super::variables::{Causality, Kind, Values};

/// Marks a live instance; cleared when it is freed so a dangling handle is caught (best effort).
pub(crate) const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"FMIINST\0");

/// A shell's function that calls the master's callback with its version's signature:
/// (logger, instance name, status, category, message).
pub type Emit = unsafe fn(&Logger, &CStr, Status, &str, &str);

/// How one FMI version spells what the core reports: the prefix of its function names and its
/// names of the value types. Each shell passes its own to [`Instance::new`] (`fmi2::abi::API`,
/// `fmi3::abi::API`), so the core's messages read in the caller's version.
#[derive(Debug, Clone, Copy)]
pub struct Api {
    /// `fmi2` or `fmi3`: the prefix of the function names in messages.
    pub prefix: &'static str,
    /// The version's name of a value type (FMI 2.0 says `Real` for [`Kind::Float64`]).
    pub type_name: fn(Kind) -> &'static str,
    /// The version's spelling of an FMU state in function and argument names (FMI 2.0
    /// `FMUstate`, FMI 3.0 `FMUState`).
    pub fmu_state: &'static str,
    /// The version declares the independent variable `time` after the model's own variables
    /// (FMI 3.0), so it has one value reference more than the model declares.
    pub declares_time: bool,
}

impl Api {
    /// The core's own spelling, FMI 3.0's: used by [`Instance::standalone`].
    pub const FMI3: Api = Api {
        prefix: "fmi3",
        type_name: Kind::name,
        fmu_state: "FMUState",
        declares_time: true,
    };

    /// The refusal of a value reference the model description does not declare, counting the
    /// variables as this version's model description lists them.
    pub fn unknown_reference(&self, vr: u32, model: &str, declared: usize) -> String {
        let n = declared + usize::from(self.declares_time);
        format!(
            "unknown valueReference {vr} ({model} has {n} variables: value references 0 to {})",
            n - 1
        )
    }
}

/// The master's logger as the shell found it: the callback and environment pointers, and the
/// shell's function that calls the callback with its version's signature.
#[derive(Clone, Copy)]
pub struct Logger {
    pub callback: *const c_void,
    pub environment: *mut c_void,
    /// Calls `callback`; `None`: nothing is logged.
    pub emit: Option<Emit>,
}

impl Logger {
    pub const NONE: Logger = Logger {
        callback: std::ptr::null(),
        environment: std::ptr::null_mut(),
        emit: None,
    };

    pub fn log(&self, instance_name: &CStr, status: Status, category: &str, message: &str) {
        if let (Some(emit), false) = (self.emit, self.callback.is_null()) {
            // SAFETY: `emit` was paired with `callback` by the shell that built this logger.
            unsafe { emit(self, instance_name, status, category, message) }
        }
    }
}

/// One FMU instance: everything is per instance, nothing global, so any number of instances of
/// any number of FMUs can run in one process and on several threads.
#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    name: CString,
    logger: Logger,
    /// The caller's FMI version: function prefix and type names in messages.
    api: Api,
    pub(crate) logging_on: bool,
    pub(crate) categories: [bool; LOG_CATEGORIES.len()],
    pub(crate) guid: String,
    /// The FMU's `resources/` folder, from `fmuResourceLocation` (None when the master gave
    /// none or not a `file:` URI).
    resources: Option<PathBuf>,
    pub(crate) core: Core<M>,
    /// Scratch copy of the values, so that a failed step can be undone without allocating.
    pub(crate) rollback_values: Values,
    /// The model as it was before the current step ([`Model::copy_to`] before each step; made
    /// at the first step), copied back if the step fails.
    rollback_model: Option<M>,
}

/// What an operation gives the shell: a status, or the message of an error.
pub type Outcome = Result<Status, String>;

impl<M: Model> Instance<M> {
    /// A new instance; its messages are spelled as `api` says.
    pub fn new(
        name: &CStr,
        logger: Logger,
        api: Api,
        logging_on: bool,
        guid: String,
        resources: Option<PathBuf>,
    ) -> Self {
        let core = Core::<M>::new();
        Instance {
            magic: INSTANCE_MAGIC,
            name: name.to_owned(),
            logger,
            api,
            logging_on,
            categories: [logging_on; LOG_CATEGORIES.len()],
            guid,
            resources,
            rollback_values: core.values.clone(),
            rollback_model: None,
            core,
        }
    }

    /// The instance in the state it was created, for tests and benchmarks that drive the layer
    /// from Rust rather than through the C ABI (messages in the core's FMI 3.0 spelling).
    pub fn standalone(name: &str) -> Self {
        let name = CString::new(name).unwrap_or_default();
        Self::new(&name, Logger::NONE, Api::FMI3, false, M::guid(), None)
    }

    /// [`Instance::standalone`] with a `resources/` folder, as `fmuResourceLocation` gives it.
    pub fn standalone_with_resources(name: &str, resources: Option<PathBuf>) -> Self {
        let mut instance = Self::standalone(name);
        instance.resources = resources;
        instance
    }

    fn category_enabled(&self, category: &str) -> bool {
        self.logging_on
            && LOG_CATEGORIES
                .iter()
                .position(|(c, _)| *c == category)
                .is_some_and(|i| self.categories[i])
    }

    /// Logs through the master's callback: errors and fatal errors always, the rest when their
    /// category is enabled.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal);
        if !(always || self.category_enabled(category)) {
            return;
        }
        self.logger.log(&self.name, status, category, message);
    }

    /// The checked body that every exported function of every FMI version shares: a call the
    /// version's state table does not `allow` in the current state is refused with no other
    /// effect; otherwise `body` runs with unwinding caught, a failure is logged as
    /// `<api><function>: ...`, an error moves the instance to `Error` and a panic to `Fatal`.
    pub fn run_checked(
        &mut self,
        function: impl std::fmt::Display,
        allow: impl FnOnce(State) -> bool,
        body: impl FnOnce(&mut Self) -> Outcome,
    ) -> Status {
        let (api, state) = (self.api.prefix, self.core.state);
        if !allow(state) {
            self.log(
                Status::Error,
                "logStatusError",
                &format!("{api}{function}: illegal call sequence: not allowed in state {state:?}"),
            );
            // A refused call has no effect, on the state machine either.
            return Status::Error;
        }
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| body(&mut *self))) {
            Ok(Ok(status)) => status,
            Ok(Err(message)) => {
                self.log(
                    Status::Error,
                    "logStatusError",
                    &format!("{api}{function}: {message}"),
                );
                if self.core.state != State::Fatal {
                    self.core.state = State::Error;
                }
                Status::Error
            }
            Err(payload) => {
                self.core.state = State::Fatal;
                self.log(
                    Status::Fatal,
                    "logStatusFatal",
                    &format!(
                        "{api}{function}: internal error (panic: {}); the instance cannot be used any more",
                        panic_message(&*payload)
                    ),
                );
                Status::Fatal
            }
        }
    }

    /// The prefix of function names in messages (`fmi2`, `fmi3`).
    pub fn api(&self) -> &'static str {
        self.api.prefix
    }

    /// How the caller's FMI version spells the core's messages.
    pub fn spelling(&self) -> Api {
        self.api
    }

    pub fn log_call(&self, message: impl FnOnce() -> String) {
        if self.category_enabled("logCalls") {
            self.log(Status::OK, "logCalls", &message());
        }
    }

    pub fn state(&self) -> State {
        self.core.state
    }

    pub fn time(&self) -> f64 {
        self.core.time
    }

    pub fn values(&mut self) -> &Values {
        self.core.refresh_outputs(self.resources.as_deref());
        &self.core.values
    }

    pub fn model(&self) -> Option<&M> {
        self.core.model.as_ref()
    }

    // ---- the operations, free of raw pointers, usable from Rust directly ----

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        if !start_time.is_finite() {
            return Err(format!("startTime must be finite, got {start_time}"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(format!(
                    "stopTime must be finite and >= startTime, got {stop}"
                ));
            }
        }
        self.core.start_time = start_time;
        self.core.stop_time = stop_time;
        self.core.time = start_time;
        self.core.outputs_current = false;
        Ok(Status::OK)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.core.state = State::InitializationMode;
        self.core.outputs_current = false;
        Ok(Status::OK)
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        for (v, &x) in M::VARIABLES.iter().zip(&self.core.values.0) {
            if v.causality == Causality::Parameter {
                v.check_value(x)
                    .map_err(|e| format!("invalid parameter: {e}"))?;
            }
        }
        let mut context = self.core.context(self.resources.as_deref());
        let model = M::new_in(&self.core.values, &mut context)
            .map_err(|e| format!("invalid parameter: {e}"))?;
        let warnings = context.warnings;
        let before = self.core.values.clone();
        self.core.model = Some(model);
        self.core.outputs_current = false;
        self.core.refresh_outputs(self.resources.as_deref());
        if let Some(name) = self.core.first_non_finite_output() {
            // Refused: the outputs a master may still read stay finite.
            self.core.model = None;
            self.core.values = before;
            return Err(format!("initial output {name} is not finite"));
        }
        self.core.state = State::StepComplete;
        for w in &warnings {
            self.log(
                Status::Warning,
                "logStatusWarning",
                &format!("{}ExitInitializationMode: {w}", self.api.prefix),
            );
        }
        let reported = self.report_warning();
        Ok(if warnings.is_empty() && !reported {
            Status::OK
        } else {
            Status::Warning
        })
    }

    /// Logs the model's pending warning, if any (each is reported once by the model); true if
    /// one was logged.
    fn report_warning(&mut self) -> bool {
        match self.core.model.as_mut().and_then(|m| m.take_warning()) {
            Some(message) => {
                self.log(Status::Warning, "logStatusWarning", message);
                true
            }
            None => false,
        }
    }

    pub fn terminate(&mut self) -> Outcome {
        self.core.state = State::Terminated;
        Ok(Status::OK)
    }

    pub fn reset(&mut self) -> Outcome {
        self.core = Core::new();
        Ok(Status::OK)
    }

    /// Reads values of one base type into `sink(position, value)`, outputs brought up to date
    /// first. Errors name the offending value reference.
    pub fn read(&mut self, kind: Kind, vrs: &[u32], mut sink: impl FnMut(usize, f64)) -> Outcome {
        self.check_references(kind, vrs)?;
        self.core.refresh_outputs(self.resources.as_deref());
        for (k, &vr) in vrs.iter().enumerate() {
            sink(k, self.core.values.0[vr as usize]);
        }
        Ok(Status::OK)
    }

    /// Writes values of one base type, all or nothing: one refused value leaves every variable
    /// as it was.
    pub fn set(&mut self, kind: Kind, vrs: &[u32], new: &[f64]) -> Outcome {
        self.check_references(kind, vrs)?;
        let state = self.core.state;
        for (&vr, &value) in vrs.iter().zip(new) {
            let var = &M::VARIABLES[vr as usize];
            check_settable(var, vr, state)?;
            // A parameter's range is checked with all the others at
            // ExitInitializationMode, where the model names what is wrong; a non-finite
            // value is never valid and is refused here.
            match var.causality {
                Causality::Parameter if value.is_finite() => {}
                _ => var.check_value(value)?,
            }
        }
        for (&vr, &value) in vrs.iter().zip(new) {
            self.core.values.0[vr as usize] = value;
        }
        self.core.outputs_current = false;
        Ok(Status::OK)
    }

    /// Reads `String` values as pointers to the instance's own NUL-terminated copies, valid until
    /// the variable is set again, the instance is reset or restored, or it is freed.
    pub fn read_strings(&mut self, vrs: &[u32], mut sink: impl FnMut(usize, &CStr)) -> Outcome {
        self.check_references(Kind::String, vrs)?;
        for (k, &vr) in vrs.iter().enumerate() {
            sink(k, &self.core.values.1[vr as usize]);
        }
        Ok(Status::OK)
    }

    /// Writes `String` values, all or nothing, with the checks of [`Instance::set`] plus the
    /// length limit and UTF-8. `None` stands for a NULL pointer from the master.
    pub fn set_strings(&mut self, vrs: &[u32], new: &[Option<&CStr>]) -> Outcome {
        self.check_references(Kind::String, vrs)?;
        let state = self.core.state;
        for (&vr, value) in vrs.iter().zip(new) {
            let var = &M::VARIABLES[vr as usize];
            check_settable(var, vr, state)?;
            let value = value.ok_or_else(|| {
                format!(
                    "{} (valueReference {vr}) refused: the string pointer is NULL",
                    var.name
                )
            })?;
            var.check_string(value.to_bytes())?;
        }
        for (&vr, value) in vrs.iter().zip(new) {
            if let Some(value) = value {
                self.core.values.1[vr as usize] = (*value).to_owned();
            }
        }
        self.core.outputs_current = false;
        Ok(Status::OK)
    }

    pub fn check_references(&self, kind: Kind, vrs: &[u32]) -> Result<(), String> {
        for &vr in vrs {
            match M::VARIABLES.get(vr as usize) {
                None => {
                    return Err(self.api.unknown_reference(
                        vr,
                        M::MODEL_IDENTIFIER,
                        M::VARIABLES.len(),
                    ))
                }
                Some(v) if v.kind != kind => {
                    // Type names as the caller's FMI version spells them.
                    let name = self.api.type_name;
                    let wanted = match kind {
                        Kind::String => "a String",
                        other => name(other),
                    };
                    return Err(format!(
                        "valueReference {vr} ({}) is of type {}, not {wanted}",
                        v.name,
                        name(v.kind)
                    ));
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// Advances one communication step. A refused or failed step leaves the instance as it was.
    pub fn do_step(&mut self, current: f64, step: f64) -> Outcome {
        if !(step.is_finite() && step > 0.0) {
            return Err(format!(
                "communicationStepSize must be finite and > 0, got {step}"
            ));
        }
        let tolerance = 1e-9 * (1.0 + self.core.time.abs());
        if !current.is_finite() || (current - self.core.time).abs() > tolerance {
            return Err(format!(
                "currentCommunicationPoint = {current} does not match the FMU's time {}: \
                 communication points must follow each other without gaps or going back \
                 (roll back with {}Set{})",
                self.core.time, self.api.prefix, self.api.fmu_state
            ));
        }
        if let Some(stop) = self.core.stop_time {
            if current + step > stop + tolerance {
                return Err(format!(
                    "step to {} goes beyond stopTime = {stop}",
                    current + step
                ));
            }
        }
        let Some(model) = self.core.model.as_mut() else {
            return Err(format!(
                "no model: {}ExitInitializationMode did not succeed",
                self.api.prefix
            ));
        };
        // The rollback copy, into a model kept between steps (Model::copy_to: the plants copy
        // their command link's live samples only, not the whole ring).
        match self.rollback_model.as_mut() {
            Some(saved) => model.copy_to(saved),
            None => self.rollback_model = Some(model.clone()),
        }
        self.rollback_values.0.copy_from_slice(&self.core.values.0);
        let failure = match model.do_step(&self.core.values, current, step) {
            Err(e) => Some(format!("step from t = {current} s failed: {e}")),
            Ok(()) => {
                model.calculate_outputs(&mut self.core.values);
                self.core
                    .first_non_finite_output()
                    .map(|name| format!("step from t = {current} s produced a non-finite {name}"))
            }
        };
        if let Some(message) = failure {
            if let (Some(saved), Some(model)) =
                (self.rollback_model.as_ref(), self.core.model.as_mut())
            {
                saved.copy_to(model);
            }
            self.core.values.0.copy_from_slice(&self.rollback_values.0);
            return Err(format!(
                "{message}; the instance is left as it was before the step"
            ));
        }
        self.core.time = current + step;
        self.core.outputs_current = true;
        self.report_warning();
        Ok(Status::OK)
    }

    /// Serialized FMU state (the format is described in `src/fmu/serialize.rs`).
    pub fn serialize_state(&self) -> Result<Vec<u8>, String> {
        serialize::encode(&self.guid, &self.core)
    }

    /// Restores a state produced by [`Instance::serialize_state`] of an instance of the same FMU.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Outcome {
        self.core = serialize::decode::<M>(&self.guid, bytes, self.api.type_name)?;
        Ok(Status::OK)
    }
}

/// The text of a caught panic.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}
