//! The FMI 3.0 Co-Simulation shell over the version-independent core ([`crate::fmu`]): the C
//! types, the call-sequence table, the C bodies, the exports and the XML writer. A model needs
//! nothing FMI 3-specific: the same [`Model`](crate::fmu::Model) and the same declaration serve
//! both versions, and one `cdylib` exports both symbol sets (`export_fmi2!` and `export_fmi3!`).
//!
//! What a Co-Simulation unit without events cannot do (event mode, clocks, configuration mode,
//! derivatives, Model Exchange and Scheduled Execution) returns `fmi3Error` with a message, as
//! the model description declares (`hasEventMode="false"`).

pub mod abi;
mod export;
pub mod ffi;
pub mod model_description;
pub mod state;
pub mod values;
