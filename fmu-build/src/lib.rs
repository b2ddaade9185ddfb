//! What the packager writes besides the FMU archives, kept out of the FMU library (no FMU
//! uses it): the closed loops as SSP archives ([`ssp`]), the parameter-set files they take
//! their values from ([`parameter_set`]), and the variable tables spliced into
//! `docs/variables.md` ([`readme`]).

pub mod parameter_set;
pub mod readme;
pub mod ssp;
