//! Forward-mode dual numbers, used to differentiate α̂₃ of eq. (4)–(5) exactly along the
//! closed-loop trajectory (the α̂₃' of eq. (7)).
//!
//! [`Real`] is the scalar the design model and the law are written in; `f64` evaluates the law,
//! [`Dual<N>`] evaluates it together with `N` directional derivatives. Piecewise functions
//! (`min`, `max`, `clamp`) pick a branch by the real part and differentiate that branch, which is
//! the one-sided derivative the integrator actually follows.

use nalgebra::{ClosedAddAssign, ClosedDivAssign, ClosedMulAssign, ClosedSubAssign};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// The scalar type the control law is generic over (`f64` or [`Dual`]).
pub trait Real:
    nalgebra::Scalar
    + Copy
    + PartialOrd
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + ClosedDivAssign
    + Neg<Output = Self>
{
    /// A constant (zero derivative).
    fn cst(value: f64) -> Self;
    /// The real part.
    fn re(self) -> f64;
    /// sin x.
    fn sin(self) -> Self;
    /// cos x.
    fn cos(self) -> Self;
    /// √x; the derivative is set to 0 at x ≤ 0 instead of ±∞ (callers keep x away from 0).
    fn sqrt(self) -> Self;
    /// atan2(self, x); derivative 0 at the origin.
    fn atan2(self, x: Self) -> Self;
    /// sin x from `sin_cos` = (sin, cos) of its real part, computed before: bit for bit
    /// [`Real::sin`] when they are `re().sin()` and `re().cos()`.
    fn sin_given(self, sin_cos: (f64, f64)) -> Self;
    /// cos x from (sin, cos) of its real part: bit for bit [`Real::cos`], as `sin_given`.
    fn cos_given(self, sin_cos: (f64, f64)) -> Self;
    /// The larger of two values, by real part.
    fn max(self, other: Self) -> Self {
        if self.re() >= other.re() {
            self
        } else {
            other
        }
    }
    /// The smaller of two values, by real part.
    fn min(self, other: Self) -> Self {
        if self.re() <= other.re() {
            self
        } else {
            other
        }
    }
}

impl Real for f64 {
    fn cst(value: f64) -> Self {
        value
    }
    fn re(self) -> f64 {
        self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self.max(0.0))
    }
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    fn sin_given(self, sin_cos: (f64, f64)) -> Self {
        sin_cos.0
    }
    fn cos_given(self, sin_cos: (f64, f64)) -> Self {
        sin_cos.1
    }
}

/// A dual number x + Σ dᵢ εᵢ with εᵢ εⱼ = 0: the value and `N` directional derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// Value.
    pub re: f64,
    /// Directional derivatives.
    pub du: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A value with the given derivatives.
    pub fn new(re: f64, du: [f64; N]) -> Self {
        Self { re, du }
    }

    /// A value whose derivative along direction `dir` is `d` (0 along the others).
    pub fn seeded(re: f64, dir: usize, d: f64) -> Self {
        let mut du = [0.0; N];
        du[dir] = d;
        Self { re, du }
    }

    /// Chain rule: f(x) with f'(x) = `slope`.
    fn chain(self, value: f64, slope: f64) -> Self {
        let mut du = self.du;
        for d in &mut du {
            *d *= slope;
        }
        Self { re: value, du }
    }
}

