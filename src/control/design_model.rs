//! The generalized design model of Lemma 1, eqs. (1)–(3), and its fixed-wing instance
//! (Section III-A, eqs. (17)–(23)).
//!
//! ```text
//! η̂' = f1(ξ̂) + w_c            (1)
//! ξ̂' = f2(ξ̂, φ̂) + g(ξ̂, φ̂) û_c  (2)   û_c = (û1, û2, σ(φ̂))
//! φ̂' = û3                      (3)
//! ```
//!
//! Every function is generic over the scalar ([`Real`]) so that the law can be evaluated in
//! dual numbers and α̂₃' is exact. f2 and g also receive û_c: in the fixed-wing model the drag
//! (in f2) and the lift L = m g_c u_n (in g₃₃) depend on the applied load factor û₂. Lemma 1 goes
//! through unchanged as long as α̂ solves L_f2 f1 + L_g f1 α̂ = a *with f2, g evaluated at
//! û₂ = α̂₂* — which is what [`DesignModel::solve_alpha`] does.

use super::dual::{clamp_flag, dot, mat_mul, mat_vec, Real};
use super::envelope::{Envelope, Saturation};
use crate::airframe::{Airframe, GRAVITY};
use nalgebra::{Matrix3, Vector3};

/// Denominator guards: values below these are treated as these (and reported as singular).
pub const AIRSPEED_EPS: f64 = 0.5;
/// Smallest |cos| used in a division (cos γ̂, cos φ̂).
pub const COS_EPS: f64 = 1e-3;
/// Smallest load factor used in a division.
pub const LOAD_FACTOR_EPS: f64 = 1e-3;

/// sin and cos of ξ̂₂, ξ̂₃ and φ̂ (for the UAV γ̂, ψ̂ and φ̂) at the state of one law evaluation,
/// each as (sin, cos): computed once in `f64` ([`Trig::of`]) and carried into the dual pass with
/// the same values ([`Trig::carried`]), instead of again in every function that needs them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig<S> {
    /// (sin ξ̂₂, cos ξ̂₂).
    pub xi2: (S, S),
    /// (sin ξ̂₃, cos ξ̂₃).
    pub xi3: (S, S),
    /// (sin φ̂, cos φ̂).
    pub phi: (S, S),
}

impl<S: Real> Trig<S> {
    /// The sines and cosines of a state.
    #[inline]
    pub fn of(xi: &Vector3<S>, phi: S) -> Self {
        Self {
            xi2: (xi[1].sin(), xi[1].cos()),
            xi3: (xi[2].sin(), xi[2].cos()),
            phi: (phi.sin(), phi.cos()),
        }
    }
}

impl Trig<f64> {
    /// The same sines and cosines in a scalar whose real parts are this state's angles (the
    /// dual pass), bit for bit what [`Trig::of`] would compute there.
    #[inline]
    pub fn carried<S: Real>(&self, xi: &Vector3<S>, phi: S) -> Trig<S> {
        let both = |x: S, sin_cos: (f64, f64)| (x.sin_given(sin_cos), x.cos_given(sin_cos));
        Trig {
            xi2: both(xi[1], self.xi2),
            xi3: both(xi[2], self.xi3),
            phi: both(phi, self.phi),
        }
    }
}

