//! The trajectory kinds η_d(t) the controller can fly, each behind [`Reference`] with its first
//! three derivatives in closed form (or from its spline), and the feasibility check run on
//! them before flight.
//!
//! - [`InclinedOrbit`]: the paper's eq. (16), either direction;
//! - [`line::Line`]: a straight line with a constant climb rate;
//! - [`racetrack::Racetrack`]: two straights, two half turns with smooth curvature ramps;
//! - [`figure_eight::FigureEight`]: a lemniscate of Gerono;
//! - [`waypoints::Waypoints`]: timed waypoints from a CSV file, interpolating quintic spline;
//! - [`InputHold`]: η_d and its derivatives arriving on inputs, held over a step as their
//!   Taylor polynomial.

pub mod feasibility;
pub mod figure_eight;
pub mod line;
pub mod racetrack;
pub mod waypoints;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::reference::{InclinedOrbit, RefPoint, Reference};
pub use feasibility::{check as check_feasibility, Feasibility};
pub use figure_eight::FigureEight;
pub use line::Line;
pub use racetrack::Racetrack;
pub use waypoints::Waypoints;

/// The values `trajectory.kind` takes, in the order of [`Trajectory`]'s variants.
pub const KINDS: &[&str] = &[
    "inclinedOrbit",
    "line",
    "racetrack",
    "figureEight",
    "file",
    "input",
];

/// η_d(t) from the `trajectory.input.*` inputs sampled at `time`: over a communication step
/// the reference is their Taylor polynomial
/// η_d(t) = p + v τ + a τ²/2 + j τ³/6, τ = t − time (η_d' = v + a τ + j τ²/2, …),
/// so the law sees a C³ reference within each step, whatever arrives between steps.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct InputHold {
    /// Time of the sample, s.
    pub time: f64,
    /// η_d, η_d', η_d'', η_d''' at `time` (NED).
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    pub jerk: Vector3<f64>,
}

impl InputHold {
    /// The hold of the sample `point` taken at `time`.
    pub fn new(time: f64, point: &RefPoint) -> Self {
        InputHold {
            time,
            position: point.position,
            velocity: point.velocity,
            acceleration: point.acceleration,
            jerk: point.jerk,
        }
    }
}

impl Reference for InputHold {
    fn at(&self, t: f64) -> RefPoint {
        let tau = t - self.time;
        let (p, v, a, j) = (self.position, self.velocity, self.acceleration, self.jerk);
        RefPoint {
            position: p + v * tau + a * (0.5 * tau * tau) + j * (tau * tau * tau / 6.0),
            velocity: v + a * tau + j * (0.5 * tau * tau),
            acceleration: a + j * tau,
            jerk: j,
        }
    }
}

/// The trajectory the controller tracks.
// Not boxed: the controller is cloned every step (rollback) and a box would allocate there.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Trajectory {
    InclinedOrbit(InclinedOrbit),
    Line(Line),
    Racetrack(Racetrack),
    FigureEight(FigureEight),
    File(Waypoints),
    Input(InputHold),
}

impl Default for Trajectory {
    fn default() -> Self {
        Trajectory::InclinedOrbit(InclinedOrbit::default())
    }
}

impl Trajectory {
    /// The `trajectory.kind` name of this trajectory.
    pub fn kind(&self) -> &'static str {
        KINDS[match self {
            Trajectory::InclinedOrbit(_) => 0,
            Trajectory::Line(_) => 1,
            Trajectory::Racetrack(_) => 2,
            Trajectory::FigureEight(_) => 3,
            Trajectory::File(_) => 4,
            Trajectory::Input(_) => 5,
        }]
    }

    /// The first field that is not usable.
    pub fn validate(&self) -> Result<(), crate::control::Invalid> {
        match self {
            Trajectory::InclinedOrbit(o) => o.validate(),
            Trajectory::Line(l) => l.validate(),
            Trajectory::Racetrack(r) => r.validate(),
            Trajectory::FigureEight(f) => f.validate(),
            Trajectory::File(w) => w.validate(),
            Trajectory::Input(h) => {
                let finite = [h.position, h.velocity, h.acceleration, h.jerk]
                    .iter()
                    .flat_map(|v| v.iter())
                    .chain([&h.time])
                    .all(|x| x.is_finite());
                if finite {
                    Ok(())
                } else {
                    Err(crate::control::Invalid::new(
                        crate::control::Field::TrajectoryKind,
                        format!(" input: the held sample is not finite: {h:?}"),
                    ))
                }
            }
        }
    }

    /// How long after `start` the feasibility check must look to see every flight condition
    /// the trajectory will ask for, s: one period for the repeating kinds (orbit, racetrack,
    /// figure-eight, looped file), to 1 s past the last row for a file (the straight line after
    /// it is one condition), 1 s for a line (constant). None for `input` (not known ahead).
    pub fn check_span(&self, start: f64) -> Option<f64> {
        match self {
            Trajectory::InclinedOrbit(o) => Some(std::f64::consts::TAU / o.angular_rate().abs()),
            Trajectory::Line(_) => Some(1.0),
            Trajectory::Racetrack(r) => Some(r.period()),
            Trajectory::FigureEight(f) => Some(f.period),
            Trajectory::File(w) => {
                let (a, b) = w.span();
                Some(if w.looped {
                    b - a
                } else {
                    (b - start).max(0.0) + 1.0
                })
            }
            Trajectory::Input(_) => None,
        }
    }
}

impl Reference for Trajectory {
    fn at(&self, t: f64) -> RefPoint {
        match self {
            Trajectory::InclinedOrbit(o) => o.at(t),
            Trajectory::Line(l) => l.at(t),
            Trajectory::Racetrack(r) => r.at(t),
            Trajectory::FigureEight(f) => f.at(t),
            Trajectory::File(w) => w.at(t),
            Trajectory::Input(h) => h.at(t),
        }
    }
}

#[cfg(test)]
mod fuzz;
#[cfg(test)]
mod tests;
