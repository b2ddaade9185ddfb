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
    let y = rem_euclid_tau(angle);
    if y > PI {
        y - TAU
    } else {
        y
    }
}

/// `x.rem_euclid(TAU)`, bit for bit, without the library's `fmod` for |x| < 16 τ.
///
/// `x % TAU` is exact (the remainder is representable); below 16 τ it is computed here by
/// subtracting 8 τ, 4 τ, 2 τ and τ where they fit, each subtraction exact (Sterbenz: the
/// operand is within [y, 2y) of the y subtracted), the result carrying the sign of x as
/// `fmod`'s does (−τ gives −0). NaN and ±∞ take the library path.
#[inline]
pub fn rem_euclid_tau(x: f64) -> f64 {
    let a = x.abs();
    let r = if a < TAU {
        x
    } else if a < 16.0 * TAU {
        let mut r = a;
        for k in [8.0, 4.0, 2.0, 1.0] {
            let y = k * TAU;
            if r >= y {
                r -= y;
            }
        }
        r.copysign(x)
    } else {
        x % TAU
    };
    // f64::rem_euclid: r + |rhs| for a negative remainder.
    if r < 0.0 {
        r + TAU
    } else {
        r
    }
}

/// sin and cos of one angle, computed once for every use of that angle (bit for bit the
/// values `angle.sin()` and `angle.cos()` give).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SinCos {
    pub sin: f64,
    pub cos: f64,
}

impl SinCos {
    #[inline]
    pub fn of(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self { sin, cos }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_euclidean_remainder_is_the_librarys_bit_for_bit() {
        let special = [
            0.0,
            -0.0,
            TAU,
            -TAU,
            2.0 * TAU,
            -2.0 * TAU,
            15.0 * TAU,
            16.0 * TAU,
            -16.0 * TAU,
            PI,
            -PI,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut x = 0.123_f64;
        let sweep = (0..200_000).map(|k| {
            x = (x * 1103.515245 + 0.12345).fract();
            (x - 0.5) * 240.0 * f64::from(k % 7 + 1) / 7.0
        });
        let near = (-17..=17).flat_map(|k| {
            let m = f64::from(k) * TAU;
            [m, m.next_up(), m.next_down()]
        });
        for v in special.into_iter().chain(sweep).chain(near) {
            let (a, b) = (rem_euclid_tau(v), v.rem_euclid(TAU));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{v:e}: {a:e} != {b:e}"
            );
        }
    }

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
