//! One FMU instance's life: its binary loaded, instantiated, initialized, stepped,
//! terminated, reset and freed (its gets and sets are in `values.rs`).

use std::ffi::{c_int, c_void, CString};
use std::path::{Path, PathBuf};

use super::api::{
    allocate, release, uav_master_fmi2_logger, Api, Component, Fmi2, Fmi2Callbacks, Fmi3, Status,
};
use super::error::FmiError;
use super::log::{fmi3_log, Fmi3Environment, LogMessage, LogSink};
use super::platform::{file_uri, load_python, platform};
use crate::description::{ModelDescription, Version};

/// One FMU instance (instantiated on demand), addressed by value reference.
pub struct Unit {
    pub description: ModelDescription,
    pub folder: PathBuf,
    pub instance_name: String,
    pub(super) api: Api,
    pub(super) component: Component,
    // Kept alive while the instance lives: FMI 2.0 FMUs may keep the callbacks' address.
    callbacks: Box<Fmi2Callbacks>,
    environment3: Box<Fmi3Environment>,
    pub(super) sink: std::sync::Arc<LogSink>,
    // Dropped last (after freeInstance): the functions above live in it.
    library: libloading::Library,
    pub(super) scratch_int: Vec<c_int>,
    pub(super) scratch_bool: Vec<bool>,
}

// SAFETY: a Unit is used by one thread at a time (it is not Sync); moving it between threads is
// what any master does with an FMU instance.
unsafe impl Send for Unit {}

