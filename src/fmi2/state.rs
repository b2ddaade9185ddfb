//! The FMI 2.0 Co-Simulation state machine (standard §4.2.4) as a table of allowed states per
//! function, in the manner of the Reference FMUs' call-sequence masks.

use crate::fmu::state::mask;
pub use crate::fmu::state::State;

/// Every exported function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

use State::*;

const ANY_BUT_FATAL: u16 = mask(&State::ALL) & !Fatal.bit();
// Every state but the transient StepInProgress (no call returns into it).
const CAN_FREE: u16 = mask(&State::ALL) & !StepInProgress.bit();
// The FMU-state functions: as fmi2FreeInstance, but not after a fatal error.
const STATE_FUNCTIONS: u16 = CAN_FREE & !Fatal.bit();
// The getters: as the FMU-state functions, but not before initialization.
const CAN_GET: u16 = STATE_FUNCTIONS & !Instantiated.bit();
const CAN_SET: u16 = mask(&[Instantiated, InitializationMode, StepComplete]);

impl Function {
    /// The states in which the standard allows this function.
    pub const fn allowed(self) -> u16 {
        match self {
            Function::SetDebugLogging => ANY_BUT_FATAL,
            Function::FreeInstance => CAN_FREE,
            Function::SetupExperiment | Function::EnterInitializationMode => mask(&[Instantiated]),
            Function::ExitInitializationMode => mask(&[InitializationMode]),
            Function::Terminate => mask(&[StepComplete, StepFailed, StepCanceled]),
            Function::Reset => STATE_FUNCTIONS,
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => CAN_GET,
            Function::SetReal
            | Function::SetInteger
            | Function::SetBoolean
            | Function::SetString => CAN_SET,
            Function::GetFMUstate
            | Function::SetFMUstate
            | Function::FreeFMUstate
            | Function::SerializedFMUstateSize
            | Function::SerializeFMUstate
            | Function::DeSerializeFMUstate => STATE_FUNCTIONS,
            Function::SetRealInputDerivatives => CAN_SET,
            Function::GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Function::DoStep => mask(&[StepComplete]),
            Function::CancelStep => mask(&[StepInProgress]),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => {
                mask(&[StepComplete, StepInProgress, StepFailed, Terminated])
            }
        }
    }

    /// `fmi2Get<kind>` for a base type.
    pub const fn getter(kind: crate::fmu::Kind) -> Self {
        match kind {
            crate::fmu::Kind::Float64 => Function::GetReal,
            crate::fmu::Kind::Int32 => Function::GetInteger,
            crate::fmu::Kind::Boolean => Function::GetBoolean,
            crate::fmu::Kind::String => Function::GetString,
        }
    }

    /// `fmi2Set<kind>` for a base type.
    pub const fn setter(kind: crate::fmu::Kind) -> Self {
        match kind {
            crate::fmu::Kind::Float64 => Function::SetReal,
            crate::fmu::Kind::Int32 => Function::SetInteger,
            crate::fmu::Kind::Boolean => Function::SetBoolean,
            crate::fmu::Kind::String => Function::SetString,
        }
    }

    pub const fn is_allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_the_standard_for_the_common_sequence() {
        assert!(Function::SetupExperiment.is_allowed_in(Instantiated));
        assert!(!Function::SetupExperiment.is_allowed_in(StepComplete));
        assert!(!Function::DoStep.is_allowed_in(Instantiated));
        assert!(!Function::DoStep.is_allowed_in(InitializationMode));
        assert!(Function::DoStep.is_allowed_in(StepComplete));
        assert!(!Function::DoStep.is_allowed_in(Terminated));
        assert!(!Function::DoStep.is_allowed_in(Error));
        // Values can be read but not written in the error state; reset recovers.
        assert!(Function::GetReal.is_allowed_in(Error));
        assert!(!Function::SetReal.is_allowed_in(Error));
        assert!(Function::Reset.is_allowed_in(Error));
        assert!(Function::SetFMUstate.is_allowed_in(Error));
        // Reading values before initialization mode is not allowed by FMI 2.0.
        assert!(!Function::GetReal.is_allowed_in(Instantiated));
        // After fatal only freeing remains.
        for f in [
            Function::GetReal,
            Function::Reset,
            Function::DoStep,
            Function::SetDebugLogging,
        ] {
            assert!(!f.is_allowed_in(Fatal), "{f:?}");
        }
        assert!(Function::FreeInstance.is_allowed_in(Fatal));
    }

    #[test]
    fn every_function_in_every_state_matches_the_standards_table() {
        // FMI 2.0 §4.2.4, the Co-Simulation call table, transcribed column by column: one
        // character per state in the order instantiated, initialization mode, stepComplete,
        // stepInProgress, stepFailed, stepCanceled, terminated, error, fatal; x = allowed.
        use Function as F;
        let table: [(F, &str); 30] = [
            (F::SetDebugLogging, "xxxxxxxx."),
            (F::FreeInstance, "xxx.xxxxx"),
            (F::SetupExperiment, "x........"),
            (F::EnterInitializationMode, "x........"),
            (F::ExitInitializationMode, ".x......."),
            (F::Terminate, "..x.xx..."),
            (F::Reset, "xxx.xxxx."),
            (F::GetReal, ".xx.xxxx."),
            (F::GetInteger, ".xx.xxxx."),
            (F::GetBoolean, ".xx.xxxx."),
            (F::GetString, ".xx.xxxx."),
            (F::SetReal, "xxx......"),
            (F::SetInteger, "xxx......"),
            (F::SetBoolean, "xxx......"),
            (F::SetString, "xxx......"),
            (F::GetFMUstate, "xxx.xxxx."),
            (F::SetFMUstate, "xxx.xxxx."),
            (F::FreeFMUstate, "xxx.xxxx."),
            (F::SerializedFMUstateSize, "xxx.xxxx."),
            (F::SerializeFMUstate, "xxx.xxxx."),
            (F::DeSerializeFMUstate, "xxx.xxxx."),
            (F::GetDirectionalDerivative, ".xx.xxxx."),
            (F::SetRealInputDerivatives, "xxx......"),
            (F::GetRealOutputDerivatives, "..x.xxxx."),
            (F::DoStep, "..x......"),
            (F::CancelStep, "...x....."),
            (F::GetStatus, "..xxx.x.."),
            (F::GetRealStatus, "..xxx.x.."),
            (F::GetIntegerStatus, "..xxx.x.."),
            (F::GetBooleanStatus, "..xxx.x.."),
        ];
        for (function, row) in table {
            for (state, mark) in State::ALL.iter().zip(row.chars()) {
                assert_eq!(
                    function.is_allowed_in(*state),
                    mark == 'x',
                    "{function:?} in {state:?}"
                );
            }
        }
        assert_eq!(
            Function::GetStringStatus.allowed(),
            Function::GetStatus.allowed()
        );
    }
}
