//! How a communication step is cut into internal integration steps: one count and one limit for
//! the plant and the controller.
//!
//! Policy for a step that needs more than [`MAX_SUBSTEPS`]: it is refused. Through an FMU the
//! adapter calls [`check_substeps`] first and `fmi2DoStep` returns an error naming the step; a
//! plain-Rust `advance` called with such a duration does not advance, as for a non-finite one.

/// The most internal steps one communication step may take (about 0.3 s of work for the plant,
/// 1 s for the controller): a step of 1e300 s would otherwise loop ~2^64 times.
pub const MAX_SUBSTEPS: f64 = 1e6;

/// The number of equal internal steps of at most `internal` seconds that cover `duration`, at
/// least one. The tolerance keeps 0.2/0.01 = 20.000000000000004 at 20 steps.
pub fn substep_count(duration: f64, internal: f64) -> f64 {
    (duration / internal - 1e-9).ceil().max(1.0)
}

/// Refuses a communication step that would need more than [`MAX_SUBSTEPS`] internal steps of
/// `internal` seconds; `integrator` names them in the message.
pub fn check_substeps(step: f64, internal: f64, integrator: &str) -> Result<(), String> {
    let n = substep_count(step, internal);
    if n > MAX_SUBSTEPS {
        return Err(format!(
            "communicationStepSize = {step:e} s needs {n:e} steps of {integrator} ({internal} s), \
             more than {MAX_SUBSTEPS:e} per step: use shorter communication steps"
        ));
    }
    Ok(())
}

/// A state that classical RK4 combines with its derivatives: `x + h·k`, k of the same type
/// (each field holding d/dt of itself).
pub trait Integrable: Copy {
    fn add_scaled(&self, derivative: &Self, h: f64) -> Self;
}

/// One classical fourth-order Runge–Kutta step of `h` s of x' = `f`(x): x + h/6 k1 + h/3 k2 +
/// h/3 k3 + h/6 k4, summed in that order (both plants integrate through it).
pub fn rk4<S: Integrable>(x: &S, h: f64, f: impl Fn(&S) -> S) -> S {
    rk4_from(x, f(x), h, f)
}

/// [`rk4`] with its first stage k1 = `f`(x) already evaluated.
#[inline]
pub fn rk4_from<S: Integrable>(x: &S, k1: S, h: f64, f: impl Fn(&S) -> S) -> S {
    let k2 = f(&x.add_scaled(&k1, 0.5 * h));
    let k3 = f(&x.add_scaled(&k2, 0.5 * h));
    let k4 = f(&x.add_scaled(&k3, h));
    x.add_scaled(&k1, h / 6.0)
        .add_scaled(&k2, h / 3.0)
        .add_scaled(&k3, h / 3.0)
        .add_scaled(&k4, h / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_steps_and_refuses_beyond_the_limit() {
        assert_eq!(substep_count(0.2, 0.01), 20.0);
        assert_eq!(substep_count(0.2, 0.05), 4.0);
        assert_eq!(substep_count(1e-6, 0.01), 1.0);
        assert!(check_substeps(0.2, 0.01, "RK4").is_ok());
        assert!(check_substeps(1e4, 0.01, "RK4").is_ok());
        let e = check_substeps(1e300, 0.01, "the plant's RK4").unwrap_err();
        assert!(
            e.contains("1e302 steps") && e.contains("the plant's RK4"),
            "{e}"
        );
        assert!(check_substeps(f64::INFINITY, 0.01, "RK4").is_err());
    }

    #[derive(Clone, Copy)]
    struct Scalar(f64);

    impl Integrable for Scalar {
        fn add_scaled(&self, d: &Self, h: f64) -> Self {
            Scalar(self.0 + d.0 * h)
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        // x' = -x from 1 over 1 s: the error of n steps falls as h^4 (16x per halving).
        let error = |n: u32| {
            let h = 1.0 / f64::from(n);
            let mut x = Scalar(1.0);
            for _ in 0..n {
                x = rk4(&x, h, |s| Scalar(-s.0));
            }
            (x.0 - (-1.0f64).exp()).abs()
        };
        let ratio = error(10) / error(20);
        assert!((15.0..17.0).contains(&ratio), "{ratio}");
        assert!(error(10) < 1e-6);
    }
}
