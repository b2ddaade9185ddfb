//! One FMI 2.0 or 3.0 Co-Simulation instance behind the calls a master makes: the binary is
//! loaded with `libloading`, the functions are looked up once, variables are set and read by
//! value reference in groups of one base type, and the FMU's log messages are kept per
//! instance. Every FMI call that returns a status worse than `Warning` is an [`FmiError`]
//! (as fmpy raises `FMICallException`).

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::description::{Kind, ModelDescription, Version};
use crate::value::Value;

/// One message an FMU passed to the logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    pub instance: String,
    pub status: i32,
    pub category: String,
    pub message: String,
}

const STATUS_NAMES: [&str; 6] = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"];

impl fmt::Display for LogMessage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let status = usize::try_from(self.status)
            .ok()
            .and_then(|s| STATUS_NAMES.get(s))
            .map_or_else(|| self.status.to_string(), |s| s.to_string());
        write!(
            f,
            "[{status}] {} ({}): {}",
            self.instance, self.category, self.message
        )
    }
}

/// An FMI function that returned a status worse than `Warning` (or NULL from instantiation).
#[derive(Clone, Debug, PartialEq)]
pub struct FmiError {
    pub function: String,
    pub status: i32,
}

impl fmt::Display for FmiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let label = ["ok", "warning", "discard", "error", "fatal", "pending"]
            .get(self.status as usize)
            .copied()
            .unwrap_or("illegal return code");
        write!(
            f,
            "{} failed with status {} ({label}).",
            self.function, self.status
        )
    }
}

/// Where an instance's messages go: the logger's environment pointer points at one.
#[derive(Debug, Default)]
pub struct LogSink {
    messages: Mutex<Vec<LogMessage>>,
}

impl LogSink {
    pub fn take(&self) -> Vec<LogMessage> {
        std::mem::take(&mut *self.messages.lock().unwrap_or_else(|e| e.into_inner()))
    }
    pub fn snapshot(&self) -> Vec<LogMessage> {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }
    fn push(&self, m: LogMessage) {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(m);
    }
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings valid for the duration of the call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the C logger (src/logger.c) with the formatted message.
#[no_mangle]
extern "C" fn uav_master_log_text(
    environment: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if environment.is_null() {
            return;
        }
        // SAFETY: the environment pointer is the Box<LogSink> of the Unit that instantiated.
        let sink = unsafe { &*(environment as *const LogSink) };
        sink.push(LogMessage {
            instance: text(instance),
            status,
            category: text(category),
            message: text(message),
        });
    });
}

extern "C" fn fmi3_log(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if environment.is_null() {
            return;
        }
        // SAFETY: as above; FMI 3.0 passes no instance name, the sink knows it.
        let sink = unsafe { &*(environment as *const Fmi3Environment) };
        sink.sink.push(LogMessage {
            instance: sink.instance.clone(),
            status,
            category: text(category),
            message: text(message),
        });
    });
}

/// FMI 3.0's environment: the sink and the instance name (its logger is not told the name).
struct Fmi3Environment {
    sink: std::sync::Arc<LogSink>,
    instance: String,
}

extern "C" {
    fn uav_master_fmi2_logger(
        environment: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc with any sizes is defined (NULL on failure).
    unsafe { libc::calloc(n, size) }
}

extern "C" fn release(p: *mut c_void) {
    // SAFETY: p was allocated by `allocate` (or is NULL).
    unsafe { libc::free(p) }
}

type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

#[repr(C)]
struct Fmi2Callbacks {
    logger: Fmi2Logger,
    allocate: extern "C" fn(usize, usize) -> *mut c_void,
    free: extern "C" fn(*mut c_void),
    step_finished: Option<extern "C" fn(*mut c_void, c_int)>,
    environment: *mut c_void,
}

type Component = *mut c_void;
type Status = unsafe extern "C" fn(Component) -> c_int;

struct Fmi2 {
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2Callbacks,
        c_int,
        c_int,
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int,
    enter_initialization_mode: Status,
    exit_initialization_mode: Status,
    terminate: Status,
    reset: Status,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int,
    get_real: unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int,
    set_real: unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int,
    get_integer: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    set_integer: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    get_boolean: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    set_boolean: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    get_string: unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char) -> c_int,
    set_string: unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char) -> c_int,
}

type Fmi3Logger = extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

