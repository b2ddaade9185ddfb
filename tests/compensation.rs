//! Latency and autopilot-lag compensation (docs/autopilot-compensation.md) against an aircraft
//! whose autopilot *is* three first-order channels behind a transport delay: the exact inverse
//! must make it fly the design model again, and the online estimate must find the lags.

use std::collections::VecDeque;

use nalgebra::Vector3;
use uav_track_fmu::airframe::GRAVITY;
use uav_track_fmu::angle::wrap_angle as wrap;
use uav_track_fmu::control::compensation::{
    CrossCoupling, COURSE_REFERENCE_AIRSPEED, MAX_ALTITUDE_INTEGRAL_CORRECTION,
    MAX_ALTITUDE_INTEGRAL_GAIN,
};
use uav_track_fmu::control::{Compensation, ControllerConfig, Measurement, TrackingController};

/// A kinematic aircraft: V′ = (V_c − V)/T_V; course channel ψ′ = (g/V) tan(K(χ_c − χ)) with
/// K = 15 m/s/(g T_χ) (heading-rate form: bank ∝ course error) or χ′ = (χ_c − χ)/T_χ through the
/// heading; h′ = (h_c − h)/T_h; ground velocity V(cosψ, sinψ) cosγ + w with
/// sinγ = h′/V. Commands reach it `delay` communication steps late.
#[derive(Clone, Copy)]
struct LagPlant {
    lags: [f64; 3],
    heading_rate_form: bool,
    wind: Vector3<f64>,
    north: f64,
    east: f64,
    airspeed: f64,
    heading: f64,
    altitude: f64,
    /// Heading-rate form only: the bank follows K (χ_c − χ), clipped to ±`bank_limit`, through a
    /// first-order lag of `bank_lag` s (0: at once): a second-order, saturating course loop like
    /// JSBSim's c172ap heading hold.
    bank_lag: f64,
    bank_limit: f64,
    bank: f64,
    /// T₂ > 0: the altitude channel is of second order, T₂ h″ + T_h h′ + h = h_c (a resonant
    /// altitude hold), with the climb rate `climb_rate` its state.
    altitude_t2: f64,
    climb_rate: f64,
    /// Sink rate per unit of (1 − cos bank), m/s: the lift an altitude hold loses in a turn
    /// before it answers (JSBSim's c172x droops and drifts in a steady turn).
    bank_sink: f64,
    /// A first-order altitude hold that holds h_c + b(t), b = `hold_wander` sin(2π t / 450 s):
    /// the slow wander of JSBSim's c172ap under constant commands (its climb-rate loop's weak
    /// integrator), m; `time` its clock.
    hold_wander: f64,
    /// The altitude hold holds h_c + C(s) V_c, C = G_p 2ζω s/(s² + 2ζω s + ω²) with
    /// (G_p, ω, ζ) = `airspeed_coupling` (G_p = 0: none): an aircraft that climbs as its
    /// airspeed command rises (docs (C14)); `coupling_state` = (y, y′) of y″ + 2ζω y′ + ω² y =
    /// V_c − 15 m/s.
    airspeed_coupling: CrossCoupling,
    coupling_state: [f64; 2],
    time: f64,
}

impl LagPlant {
    fn new(lags: [f64; 3], heading_rate_form: bool) -> Self {
        Self {
            lags,
            heading_rate_form,
            wind: Vector3::new(0.0, 3.0, 0.0),
            north: -60.0,
            east: -40.0,
            airspeed: 15.0,
            heading: 0.0,
            altitude: 100.0,
            bank_lag: 0.0,
            bank_limit: 1.0,
            bank: 0.0,
            altitude_t2: 0.0,
            climb_rate: 0.0,
            bank_sink: 0.0,
            hold_wander: 0.0,
            airspeed_coupling: CrossCoupling::NONE,
            coupling_state: [0.0; 2],
            time: 0.0,
        }
    }

    /// C(s) V_c now, m.
    fn coupled(&self) -> f64 {
        let c = &self.airspeed_coupling;
        c.gain * 2.0 * c.damping * c.frequency * self.coupling_state[1]
    }

