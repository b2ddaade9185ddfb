//! Reference trajectories η_d(t) with their first three derivatives (the law uses η_d'' in
//! eq. (4) and η_d''' in α̂₃' of eq. (7)).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// η(t) and its first three time derivatives (NED, m, m/s, m/s², m/s³).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RefPoint {
    /// η.
    pub position: Vector3<f64>,
    /// η'.
    pub velocity: Vector3<f64>,
    /// η''.
    pub acceleration: Vector3<f64>,
    /// η'''.
    pub jerk: Vector3<f64>,
}

/// A C³ reference trajectory.
pub trait Reference {
    /// η_d and its derivatives at time `t`, s.
    fn at(&self, t: f64) -> RefPoint;
}

/// The paper's inclined circular orbit, eq. (16), about a centre (north, east):
/// η_d = (c_n + R sin ω0 t, c_e + R cos ω0 t, −h0 + h_c sin ω0 t), ω0 = V_g/R for the paper's
/// counter-clockwise flight (seen from above), ω0 = −V_g/R clockwise: the same inclined plane
/// (down + h0 = (h_c/R)(north − c_n)), flown the other way round.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InclinedOrbit {
    /// R, m.
    pub radius: f64,
    /// V_g (horizontal ground speed along the orbit), m/s.
    pub ground_speed: f64,
    /// h0, m.
    pub altitude: f64,
    /// h_c, m.
    pub altitude_amplitude: f64,
    /// Centre north, m.
    pub center_north: f64,
    /// Centre east, m.
    pub center_east: f64,
    /// Fly clockwise seen from above (ω0 < 0).
    #[serde(default)]
    pub clockwise: bool,
}

impl Default for InclinedOrbit {
    fn default() -> Self {
        Self {
            radius: 200.0,
            ground_speed: 15.0,
            altitude: 100.0,
            altitude_amplitude: 5.0,
            center_north: 0.0,
            center_east: 0.0,
            clockwise: false,
        }
    }
}

impl InclinedOrbit {
    /// ω0 = ±V_g/R, rad/s (negative clockwise).
    pub fn angular_rate(&self) -> f64 {
        let w = self.ground_speed / self.radius;
        if self.clockwise {
            -w
        } else {
            w
        }
    }

    /// The first field that is not usable.
    pub fn validate(&self) -> Result<(), super::Invalid> {
        use super::Field::*;
        crate::invalid::require_positive(&[
            (Radius, self.radius),
            (GroundSpeed, self.ground_speed),
        ])?;
        crate::invalid::require_finite(&[
            (Altitude, self.altitude),
            (AltitudeAmplitude, self.altitude_amplitude),
            (CenterNorth, self.center_north),
            (CenterEast, self.center_east),
        ])
    }
}

impl Reference for InclinedOrbit {
    fn at(&self, t: f64) -> RefPoint {
        let w = self.angular_rate();
        // Reduce the phase first so that large t keeps full precision in sin/cos.
        let th = crate::angle::rem_euclid_tau(w * t);
        let (s, c) = th.sin_cos();
        let (r, h) = (self.radius, self.altitude_amplitude);
        let (w2, w3) = (w * w, w * w * w);
        RefPoint {
            position: Vector3::new(
                self.center_north + r * s,
                self.center_east + r * c,
                -self.altitude + h * s,
            ),
            velocity: Vector3::new(r * w * c, -r * w * s, h * w * c),
            acceleration: Vector3::new(-r * w2 * s, -r * w2 * c, -h * w2 * s),
            jerk: Vector3::new(-r * w3 * c, r * w3 * s, -h * w3 * c),
        }
    }
}

/// Degree-7 smoothstep S7(x) = 35x⁴ − 84x⁵ + 70x⁶ − 20x⁷ on [0, 1] (0 before, 1 after) and its
/// first three derivatives; C³ at both ends.
pub fn smoothstep7(x: f64) -> [f64; 4] {
    if x <= 0.0 {
        return [0.0; 4];
    }
    if x >= 1.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let (x2, x3) = (x * x, x * x * x);
    let x4 = x2 * x2;
    [
        x4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x))),
        x3 * (140.0 + x * (-420.0 + x * (420.0 - 140.0 * x))),
        x2 * (420.0 + x * (-1680.0 + x * (2100.0 - 840.0 * x))),
        x * (840.0 + x * (-5040.0 + x * (8400.0 - 4200.0 * x))),
    ]
}

