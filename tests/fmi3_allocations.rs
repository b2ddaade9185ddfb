//! An FMI 3.0 communication step through the C bodies allocates nothing: `fmi3SetFloat64` of
//! the inputs, `fmi3DoStep` and `fmi3GetFloat64` of the outputs (the core path, shared with FMI
//! 2.0, is measured in `allocations.rs`; this adds the FMI 3.0 shell's argument handling).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

use uav_track_fmu::fmi3::abi;
use uav_track_fmu::fmi3::values::{self, Values};
use uav_track_fmu::fmu::{Kind, Model, Status};
use uav_track_fmu::models::TrackingControllerFmu;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

type M = TrackingControllerFmu;

fn vr(name: &str) -> u32 {
    M::VARIABLES.iter().position(|v| v.name == name).unwrap() as u32
}

#[test]
fn fmi3_steps_through_the_c_bodies_allocate_nothing() {
    let name = CString::new("controller").unwrap();
    let token = CString::new(M::guid()).unwrap();
    let c = unsafe {
        abi::instantiate_co_simulation::<M>(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(
            abi::enter_initialization_mode::<M>(c, false, 0.0, 0.0, false, 0.0),
            Status::OK
        );
        assert_eq!(abi::exit_initialization_mode::<M>(c), Status::OK);
    }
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
            Kind::Float64,
            Values {
                vr: inputs.as_ptr(),
                nvr: 3,
                values: position.as_ptr(),
                n_values: 3,
            },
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
            Kind::Float64,
            Values {
                vr: outputs.as_ptr(),
                nvr: 3,
                values: out.as_mut_ptr(),
                n_values: 3,
            },
            |x| x,
        );
        assert_eq!(s, Status::OK);
    };
    for k in 0..10 {
        step(k); // warm-up: anything lazily set up happens here
    }
    let before = ALLOCATIONS.with(Cell::get);
    for k in 10..500 {
        step(k);
    }
    let allocated = ALLOCATIONS.with(Cell::get) - before;
    assert_eq!(allocated, 0, "{allocated} allocations in 490 FMI 3.0 steps");
    assert!(out.iter().all(|x| x.is_finite()) && (last - 100.0).abs() < 1e-9);
    unsafe { abi::free_instance::<M>(c) };
}
