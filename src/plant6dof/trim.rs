//! Trim and linearisation of the 6-DOF model.
//!
//! [`trim_level`] solves wings-level, constant-altitude flight at airspeed V_a for the angle of
//! attack α, the sideslip β and the four inputs (δ_e, δ_t, δ_a, δ_r) with Newton's method on the
//! six body accelerations (u', v', w', p', q', r') — the propeller torque makes the lateral
//! trim non-trivial (a little aileron and rudder, a little sideslip). Pitch θ = α makes the
//! flight level whatever β. The residual reached is reported ([`Trim::residual`]).
//!
//! [`TransferFunctions`] are the coefficients of the book's transfer functions at a trim
//! (Beard & McLain ch. 5): φ/δ_a = a_φ2/(s(s + a_φ1)), θ/δ_e = a_θ3/(s² + a_θ1 s + a_θ2),
//! V_a/δ_t = a_V2/(s + a_V1), plus the sideslip and Dutch-roll terms the yaw damper uses.
//! [`fastest_mode`] is the largest |λ| of the full 13-state Jacobian at the trim.

use crate::airframe::GRAVITY;
use nalgebra::{Quaternion, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::aerosonde::RigidAirframe;
use super::dynamics::{
    derivative, drag_coefficient, lift_coefficient, propeller, Inertia, RigidBodyState, Surfaces,
};

/// Residual below which the trim is accepted: the norm of the six body accelerations, in
/// m/s² and rad/s² (Newton reaches ~1e-12 on the Aerosonde).
pub const TRIM_TOLERANCE: f64 = 1e-9;

/// A trimmed flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trim {
    /// Airspeed V_a*, m/s.
    pub airspeed: f64,
    /// Angle of attack α* = pitch θ*, rad.
    pub alpha: f64,
    /// Sideslip β*, rad.
    pub beta: f64,
    /// Trim inputs (δ_e*, δ_a*, δ_r*, δ_t*).
    pub surfaces: Surfaces,
    /// Norm of the body accelerations at the solution, m/s² and rad/s² together.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl Trim {
    /// The rigid-body state of this trim at `position`, heading ψ = `heading`, in a steady
    /// `wind` (NED): the air velocity is the trim's, the ground velocity adds the wind.
    pub fn state(
        &self,
        position: Vector3<f64>,
        heading: f64,
        wind: &Vector3<f64>,
    ) -> RigidBodyState {
        let attitude = UnitQuaternion::from_euler_angles(0.0, self.alpha, heading);
        let v = self.airspeed;
        let (sa, ca) = self.alpha.sin_cos();
        let (sb, cb) = self.beta.sin_cos();
        let air = Vector3::new(v * ca * cb, v * sb, v * sa * cb);
        RigidBodyState {
            position,
            velocity: air + attitude.inverse_transform_vector(wind),
            attitude: *attitude.quaternion(),
            rates: Vector3::zeros(),
        }
    }
}

/// The unknowns (α, β, δ_e, δ_t, δ_a, δ_r) as a state and inputs, at heading 0, in still air.
fn unpack(x: &Vector6<f64>, airspeed: f64) -> (RigidBodyState, Surfaces) {
    let trim = Trim {
        airspeed,
        alpha: x[0],
        beta: x[1],
        surfaces: Surfaces::default(),
        residual: 0.0,
        iterations: 0,
    };
    let surfaces = Surfaces {
        elevator: x[2],
        throttle: x[3],
        aileron: x[4],
        rudder: x[5],
    };
    (
        trim.state(Vector3::zeros(), 0.0, &Vector3::zeros()),
        surfaces,
    )
}

fn accelerations(
    airframe: &RigidAirframe,
    inertia: &Inertia,
    x: &Vector6<f64>,
    v: f64,
) -> Vector6<f64> {
    let (state, surfaces) = unpack(x, v);
    let d = derivative(airframe, inertia, &state, &surfaces, &Vector3::zeros());
    Vector6::new(
        d.velocity.x,
        d.velocity.y,
        d.velocity.z,
        d.rates.x,
        d.rates.y,
        d.rates.z,
    )
}

