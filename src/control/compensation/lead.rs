//! The commands led by the exact inverse of the autopilot's channels: y_c = ŷ + T ŷ′ (C5), the
//! heading-rate course form (C6) and the second-order lead y_c = ŷ + T ŷ′ + T₂ ŷ″ (C11), with
//! the design model's rates they multiply.

use super::{At, Hold, MAX_COURSE_LEAD};
use crate::airframe::GRAVITY;
use crate::angle::wrap_angle as wrap;
use crate::control::design_model::DesignModel;
use crate::control::envelope::{Envelope, Saturation};
use crate::control::law::{LawOutput, ModelState};
use crate::control::reference::{RefPoint, Reference};
use nalgebra::Vector3;

/// The design model's channel rates ŷ′ that the leads multiply, at the design-model state `x`
/// with its law evaluation `law` and the model's wind `wind`: (V̂_a′ (m/s²), the course lead's
/// rate (rad/s), ĥ′ (m/s)), so that each lead is T ŷ′ (C5). The course rate is the heading's
/// share of χ̂′ ([`course_rate`]) in course form and, in heading-rate form with V_ref,
/// (g/V_ref) atan(V̂_a ψ̂′/g) (C6). They are also the lag estimator's instrument (C7).
pub fn lead_rates<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
    heading_rate_airspeed: Option<f64>,
) -> Vector3<f64> {
    let course = match heading_rate_airspeed {
        // (C6): the course error whose bank K·e turns the heading at ψ̂′,
        // e = atan(V̂_a ψ̂′/g)/K with 1/K = g T/V_ref.
        Some(v_ref) => GRAVITY / v_ref * (x.xi[0] * law.xi_dot[2] / GRAVITY).atan(),
        None => course_rate(model, x, law, wind),
    };
    // ĥ′ = −η̂′₃, δ included.
    Vector3::new(law.xi_dot[0], course, -law.position_dot[2])
}

/// The commands (V_c, χ_c, h_c) led by the exact inverse of first-order channels with time
/// constants `lags` = (T_V, T_χ, T_h), y_c = ŷ + T ŷ′ with `rates` = ŷ′ from [`lead_rates`]
/// ((C5)/(C6)), at the design-model state `x`. `plain` are the unled commands (V̂_a, χ̂, ĥ).
/// With `second` = Some((T₂, ŷ″)) a channel with T₂ ≠ 0 is led to second order,
/// y_c = ŷ + T ŷ′ + T₂ ŷ″ ((C11), ŷ″ the rates' derivative along the design model's flow).
/// A channel with T = 0 and T₂ = 0 is returned unchanged (bit for bit). Limits: airspeed within
/// the envelope, |course lead| ≤ [`MAX_COURSE_LEAD`], |altitude lead| ≤ (T_h + √|T₂|) V̂_a
/// sin γ_max; a cut lead is reported as [`Saturation::COMPENSATION`].
pub fn lead(
    envelope: &Envelope,
    x: &ModelState,
    rates: &Vector3<f64>,
    plain: &Vector3<f64>,
    lags: &Vector3<f64>,
    second: Option<(&Vector3<f64>, &Vector3<f64>)>,
) -> (Vector3<f64>, Saturation) {
    let (t2, accel) = second.map_or((Vector3::zeros(), Vector3::zeros()), |(t2, a)| (*t2, *a));
    let led = |i: usize| {
        let first = lags[i] * rates[i];
        if t2[i] != 0.0 {
            first + t2[i] * accel[i]
        } else {
            first
        }
    };
    let mut out = *plain;
    let mut cut = false;
    if lags[0] > 0.0 || t2[0] != 0.0 {
        let wanted = plain[0] + led(0);
        out[0] = wanted.clamp(envelope.min_airspeed, envelope.max_airspeed);
        cut |= out[0] != wanted;
    }
    if lags[1] > 0.0 || t2[1] != 0.0 {
        let wanted = led(1);
        let limited = wanted.clamp(-MAX_COURSE_LEAD, MAX_COURSE_LEAD);
        cut |= limited != wanted;
        out[1] = wrap(plain[1] + limited);
    }
    if lags[2] > 0.0 || t2[2] != 0.0 {
        let span = if t2[2] != 0.0 {
            lags[2] + t2[2].abs().sqrt()
        } else {
            lags[2]
        };
        let bound = span * x.xi[0].abs() * envelope.max_flight_path_angle.sin();
        let wanted = led(2);
        let limited = wanted.clamp(-bound, bound);
        cut |= limited != wanted;
        out[2] = plain[2] + limited;
    }
    let mut saturation = Saturation::NONE;
    saturation.set_if(cut, Saturation::COMPENSATION);
    (out, saturation)
}

