//! Drives an FMU model through the generic layer's Rust entry points, as a master would.

#![allow(dead_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

use uav_track_fmu::fmi3::abi;
use uav_track_fmu::fmi3::ffi::{fmi3Instance, fmi3LogMessageCallback};
use uav_track_fmu::fmu::{Instance, Kind, Model, State, Status, VariableId};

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

/// A global allocator that counts the allocations of each thread (the test harness runs other
/// tests, which allocate, on other threads): `#[global_allocator] static GLOBAL: Counting =
/// Counting;` in a test binary, then [`allocations`] before and after.
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// How many allocations this thread has made so far.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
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

/// An FMI 3.0 instance of `M` named `name` through the C bodies, as a master would make it
/// (no resources, logging off, no event mode, `log` as its logger), initialized at t = 0.
pub fn fmi3_initialized<M: Model>(name: &str, log: fmi3LogMessageCallback) -> fmi3Instance {
    let name = CString::new(name).unwrap();
    let token = CString::new(M::guid()).unwrap();
    unsafe {
        let c = abi::instantiate_co_simulation::<M>(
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
            log,
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            abi::enter_initialization_mode::<M>(c, false, 0.0, 0.0, false, 0.0),
            Status::OK
        );
        assert_eq!(abi::exit_initialization_mode::<M>(c), Status::OK);
        c
    }
}
