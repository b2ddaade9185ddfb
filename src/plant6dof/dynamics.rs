//! Rigid-body 6-DOF equations of motion with quaternion attitude (Beard & McLain ch. 3 and 4),
//! the Aerosonde's aerodynamic forces and moments with the blended flat-plate stall model, and
//! the motor/propeller thrust and torque.
//!
//! State (NED inertial frame, body frame x forward, y right, z down):
//!
//! ```text
//! p' = R(q) v                       position, NED, m
//! v' = f/m − ω × v                  ground velocity in body axes, m/s
//! q' = ½ q ⊗ (0, ω)                 attitude quaternion (body → NED)
//! ω' = J⁻¹ (M − ω × J ω)            body rates (p, q, r), rad/s
//! ```
//!
//! The quaternion is renormalised to unit length after every RK4 step (not by a norm-keeping
//! term in q'): the error after a step is O(h⁵) and renormalising removes it exactly, so the norm
//! stays 1 to rounding (≈ 1e-16) for any flight length.

use crate::airframe::GRAVITY;
use crate::steps::{rk4, Integrable};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::aerosonde::{Propeller, RigidAirframe};

/// Smallest airspeed used to make rates non-dimensional and to form α and β, m/s: keeps the
/// equations finite when a hostile master drives the aircraft to a standstill.
const MIN_AIRSPEED: f64 = 1.0;

/// The 13 states of the rigid body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidBodyState {
    /// (p_n, p_e, p_d), m.
    pub position: Vector3<f64>,
    /// Ground velocity in body axes (u, v, w), m/s.
    pub velocity: Vector3<f64>,
    /// Attitude quaternion (e0, e1, e2, e3) = (w, i, j, k), body → NED.
    pub attitude: Quaternion<f64>,
    /// Body rates (p, q, r), rad/s.
    pub rates: Vector3<f64>,
}

/// Actuator positions as the airframe sees them (after saturation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Surfaces {
    /// Elevator δ_e, rad (positive trailing edge down: nose down).
    pub elevator: f64,
    /// Aileron δ_a, rad (positive: right wing down).
    pub aileron: f64,
    /// Rudder δ_r, rad (positive: nose left).
    pub rudder: f64,
    /// Throttle δ_t ∈ [0, 1].
    pub throttle: f64,
}

impl Surfaces {
    /// The same deflections clamped to the airframe's limits and the throttle to [0, 1]; a NaN
    /// becomes the neutral position.
    pub fn saturated(&self, airframe: &RigidAirframe) -> Surfaces {
        let clamp = |x: f64, limit: f64| {
            if x.is_nan() {
                0.0
            } else {
                x.clamp(-limit, limit)
            }
        };
        let l = &airframe.limits;
        Surfaces {
            elevator: clamp(self.elevator, l.elevator),
            aileron: clamp(self.aileron, l.aileron),
            rudder: clamp(self.rudder, l.rudder),
            throttle: if self.throttle.is_nan() {
                0.0
            } else {
                self.throttle.clamp(0.0, 1.0)
            },
        }
    }
}

/// Air-relative quantities at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// Airspeed V_a, m/s.
    pub airspeed: f64,
    /// Angle of attack α = atan2(w_r, u_r), rad.
    pub alpha: f64,
    /// Sideslip β = asin(v_r/V_a), rad.
    pub beta: f64,
}

impl AirData {
    /// From the air velocity in body axes (u_r, v_r, w_r).
    pub fn from_air_velocity(v: &Vector3<f64>) -> Self {
        let airspeed = v.norm();
        let alpha = v.z.atan2(v.x);
        let beta = if airspeed > 0.0 {
            (v.y / airspeed).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        AirData {
            airspeed,
            alpha,
            beta,
        }
    }
}

/// Forces (N) and moments (N m) in body axes, with the parts worth reporting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    /// Propeller thrust T_p, N.
    pub thrust: f64,
    /// Lift F_lift, N.
    pub lift: f64,
}

/// σ(α) of the blended stall model (Beard & McLain eq. 4.10): 0 in the linear range, 1 beyond
/// stall.
pub fn stall_blend(airframe: &RigidAirframe, alpha: f64) -> f64 {
    let m = airframe.stall.rate;
    let a0 = airframe.stall.alpha0;
    // Written with e^(−x) of positive x only, so no exponential overflows for |α| near π.
    let x1 = -m * (alpha - a0);
    let x2 = m * (alpha + a0);
    let (e1, e2) = (x1.exp(), x2.exp());
    if !(e1.is_finite() && e2.is_finite()) {
        // Either exponential huge: σ → 1 (far beyond stall on that side).
        return 1.0;
    }
    (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2))
}