/// Fades the initial error out of the reference (docs/control-law.md §5, extended to the velocity):
/// η_r(t) = η_d(t) + e0 b(t) + ė0 c(t), with b = 1 − S7((t − t0)/T_b) and c = (t − t0) b.
///
/// At t0, η_r = η̂(t0) and η_r' = η̂'(t0) (b(t0) = 1, c(t0) = 0, c'(t0) = 1); for t ≥ t0 + T_b,
/// η_r = η_d. η_r is C³ with closed-form derivatives, so Lemma 1 holds exactly for it and the
/// design model starts with e = e' = 0 instead of a 247 m step. T_b = 0 disables it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Blend {
    /// t0, s.
    pub start_time: f64,
    /// T_b, s (0 = no blending).
    pub duration: f64,
    /// e0 = η̂(t0) − η_d(t0), m.
    pub offset: Vector3<f64>,
    /// ė0 = η̂'(t0) − η_d'(t0), m/s.
    pub velocity_offset: Vector3<f64>,
}

impl Blend {
    /// The blended reference at t, given the unblended η_d(t).
    pub fn apply(&self, t: f64, base: RefPoint) -> RefPoint {
        if self.duration.is_nan() || self.duration <= 0.0 {
            return base;
        }
        let tau = t - self.start_time;
        if tau >= self.duration {
            return base;
        }
        let tb = self.duration;
        let s = smoothstep7(tau / tb);
        let b = [
            1.0 - s[0],
            -s[1] / tb,
            -s[2] / (tb * tb),
            -s[3] / (tb * tb * tb),
        ];
        // c = τ b for τ ≥ 0 (before t0 the blend is held at its t0 value: c = 0, b = 1).
        let tau_c = tau.max(0.0);
        let c = [
            tau_c * b[0],
            b[0] + tau_c * b[1],
            2.0 * b[1] + tau_c * b[2],
            3.0 * b[2] + tau_c * b[3],
        ];
        let (e, v) = (self.offset, self.velocity_offset);
        RefPoint {
            position: base.position + e * b[0] + v * c[0],
            velocity: base.velocity + e * b[1] + v * c[1],
            acceleration: base.acceleration + e * b[2] + v * c[2],
            jerk: base.jerk + e * b[3] + v * c[3],
        }
    }
}

/// A reference with the initial error faded out.
#[derive(Debug, Clone, Copy)]
pub struct Blended<'a, R: Reference> {
    /// η_d.
    pub base: &'a R,
    /// The fade.
    pub blend: &'a Blend,
}