    /// The c172ap-like aircraft: bank clipped to ±30° behind a 2 s lag, and a slow throttle.
    fn second_order(lags: [f64; 3]) -> Self {
        Self {
            bank_lag: 2.0,
            bank_limit: 30f64.to_radians(),
            ..Self::new(lags, true)
        }
    }

    fn course(&self) -> f64 {
        let v = self.ground_velocity(0.0);
        v[1].atan2(v[0])
    }

    fn ground_velocity(&self, climb: f64) -> Vector3<f64> {
        let cg = (1.0 - (climb / self.airspeed).powi(2)).max(0.0).sqrt();
        let (s, c) = self.heading.sin_cos();
        Vector3::new(
            self.airspeed * cg * c + self.wind[0],
            self.airspeed * cg * s + self.wind[1],
            -climb,
        )
    }

    fn climb(&self, command: &Vector3<f64>) -> f64 {
        if self.altitude_t2 > 0.0 {
            return self.climb_rate;
        }
        let [_, _, th] = self.lags;
        let wander = self.hold_wander * (std::f64::consts::TAU * self.time / 450.0).sin();
        let c = if th > 0.0 {
            (command[2] + wander + self.coupled() - self.altitude) / th
        } else {
            0.0
        };
        c.clamp(-0.9 * self.airspeed, 0.9 * self.airspeed)
    }

    /// Euler at 1 ms (exact enough for lags of seconds).
    fn advance(&mut self, command: &Vector3<f64>, h: f64) {
        let n = (h / 1e-3).round() as usize;
        let dt = h / n as f64;
        let [tv, tc, _] = self.lags;
        for _ in 0..n {
            let climb = self.climb(command);
            let v = self.ground_velocity(climb);
            let error = wrap(command[1] - self.course());
            let heading_rate = if self.heading_rate_form {
                let k = COURSE_REFERENCE_AIRSPEED / (GRAVITY * tc);
                let wanted = (k * error).clamp(-self.bank_limit, self.bank_limit);
                if self.bank_lag > 0.0 {
                    self.bank += (wanted - self.bank) / self.bank_lag * dt;
                } else {
                    self.bank = wanted;
                }
                GRAVITY / self.airspeed * self.bank.tan()
            } else {
                // χ′ = error/T_χ through dχ/dψ = V (v·e_ψ)/V_g².
                let (s, c) = self.heading.sin_cos();
                let vg2 = v[0] * v[0] + v[1] * v[1];
                error / tc / (self.airspeed * (v[0] * c + v[1] * s) / vg2)
            };
            self.north += v[0] * dt;
            self.east += v[1] * dt;
            self.altitude += climb * dt;
            if self.altitude_t2 > 0.0 {
                let [_, _, th] = self.lags;
                let sink = self.bank_sink * (1.0 - self.bank.cos());
                self.climb_rate += ((command[2] - self.altitude - th * self.climb_rate)
                    / self.altitude_t2
                    - sink / self.altitude_t2.sqrt())
                    * dt;
            }
            self.heading += heading_rate * dt;
            self.airspeed += (command[0] - self.airspeed) / tv * dt;
            let (c, [y, y_dot]) = (&self.airspeed_coupling, self.coupling_state);
            let y_ddot =
                command[0] - 15.0 - 2.0 * c.damping * c.frequency * y_dot - c.frequency.powi(2) * y;
            self.coupling_state = [y + (y_dot + y_ddot * dt) * dt, y_dot + y_ddot * dt];
            self.time += dt;
        }
    }

    fn measurement(&self, command: &Vector3<f64>) -> Measurement {
        Measurement {
            position: Vector3::new(self.north, self.east, -self.altitude),
            velocity: self.ground_velocity(self.climb(command)),
            wind: self.wind,
        }
    }
}

struct Flight {
    max_error: f64,
    /// Max |h − h_d| over the same time, m.
    max_vertical: f64,
    time_constants: Vector3<f64>,
    /// G_p of (C14) in use at the end, m per m/s.
    coupling_gain: f64,
}

