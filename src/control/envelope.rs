//! The flight envelope the design model is kept inside, and the record of which limit acted.
//!
//! The design model's states are the autopilot commands, so they must stay flyable. Lemma 1 says
//! nothing about limits; near them the law is singular (L_g f1 loses rank at V_a → 0, cos γ → 0,
//! cos φ → 0, u_n → 0) or asks for |sin φ| > 1. The envelope acts in three layers, each reported
//! through [`Saturation`]:
//! 1. *rate governor*: the state rates the law asks for (ξ̂' = (V̂_a', γ̂', ψ̂') and φ̂') are
//!    clamped so that a state approaching its limit slows down exponentially
//!    (e.g. V̂_a' ≤ λ_V (V_max − V̂_a));
//! 2. *input limits*: thrust, load factor (including stall, [`crate::airframe::Airframe::max_load_factor`]),
//!    the wanted sin φ (bank limit, tightened at low speed so a level turn does not stall) and
//!    the roll rate. When the airspeed row is cut off (thrust at a limit, or the airspeed
//!    governor acting) the flight-path row keeps priority: it realises the vertical share of
//!    the wanted acceleration with the V̂_a' that really happens, and the along-track share is
//!    given up (see [`crate::control::FixedWingUav`]; without it the model limit-cycled between
//!    ±15° in turbulence);
//! 3. *projection*: after each integration step the states are clamped into the box — a safety
//!    net that is inactive whenever layers 1–2 suffice.
//!
//! While any limit acts, V3' = −k1|e|² − k2|z|² − k3 z_φ² no longer holds; it holds again
//! (exactly) once they release.

use serde::{Deserialize, Serialize};

use super::{Field, Invalid};

/// Flight-envelope parameters of the design model (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// Lowest commanded airspeed, m/s.
    pub min_airspeed: f64,
    /// Highest commanded airspeed, m/s.
    pub max_airspeed: f64,
    /// Largest |roll| φ̂, rad.
    pub max_roll: f64,
    /// Largest |flight-path angle| γ̂, rad.
    pub max_flight_path_angle: f64,
    /// Smallest load factor u_n (> 0 keeps L_g f1 invertible), 1.
    pub min_load_factor: f64,
    /// Largest load factor u_n (also capped by the stall limit at the current airspeed), 1.
    pub max_load_factor: f64,
    /// Largest |roll rate| û₃ = φ̂', rad/s.
    pub max_roll_rate: f64,
    /// Rate λ_V with which V̂_a may approach its limits, 1/s.
    pub airspeed_recovery_rate: f64,
    /// Rate λ_γ with which γ̂ may approach its limits, 1/s.
    pub flight_path_recovery_rate: f64,
    /// Rate λ_φ with which φ̂ may approach its limits, 1/s.
    pub roll_recovery_rate: f64,
}

impl Default for Envelope {
    fn default() -> Self {
        Self {
            min_airspeed: 10.0,
            max_airspeed: 25.0,
            max_roll: 45f64.to_radians(),
            max_flight_path_angle: 15f64.to_radians(),
            min_load_factor: 0.5,
            max_load_factor: 3.0,
            max_roll_rate: 1.0,
            airspeed_recovery_rate: 0.5,
            flight_path_recovery_rate: 1.0,
            roll_recovery_rate: 5.0,
        }
    }
}

impl Envelope {
    /// The first field that is not usable: the rates and lower limits > 0, the angle limits in
    /// (0, π/2) (at π/2 the law divides by cos φ̂ or cos γ̂ = 0), each upper limit above its
    /// lower one.
    pub fn validate(&self) -> Result<(), Invalid> {
        use Field::*;
        let positive = [
            (MinAirspeed, self.min_airspeed),
            (MinLoadFactor, self.min_load_factor),
            (MaxRollRate, self.max_roll_rate),
            (AirspeedRecoveryRate, self.airspeed_recovery_rate),
            (FlightPathRecoveryRate, self.flight_path_recovery_rate),
            (RollRecoveryRate, self.roll_recovery_rate),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(Invalid::new(
                    field,
                    format!(" must be finite and > 0, got {value}"),
                ));
            }
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        for (field, value) in [
            (MaxRoll, self.max_roll),
            (MaxFlightPathAngle, self.max_flight_path_angle),
        ] {
            if !(value.is_finite() && value > 0.0 && value < half_pi) {
                return Err(Invalid::new(
                    field,
                    format!(" must be in (0, pi/2), got {value}"),
                ));
            }
        }
        for (high, value, low, bound) in [
            (
                MaxAirspeed,
                self.max_airspeed,
                MinAirspeed,
                self.min_airspeed,
            ),
            (
                MaxLoadFactor,
                self.max_load_factor,
                MinLoadFactor,
                self.min_load_factor,
            ),
        ] {
            if !(value.is_finite() && value > bound) {
                return Err(Invalid::new(high, " must be finite and > ")
                    .field(low)
                    .text(format!(", got {value}")));
            }
        }
        Ok(())
    }
}

