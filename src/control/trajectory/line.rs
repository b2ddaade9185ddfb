//! `line`: a straight flight path at constant ground speed and climb rate.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::control::reference::{RefPoint, Reference};

/// η_d(t) = η_0 + (V_g cos χ_d, V_g sin χ_d, −ḣ) t, with η_0 = (c_n, c_e, −h0) the point flown
/// through at t = 0: η_d' is constant, η_d'' = η_d''' = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// c_n, m (north at t = 0).
    pub center_north: f64,
    /// c_e, m (east at t = 0).
    pub center_east: f64,
    /// h0, m (altitude at t = 0).
    pub altitude: f64,
    /// χ_d, course over ground, rad (0 = north, π/2 = east).
    pub course: f64,
    /// V_g, horizontal ground speed, m/s.
    pub ground_speed: f64,
    /// ḣ, climb rate, m/s (negative: descent).
    pub climb_rate: f64,
}

impl Line {
    /// The constant ground velocity η_d', m/s.
    pub fn velocity(&self) -> Vector3<f64> {
        let (s, c) = self.course.sin_cos();
        Vector3::new(
            self.ground_speed * c,
            self.ground_speed * s,
            -self.climb_rate,
        )
    }

    /// The first field that is not usable.
    pub fn validate(&self) -> Result<(), crate::control::Invalid> {
        use crate::control::Field::*;
        crate::invalid::require_positive(&[(GroundSpeed, self.ground_speed)])?;
        crate::invalid::require_finite(&[
            (CenterNorth, self.center_north),
            (CenterEast, self.center_east),
            (Altitude, self.altitude),
            (Course, self.course),
            (ClimbRate, self.climb_rate),
        ])
    }
}

impl Reference for Line {
    fn at(&self, t: f64) -> RefPoint {
        let v = self.velocity();
        RefPoint {
            position: Vector3::new(self.center_north, self.center_east, -self.altitude) + v * t,
            velocity: v,
            acceleration: Vector3::zeros(),
            jerk: Vector3::zeros(),
        }
    }
}
