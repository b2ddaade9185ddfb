//! The errors of FMI calls: a status worse than `Warning`, or a value a set cannot convert.

use std::fmt;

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
