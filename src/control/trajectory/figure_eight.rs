//! `figureEight`: a lemniscate of Gerono, level or inclined.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::control::reference::{RefPoint, Reference};

/// How much the traversal is sped up between the ends and the crossing (see [`FigureEight`]):
/// the value that makes the slowest ground speed the largest fraction (0.64) of the fastest
/// for a = b (0.47 without it), so the figure fits an airspeed window in wind.
pub const TIME_WARP: f64 = 0.21;

/// The lemniscate of Gerono in a frame turned by χ_0 about the centre (c_n, c_e):
///
/// x = a sin θ, y = ±(b/2) sin 2θ, η_d = (c_n + x cos χ_0 − y sin χ_0,
/// c_e + x sin χ_0 + y cos χ_0, −h0 + h_c sin θ),
///
/// with a = length/2 and b = width (the curve spans `length` along χ_0 and `width` across; the
/// minus sign mirrors it). At a uniform θ the ground speed would vary from 0.66 aω to 1.41 aω
/// (a = b); the curve is therefore traversed with the time warp
/// θ(φ) = φ − (ε/4) sin 4φ, φ = ω t, ω = 2π/T, ε = [`TIME_WARP`],
/// θ' = ω (1 − ε cos 4φ), θ'' = 4εω² sin 4φ, θ''' = 16εω³ cos 4φ, which slows the flight at
/// the crossing and the ends and speeds it up between (0.78 aω to 1.22 aω). Derivatives by the
/// chain rule, all in closed form: η' = P_θ θ', η'' = P_θθ θ'² + P_θ θ'',
/// η''' = P_θθθ θ'³ + 3 P_θθ θ' θ'' + P_θ θ'''. The crossing is straight (curvature 0); the
/// ends turn with radius b²/a.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FigureEight {
    /// Extent along χ_0, m (2a).
    pub length: f64,
    /// Extent across, m (b).
    pub width: f64,
    /// T, time for the whole figure, s.
    pub period: f64,
    /// h0, m.
    pub altitude: f64,
    /// h_c, m (0 = level).
    pub altitude_amplitude: f64,
    /// c_n, m.
    pub center_north: f64,
    /// c_e, m.
    pub center_east: f64,
    /// χ_0, direction of the long axis, rad.
    pub course: f64,
    /// Mirror the figure (the first lobe turns right instead of left).
    pub clockwise: bool,
}

impl FigureEight {
    /// ω, rad/s.
    pub fn angular_rate(&self) -> f64 {
        std::f64::consts::TAU / self.period
    }

    /// The first field that is not usable.
    pub fn validate(&self) -> Result<(), crate::control::Invalid> {
        use crate::control::Field::*;
        crate::invalid::require_positive(&[
            (Length, self.length),
            (Width, self.width),
            (Period, self.period),
        ])?;
        crate::invalid::require_finite(&[
            (Altitude, self.altitude),
            (AltitudeAmplitude, self.altitude_amplitude),
            (CenterNorth, self.center_north),
            (CenterEast, self.center_east),
            (Course, self.course),
        ])
    }
}

impl Reference for FigureEight {
    fn at(&self, t: f64) -> RefPoint {
        let w = self.angular_rate();
        let phi = crate::angle::rem_euclid_tau(w * t);
        let (s4, c4) = (4.0 * phi).sin_cos();
        let e = TIME_WARP;
        let th = phi - 0.25 * e * s4;
        let d = [
            w * (1.0 - e * c4),
            4.0 * e * w * w * s4,
            16.0 * e * w * w * w * c4,
        ];
        let (s1, c1) = th.sin_cos();
        let (s2, c2) = (2.0 * th).sin_cos();
        let (a, b, hc) = (0.5 * self.length, self.width, self.altitude_amplitude);
        let m = if self.clockwise { -1.0 } else { 1.0 };
        // P and its θ-derivatives in the local (x, y, down-offset) frame.
        let p = [
            Vector3::new(a * s1, m * 0.5 * b * s2, hc * s1),
            Vector3::new(a * c1, m * b * c2, hc * c1),
            Vector3::new(-a * s1, -m * 2.0 * b * s2, -hc * s1),
            Vector3::new(-a * c1, -m * 4.0 * b * c2, -hc * c1),
        ];
        let local = [
            p[0],
            p[1] * d[0],
            p[2] * (d[0] * d[0]) + p[1] * d[1],
            p[3] * (d[0] * d[0] * d[0]) + p[2] * (3.0 * d[0] * d[1]) + p[1] * d[2],
        ];
        let (sc, cc) = self.course.sin_cos();
        let turn = |v: Vector3<f64>| Vector3::new(v.x * cc - v.y * sc, v.x * sc + v.y * cc, v.z);
        RefPoint {
            position: Vector3::new(self.center_north, self.center_east, -self.altitude)
                + turn(local[0]),
            velocity: turn(local[1]),
            acceleration: turn(local[2]),
            jerk: turn(local[3]),
        }
    }
}
