//! The backstepping law of Lemma 1, eqs. (4)–(7), with the autopilot-in-the-loop augmentation
//! of Theorem 1 (δ and ν, eq. (13)).
//!
//! Reading of Theorem 1 used here (docs/control-law.md §3): the design model sees w_c + δ as its
//! disturbance, δ = ℓ(η − η̂); ν = −(L_g f1)⁻¹ δ' is folded into α̂, i.e.
//!
//! ```text
//! e  = η̂ − η_r,  e' = f1(ξ̂) + w_c + δ − η_r'
//! α̂  = (L_g f1)⁻¹ (η_r'' − L_f2 f1 − δ' − (k1 + k2) e' − (1 + k1 k2) e)     (4) + (13)
//! z  = −(e' + k1 e),  z_φ = σ(φ̂) − α̂₃                                       (9), (5)
//! û1, û2 = α̂₁, α̂₂                                                            (6)
//! ∇σ û3 = α̂₃' + zᵀ (L_g f1) I₃ − k3 z_φ                                     (7)
//! ```
//!
//! so that e'' = −(k1 + k2) e' − (1 + k1 k2) e + L_g f1 I₃ z_φ and
//! V3' = −k1|e|² − k2|z|² − k3 z_φ² (12) holds for the augmented model.
//!
//! Open points, decided:
//! - **α̂₃' is implicit in û3.** α̂ depends on φ̂ (through g₂₂ = (g_c/V) cos φ̂), so the total
//!   derivative α̂₃' = A + B û3 with A = ∂α̂₃/∂t + ∂α̂₃/∂(η̂, ξ̂)·(η̂', ξ̂') and B = ∂α̂₃/∂φ̂. Eq. (7)
//!   is therefore solved for û3 exactly: û3 = (A + zᵀ L_g f1 I₃ − k3 z_φ)/(∇σ − B). Both A and B
//!   come from one dual-number pass with two directions. For the UAV, ∇σ − B =
//!   cos(φ̂ − φ_w)/cos φ_w (φ_w the wanted bank), well away from 0 near the manifold z_φ = 0.
//! - **δ' and δ''.** Over a communication step the measured position is extrapolated with the
//!   measured velocity, η(t) = η_k + v_k (t − t_k); then δ(t) = ℓ(η_k + v_k(t − t_k) − η̂) and
//!   δ' = ℓ(v_k − η̂') are exact derivatives of each other, and δ'' = −ℓ η̂'' exactly under the
//!   held-input assumption (η'' = 0 within a step). The dual pass differentiates δ' along the
//!   trajectory, so δ'' enters α̂₃' without a finite difference. The UAV's real acceleration
//!   only shows up as a jump of δ, δ' at the next sample (of size ℓ|η''|Δt²/2 and ℓ|η''|Δt).

use super::design_model::{DesignModel, Trig};
use super::dual::{cst3, dot, Dual, Real};
use super::envelope::Saturation;
use super::reference::RefPoint;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Gains of Lemma 1 and Theorem 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// k1 > 0, 1/s.
    pub k1: f64,
    /// k2 > 0, 1/s.
    pub k2: f64,
    /// k3 > 0, 1/s.
    pub k3: f64,
    /// ℓ ≥ 0, 1/s; 0 decouples the design model from the measurement (Lemma 1 exactly).
    pub ell: f64,
}

impl Default for Gains {
    /// The paper's gains (Section III-A).
    fn default() -> Self {
        Self {
            k1: 0.2,
            k2: 1.0,
            k3: 10.0,
            ell: 0.1,
        }
    }
}

impl Gains {
    /// The first gain that is not usable.
    pub fn validate(&self) -> Result<(), super::Invalid> {
        use super::Field::*;
        crate::invalid::require_positive(&[(K1, self.k1), (K2, self.k2), (K3, self.k3)])?;
        if !(self.ell.is_finite() && self.ell >= 0.0) {
            return Err(super::Invalid::new(
                Ell,
                format!(" must be >= 0, got {}", self.ell),
            ));
        }
        Ok(())
    }
}