impl<const N: usize> PartialOrd for Dual<N> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        self += rhs;
        self
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    fn add_assign(&mut self, rhs: Self) {
        self.re += rhs.re;
        for (a, b) in self.du.iter_mut().zip(rhs.du) {
            *a += b;
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(mut self, rhs: Self) -> Self {
        self -= rhs;
        self
    }
}

impl<const N: usize> SubAssign for Dual<N> {
    fn sub_assign(&mut self, rhs: Self) {
        self.re -= rhs.re;
        for (a, b) in self.du.iter_mut().zip(rhs.du) {
            *a -= b;
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        let mut du = [0.0; N];
        for (i, d) in du.iter_mut().enumerate() {
            *d = self.du[i] * rhs.re + self.re * rhs.du[i];
        }
        Self {
            re: self.re * rhs.re,
            du,
        }
    }
}

impl<const N: usize> MulAssign for Dual<N> {
    fn mul_assign(&mut self, rhs: Self) {
        *self = *self * rhs;
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, rhs: Self) -> Self {
        // Callers guard the denominator; (a/b)' = (a' b − a b')/b².
        let inv = 1.0 / rhs.re;
        let re = self.re * inv;
        let mut du = [0.0; N];
        for (i, d) in du.iter_mut().enumerate() {
            *d = (self.du[i] - re * rhs.du[i]) * inv;
        }
        Self { re, du }
    }
}

impl<const N: usize> DivAssign for Dual<N> {
    fn div_assign(&mut self, rhs: Self) {
        *self = *self / rhs;
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.chain(-self.re, -1.0)
    }
}

impl<const N: usize> Real for Dual<N> {
    fn cst(value: f64) -> Self {
        Self {
            re: value,
            du: [0.0; N],
        }
    }
    fn re(self) -> f64 {
        self.re
    }
    fn sin(self) -> Self {
        self.chain(self.re.sin(), self.re.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.re.cos(), -self.re.sin())
    }
    fn sin_given(self, (sin, cos): (f64, f64)) -> Self {
        self.chain(sin, cos)
    }
    fn cos_given(self, (sin, cos): (f64, f64)) -> Self {
        self.chain(cos, -sin)
    }
    fn sqrt(self) -> Self {
        if self.re > 0.0 {
            let s = self.re.sqrt();
            self.chain(s, 0.5 / s)
        } else {
            Self::cst(0.0)
        }
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        let mut du = [0.0; N];
        if r2 > 0.0 {
            for (i, d) in du.iter_mut().enumerate() {
                *d = (x.re * self.du[i] - self.re * x.du[i]) / r2;
            }
        }
        Self {
            re: self.re.atan2(x.re),
            du,
        }
    }
}

/// Clamps `x` to [lo, hi] (hi wins if lo > hi) and reports whether a bound acted.
pub fn clamp_flag<S: Real>(x: S, lo: S, hi: S) -> (S, bool) {
    if x > hi {
        (hi, true)
    } else if x < lo {
        if lo > hi {
            (hi, true)
        } else {
            (lo, true)
        }
    } else {
        (x, false)
    }
}

/// Dot product of two generic 3-vectors (nalgebra's `dot` needs `num_traits::Zero`).
pub fn dot<S: Real>(a: &nalgebra::Vector3<S>, b: &nalgebra::Vector3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Matrix–vector product for generic 3×3 matrices.
pub fn mat_vec<S: Real>(
    m: &nalgebra::Matrix3<S>,
    v: &nalgebra::Vector3<S>,
) -> nalgebra::Vector3<S> {
    nalgebra::Vector3::new(
        m[(0, 0)] * v[0] + m[(0, 1)] * v[1] + m[(0, 2)] * v[2],
        m[(1, 0)] * v[0] + m[(1, 1)] * v[1] + m[(1, 2)] * v[2],
        m[(2, 0)] * v[0] + m[(2, 1)] * v[1] + m[(2, 2)] * v[2],
    )
}

/// Matrix–matrix product for generic 3×3 matrices.
pub fn mat_mul<S: Real>(
    a: &nalgebra::Matrix3<S>,
    b: &nalgebra::Matrix3<S>,
) -> nalgebra::Matrix3<S> {
    let c0 = mat_vec(a, &nalgebra::Vector3::new(b[(0, 0)], b[(1, 0)], b[(2, 0)]));
    let c1 = mat_vec(a, &nalgebra::Vector3::new(b[(0, 1)], b[(1, 1)], b[(2, 1)]));
    let c2 = mat_vec(a, &nalgebra::Vector3::new(b[(0, 2)], b[(1, 2)], b[(2, 2)]));
    nalgebra::Matrix3::new(
        c0[0], c1[0], c2[0], //
        c0[1], c1[1], c2[1], //
        c0[2], c1[2], c2[2],
    )
}

/// A generic 3-vector of constants.
pub fn cst3<S: Real>(v: &nalgebra::Vector3<f64>) -> nalgebra::Vector3<S> {
    nalgebra::Vector3::new(S::cst(v[0]), S::cst(v[1]), S::cst(v[2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    type D1 = Dual<1>;

    fn f<S: Real>(x: S) -> S {
        // A mix of every operation: (sin x · cos x + √(x²+1)) / (x + 3) − atan2(x, 2).
        let one = S::cst(1.0);
        (x.sin() * x.cos() + (x * x + one).sqrt()) / (x + S::cst(3.0)) - x.atan2(S::cst(2.0))
    }

    #[test]
    fn dual_derivative_matches_central_difference() {
        for &x in &[-1.3, -0.2, 0.0, 0.4, 2.5] {
            let d = f(D1::seeded(x, 0, 1.0));
            let h = 1e-5;
            let fd = (f(x + h) - f(x - h)) / (2.0 * h);
            assert_relative_eq!(d.re, f(x), epsilon = 1e-14);
            assert_relative_eq!(d.du[0], fd, epsilon = 1e-8);
        }
    }

    #[test]
    fn two_directions_are_independent() {
        // g(x, y) = x² y: ∂g/∂x = 2xy, ∂g/∂y = x².
        let x = Dual::<2>::seeded(1.5, 0, 1.0);
        let y = Dual::<2>::seeded(-2.0, 1, 1.0);
        let g = x * x * y;
        assert_relative_eq!(g.du[0], 2.0 * 1.5 * -2.0);
        assert_relative_eq!(g.du[1], 1.5 * 1.5);
    }

    #[test]
    fn sqrt_at_zero_is_finite() {
        let s = D1::seeded(0.0, 0, 1.0).sqrt();
        assert!(s.re == 0.0 && s.du[0] == 0.0);
    }

    #[test]
    fn clamp_reports_and_differentiates_the_active_branch() {
        let x = D1::seeded(5.0, 0, 1.0);
        let hi = D1::seeded(4.0, 0, -2.0);
        let (c, hit) = clamp_flag(x, D1::cst(0.0), hi);
        assert!(hit);
        assert_eq!(c.du[0], -2.0);
        let (c, hit) = clamp_flag(x, D1::cst(0.0), D1::cst(10.0));
        assert!(!hit);
        assert_eq!(c.du[0], 1.0);
    }
}
