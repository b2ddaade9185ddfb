//! Point-mass airframe in coordinated flight: the paper's eqs. (17)–(23), plus the actuator and
//! short-period lags that make the plant differ from the controller's design model.
//!
//! The paper (and Beard & McLain, *Small Unmanned Aircraft*, ch. 9, design models for guidance) takes thrust
//! `u_τ`, load factor `u_n` and roll rate `u_φ` as direct inputs. A real airframe does not respond
//! instantly: the motor spins up with a lag, the load factor follows the elevator through the
//! short-period (pitch) response, and the roll rate is bounded by aileron authority. Those three
//! effects are modelled here as first-order lags on thrust and load factor and a saturated roll
//! rate, so that the design model is a good but imperfect description of this plant (the
//! disturbance `N(t)` of the paper's Theorem 1).

use crate::airframe::{Airframe, Polar, GRAVITY};
use crate::angle::SinCos;
use crate::steps::{rk4_from, Integrable};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The airframe's response limits that the design model ignores.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicsConfig {
    /// Motor/propeller lag τ_T of thrust behind its command, s.
    pub thrust_time_constant: f64,
    /// Short-period lag τ_n of load factor behind its command, s (pitch response).
    pub load_factor_time_constant: f64,
    /// Largest roll rate |p| the ailerons can produce, rad/s.
    pub max_roll_rate: f64,
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        Self {
            thrust_time_constant: 0.2,
            load_factor_time_constant: 0.3,
            max_roll_rate: 2.0,
        }
    }
}

impl DynamicsConfig {
    /// Names the first parameter that is not physically meaningful.
    pub fn validate(&self) -> Result<(), super::Invalid> {
        use super::Field::*;
        let checks = [
            (ThrustTimeConstant, self.thrust_time_constant, "s"),
            (LoadFactorTimeConstant, self.load_factor_time_constant, "s"),
            (DynamicsMaxRollRate, self.max_roll_rate, "rad/s"),
        ];
        for (field, value, unit) in checks {
            if !(value.is_finite() && value > 0.0 && value <= 100.0) {
                return Err(super::Invalid::new(
                    field,
                    format!(" must be in (0, 100] {unit}, got {value}"),
                ));
            }
        }
        Ok(())
    }
}

/// Lower bound on airspeed used in divisions, m/s. The autopilot keeps V_a far above it; it only
/// keeps the equations finite if the aircraft is driven out of its envelope.
const MIN_AIRSPEED_FOR_DIVISION: f64 = 1.0;
/// Lower bound on cos γ_a used in eq. (21): the point-mass model is singular in vertical flight.
const MIN_COS_FLIGHT_PATH: f64 = 0.05;

/// What the autopilot sends to the airframe (held over one integration step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActuatorCommands {
    /// Thrust command, N.
    pub thrust: f64,
    /// Load-factor command n_c = L_c/(m g_c), 1.
    pub load_factor: f64,
    /// Roll-rate command p_c, rad/s.
    pub roll_rate: f64,
}

/// State of the airframe: the paper's η = (p_n, p_e, p_d), ξ = (V_a, γ_a, ψ), φ, plus the two
/// lagged inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirframeState {
    /// Position (p_n, p_e, p_d), NED, m.
    pub position: Vector3<f64>,
    /// Airspeed V_a, m/s.
    pub airspeed: f64,
    /// Air-mass-referenced flight-path angle γ_a, rad.
    pub flight_path_angle: f64,
    /// Heading ψ, rad (kept wrapped to (−π, π] between steps).
    pub heading: f64,
    /// Roll φ, rad.
    pub roll: f64,
    /// Thrust actually produced u_τ, N.
    pub thrust: f64,
    /// Load factor actually produced u_n = L/(m g_c), 1.
    pub load_factor: f64,
}

impl AirframeState {
    /// Level, wings-level, unaccelerated flight at `airspeed` (m/s) and `heading` (rad): γ = φ = 0,
    /// n = 1 and thrust equal to drag, so every derivative except the position vanishes.
    pub fn trimmed(
        airframe: &Airframe,
        position: Vector3<f64>,
        airspeed: f64,
        heading: f64,
    ) -> Self {
        Self {
            position,
            airspeed,
            flight_path_angle: 0.0,
            heading,
            roll: 0.0,
            thrust: airframe.drag(airspeed, 1.0),
            load_factor: 1.0,
        }
    }