/// The paper's scenario at 5 Hz (Gauss–Seidel, as `scenario::fly`), max ‖η − η_d‖ from `from`.
fn fly(plant: LagPlant, delay: usize, told: Compensation, duration: f64, from: f64) -> Flight {
    let step = 0.2;
    let config = ControllerConfig {
        compensation: told,
        ..ControllerConfig::default()
    };
    let mut plant = plant;
    let mut controller = TrackingController::new(&config).unwrap();
    let mut command = Vector3::new(plant.airspeed, plant.course(), plant.altitude);
    let mut in_flight = VecDeque::from(vec![command; delay]);
    let mut max_error: f64 = 0.0;
    let mut max_vertical: f64 = 0.0;
    let mut coupling_gain = 0.0;
    let steps = (duration / step).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * step;
        let measured = plant.measurement(&command);
        if k == 0 {
            controller.start(t, &measured);
        }
        let o = controller.outputs(&measured);
        if t >= from {
            max_error = max_error.max(o.error_tracking);
            max_vertical = max_vertical.max((plant.altitude + o.reference[2]).abs());
        }
        controller.advance(t, step, &measured);
        let o = controller.outputs(&measured);
        coupling_gain = o.airspeed_to_altitude_gain;
        in_flight.push_back(Vector3::new(
            o.command_airspeed,
            o.command_course,
            o.command_altitude,
        ));
        command = in_flight.pop_front().unwrap();
        plant.advance(&command, step);
    }
    Flight {
        max_error,
        max_vertical,
        time_constants: controller.time_constants(),
        coupling_gain,
    }
}

fn told(latency: f64, lags: [f64; 3], heading_rate_form: bool) -> Compensation {
    Compensation {
        latency,
        airspeed_time_constant: lags[0],
        course_time_constant: lags[1],
        altitude_time_constant: lags[2],
        heading_rate_form,
        estimate_lag: false,
        ..Compensation::default()
    }
}

const LAGS: [f64; 3] = [2.0, 5.0, 3.0];

#[test]
fn a_led_first_order_autopilot_flies_the_design_model() {
    for form in [true, false] {
        let plant = LagPlant::new(LAGS, form);
        let untold = fly(plant, 0, Compensation::default(), 300.0, 170.0).max_error;
        let led = fly(plant, 0, told(0.0, LAGS, form), 300.0, 170.0).max_error;
        eprintln!("heading-rate form {form}: untold {untold:.2} m, told {led:.2} m");
        assert!(untold > 20.0, "the lags must matter: {untold} m");
        assert!(led < 1.5, "told: {led} m");
    }
}

#[test]
fn on_an_orbit_of_constant_ground_speed_the_two_course_forms_differ_little() {
    // The course-form gain of a bank-proportional autopilot, g K cos(χ − ψ)/V_g, is nearly
    // constant when V_g is; its heading-form gain g K/V_a is not, which the heading-rate lead
    // (C6) takes into account exactly. The wrong form costs a fraction of a metre here.
    for (plant_form, lead_form) in [(true, false), (false, true)] {
        let plant = LagPlant::new(LAGS, plant_form);
        let crossed = fly(plant, 0, told(0.0, LAGS, lead_form), 300.0, 170.0).max_error;
        let right = fly(plant, 0, told(0.0, LAGS, plant_form), 300.0, 170.0).max_error;
        eprintln!(
            "plant heading-rate {plant_form}: lead in the other form {crossed:.2} m, in its own {right:.2} m"
        );
        assert!(right < crossed && crossed < 2.0, "{crossed} m vs {right} m");
    }
}

#[test]
fn latency_and_lags_together() {
    let plant = LagPlant::new(LAGS, true);
    let untold = fly(plant, 5, Compensation::default(), 300.0, 170.0).max_error;
    let both = fly(plant, 5, told(1.0, LAGS, true), 300.0, 170.0).max_error;
    eprintln!("τ = 1 s and lags: untold {untold:.2} m, told {both:.2} m");
    assert!(both < 2.0, "{both} m");
}