/// The second time derivatives of the commands (airspeed, course, altitude) on a reference
/// point `r` flown in the horizontal wind `wind`, for the second-order lead (C11): with the air
/// velocity a = η_r′ − w, b = η_r″, c = η_r‴, V = ‖a‖, V′ = a·b/V, V″ = (b·b + a·c − V′²)/V;
/// the ground track χ = atan2(v_e, v_n) of v = η_r′, χ′ = N/G with N = v_n b_e − v_e b_n,
/// G = v_n² + v_e², χ″ = (N′ G − N G′)/G²; h″ = −b₃. 0 where a speed vanishes.
pub fn reference_accelerations(r: &RefPoint, wind: &Vector3<f64>) -> Vector3<f64> {
    let (v, b, c) = (r.velocity, r.acceleration, r.jerk);
    let a = v - wind;
    let speed = a.norm();
    let airspeed = if speed > 1e-3 {
        let rate = a.dot(&b) / speed;
        (b.dot(&b) + a.dot(&c) - rate * rate) / speed
    } else {
        0.0
    };
    let g = v[0] * v[0] + v[1] * v[1];
    let course = if g > 1e-6 {
        let n = v[0] * b[1] - v[1] * b[0];
        let dn = v[0] * c[1] - v[1] * c[0];
        let dg = 2.0 * (v[0] * b[0] + v[1] * b[1]);
        (dn * g - n * dg) / (g * g)
    } else {
        0.0
    };
    Vector3::new(airspeed, course, -b[2])
}

/// The part of the design model's course rate that its heading produces,
/// (∂χ̂/∂ψ̂) ψ̂′: v̂ = f1(ξ̂) + w (horizontal), v̂_ψ′ = (∂f1/∂ψ) ψ̂′,
/// χ̂_ψ′ = (v̂_n v̂_ψe′ − v̂_e v̂_ψn′)/(v̂_n² + v̂_e²); 0 where the ground speed vanishes.
///
/// What airspeed and flight-path changes do to the course in wind is kinematics, not the
/// autopilot's course loop, so it is not led: including it counts it twice and feeds the law's
/// thrust jitter (V̂_a′) into the course command (measured in `tests/compensation.rs`: 2.7 m
/// instead of 1.3 m on a first-order course channel with T = 5 s).
pub fn course_rate<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
) -> f64 {
    let v = model.f1(&x.xi) + wind;
    ground_track_rate(&v, &(model.df1(&x.xi).column(2) * law.xi_dot[2]))
}

/// The full rate of the design model's course command, χ̂′ = d/dt atan2(v̂_e, v̂_n) with
/// v̂ = f1(ξ̂) + w and v̂′ = (∂f1/∂ξ) ξ̂′ (the wind held): what a time shift of the command needs
/// (C9), unlike the lead's heading share ([`course_rate`]); 0 where the ground speed vanishes.
pub fn full_course_rate<M: DesignModel>(
    model: &M,
    x: &ModelState,
    law: &LawOutput,
    wind: &Vector3<f64>,
) -> f64 {
    let v = model.f1(&x.xi) + wind;
    ground_track_rate(&v, &(model.df1(&x.xi) * law.xi_dot))
}

/// d/dt atan2(v_e, v_n) for a ground velocity `v` changing at `dv`, rad/s; 0 where the ground
/// speed vanishes.
fn ground_track_rate(v: &Vector3<f64>, dv: &Vector3<f64>) -> f64 {
    let g2 = v[0] * v[0] + v[1] * v[1];
    if g2 < 1e-6 {
        0.0
    } else {
        (v[0] * dv[1] - v[1] * dv[0]) / g2
    }
}