/// The measurement held over a communication step (the extrapolation base of δ).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Held {
    /// t_k, s.
    pub time: f64,
    /// η(t_k), m.
    pub position: Vector3<f64>,
    /// η'(t_k) (measured or estimated), m/s.
    pub velocity: Vector3<f64>,
    /// w_c, m/s.
    pub wind: Vector3<f64>,
    /// With a link latency τ: the design model as it was when the aircraft received the
    /// commands it flies now, (η̂, η̂′)(t_k − τ); δ then compares η with it (docs (C2), (C3)).
    /// `None`: δ = ℓ(η − η̂) with the current η̂ (no latency, the paper's law).
    pub delayed_model: Option<DelayedModel>,
}

/// η̂(t_k − τ) and η̂′(t_k − τ), extrapolated linearly over the step like the measurement.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DelayedModel {
    /// η̂(t_k − τ), m.
    pub position: Vector3<f64>,
    /// η̂′(t_k − τ), m/s.
    pub velocity: Vector3<f64>,
}

impl Held {
    /// η(t) = η_k + v_k (t − t_k).
    pub fn position_at(&self, t: f64) -> Vector3<f64> {
        self.position + self.velocity * (t - self.time)
    }
}

/// State of the design model (η̂, ξ̂, φ̂).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelState {
    /// η̂, m.
    pub position: Vector3<f64>,
    /// ξ̂ (for the UAV: V_a, γ_a, ψ).
    pub xi: Vector3<f64>,
    /// φ̂.
    pub phi: f64,
}

/// Everything the law computes at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawOutput {
    /// η̂' (= f1 + w_c + δ).
    pub position_dot: Vector3<f64>,
    /// ξ̂'.
    pub xi_dot: Vector3<f64>,
    /// φ̂' = û3.
    pub phi_dot: f64,
    /// û = (û1, û2, û3) (for the UAV: thrust N, load factor, roll rate rad/s).
    pub inputs: Vector3<f64>,
    /// α̂ of eq. (4) (with ν folded in).
    pub alpha: Vector3<f64>,
    /// Total time derivative α̂₃' along the closed loop.
    pub alpha3_dot: f64,
    /// e = η̂ − η_r.
    pub e: Vector3<f64>,
    /// e'.
    pub e_dot: Vector3<f64>,
    /// z of eq. (9).
    pub z: Vector3<f64>,
    /// z_φ of eq. (5).
    pub z_phi: f64,
    /// δ = ℓ(η − η̂).
    pub delta: Vector3<f64>,
    /// δ'.
    pub delta_dot: Vector3<f64>,
    /// V3 of eq. (11).
    pub lyapunov: f64,
    /// −k1|e|² − k2|z|² − k3 z_φ², eq. (12) (the true V3' whenever no limit acts).
    pub lyapunov_dot: f64,
    /// Limits that acted.
    pub saturation: Saturation,
}

/// Intermediate results of the α̂ computation, in any scalar.
struct Chain<S> {
    alpha: Vector3<S>,
    e: Vector3<S>,
    e_dot: Vector3<S>,
    position_dot: Vector3<S>,
    delta: Vector3<S>,
    delta_dot: Vector3<S>,
    saturation: Saturation,
}

/// α̂ as a function of (t, η̂, ξ̂, φ̂) with the reference and the held inputs: written once, run in
/// `f64` for the value and in dual numbers for α̂₃'.
#[allow(clippy::too_many_arguments)]
fn chain<S: Real, M: DesignModel>(
    model: &M,
    gains: &Gains,
    t: S,
    eta: &Vector3<S>,
    xi: &Vector3<S>,
    phi: S,
    r: &[Vector3<S>; 3],
    held: &Held,
    cancel_delta_dot: bool,
    trig: &Trig<S>,
) -> Chain<S> {
    let c = S::cst;
    let ell = c(gains.ell);
    let measured_velocity = cst3::<S>(&held.velocity);
    let measured = cst3::<S>(&held.position) + measured_velocity * (t - c(held.time));
    let compared = match &held.delayed_model {
        None => *eta,
        // (C3): exogenous over the step, δ′ = ℓ(v_k − q_k), δ″ = 0.
        Some(d) => cst3::<S>(&d.position) + cst3::<S>(&d.velocity) * (t - c(held.time)),
    };
    let delta = (measured - compared) * ell;
    let position_dot = model.f1_with(xi, trig) + cst3(&held.wind) + delta;
    let e = *eta - r[0];
    let e_dot = position_dot - r[1];
    let delta_dot = match &held.delayed_model {
        None => (measured_velocity - position_dot) * ell,
        Some(d) => (measured_velocity - cst3::<S>(&d.velocity)) * ell,
    };
    let mut a = r[2] - e_dot * c(gains.k1 + gains.k2) - e * c(1.0 + gains.k1 * gains.k2);
    if cancel_delta_dot {
        a -= delta_dot; // ν of eq. (13)
    }
    let (alpha, saturation) = model.solve_alpha_with(xi, phi, &a, trig);
    Chain {
        alpha,
        e,
        e_dot,
        position_dot,
        delta,
        delta_dot,
        saturation,
    }
}

