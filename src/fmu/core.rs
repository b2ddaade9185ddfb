//! The instance core: everything an FMU state captures (values, model, time, the state of the
//! call sequence), with lazily calculated outputs. No raw pointers, no FMI version.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::model::{Context, Model};
use super::state::State;
use super::variables::{Causality, Values, Variability, Variable};

/// What an FMU state (`GetFMUstate`, serialization) captures: everything but the master's
/// callbacks and logging settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Core<M: Model> {
    pub state: State,
    pub values: Values,
    pub model: Option<M>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub time: f64,
    /// False when an input changed since the outputs were last calculated.
    pub outputs_current: bool,
}

impl<M: Model> Core<M> {
    pub fn new() -> Self {
        Core {
            state: State::Instantiated,
            values: Values::from_start(M::VARIABLES),
            model: None,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            outputs_current: false,
        }
    }

    /// Brings the outputs up to date with the inputs. During initialization there is no model
    /// yet; a provisional one is built so that initial outputs can be read, when the parameters
    /// allow it.
    pub fn refresh_outputs(&mut self, resources: Option<&Path>) {
        if self.outputs_current {
            return;
        }
        match &self.model {
            Some(model) => model.calculate_outputs(&mut self.values),
            None => {
                // Only during initialization (or after it failed): the allocation is harmless.
                // Outputs that the provisional model cannot make finite (parameters not yet
                // checked, e.g. an absurd orbit radius) keep their previous values.
                let mut context = self.context(resources);
                if let Ok(model) = M::new_in(&self.values, &mut context) {
                    let mut provisional = self.values.clone();
                    model.calculate_outputs(&mut provisional);
                    if provisional.0.iter().all(|x| x.is_finite()) {
                        self.values = provisional;
                    }
                }
            }
        }
        self.outputs_current = true;
    }

    pub fn context<'a>(&self, resources: Option<&'a Path>) -> Context<'a> {
        Context {
            start_time: self.start_time,
            stop_time: self.stop_time,
            resources,
            warnings: Vec::new(),
        }
    }

    pub fn first_non_finite_output(&self) -> Option<&'static str> {
        // Every value finite (the rule after every step): no output to name, known without a
        // branch a value (x · 0 is ±0 for a finite x, NaN otherwise).
        if self.values.0.iter().fold(0.0, |sum, x| sum + x * 0.0) == 0.0 {
            return None;
        }
        M::VARIABLES
            .iter()
            .zip(&self.values.0)
            .find(|(v, x)| v.causality == Causality::Output && !x.is_finite())
            .map(|(v, _)| v.name)
    }
}

impl<M: Model> Default for Core<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// Why `var` cannot be set in `state`, if it cannot: inputs always, fixed parameters only
/// before ExitInitializationMode, tunable ones also between steps, outputs never.
pub fn check_settable(var: &Variable, vr: u32, state: State) -> Result<(), String> {
    let settable = match var.causality {
        Causality::Input => true,
        Causality::Parameter => {
            matches!(state, State::Instantiated | State::InitializationMode)
                || var.variability == Variability::Tunable
        }
        Causality::Output => false,
    };
    if settable {
        Ok(())
    } else {
        Err(format!(
            "{} (valueReference {vr}) is a {} {} and cannot be set in state {state:?}",
            var.name,
            var.variability_name(),
            var.causality_name()
        ))
    }
}