struct Fmi3 {
    instantiate: unsafe extern "C" fn(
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
    free_instance: unsafe extern "C" fn(Component),
    enter_initialization_mode: unsafe extern "C" fn(Component, bool, f64, f64, bool, f64) -> c_int,
    exit_initialization_mode: Status,
    terminate: Status,
    reset: Status,
    do_step: unsafe extern "C" fn(
        Component,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int,
    get_float64: unsafe extern "C" fn(Component, *const u32, usize, *mut f64, usize) -> c_int,
    set_float64: unsafe extern "C" fn(Component, *const u32, usize, *const f64, usize) -> c_int,
    get_int32: unsafe extern "C" fn(Component, *const u32, usize, *mut i32, usize) -> c_int,
    set_int32: unsafe extern "C" fn(Component, *const u32, usize, *const i32, usize) -> c_int,
    get_boolean: unsafe extern "C" fn(Component, *const u32, usize, *mut bool, usize) -> c_int,
    set_boolean: unsafe extern "C" fn(Component, *const u32, usize, *const bool, usize) -> c_int,
    get_string:
        unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char, usize) -> c_int,
    set_string:
        unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char, usize) -> c_int,
}

enum Api {
    V2(Box<Fmi2>),
    V3(Box<Fmi3>),
}

/// The platform folder of `binaries/` and the library suffix.
fn platform(version: Version) -> (&'static str, &'static str) {
    let (fmi2, fmi3) = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        ("linux64", "x86_64-linux")
    } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
        ("linux64", "aarch64-linux")
    } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
        ("darwin64", "aarch64-darwin")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "x86_64-darwin")
    } else if cfg!(target_os = "windows") {
        ("win64", "x86_64-windows")
    } else {
        ("unknown", "unknown")
    };
    let suffix = if cfg!(target_os = "windows") {
        ".dll"
    } else if cfg!(target_os = "macos") {
        ".dylib"
    } else {
        ".so"
    };
    (if version == Version::Fmi2 { fmi2 } else { fmi3 }, suffix)
}

/// A PythonFMU binary runs Python but does not link libpython: it expects a Python process.
/// Here the interpreter's library is loaded once, with its symbols global, from
/// `$UAV_TRACK_MASTER_LIBPYTHON` (uav_track.native_master sets it to its own interpreter's
/// library, and `PYTHONPATH` to its `sys.path`); the FMU initializes the interpreter itself.
fn load_python() -> Result<(), String> {
    static LOADED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = std::env::var_os("UAV_TRACK_MASTER_LIBPYTHON").ok_or(
                "a PythonFMU FMU needs libpython: set UAV_TRACK_MASTER_LIBPYTHON to its path \
                 (uav_track.native_master does)",
            )?;
            #[cfg(unix)]
            {
                use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
                // SAFETY: loading the Python library runs no FMU code; it stays loaded.
                let library = unsafe { Library::open(Some(&path), RTLD_NOW | RTLD_GLOBAL) }
                    .map_err(|e| {
                        format!("cannot load libpython {}: {e}", path.to_string_lossy())
                    })?;
                std::mem::forget(library);
                Ok(())
            }
            #[cfg(not(unix))]
            {
                let _ = path;
                Err("PythonFMU FMUs are run by this master on Unix only".to_string())
            }
        })
        .clone()
}

/// `file://` URI of a folder, percent-encoded as Python's `pathlib.Path.as_uri` does.
pub fn file_uri(path: &Path) -> String {
    let mut out = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// One FMU instance (instantiated on demand), addressed by value reference.
pub struct Unit {
    pub description: ModelDescription,
    pub folder: PathBuf,
    pub instance_name: String,
    api: Api,
    component: Component,
    // Kept alive while the instance lives: FMI 2.0 FMUs may keep the callbacks' address.
    callbacks: Box<Fmi2Callbacks>,
    environment3: Box<Fmi3Environment>,
    sink: std::sync::Arc<LogSink>,
    // Dropped last (after freeInstance): the functions above live in it.
    library: libloading::Library,
    scratch_int: Vec<c_int>,
    scratch_bool: Vec<bool>,
}

// SAFETY: a Unit is used by one thread at a time (it is not Sync); moving it between threads is
// what any master does with an FMU instance.
unsafe impl Send for Unit {}

/// A get of one value type through either version: FMI 2.0 takes (vr, nvr, values), FMI 3.0
/// adds the number of values. SAFETY: as many values as value references (checked by callers).
macro_rules! get_values {
    ($self:ident, $vrs:ident, $out:ident, $v2:ident $n2:literal, $v3:ident $n3:literal) => {{
        debug_assert_eq!($vrs.len(), $out.len());
        let (name, s) = match &$self.api {
            Api::V2(f) => ($n2, unsafe {
                (f.$v2)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $out.as_mut_ptr(),
                )
            }),
            Api::V3(f) => ($n3, unsafe {
                (f.$v3)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $out.as_mut_ptr(),
                    $out.len(),
                )
            }),
        };
        $self.check(name, s)
    }};
}