/// Evaluates the augmented law at time `t` and state `x`, with `reference` = η_r(t) and its
/// derivatives and the held measurement.
pub fn evaluate<M: DesignModel>(
    model: &M,
    gains: &Gains,
    t: f64,
    x: &ModelState,
    reference: &RefPoint,
    held: &Held,
) -> LawOutput {
    evaluate_with(model, gains, t, x, reference, held, true)
}

/// [`evaluate`], optionally without the ν term (only to show in a test what ν is for).
pub(crate) fn evaluate_with<M: DesignModel>(
    model: &M,
    gains: &Gains,
    t: f64,
    x: &ModelState,
    reference: &RefPoint,
    held: &Held,
    cancel_delta_dot: bool,
) -> LawOutput {
    let rp = [
        reference.position,
        reference.velocity,
        reference.acceleration,
    ];
    // The state's sines and cosines, once for both passes.
    let trig = Trig::of(&x.xi, x.phi);
    let ch = chain(
        model,
        gains,
        t,
        &x.position,
        &x.xi,
        x.phi,
        &rp,
        held,
        cancel_delta_dot,
        &trig,
    );
    let mut saturation = ch.saturation;
    let uc = Vector3::new(ch.alpha[0], ch.alpha[1], model.sigma_with(x.phi, &trig));
    let xi_dot = model.xi_dot_with(&x.xi, x.phi, &uc, &trig);

    // Dual pass: direction 0 = along (1, η̂', ξ̂', φ̂' = 0), direction 1 = ∂/∂φ̂.
    type D = Dual<2>;
    let dv = |v: &Vector3<f64>, d: &Vector3<f64>| Vector3::from_fn(|i, _| D::seeded(v[i], 0, d[i]));
    let rd = [
        dv(&reference.position, &reference.velocity),
        dv(&reference.velocity, &reference.acceleration),
        dv(&reference.acceleration, &reference.jerk),
    ];
    let (xi_d, phi_d) = (dv(&x.xi, &xi_dot), D::seeded(x.phi, 1, 1.0));
    let chd = chain(
        model,
        gains,
        D::seeded(t, 0, 1.0),
        &dv(&x.position, &ch.position_dot),
        &xi_d,
        phi_d,
        &rd,
        held,
        cancel_delta_dot,
        &trig.carried(&xi_d, phi_d),
    );
    let (a_part, b_part) = (chd.alpha[2].du[0], chd.alpha[2].du[1]);

    let k = gains;
    let z = -(ch.e_dot + ch.e * k.k1);
    let z_phi = uc[2] - ch.alpha[2];
    let lgf1_i3 = model
        .lie_g_f1_with(&x.xi, x.phi, &uc, &trig)
        .column(2)
        .into_owned();
    let mut den = model.dsigma_with(x.phi, &trig) - b_part;
    if den.abs() < 1e-3 {
        den = if den < 0.0 { -1e-3 } else { 1e-3 };
        saturation |= Saturation::SINGULAR;
    }
    let u3_law = (a_part + dot(&z, &lgf1_i3) - k.k3 * z_phi) / den;
    let (u3, s) = model.limit_attitude_rate(&x.xi, x.phi, u3_law);
    saturation |= s;

    let norm2 = |v: &Vector3<f64>| v.norm_squared();
    let mut out = LawOutput {
        position_dot: ch.position_dot,
        xi_dot,
        phi_dot: u3,
        inputs: Vector3::new(ch.alpha[0], ch.alpha[1], u3),
        alpha: ch.alpha,
        alpha3_dot: a_part + b_part * u3,
        e: ch.e,
        e_dot: ch.e_dot,
        z,
        z_phi,
        delta: ch.delta,
        delta_dot: ch.delta_dot,
        lyapunov: 0.5 * (norm2(&ch.e) + norm2(&z) + z_phi * z_phi),
        lyapunov_dot: -k.k1 * norm2(&ch.e) - k.k2 * norm2(&z) - k.k3 * z_phi * z_phi,
        saturation,
    };
    if !is_finite(&out) {
        // Last line of defence (never reached with finite inputs inside the guards): hold still.
        out = LawOutput {
            position_dot: model.f1(&x.xi) + held.wind,
            saturation: saturation | Saturation::SINGULAR,
            ..LawOutput::default()
        };
    }
    out
}

