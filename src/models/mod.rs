//! The two FMUs: each is a variable declaration plus a thin adapter from [`crate::fmi2::Model`]
//! onto the pure-Rust plant or controller.
