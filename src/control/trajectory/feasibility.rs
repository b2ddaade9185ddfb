//! Feasibility before flight: the trajectory sampled against the flight envelope and the
//! airframe in the declared wind.

use nalgebra::Vector3;

use crate::airframe::AirframeField;
use crate::airframe::{Airframe, GRAVITY};
use crate::control::envelope::Envelope;
use crate::control::reference::Reference;
use crate::control::{Field, Invalid};

/// Spacing of the samples, s (at most [`MAX_SAMPLES`] samples; longer spans are sampled
/// more coarsely).
pub const SAMPLE_STEP: f64 = 0.1;
pub const MAX_SAMPLES: f64 = 200_000.0;

/// What flying η_d takes at one instant, for a point mass in coordinated flight in a steady
/// wind w: air velocity v_a = η_d' − w (airspeed V_a = |v_a|, û = v_a/V_a), flight-path angle
/// γ = asin(−û_d), the specific force the lift must give, f⊥ = (η_d'' − g ê_d) minus its
/// component along û, load factor n = |f⊥|/g, bank angle φ = atan2(f⊥·ê_r, f⊥·ê_u) with
/// ê_r = ê_d × û/|ê_d × û| (right wing) and ê_u = ê_r × û, and thrust
/// T = m (η_d''·û − g û_d) + D(V_a, n) (eqs. 17–23 solved for the inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    pub airspeed: f64,
    pub flight_path_angle: f64,
    pub load_factor: f64,
    pub bank: f64,
    pub thrust: f64,
}

impl Demand {
    pub fn of(
        velocity: &Vector3<f64>,
        acceleration: &Vector3<f64>,
        wind: &Vector3<f64>,
        airframe: &Airframe,
    ) -> Self {
        let air = velocity - wind;
        let airspeed = air.norm();
        let down = Vector3::z();
        if airspeed.is_nan() || airspeed <= 1e-9 {
            return Demand {
                airspeed,
                flight_path_angle: 0.0,
                load_factor: 1.0,
                bank: 0.0,
                thrust: airframe.drag(airspeed.max(1e-9), 1.0),
            };
        }
        let u = air / airspeed;
        let f = acceleration - GRAVITY * down;
        let f_perp = f - u * f.dot(&u);
        let load_factor = f_perp.norm() / GRAVITY;
        let right = down.cross(&u);
        let bank = if right.norm() > 1e-9 {
            let right = right.normalize();
            let up = right.cross(&u);
            f_perp.dot(&right).atan2(f_perp.dot(&up))
        } else {
            0.0
        };
        let thrust = airframe.mass * (acceleration.dot(&u) - GRAVITY * u.z)
            + airframe.drag(airspeed, load_factor);
        Demand {
            airspeed,
            flight_path_angle: (-u.z).clamp(-1.0, 1.0).asin(),
            load_factor,
            bank,
            thrust,
        }
    }
}

/// The result of [`check`].
#[derive(Debug, Clone, PartialEq)]
pub struct Feasibility {
    /// Smallest relative margin to any limit over the samples, (limit − need)/limit, 1
    /// (negative: infeasible).
    pub margin: f64,
    /// When it occurred, s.
    pub margin_time: f64,
    /// The first violation in time, as a sentence naming the time, the limit and by how much.
    pub violation: Option<Invalid>,
}

/// The relative margins (limit − need)/limit of [`limits`], without the sentences.
fn margins(d: &Demand, env: &Envelope, airframe: &Airframe) -> [f64; 7] {
    let n_max = airframe
        .max_load_factor(d.airspeed)
        .min(env.max_load_factor);
    let rel = |limit: f64, slack: f64| slack / limit.abs().max(1e-12);
    [
        rel(env.max_airspeed, env.max_airspeed - d.airspeed),
        rel(env.min_airspeed, d.airspeed - env.min_airspeed),
        rel(
            env.max_flight_path_angle,
            env.max_flight_path_angle - d.flight_path_angle.abs(),
        ),
        rel(env.max_roll, env.max_roll - d.bank.abs()),
        rel(n_max, n_max - d.load_factor),
        rel(env.min_load_factor, d.load_factor - env.min_load_factor),
        rel(airframe.max_thrust, airframe.max_thrust - d.thrust),
    ]
}