#[test]
fn the_lags_are_estimated_online() {
    let plant = LagPlant::new(LAGS, true);
    let estimating = Compensation {
        heading_rate_form: true,
        estimate_lag: true,
        ..Compensation::default()
    };
    let f = fly(plant, 0, estimating, 420.0, 300.0);
    eprintln!(
        "estimating: {:.2} m after 300 s, T = {:.2?} s",
        f.max_error, f.time_constants
    );
    for (i, truth) in LAGS.iter().enumerate() {
        let relative = (f.time_constants[i] - truth).abs() / truth;
        assert!(relative < 0.2, "channel {i}: {:?}", f.time_constants);
    }
    assert!(f.max_error < 3.0, "{} m", f.max_error);
}

/// The estimator through a link latency τ = 1 s (the plant flies each command 5 steps after it
/// was sent): it must fit the aircraft against the commands sent τ before each step's middle,
/// read from the history. Against the newest command instead, every lag x = u − ȳ would carry
/// the command's change over τ − h/2 = 0.9 s, biasing each T̂ by about that (45 % of T_V).
#[test]
fn the_lags_are_estimated_online_through_a_link_latency() {
    let plant = LagPlant::new(LAGS, true);
    let estimating = Compensation {
        latency: 1.0,
        heading_rate_form: true,
        estimate_lag: true,
        ..Compensation::default()
    };
    let f = fly(plant, 5, estimating, 420.0, 300.0);
    eprintln!(
        "estimating through τ = 1 s: {:.2} m after 300 s, T = {:.2?} s",
        f.max_error, f.time_constants
    );
    for (i, truth) in LAGS.iter().enumerate() {
        let relative = (f.time_constants[i] - truth).abs() / truth;
        assert!(relative < 0.1, "channel {i}: {:?}", f.time_constants);
    }
}

/// An altitude hold of T_h = 80 s, beyond the estimator's limit: the estimate is clipped to
/// [`MAX_TIME_CONSTANT`], and the controller warns of it, once.
#[test]
fn a_lag_estimated_beyond_the_limit_is_clipped_and_warned_of_once() {
    use uav_track_fmu::control::compensation::{Warning, MAX_TIME_CONSTANT};
    let plant = LagPlant::new([2.0, 5.0, 80.0], true);
    let config = ControllerConfig {
        compensation: Compensation {
            heading_rate_form: true,
            estimate_lag: true,
            ..Compensation::default()
        },
        ..ControllerConfig::default()
    };
    let mut plant = plant;
    let mut controller = TrackingController::new(&config).unwrap();
    let mut command = Vector3::new(plant.airspeed, plant.course(), plant.altitude);
    let mut warnings = Vec::new();
    for k in 0..=1500 {
        let t = k as f64 * 0.2;
        let measured = plant.measurement(&command);
        controller.advance(t, 0.2, &measured);
        warnings.extend(std::iter::from_fn(|| controller.take_warning()));
        let o = controller.outputs(&measured);
        command = Vector3::new(o.command_airspeed, o.command_course, o.command_altitude);
        plant.advance(&command, 0.2);
    }
    eprintln!(
        "T = {:.2?} s, warnings {warnings:?}",
        controller.time_constants()
    );
    assert_eq!(controller.time_constants()[2], MAX_TIME_CONSTANT);
    assert_eq!(warnings, [Warning::EstimateClipped]);
}

