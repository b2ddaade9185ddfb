//! Drives an FMU model through the generic layer's Rust entry points, as a master would.

#![allow(dead_code)]

use uav_track_fmu::fmu::{Instance, Kind, Model, State, VariableId};

/// An initialized instance of `M` with the given real start values.
pub fn initialized<M: Model, I: VariableId>(reals: &[(I, f64)]) -> Instance<M> {
    initialized_with(reals, &[])
}

/// An initialized instance of `M` with the given real start values and the given Boolean
/// parameters set to true.
pub fn initialized_with<M: Model, I: VariableId>(reals: &[(I, f64)], on: &[I]) -> Instance<M> {
    let mut instance = Instance::<M>::standalone("bench");
    instance.setup_experiment(0.0, None).expect("setup");
    instance.enter_initialization_mode().expect("enter");
    for (id, value) in reals {
        instance
            .set(Kind::Float64, &[id.vr()], &[*value])
            .expect("set start value");
    }
    for id in on {
        instance
            .set(Kind::Boolean, &[id.vr()], &[1.0])
            .expect("set Boolean start value");
    }
    instance.exit_initialization_mode().expect("exit");
    assert_eq!(instance.state(), State::StepComplete);
    instance
}