/// One limit at one instant: relative margin and, when violated, the sentence.
fn limits(d: &Demand, env: &Envelope, airframe: &Airframe, t: f64) -> [(f64, Option<Invalid>); 7] {
    // Called for violations only (see `instant`): formatting costs more than the check.
    let deg = f64::to_degrees;
    let stall = airframe.max_load_factor(d.airspeed);
    // The upper load-factor limit that acts: (text before its field, the field, text after).
    let (n_max, n_max_limit) = if stall < env.max_load_factor {
        (
            stall,
            (
                format!("the stall limit at {:.1} m/s airspeed (", d.airspeed),
                Field::Airframe(AirframeField::MaxLiftCoefficient),
                format!(") = {stall:.2}"),
            ),
        )
    } else {
        (
            env.max_load_factor,
            (
                String::new(),
                Field::MaxLoadFactor,
                format!(" = {}", env.max_load_factor),
            ),
        )
    };
    let gamma = d.flight_path_angle.abs();
    let bank = d.bank.abs();
    let rel = |limit: f64, slack: f64| slack / limit.abs().max(1e-12);
    let over = |slack: f64, text: Invalid| (slack < 0.0).then_some(text);
    [
        (
            rel(env.max_airspeed, env.max_airspeed - d.airspeed),
            over(
                env.max_airspeed - d.airspeed,
                Invalid::starting(
                    format!(
                        "trajectory needs {:.2} m/s airspeed at t = {t:.1} s; ",
                        d.airspeed
                    ),
                    Field::MaxAirspeed,
                )
                .text(format!(
                    " = {} ({:.2} m/s over)",
                    env.max_airspeed,
                    d.airspeed - env.max_airspeed
                )),
            ),
        ),
        (
            rel(env.min_airspeed, d.airspeed - env.min_airspeed),
            over(
                d.airspeed - env.min_airspeed,
                Invalid::starting(
                    format!(
                        "trajectory needs {:.2} m/s airspeed at t = {t:.1} s; ",
                        d.airspeed
                    ),
                    Field::MinAirspeed,
                )
                .text(format!(
                    " = {} ({:.2} m/s under)",
                    env.min_airspeed,
                    env.min_airspeed - d.airspeed
                )),
            ),
        ),
        (
            rel(env.max_flight_path_angle, env.max_flight_path_angle - gamma),
            over(
                env.max_flight_path_angle - gamma,
                Invalid::starting(
                    format!(
                        "trajectory needs a flight-path angle of {:.1} deg at t = {t:.1} s; ",
                        deg(d.flight_path_angle)
                    ),
                    Field::MaxFlightPathAngle,
                )
                .text(format!(
                    " = {:.1} deg ({:.1} deg over)",
                    deg(env.max_flight_path_angle),
                    deg(gamma - env.max_flight_path_angle)
                )),
            ),
        ),
        (
            rel(env.max_roll, env.max_roll - bank),
            over(
                env.max_roll - bank,
                Invalid::starting(
                    format!(
                        "trajectory needs a {:.1} deg bank at t = {t:.1} s; ",
                        deg(bank)
                    ),
                    Field::MaxRoll,
                )
                .text(format!(
                    " = {:.1} deg ({:.1} deg over)",
                    deg(env.max_roll),
                    deg(bank - env.max_roll)
                )),
            ),
        ),
        (
            rel(n_max, n_max - d.load_factor),
            over(
                n_max - d.load_factor,
                Invalid::starting(
                    format!(
                        "trajectory needs a load factor of {:.2} at t = {t:.1} s; {}",
                        d.load_factor, n_max_limit.0
                    ),
                    n_max_limit.1,
                )
                .text(format!(
                    "{} ({:.2} over)",
                    n_max_limit.2,
                    d.load_factor - n_max
                )),
            ),
        ),
        (
            rel(env.min_load_factor, d.load_factor - env.min_load_factor),
            over(
                d.load_factor - env.min_load_factor,
                Invalid::starting(
                    format!(
                        "trajectory needs a load factor of {:.2} at t = {t:.1} s; ",
                        d.load_factor
                    ),
                    Field::MinLoadFactor,
                )
                .text(format!(
                    " = {} ({:.2} under)",
                    env.min_load_factor,
                    env.min_load_factor - d.load_factor
                )),
            ),
        ),
        (
            rel(airframe.max_thrust, airframe.max_thrust - d.thrust),
            over(
                airframe.max_thrust - d.thrust,
                Invalid::starting(
                    format!(
                        "trajectory needs {:.2} N of thrust at t = {t:.1} s; ",
                        d.thrust
                    ),
                    Field::Airframe(AirframeField::MaxThrust),
                )
                .text(format!(
                    " = {} ({:.2} N over)",
                    airframe.max_thrust,
                    d.thrust - airframe.max_thrust
                )),
            ),
        ),
    ]
}

