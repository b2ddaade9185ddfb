//! The Aerosonde UAV as data: mass and inertia, wing geometry, the stability and control
//! derivatives, the motor and propeller, and the limits of the surfaces and the throttle.
//!
//! Values: Beard & McLain, *Small Unmanned Aircraft* (2nd-edition parameters of the book's
//! companion simulator, with McLain's propeller and motor addendum), as published for the
//! Aerosonde. Angles in rad, derivatives per rad (rates made non-dimensional by b/(2V_a) or
//! c/(2V_a)).

use serde::{Deserialize, Serialize};

/// Rigid-body airframe data of eqs. (4.6)–(4.19) of Beard & McLain (forces and moments).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidAirframe {
    /// Mass m, kg.
    pub mass: f64,
    /// Moments and product of inertia J_x, J_y, J_z, J_xz, kg m² (x–z plane of symmetry).
    pub jx: f64,
    pub jy: f64,
    pub jz: f64,
    pub jxz: f64,
    /// Wing area S, m².
    pub wing_area: f64,
    /// Wing span b, m.
    pub wing_span: f64,
    /// Mean aerodynamic chord c, m.
    pub chord: f64,
    /// Air density ρ, kg/m³.
    pub air_density: f64,
    /// Oswald efficiency e of the induced drag, 1.
    pub oswald_efficiency: f64,
    pub longitudinal: Longitudinal,
    pub lateral: Lateral,
    pub stall: Stall,
    pub propeller: Propeller,
    pub limits: Limits,
}

/// Longitudinal coefficients: lift C_L, drag C_D and pitching moment C_m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Longitudinal {
    pub c_l_0: f64,
    pub c_l_alpha: f64,
    pub c_l_q: f64,
    pub c_l_delta_e: f64,
    /// Parasitic drag C_D_p of the polar C_D = C_D_p + (C_L0 + C_Lα α)²/(π e AR), 1 (the
    /// published C_D_0: the companion data leave C_D_p at zero and carry the parasitic drag in
    /// C_D_0, so it is used here as C_D_p; C_Dα is then the polar's job and not used).
    pub c_d_p: f64,
    pub c_d_q: f64,
    pub c_d_delta_e: f64,
    pub c_m_0: f64,
    pub c_m_alpha: f64,
    pub c_m_q: f64,
    pub c_m_delta_e: f64,
}

/// Lateral coefficients: side force C_Y, rolling moment C_ℓ, yawing moment C_n.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lateral {
    pub c_y_0: f64,
    pub c_y_beta: f64,
    pub c_y_p: f64,
    pub c_y_r: f64,
    pub c_y_delta_a: f64,
    pub c_y_delta_r: f64,
    pub c_ell_0: f64,
    pub c_ell_beta: f64,
    pub c_ell_p: f64,
    pub c_ell_r: f64,
    pub c_ell_delta_a: f64,
    pub c_ell_delta_r: f64,
    pub c_n_0: f64,
    pub c_n_beta: f64,
    pub c_n_p: f64,
    pub c_n_r: f64,
    pub c_n_delta_a: f64,
    pub c_n_delta_r: f64,
}

/// Blending of the linear lift with flat-plate lift beyond stall (Beard & McLain eq. 4.10):
/// σ(α) = (1 + e^(−M(α−α0)) + e^(M(α+α0))) / ((1 + e^(−M(α−α0)))(1 + e^(M(α+α0)))).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stall {
    /// Transition rate M, 1/rad.
    pub rate: f64,
    /// Stall angle of attack α0 (cut-off), rad.
    pub alpha0: f64,
}

/// McLain's motor and propeller model: a DC motor of back-EMF constant K_V and torque constant
/// K_Q behind a propeller of diameter D with quadratic fits C_T(J), C_Q(J) of the advance ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Propeller {
    /// Propeller diameter D, m.
    pub diameter: f64,
    /// Back-EMF constant K_V, V s/rad.
    pub kv: f64,
    /// Torque constant K_Q, N m/A.
    pub kq: f64,
    /// Winding resistance R, Ω.
    pub resistance: f64,
    /// No-load current i0, A.
    pub no_load_current: f64,
    /// Battery voltage at full throttle V_max, V.
    pub max_voltage: f64,
    /// C_T(J) = c_t[0] + c_t[1] J + c_t[2] J².
    pub c_t: [f64; 3],
    /// C_Q(J) = c_q[0] + c_q[1] J + c_q[2] J².
    pub c_q: [f64; 3],
}

/// Saturation of the actuators.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Largest |δ_e|, |δ_a|, |δ_r|, rad.
    pub elevator: f64,
    pub aileron: f64,
    pub rudder: f64,
}

