//! Angles: one wrapping rule for the plant, the design model and the tests.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to (−π, π], rad.
///
/// Non-finite input (NaN, ±∞) is returned unchanged: a bad angle must reach the finiteness
/// checks of the caller (a step that produced it is refused and rolled back), not turn into a
/// plausible 0.
pub fn wrap_angle(angle: f64) -> f64 {
    if !angle.is_finite() {
        return angle;
    }
    let y = angle.rem_euclid(TAU);
    if y > PI {
        y - TAU
    } else {
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_to_the_half_open_interval_and_keeps_non_finite_values() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + TAU)).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
        assert!(wrap_angle(f64::NAN).is_nan());
        assert_eq!(wrap_angle(f64::INFINITY), f64::INFINITY);
        assert_eq!(wrap_angle(f64::NEG_INFINITY), f64::NEG_INFINITY);
    }
}