/// A design model in the form of Lemma 1, eqs. (1)–(3).
///
/// Implementations supply f1, ∂f1/∂ξ, f2, g, σ, ∂σ/∂φ and the solution α̂ of eq. (4), each
/// given the sines and cosines of the state it is called at ([`Trig`], computed once an
/// evaluation by the law; a model that needs none ignores them); the same functions without
/// them compute them. Envelope hooks default to "no limits".
pub trait DesignModel {
    /// f1(ξ̂) of eq. (1): the ground velocity without wind.
    fn f1_with<S: Real>(&self, xi: &Vector3<S>, trig: &Trig<S>) -> Vector3<S>;
    /// The Jacobian ∂f1/∂ξ̂.
    fn df1_with<S: Real>(&self, xi: &Vector3<S>, trig: &Trig<S>) -> Matrix3<S>;
    /// f2(ξ̂, φ̂) of eq. (2), evaluated at the applied intermediate input û_c.
    fn f2_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Vector3<S>;
    /// g(ξ̂, φ̂) of eq. (2), evaluated at the applied intermediate input û_c.
    fn g_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Matrix3<S>;
    /// σ(φ̂), the attitude map of û_c₃.
    fn sigma_with<S: Real>(&self, phi: S, trig: &Trig<S>) -> S;
    /// ∂σ/∂φ̂ (∇σ of Lemma 1).
    fn dsigma_with<S: Real>(&self, phi: S, trig: &Trig<S>) -> S;
    /// α̂ of eq. (4): the û_c with L_f2 f1 + L_g f1 û_c = `a`, where `a` is the wanted
    /// d/dt f1. Envelope limits (if any) act here and are reported.
    fn solve_alpha_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        a: &Vector3<S>,
        trig: &Trig<S>,
    ) -> (Vector3<S>, Saturation);

    /// f1 (its sines and cosines computed; f1 and ∂f1/∂ξ̂ read only those of ξ̂).
    fn f1<S: Real>(&self, xi: &Vector3<S>) -> Vector3<S> {
        self.f1_with(xi, &Trig::of(xi, S::cst(0.0)))
    }
    /// ∂f1/∂ξ̂.
    fn df1<S: Real>(&self, xi: &Vector3<S>) -> Matrix3<S> {
        self.df1_with(xi, &Trig::of(xi, S::cst(0.0)))
    }
    /// f2.
    fn f2<S: Real>(&self, xi: &Vector3<S>, phi: S, uc: &Vector3<S>) -> Vector3<S> {
        self.f2_with(xi, phi, uc, &Trig::of(xi, phi))
    }
    /// g.
    fn g<S: Real>(&self, xi: &Vector3<S>, phi: S, uc: &Vector3<S>) -> Matrix3<S> {
        self.g_with(xi, phi, uc, &Trig::of(xi, phi))
    }
    /// σ.
    fn sigma<S: Real>(&self, phi: S) -> S {
        self.sigma_with(phi, &Trig::of(&Vector3::repeat(S::cst(0.0)), phi))
    }
    /// ∂σ/∂φ̂.
    fn dsigma<S: Real>(&self, phi: S) -> S {
        self.dsigma_with(phi, &Trig::of(&Vector3::repeat(S::cst(0.0)), phi))
    }
    /// α̂ of eq. (4).
    fn solve_alpha<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        a: &Vector3<S>,
    ) -> (Vector3<S>, Saturation) {
        self.solve_alpha_with(xi, phi, a, &Trig::of(xi, phi))
    }

    /// L_g f1 = (∂f1/∂ξ) g.
    fn lie_g_f1<S: Real>(&self, xi: &Vector3<S>, phi: S, uc: &Vector3<S>) -> Matrix3<S> {
        self.lie_g_f1_with(xi, phi, uc, &Trig::of(xi, phi))
    }
    /// L_g f1 with the sines and cosines given.
    fn lie_g_f1_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Matrix3<S> {
        mat_mul(&self.df1_with(xi, trig), &self.g_with(xi, phi, uc, trig))
    }
    /// L_f2 f1 = (∂f1/∂ξ) f2.
    fn lie_f2_f1<S: Real>(&self, xi: &Vector3<S>, phi: S, uc: &Vector3<S>) -> Vector3<S> {
        let trig = Trig::of(xi, phi);
        mat_vec(&self.df1_with(xi, &trig), &self.f2_with(xi, phi, uc, &trig))
    }
    /// ξ̂' of eq. (2).
    fn xi_dot<S: Real>(&self, xi: &Vector3<S>, phi: S, uc: &Vector3<S>) -> Vector3<S> {
        self.xi_dot_with(xi, phi, uc, &Trig::of(xi, phi))
    }
    /// ξ̂' with the sines and cosines given.
    fn xi_dot_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Vector3<S> {
        self.f2_with(xi, phi, uc, trig) + mat_vec(&self.g_with(xi, phi, uc, trig), uc)
    }

    /// Limits the attitude input û3 (default: none).
    fn limit_attitude_rate(&self, _xi: &Vector3<f64>, _phi: f64, u3: f64) -> (f64, Saturation) {
        (u3, Saturation::NONE)
    }
    /// Projects a state into the envelope after an integration step (default: none).
    fn project(&self, _xi: &mut Vector3<f64>, _phi: &mut f64) -> Saturation {
        Saturation::NONE
    }
}