    /// Velocity relative to the air mass, NED, m/s: the V_a terms of eqs. (17)–(19).
    pub fn air_velocity(&self) -> Vector3<f64> {
        self.air_velocity_with(&StateTrig::of(self))
    }

    /// [`Self::air_velocity`] from the state's sines and cosines, already computed.
    #[inline]
    pub fn air_velocity_with(&self, trig: &StateTrig) -> Vector3<f64> {
        let (sg, cg) = (trig.flight_path.sin, trig.flight_path.cos);
        let (sp, cp) = (trig.heading.sin, trig.heading.cos);
        self.airspeed * Vector3::new(cp * cg, sp * cg, -sg)
    }

    /// Load factor the wing actually delivers: the lagged u_n, capped at the stall limit
    /// C_L,max q S/(m g_c) (lift cannot exceed what the wing can make at this airspeed).
    pub fn effective_load_factor(&self, airframe: &Polar) -> f64 {
        self.load_factor
            .min(airframe.max_load_factor(self.airspeed))
            .max(-airframe.max_load_factor(self.airspeed))
    }
}

/// sin and cos of a state's three angles (γ_a, ψ, φ), computed once: the autopilot's
/// measurements and the first RK4 stage of a substep read the same state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateTrig {
    pub flight_path: SinCos,
    pub heading: SinCos,
    pub roll: SinCos,
}

impl StateTrig {
    #[inline]
    pub fn of(state: &AirframeState) -> Self {
        Self {
            flight_path: SinCos::of(state.flight_path_angle),
            heading: SinCos::of(state.heading),
            roll: SinCos::of(state.roll),
        }
    }
}

/// Time derivative of the state (returned in the same struct: each field holds d/dt of itself).
///
/// - eqs. (17)–(19): η' = V_a (cosψ cosγ, sinψ cosγ, −sinγ) + w;
/// - eq. (20): V_a' = (u_τ − D)/m − g_c sinγ_a, D from the drag polar at (V_a, u_n);
/// - eq. (21): ψ' = L sinφ/(m V_a cosγ_a) with L = m g_c u_n;
/// - eq. (22): γ_a' = (g_c/V_a)(u_n cosφ − cosγ_a);
/// - eq. (23): φ' = u_φ, here the roll-rate command saturated at the aileron limit;
/// - lags: u_τ' = (u_τ,c − u_τ)/τ_T, u_n' = (u_n,c − u_n)/τ_n.
///
/// `wind` is the total wind at the aircraft (steady + gust), NED, m/s. As in the paper the wind
/// only enters the kinematics: it is treated as constant over the step.
pub fn derivative(
    airframe: &Airframe,
    config: &DynamicsConfig,
    state: &AirframeState,
    commands: &ActuatorCommands,
    wind: &Vector3<f64>,
) -> AirframeState {
    let held = Held {
        airframe: airframe.polar(),
        config: *config,
        commands: *commands,
        wind: *wind,
    };
    derivative_with(&held, state, &StateTrig::of(state))
}

/// What the airframe holds over one internal step: its polar, its limits, the autopilot's
/// commands and the wind.
#[derive(Debug, Clone, Copy)]
pub struct Held {
    pub airframe: Polar,
    pub config: DynamicsConfig,
    pub commands: ActuatorCommands,
    pub wind: Vector3<f64>,
}

/// [`derivative`] with the state's sines and cosines already computed (`trig` of `state`).
#[inline]
pub fn derivative_with(held: &Held, state: &AirframeState, trig: &StateTrig) -> AirframeState {
    let Held {
        airframe,
        config,
        commands,
        wind,
    } = held;
    let v = state.airspeed.max(MIN_AIRSPEED_FOR_DIVISION);
    let n = state.effective_load_factor(airframe);
    let (sg, cg) = (trig.flight_path.sin, trig.flight_path.cos);
    let (sf, cf) = (trig.roll.sin, trig.roll.cos);
    let drag = airframe.drag(v, n);
    AirframeState {
        position: state.air_velocity_with(trig) + wind,
        airspeed: (state.thrust - drag) / airframe.mass - GRAVITY * sg,
        flight_path_angle: GRAVITY / v * (n * cf - cg),
        heading: GRAVITY * n * sf / (v * cg.max(MIN_COS_FLIGHT_PATH)),
        roll: commands
            .roll_rate
            .clamp(-config.max_roll_rate, config.max_roll_rate),
        thrust: (commands.thrust - state.thrust) / config.thrust_time_constant,
        load_factor: (commands.load_factor - state.load_factor) / config.load_factor_time_constant,
    }
}