/// docs/autopilot-compensation.md §2b: a course loop of second order that clips its bank, and a
/// slow throttle (ℓ T_V = 2: the along-track observer loop T_V s² + s + ℓ has ζ = 0.35). The
/// first-order leads and the estimate must never fly it worse than telling nothing.
#[test]
fn on_a_second_order_saturating_loop_with_a_slow_throttle_no_lead_is_worse_than_none() {
    let lags = [20.0, 5.0, 3.0];
    let plant = LagPlant::second_order(lags);
    let untold = fly(plant, 0, Compensation::default(), 420.0, 300.0).max_error;
    let all = fly(plant, 0, told(0.0, lags, true), 420.0, 300.0).max_error;
    let summed = fly(plant, 0, told(0.0, [20.0, 7.0, 3.0], true), 420.0, 300.0).max_error;
    let course_only = fly(plant, 0, told(0.0, [0.0, 7.0, 0.0], true), 420.0, 300.0).max_error;
    let estimating = Compensation {
        heading_rate_form: true,
        estimate_lag: true,
        ..Compensation::default()
    };
    let estimated = fly(plant, 0, estimating, 420.0, 300.0);
    eprintln!(
        "second order, slow throttle: untold {untold:.2} m, all told {all:.2} m (course lag + bank lag told: {summed:.2} m), course only \
         {course_only:.2} m, estimated {:.2} m (T = {:.2?} s)",
        estimated.max_error, estimated.time_constants
    );
    assert!(untold > 20.0, "the lags must matter: {untold} m");
    // Measured 93.4 m untold; 2.30 m told the steady-turn lag; 1.85 m estimated.
    assert!(
        all < 3.0 && estimated.max_error < 3.0,
        "{all} m, {} m",
        estimated.max_error
    );
    // The course estimate is the steady-turn lag 1/(g K/V) = 5 s; the bank lag adds none.
    assert!(
        (estimated.time_constants[1] - 5.0).abs() < 0.3,
        "{:?}",
        estimated.time_constants
    );
    // Leading by the sum of the loop's time constants (7 s) over-leads the turn (17.9 m), and
    // leaving the slow throttle unled costs half of the untold error (51.3 m): both still
    // better than nothing told.
    assert!(summed > 3.0 * all && summed < untold, "{summed} m");
    assert!(course_only < untold, "{course_only} m");
}

/// docs/autopilot-compensation.md §2c: the c172ap-like aircraft of the test above with an
/// altitude hold of second order (T₂ h″ + T_h h′ + h = h_c, ω_n = 0.11 rad/s, ζ = 0.25: gain 1.6
/// at −32° at the orbit's 0.075 rad/s) that also sinks in a bank before it answers. The second-order lead
/// (C11) with the channel's own (T_h, T₂) inverts the altitude hold on the orbit; the outer loop
/// (C12) with gain k divides what no lead reaches — the sink in the turn — by about 1 + k; neither
/// is worse than the first-order lead, and that is not worse than nothing.
#[test]
fn a_second_order_altitude_hold_is_led_by_c11_and_its_sink_in_a_turn_reduced_by_c12() {
    let lags = [20.0, 5.0, 4.5];
    let plant = LagPlant {
        altitude_t2: 82.6,
        bank_sink: 20.0,
        ..LagPlant::second_order(lags)
    };
    let first = told(0.0, lags, true);
    let flights = [
        ("untold", Compensation::default()),
        ("first order", first),
        (
            "second order",
            Compensation {
                second_order: Vector3::new(0.0, 0.0, 82.6),
                ..first
            },
        ),
        (
            "second order, k = 3",
            Compensation {
                second_order: Vector3::new(0.0, 0.0, 82.6),
                altitude_feedback: 3.0,
                ..first
            },
        ),
    ];
    let v: Vec<f64> = flights
        .iter()
        .map(|(name, c)| {
            let f = fly(plant, 0, *c, 420.0, 300.0);
            eprintln!(
                "{name}: max {:.2} m, vertical {:.2} m",
                f.max_error, f.max_vertical
            );
            f.max_vertical
        })
        .collect();
    assert!(v[1] <= v[0], "first order {} m vs untold {} m", v[1], v[0]);
    assert!(
        v[2] < 0.5 * v[1],
        "second order {} m vs first {} m",
        v[2],
        v[1]
    );
    assert!(v[3] < 0.5 * v[2], "k = 3: {} m vs {} m", v[3], v[2]);
}

