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

/// Flight-envelope parameters of the design model (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// Lowest commanded airspeed, m/s.
    pub airspeed_min: f64,
    /// Highest commanded airspeed, m/s.
    pub airspeed_max: f64,
    /// Largest |roll| φ̂, rad.
    pub roll_max: f64,
    /// Largest |flight-path angle| γ̂, rad.
    pub flight_path_max: f64,
    /// Smallest load factor u_n (> 0 keeps L_g f1 invertible), 1.
    pub load_factor_min: f64,
    /// Largest load factor u_n (also capped by the stall limit at the current airspeed), 1.
    pub load_factor_max: f64,
    /// Largest |roll rate| û₃ = φ̂', rad/s.
    pub roll_rate_max: f64,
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
            airspeed_min: 10.0,
            airspeed_max: 25.0,
            roll_max: 45f64.to_radians(),
            flight_path_max: 15f64.to_radians(),
            load_factor_min: 0.5,
            load_factor_max: 3.0,
            roll_rate_max: 1.0,
            airspeed_recovery_rate: 0.5,
            flight_path_recovery_rate: 1.0,
            roll_recovery_rate: 5.0,
        }
    }
}

impl Envelope {
    /// Names the first parameter that is not usable.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("envelope.minAirspeed", self.airspeed_min),
            ("envelope.minLoadFactor", self.load_factor_min),
            ("envelope.maxRollRate", self.roll_rate_max),
            ("envelope.airspeedRecoveryRate", self.airspeed_recovery_rate),
            (
                "envelope.flightPathRecoveryRate",
                self.flight_path_recovery_rate,
            ),
            ("envelope.rollRecoveryRate", self.roll_recovery_rate),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("{name} must be finite and > 0, got {value}"));
            }
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        for (name, value) in [
            ("envelope.maxRoll", self.roll_max),
            ("envelope.maxFlightPathAngle", self.flight_path_max),
        ] {
            if !(value.is_finite() && value > 0.0 && value < half_pi) {
                return Err(format!("{name} must be in (0, pi/2), got {value}"));
            }
        }
        if !(self.airspeed_max.is_finite() && self.airspeed_max > self.airspeed_min) {
            return Err(format!(
                "envelope.maxAirspeed must be finite and > envelope.minAirspeed, got {}",
                self.airspeed_max
            ));
        }
        if !(self.load_factor_max.is_finite() && self.load_factor_max > self.load_factor_min) {
            return Err(format!(
                "envelope.maxLoadFactor must be finite and > envelope.minLoadFactor, got {}",
                self.load_factor_max
            ));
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
        (Self::AIRSPEED, "airspeed"),
        (Self::FLIGHT_PATH, "flightPathAngle"),
        (Self::ROLL, "roll"),
        (Self::ROLL_RATE, "rollRate"),
        (Self::LOAD_FACTOR, "loadFactor"),
        (Self::THRUST, "thrust"),
        (Self::SINGULAR, "singularity"),
        (Self::INVALID_INPUT, "invalidInput"),
        (Self::COMPENSATION, "compensation"),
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

    /// Names of the limits that acted, in a fixed order.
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

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert_eq!(Envelope::default().validate(), Ok(()));
        let e = Envelope {
            airspeed_max: 5.0,
            ..Envelope::default()
        };
        assert!(e.validate().unwrap_err().contains("envelope.maxAirspeed"));
        let e = Envelope {
            roll_max: f64::NAN,
            ..Envelope::default()
        };
        assert!(e.validate().unwrap_err().contains("envelope.maxRoll"));
        let e = Envelope {
            load_factor_min: 0.0,
            ..Envelope::default()
        };
        assert!(e.validate().unwrap_err().contains("envelope.minLoadFactor"));
    }

    #[test]
    fn saturation_names() {
        let s = Saturation::ROLL | Saturation::THRUST;
        assert!(s.any() && s.contains(Saturation::ROLL) && !s.contains(Saturation::AIRSPEED));
        assert_eq!(s.names().collect::<Vec<_>>(), ["roll", "thrust"]);
        assert_eq!(s.first_name(), "roll");
        assert_eq!(Saturation::NONE.first_name(), "");
    }
}
