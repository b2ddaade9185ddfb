//! Airframe parameters of a Zagi-class flying wing, shared by the plant and the design model.
//!
//! Values from Beard & McLain, *Small Unmanned Aircraft* (2012), Appendix E (Zagi), except where
//! a comment says otherwise.

use serde::{Deserialize, Serialize};

use crate::invalid::Invalid;

/// The airspeed the paper flies the Zagi at, m/s (its 15 m/s orbit): the point the plant's
/// autopilot is designed at, the controller's fallback and the compensation's reference
/// airspeed are this one number.
pub const NOMINAL_AIRSPEED: f64 = 15.0;

/// Standard gravity g_c, m/s² (the paper's "gravitational constant at Earth sea level").
pub const GRAVITY: f64 = 9.806_65;

/// Point-mass airframe data used by eqs. (17)–(23) of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Airframe {
    /// Mass m, kg.
    pub mass: f64,
    /// Wing planform area S, m².
    pub wing_area: f64,
    /// Wing span b, m.
    pub wing_span: f64,
    /// Air density ρ, kg/m³.
    pub air_density: f64,
    /// Parasitic drag coefficient C_D0, 1. Beard & McLain list 0.0163 for the bare Zagi
    /// wing; 0.025 accounts for propeller and fuselage drag of a flying airframe.
    pub parasitic_drag: f64,
    /// Oswald efficiency e, 1.
    pub oswald_efficiency: f64,
    /// Maximum lift coefficient C_L,max, 1 (stall), used for the load-factor limit.
    pub max_lift_coefficient: f64,
    /// Maximum thrust, N. Not from the book: chosen so that 25 m/s level flight and a 15° climb
    /// at 18 m/s are both within reach.
    pub max_thrust: f64,
}

impl Airframe {
    /// The Zagi flying wing.
    pub const ZAGI: Airframe = Airframe {
        mass: 1.56,
        wing_area: 0.2589,
        wing_span: 1.4224,
        air_density: 1.2682,
        parasitic_drag: 0.025,
        oswald_efficiency: 0.9,
        max_lift_coefficient: 1.2,
        max_thrust: 10.0,
    };

    /// Aspect ratio AR = b²/S, 1.
    pub fn aspect_ratio(&self) -> f64 {
        self.wing_span * self.wing_span / self.wing_area
    }

    /// Induced-drag factor K = 1/(π e AR) of the drag polar C_D = C_D0 + K C_L², 1.
    pub fn induced_drag_factor(&self) -> f64 {
        1.0 / (std::f64::consts::PI * self.oswald_efficiency * self.aspect_ratio())
    }

    /// Dynamic pressure times wing area, q S = ½ ρ V² S, N.
    pub fn dynamic_pressure_area(&self, airspeed: f64) -> f64 {
        self.polar().dynamic_pressure_area(airspeed)
    }

    /// Drag D, N, at airspeed V_a (m/s) and load factor n = L/(m g_c) (1), from the drag polar
    /// with C_L = n m g_c / (q S).
    pub fn drag(&self, airspeed: f64, load_factor: f64) -> f64 {
        self.polar().drag(airspeed, load_factor)
    }

    /// Largest load factor the wing can produce at airspeed V_a before stalling, 1.
    pub fn max_load_factor(&self, airspeed: f64) -> f64 {
        self.polar().max_load_factor(airspeed)
    }

    /// The airframe with its polar's constants computed, for many drag evaluations.
    #[inline]
    pub fn polar(&self) -> Polar {
        Polar {
            airframe: *self,
            half_density: 0.5 * self.air_density,
            induced_drag_factor: self.induced_drag_factor(),
            weight: self.mass * GRAVITY,
        }
    }

    /// The first field that is not physically meaningful (each > 0 but the parasitic drag,
    /// which is >= 0: a zero mass, area, density or thrust limit divides by zero).
    pub fn validate(&self) -> Result<(), Invalid<AirframeField>> {
        use AirframeField::*;
        let checks = [
            (Mass, self.mass),
            (WingArea, self.wing_area),
            (WingSpan, self.wing_span),
            (AirDensity, self.air_density),
            (OswaldEfficiency, self.oswald_efficiency),
            (MaxLiftCoefficient, self.max_lift_coefficient),
            (MaxThrust, self.max_thrust),
        ];
        for (field, value) in checks {
            if !(value.is_finite() && value > 0.0) {
                return Err(Invalid::new(
                    field,
                    format!(" must be finite and > 0, got {value}"),
                ));
            }
        }
        if !(self.parasitic_drag.is_finite() && self.parasitic_drag >= 0.0) {
            return Err(Invalid::new(
                ParasiticDrag,
                format!(" must be finite and >= 0, got {}", self.parasitic_drag),
            ));
        }
        Ok(())
    }
}

/// A field of [`Airframe`], for [`Airframe::validate`]'s message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AirframeField {
    Mass,
    WingArea,
    WingSpan,
    AirDensity,
    ParasiticDrag,
    OswaldEfficiency,
    MaxLiftCoefficient,
    MaxThrust,
}

/// An airframe with the constants of its drag polar and stall limit computed once (½ ρ,
/// K = 1/(π e AR), m g_c): [`Polar::drag`], [`Polar::max_load_factor`] and
/// [`Polar::dynamic_pressure_area`] are what [`Airframe`]'s methods of the same names compute
/// (they compute through these), without the constants again at every call; the plant makes one
/// a substep. Dereferences to the airframe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polar {
    airframe: Airframe,
    half_density: f64,
    induced_drag_factor: f64,
    weight: f64,
}

impl Polar {
    /// q S = ½ ρ V² S, N.
    #[inline]
    pub fn dynamic_pressure_area(&self, airspeed: f64) -> f64 {
        self.half_density * airspeed * airspeed * self.airframe.wing_area
    }

    /// [`Airframe::drag`].
    #[inline]
    pub fn drag(&self, airspeed: f64, load_factor: f64) -> f64 {
        let a = &self.airframe;
        let qs = self.dynamic_pressure_area(airspeed);
        let lift = load_factor * a.mass * GRAVITY;
        // D = qS C_D0 + K L²/(qS): the polar written without dividing by C_L.
        qs * a.parasitic_drag + self.induced_drag_factor * lift * lift / qs
    }

    /// [`Airframe::max_load_factor`].
    #[inline]
    pub fn max_load_factor(&self, airspeed: f64) -> f64 {
        self.airframe.max_lift_coefficient * self.dynamic_pressure_area(airspeed) / self.weight
    }
}

impl std::ops::Deref for Polar {
    type Target = Airframe;
    fn deref(&self) -> &Airframe {
        &self.airframe
    }
}

impl Default for Airframe {
    fn default() -> Self {
        Self::ZAGI
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn zagi_level_flight_drag_is_plausible() {
        let a = Airframe::ZAGI;
        assert_relative_eq!(a.aspect_ratio(), 7.8146, epsilon = 1e-3);
        // Lift-to-drag ratio of a small flying wing at cruise: between 8 and 16.
        let d = a.drag(15.0, 1.0);
        let l_over_d = a.mass * GRAVITY / d;
        assert!((8.0..16.0).contains(&l_over_d), "L/D = {l_over_d}");
        // Thrust limit covers 25 m/s level flight with margin.
        assert!(a.drag(25.0, 1.0) < 0.5 * a.max_thrust);
        // A 45° banked turn (n = √2) at 12 m/s does not stall.
        assert!(a.max_load_factor(12.0) > std::f64::consts::SQRT_2);
    }
}