impl Unit {
    /// Loads the FMU extracted in `folder` (reads its model description, loads its binary).
    pub fn load(folder: &Path, instance_name: &str) -> Result<Self, String> {
        let description = ModelDescription::read(folder)?;
        let (platform, suffix) = platform(description.version);
        let binary = folder
            .join("binaries")
            .join(platform)
            .join(format!("{}{suffix}", description.model_identifier));
        if !binary.is_file() {
            return Err(format!(
                "{}: no binary for this platform ({})",
                folder.display(),
                binary.display()
            ));
        }
        if description.generation_tool.starts_with("PythonFMU") {
            load_python()?;
        }
        // SAFETY: loading a library runs its initialisers: an FMU's binary is trusted code here,
        // as it is for any master (crash isolation is the caller's process boundary).
        let library = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| format!("{}: cannot load: {e}", binary.display()))?;
        let api = Api::resolve(&library, description.version)?;
        let sink = std::sync::Arc::new(LogSink::default());
        let mut callbacks = Box::new(Fmi2Callbacks {
            logger: uav_master_fmi2_logger,
            allocate,
            free: release,
            step_finished: None,
            environment: std::ptr::null_mut(),
        });
        callbacks.environment = std::sync::Arc::as_ptr(&sink) as *mut c_void;
        let environment3 = Box::new(Fmi3Environment {
            sink: sink.clone(),
            instance: instance_name.to_string(),
        });
        Ok(Self {
            description,
            folder: folder.to_path_buf(),
            instance_name: instance_name.to_string(),
            api,
            component: std::ptr::null_mut(),
            callbacks,
            environment3,
            sink,
            library,
            scratch_int: Vec::new(),
            scratch_bool: Vec::new(),
        })
    }

    pub fn version(&self) -> Version {
        self.description.version
    }

    pub fn instantiated(&self) -> bool {
        !self.component.is_null()
    }

    /// The messages logged so far (kept).
    pub fn log(&self) -> Vec<LogMessage> {
        self.sink.snapshot()
    }

    /// Forgets the messages logged so far.
    pub fn clear_log(&self) {
        self.sink.take();
    }

    pub(super) fn check(&self, function: &str, status: c_int) -> Result<(), FmiError> {
        if status > 1 {
            Err(FmiError {
                function: function.to_string(),
                status,
            })
        } else {
            Ok(())
        }
    }

    /// `fmi2Instantiate` (Co-Simulation) or `fmi3InstantiateCoSimulation`, not visible, logging
    /// off, as fmpy's defaults.
    pub fn instantiate(&mut self) -> Result<(), FmiError> {
        let name = CString::new(self.instance_name.as_str()).unwrap_or_default();
        let token = CString::new(self.description.token.as_str()).unwrap_or_default();
        let resources = self.folder.join("resources");
        let (function, component) = match &self.api {
            Api::V2(f) => {
                let uri = CString::new(file_uri(&resources)).unwrap_or_default();
                // SAFETY: arguments as fmi2Instantiate expects; the callbacks outlive the instance.
                let c = unsafe {
                    (f.instantiate)(
                        name.as_ptr(),
                        1,
                        token.as_ptr(),
                        uri.as_ptr(),
                        &*self.callbacks,
                        0,
                        0,
                    )
                };
                ("fmi2Instantiate", c)
            }
            Api::V3(f) => {
                let mut path = resources.to_string_lossy().into_owned();
                path.push(std::path::MAIN_SEPARATOR);
                let path = CString::new(path).unwrap_or_default();
                let environment = &*self.environment3 as *const Fmi3Environment as *mut c_void;
                // SAFETY: arguments as fmi3InstantiateCoSimulation expects; no intermediate update.
                let c = unsafe {
                    (f.instantiate)(
                        name.as_ptr(),
                        token.as_ptr(),
                        path.as_ptr(),
                        false,
                        false,
                        false,
                        false,
                        std::ptr::null(),
                        0,
                        environment,
                        Some(fmi3_log),
                        std::ptr::null(),
                    )
                };
                ("fmi3InstantiateCoSimulation", c)
            }
        };
        if component.is_null() {
            return Err(FmiError {
                function: function.to_string(),
                status: 3,
            });
        }
        self.component = component;
        Ok(())
    }

    /// FMI 2.0: `fmi2SetupExperiment` then nothing; FMI 3.0: nothing (the times go with
    /// `fmi3EnterInitializationMode`). `initialize` calls both in the right order.
    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Result<(), FmiError> {
        if let Api::V2(f) = &self.api {
            // SAFETY: an instantiated component.
            let s = unsafe { (f.setup_experiment)(self.component, 0, 0.0, start, 1, stop) };
            self.check("fmi2SetupExperiment", s)?;
        }
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self, start: f64, stop: f64) -> Result<(), FmiError> {
        // SAFETY: an instantiated component.
        match &self.api {
            Api::V2(f) => {
                let s = unsafe { (f.enter_initialization_mode)(self.component) };
                self.check("fmi2EnterInitializationMode", s)
            }
            Api::V3(f) => {
                let s = unsafe {
                    (f.enter_initialization_mode)(self.component, false, 0.0, start, true, stop)
                };
                self.check("fmi3EnterInitializationMode", s)
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: an instantiated component.
        match &self.api {
            Api::V2(f) => {
                let s = unsafe { (f.exit_initialization_mode)(self.component) };
                self.check("fmi2ExitInitializationMode", s)
            }
            Api::V3(f) => {
                let s = unsafe { (f.exit_initialization_mode)(self.component) };
                self.check("fmi3ExitInitializationMode", s)
            }
        }
    }

    /// `fmi2DoStep` / `fmi3DoStep` with noSetFMUStatePriorToCurrentPoint = true (fmpy's default).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        match &self.api {
            Api::V2(f) => {
                // SAFETY: an instantiated component.
                let s = unsafe { (f.do_step)(self.component, t, h, 1) };
                self.check("fmi2DoStep", s)
            }
            Api::V3(f) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
                // SAFETY: an instantiated component; the out pointers are valid.
                let s = unsafe {
                    (f.do_step)(
                        self.component,
                        t,
                        h,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                self.check("fmi3DoStep", s)?;
                if terminate {
                    self.sink.push(LogMessage {
                        instance: self.instance_name.clone(),
                        status: 3,
                        category: "master".into(),
                        message: format!(
                            "fmi3DoStep asked to terminate the simulation at t = {}",
                            last
                        ),
                    });
                    return Err(FmiError {
                        function: "fmi3DoStep (terminateSimulation)".into(),
                        status: 3,
                    });
                }
                Ok(())
            }
        }
    }

    fn status_call(
        &mut self,
        v2: fn(&Fmi2) -> Status,
        v3: fn(&Fmi3) -> Status,
        names: [&str; 2],
    ) -> Result<(), FmiError> {
        // SAFETY: an instantiated component.
        let (name, s) = match &self.api {
            Api::V2(f) => (names[0], unsafe { v2(f)(self.component) }),
            Api::V3(f) => (names[1], unsafe { v3(f)(self.component) }),
        };
        self.check(name, s)
    }

    pub fn terminate(&mut self) -> Result<(), FmiError> {
        self.status_call(
            |f| f.terminate,
            |f| f.terminate,
            ["fmi2Terminate", "fmi3Terminate"],
        )
    }

    pub fn reset(&mut self) -> Result<(), FmiError> {
        self.status_call(|f| f.reset, |f| f.reset, ["fmi2Reset", "fmi3Reset"])
    }

    /// `fmi2FreeInstance` / `fmi3FreeInstance` if instantiated.
    pub fn free_instance(&mut self) {
        if self.component.is_null() {
            return;
        }
        // SAFETY: an instantiated component, freed once.
        match &self.api {
            Api::V2(f) => unsafe { (f.free_instance)(self.component) },
            Api::V3(f) => unsafe { (f.free_instance)(self.component) },
        }
        self.component = std::ptr::null_mut();
    }

    /// Terminates when possible (errors ignored), then frees the instance.
    pub fn close(&mut self) {
        if self.instantiated() {
            let _ = self.terminate();
        }
        self.free_instance();
    }
}

impl Drop for Unit {
    fn drop(&mut self) {
        // The instance goes before the library does (field order would drop the library last
        // anyway; freeing here keeps the FMU's own clean-up inside its loaded code).
        self.free_instance();
        let _ = &self.library;
        let _ = &self.callbacks;
    }
}