/// Lift coefficient C_L(α) without the rate and elevator terms: the linear C_L0 + C_Lα α
/// blended into flat-plate lift 2 sign(α) sin²α cos α beyond stall (eq. 4.9).
pub fn lift_coefficient(airframe: &RigidAirframe, alpha: f64) -> f64 {
    let l = &airframe.longitudinal;
    let sigma = stall_blend(airframe, alpha);
    let (s, c) = alpha.sin_cos();
    (1.0 - sigma) * (l.c_l_0 + l.c_l_alpha * alpha) + sigma * 2.0 * alpha.signum() * s * s * c
}

/// Drag coefficient C_D(α) of the polar, C_D_p + (C_L0 + C_Lα α)²/(π e AR) (eq. 4.11).
pub fn drag_coefficient(airframe: &RigidAirframe, alpha: f64) -> f64 {
    let l = &airframe.longitudinal;
    let cl = l.c_l_0 + l.c_l_alpha * alpha;
    l.c_d_p
        + cl * cl / (std::f64::consts::PI * airframe.oswald_efficiency * airframe.aspect_ratio())
}

/// Thrust T_p (N), torque Q_p (N m) and speed Ω (rad/s) of the motor and propeller at airspeed
/// `airspeed` and throttle δ_t (McLain's addendum to Beard & McLain ch. 4): the motor voltage
/// V_in = V_max δ_t; Ω is the positive root of the torque balance
/// `ρD⁵C_Q0/(4π²) Ω² + (ρD⁴C_Q1 V_a/(2π) + K_Q²/R) Ω + ρD³C_Q2 V_a² − K_Q V_in/R + K_Q i0 = 0`,
/// and T_p = ρ(Ω/2π)² D⁴ C_T(J), Q_p = ρ(Ω/2π)² D⁵ C_Q(J) with J = 2π V_a/(Ω D).
///
/// The speed controller does not brake: where the model would give negative thrust (the motor
/// driven by a windmilling propeller, far outside the fits' range of J) the propeller is taken
/// as folded, T_p = Q_p = 0. Throttle 0 is therefore the engine off.
pub fn propeller(p: &Propeller, density: f64, airspeed: f64, throttle: f64) -> (f64, f64, f64) {
    use std::f64::consts::PI;
    let d = p.diameter;
    let va = airspeed.max(0.0);
    let v_in = p.max_voltage * throttle;
    let a = density * d.powi(5) * p.c_q[0] / (4.0 * PI * PI);
    let b = density * d.powi(4) * p.c_q[1] * va / (2.0 * PI) + p.kq * p.kq / p.resistance;
    let c = density * d.powi(3) * p.c_q[2] * va * va - p.kq * v_in / p.resistance
        + p.kq * p.no_load_current;
    let disc = b * b - 4.0 * a * c;
    if throttle <= 0.0 || disc < 0.0 {
        return (0.0, 0.0, 0.0);
    }
    // The root (−b + √disc)/(2a) written to avoid cancellation when 4ac ≪ b².
    let omega = -2.0 * c / (b + disc.sqrt());
    if omega <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let j = 2.0 * PI * va / (omega * d);
    let c_t = p.c_t[0] + p.c_t[1] * j + p.c_t[2] * j * j;
    let c_q = p.c_q[0] + p.c_q[1] * j + p.c_q[2] * j * j;
    let n2 = (omega / (2.0 * PI)).powi(2);
    let thrust = density * n2 * d.powi(4) * c_t;
    if thrust <= 0.0 {
        return (0.0, 0.0, omega);
    }
    (thrust, density * n2 * d.powi(5) * c_q, omega)
}