/// α̂ = (L_g f1)⁻¹ (a − L_f2 f1) by the adjugate, for models whose f2 and g do not depend on û_c.
/// A near-singular L_g f1 is regularised (and reported) instead of producing Inf.
pub fn solve_alpha_affine<M: DesignModel, S: Real>(
    model: &M,
    xi: &Vector3<S>,
    phi: S,
    a: &Vector3<S>,
) -> (Vector3<S>, Saturation) {
    let zero = Vector3::new(S::cst(0.0), S::cst(0.0), S::cst(0.0));
    let m = model.lie_g_f1(xi, phi, &zero);
    let rhs = *a - model.lie_f2_f1(xi, phi, &zero);
    let c = |r: usize, k: usize| m[(r, k)];
    // Cofactors; inverse = adj / det.
    let adj = Matrix3::new(
        c(1, 1) * c(2, 2) - c(1, 2) * c(2, 1),
        c(0, 2) * c(2, 1) - c(0, 1) * c(2, 2),
        c(0, 1) * c(1, 2) - c(0, 2) * c(1, 1),
        c(1, 2) * c(2, 0) - c(1, 0) * c(2, 2),
        c(0, 0) * c(2, 2) - c(0, 2) * c(2, 0),
        c(0, 2) * c(1, 0) - c(0, 0) * c(1, 2),
        c(1, 0) * c(2, 1) - c(1, 1) * c(2, 0),
        c(0, 1) * c(2, 0) - c(0, 0) * c(2, 1),
        c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0),
    );
    let mut det = c(0, 0) * adj[(0, 0)] + c(0, 1) * adj[(1, 0)] + c(0, 2) * adj[(2, 0)];
    let mut sat = Saturation::NONE;
    if det.re().abs() < 1e-9 {
        det = S::cst(if det.re() < 0.0 { -1e-9 } else { 1e-9 });
        sat |= Saturation::SINGULAR;
    }
    let alpha = mat_vec(&adj, &rhs);
    (
        Vector3::new(alpha[0] / det, alpha[1] / det, alpha[2] / det),
        sat,
    )
}

/// The fixed-wing UAV of Section III-A in coordinated flight, eqs. (17)–(23):
/// ξ̂ = (V_a, γ_a, ψ), φ̂ = φ, û = (u_τ, u_n, u_φ), σ = sin.
///
/// ```text
/// f1 = (V cosψ cosγ, V sinψ cosγ, −V sinγ)
/// f2 = (−D/m − g_c sinγ, −(g_c/V) cosγ, 0)
/// g  = diag(1/m, (g_c/V) cosφ, L/(m V cosγ)),   L = m g_c u_n
/// ```
///
/// Decisions on what the paper leaves open:
/// - **Lift in g₃₃**: L = m g_c û₂ with û₂ = α̂₂, the load factor the law applies. α̂₂ follows
///   from the γ̂-row alone (it does not involve L), α̂₃ then divides by it; the dual-number
///   derivative of α̂₃ carries this dependence automatically.
/// - **Drag in f2**: the airframe's polar [`Airframe::drag`]`(V, u_n)` at the applied load factor,
///   so the commanded thrust is what the aircraft would really need; the polar's coefficients
///   are parameters (the [`Airframe`]). For dual numbers it is evaluated through its exact
///   scaling D(V, n) = V² D(1, 0) + (n²/V²)(D(1, 1) − D(1, 0)) (checked against
///   `Airframe::drag` in a test), so the polar is not restated here.
///
/// **Priority when the airspeed row is limited** (thrust at 0 or at its maximum, or the airspeed
/// governor of layer 1 acting): the wanted acceleration `a` is split onto the wind axes
/// (e_V, e_γ, e_ψ) and each row realises its share; e_V and e_γ both have a horizontal and a
/// vertical part whenever γ̂ ≠ 0. Realising only the e_γ share when the e_V share is cut off
/// is what made the model limit-cycle in turbulence (seed 2, t ≈ 230–260 s): ahead of the
/// reference at idle thrust the law wants an along-track deceleration a = −A t_h; its e_γ share
/// A sinγ/V pitches a descending model *down* further — a steeper dive does cut the horizontal
/// speed — but at idle the dive speeds V̂_a up (−g sinγ), the model gets further ahead, A grows:
/// positive feedback that ran γ̂ to −15° (V̂_a 11 → 19 m/s, 38 m ahead), then the vertical error
/// flipped it to +15°, period ≈ 10 s. So the γ-row is re-solved for the *vertical* share of
/// `a` given the V̂_a' that will really happen: flight path keeps priority, the along-track
/// share is what is given up (V̂_a floats with the energy available, within the airspeed
/// governor). The correction −tanγ (V'_real − V'_wanted)/V vanishes when no limit acts, so
/// Lemma 1 is untouched (the drag at the corrected load factor comes from one fixed-point pass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedWingUav {
    /// Mass, drag polar, stall limit, thrust limit (to read: a model is made by [`Self::new`],
    /// which derives the constants below from them).
    pub airframe: Airframe,
    /// Flight envelope of the design model (to read, as the airframe).
    pub envelope: Envelope,
    /// What the law needs of them, computed once ([`Self::new`]): D(1, 0), D(1, 1) − D(1, 0),
    /// the stall load factor at 1 m/s and cos φ_max.
    parasitic: f64,
    induced: f64,
    stall_per_v2: f64,
    cos_roll_max: f64,
}

impl FixedWingUav {
    /// The UAV with the given airframe and envelope.
    pub fn new(airframe: Airframe, envelope: Envelope) -> Self {
        let parasitic = airframe.drag(1.0, 0.0);
        Self {
            airframe,
            envelope,
            parasitic,
            induced: airframe.drag(1.0, 1.0) - parasitic,
            stall_per_v2: airframe.max_load_factor(1.0),
            cos_roll_max: envelope.max_roll.cos(),
        }
    }

