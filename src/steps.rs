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
}
