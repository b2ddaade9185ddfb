//! The FMI 3.0 Co-Simulation call sequence (standard §4.2, without event mode) as a table of
//! allowed states per function. The states are the core's: `StepComplete` is FMI 3.0's Step Mode.

use crate::fmu::state::mask;
pub use crate::fmu::state::State;
use State::*;

/// Every exported FMI 3.0 function that takes an instance and has a body here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    DoStep,
    /// A function a Co-Simulation unit without events does not provide: refused with a message.
    Unsupported,
}

const ANY_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);

impl Function {
    /// The states in which FMI 3.0 allows this function.
    pub const fn allowed(self) -> u16 {
        match self {
            Function::SetDebugLogging
            | Function::GetNumberOfVariableDependencies
            | Function::GetVariableDependencies
            | Function::Unsupported => ANY_BUT_FATAL,
            Function::FreeInstance => ANY_BUT_FATAL | Fatal.bit(),
            Function::EnterInitializationMode => mask(&[Instantiated]),
            Function::ExitInitializationMode => mask(&[InitializationMode]),
            Function::Terminate => mask(&[StepComplete, StepFailed]),
            Function::Reset => ANY_BUT_FATAL,
            Function::Get => mask(&[
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ]),
            Function::Set => mask(&[Instantiated, InitializationMode, StepComplete]),
            Function::GetFMUState
            | Function::SetFMUState
            | Function::FreeFMUState
            | Function::SerializedFMUStateSize
            | Function::SerializeFMUState
            | Function::DeserializeFMUState => ANY_BUT_FATAL,
            Function::DoStep => mask(&[StepComplete]),
        }
    }

    pub const fn is_allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}
