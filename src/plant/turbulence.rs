//! Dryden turbulence, MIL-F-8785C low-altitude model (Beard & McLain ch. 4, atmospheric disturbances), driven by seeded
//! Gaussian white noise from a self-contained generator (xoshiro256** seeded by splitmix64,
//! Box–Muller for the Gaussian), so a run is reproducible from its seed on every platform.
//!
//! Scales (MIL-F-8785C, h in **feet**, clamped to the low-altitude band [10, 1000] ft):
//!
//! ```text
//! L_w = h,         L_u = L_v = h / (0.177 + 0.000823 h)^1.2        (ft, converted to m)
//! σ_w = 0.1 W20,   σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4      (same unit as W20)
//! ```
//!
//! Transfer functions of the spec (white noise of unit one-sided spectral density):
//!
//! ```text
//! H_u(s) = σ_u √(2 L_u/(π V)) / (1 + (L_u/V) s)
//! H_v(s) = σ_v √(L_v/(π V)) (1 + √3 (L_v/V) s) / (1 + (L_v/V) s)²   (H_w alike with L_w, σ_w)
//! ```
//!
//! With a = V/L these equal, for white noise of unit intensity (autocorrelation δ(τ)),
//! σ√(2a)/(s + a) and σ√a (a + √3 s)/(s + a)²: the √π moves into the noise scaling. Each has
//! stationary variance σ². The noise is sampled once per integration step h and held over it
//! with variance 1/h, which is the discrete equivalent of unit intensity.
//!
//! Axes: u along the horizontal projection of the heading, v to the right of it, w down (the
//! body-frame convention of Beard & McLain ch. 4, with pitch neglected since |γ| ≤ 15°).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// One international knot, m/s.
pub const KNOT: f64 = 1852.0 / 3600.0;
/// One international foot, m.
pub const FOOT: f64 = 0.3048;
/// Wind speed at 20 ft for "light" turbulence in MIL-F-8785C, m/s (15 kt).
pub const W20_LIGHT: f64 = 15.0 * KNOT;
/// The low-altitude model's band of validity, ft; the spec clamps h at 10 ft below.
pub const MIN_ALTITUDE_FT: f64 = 10.0;
/// Above this the spec switches to the medium/high-altitude model; we keep its 1000 ft scales.
pub const MAX_ALTITUDE_FT: f64 = 1000.0;
/// Airspeed floor for the filter time scales L/V, m/s.
const MIN_AIRSPEED: f64 = 1.0;

/// Turbulence settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurbulenceConfig {
    /// Seed of the white-noise generator; equal seeds give bit-identical gusts.
    pub seed: u64,
    /// Wind speed at 20 ft W20, m/s (intensity of the spec). Default 15 kt (light).
    pub w20: f64,
}

impl Default for TurbulenceConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            w20: W20_LIGHT,
        }
    }
}

impl TurbulenceConfig {
    /// Names the first parameter that is not physically meaningful.
    pub fn validate(&self) -> Result<(), super::Invalid> {
        // 100 kt at 20 ft is far beyond "severe" (the spec's severe level is 45 kt).
        if !(self.w20.is_finite() && (0.0..=100.0 * KNOT).contains(&self.w20)) {
            return Err(super::Invalid::new(
                super::Field::TurbulenceW20,
                format!(" must be in [0, {:.1}] m/s, got {}", 100.0 * KNOT, self.w20),
            ));
        }
        Ok(())
    }
}

/// Length scales (m) and intensities (m/s) of the Dryden model at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenScales {
    pub length_u: f64,
    pub length_v: f64,
    pub length_w: f64,
    pub sigma_u: f64,
    pub sigma_v: f64,
    pub sigma_w: f64,
}

impl DrydenScales {
    /// MIL-F-8785C low-altitude scales at `altitude` (m) for wind `w20` (m/s) at 20 ft.
    pub fn low_altitude(altitude: f64, w20: f64) -> Self {
        let h_ft = (altitude / FOOT).clamp(MIN_ALTITUDE_FT, MAX_ALTITUDE_FT);
        let base = 0.177 + 0.000823 * h_ft;
        let length_uv = h_ft / base.powf(1.2) * FOOT;
        let sigma_w = 0.1 * w20;
        let sigma_uv = sigma_w / base.powf(0.4);
        Self {
            length_u: length_uv,
            length_v: length_uv,
            length_w: h_ft * FOOT,
            sigma_u: sigma_uv,
            sigma_v: sigma_uv,
            sigma_w,
        }
    }
}