/// Largest lift coefficient of the blended lift curve, and the α where it is reached (a scan
/// over 0..90° at 0.01°, then the peak).
pub fn max_lift(airframe: &RigidAirframe) -> (f64, f64) {
    let mut best = (f64::NEG_INFINITY, 0.0);
    for k in 0..=9000 {
        let alpha = (k as f64 * 0.01).to_radians();
        let cl = lift_coefficient(airframe, alpha);
        if cl > best.0 {
            best = (cl, alpha);
        }
    }
    best
}

/// Stall speed of level flight, m/s: the airspeed at which the largest lift coefficient (elevator
/// neutral) just carries the weight.
pub fn stall_speed(airframe: &RigidAirframe) -> f64 {
    let (cl_max, _) = max_lift(airframe);
    (2.0 * airframe.mass * GRAVITY / (airframe.air_density * airframe.wing_area * cl_max)).sqrt()
}

/// Solves wings-level constant-altitude flight at `airspeed`. `Err` (starting with the
/// airspeed, "25 m/s needs ...") names the condition that prevents it: below the stall speed, a surface or the throttle beyond its limit, or no
/// convergence.
pub fn trim_level(airframe: &RigidAirframe, airspeed: f64) -> Result<Trim, String> {
    airframe
        .validate()
        .map_err(|why| format!("RigidAirframe: {why}"))?;
    let inertia = Inertia::of(airframe);
    let v_stall = stall_speed(airframe);
    if !(airspeed.is_finite() && airspeed > v_stall) {
        return Err(format!(
            "{airspeed} m/s is below the stall speed of the airframe \
             ({v_stall:.2} m/s, C_L,max = {:.3})",
            max_lift(airframe).0
        ));
    }
    let (_, alpha_max) = max_lift(airframe);
    // Start: α from the linear lift that carries the weight, throttle from the thrust that
    // equals the polar's drag there (bisection: the thrust is flat at zero below the throttle
    // where the propeller starts to pull, so Newton needs a start above it).
    let lo = &airframe.longitudinal;
    let qs = 0.5 * airframe.air_density * airspeed * airspeed * airframe.wing_area;
    let alpha0 = ((airframe.mass * GRAVITY / qs - lo.c_l_0) / lo.c_l_alpha).clamp(-0.2, alpha_max);
    let drag = qs * drag_coefficient(airframe, alpha0);
    let thrust = |throttle: f64| {
        propeller(
            &airframe.propeller,
            airframe.air_density,
            airspeed,
            throttle,
        )
        .0
    };
    let (mut low, mut high) = (0.0, 2.0);
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if thrust(mid) < drag {
            low = mid;
        } else {
            high = mid;
        }
    }
    let mut x = Vector6::new(alpha0, 0.0, 0.0, high, 0.0, 0.0);
    let mut r = accelerations(airframe, &inertia, &x, airspeed);
    let mut iterations = 0;
    // Newton on the six accelerations with a central-difference Jacobian; stops at rounding
    // level (the accelerations are O(10) m/s², so ~1e-13 is the floor).
    while r.norm() > 1e-12 && iterations < 50 {
        iterations += 1;
        let mut jac = SMatrix::<f64, 6, 6>::zeros();
        for k in 0..6 {
            let h = 1e-6;
            let (mut up, mut down) = (x, x);
            up[k] += h;
            down[k] -= h;
            let column = (accelerations(airframe, &inertia, &up, airspeed)
                - accelerations(airframe, &inertia, &down, airspeed))
                / (2.0 * h);
            jac.set_column(k, &column);
        }
        let Some(dx) = jac.lu().solve(&-r) else {
            break;
        };
        // Damped (at most 0.1 rad, or 0.1 of throttle, per unknown), then halved until the
        // residual decreases.
        let mut scale = (0.1 / dx.amax()).min(1.0);
        let mut accepted = false;
        for _ in 0..20 {
            let mut next = x + dx * scale;
            next[0] = next[0].clamp(-0.5, alpha_max);
            let r_next = accelerations(airframe, &inertia, &next, airspeed);
            if r_next.norm() < r.norm() {
                x = next;
                r = r_next;
                accepted = true;
                break;
            }
            scale *= 0.5;
        }
        if !accepted {
            // No step reduces the residual: rounding level, or no solution.
            break;
        }
    }
    let residual = r.norm();
    let (_, surfaces) = unpack(&x, airspeed);
    if residual.is_nan() || residual > TRIM_TOLERANCE {
        return Err(format!(
            "{airspeed} m/s: no trim found, the body accelerations stay at \
             {residual:.3e} after {iterations} Newton iterations"
        ));
    }
    let limits = &airframe.limits;
    if surfaces.throttle > 1.0 {
        return Err(format!(
            "{airspeed} m/s needs throttle {:.3} > 1 (throttle \
             saturated: faster than the airframe's top speed in level flight)",
            surfaces.throttle
        ));
    }
    if surfaces.throttle < 0.0 {
        return Err(format!(
            "{airspeed} m/s needs throttle {:.3} < 0",
            surfaces.throttle
        ));
    }
    for (name, value, limit) in [
        ("elevator", surfaces.elevator, limits.elevator),
        ("aileron", surfaces.aileron, limits.aileron),
        ("rudder", surfaces.rudder, limits.rudder),
    ] {
        if value.abs() > limit {
            return Err(format!(
                "{airspeed} m/s needs {name} {value:.3} rad, beyond \
                 its limit {limit:.3} rad ({name} saturated)"
            ));
        }
    }
    Ok(Trim {
        airspeed,
        alpha: x[0],
        beta: x[1],
        surfaces,
        residual,
        iterations,
    })
}