/// Which limits acted (a bit set; [`Saturation::NONE`] = the unmodified law).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Saturation(pub u16);

impl Saturation {
    /// No limit acted.
    pub const NONE: Self = Self(0);
    /// Airspeed rate governor or airspeed projection.
    pub const AIRSPEED: Self = Self(1 << 0);
    /// Flight-path-angle rate governor or projection.
    pub const FLIGHT_PATH: Self = Self(1 << 1);
    /// Bank limit on the wanted sin φ, or roll projection.
    pub const ROLL: Self = Self(1 << 2);
    /// Roll-rate limit (including the roll rate governor).
    pub const ROLL_RATE: Self = Self(1 << 3);
    /// Load-factor limit (n_min, n_max or stall).
    pub const LOAD_FACTOR: Self = Self(1 << 4);
    /// Thrust limit (0 or max thrust).
    pub const THRUST: Self = Self(1 << 5);
    /// A singularity guard acted (a denominator was bounded away from 0).
    pub const SINGULAR: Self = Self(1 << 6);
    /// A measured input was not finite and was replaced.
    pub const INVALID_INPUT: Self = Self(1 << 7);
    /// A latency or autopilot-lag compensation was cut by a limit
    /// ([`crate::control::compensation::lead()`]).
    pub const COMPENSATION: Self = Self(1 << 8);

    const NAMES: [(Self, &'static str); 9] = [
        (Self::AIRSPEED, "AIRSPEED"),
        (Self::FLIGHT_PATH, "FLIGHT_PATH"),
        (Self::ROLL, "ROLL"),
        (Self::ROLL_RATE, "ROLL_RATE"),
        (Self::LOAD_FACTOR, "LOAD_FACTOR"),
        (Self::THRUST, "THRUST"),
        (Self::SINGULAR, "SINGULAR"),
        (Self::INVALID_INPUT, "INVALID_INPUT"),
        (Self::COMPENSATION, "COMPENSATION"),
    ];

    /// True if any limit acted.
    pub fn any(self) -> bool {
        self.0 != 0
    }

    /// True if every limit in `other` acted.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Adds `other` if `hit`.
    pub fn set_if(&mut self, hit: bool, other: Self) {
        if hit {
            self.0 |= other.0;
        }
    }

    /// Names of the limits that acted (their constants' names), in a fixed order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::NAMES
            .into_iter()
            .filter(move |(flag, _)| self.contains(*flag))
            .map(|(_, name)| name)
    }

    /// Name of the first limit that acted, `""` if none.
    pub fn first_name(self) -> &'static str {
        self.names().next().unwrap_or("")
    }
}

impl std::ops::BitOr for Saturation {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

impl std::ops::BitOrAssign for Saturation {
    fn bitor_assign(&mut self, rhs: Self) {
        self.0 |= rhs.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Field::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert_eq!(Envelope::default().validate(), Ok(()));
        let e = Envelope {
            max_airspeed: 5.0,
            ..Envelope::default()
        };
        assert_eq!(e.validate().unwrap_err().subject(), Field::MaxAirspeed);
        let e = Envelope {
            max_roll: f64::NAN,
            ..Envelope::default()
        };
        assert_eq!(e.validate().unwrap_err().subject(), Field::MaxRoll);
        let e = Envelope {
            min_load_factor: 0.0,
            ..Envelope::default()
        };
        assert_eq!(e.validate().unwrap_err().subject(), Field::MinLoadFactor);
    }