/// Whether every number of `o` is finite, without a branch a number: x · 0 is ±0 for a finite
/// x and NaN for ±∞ and NaN, so the sum of them all is 0 exactly when every one is finite.
fn is_finite(o: &LawOutput) -> bool {
    let v = |x: &Vector3<f64>| x[0] * 0.0 + x[1] * 0.0 + x[2] * 0.0;
    let scalars = [o.phi_dot, o.alpha3_dot, o.z_phi, o.lyapunov, o.lyapunov_dot];
    let sum = v(&o.position_dot)
        + v(&o.xi_dot)
        + v(&o.inputs)
        + v(&o.alpha)
        + v(&o.e)
        + v(&o.z)
        + v(&o.delta)
        + v(&o.delta_dot)
        + scalars.iter().map(|c| c * 0.0).sum::<f64>();
    sum == 0.0
}

/// x + h·ẋ, with ẋ taken from a law evaluation.
fn displaced(x: &ModelState, h: f64, d: &LawOutput) -> ModelState {
    ModelState {
        position: x.position + d.position_dot * h,
        xi: x.xi + d.xi_dot * h,
        phi: x.phi + d.phi_dot * h,
    }
}

/// One classical RK4 step of length `h` of the augmented design model with the measurement held,
/// followed by the envelope projection. Returns the new state and every limit that acted.
#[allow(clippy::too_many_arguments)]
pub fn integrate_step<M: DesignModel, R: super::reference::Reference>(
    model: &M,
    gains: &Gains,
    t: f64,
    h: f64,
    x: &ModelState,
    reference: &R,
    held: &Held,
) -> (ModelState, Saturation) {
    integrate_step_with(model, gains, t, h, x, reference, held, true)
}

/// [`integrate_step`], optionally without ν (tests only).
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_step_with<M: DesignModel, R: super::reference::Reference>(
    model: &M,
    gains: &Gains,
    t: f64,
    h: f64,
    x: &ModelState,
    reference: &R,
    held: &Held,
    cancel_delta_dot: bool,
) -> (ModelState, Saturation) {
    let f = |t: f64, x: &ModelState, r: &RefPoint| {
        evaluate_with(model, gains, t, x, r, held, cancel_delta_dot)
    };
    // The reference at the middle once for the two middle stages.
    let middle = t + 0.5 * h;
    let r_middle = reference.at(middle);
    let d1 = f(t, x, &reference.at(t));
    let d2 = f(middle, &displaced(x, 0.5 * h, &d1), &r_middle);
    let d3 = f(middle, &displaced(x, 0.5 * h, &d2), &r_middle);
    let d4 = f(t + h, &displaced(x, h, &d3), &reference.at(t + h));
    let w = h / 6.0;
    let mut next = ModelState {
        position: x.position
            + (d1.position_dot + (d2.position_dot + d3.position_dot) * 2.0 + d4.position_dot) * w,
        xi: x.xi + (d1.xi_dot + (d2.xi_dot + d3.xi_dot) * 2.0 + d4.xi_dot) * w,
        phi: x.phi + (d1.phi_dot + 2.0 * (d2.phi_dot + d3.phi_dot) + d4.phi_dot) * w,
    };
    let mut saturation = d1.saturation | d2.saturation | d3.saturation | d4.saturation;
    saturation |= model.project(&mut next.xi, &mut next.phi);
    (next, saturation)
}
