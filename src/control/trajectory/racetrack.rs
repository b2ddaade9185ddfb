//! `racetrack`: two parallel straights joined by two half turns whose curvature ramps in and
//! out smoothly, so that η_d'' (and η_d''') never jump.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::control::reference::{RefPoint, Reference};
use crate::control::Invalid;

/// Heading turned while the curvature ramps in (and again while it ramps out), rad: each half
/// turn is 30° of ramp, 120° of constant radius, 30° of ramp.
const RAMP_HEADING: f64 = std::f64::consts::PI / 6.0;

/// Cubic smoothstep S3(x) = 3x² − 2x³ and its derivative; the curvature ramp's shape.
fn s3(x: f64) -> (f64, f64) {
    (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x))
}

/// ∫₀ˣ S3 = x³ − x⁴/2 (G(1) = 1/2).
fn g3(x: f64) -> f64 {
    x * x * x * (1.0 - 0.5 * x)
}

/// What one piece of the lap is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum Piece {
    Straight,
    RampIn,
    Arc,
    RampOut,
}

const LAP: [Piece; 8] = [
    Piece::Straight,
    Piece::RampIn,
    Piece::Arc,
    Piece::RampOut,
    Piece::Straight,
    Piece::RampIn,
    Piece::Arc,
    Piece::RampOut,
];

/// The racetrack, flown at constant ground speed V_g along its arc length s = V_g t + L/2
/// (t = 0 is the middle of the first straight), in a frame turned by χ_0 about the centre.
///
/// Along s the course χ(s) has curvature κ(s) = χ'(s): 0 on the straights (length L),
/// σκ_m S3(u/ℓ) on a ramp in, σκ_m on the arc, σκ_m S3(1 − u/ℓ) on a ramp out (σ = +1 for right
/// turns, clockwise seen from above). With T = (cos χ, sin χ) and N = (−sin χ, cos χ):
///
/// η_d' = V_g T, η_d'' = V_g² κ N, η_d''' = V_g³ (κ' N − κ² T),
///
/// all in closed form; κ and κ' are continuous (S3 is C¹), so η_d'' and η_d''' are continuous
/// — a clothoid (linear κ ramp) would leave η_d''' jumping at each end of a ramp. The position
/// is T integrated along s: exact on straights and arcs, by 8 × 5-point Gauss–Legendre on the
/// ramps (error below 1e-12 m for the 30° ramps used). The ramp length ℓ = 2 (30°)/κ_m and
/// κ_m are chosen so that a half turn moves the flight path sideways by exactly the width W;
/// the turns are symmetric, so the lap closes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Racetrack {
    /// L, m.
    pub length: f64,
    /// W, distance between the straights, m.
    pub width: f64,
    /// V_g, m/s.
    pub ground_speed: f64,
    /// h0, m.
    pub altitude: f64,
    /// c_n, m.
    pub center_north: f64,
    /// c_e, m.
    pub center_east: f64,
    /// χ_0, course of the first straight, rad.
    pub course: f64,
    /// Right turns (true) or left turns.
    pub clockwise: bool,
    geometry: Geometry,
}

/// The lap laid out once: where each piece starts (arc length, local position, course).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Geometry {
    /// κ_m, 1/m.
    kappa_max: f64,
    /// ℓ, m.
    ramp: f64,
    /// Constant-radius arc length, m.
    arc: f64,
    /// Arc length of the whole lap, m.
    lap: f64,
    starts: [f64; 9],
    positions: [[f64; 2]; 8],
    courses: [f64; 8],
}