/// Coefficients of the book's transfer functions at a trim (Beard & McLain ch. 5), and the
/// lateral stability derivatives of the Dutch-roll approximation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TransferFunctions {
    /// Roll: φ/δ_a = a_φ2/(s(s + a_φ1)); a_φ1 1/s, a_φ2 1/s².
    pub a_phi1: f64,
    pub a_phi2: f64,
    /// Pitch: θ/δ_e = a_θ3/(s² + a_θ1 s + a_θ2); 1/s, 1/s², 1/s².
    pub a_theta1: f64,
    pub a_theta2: f64,
    pub a_theta3: f64,
    /// Airspeed: V_a/δ_t = a_V2/(s + a_V1), and a_V3 = g cos(θ* − α*) of the pitch coupling.
    pub a_v1: f64,
    pub a_v2: f64,
    pub a_v3: f64,
    /// Sideslip: β/δ_r = a_β2/(s + a_β1).
    pub a_beta1: f64,
    pub a_beta2: f64,
    /// Dutch-roll derivatives (lateral state space, v and r): Y_v (1/s), N_v (1/(m s)),
    /// N_r (1/s), N_δr (1/s²).
    pub y_v: f64,
    pub n_v: f64,
    pub n_r: f64,
    pub n_delta_r: f64,
}

