//! An FMI 3.0 communication step through the C bodies allocates nothing: `fmi3SetFloat64` of
//! the inputs, `fmi3DoStep` and `fmi3GetFloat64` of the outputs (the core path, shared with FMI
//! 2.0, is measured in `allocations.rs`; this adds the FMI 3.0 shell's argument handling).

mod support;

use uav_track_fmu::fmi3::abi;
use uav_track_fmu::fmi3::values::{self, Values};
use uav_track_fmu::fmu::{Kind, Model, Status};
use uav_track_fmu::models::TrackingControllerFmu;

#[global_allocator]
static GLOBAL: support::Counting = support::Counting;

type M = TrackingControllerFmu;

fn vr(name: &str) -> u32 {
    M::VARIABLES.iter().position(|v| v.name == name).unwrap() as u32
}

#[test]
fn fmi3_steps_through_the_c_bodies_allocate_nothing() {
    let c = support::fmi3_initialized::<M>("controller", None);
    let inputs: Vec<u32> = ["position.north", "position.east", "position.down"]
        .map(vr)
        .to_vec();
    let outputs: Vec<u32> = ["command.airspeed", "command.course", "command.altitude"]
        .map(vr)
        .to_vec();
    let mut out = [0.0; 3];
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    let mut step = |k: usize| unsafe {
        let t = k as f64 * 0.2;
        let position = [-60.0 + 15.0 * t, -40.0, -100.0];
        let s = values::set_values::<M, f64>(
            c,
            "SetFloat64",
            Values {
                vr: inputs.as_ptr(),
                nvr: 3,
                values: position.as_ptr(),
                n_values: 3,
            },
            Kind::Float64,
            |x| x,
        );
        assert_eq!(s, Status::OK);
        let s = abi::do_step::<M>(
            c,
            t,
            0.2,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        assert_eq!(s, Status::OK);
        let s = values::get_values::<M, f64>(
            c,
            "GetFloat64",
            Values {
                vr: outputs.as_ptr(),
                nvr: 3,
                values: out.as_mut_ptr(),
                n_values: 3,
            },
            Kind::Float64,
            |x| x,
        );
        assert_eq!(s, Status::OK);
    };
    for k in 0..10 {
        step(k); // warm-up: anything lazily set up happens here
    }
    let before = support::allocations();
    for k in 10..500 {
        step(k);
    }
    let allocated = support::allocations() - before;
    assert_eq!(allocated, 0, "{allocated} allocations in 490 FMI 3.0 steps");
    assert!(out.iter().all(|x| x.is_finite()) && (last - 100.0).abs() < 1e-9);
    unsafe { abi::free_instance::<M>(c) };
}