impl<R: Reference> Reference for Blended<'_, R> {
    fn at(&self, t: f64) -> RefPoint {
        self.blend.apply(t, self.base.at(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Each derivative against a central difference of the one below.
    fn check_derivatives(r: &impl Reference, times: &[f64]) {
        let h = 1e-4;
        for &t in times {
            let (p, m, q) = (r.at(t), r.at(t - h), r.at(t + h));
            let d = |a: Vector3<f64>, b: Vector3<f64>| (a - b) / (2.0 * h);
            for k in 0..3 {
                assert_relative_eq!(p.velocity[k], d(q.position, m.position)[k], epsilon = 1e-5);
                assert_relative_eq!(
                    p.acceleration[k],
                    d(q.velocity, m.velocity)[k],
                    epsilon = 1e-5
                );
                assert_relative_eq!(
                    p.jerk[k],
                    d(q.acceleration, m.acceleration)[k],
                    epsilon = 1e-5
                );
            }
        }
    }

    #[test]
    fn orbit_is_eq16_with_consistent_derivatives() {
        let o = InclinedOrbit::default();
        let p = o.at(0.0);
        assert_eq!(p.position, Vector3::new(0.0, 200.0, -100.0));
        assert_relative_eq!(p.velocity.xy().norm(), 15.0, epsilon = 1e-12);
        check_derivatives(&o, &[0.0, 3.3, 50.0, 123.4]);
        // Large t stays exact to the phase reduction.
        assert!(o.at(1e9).position.iter().all(|x| x.is_finite()));
    }

    /// The blend of a start 60 m south and 240 m west of the orbit, 2 s into the flight, over
    /// 60 s.
    fn far_start_blend() -> Blend {
        Blend {
            start_time: 2.0,
            duration: 60.0,
            offset: Vector3::new(-60.0, -240.0, 0.0),
            velocity_offset: Vector3::new(0.0, 3.0, -0.375),
        }
    }

    #[test]
    fn blend_starts_on_the_model_and_ends_on_the_orbit() {
        let o = InclinedOrbit::default();
        let blend = far_start_blend();
        let r = Blended {
            base: &o,
            blend: &blend,
        };
        let (a, b) = (r.at(2.0), o.at(2.0));
        assert_relative_eq!(a.position, b.position + blend.offset, epsilon = 1e-12);
        assert_relative_eq!(
            a.velocity,
            b.velocity + blend.velocity_offset,
            epsilon = 1e-12
        );
        assert_relative_eq!(a.acceleration, b.acceleration, epsilon = 1e-12);
        assert_eq!(r.at(62.0), o.at(62.0));
        check_derivatives(&r, &[2.5, 20.0, 40.0, 61.9]);
        let s = smoothstep7(0.5);
        assert_relative_eq!(s[0], 0.5, epsilon = 1e-12);
    }

    /// The clockwise orbit is the same circle and plane flown the other way round: ω0 = −V_g/R,
    /// its position at t that of the counter-clockwise orbit at −t, its velocity reversed, at
    /// the same ground speed, with consistent derivatives.
    #[test]
    fn the_clockwise_orbit_is_the_same_orbit_flown_backwards() {
        let ccw = InclinedOrbit::default();
        let cw = InclinedOrbit {
            clockwise: true,
            ..ccw
        };
        assert_eq!(cw.angular_rate(), -ccw.ground_speed / ccw.radius);
        assert_eq!(ccw.angular_rate(), ccw.ground_speed / ccw.radius);
        for t in [0.0, 3.3, 50.0, 123.4] {
            let (a, b) = (cw.at(t), ccw.at(-t));
            assert_relative_eq!(a.position, b.position, epsilon = 1e-9);
            assert_relative_eq!(a.velocity, -b.velocity, epsilon = 1e-9);
            assert_relative_eq!(a.velocity.xy().norm(), 15.0, epsilon = 1e-12);
        }
        check_derivatives(&cw, &[0.0, 3.3, 50.0, 123.4]);
    }

    /// T_b = 0 (or not a positive number) disables the blend: the reference bit for bit; before
    /// t0 the blend is held at its start value (η_d + e0, η_d′ + ė0).
    #[test]
    fn no_blend_without_a_positive_duration_and_held_before_its_start() {
        let o = InclinedOrbit::default();
        let blend = |duration| Blend {
            start_time: 2.0,
            duration,
            offset: Vector3::new(-60.0, -240.0, 0.0),
            velocity_offset: Vector3::new(0.0, 3.0, -0.375),
        };
        for duration in [0.0, -0.0, -5.0, f64::NAN] {
            let b = blend(duration);
            for t in [1.0, 2.0, 10.0] {
                assert_eq!(b.apply(t, o.at(t)), o.at(t), "T_b = {duration}, t = {t}");
            }
        }
        let b = blend(60.0);
        let (a, base) = (b.apply(-3.0, o.at(-3.0)), o.at(-3.0));
        assert_eq!(a.position, base.position + b.offset);
        assert_eq!(a.velocity, base.velocity + b.velocity_offset);
        assert_eq!((a.acceleration, a.jerk), (base.acceleration, base.jerk));
    }

    /// Inside the blend, η_r − η_d = (e0 + (t − t0) ė0) (1 − S7((t − t0)/T_b)) with
    /// S7(x) = 35x⁴ − 84x⁵ + 70x⁶ − 20x⁷ (docs/control-law.md §5): at a quarter, half and
    /// three quarters of T_b.
    #[test]
    fn the_blend_fades_the_offsets_by_one_minus_s7() {
        let o = InclinedOrbit::default();
        let blend = far_start_blend();
        let s7 = |x: f64| 35.0 * x.powi(4) - 84.0 * x.powi(5) + 70.0 * x.powi(6) - 20.0 * x.powi(7);
        assert_relative_eq!(s7(0.5), 0.5, epsilon = 1e-15);
        for x in [0.25, 0.5, 0.75] {
            let tau = x * blend.duration;
            let t = blend.start_time + tau;
            let want = (blend.offset + blend.velocity_offset * tau) * (1.0 - s7(x));
            let got = blend.apply(t, o.at(t)).position - o.at(t).position;
            assert_relative_eq!(got, want, epsilon = 1e-9);
        }
    }
}
