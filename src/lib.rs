//! Trajectory tracking for a fixed-wing UAV with an unmodifiable autopilot in the loop
//! (L. Sun, R. W. Beard, D. Pack), packaged as FMI 2.0 and FMI 3.0 Co-Simulation units.
//!
//! Layers, from the physics outwards (see `ARCHITECTURE.md`):
//! - [`airframe`]: aircraft parameters as data, shared by the plant and the design model;
//! - [`angle`]: the one angle-wrapping rule;
//! - [`plant`]: the UAV with its autopilot (pure Rust, no FFI);
//! - [`plant6dof`]: the Aerosonde as a rigid-body 6-DOF aircraft with its autopilot (pure Rust);
//! - [`control`]: the design model, the reference trajectory and the augmented backstepping law
//!   (pure Rust, no FFI);
//! - [`fmu`]: the version-independent FMI core (model trait, declaration, instance, states);
//! - [`fmi2`]: the FMI 2.0 Co-Simulation shell on it that turns any [`fmu::Model`] into an
//!   exported C ABI (`export_fmi2!`), writes its `modelDescription.xml` and checks every call;
//! - [`steps`]: how a communication step is cut into internal steps, and the limit;
//! - [`fmi3`]: the FMI 3.0 Co-Simulation shell on the same core (`export_fmi3!`);
//! - [`param_file`]: every file a parameter names, read bounded (regular files only, no
//!   blocking open, a size limit);
//! - [`ring`]: the fixed-capacity ring of samples under the link and the controller's history;
//! - [`link`]: a fixed-capacity transport delay (the radio link's latency) and its limit;
//! - [`models`]: the FMUs, each a variable declaration plus a thin adapter onto the layer.

pub mod airframe;
pub mod angle;
pub mod control;
pub mod fmi2;
pub mod fmi3;
pub mod fmu;
pub mod invalid;
pub mod link;
pub mod models;
pub mod param_file;
pub mod plant;
pub mod plant6dof;
pub mod ring;
pub mod scenario;
pub mod steps;
#[cfg(test)]
mod test_names;