impl RigidAirframe {
    /// The Aerosonde UAV.
    pub const AEROSONDE: RigidAirframe = RigidAirframe {
        mass: 11.0,
        jx: 0.8244,
        jy: 1.135,
        jz: 1.759,
        jxz: 0.1204,
        wing_area: 0.55,
        wing_span: 2.8956,
        chord: 0.18994,
        air_density: 1.2682,
        oswald_efficiency: 0.9,
        longitudinal: Longitudinal {
            c_l_0: 0.23,
            c_l_alpha: 5.61,
            c_l_q: 7.95,
            c_l_delta_e: 0.13,
            c_d_p: 0.043,
            c_d_q: 0.0,
            c_d_delta_e: 0.0135,
            c_m_0: 0.0135,
            c_m_alpha: -2.74,
            c_m_q: -38.21,
            c_m_delta_e: -0.99,
        },
        lateral: Lateral {
            c_y_0: 0.0,
            c_y_beta: -0.98,
            c_y_p: 0.0,
            c_y_r: 0.0,
            c_y_delta_a: 0.075,
            c_y_delta_r: 0.19,
            c_ell_0: 0.0,
            c_ell_beta: -0.13,
            c_ell_p: -0.51,
            c_ell_r: 0.25,
            c_ell_delta_a: 0.17,
            c_ell_delta_r: 0.0024,
            c_n_0: 0.0,
            c_n_beta: 0.073,
            c_n_p: 0.069,
            c_n_r: -0.095,
            c_n_delta_a: -0.011,
            c_n_delta_r: -0.069,
        },
        stall: Stall {
            rate: 50.0,
            alpha0: 0.47,
        },
        propeller: Propeller {
            diameter: 20.0 * 0.0254,
            // 145 rpm/V.
            kv: 60.0 / (2.0 * std::f64::consts::PI * 145.0),
            kq: 60.0 / (2.0 * std::f64::consts::PI * 145.0),
            resistance: 0.042,
            no_load_current: 1.5,
            // 12 cells of 3.7 V.
            max_voltage: 44.4,
            c_t: [0.09357, -0.06044, -0.1079],
            c_q: [0.005230, 0.004970, -0.01664],
        },
        // ±45° on every surface: not in the book's data; the usual mechanical throw.
        limits: Limits {
            elevator: std::f64::consts::FRAC_PI_4,
            aileron: std::f64::consts::FRAC_PI_4,
            rudder: std::f64::consts::FRAC_PI_4,
        },
    };

    /// Aspect ratio AR = b²/S, 1.
    pub fn aspect_ratio(&self) -> f64 {
        self.wing_span * self.wing_span / self.wing_area
    }

    /// Γ constants of Beard & McLain eq. (3.13): the inverse of the inertia matrix written out.
    pub fn gammas(&self) -> Gammas {
        let g = self.jx * self.jz - self.jxz * self.jxz;
        Gammas {
            g1: self.jxz * (self.jx - self.jy + self.jz) / g,
            g2: (self.jz * (self.jz - self.jy) + self.jxz * self.jxz) / g,
            g3: self.jz / g,
            g4: self.jxz / g,
            g5: (self.jz - self.jx) / self.jy,
            g6: self.jxz / self.jy,
            g7: ((self.jx - self.jy) * self.jx + self.jxz * self.jxz) / g,
            g8: self.jx / g,
        }
    }

    /// Roll- and yaw-acceleration coefficients C_p,* = Γ3 C_ℓ,* + Γ4 C_n,* and
    /// C_r,* = Γ4 C_ℓ,* + Γ8 C_n,* of the book's lateral model (ch. 5), for `(c_ell, c_n)`.
    pub fn roll_yaw_coefficients(&self, c_ell: f64, c_n: f64) -> (f64, f64) {
        let g = self.gammas();
        (g.g3 * c_ell + g.g4 * c_n, g.g4 * c_ell + g.g8 * c_n)
    }

    /// Names the first parameter that is not physically meaningful.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("mass", self.mass),
            ("jx", self.jx),
            ("jy", self.jy),
            ("jz", self.jz),
            ("wingArea", self.wing_area),
            ("wingSpan", self.wing_span),
            ("chord", self.chord),
            ("airDensity", self.air_density),
            ("oswaldEfficiency", self.oswald_efficiency),
            ("stall.rate", self.stall.rate),
            ("stall.alpha0", self.stall.alpha0),
            ("propeller.diameter", self.propeller.diameter),
            ("propeller.kq", self.propeller.kq),
            ("propeller.resistance", self.propeller.resistance),
            ("propeller.maxVoltage", self.propeller.max_voltage),
            ("limits.elevator", self.limits.elevator),
            ("limits.aileron", self.limits.aileron),
            ("limits.rudder", self.limits.rudder),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("{name} must be finite and > 0, got {value}"));
            }
        }
        if self.jx * self.jz <= self.jxz * self.jxz {
            return Err("inertia is not positive definite (J_x J_z <= J_xz^2)".into());
        }
        Ok(())
    }
}

/// The Γ constants of [`RigidAirframe::gammas`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gammas {
    pub g1: f64,
    pub g2: f64,
    pub g3: f64,
    pub g4: f64,
    pub g5: f64,
    pub g6: f64,
    pub g7: f64,
    pub g8: f64,
}

impl Default for RigidAirframe {
    fn default() -> Self {
        Self::AEROSONDE
    }
}