    /// Every parameter's admissible range, at and beyond its edges: a value outside is refused
    /// with a message naming the parameter, a value just inside is accepted.
    #[test]
    fn each_bound_is_refused_at_its_edge_and_accepted_just_inside() {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let d = Envelope::default();
        type Set = fn(&mut Envelope, f64);
        let check = |name: Field, set: Set, refused: &[f64], accepted: &[f64]| {
            for &v in refused {
                let mut e = d;
                set(&mut e, v);
                let msg = e.validate().expect_err(&format!("{name:?} = {v} accepted"));
                assert_eq!(msg.subject(), name, "{name:?} = {v}: {msg}");
            }
            for &v in accepted {
                let mut e = d;
                set(&mut e, v);
                assert_eq!(e.validate(), Ok(()), "{name:?} = {v}");
            }
        };
        let not_finite = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        let positive: [(Field, Set); 6] = [
            (MinAirspeed, |e, v| e.min_airspeed = v),
            (MinLoadFactor, |e, v| e.min_load_factor = v),
            (MaxRollRate, |e, v| e.max_roll_rate = v),
            (AirspeedRecoveryRate, |e, v| e.airspeed_recovery_rate = v),
            (FlightPathRecoveryRate, |e, v| {
                e.flight_path_recovery_rate = v
            }),
            (RollRecoveryRate, |e, v| e.roll_recovery_rate = v),
        ];
        for (name, set) in positive {
            check(name, set, &[0.0, -0.0, -1.0], &[1e-9, 0.3]);
            check(name, set, &not_finite, &[]);
        }
        let angles: [(Field, Set); 2] = [
            (MaxRoll, |e, v| e.max_roll = v),
            (MaxFlightPathAngle, |e, v| e.max_flight_path_angle = v),
        ];
        for (name, set) in angles {
            check(
                name,
                set,
                &[0.0, -0.1, half_pi, 2.0],
                &[1e-9, half_pi - 1e-9],
            );
            check(name, set, &not_finite, &[]);
        }
        // The upper bounds: finite and above the lower bound (equal is refused).
        let (v0, n0) = (d.min_airspeed, d.min_load_factor);
        check(
            MaxAirspeed,
            |e, v| e.max_airspeed = v,
            &[v0, v0 - 1.0],
            &[v0 + 1e-9, 1e6],
        );
        check(MaxAirspeed, |e, v| e.max_airspeed = v, &not_finite, &[]);
        check(
            MaxLoadFactor,
            |e, v| e.max_load_factor = v,
            &[n0, n0 - 0.1],
            &[n0 + 1e-9, 50.0],
        );
        check(
            MaxLoadFactor,
            |e, v| e.max_load_factor = v,
            &not_finite,
            &[],
        );
    }

    /// `|` and `|=` are the union of two sets of limits (overlapping sets included), `contains`
    /// is inclusion, `set_if` adds only when told, and the names come in the fixed order.
    #[test]
    fn saturation_is_a_set_of_limits() {
        let all = Saturation::NAMES.map(|(flag, _)| flag);
        for (i, &a) in all.iter().enumerate() {
            assert!(a.any() && a.contains(a) && a.contains(Saturation::NONE));
            assert_eq!(a | a, a);
            assert!(!Saturation::NONE.contains(a));
            for &b in &all[i + 1..] {
                assert!(!a.contains(b) && !b.contains(a));
                let ab = a | b;
                assert!(ab.contains(a) && ab.contains(b) && ab.contains(a | b));
                assert!(!a.contains(ab));
                // Overlapping sets: (a ∪ b) ∪ (b) = a ∪ b, and |= is the same union.
                assert_eq!(ab | b, ab);
                let mut c = ab;
                c |= b;
                assert_eq!(c, ab);
                c |= a;
                assert_eq!(c, ab);
                let mut d = a;
                d.set_if(false, b);
                assert_eq!(d, a);
                d.set_if(true, b);
                assert_eq!(d, ab);
                d.set_if(true, b);
                assert_eq!(d, ab);
                assert_eq!(ab.first_name(), Saturation::NAMES[i].1);
                assert_eq!(ab.names().count(), 2);
            }
        }
        let every = all.iter().fold(Saturation::NONE, |s, &f| s | f);
        let names: Vec<_> = every.names().collect();
        assert_eq!(names, Saturation::NAMES.map(|(_, n)| n));
        assert!(!Saturation::NONE.any());
        assert_eq!(Saturation::NONE.names().count(), 0);
    }

    #[test]
    fn saturation_names() {
        let s = Saturation::ROLL | Saturation::THRUST;
        assert!(s.any() && s.contains(Saturation::ROLL) && !s.contains(Saturation::AIRSPEED));
        assert_eq!(s.names().collect::<Vec<_>>(), ["ROLL", "THRUST"]);
        assert_eq!(s.first_name(), "ROLL");
        assert_eq!(Saturation::NONE.first_name(), "");
    }
}
