//! The FMI 2.0 Co-Simulation shell over the version-independent core ([`crate::fmu`]): the C
//! types, the call-sequence table, the C bodies, the exports and the XML writer.
//!
//! A model is plain Rust: it declares its variables once ([`fmu_variables!`](crate::fmu_variables)),
//! builds itself from parameter values, advances over a communication step and calculates its
//! outputs ([`Model`]). Everything FMI-specific — the call-sequence table, argument and value
//! checks, logging through the master's callback, FMU state get/set/serialization, panic
//! containment — lives here, once, for every model; [`export_fmi2!`](crate::export_fmi2) expands
//! the C entry points in a `cdylib`.

pub mod abi;
mod export;
pub mod ffi;
pub mod model_description;
pub mod state;

#[cfg(test)]
mod tests;
