//! One FMI 2.0 or 3.0 Co-Simulation instance behind the calls a master makes: the binary is
//! loaded with `libloading`, the functions are looked up once, variables are set and read by
//! value reference in groups of one base type, and the FMU's log messages are kept per
//! instance. Every FMI call that returns a status worse than `Warning` is an [`FmiError`]
//! (as fmpy raises `FMICallException`).
//!
//! `log.rs` the messages and where they go, `error.rs` the errors, `api.rs` the FMI 2.0 and
//! 3.0 function tables, `platform.rs` where a binary is and what it needs, `unit.rs` one
//! instance's life, `values.rs` its gets and sets, `plan.rs` variables grouped by base type.

mod api;
mod error;
mod log;
mod plan;
mod platform;
mod unit;
mod values;

pub use error::{FmiError, SetError};
pub use log::{LogMessage, LogSink};
pub use plan::{Plan, Scratch};
pub use platform::file_uri;
pub use unit::Unit;