    /// Drag D(V_a, u_n), N, from [`Airframe::drag`] (see the type's documentation).
    pub fn drag<S: Real>(&self, airspeed: S, load_factor: S) -> S {
        let v2 = airspeed * airspeed;
        v2 * S::cst(self.parasitic) + load_factor * load_factor / v2 * S::cst(self.induced)
    }

    /// Stall limit on the load factor at airspeed V_a, from [`Airframe::max_load_factor`]
    /// (which is ∝ V²).
    pub fn stall_load_factor<S: Real>(&self, airspeed: S) -> S {
        airspeed * airspeed * S::cst(self.stall_per_v2)
    }

    /// Upper load-factor bound at V_a: min(n_max, stall), never below n_min.
    fn load_factor_ceiling<S: Real>(&self, airspeed: S) -> S {
        let env = &self.envelope;
        self.stall_load_factor(airspeed)
            .min(S::cst(env.max_load_factor))
            .max(S::cst(env.min_load_factor))
    }
}

impl DesignModel for FixedWingUav {
    fn f1_with<S: Real>(&self, xi: &Vector3<S>, trig: &Trig<S>) -> Vector3<S> {
        let v = xi[0];
        let ((sg, cg), (sp, cp)) = (trig.xi2, trig.xi3);
        let vc = v * cg;
        Vector3::new(vc * cp, vc * sp, -(v * sg))
    }

    fn df1_with<S: Real>(&self, xi: &Vector3<S>, trig: &Trig<S>) -> Matrix3<S> {
        let v = xi[0];
        let ((sg, cg), (sp, cp)) = (trig.xi2, trig.xi3);
        let zero = S::cst(0.0);
        Matrix3::new(
            cp * cg,
            -(v * cp * sg),
            -(v * sp * cg),
            sp * cg,
            -(v * sp * sg),
            v * cp * cg,
            -sg,
            -(v * cg),
            zero,
        )
    }

    fn f2_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        _phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Vector3<S> {
        let v = xi[0].max(S::cst(AIRSPEED_EPS));
        let (sg, cg) = trig.xi2;
        let gc = S::cst(GRAVITY);
        Vector3::new(
            -(self.drag(v, uc[1]) / S::cst(self.airframe.mass)) - gc * sg,
            -(gc / v * cg),
            S::cst(0.0),
        )
    }