impl<R: Reference> At<'_, R> {
    /// The unled commands (V̂_a, χ̂, ĥ); with a hold over the step just taken, at its middle:
    /// ŷ − (h/2) ŷ′ with the full rates ŷ′ (C9).
    pub fn plain_commands(&self, law: &LawOutput) -> Vector3<f64> {
        let x = self.state;
        let (v, gam, psi) = (x.xi[0], x.xi[1], x.xi[2]);
        let w = self.held.wind;
        let course = (v * psi.sin() * gam.cos() + w[1]).atan2(v * psi.cos() * gam.cos() + w[0]);
        let plain = Vector3::new(v, course, -x.position[2]);
        let h = self.time - self.held.time;
        if self.config.hold != Hold::SameStep || h.is_nan() || h <= 0.0 {
            return plain;
        }
        let rates = Vector3::new(
            law.xi_dot[0],
            full_course_rate(&self.model, x, law, &w),
            -law.position_dot[2],
        );
        let mut shifted = plain - 0.5 * h * rates;
        // The model's airspeed at mid-step was inside the envelope; its first-order estimate
        // can step past it (JSBSim c172x: 55.01 m/s for 55): clamped, as the true value is.
        let env = &self.model.envelope;
        shifted[0] = shifted[0].clamp(env.min_airspeed, env.max_airspeed);
        shifted
    }

    /// The commands led with `lags` at the model rates `rates`, and whether a lead was cut.
    pub fn led_commands(
        &self,
        law: &LawOutput,
        rates: &Vector3<f64>,
        lags: &Vector3<f64>,
    ) -> (Vector3<f64>, Saturation) {
        let comp = self.config;
        let accel = comp.has_second_order().then(|| self.lead_accelerations());
        lead(
            &self.model.envelope,
            self.state,
            rates,
            &self.plain_commands(law),
            lags,
            accel.as_ref().map(|a| (&comp.second_order, a)),
        )
    }

    /// The second derivatives of the three commands on the tracked reference, y_r″ (airspeed
    /// m/s³, course rad/s², altitude m/s²), for the second-order lead (C11): the design model
    /// converges onto the reference (Lemma 1), so these are what its ŷ″ tends to, without the
    /// observer's δ″ = ℓ (η″ − η̂″) — the aircraft's own acceleration, which a lead T₂ ŷ″ would
    /// feed back into its command with the gain T₂ ℓ ([`reference_accelerations`]).
    fn lead_accelerations(&self) -> Vector3<f64> {
        reference_accelerations(&self.tracked(self.time), &self.held.wind)
    }

    /// The design model's channel rates ŷ′ now ([`lead_rates`]).
    pub fn lead_rates(&self, law: &LawOutput) -> Vector3<f64> {
        lead_rates(
            &self.model,
            self.state,
            law,
            &self.held.wind,
            self.config.heading_rate_airspeed(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_ground_track_rate_is_that_of_atan2_and_zero_without_ground_speed() {
        // A velocity turning at 0.1 rad/s: v = 15 (cos, sin) of 0.3 rad, v' = 0.1 x v rotated.
        let (s, c) = 0.3f64.sin_cos();
        let v = Vector3::new(15.0 * c, 15.0 * s, -1.0);
        let dv = Vector3::new(-1.5 * s, 1.5 * c, 0.4);
        assert_relative_eq!(ground_track_rate(&v, &dv), 0.1, epsilon = 1e-12);
        // No ground speed (a hover in the wind): no course to turn, 0 rather than 0/0.
        assert_eq!(ground_track_rate(&Vector3::zeros(), &dv), 0.0);
        assert_eq!(ground_track_rate(&Vector3::new(1e-4, 0.0, 0.0), &dv), 0.0);
    }

    /// The commands (airspeed, course, altitude) that fly the reference point `r` in `wind`.
    fn commands_of(r: &RefPoint, wind: &Vector3<f64>) -> Vector3<f64> {
        let a = r.velocity - wind;
        Vector3::new(a.norm(), r.velocity[1].atan2(r.velocity[0]), -r.position[2])
    }

    /// The central second difference of `commands` at `t` (step 1 ms, the course unwrapped).
    fn second_difference(commands: impl Fn(f64) -> Vector3<f64>, t: f64) -> Vector3<f64> {
        let e = 1e-3;
        let (m, c, p) = (commands(t - e), commands(t), commands(t + e));
        let mut d2 = (p - 2.0 * c + m) / (e * e);
        d2[1] = (wrap(p[1] - c[1]) - wrap(c[1] - m[1])) / (e * e);
        d2
    }

    #[test]
    fn reference_accelerations_are_the_second_derivatives_of_the_commands_on_the_reference() {
        use crate::control::InclinedOrbit;
        let orbit = InclinedOrbit::default();
        let wind = Vector3::new(1.0, 3.0, 0.0);
        for t in [3.0, 17.0, 40.0] {
            let d2 = second_difference(|t| commands_of(&orbit.at(t), &wind), t);
            let exact = reference_accelerations(&orbit.at(t), &wind);
            for i in 0..3 {
                assert!(
                    (exact[i] - d2[i]).abs() < 1e-4 * (1.0 + d2[i].abs()),
                    "t = {t}, channel {i}: {} vs finite difference {}",
                    exact[i],
                    d2[i]
                );
            }
        }
    }

    /// The design model at the origin, flying north at 15 m/s, level.
    fn straight_and_level() -> ModelState {
        ModelState {
            position: Vector3::zeros(),
            xi: Vector3::new(15.0, 0.0, 0.0),
            phi: 0.0,
        }
    }

    #[test]
    fn a_second_order_lead_adds_t2_times_the_acceleration_and_nothing_at_t2_zero() {
        let (envelope, x) = (Envelope::default(), straight_and_level());
        let rates = Vector3::new(0.1, 0.02, 0.3);
        let plain = Vector3::new(15.0, 0.5, 100.0);
        let lags = Vector3::new(2.0, 5.0, 3.0);
        let accel = Vector3::new(0.01, 0.001, 0.02);
        let (first, _) = lead(&envelope, &x, &rates, &plain, &lags, None);
        let zero = Vector3::zeros();
        let (same, _) = lead(&envelope, &x, &rates, &plain, &lags, Some((&zero, &accel)));
        assert_eq!(first, same);
        let t2 = Vector3::new(100.0, 20.0, 80.0);
        let (second, cut) = lead(&envelope, &x, &rates, &plain, &lags, Some((&t2, &accel)));
        assert!(!cut.any());
        for i in 0..3 {
            assert_relative_eq!(second[i], first[i] + t2[i] * accel[i], epsilon = 1e-12);
        }
        // A channel with T = 0 is led by its T₂ alone.
        let (only, _) = lead(&envelope, &x, &rates, &plain, &zero, Some((&t2, &accel)));
        assert_relative_eq!(only[2], plain[2] + t2[2] * accel[2], epsilon = 1e-12);
    }

    /// (C5) with T = 0 and T₂ = 0 is no lead: each such channel is returned bit for bit, even
    /// an airspeed outside the envelope, an unwrapped course and a non-finite rate, and nothing
    /// is reported cut.
    #[test]
    fn a_channel_without_a_lag_is_returned_unchanged_whatever_its_value_and_rate() {
        let (envelope, x) = (Envelope::default(), straight_and_level());
        let plain = Vector3::new(envelope.max_airspeed + 50.0, 4.0, 100.0);
        let zero = Vector3::zeros();
        for rates in [
            Vector3::new(0.1, 0.02, 0.3),
            Vector3::new(f64::INFINITY, f64::NAN, f64::NEG_INFINITY),
        ] {
            for second in [None, Some((&zero, &rates))] {
                let (out, cut) = lead(&envelope, &x, &rates, &plain, &zero, second);
                assert_eq!(out, plain, "rates {rates:?}");
                assert!(!cut.any());
            }
        }
    }

    /// Each channel's lead alone beyond its limit (the airspeed envelope, a quarter turn of
    /// course, the climb (T_h + √|T₂|) V̂_a sin γ_max) is cut exactly to the limit and reported
    /// as COMPENSATION, whichever channel it is; the others are returned unchanged.
    #[test]
    fn a_lead_beyond_its_limit_is_cut_to_it_and_reported_in_every_channel() {
        let (envelope, x) = (Envelope::default(), straight_and_level());
        let plain = Vector3::new(15.0, 0.5, 100.0);
        let climb = 15.0 * envelope.max_flight_path_angle.sin();
        let t2 = Vector3::new(0.0, 0.0, 4.0);
        let accel = Vector3::new(0.0, 0.0, 1.0);
        for sign in [1.0, -1.0] {
            for i in 0..3 {
                let mut lags = Vector3::zeros();
                lags[i] = 5.0;
                let rates = Vector3::new(20.0, 1.0, 50.0) * sign;
                let mut limit = plain;
                limit[0] = if sign > 0.0 {
                    envelope.max_airspeed
                } else {
                    envelope.min_airspeed
                };
                limit[1] = wrap(0.5 + sign * MAX_COURSE_LEAD);
                limit[2] = 100.0 + sign * 5.0 * climb;
                let (out, cut) = lead(&envelope, &x, &rates, &plain, &lags, None);
                assert!(cut.contains(Saturation::COMPENSATION), "channel {i}");
                for j in 0..3 {
                    let want = if j == i { limit[j] } else { plain[j] };
                    assert_relative_eq!(out[j], want, epsilon = 1e-12);
                }
                if i == 2 {
                    // With T₂ the altitude bound widens to (T_h + √|T₂|) V̂_a sin γ_max.
                    let (out, cut) =
                        lead(&envelope, &x, &rates, &plain, &lags, Some((&t2, &accel)));
                    assert!(cut.any());
                    assert_relative_eq!(out[2], 100.0 + sign * 7.0 * climb, epsilon = 1e-12);
                }
            }
        }
        // Inside every limit: nothing is cut.
        let lags = Vector3::new(1.0, 1.0, 1.0);
        let rates = Vector3::new(0.5, 0.1, 1.0);
        let (out, cut) = lead(&envelope, &x, &rates, &plain, &lags, None);
        assert!(!cut.any());
        assert_relative_eq!(out, plain + rates, epsilon = 1e-12);
    }

    /// The same identity on a path whose ground track turns at a varying rate (on the orbit
    /// χ″ is nearly 0, so the course term was not exercised): η = (12t + 20 sin 0.2t,
    /// 0.3t² + 5 cos 0.3t, −100 − 2 sin 0.25t), against central second differences of
    /// (‖η′ − w‖, atan2(η′_e, η′_n), −η₃), in wind and without.
    #[test]
    fn reference_accelerations_match_second_differences_on_a_path_with_a_varying_turn() {
        let at = |t: f64| {
            let (s2, c2) = (0.2 * t).sin_cos();
            let (s3, c3) = (0.3 * t).sin_cos();
            let (s4, c4) = (0.25 * t).sin_cos();
            RefPoint {
                position: Vector3::new(
                    12.0 * t + 20.0 * s2,
                    0.3 * t * t + 5.0 * c3,
                    -100.0 - 2.0 * s4,
                ),
                velocity: Vector3::new(12.0 + 4.0 * c2, 0.6 * t - 1.5 * s3, -0.5 * c4),
                acceleration: Vector3::new(-0.8 * s2, 0.6 - 0.45 * c3, 0.125 * s4),
                jerk: Vector3::new(-0.16 * c2, 0.135 * s3, 0.03125 * c4),
            }
        };
        for wind in [Vector3::zeros(), Vector3::new(1.0, 3.0, 0.0)] {
            for t in [5.0, 23.0, 41.0] {
                let d2 = second_difference(|t| commands_of(&at(t), &wind), t);
                assert!(
                    d2[1].abs() > 1e-3,
                    "t = {t}: the course must turn at a varying rate"
                );
                let exact = reference_accelerations(&at(t), &wind);
                for i in 0..3 {
                    assert!(
                        (exact[i] - d2[i]).abs() < 1e-4 * (1.0 + d2[i].abs()),
                        "t = {t}, channel {i}: {} vs finite difference {}",
                        exact[i],
                        d2[i]
                    );
                }
            }
        }
    }

    /// The controller at `time`, told `config`, with the design model in state `x` and the
    /// measurement held since `held_time` in the wind `wind` (on the paper's orbit).
    fn at<'a>(
        config: &'a super::super::Compensation,
        gains: &'a crate::control::Gains,
        (time, held_time): (f64, f64),
        x: &'a ModelState,
        held: &'a mut crate::control::Held,
        wind: Vector3<f64>,
    ) -> At<'a, crate::control::InclinedOrbit> {
        use crate::airframe::Airframe;
        *held = crate::control::Held {
            time: held_time,
            position: x.position,
            velocity: crate::control::FixedWingUav::new(Airframe::ZAGI, Envelope::default())
                .f1(&x.xi)
                + wind,
            wind,
            delayed_model: None,
        };
        At {
            config,
            model: crate::control::FixedWingUav::new(Airframe::ZAGI, Envelope::default()),
            gains,
            time,
            latency: 0.0,
            state: x,
            held,
            reference: crate::control::InclinedOrbit::default(),
        }
    }

    /// Without a hold the unled commands are the design model's airspeed V̂_a, the course of its
    /// ground velocity f1(ξ̂) + w (climbing or sinking, in a wind across both axes) and its
    /// altitude −p̂_d.
    #[test]
    fn the_unled_commands_are_the_models_airspeed_ground_course_and_altitude() {
        let (config, gains) = (super::super::Compensation::default(), Default::default());
        let mut held = Default::default();
        let wind = Vector3::new(-4.0, 3.0, 0.5);
        for (gamma, psi) in [(-0.2, 0.3), (0.15, 2.5), (0.3, -2.0), (-0.1, -0.7)] {
            let x = ModelState {
                position: Vector3::new(10.0, -20.0, -130.0),
                xi: Vector3::new(17.0, gamma, psi),
                phi: 0.1,
            };
            let at = at(&config, &gains, (5.0, 4.8), &x, &mut held, wind);
            let ground = at.model.f1(&x.xi) + wind;
            let got = at.plain_commands(&at.law());
            assert_eq!(got[0], 17.0);
            assert_relative_eq!(got[1], ground[1].atan2(ground[0]), epsilon = 1e-12);
            assert_eq!(got[2], 130.0);
        }
    }
}
