//! The states of a co-simulation instance. The names are FMI 2.0's; FMI 3.0's Co-Simulation
//! states without events map onto them (`StepMode` = `StepComplete`). Which function is allowed
//! in which state is each version shell's table.

/// The states of a co-simulation slave. `StepInProgress`/`StepCanceled` never occur here
/// (a step always completes synchronously) but are kept so the table reads like the
/// standard's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    /// Entered after a function returned Error; left by Reset or by setting an FMU state.
    Error,
    /// Entered after Fatal; only FreeInstance remains.
    Fatal,
}

impl State {
    /// Every state, in declaration order (the order of a shell's table columns).
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// The bit set of `states`: one row of a shell's table of allowed states.
pub const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}