/// A set of one value type through either version (see [`get_values`]).
macro_rules! set_values {
    ($self:ident, $vrs:ident, $values:ident, $v2:ident $n2:literal, $v3:ident $n3:literal) => {{
        debug_assert_eq!($vrs.len(), $values.len());
        let (name, s) = match &$self.api {
            Api::V2(f) => ($n2, unsafe {
                (f.$v2)($self.component, $vrs.as_ptr(), $vrs.len(), $values.as_ptr())
            }),
            Api::V3(f) => ($n3, unsafe {
                (f.$v3)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $values.as_ptr(),
                    $values.len(),
                )
            }),
        };
        $self.check(name, s)
    }};
}

macro_rules! symbol {
    ($lib:expr, $name:literal) => {
        // SAFETY: the FMI standard fixes the signature of each function; the pointer stays
        // valid while the library (kept in the Unit) is loaded.
        *unsafe { $lib.get(concat!($name, "\0").as_bytes()) }
            .map_err(|e| format!("the binary does not export {}: {e}", $name))?
    };
}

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
        let api = match description.version {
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
        };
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

    fn check(&self, function: &str, status: c_int) -> Result<(), FmiError> {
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

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        get_values!(self, vrs, out, get_real "fmi2GetReal", get_float64 "fmi3GetFloat64")
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        set_values!(self, vrs, values, set_real "fmi2SetReal", set_float64 "fmi3SetFloat64")
    }

    // c_int is i32 on every FMI platform.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        get_values!(self, vrs, out, get_integer "fmi2GetInteger", get_int32 "fmi3GetInt32")
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        set_values!(self, vrs, values, set_integer "fmi2SetInteger", set_int32 "fmi3SetInt32")
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        let n = vrs.len();
        let (name, s) = match &self.api {
            Api::V2(f) => {
                self.scratch_int.clear();
                self.scratch_int.resize(n, 0);
                // SAFETY: as many values as value references.
                let s = unsafe {
                    (f.get_boolean)(
                        self.component,
                        vrs.as_ptr(),
                        n,
                        self.scratch_int.as_mut_ptr(),
                    )
                };
                for (o, &v) in out.iter_mut().zip(&self.scratch_int) {
                    *o = v != 0;
                }
                ("fmi2GetBoolean", s)
            }
            Api::V3(f) => ("fmi3GetBoolean", unsafe {
                (f.get_boolean)(self.component, vrs.as_ptr(), n, out.as_mut_ptr(), n)
            }),
        };
        self.check(name, s)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        let n = vrs.len();
        let (name, s) = match &self.api {
            Api::V2(f) => {
                self.scratch_int.clear();
                self.scratch_int.extend(values.iter().map(|&b| b as c_int));
                // SAFETY: as many values as value references.
                ("fmi2SetBoolean", unsafe {
                    (f.set_boolean)(self.component, vrs.as_ptr(), n, self.scratch_int.as_ptr())
                })
            }
            Api::V3(f) => {
                self.scratch_bool.clear();
                self.scratch_bool.extend_from_slice(values);
                ("fmi3SetBoolean", unsafe {
                    (f.set_boolean)(
                        self.component,
                        vrs.as_ptr(),
                        n,
                        self.scratch_bool.as_ptr(),
                        n,
                    )
                })
            }
        };
        self.check(name, s)
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let n = vrs.len();
        let mut ptrs: Vec<*const c_char> = vec![std::ptr::null(); n];
        // SAFETY: as many values as value references; the strings are copied at once.
        let (name, s) = match &self.api {
            Api::V2(f) => ("fmi2GetString", unsafe {
                (f.get_string)(self.component, vrs.as_ptr(), n, ptrs.as_mut_ptr())
            }),
            Api::V3(f) => ("fmi3GetString", unsafe {
                (f.get_string)(self.component, vrs.as_ptr(), n, ptrs.as_mut_ptr(), n)
            }),
        };
        self.check(name, s)?;
        Ok(ptrs.into_iter().map(text).collect())
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> Result<(), FmiError> {
        let n = vrs.len();
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(v.replace('\0', "")).unwrap_or_default())
            .collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: as many values as value references; the strings live through the call.
        let (name, s) = match &self.api {
            Api::V2(f) => ("fmi2SetString", unsafe {
                (f.set_string)(self.component, vrs.as_ptr(), n, ptrs.as_ptr())
            }),
            Api::V3(f) => ("fmi3SetString", unsafe {
                (f.set_string)(self.component, vrs.as_ptr(), n, ptrs.as_ptr(), n)
            }),
        };
        self.check(name, s)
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

