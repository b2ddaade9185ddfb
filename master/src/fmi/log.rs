//! The messages an FMU logs: each kept as a [`LogMessage`] in its instance's [`LogSink`],
//! through the C logger for FMI 2.0 (variadic, formatted in src/logger.c) and directly for FMI 3.0.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::fmt;
use std::sync::Mutex;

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
    pub(super) fn push(&self, m: LogMessage) {
        self.messages
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(m);
    }
}

pub(super) fn text(p: *const c_char) -> String {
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
    // SAFETY: the environment pointer is the Box<LogSink> of the Unit that instantiated.
    unsafe {
        deliver(environment, |sink: &LogSink| {
            sink.push(LogMessage {
                instance: text(instance),
                status,
                category: text(category),
                message: text(message),
            })
        })
    }
}

/// Runs `push` with the environment a C logger was given back, unless it is NULL; a panic
/// stops here, at the C boundary.
///
/// # Safety
/// `environment` is null or points to a live `E`.
unsafe fn deliver<E>(environment: *mut c_void, push: impl FnOnce(&E)) {
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        if let Some(sink) = (environment as *const E).as_ref() {
            push(sink)
        }
    }));
}

pub(super) extern "C" fn fmi3_log(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the Box<Fmi3Environment> of the Unit that instantiated; FMI 3.0 passes no
    // instance name, the environment knows it.
    unsafe {
        deliver(environment, |e: &Fmi3Environment| {
            e.sink.push(LogMessage {
                instance: e.instance.clone(),
                status,
                category: text(category),
                message: text(message),
            })
        })
    }
}

/// FMI 3.0's environment: the sink and the instance name (its logger is not told the name).
pub(super) struct Fmi3Environment {
    pub(super) sink: std::sync::Arc<LogSink>,
    pub(super) instance: String,
}