/// docs/autopilot-compensation.md (C13): the integral outer loop h_c += k_I ∫ (ĥ − h) dt. On an
/// aircraft whose altitude hold wanders by itself like the c172ap's (±15 m over 450 s, which no
/// lead reaches: it is not a response to the command) it divides the wander by about
/// |1 + k_I/(jω)|; on one whose altitude hold holds, it changes the flight by less than a
/// centimetre.
#[test]
fn the_integral_outer_loop_removes_a_slow_wander_and_leaves_a_good_hold_alone() {
    let lags = [2.0, 2.0, 4.5];
    let wandering = LagPlant {
        hold_wander: 15.0,
        ..LagPlant::new(lags, false)
    };
    let led = told(0.0, lags, false);
    let integral = Compensation {
        altitude_integral_gain: 0.05,
        ..led
    };
    let without = fly(wandering, 0, led, 900.0, 300.0).max_vertical;
    let with = fly(wandering, 0, integral, 900.0, 300.0).max_vertical;
    eprintln!("wandering hold: vertical {without:.2} m without, {with:.2} m with k_I = 0.05");
    // |jω/(jω + k_I)| = 0.27 at ω = 2π/450 s: 15 m -> about 4 m.
    assert!(
        without > 12.0 && with < 0.4 * without,
        "{with} m vs {without} m"
    );

    let holding = LagPlant::new(lags, false);
    let a = fly(holding, 0, led, 300.0, 170.0);
    let b = fly(holding, 0, integral, 300.0, 170.0);
    eprintln!(
        "holding hold: {:.4} m without, {:.4} m with",
        a.max_error, b.max_error
    );
    assert!((b.max_error - a.max_error).abs() < 0.01 && b.max_vertical < a.max_vertical + 0.01);
}

/// (C13)'s anti-windup: an aircraft that cannot climb at all (its altitude hold is stuck) winds
/// the integral up to its limit and no further: the altitude command stays within
/// MAX_ALTITUDE_INTEGRAL_CORRECTION of the design model's altitude, and `saturated` says so.
#[test]
fn the_integral_outer_loop_is_held_at_its_limit() {
    let mut stuck = LagPlant::new([2.0, 2.0, 0.0], false); // T_h = 0: the plant never climbs
    stuck.altitude = 40.0; // 60 m below the orbit
    let config = ControllerConfig {
        compensation: Compensation {
            altitude_integral_gain: MAX_ALTITUDE_INTEGRAL_GAIN,
            ..Compensation::default()
        },
        ..ControllerConfig::default()
    };
    let mut controller = TrackingController::new(&config).unwrap();
    let mut command = Vector3::new(stuck.airspeed, stuck.course(), stuck.altitude);
    let mut largest: f64 = 0.0;
    let mut saturated_at_end = false;
    for k in 0..1500 {
        let t = k as f64 * 0.2;
        let measured = stuck.measurement(&command);
        if k == 0 {
            controller.start(t, &measured);
        }
        controller.advance(t, 0.2, &measured);
        let o = controller.outputs(&measured);
        largest = largest.max((o.command_altitude + o.model_position[2]).abs());
        saturated_at_end = o.saturated;
        command = Vector3::new(o.command_airspeed, o.command_course, o.command_altitude);
        stuck.advance(&command, 0.2);
    }
    assert!(
        largest <= MAX_ALTITUDE_INTEGRAL_CORRECTION + 1e-9,
        "{largest} m"
    );
    assert!(
        largest > 0.99 * MAX_ALTITUDE_INTEGRAL_CORRECTION,
        "{largest} m"
    );
    assert!(saturated_at_end);
}

/// The lags, C(s) and the aircraft of the (C14) tests: first-order channels whose altitude hold
/// also answers the airspeed command through C.
fn coupled_aircraft() -> ([f64; 3], CrossCoupling, LagPlant) {
    let lags = [2.0, 2.0, 3.0];
    let coupling = CrossCoupling {
        gain: 5.0,
        frequency: 0.1,
        damping: 0.5,
    };
    let coupled = LagPlant {
        airspeed_coupling: coupling,
        ..LagPlant::new(lags, false)
    };
    (lags, coupling, coupled)
}

