//! The two FMUs: each is a variable declaration plus a thin adapter from [`crate::fmi2::Model`]
//! onto the pure-Rust plant or controller.

/// Declares an FMU's variables as [`fmi2_variables!`](crate::fmi2_variables) does, followed by
/// the eight `airframe.*` parameters in the order [`airframe_from`] reads them, with the Zagi
/// data of [`Airframe::ZAGI`] as start values and the ranges of [`airframe_range`]; `$what`
/// begins their descriptions. Both FMUs describe an airframe, so it is declared once, here.
macro_rules! variables_with_airframe {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident in $table:ident, airframe described as $what:literal {
            $($body:tt)*
        }
    ) => {
        $crate::fmi2_variables! {
            $(#[$meta])*
            $vis enum $name in $table {
                $($body)*
                AirframeMass = Variable::parameter("airframe.mass", "kg",
                    $crate::airframe::Airframe::ZAGI.mass, concat!($what, "mass m"))
                    .range(airframe_range::MASS.0, airframe_range::MASS.1),
                AirframeWingArea = Variable::parameter("airframe.wingArea", "m2",
                    $crate::airframe::Airframe::ZAGI.wing_area, concat!($what, "wing area S"))
                    .range(airframe_range::WING_AREA.0, airframe_range::WING_AREA.1),
                AirframeWingSpan = Variable::parameter("airframe.wingSpan", "m",
                    $crate::airframe::Airframe::ZAGI.wing_span, concat!($what, "wing span b"))
                    .range(airframe_range::WING_SPAN.0, airframe_range::WING_SPAN.1),
                AirframeAirDensity = Variable::parameter("airframe.airDensity", "kg/m3",
                    $crate::airframe::Airframe::ZAGI.air_density, concat!($what, "air density rho"))
                    .range(airframe_range::AIR_DENSITY.0, airframe_range::AIR_DENSITY.1),
                AirframeParasiticDrag = Variable::parameter("airframe.parasiticDrag", "1",
                    $crate::airframe::Airframe::ZAGI.parasitic_drag,
                    concat!($what, "parasitic drag coefficient C_D0"))
                    .range(airframe_range::PARASITIC_DRAG.0, airframe_range::PARASITIC_DRAG.1),
                AirframeOswaldEfficiency = Variable::parameter("airframe.oswaldEfficiency", "1",
                    $crate::airframe::Airframe::ZAGI.oswald_efficiency,
                    concat!($what, "Oswald efficiency e of the polar C_D = C_D0 + C_L^2/(pi e AR)"))
                    .range(airframe_range::OSWALD_EFFICIENCY.0, airframe_range::OSWALD_EFFICIENCY.1),
                AirframeMaxLiftCoefficient = Variable::parameter("airframe.maxLiftCoefficient", "1",
                    $crate::airframe::Airframe::ZAGI.max_lift_coefficient,
                    concat!($what, "maximum lift coefficient (stall)"))
                    .range(airframe_range::MAX_LIFT_COEFFICIENT.0, airframe_range::MAX_LIFT_COEFFICIENT.1),
                AirframeMaxThrust = Variable::parameter("airframe.maxThrust", "N",
                    $crate::airframe::Airframe::ZAGI.max_thrust, concat!($what, "thrust limit"))
                    .range(airframe_range::MAX_THRUST.0, airframe_range::MAX_THRUST.1),
            }
        }
    };
}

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

/// Declared ranges of the `airframe.*` parameters, the same in both FMUs: wide enough for any
/// aircraft these models can describe, narrow enough that an absurd value (1e300) is refused by
/// `fmi2SetReal` with its name instead of surfacing later as an overflow. The models' own checks
/// (e.g. > 0, stall and thrust margins) still apply inside these ranges.
pub(crate) mod airframe_range {
    pub const MASS: (f64, f64) = (1e-3, 1e5);
    pub const WING_AREA: (f64, f64) = (1e-4, 1e3);
    pub const WING_SPAN: (f64, f64) = (1e-2, 1e2);
    pub const AIR_DENSITY: (f64, f64) = (1e-3, 10.0);
    pub const PARASITIC_DRAG: (f64, f64) = (0.0, 10.0);
    pub const OSWALD_EFFICIENCY: (f64, f64) = (1e-2, 1.0);
    pub const MAX_LIFT_COEFFICIENT: (f64, f64) = (1e-2, 10.0);
    pub const MAX_THRUST: (f64, f64) = (0.0, 1e6);
}

pub(crate) use crate::steps::check_substeps;
