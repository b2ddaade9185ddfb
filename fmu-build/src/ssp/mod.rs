//! System Structure and Parameterization (SSP 1.0): the closed loop as one archive that a
//! co-simulation engine opens — `SystemStructure.ssd` (components, connectors, connections by
//! name, parameter bindings, the default experiment), the FMUs in `resources/`, and each
//! parameter set as an `.ssv` file beside them.
//!
//! Everything is derived from the FMUs' variable declarations: connectors are the declared
//! inputs and outputs, connections join equal names (plant `position.north` → controller
//! `position.north`, controller `command.*` → plant `command.*`), a parameter's SSV type is its
//! declared type, and a name that an FMU does not declare as a parameter is refused.
//!
//! Two readers shaped the choices (evidence in `tests/python/test_ssp.py`): libcosim takes the
//! step size only from its own annotation (`osp:FixedStepAlgorithm`, allowed by the standard
//! inside `ssd:Annotations`) and uses the *first* parameter binding of a component; fmpy
//! validates the archive against the SSP 1.0 schemas. Parameter sets are therefore bound by
//! `source` (an `.ssv` file), names relative to the component, the scenario's own set first.
//!
//! `components.rs` the FMUs of a system and their connections by name, `ssv.rs` parameter
//! sets and their `.ssv` documents, `ssd.rs` the system and its `SystemStructure.ssd`,
//! `xml.rs` what both documents share (units, escaping), `scenarios.rs` the project's systems
//! (their values from the scenario files, `scenarios/*.json`).

mod components;
mod scenarios;
mod ssd;
mod ssv;
mod xml;

pub use components::{connections_by_name, Component, Connection};
pub use scenarios::{
    aerosonde_6dof_scenario, closed_loop_of, light_turbulence_scenario, paper_scenario,
    AEROSONDE_6DOF_DURATION,
};
pub use ssd::SystemStructure;
pub use ssv::ParameterSet;

#[cfg(test)]
mod tests;