impl Integrable for AirframeState {
    #[inline]
    fn add_scaled(&self, d: &AirframeState, h: f64) -> Self {
        Self {
            position: self.position + d.position * h,
            airspeed: self.airspeed + d.airspeed * h,
            flight_path_angle: self.flight_path_angle + d.flight_path_angle * h,
            heading: self.heading + d.heading * h,
            roll: self.roll + d.roll * h,
            thrust: self.thrust + d.thrust * h,
            load_factor: self.load_factor + d.load_factor * h,
        }
    }
}

/// One classical fourth-order Runge–Kutta step of length `h` (s) with commands and wind held.
pub fn rk4_step(
    airframe: &Airframe,
    config: &DynamicsConfig,
    state: &AirframeState,
    commands: &ActuatorCommands,
    wind: &Vector3<f64>,
    h: f64,
) -> AirframeState {
    let held = Held {
        airframe: airframe.polar(),
        config: *config,
        commands: *commands,
        wind: *wind,
    };
    rk4_step_with(&held, state, &StateTrig::of(state), h)
}

/// [`rk4_step`] with the sines and cosines of `state` already computed (`trig`): the first
/// stage reuses them.
#[inline]
pub fn rk4_step_with(
    held: &Held,
    state: &AirframeState,
    trig: &StateTrig,
    h: f64,
) -> AirframeState {
    let first = derivative_with(held, state, trig);
    // The roll rate is the (clamped) command, the same in every stage, so the two middle
    // stages have the same roll: its sine and cosine are taken again only when it changed.
    let last_roll = std::cell::Cell::new((state.roll, trig.roll));
    let mut next = rk4_from(state, first, h, |s| {
        let (roll, roll_trig) = last_roll.get();
        let roll_trig = if s.roll.to_bits() == roll.to_bits() {
            roll_trig
        } else {
            SinCos::of(s.roll)
        };
        last_roll.set((s.roll, roll_trig));
        let trig = StateTrig {
            flight_path: SinCos::of(s.flight_path_angle),
            heading: SinCos::of(s.heading),
            roll: roll_trig,
        };
        derivative_with(held, s, &trig)
    });
    next.heading = super::wrap_angle(next.heading);
    next
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn zagi() -> Airframe {
        Airframe::ZAGI
    }

    #[test]
    fn level_coordinated_turn_has_turn_rate_g_tan_phi_over_v() {
        let a = zagi();
        let cfg = DynamicsConfig::default();
        for (v, phi_deg) in [(15.0, 30.0), (12.0, 45.0), (20.0, -20.0)] {
            let phi: f64 = f64::to_radians(phi_deg);
            let n = 1.0 / phi.cos(); // level turn: n cosφ = 1
            let mut s = AirframeState::trimmed(&a, Vector3::zeros(), v, 0.3);
            s.roll = phi;
            s.load_factor = n;
            s.thrust = a.drag(v, n);
            let cmd = ActuatorCommands {
                thrust: s.thrust,
                load_factor: n,
                roll_rate: 0.0,
            };
            // Integrate 2 s and measure the heading rate numerically.
            let h = 0.01;
            let mut x = s;
            let mut unwrapped = 0.0;
            for _ in 0..200 {
                let next = rk4_step(&a, &cfg, &x, &cmd, &Vector3::zeros(), h);
                unwrapped += super::super::wrap_angle(next.heading - x.heading);
                x = next;
            }
            let rate = unwrapped / 2.0;
            assert_relative_eq!(rate, GRAVITY * phi.tan() / v, max_relative = 1e-9);
            // ... while staying level at constant airspeed.
            assert!(x.flight_path_angle.abs() < 1e-12);
            assert!((x.airspeed - v).abs() < 1e-12);
        }
    }

    #[test]
    fn trim_holds_level_flight_with_thrust_equal_to_drag() {
        let a = zagi();
        let cfg = DynamicsConfig::default();
        let s0 = AirframeState::trimmed(&a, Vector3::new(0.0, 0.0, -100.0), 15.0, 0.0);
        assert_relative_eq!(s0.thrust, a.drag(15.0, 1.0));
        let cmd = ActuatorCommands {
            thrust: s0.thrust,
            load_factor: 1.0,
            roll_rate: 0.0,
        };
        let d = derivative(&a, &cfg, &s0, &cmd, &Vector3::zeros());
        assert_eq!(d.airspeed, 0.0);
        assert_eq!(d.flight_path_angle, 0.0);
        assert_eq!(d.heading, 0.0);
        let mut s = s0;
        for _ in 0..6000 {
            s = rk4_step(&a, &cfg, &s, &cmd, &Vector3::zeros(), 0.01);
        }
        // 60 s later: 900 m north, same altitude and speed.
        assert_relative_eq!(s.position.x, 900.0, epsilon = 1e-6);
        assert_relative_eq!(s.position.z, -100.0, epsilon = 1e-9);
        assert_relative_eq!(s.airspeed, 15.0, epsilon = 1e-12);
    }

    #[test]
    fn energy_equation_holds_along_a_manoeuvring_trajectory() {
        // With no wind, eqs. (19)–(20) give d/dt (V²/2 + g h) = (T − D) V / m. Integrate the
        // right-hand side with Simpson's rule (mid-points from an RK4 half step) and compare
        // with the change of specific energy along a 30 s climbing, turning, accelerating run.
        let a = zagi();
        let cfg = DynamicsConfig::default();
        let none = Vector3::zeros();
        let energy = |s: &AirframeState| 0.5 * s.airspeed.powi(2) - GRAVITY * s.position.z;
        let power = |s: &AirframeState| {
            (s.thrust - a.drag(s.airspeed, s.effective_load_factor(&a.polar()))) * s.airspeed
                / a.mass
        };
        let s0 = AirframeState::trimmed(&a, Vector3::new(0.0, 0.0, -100.0), 15.0, 0.0);
        let mut s = s0;
        let h = 0.01;
        let (mut work, mut worst, mut max_power, mut max_work) = (0.0, 0.0f64, 0.0f64, 0.0f64);
        for k in 0..3000 {
            let t = k as f64 * h;
            let cmd = ActuatorCommands {
                thrust: 2.0 + 1.0 * (0.7 * t).sin(),
                load_factor: 1.08 + 0.15 * (0.5 * t).sin(),
                roll_rate: 0.2 * (0.4 * t).cos(),
            };
            let mid = rk4_step(&a, &cfg, &s, &cmd, &none, 0.5 * h);
            let next = rk4_step(&a, &cfg, &s, &cmd, &none, h);
            work += h / 6.0 * (power(&s) + 4.0 * power(&mid) + power(&next));
            s = next;
            worst = worst.max((energy(&s) - energy(&s0) - work).abs());
            max_power = max_power.max(power(&s).abs());
            max_work = max_work.max(f64::abs(work));
        }
        // Relative to the energy exchanged (hundreds of m²/s²): RK4 round-off level.
        assert!(
            worst < 1e-8 * max_work,
            "energy residual {worst} of {max_work} m²/s²"
        );
        // The run really exercised the terms: it turned, changed speed and height.
        assert!(s.roll.abs() > 0.1 && max_power > 1.0);
        assert!((s.airspeed - 15.0).abs() > 0.5 && (s.position.z + 100.0).abs() > 5.0);
    }

    #[test]
    fn lags_and_roll_rate_limit_act() {
        let a = zagi();
        let cfg = DynamicsConfig::default();
        let mut s = AirframeState::trimmed(&a, Vector3::zeros(), 15.0, 0.0);
        let cmd = ActuatorCommands {
            thrust: s.thrust + 2.0,
            load_factor: 1.5,
            roll_rate: 10.0,
        };
        let tau_t = cfg.thrust_time_constant;
        let t0 = s.thrust;
        let steps = (tau_t / 0.01).round() as usize;
        for _ in 0..steps {
            s = rk4_step(&a, &cfg, &s, &cmd, &Vector3::zeros(), 0.01);
        }
        // After one time constant: 1 − e⁻¹ of the step.
        assert_relative_eq!((s.thrust - t0) / 2.0, 1.0 - (-1.0f64).exp(), epsilon = 1e-6);
        assert_relative_eq!(s.roll, cfg.max_roll_rate * tau_t, epsilon = 1e-9);
    }
}