/// The smallest relative margin at one instant of `reference`, and the first violated limit's
/// sentence when `explain` (for `input` trajectories, checked as their samples arrive).
pub fn instant(
    reference: &impl Reference,
    envelope: &Envelope,
    airframe: &Airframe,
    wind: &Vector3<f64>,
    t: f64,
) -> (f64, Option<Invalid>) {
    margin_at(reference, envelope, airframe, wind, t, true)
}

fn margin_at(
    reference: &impl Reference,
    envelope: &Envelope,
    airframe: &Airframe,
    wind: &Vector3<f64>,
    t: f64,
    explain: bool,
) -> (f64, Option<Invalid>) {
    let r = reference.at(t);
    let d = Demand::of(&r.velocity, &r.acceleration, wind, airframe);
    let margin = margins(&d, envelope, airframe)
        .into_iter()
        .map(|m| if m.is_nan() { f64::NEG_INFINITY } else { m })
        .fold(f64::INFINITY, f64::min);
    let violation = (explain && margin < 0.0)
        .then(|| {
            limits(&d, envelope, airframe, t)
                .into_iter()
                .find_map(|(_, violation)| violation)
        })
        .flatten()
        .or_else(|| {
            (explain && margin < 0.0).then(|| {
                Invalid::new(
                    Field::TrajectoryKind,
                    format!(" gives no defined flight condition at t = {t:.1} s: {d:?}"),
                )
            })
        });
    (margin, violation)
}

/// Samples `reference` over [t0, t1] every [`SAMPLE_STEP`] and checks each instant's
/// [`Demand`] in the (horizontal) wind `wind` against the envelope and the airframe: airspeed,
/// flight-path angle, bank, load factor (envelope and stall), thrust.
pub fn check(
    reference: &impl Reference,
    envelope: &Envelope,
    airframe: &Airframe,
    wind: &Vector3<f64>,
    t0: f64,
    t1: f64,
) -> Feasibility {
    let span = (t1 - t0).max(0.0);
    let n = (span / SAMPLE_STEP).ceil().clamp(1.0, MAX_SAMPLES) as u64;
    let mut out = Feasibility {
        margin: f64::INFINITY,
        margin_time: t0,
        violation: None,
    };
    for i in 0..=n {
        let t = t0 + span * i as f64 / n as f64;
        let explain = out.violation.is_none();
        let (margin, violation) = margin_at(reference, envelope, airframe, wind, t, explain);
        if margin < out.margin {
            out.margin = margin;
            out.margin_time = t;
        }
        if explain {
            out.violation = violation;
        }
    }
    // The first violation may be a graze; say where the trajectory is worst, too.
    if let Some(first) = &out.violation {
        let r = reference.at(out.margin_time);
        let d = Demand::of(&r.velocity, &r.acceleration, wind, airframe);
        let worst = margins(&d, envelope, airframe)
            .into_iter()
            .zip(limits(&d, envelope, airframe, out.margin_time))
            .filter_map(|(m, (_, text))| text.map(|t| (m, t)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, text)) = worst {
            if &text != first {
                out.violation = Some(
                    first
                        .clone()
                        .text(format!("; worst at t = {:.1} s: ", out.margin_time))
                        .then(text),
                );
            }
        }
    }
    out
}