/// Aerodynamic and propulsive forces and moments in body axes (gravity excluded), eqs. (4.18)
/// and (4.19) of Beard & McLain, for the air velocity `air` in body axes and body rates `rates`.
pub fn aero_loads(
    airframe: &RigidAirframe,
    air: &Vector3<f64>,
    rates: &Vector3<f64>,
    surfaces: &Surfaces,
) -> Loads {
    let ad = AirData::from_air_velocity(air);
    let va = ad.airspeed.max(MIN_AIRSPEED);
    let (alpha, beta) = (ad.alpha, ad.beta);
    let qbar_s = 0.5 * airframe.air_density * ad.airspeed * ad.airspeed * airframe.wing_area;
    let (b, c) = (airframe.wing_span, airframe.chord);
    let (p, q, r) = (rates.x, rates.y, rates.z);
    let lo = &airframe.longitudinal;
    let la = &airframe.lateral;
    let s = surfaces;

    let c_lift = lift_coefficient(airframe, alpha)
        + lo.c_l_q * c / (2.0 * va) * q
        + lo.c_l_delta_e * s.elevator;
    let c_drag = drag_coefficient(airframe, alpha)
        + lo.c_d_q * c / (2.0 * va) * q
        + lo.c_d_delta_e * s.elevator;
    let lift = qbar_s * c_lift;
    let drag = qbar_s * c_drag;
    let (sa, ca) = alpha.sin_cos();
    let hb = b / (2.0 * va);
    let side = qbar_s
        * (la.c_y_0
            + la.c_y_beta * beta
            + la.c_y_p * hb * p
            + la.c_y_r * hb * r
            + la.c_y_delta_a * s.aileron
            + la.c_y_delta_r * s.rudder);
    let (thrust, torque, _) = propeller(
        &airframe.propeller,
        airframe.air_density,
        ad.airspeed,
        s.throttle,
    );
    let force = Vector3::new(
        -ca * drag + sa * lift + thrust,
        side,
        -sa * drag - ca * lift,
    );

    let roll = qbar_s
        * b
        * (la.c_ell_0
            + la.c_ell_beta * beta
            + la.c_ell_p * hb * p
            + la.c_ell_r * hb * r
            + la.c_ell_delta_a * s.aileron
            + la.c_ell_delta_r * s.rudder);
    let pitch = qbar_s
        * c
        * (lo.c_m_0
            + lo.c_m_alpha * alpha
            + lo.c_m_q * c / (2.0 * va) * q
            + lo.c_m_delta_e * s.elevator);
    let yaw = qbar_s
        * b
        * (la.c_n_0
            + la.c_n_beta * beta
            + la.c_n_p * hb * p
            + la.c_n_r * hb * r
            + la.c_n_delta_a * s.aileron
            + la.c_n_delta_r * s.rudder);
    // The propeller's reaction torque on the airframe opposes its rotation about +x.
    let moment = Vector3::new(roll - torque, pitch, yaw);
    Loads {
        force,
        moment,
        thrust,
        lift,
    }
}

/// The inertia matrix J and its inverse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    pub j: Matrix3<f64>,
    pub j_inv: Matrix3<f64>,
}

impl Inertia {
    pub fn of(a: &RigidAirframe) -> Self {
        let j = Matrix3::new(a.jx, 0.0, -a.jxz, 0.0, a.jy, 0.0, -a.jxz, 0.0, a.jz);
        // Validated positive definite (RigidAirframe::validate), so the inverse exists.
        let j_inv = j.try_inverse().unwrap_or_else(Matrix3::identity);
        Inertia { j, j_inv }
    }
}

/// The attitude as a rotation (body → NED), normalising on the way (RK4 stages carry a
/// quaternion slightly off the unit sphere).
pub fn rotation(q: &Quaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(*q)
}

/// Air velocity in body axes for the ground velocity `state.velocity` and the wind `wind` (NED).
pub fn air_velocity(state: &RigidBodyState, wind: &Vector3<f64>) -> Vector3<f64> {
    state.velocity - rotation(&state.attitude).inverse_transform_vector(wind)
}

/// Time derivative of the state, with the surfaces and the wind held.
pub fn derivative(
    airframe: &RigidAirframe,
    inertia: &Inertia,
    state: &RigidBodyState,
    surfaces: &Surfaces,
    wind: &Vector3<f64>,
) -> RigidBodyState {
    let r = rotation(&state.attitude);
    let air = state.velocity - r.inverse_transform_vector(wind);
    let loads = aero_loads(airframe, &air, &state.rates, surfaces);
    let gravity = r.inverse_transform_vector(&Vector3::new(0.0, 0.0, airframe.mass * GRAVITY));
    let w = state.rates;
    let force = loads.force + gravity;
    RigidBodyState {
        position: r.transform_vector(&state.velocity),
        velocity: force / airframe.mass - w.cross(&state.velocity),
        attitude: state.attitude * Quaternion::from_imag(w) * 0.5,
        rates: inertia.j_inv * (loads.moment - w.cross(&(inertia.j * w))),
    }
}

impl Integrable for RigidBodyState {
    #[inline]
    fn add_scaled(&self, k: &Self, s: f64) -> Self {
        RigidBodyState {
            position: self.position + k.position * s,
            velocity: self.velocity + k.velocity * s,
            attitude: self.attitude + k.attitude * s,
            rates: self.rates + k.rates * s,
        }
    }
}

/// One classical RK4 step of `h` seconds with surfaces and wind held, then the quaternion
/// renormalised.
pub fn rk4_step(
    airframe: &RigidAirframe,
    inertia: &Inertia,
    x: &RigidBodyState,
    surfaces: &Surfaces,
    wind: &Vector3<f64>,
    h: f64,
) -> RigidBodyState {
    let mut next = rk4(x, h, |s| derivative(airframe, inertia, s, surfaces, wind));
    let norm = next.attitude.norm();
    if norm > 0.0 && norm.is_finite() {
        next.attitude /= norm;
    }
    next
}