    fn g_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        _phi: S,
        uc: &Vector3<S>,
        trig: &Trig<S>,
    ) -> Matrix3<S> {
        let v = xi[0].max(S::cst(AIRSPEED_EPS));
        let cg = trig.xi2.1.max(S::cst(COS_EPS));
        let gc = S::cst(GRAVITY);
        let zero = S::cst(0.0);
        // L/(m V cosγ) with L = m g_c u_n.
        let g33 = gc * uc[1] / (v * cg);
        Matrix3::new(
            S::cst(1.0 / self.airframe.mass),
            zero,
            zero,
            zero,
            gc / v * trig.phi.1,
            zero,
            zero,
            zero,
            g33,
        )
    }

    fn sigma_with<S: Real>(&self, _phi: S, trig: &Trig<S>) -> S {
        trig.phi.0
    }

    fn dsigma_with<S: Real>(&self, _phi: S, trig: &Trig<S>) -> S {
        trig.phi.1
    }

    /// Closed form of eq. (4): ∂f1/∂ξ = R diag(1, V, V cosγ) with R orthonormal
    /// (e_V, e_γ, e_ψ), so the wanted ξ̂' is (e_V·a, e_γ·a/V, e_ψ·a/(V cosγ)); then the rows of
    /// (2) are solved in the order u_n (γ-row), sinφ (ψ-row, divides by L ∝ u_n), u_τ (V-row,
    /// drag at u_n). Envelope layers 1–2 act here.
    fn solve_alpha_with<S: Real>(
        &self,
        xi: &Vector3<S>,
        _phi: S,
        a: &Vector3<S>,
        trig: &Trig<S>,
    ) -> (Vector3<S>, Saturation) {
        let env = &self.envelope;
        let c = S::cst;
        let mut sat = Saturation::NONE;
        let (v, gam) = (xi[0], xi[1]);
        sat.set_if(v.re() < AIRSPEED_EPS, Saturation::SINGULAR);
        let v_s = v.max(c(AIRSPEED_EPS));
        let ((sg, cg), (sp, cp)) = (trig.xi2, trig.xi3);
        sat.set_if(cg.re() < COS_EPS, Saturation::SINGULAR);
        let cg_s = cg.max(c(COS_EPS));

        let e_v = Vector3::new(cp * cg, sp * cg, -sg);
        let e_g = Vector3::new(-(cp * sg), -(sp * sg), -cg);
        let e_p = Vector3::new(-sp, cp, c(0.0));
        let v_dot = dot(&e_v, a);
        let gam_dot = dot(&e_g, a) / v_s;
        let psi_dot = dot(&e_p, a) / (v_s * cg_s);

        // Layer 1: rate governor on V̂_a.
        let lv = c(env.airspeed_recovery_rate);
        let (v_dot_gov, hit) = clamp_flag(
            v_dot,
            lv * (c(env.min_airspeed) - v),
            lv * (c(env.max_airspeed) - v),
        );
        sat.set_if(hit, Saturation::AIRSPEED);

        let gc = c(GRAVITY);
        let m = c(self.airframe.mass);
        let cphi = trig.phi.1;
        sat.set_if(cphi.re() < COS_EPS, Saturation::SINGULAR);
        let cphi_s = cphi.max(c(COS_EPS));
        let n_hi = self.load_factor_ceiling(v_s);
        let lg = c(env.flight_path_recovery_rate);
        // Layer 2: load factor from the γ-row, γ' = (g_c/V)(u_n cosφ − cosγ), after the γ̂ rate
        // governor of layer 1. What does not depend on the load factor is computed once here
        // (the same operations, in the same order, as inline).
        let gamma_row = GammaRow {
            gam_dot_lo: lg * (c(-env.max_flight_path_angle) - gam),
            gam_dot_hi: lg * (c(env.max_flight_path_angle) - gam),
            v_s,
            gc,
            cg,
            cphi_s,
            n_lo: c(env.min_load_factor),
            n_hi,
        };
        // self.drag(v_s, n) with V² and its parasitic term once.
        let v2 = v_s * v_s;

        // Priority when the V-row cannot do what is wanted (see the type's documentation): the
        // V̂_a' that will really happen is v_real; the part of `a` lost along e_V,
        // (v_real − v_dot) e_V, has the vertical component −sinγ (v_real − v_dot); the γ-row
        // makes it up, so the wanted vertical acceleration is still realised and only the
        // along-track part is given up: γ' = γ'_wanted − tanγ (v_real − v_dot)/V.
        // Zero whenever neither the airspeed governor nor the thrust limit acts.
        // The drag depends on the load factor and so on the corrected γ': one more pass makes
        // the vertical share exact to ~1e-4 m/s² (the first alone leaves ~5e-3).
        let row = VRow {
            v_s,
            v2,
            parasitic: v2 * c(self.parasitic),
            induced: c(self.induced),
            weight_and_rate: m * (v_dot_gov + gc * sg),
            max_thrust: c(self.airframe.max_thrust),
            m,
            weight: gc * sg,
            tan_gam: sg / cg_s,
            v_dot,
            gam_dot,
        };
        let (n0, _, _) = gamma_row.load_factor(gam_dot);
        let (n1, _, _) = gamma_row.load_factor(row.corrected(n0));
        let gam_dot = row.corrected(n1);

        let (n, hit_g, hit_n) = gamma_row.load_factor(gam_dot);
        sat.set_if(hit_g, Saturation::FLIGHT_PATH);
        sat.set_if(hit_n, Saturation::LOAD_FACTOR);
        let n_s = n.max(c(LOAD_FACTOR_EPS));

        // Wanted sinφ from the ψ-row, ψ' = g_c u_n sinφ/(V cosγ). The bank limit is the
        // smaller of max_roll and the bank at which a level turn reaches the load-factor ceiling.
        let sin_wanted = v_s * cg_s * psi_dot / (gc * n_s);
        let (cos_lim, _) = clamp_flag(cg / n_hi, c(self.cos_roll_max), c(1.0));
        let sin_lim = (c(1.0) - cos_lim * cos_lim).sqrt();
        let (sin_phi, hit) = clamp_flag(sin_wanted, -sin_lim, sin_lim);
        sat.set_if(hit, Saturation::ROLL);

        // Thrust from the V-row, V' = (u_τ − D)/m − g_c sinγ.
        let (thrust, hit) = row.thrust(row.drag(n));
        sat.set_if(hit, Saturation::THRUST);
        (Vector3::new(thrust, n, sin_phi), sat)
    }

    fn limit_attitude_rate(&self, _xi: &Vector3<f64>, phi: f64, u3: f64) -> (f64, Saturation) {
        let env = &self.envelope;
        let lo = (-env.max_roll_rate).max(env.roll_recovery_rate * (-env.max_roll - phi));
        let hi = env
            .max_roll_rate
            .min(env.roll_recovery_rate * (env.max_roll - phi));
        let (p, hit) = clamp_flag(u3, lo, hi);
        let sat = if hit {
            Saturation::ROLL_RATE
        } else {
            Saturation::NONE
        };
        (p, sat)
    }

    fn project(&self, xi: &mut Vector3<f64>, phi: &mut f64) -> Saturation {
        let env = &self.envelope;
        let mut sat = Saturation::NONE;
        let (v, hit) = clamp_flag(xi[0], env.min_airspeed, env.max_airspeed);
        sat.set_if(hit, Saturation::AIRSPEED);
        let (gam, hit) = clamp_flag(xi[1], -env.max_flight_path_angle, env.max_flight_path_angle);
        sat.set_if(hit, Saturation::FLIGHT_PATH);
        let (p, hit) = clamp_flag(*phi, -env.max_roll, env.max_roll);
        sat.set_if(hit, Saturation::ROLL);
        *xi = Vector3::new(v, gam, wrap_angle(xi[2]));
        *phi = p;
        sat
    }
}