/// xoshiro256** (Blackman & Vigna), seeded through splitmix64 so that any u64 seed, including 0,
/// gives a well-mixed non-zero state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rng {
    s: [u64; 4],
    /// Second Box–Muller variate, kept for the next call.
    spare: Option<f64>,
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut z = seed;
        let mut next = || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            x ^ (x >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform on (0, 1): the top 53 bits, offset by half a unit so 0 never occurs (log(0)).
    fn uniform_open(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal variate (Box–Muller).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform_open().ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * self.uniform_open()).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// Dryden gust generator: one first-order filter (u) and two second-order filters (v, w).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrydenTurbulence {
    config: TurbulenceConfig,
    rng: Rng,
    /// Longitudinal filter state x_u (the gust itself), m/s.
    u: f64,
    /// Lateral filter states (x1, x2) of σ√a (a + √3 s)/(s + a)².
    v: [f64; 2],
    /// Vertical filter states, as for v.
    w: [f64; 2],
    /// Current output gusts (u, v, w), m/s, valid after the last step.
    gust: Vector3<f64>,
}

impl DrydenTurbulence {
    /// A valid configuration and finite filter states (see
    /// [`super::UavPlant::check_consistency`]).
    pub fn check_consistency(&self) -> Result<(), String> {
        self.config.validate()?;
        let states = [self.u, self.v[0], self.v[1], self.w[0], self.w[1]];
        if states.iter().chain(self.gust.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err("turbulence filter states are not finite".into())
        }
    }

    /// Starts from calm filters (zero gust): the turbulence builds up over a few L/V.
    pub fn new(config: &TurbulenceConfig) -> Self {
        Self {
            config: *config,
            rng: Rng::new(config.seed),
            u: 0.0,
            v: [0.0; 2],
            w: [0.0; 2],
            gust: Vector3::zeros(),
        }
    }

    /// Gust (u, v, w) in heading axes, m/s.
    pub fn gust_heading_axes(&self) -> Vector3<f64> {
        self.gust
    }

    /// Gust rotated into NED for an aircraft with heading ψ (rad), m/s.
    pub fn gust_ned(&self, heading: f64) -> Vector3<f64> {
        let (s, c) = heading.sin_cos();
        let g = self.gust;
        Vector3::new(c * g.x - s * g.y, s * g.x + c * g.y, g.z)
    }

    /// Advances the filters by `h` (s) at airspeed `airspeed` (m/s) and altitude `altitude` (m),
    /// with one fresh white-noise sample of variance 1/h per channel held over the step.
    pub fn step(&mut self, airspeed: f64, altitude: f64, h: f64) {
        let sc = DrydenScales::low_altitude(altitude, self.config.w20);
        let v = airspeed.max(MIN_AIRSPEED);
        let scale = 1.0 / h.sqrt();
        let nu = self.rng.gaussian() * scale;
        let nv = self.rng.gaussian() * scale;
        let nw = self.rng.gaussian() * scale;

        let au = v / sc.length_u;
        self.u = rk4_first_order(self.u, au, nu, h);
        let av = v / sc.length_v;
        self.v = rk4_second_order(self.v, av, nv, h);
        let aw = v / sc.length_w;
        self.w = rk4_second_order(self.w, aw, nw, h);

        let out2 =
            |x: [f64; 2], a: f64, sigma: f64| sigma * a.sqrt() * (a * x[0] + 3f64.sqrt() * x[1]);
        self.gust = Vector3::new(
            sc.sigma_u * (2.0 * au).sqrt() * self.u,
            out2(self.v, av, sc.sigma_v),
            out2(self.w, aw, sc.sigma_w),
        );
    }
}

