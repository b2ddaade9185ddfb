//! The status every FMI function returns, the same numbers in FMI 2.0 (`fmi2Status`) and 3.0
//! (`fmi3Status`, which has no `Pending`).

/// A C enum (an `int`): `fmi2Status` and `fmi3Status` are this type.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    OK = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    /// FMI 2.0 only (asynchronous steps, never used here).
    Pending = 5,
}