/// The γ-row of [`FixedWingUav::solve_alpha_with`] at one state: the load factor for a wanted
/// γ̂', after the γ̂ rate governor (layer 1) and within the load-factor limits (layer 2); a
/// method, so that it is inlined in the dual pass too.
struct GammaRow<S> {
    gam_dot_lo: S,
    gam_dot_hi: S,
    v_s: S,
    gc: S,
    cg: S,
    cphi_s: S,
    n_lo: S,
    n_hi: S,
}

impl<S: Real> GammaRow<S> {
    /// (u_n, whether the γ̂ governor acted, whether a load-factor limit acted).
    #[inline(always)]
    fn load_factor(&self, gam_dot: S) -> (S, bool, bool) {
        let (gam_dot, hit_g) = clamp_flag(gam_dot, self.gam_dot_lo, self.gam_dot_hi);
        let (n, hit_n) = clamp_flag(
            (self.v_s * gam_dot / self.gc + self.cg) / self.cphi_s,
            self.n_lo,
            self.n_hi,
        );
        (n, hit_g, hit_n)
    }
}

/// The V-row of [`FixedWingUav::solve_alpha_with`] at one state, as functions of the load
/// factor (methods rather than closures, so that they are inlined in the dual pass too): what
/// does not depend on the load factor is computed once, the same operations in the same order.
struct VRow<S> {
    v_s: S,
    /// V², and its parasitic drag V² D(1, 0).
    v2: S,
    parasitic: S,
    /// D(1, 1) − D(1, 0).
    induced: S,
    /// m (V̂_a'_governed + g_c sinγ).
    weight_and_rate: S,
    max_thrust: S,
    m: S,
    /// g_c sinγ.
    weight: S,
    /// sinγ / cosγ (cosγ guarded).
    tan_gam: S,
    v_dot: S,
    gam_dot: S,
}

impl<S: Real> VRow<S> {
    /// [`FixedWingUav::drag`] at V̂_a and load factor `n`.
    #[inline(always)]
    fn drag(&self, n: S) -> S {
        self.parasitic + n * n / self.v2 * self.induced
    }

    /// The thrust that realises the governed V̂_a' with this drag, limited to [0, max].
    #[inline(always)]
    fn thrust(&self, drag: S) -> (S, bool) {
        clamp_flag(self.weight_and_rate + drag, S::cst(0.0), self.max_thrust)
    }

    /// γ̂' corrected for the V̂_a' that really happens at load factor `n` (see the type's
    /// documentation of [`FixedWingUav`]).
    #[inline(always)]
    fn corrected(&self, n: S) -> S {
        let drag = self.drag(n);
        let (thrust, _) = self.thrust(drag);
        let v_real = (thrust - drag) / self.m - self.weight;
        self.gam_dot - self.tan_gam * (v_real - self.v_dot) / self.v_s
    }
}