impl Racetrack {
    /// A racetrack with its geometry laid out; the parameters are checked first.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        length: f64,
        width: f64,
        ground_speed: f64,
        altitude: f64,
        center_north: f64,
        center_east: f64,
        course: f64,
        clockwise: bool,
    ) -> Result<Self, Invalid> {
        let mut r = Racetrack {
            length,
            width,
            ground_speed,
            altitude,
            center_north,
            center_east,
            course,
            clockwise,
            geometry: Geometry {
                kappa_max: 1.0,
                ramp: 2.0 * RAMP_HEADING,
                arc: std::f64::consts::PI - 2.0 * RAMP_HEADING,
                lap: 0.0,
                starts: [0.0; 9],
                positions: [[0.0; 2]; 8],
                courses: [0.0; 8],
            },
        };
        r.validate()?;
        // Lay the lap out with κ_m = 1 from the origin; a half turn then moves sideways by D;
        // positions scale with 1/κ_m, so κ_m = D / W gives the width asked for.
        r.layout();
        let side = r.geometry.positions[4][1] - r.geometry.positions[0][1];
        let kappa_max = side.abs() / width;
        r.geometry.kappa_max = kappa_max;
        r.geometry.ramp = 2.0 * RAMP_HEADING / kappa_max;
        r.geometry.arc = (std::f64::consts::PI - 2.0 * RAMP_HEADING) / kappa_max;
        r.layout();
        Ok(r)
    }

    /// Smallest turn radius 1/κ_m, m.
    pub fn turn_radius(&self) -> f64 {
        1.0 / self.geometry.kappa_max
    }

    /// Time for one lap, s.
    pub fn period(&self) -> f64 {
        self.geometry.lap / self.ground_speed
    }

    fn sigma(&self) -> f64 {
        if self.clockwise {
            1.0
        } else {
            -1.0
        }
    }

    fn length_of(&self, piece: Piece) -> f64 {
        match piece {
            Piece::Straight => self.length,
            Piece::RampIn | Piece::RampOut => self.geometry.ramp,
            Piece::Arc => self.geometry.arc,
        }
    }

    /// Piece starts: the first straight from (−L/2, −σW/2) along local x.
    fn layout(&mut self) {
        let sigma = self.sigma();
        let mut s = 0.0;
        let mut p = Vector2::new(-0.5 * self.length, -sigma * 0.5 * self.width);
        let mut chi = 0.0;
        for (k, &piece) in LAP.iter().enumerate() {
            self.geometry.starts[k] = s;
            self.geometry.positions[k] = [p.x, p.y];
            self.geometry.courses[k] = chi;
            let len = self.length_of(piece);
            let (dp, chi_end) = self.walk(piece, p, chi, len);
            p = dp;
            chi = chi_end;
            s += len;
        }
        self.geometry.starts[8] = s;
        self.geometry.lap = s;
    }

    /// Curvature, its arc-length derivative and the course at u into `piece` started at `chi0`.
    fn shape(&self, piece: Piece, chi0: f64, u: f64) -> (f64, f64, f64) {
        let g = &self.geometry;
        let k = self.sigma() * g.kappa_max;
        match piece {
            Piece::Straight => (0.0, 0.0, chi0),
            Piece::Arc => (k, 0.0, chi0 + k * u),
            Piece::RampIn => {
                let x = u / g.ramp;
                let (s, ds) = s3(x);
                (k * s, k * ds / g.ramp, chi0 + k * g.ramp * g3(x))
            }
            Piece::RampOut => {
                let x = u / g.ramp;
                let (s, ds) = s3(1.0 - x);
                (
                    k * s,
                    -k * ds / g.ramp,
                    chi0 + k * g.ramp * (0.5 - g3(1.0 - x)),
                )
            }
        }
    }

    /// Position and course after `u` metres of `piece` started at `p0` with course `chi0`.
    fn walk(&self, piece: Piece, p0: Vector2<f64>, chi0: f64, u: f64) -> (Vector2<f64>, f64) {
        let (_, _, chi) = self.shape(piece, chi0, u);
        let p = match piece {
            Piece::Straight => p0 + u * Vector2::new(chi0.cos(), chi0.sin()),
            Piece::Arc => {
                let k = self.sigma() * self.geometry.kappa_max;
                p0 + Vector2::new(chi.sin() - chi0.sin(), chi0.cos() - chi.cos()) / k
            }
            Piece::RampIn | Piece::RampOut => {
                p0 + gauss_legendre(u, |v| {
                    let (_, _, c) = self.shape(piece, chi0, v);
                    Vector2::new(c.cos(), c.sin())
                })
            }
        };
        (p, chi)
    }

    /// The first field that is not usable.
    pub fn validate(&self) -> Result<(), Invalid> {
        use crate::control::Field::*;
        crate::invalid::require_positive(&[
            (Length, self.length),
            (Width, self.width),
            (GroundSpeed, self.ground_speed),
        ])?;
        crate::invalid::require_finite(&[
            (Altitude, self.altitude),
            (CenterNorth, self.center_north),
            (CenterEast, self.center_east),
            (Course, self.course),
        ])?;
        let g = &self.geometry;
        if !(g.kappa_max.is_finite() && g.kappa_max > 0.0) {
            return Err(Invalid::new(
                TrajectoryKind,
                format!(" racetrack: its geometry is not finite: {g:?}"),
            ));
        }
        Ok(())
    }
}

/// ∫₀ᵘ f by composite 5-point Gauss–Legendre on 8 panels.
fn gauss_legendre(u: f64, f: impl Fn(f64) -> Vector2<f64>) -> Vector2<f64> {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    const PANELS: usize = 8;
    let h = u / PANELS as f64;
    let mut sum = Vector2::zeros();
    for p in 0..PANELS {
        let mid = (p as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(&W) {
            sum += f(mid + 0.5 * h * x) * *w;
        }
    }
    sum * (0.5 * h)
}

impl Reference for Racetrack {
    fn at(&self, t: f64) -> RefPoint {
        let g = &self.geometry;
        let v = self.ground_speed;
        let s = (v * t + 0.5 * self.length).rem_euclid(g.lap);
        let k = (0..8).rev().find(|&k| g.starts[k] <= s).unwrap_or(0);
        let u = s - g.starts[k];
        let p0 = Vector2::new(g.positions[k][0], g.positions[k][1]);
        let (kappa, dkappa, chi) = self.shape(LAP[k], g.courses[k], u);
        let (p, _) = self.walk(LAP[k], p0, g.courses[k], u);
        let tangent = Vector2::new(chi.cos(), chi.sin());
        let normal = Vector2::new(-chi.sin(), chi.cos());
        let local = [
            p,
            v * tangent,
            v * v * kappa * normal,
            v * v * v * (dkappa * normal - kappa * kappa * tangent),
        ];
        let (sc, cc) = self.course.sin_cos();
        let turn = |w: Vector2<f64>| Vector3::new(w.x * cc - w.y * sc, w.x * sc + w.y * cc, 0.0);
        RefPoint {
            position: Vector3::new(self.center_north, self.center_east, -self.altitude)
                + turn(local[0]),
            velocity: turn(local[1]),
            acceleration: turn(local[2]),
            jerk: turn(local[3]),
        }
    }
}