/// docs/autopilot-compensation.md (C14): an aircraft whose altitude hold also answers the
/// airspeed command, h = hold(h_c + C(s) V_c), flown on the paper's orbit in a 3 m/s wind (the
/// airspeed command swings by ±3 m/s around it): told C, the controller takes C(s) V_c out of
/// its altitude command and flies as on the same aircraft without the coupling; told nothing of
/// it, the coupling is in the vertical error. Told half of it, half of it is left.
#[test]
fn the_airspeed_coupling_is_taken_out_of_the_altitude_command() {
    let (lags, coupling, coupled) = coupled_aircraft();
    let led = told(0.0, lags, false);
    let decoupled = Compensation {
        airspeed_to_altitude: coupling,
        ..led
    };
    let half = Compensation {
        airspeed_to_altitude: CrossCoupling {
            gain: 0.5 * coupling.gain,
            ..coupling
        },
        ..led
    };
    let clean = fly(LagPlant::new(lags, false), 0, led, 300.0, 170.0);
    let untold = fly(coupled, 0, led, 300.0, 170.0);
    let with = fly(coupled, 0, decoupled, 300.0, 170.0);
    let with_half = fly(coupled, 0, half, 300.0, 170.0);
    eprintln!(
        "vertical: uncoupled {:.3} m; coupled untold {:.3} m, told {:.3} m, told half {:.3} m",
        clean.max_vertical, untold.max_vertical, with.max_vertical, with_half.max_vertical
    );
    assert!(untold.max_vertical > 5.0 * clean.max_vertical + 1.0);
    assert!(with.max_vertical < clean.max_vertical + 0.05 * untold.max_vertical);
    let left = with_half.max_vertical - clean.max_vertical;
    let all = untold.max_vertical - clean.max_vertical;
    assert!(
        (0.3 * all..0.7 * all).contains(&left),
        "{left} m of {all} m"
    );
}

/// docs/autopilot-compensation.md §3, (C14) estimated: the aircraft of the test above flown
/// with `estimateLag` and C's band-pass told without its gain. The estimator finds G_p within
/// 20 %, and the vertical error falls to within a fifth of the way from the uncoupled flight
/// to the flight that estimates the lags only; with the default band-pass (half C's frequency)
/// it is no worse than the lags only (within a millimetre). On the same aircraft without the
/// coupling it finds nothing (gain 0: the altitude command of the plain estimator, bit for bit).
#[test]
fn the_airspeed_coupling_is_estimated_online() {
    let (lags, coupling, coupled) = coupled_aircraft();
    let estimating = Compensation {
        estimate_lag: true,
        ..Compensation::default()
    };
    let band_only = Compensation {
        airspeed_to_altitude: coupling.with_gain(0.0),
        ..estimating
    };
    let clean = fly(LagPlant::new(lags, false), 0, band_only, 420.0, 300.0);
    let left_in = fly(coupled, 0, estimating, 420.0, 300.0);
    let estimated = fly(coupled, 0, band_only, 420.0, 300.0);
    let clean_default = fly(LagPlant::new(lags, false), 0, estimating, 420.0, 300.0);
    let lags_only = Compensation {
        estimate_coupling: false,
        ..band_only
    };
    let lags_only = fly(coupled, 0, lags_only, 420.0, 300.0);
    eprintln!(
        "vertical: uncoupled {:.3} m; coupled, C's band-pass told {:.3} m (G_p {:.2}), \
         the default band-pass {:.3} m (G_p {:.2}), the lags only {:.3} m",
        clean.max_vertical,
        estimated.max_vertical,
        estimated.coupling_gain,
        left_in.max_vertical,
        left_in.coupling_gain,
        lags_only.max_vertical
    );
    assert_eq!(clean.coupling_gain, 0.0);
    assert_eq!(clean_default.coupling_gain, 0.0);
    assert_eq!(clean.max_error, clean_default.max_error);
    let relative = (estimated.coupling_gain - coupling.gain).abs() / coupling.gain;
    assert!(relative < 0.2, "G_p {}", estimated.coupling_gain);
    assert_eq!(lags_only.coupling_gain, 0.0);
    let all = lags_only.max_vertical;
    // (It is used for moments there: 0.1 mm worse.)
    assert!(
        left_in.max_vertical <= all + 1e-3,
        "{} m against {all} m",
        left_in.max_vertical
    );
    assert!(
        estimated.max_vertical < clean.max_vertical + 0.2 * (all - clean.max_vertical),
        "{} m against {} m uncoupled, {} m coupled",
        estimated.max_vertical,
        clean.max_vertical,
        all
    );
}