/// RK4 of x' = −a x + n (n held), the unit-gain part of σ√(2a)/(s + a).
fn rk4_first_order(x: f64, a: f64, n: f64, h: f64) -> f64 {
    let f = |x: f64| -a * x + n;
    let k1 = f(x);
    let k2 = f(x + 0.5 * h * k1);
    let k3 = f(x + 0.5 * h * k2);
    let k4 = f(x + h * k3);
    x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// RK4 of the controllable canonical form of 1/(s + a)²: x1' = x2, x2' = −a² x1 − 2a x2 + n.
fn rk4_second_order(x: [f64; 2], a: f64, n: f64, h: f64) -> [f64; 2] {
    let f = |x: [f64; 2]| [x[1], -a * a * x[0] - 2.0 * a * x[1] + n];
    let add = |x: [f64; 2], k: [f64; 2], s: f64| [x[0] + s * k[0], x[1] + s * k[1]];
    let k1 = f(x);
    let k2 = f(add(x, k1, 0.5 * h));
    let k3 = f(add(x, k2, 0.5 * h));
    let k4 = f(add(x, k3, h));
    [
        x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn run(seed: u64, steps: usize) -> Vec<Vector3<f64>> {
        let mut t = DrydenTurbulence::new(&TurbulenceConfig {
            seed,
            w20: W20_LIGHT,
        });
        (0..steps)
            .map(|_| {
                t.step(15.0, 100.0, 0.01);
                t.gust_heading_axes()
            })
            .collect()
    }

    #[test]
    fn scales_follow_mil_f_8785c() {
        // At 1000 ft the spec gives L_u = L_v = L_w = 1000 ft and σ_u = σ_v = σ_w.
        let s = DrydenScales::low_altitude(1000.0 * FOOT, 10.0);
        assert_relative_eq!(s.length_u, 1000.0 * FOOT, max_relative = 1e-12);
        assert_relative_eq!(s.length_w, 1000.0 * FOOT, max_relative = 1e-12);
        assert_relative_eq!(s.sigma_u, 1.0, max_relative = 1e-12);
        assert_relative_eq!(s.sigma_w, 1.0, max_relative = 1e-12);
        // Below 10 ft the scales are those of 10 ft.
        assert_eq!(
            DrydenScales::low_altitude(0.0, 10.0),
            DrydenScales::low_altitude(10.0 * FOOT, 10.0)
        );
        // 100 m = 328 ft: L_u = 328/(0.177 + 0.27)^1.2 ft ≈ 262 m, σ_u ≈ 1.38 σ_w.
        let s = DrydenScales::low_altitude(100.0, W20_LIGHT);
        assert!((255.0..270.0).contains(&s.length_u), "{}", s.length_u);
        assert_relative_eq!(s.sigma_w, 0.1 * W20_LIGHT);
        assert!((1.35..1.42).contains(&(s.sigma_u / s.sigma_w)));
    }

    #[test]
    fn deterministic_for_a_seed_and_different_for_another() {
        let a = run(42, 2000);
        let b = run(42, 2000);
        let c = run(43, 2000);
        assert_eq!(a, b);
        let diff: f64 = a.iter().zip(&c).map(|(x, y)| (x - y).norm()).sum();
        assert!(diff > 1.0, "seeds 42 and 43 gave nearly the same gusts");
    }

    #[test]
    fn sample_standard_deviations_match_sigma() {
        // 30 000 s ≈ 1700 correlation times of the slowest channel (L_u/V ≈ 17 s).
        let steps = 3_000_000;
        let g = run(7, steps);
        let sc = DrydenScales::low_altitude(100.0, W20_LIGHT);
        let sigma = [sc.sigma_u, sc.sigma_v, sc.sigma_w];
        for (i, s) in sigma.iter().enumerate() {
            let mean = g.iter().map(|x| x[i]).sum::<f64>() / steps as f64;
            let var = g.iter().map(|x| (x[i] - mean).powi(2)).sum::<f64>() / steps as f64;
            let ratio = var.sqrt() / s;
            assert!(
                (0.7..1.3).contains(&ratio),
                "channel {i}: sample std / σ = {ratio}"
            );
        }
    }

    #[test]
    fn gaussian_has_unit_variance() {
        let mut r = Rng::new(0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.02,
            "{mean} {var}"
        );
    }
}