impl TransferFunctions {
    /// At `trim` of `airframe`.
    pub fn at(airframe: &RigidAirframe, trim: &Trim) -> Self {
        let a = airframe;
        let v = trim.airspeed;
        let rho = a.air_density;
        let (s, b, c) = (a.wing_area, a.wing_span, a.chord);
        let lo = &a.longitudinal;
        let la = &a.lateral;
        let (c_p_p, _) = a.roll_yaw_coefficients(la.c_ell_p, la.c_n_p);
        let (c_p_delta_a, _) = a.roll_yaw_coefficients(la.c_ell_delta_a, la.c_n_delta_a);
        let (_, c_r_beta) = a.roll_yaw_coefficients(la.c_ell_beta, la.c_n_beta);
        let (_, c_r_r) = a.roll_yaw_coefficients(la.c_ell_r, la.c_n_r);
        let (_, c_r_delta_r) = a.roll_yaw_coefficients(la.c_ell_delta_r, la.c_n_delta_r);
        let qsb = 0.5 * rho * v * v * s * b;
        let pitch = rho * v * v * c * s / (2.0 * a.jy);
        let t = trim.surfaces;
        let dt = 1e-5;
        let thrust = |va: f64, throttle: f64| propeller(&a.propeller, rho, va, throttle).0;
        let dthrust_dv = (thrust(v + dt, t.throttle) - thrust(v - dt, t.throttle)) / (2.0 * dt);
        let dthrust_dthrottle =
            (thrust(v, t.throttle + dt) - thrust(v, t.throttle - dt)) / (2.0 * dt);
        let c_d = drag_coefficient(a, trim.alpha) + lo.c_d_delta_e * t.elevator;
        TransferFunctions {
            a_phi1: -qsb * c_p_p * b / (2.0 * v),
            a_phi2: qsb * c_p_delta_a,
            a_theta1: -pitch * lo.c_m_q * c / (2.0 * v),
            a_theta2: -pitch * lo.c_m_alpha,
            a_theta3: pitch * lo.c_m_delta_e,
            a_v1: rho * v * s / a.mass * c_d - dthrust_dv / a.mass,
            a_v2: dthrust_dthrottle / a.mass,
            // Level trim: θ* − α* = 0.
            a_v3: GRAVITY,
            a_beta1: -rho * v * s * la.c_y_beta / (2.0 * a.mass),
            a_beta2: rho * v * s * la.c_y_delta_r / (2.0 * a.mass),
            y_v: rho * s * v * la.c_y_beta / (2.0 * a.mass),
            n_v: rho * s * b * v * c_r_beta / 2.0,
            n_r: rho * v * s * b * b * c_r_r / 4.0,
            n_delta_r: qsb * c_r_delta_r,
        }
    }
}

/// Largest |λ| (1/s) of the open-loop 13-state Jacobian at `trim` (inputs held): the fastest
/// mode the internal step must resolve. On the Aerosonde at 25 m/s it is the roll subsidence.
pub fn fastest_mode(airframe: &RigidAirframe, trim: &Trim) -> f64 {
    let inertia = Inertia::of(airframe);
    let x0 = trim.state(Vector3::zeros(), 0.0, &Vector3::zeros());
    let pack = |s: &RigidBodyState| -> SVector<f64, 13> {
        let q = s.attitude;
        SVector::<f64, 13>::from_column_slice(&[
            s.position.x,
            s.position.y,
            s.position.z,
            s.velocity.x,
            s.velocity.y,
            s.velocity.z,
            q.w,
            q.i,
            q.j,
            q.k,
            s.rates.x,
            s.rates.y,
            s.rates.z,
        ])
    };
    let unpack = |x: &SVector<f64, 13>| RigidBodyState {
        position: Vector3::new(x[0], x[1], x[2]),
        velocity: Vector3::new(x[3], x[4], x[5]),
        attitude: Quaternion::new(x[6], x[7], x[8], x[9]),
        rates: Vector3::new(x[10], x[11], x[12]),
    };
    let f = |x: &SVector<f64, 13>| {
        pack(&derivative(
            airframe,
            &inertia,
            &unpack(x),
            &trim.surfaces,
            &Vector3::zeros(),
        ))
    };
    let x = pack(&x0);
    let mut jac = SMatrix::<f64, 13, 13>::zeros();
    for k in 0..13 {
        let h = 1e-6;
        let (mut up, mut down) = (x, x);
        up[k] += h;
        down[k] -= h;
        jac.set_column(k, &((f(&up) - f(&down)) / (2.0 * h)));
    }
    jac.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}
