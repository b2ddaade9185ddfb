//! The version-independent core of the FMI layer: what a model provides ([`Model`]), its
//! variable declaration ([`fmu_variables!`](crate::fmu_variables)), the value and variable types,
//! units, the GUID / instantiation token, and one instance ([`Instance`]) with its call-sequence
//! states, rollback, lazy outputs, in-memory snapshots and the serialized-state format.
//!
//! Dependencies run one way, each file only importing those before it (this file only declares and re-exports):
//! `hash`, `units` → `variables` → `model`; `status`, `state` → `core` (the instance core) → `serialize`,
//! `snapshot` → `instance` → `c_api` (what both shells' C bodies share) → the version shells
//! `fmi2::abi` and `fmi3::abi` → their exports.

pub mod c_api;
pub mod core;
pub mod description;
pub mod hash;
pub mod instance;
pub mod model;
pub mod serialize;
pub mod snapshot;
pub mod state;
pub mod status;
pub mod units;
pub mod variables;

pub use instance::Instance;
pub use model::{Context, Model, LOG_CATEGORIES};
pub use state::State;
pub use status::Status;
pub use variables::{
    Causality, Kind, Values, Variability, Variable, VariableId, Vector3Vars, MAX_STRING_BYTES,
};
