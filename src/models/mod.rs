//! The two FMUs: each is a variable declaration plus a thin adapter from [`crate::fmi2::Model`]
//! onto the pure-Rust plant or controller.

pub mod tracking_controller;
pub mod uav_plant;

pub use tracking_controller::TrackingControllerFmu;
pub use uav_plant::UavPlantFmu;

use crate::airframe::Airframe;
use crate::fmi2::{Values, VariableId};

/// Reads the eight `airframe.*` parameters, declared consecutively in both FMUs starting at
/// `airframe.mass` in the order of [`Airframe`]'s fields.
pub(crate) fn airframe_from<I: VariableId>(values: &Values, mass: I) -> Airframe {
    let i = mass.vr() as usize;
    let v = &values.0[i..i + 8];
    Airframe {
        mass: v[0],
        wing_area: v[1],
        wing_span: v[2],
        air_density: v[3],
        parasitic_drag: v[4],
        oswald_efficiency: v[5],
        max_lift_coefficient: v[6],
        max_thrust: v[7],
    }
}