pub use crate::angle::wrap_angle;

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A second vehicle, to show the law is not tied to the UAV: a point mass whose velocity is
    /// ξ (f1 = ξ), accelerated by û₁, û₂ horizontally and by σ(φ) = φ + φ³/3 vertically, with
    /// linear drag. f2 and g do not depend on û_c, so the generic solver applies.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct PointMass;

    impl DesignModel for PointMass {
        fn f1_with<S: Real>(&self, xi: &Vector3<S>, _: &Trig<S>) -> Vector3<S> {
            *xi
        }
        fn df1_with<S: Real>(&self, _xi: &Vector3<S>, _: &Trig<S>) -> Matrix3<S> {
            let (o, z) = (S::cst(1.0), S::cst(0.0));
            Matrix3::new(o, z, z, z, o, z, z, z, o)
        }
        fn f2_with<S: Real>(
            &self,
            xi: &Vector3<S>,
            _: S,
            _: &Vector3<S>,
            _: &Trig<S>,
        ) -> Vector3<S> {
            *xi * S::cst(-0.1)
        }
        fn g_with<S: Real>(&self, _: &Vector3<S>, _: S, _: &Vector3<S>, _: &Trig<S>) -> Matrix3<S> {
            let (o, z) = (S::cst(2.0), S::cst(0.0));
            Matrix3::new(o, z, z, z, o, z, z, z, S::cst(0.5))
        }
        fn sigma_with<S: Real>(&self, phi: S, _: &Trig<S>) -> S {
            phi + phi * phi * phi / S::cst(3.0)
        }
        fn dsigma_with<S: Real>(&self, phi: S, _: &Trig<S>) -> S {
            S::cst(1.0) + phi * phi
        }
        fn solve_alpha_with<S: Real>(
            &self,
            xi: &Vector3<S>,
            phi: S,
            a: &Vector3<S>,
            _: &Trig<S>,
        ) -> (Vector3<S>, Saturation) {
            solve_alpha_affine(self, xi, phi, a)
        }
    }

    /// A point mass (f1 = ξ, L_g f1 = I) whose ξ̂' is NaN, everything else it supplies finite and
    /// its α̂ a constant: the law must not pass the NaN on (control/tests.rs).
    pub(crate) struct NanRate;
    impl DesignModel for NanRate {
        fn f1_with<S: Real>(&self, xi: &Vector3<S>, _: &Trig<S>) -> Vector3<S> {
            *xi
        }
        fn df1_with<S: Real>(&self, _xi: &Vector3<S>, _: &Trig<S>) -> Matrix3<S> {
            let (o, z) = (S::cst(1.0), S::cst(0.0));
            Matrix3::new(o, z, z, z, o, z, z, z, o)
        }
        fn f2_with<S: Real>(
            &self,
            _: &Vector3<S>,
            _: S,
            _: &Vector3<S>,
            _: &Trig<S>,
        ) -> Vector3<S> {
            Vector3::new(S::cst(0.0), S::cst(0.0), S::cst(0.0))
        }
        fn g_with<S: Real>(
            &self,
            xi: &Vector3<S>,
            _: S,
            _: &Vector3<S>,
            t: &Trig<S>,
        ) -> Matrix3<S> {
            self.df1_with(xi, t)
        }
        fn sigma_with<S: Real>(&self, phi: S, _: &Trig<S>) -> S {
            phi
        }
        fn dsigma_with<S: Real>(&self, _phi: S, _: &Trig<S>) -> S {
            S::cst(1.0)
        }
        fn xi_dot_with<S: Real>(
            &self,
            _: &Vector3<S>,
            _: S,
            _: &Vector3<S>,
            _: &Trig<S>,
        ) -> Vector3<S> {
            Vector3::new(S::cst(f64::NAN), S::cst(0.0), S::cst(0.0))
        }
        fn solve_alpha_with<S: Real>(
            &self,
            _: &Vector3<S>,
            _: S,
            _: &Vector3<S>,
            _: &Trig<S>,
        ) -> (Vector3<S>, Saturation) {
            (
                Vector3::new(S::cst(0.5), S::cst(-0.2), S::cst(0.1)),
                Saturation::NONE,
            )
        }
    }

    fn uav() -> FixedWingUav {
        FixedWingUav::new(Airframe::ZAGI, Envelope::default())
    }

    #[test]
    fn drag_and_stall_match_the_airframe() {
        let m = uav();
        for &(v, n) in &[(10.0, 0.5), (15.0, 1.0), (22.0, 1.7), (25.0, 2.9)] {
            assert_relative_eq!(
                m.drag(v, n),
                Airframe::ZAGI.drag(v, n),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                m.stall_load_factor(v),
                Airframe::ZAGI.max_load_factor(v),
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn jacobian_matches_finite_difference() {
        let m = uav();
        let xi = Vector3::new(17.0, 0.1, -2.0);
        let j = m.df1(&xi);
        for k in 0..3 {
            let mut d = Vector3::zeros();
            d[k] = 1e-6;
            let fd = (m.f1(&(xi + d)) - m.f1(&(xi - d))) / 2e-6;
            for r in 0..3 {
                assert_relative_eq!(j[(r, k)], fd[r], epsilon = 1e-7);
            }
        }
    }

    /// Inside the envelope, α̂ solves L_f2 f1 + L_g f1 α̂ = a with f2, g evaluated at û₂ = α̂₂.
    #[test]
    fn uav_alpha_solves_eq4() {
        let m = uav();
        let xi = Vector3::new(16.0, 0.05, 0.7);
        let phi = 0.2;
        let a = Vector3::new(0.3, -0.4, 0.1);
        let (alpha, sat) = m.solve_alpha(&xi, phi, &a);
        assert_eq!(sat, Saturation::NONE);
        let back = m.lie_f2_f1(&xi, phi, &alpha) + mat_vec(&m.lie_g_f1(&xi, phi, &alpha), &alpha);
        for r in 0..3 {
            assert_relative_eq!(back[r], a[r], epsilon = 1e-12);
        }
        // The generic adjugate solver agrees on a model without û_c dependence.
        let (alpha, _) = PointMass.solve_alpha(&xi, phi, &a);
        let back = PointMass.lie_f2_f1(&xi, phi, &alpha)
            + mat_vec(&PointMass.lie_g_f1(&xi, phi, &alpha), &alpha);
        for r in 0..3 {
            assert_relative_eq!(back[r], a[r], epsilon = 1e-12);
        }
    }

    /// At idle thrust, descending, far ahead of the reference (a = −A t_h + a_d ê_down): the
    /// γ-row realises the vertical share a_d of `a` with the V̂_a' that really happens and gives
    /// up the along-track share. Splitting `a` onto the wind axes instead would put A sinγ/V
    /// into γ' (here −0.054 rad/s): a steeper dive, which at idle speeds the model up, which
    /// puts it further ahead — the limit cycle seen in turbulence.
    #[test]
    fn limited_airspeed_row_keeps_the_vertical_share() {
        let m = uav();
        let (v, gam, psi, phi) = (13.0, -8f64.to_radians(), 0.3, 0.1);
        let xi = Vector3::new(v, gam, psi);
        let track = Vector3::new(psi.cos(), psi.sin(), 0.0);
        let along = -5.0;
        for a_d in [0.0, 0.3, -0.3] {
            let a = track * along + Vector3::new(0.0, 0.0, a_d);
            let (alpha, sat) = m.solve_alpha(&xi, phi, &a);
            assert!(
                sat.contains(Saturation::THRUST) && alpha[0] == 0.0,
                "{alpha:?}"
            );
            assert!(
                !sat.contains(Saturation::FLIGHT_PATH) && !sat.contains(Saturation::LOAD_FACTOR)
            );
            let uc = Vector3::new(alpha[0], alpha[1], phi.sin());
            let xd = m.xi_dot(&xi, phi, &uc);
            // d/dt of the down speed −V sinγ: the wanted a_d, up to the one-pass drag.
            let vertical = -xd[0] * gam.sin() - v * gam.cos() * xd[1];
            assert!(
                (vertical - a_d).abs() < 1e-3,
                "a_d {a_d}: realised {vertical}"
            );
            // At idle the model speeds up in the descent (the along-track share is given up).
            assert!(xd[0] > 0.0);
            if a_d == 0.0 {
                // It pitches up a little to keep its sink rate, instead of diving steeper.
                assert!(xd[1] > 0.0, "γ' = {}", xd[1]);
            }
        }
        // With thrust available nothing changes: α̂ solves eq. (4) exactly (uav_alpha_solves_eq4).
        let a = track * 1.5;
        let (alpha, sat) = m.solve_alpha(&xi, phi, &a);
        assert_eq!(sat, Saturation::NONE);
        let back = m.lie_f2_f1(&xi, phi, &alpha) + mat_vec(&m.lie_g_f1(&xi, phi, &alpha), &alpha);
        assert!((back - a).norm() < 1e-12);
    }

    #[test]
    fn limits_act_and_are_reported() {
        let m = uav();
        // A violent demand at low speed, steep and banked: every rate limit acts, all finite.
        let (alpha, sat) = m.solve_alpha(
            &Vector3::new(10.0, 0.2, 0.0),
            0.7,
            &Vector3::new(-50.0, 80.0, -60.0),
        );
        assert!(alpha.iter().all(|x| x.is_finite()));
        assert!(sat.contains(Saturation::AIRSPEED) && sat.contains(Saturation::FLIGHT_PATH));
        assert!(alpha[2].abs() <= 45f64.to_radians().sin() + 1e-12);
        assert!((0.0..=Airframe::ZAGI.max_thrust).contains(&alpha[0]));
        // Degenerate states: V = 0, γ = 90°, φ = 90°: guarded, finite, reported.
        let (alpha, sat) = m.solve_alpha(
            &Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0),
            std::f64::consts::FRAC_PI_2,
            &Vector3::new(1.0, 1.0, 1.0),
        );
        assert!(alpha.iter().all(|x| x.is_finite()));
        assert!(sat.contains(Saturation::SINGULAR));
        let (p, sat) = m.limit_attitude_rate(&Vector3::zeros(), 0.0, 100.0);
        assert_eq!((p, sat), (1.0, Saturation::ROLL_RATE));
        let (mut xi, mut phi) = (Vector3::new(3.0, 1.0, 7.0), -2.0);
        let sat = m.project(&mut xi, &mut phi);
        assert!(sat.contains(Saturation::AIRSPEED | Saturation::FLIGHT_PATH | Saturation::ROLL));
        assert_eq!(xi[0], 10.0);
        assert!(xi[2].abs() <= std::f64::consts::PI);
    }
}