/// Variables of one unit grouped by base type in order of first appearance, each group one
/// FMI call: what cosim.py's `Slave.get_many` / `set_many` do for a list of names.
#[derive(Clone, Debug)]
pub struct Plan {
    groups: Vec<Group>,
    len: usize,
}

#[derive(Clone, Debug)]
struct Group {
    kind: Kind,
    vrs: Vec<u32>,
    positions: Vec<usize>,
}

impl Plan {
    /// A plan for `names` (variables of `unit`), an error naming the first unknown or
    /// unsupported one.
    pub fn new(description: &ModelDescription, names: &[&str]) -> Result<Self, String> {
        let mut groups: Vec<Group> = Vec::new();
        for (position, name) in names.iter().enumerate() {
            let v = description.variable(name).ok_or_else(|| {
                format!("{} has no variable {name:?}", description.model_identifier)
            })?;
            let kind = v.kind.ok_or_else(|| {
                format!(
                    "{name} is of type {}, which this master does not handle",
                    v.type_name
                )
            })?;
            match groups.iter_mut().find(|g| g.kind == kind) {
                Some(g) => {
                    g.vrs.push(v.value_reference);
                    g.positions.push(position);
                }
                None => groups.push(Group {
                    kind,
                    vrs: vec![v.value_reference],
                    positions: vec![position],
                }),
            }
        }
        Ok(Self {
            groups,
            len: names.len(),
        })
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Reads the variables into `out` (resized to the plan's length), one call per type.
    pub fn get(
        &self,
        unit: &mut Unit,
        out: &mut Vec<Value>,
        scratch: &mut Scratch,
    ) -> Result<(), FmiError> {
        out.resize(self.len, Value::Real(0.0));
        for g in &self.groups {
            let n = g.vrs.len();
            match g.kind {
                Kind::Real => {
                    scratch.real.resize(n, 0.0);
                    unit.get_real(&g.vrs, &mut scratch.real[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.real) {
                        out[p] = Value::Real(v);
                    }
                }
                Kind::Integer => {
                    scratch.int.resize(n, 0);
                    unit.get_integer(&g.vrs, &mut scratch.int[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.int) {
                        out[p] = Value::Integer(v as i64);
                    }
                }
                Kind::Boolean => {
                    scratch.boolean.resize(n, false);
                    unit.get_boolean(&g.vrs, &mut scratch.boolean[..n])?;
                    for (&p, &v) in g.positions.iter().zip(&scratch.boolean) {
                        out[p] = Value::Boolean(v);
                    }
                }
                Kind::String => {
                    for (&p, v) in g.positions.iter().zip(unit.get_string(&g.vrs)?) {
                        out[p] = Value::String(v);
                    }
                }
            }
        }
        Ok(())
    }

    /// Sets `values` (one per planned variable), converted to each variable's type as
    /// cosim.py's `set_many` does (`float()`, `int()`, truth value, `str()`).
    pub fn set(
        &self,
        unit: &mut Unit,
        values: &[Value],
        scratch: &mut Scratch,
    ) -> Result<(), SetError> {
        for g in &self.groups {
            match g.kind {
                Kind::Real => {
                    scratch.real.clear();
                    for &p in &g.positions {
                        scratch
                            .real
                            .push(values[p].as_real().map_err(SetError::Value)?);
                    }
                    unit.set_real(&g.vrs, &scratch.real)?;
                }
                Kind::Integer => {
                    scratch.int.clear();
                    for &p in &g.positions {
                        scratch
                            .int
                            .push(values[p].as_integer().map_err(SetError::Value)?);
                    }
                    unit.set_integer(&g.vrs, &scratch.int)?;
                }
                Kind::Boolean => {
                    scratch.boolean.clear();
                    scratch
                        .boolean
                        .extend(g.positions.iter().map(|&p| values[p].truth()));
                    unit.set_boolean(&g.vrs, &scratch.boolean)?;
                }
                Kind::String => {
                    let strings: Vec<String> =
                        g.positions.iter().map(|&p| values[p].as_text()).collect();
                    unit.set_string(&g.vrs, &strings)?;
                }
            }
        }
        Ok(())
    }
}

/// Reused buffers of [`Plan::get`] / [`Plan::set`].
#[derive(Default, Debug)]
pub struct Scratch {
    real: Vec<f64>,
    int: Vec<i32>,
    boolean: Vec<bool>,
}

/// Why a set failed: the FMU refused, or a value cannot become the variable's type.
#[derive(Debug)]
pub enum SetError {
    Fmi(FmiError),
    Value(String),
}

impl From<FmiError> for SetError {
    fn from(e: FmiError) -> Self {
        SetError::Fmi(e)
    }
}
