//! The FMI 3.0 independent variable `time` through the C bodies: the model description declares
//! it (value reference after the declared variables), so a refusal names it instead of calling
//! it an unknown value reference; it is read with `fmi3GetFloat64` only, never set, and depends
//! on nothing. (The packaged units are driven the same way by tests/python/hostile/cases_fmi3.py.)

mod support;

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr};

use uav_track_fmu::fmi3::abi;
use uav_track_fmu::fmi3::ffi::fmi3Instance;
use uav_track_fmu::fmi3::values::{self, time_reference, Values};
use uav_track_fmu::fmu::{Kind, Model, Status};
use uav_track_fmu::models::UavPlantFmu;

type M = UavPlantFmu;

thread_local! {
    static MESSAGES: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn log(
    _env: *mut c_void,
    _status: Status,
    _category: *const c_char,
    message: *const c_char,
) {
    let text = CStr::from_ptr(message).to_string_lossy().into_owned();
    MESSAGES.with(|m| m.borrow_mut().push(text));
}

fn last_message() -> String {
    MESSAGES.with(|m| m.borrow().last().cloned().unwrap_or_default())
}

/// The arguments of a call on the one value reference `vr`.
fn single<P>(vr: &[u32; 1], values: P) -> Values<P> {
    Values {
        vr: vr.as_ptr(),
        nvr: 1,
        values,
        n_values: 1,
    }
}

fn initialized() -> fmi3Instance {
    support::fmi3_initialized::<M>("plant", Some(log))
}

#[test]
fn time_is_read_as_float64_and_named_in_every_refusal() {
    let time = time_reference::<M>();
    assert_eq!(time as usize, M::VARIABLES.len());
    let vr = [time];
    unsafe {
        let c = initialized();
        let mut t = [f64::NAN];
        let read = single(&vr, t.as_mut_ptr());
        assert_eq!(
            values::get_values::<M, f64>(c, "GetFloat64", read, Kind::Float64, |x| x),
            Status::OK
        );
        assert_eq!(t[0], 0.0);

        let mut i = [0i32];
        let read = single(&vr, i.as_mut_ptr());
        let s = values::get_values::<M, i32>(c, "GetInt32", read, Kind::Int32, |x| x as i32);
        assert_eq!(s, Status::Error);
        assert_eq!(
            last_message(),
            format!("fmi3GetInt32: valueReference {time} (time) is of type Float64, not Int32")
        );
        abi::reset::<M>(c);

        let one = [1.0];
        let write = single(&vr, one.as_ptr());
        let s = values::set_values::<M, f64>(c, "SetFloat64", write, Kind::Float64, |x| x);
        assert_eq!(s, Status::Error);
        assert!(last_message().contains(&format!(
            "valueReference {time} (time) is the independent variable"
        )));

        let s = values::wrong_type::<M>(c, "GetFloat32", "Float32", vr.as_ptr(), 1);
        assert_eq!(s, Status::Error);
        assert!(last_message().ends_with(&format!(
            "valueReference {time} (time) is of type Float64, not Float32"
        )));

        let mut n = 99usize;
        assert_eq!(
            abi::get_number_of_variable_dependencies::<M>(c, time, &mut n),
            Status::OK
        );
        assert_eq!(n, 0);
        abi::free_instance::<M>(c);
    }
}

/// A reference past `time` is unknown, and the refusal counts the variables as the FMI 3.0
/// model description lists them (the declared ones and `time`), not as the core holds them.
#[test]
fn an_unknown_reference_is_counted_as_the_fmi3_description_lists_the_variables() {
    let listed = M::VARIABLES.len() + 1;
    let vr = [listed as u32];
    unsafe {
        let c = initialized();
        let mut x = [0.0];
        let read = single(&vr, x.as_mut_ptr());
        let s = values::get_values::<M, f64>(c, "GetFloat64", read, Kind::Float64, |x| x);
        assert_eq!(s, Status::Error);
        assert_eq!(
            last_message(),
            format!(
                "fmi3GetFloat64: unknown valueReference {listed} (UavPlant has {listed} variables: \
                 value references 0 to {})",
                listed - 1
            )
        );
        abi::free_instance::<M>(c);
        let c = initialized();
        let s = values::wrong_type::<M>(c, "GetFloat32", "Float32", vr.as_ptr(), 1);
        assert_eq!(s, Status::Error);
        assert!(last_message().contains(&format!("UavPlant has {listed} variables")));
        let mut n = 0usize;
        assert_eq!(
            abi::get_number_of_variable_dependencies::<M>(c, listed as u32, &mut n),
            Status::Error
        );
        assert!(last_message().contains(&format!("UavPlant has {listed} variables")));
        abi::free_instance::<M>(c);
    }
}
