//! The layer driven through its generic C-ABI bodies with a toy model, as a master would.

use std::ffi::{c_char, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::abi;
use super::ffi::*;
use super::*;
use crate::fmu::*;
use crate::fmu_variables;

fmu_variables! {
    enum ToyVar in TOY_VARIABLES {
        U = Variable::input("u", "1/s", 0.0, "Forcing"),
        Rate = Variable::parameter("rate", "1/s", 1.0, "Decay rate, > 0").range(0.0, 100.0),
        PanicAt = Variable::parameter("panicAt", "s", 1e9, "The model panics at this time"),
        X = Variable::output("x", "m", "State"),
        Y = Variable::output("y", "m", "State plus input").depends_on(&[ToyVar::U as u32]),
        Count = Variable::output("count", "", "Steps taken").int32(),
        Label = Variable::parameter("label", "", 0.0, "A name; \"bad\" is refused, \"warn\" warns")
            .string("toy"),
    }
}

/// x' = −rate·x + u, exact discretisation; x(0) = 1.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Toy {
    x: f64,
    steps: u32,
    rate: f64,
    panic_at: f64,
    /// The resources folder the layer passed, to check it arrives decoded.
    resources: Option<std::path::PathBuf>,
}

impl Model for Toy {
    const MODEL_IDENTIFIER: &'static str = "Toy";
    const DESCRIPTION: &'static str = "A first-order lag";
    const VARIABLES: &'static [Variable] = TOY_VARIABLES;

    fn new(values: &Values, _start: f64) -> Result<Self, String> {
        let rate = values.get(ToyVar::Rate);
        if rate <= 0.0 {
            return Err(format!("rate must be > 0, got {rate}"));
        }
        if values.string(ToyVar::Label) == "bad" {
            return Err("label = \"bad\" refused".into());
        }
        Ok(Toy {
            x: 1.0,
            steps: 0,
            rate,
            panic_at: values.get(ToyVar::PanicAt),
            resources: None,
        })
    }

    fn new_in(values: &Values, context: &mut Context) -> Result<Self, String> {
        if values.string(ToyVar::Label) == "warn" {
            context.warnings.push("label asks for a warning".into());
        }
        Ok(Toy {
            resources: context.resources.map(|p| p.to_path_buf()),
            ..Self::new(values, context.start_time)?
        })
    }

    fn do_step(&mut self, values: &Values, time: f64, step: f64) -> Result<(), String> {
        if time + step > self.panic_at {
            panic!("deliberate panic at t = {time}");
        }
        let u = values.get(ToyVar::U);
        let decay = (-self.rate * step).exp();
        self.x = self.x * decay + u / self.rate * (1.0 - decay);
        self.steps += 1;
        Ok(())
    }

    fn calculate_outputs(&self, values: &mut Values) {
        values.set(ToyVar::X, self.x);
        values.set(ToyVar::Y, self.x + values.get(ToyVar::U));
        values.set(ToyVar::Count, self.steps as f64);
    }
}

/// Messages the logger received, as (status, text).
struct Log(Mutex<Vec<(fmi2Status, String)>>);

unsafe extern "C" fn capture(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    message: *const c_char,
) {
    assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
    let log = &*(env as *const Log);
    log.0
        .lock()
        .unwrap()
        .push((status, CStr::from_ptr(message).to_string_lossy().into()));
}

struct Master {
    log: Box<Log>,
    functions: fmi2CallbackFunctions,
}

impl Master {
    fn new() -> Self {
        let log = Box::new(Log(Mutex::new(Vec::new())));
        // SAFETY: on the C ABIs we target, a variadic callee called with one extra pointer
        // argument reads it exactly as this non-variadic one does (how ctypes masters do it).
        let logger: fmi2CallbackLogger = unsafe { std::mem::transmute(capture as *const ()) };
        let functions = fmi2CallbackFunctions {
            logger,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut _,
        };
        Master { log, functions }
    }

    fn instantiate_with(&self, name: &str, guid: &str) -> fmi2Component {
        self.instantiate_at(name, guid, None)
    }

    fn instantiate_at(&self, name: &str, guid: &str, resources: Option<&str>) -> fmi2Component {
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let resources = resources.map(|r| CString::new(r).unwrap());
        unsafe {
            abi::instantiate::<Toy>(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                &self.functions,
                0,
                0,
            )
        }
    }

    fn instantiate(&self) -> fmi2Component {
        let c = self.instantiate_with("toy", &Toy::guid());
        assert!(!c.is_null());
        c
    }

    fn initialized(&self) -> fmi2Component {
        let c = self.instantiate();
        unsafe {
            assert_eq!(
                abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status::OK
            );
            assert_eq!(abi::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
            assert_eq!(abi::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
        }
        c
    }

    fn last_message(&self) -> String {
        self.log
            .0
            .lock()
            .unwrap()
            .last()
            .map(|m| m.1.clone())
            .unwrap_or_default()
    }
}

fn get_real(c: fmi2Component, vr: u32) -> (fmi2Status, f64) {
    let mut v = f64::NAN;
    let s = unsafe { abi::get_values::<Toy, _>(c, Kind::Float64, &vr, 1, &mut v, |x| x) };
    (s, v)
}

fn set_real(c: fmi2Component, vr: u32, value: f64) -> fmi2Status {
    unsafe { abi::set_values::<Toy, _>(c, Kind::Float64, &vr, 1, &value, |x| x) }
}

fn step(c: fmi2Component, t: f64, h: f64) -> fmi2Status {
    unsafe { abi::do_step::<Toy>(c, t, h, 1) }
}

/// `state` of instance `c` serialized (`fmi2SerializedFMUstateSize`, then `fmi2SerializeFMUstate`).
fn serialized(c: fmi2Component, state: fmi2FMUstate) -> Vec<c_char> {
    let mut size = 0usize;
    unsafe {
        assert_eq!(
            abi::serialized_fmu_state_size::<Toy>(c, state, &mut size),
            fmi2Status::OK
        );
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(
            abi::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size),
            fmi2Status::OK
        );
        bytes
    }
}

/// `bytes` deserialized by instance `c` and set as its state; the new state, for the caller to free.
fn restored_from(c: fmi2Component, bytes: &[c_char]) -> fmi2FMUstate {
    let mut restored: fmi2FMUstate = ptr::null_mut();
    unsafe {
        assert_eq!(
            abi::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), bytes.len(), &mut restored),
            fmi2Status::OK
        );
        assert_eq!(abi::set_fmu_state::<Toy>(c, restored), fmi2Status::OK);
    }
    restored
}

fn state_of(c: fmi2Component) -> State {
    unsafe { (*(c as *mut Instance<Toy>)).state() }
}

#[test]
fn wrong_guid_and_bad_instance_names_are_refused_with_a_message() {
    let m = Master::new();
    assert!(m
        .instantiate_with("toy", "{00000000-0000-0000-0000-000000000000}")
        .is_null());
    assert!(m.last_message().contains("GUID"), "{}", m.last_message());
    assert!(m.instantiate_with("", &Toy::guid()).is_null());
    assert!(m.last_message().contains("empty"));
    let guid = CString::new(Toy::guid()).unwrap();
    // A NULL instance name, and the Model Exchange interface this FMU does not provide.
    for (name, fmu_type, needle) in [
        (ptr::null(), 1, "NULL"),
        (c"me".as_ptr(), FMI2_MODEL_EXCHANGE, "Co-Simulation"),
    ] {
        let c = unsafe {
            abi::instantiate::<Toy>(
                name,
                fmu_type,
                guid.as_ptr(),
                ptr::null(),
                &m.functions,
                0,
                0,
            )
        };
        assert!(c.is_null(), "{needle}");
        assert!(m.last_message().contains(needle), "{}", m.last_message());
    }
}

#[test]
fn calls_out_of_sequence_are_refused_and_leave_the_state_alone() {
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(step(c, 0.0, 0.1), fmi2Status::Error);
    assert!(
        m.last_message().contains("illegal call sequence"),
        "{}",
        m.last_message()
    );
    assert_eq!(state_of(c), State::Instantiated);
    assert_eq!(
        get_real(c, ToyVar::X.vr()).0,
        fmi2Status::Error,
        "no reads before initialization"
    );
    unsafe {
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), fmi2Status::Error);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(
            abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status::Error
        );
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(step(c, 0.0, 0.1), fmi2Status::OK);
        assert_eq!(abi::terminate::<Toy>(c), fmi2Status::OK);
        assert_eq!(step(c, 0.1, 0.1), fmi2Status::Error);
        assert_eq!(state_of(c), State::Terminated);
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn unknown_references_wrong_types_and_outputs_are_refused() {
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(get_real(c, 99).0, fmi2Status::Error);
    assert!(m.last_message().contains("unknown valueReference 99"));
    // FMI 2.0 declares no `time`: the count is the model's own.
    let n = Toy::VARIABLES.len();
    assert!(m.last_message().contains(&format!(
        "has {n} variables: value references 0 to {}",
        n - 1
    )));
    assert_eq!(get_real(c, ToyVar::Count.vr()).0, fmi2Status::Error);
    assert!(m.last_message().contains("Integer"));
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(set_real(c, ToyVar::X.vr(), 1.0), fmi2Status::Error);
    assert!(m.last_message().contains("cannot be set"));
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(
        set_real(c, ToyVar::Rate.vr(), 2.0),
        fmi2Status::Error,
        "fixed after init"
    );
    let m = Master::new();
    let c = m.initialized();
    let s = unsafe {
        abi::get_values::<Toy, f64>(c, Kind::Float64, ptr::null(), 2, ptr::null_mut(), |x| x)
    };
    assert_eq!(s, fmi2Status::Error);
    assert!(m.last_message().contains("NULL"));
}

#[test]
fn non_finite_input_is_refused_and_the_state_kept() {
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(set_real(c, ToyVar::U.vr(), 2.0), fmi2Status::OK);
    assert_eq!(step(c, 0.0, 0.5), fmi2Status::OK);
    let before = get_real(c, ToyVar::Y.vr()).1;
    assert_eq!(set_real(c, ToyVar::U.vr(), f64::NAN), fmi2Status::Error);
    assert!(m.last_message().contains("finite"));
    assert_eq!(state_of(c), State::Error);
    let (status, after) = get_real(c, ToyVar::Y.vr());
    assert_eq!(
        status,
        fmi2Status::OK,
        "values stay readable in the error state"
    );
    assert_eq!(after.to_bits(), before.to_bits());
    assert_eq!(
        step(c, 0.5, 0.5),
        fmi2Status::Error,
        "no stepping after an error"
    );
    assert_eq!(unsafe { abi::reset::<Toy>(c) }, fmi2Status::OK);
    assert_eq!(state_of(c), State::Instantiated);
}

#[test]
fn invalid_parameter_is_refused_at_exit_initialization_naming_it() {
    // Outside the declared range (checked by the layer), inside it but invalid for the model
    // (checked by the model), absurd: each accepted by fmi2SetReal, refused at exit.
    for (value, expected) in [
        (-1.0, "rate = -1.0 refused"),
        (0.0, "rate must be > 0"),
        (1e300, "rate = 1e300 refused"),
    ] {
        let m = Master::new();
        let c = m.instantiate();
        assert_eq!(set_real(c, ToyVar::Rate.vr(), value), fmi2Status::OK);
        unsafe {
            assert_eq!(abi::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
            assert_eq!(abi::exit_initialization_mode::<Toy>(c), fmi2Status::Error);
        }
        assert!(
            m.last_message().contains(expected),
            "{value}: {}",
            m.last_message()
        );
        assert_eq!(state_of(c), State::Error);
    }
    // A non-finite parameter is refused at once.
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(set_real(c, ToyVar::Rate.vr(), f64::NAN), fmi2Status::Error);
}

#[test]
fn steps_must_be_positive_and_contiguous() {
    let m = Master::new();
    let c = m.initialized();
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let m2 = Master::new();
        let c2 = m2.initialized();
        assert_eq!(step(c2, 0.0, h), fmi2Status::Error, "h = {h}");
        assert!(m2.last_message().contains("communicationStepSize"));
    }
    assert_eq!(step(c, 0.0, 0.1), fmi2Status::OK);
    assert_eq!(step(c, 0.5, 0.1), fmi2Status::Error, "skipping ahead");
    assert!(m.last_message().contains("does not match"));
}

#[test]
fn a_panic_becomes_fatal_and_only_free_remains() {
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(set_real(c, ToyVar::PanicAt.vr(), 0.05), fmi2Status::OK);
    unsafe {
        abi::enter_initialization_mode::<Toy>(c);
        abi::exit_initialization_mode::<Toy>(c);
    }
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let status = step(c, 0.0, 0.1);
    std::panic::set_hook(hook);
    assert_eq!(status, fmi2Status::Fatal);
    assert!(m.last_message().contains("deliberate panic"));
    assert_eq!(get_real(c, ToyVar::X.vr()).0, fmi2Status::Error);
    unsafe { abi::free_instance::<Toy>(c) };
}

#[test]
fn state_round_trip_is_bit_exact_through_memory_and_bytes() {
    let m = Master::new();
    let c = m.initialized();
    set_real(c, ToyVar::U.vr(), 0.7);
    let mut t = 0.0;
    for _ in 0..5 {
        assert_eq!(step(c, t, 0.1), fmi2Status::OK);
        t += 0.1;
    }
    let mut saved: fmi2FMUstate = ptr::null_mut();
    unsafe { assert_eq!(abi::get_fmu_state::<Toy>(c, &mut saved), fmi2Status::OK) };
    let run = |c: fmi2Component, t0: f64| -> Vec<u64> {
        let mut t = t0;
        (0..7)
            .map(|_| {
                assert_eq!(step(c, t, 0.1), fmi2Status::OK);
                t += 0.1;
                get_real(c, ToyVar::X.vr()).1.to_bits()
            })
            .collect()
    };
    let first = run(c, t);
    unsafe { assert_eq!(abi::set_fmu_state::<Toy>(c, saved), fmi2Status::OK) };
    assert_eq!(
        run(c, t),
        first,
        "rollback reproduces the trajectory bit for bit"
    );

    let bytes = serialized(c, saved);
    let size = bytes.len();
    let other = m.initialized();
    let mut restored = restored_from(other, &bytes);
    assert_eq!(
        run(other, t),
        first,
        "another instance continues identically"
    );

    // Truncated, corrupted and foreign blobs are refused without reading past their end.
    for (what, blob) in [
        ("truncated", bytes[..size - 3].to_vec()),
        ("header only", bytes[..20].to_vec()),
        ("corrupted", {
            let mut b = bytes.clone();
            b[size - 2] ^= 0x55;
            b
        }),
    ] {
        let mut s: fmi2FMUstate = ptr::null_mut();
        let m3 = Master::new();
        let c3 = m3.initialized();
        let status =
            unsafe { abi::deserialize_fmu_state::<Toy>(c3, blob.as_ptr(), blob.len(), &mut s) };
        assert_eq!(status, fmi2Status::Error, "{what}");
        assert!(s.is_null());
    }
    unsafe {
        assert_eq!(abi::free_fmu_state::<Toy>(c, &mut saved), fmi2Status::OK);
        assert!(saved.is_null());
        abi::free_fmu_state::<Toy>(other, &mut restored);
        abi::free_instance::<Toy>(c);
        abi::free_instance::<Toy>(other);
    }
}

#[test]
fn outputs_with_direct_feedthrough_follow_inputs_without_a_step() {
    let m = Master::new();
    let c = m.initialized();
    let x = get_real(c, ToyVar::X.vr()).1;
    set_real(c, ToyVar::U.vr(), 3.0);
    assert_eq!(get_real(c, ToyVar::Y.vr()).1, x + 3.0);
}

#[test]
fn model_description_declares_what_the_layer_does() {
    let xml = model_description::model_description::<Toy>();
    assert!(xml.contains(&format!("guid=\"{}\"", Toy::guid())));
    assert!(xml.contains("canGetAndSetFMUstate=\"true\""));
    assert!(
        xml.contains("<Unknown index=\"5\" dependencies=\"1\" dependenciesKind=\"dependent\"/>")
    );
    assert!(xml.contains("<Unknown index=\"4\" dependencies=\"\" dependenciesKind=\"\"/>"));
    assert!(xml.contains("<Integer/>"));
    assert!(xml.contains("<Unit name=\"1/s\">"));
}

fn get_string(c: fmi2Component, vr: u32) -> (fmi2Status, Option<String>) {
    let mut p: fmi2String = ptr::null();
    let s = unsafe { abi::get_strings::<Toy>(c, &vr, 1, &mut p) };
    let text = (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned());
    (s, text)
}

fn set_strings(c: fmi2Component, vrs: &[u32], values: &[Option<&CStr>]) -> fmi2Status {
    let pointers: Vec<fmi2String> = values
        .iter()
        .map(|v| v.map_or(ptr::null(), |s| s.as_ptr()))
        .collect();
    unsafe { abi::set_strings::<Toy>(c, vrs.as_ptr(), vrs.len(), pointers.as_ptr()) }
}

fn set_string(c: fmi2Component, vr: u32, value: &str) -> fmi2Status {
    let value = CString::new(value).unwrap();
    set_strings(c, &[vr], &[Some(&value)])
}

fn enter_and_exit(c: fmi2Component) -> fmi2Status {
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        abi::exit_initialization_mode::<Toy>(c)
    }
}

#[test]
fn string_parameters_start_set_read_and_reach_the_model() {
    let label = ToyVar::Label.vr();
    let m = Master::new();
    let c = m.instantiate();
    unsafe { abi::enter_initialization_mode::<Toy>(c) };
    assert_eq!(get_string(c, label), (fmi2Status::OK, Some("toy".into())));
    assert_eq!(set_string(c, label, "bad"), fmi2Status::OK);
    assert_eq!(get_string(c, label).1.as_deref(), Some("bad"));
    assert_eq!(
        unsafe { abi::exit_initialization_mode::<Toy>(c) },
        fmi2Status::Error
    );
    assert!(
        m.last_message().contains("label = \"bad\""),
        "{}",
        m.last_message()
    );
    // Error state: still readable, not writable; reset brings back the start value.
    assert_eq!(get_string(c, label), (fmi2Status::OK, Some("bad".into())));
    assert_eq!(set_string(c, label, "ok"), fmi2Status::Error);
    assert!(m.last_message().contains("illegal call sequence"));
    assert_eq!(unsafe { abi::reset::<Toy>(c) }, fmi2Status::OK);
    unsafe { abi::enter_initialization_mode::<Toy>(c) };
    assert_eq!(get_string(c, label).1.as_deref(), Some("toy"));

    // A string with a non-ASCII character survives the round trip unchanged.
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(set_string(c, label, "Höhe 100 %s"), fmi2Status::OK);
    assert_eq!(enter_and_exit(c), fmi2Status::OK);
    assert_eq!(get_string(c, label).1.as_deref(), Some("Höhe 100 %s"));
    // A fixed String parameter cannot be set after initialization, and the refusal names it.
    assert_eq!(set_string(c, label, "later"), fmi2Status::Error);
    assert!(
        m.last_message()
            .contains("label (valueReference 6) is a fixed parameter"),
        "{}",
        m.last_message()
    );
}

#[test]
fn string_sets_are_checked_and_all_or_nothing() {
    let label = ToyVar::Label.vr();
    let m = Master::new();
    let c = m.instantiate();
    // NULL element: refused, naming the variable, and the earlier element is not applied.
    let a = CString::new("first").unwrap();
    assert_eq!(
        set_strings(c, &[label, label], &[Some(&a), None]),
        fmi2Status::Error
    );
    assert!(
        m.last_message()
            .contains("label (valueReference 6) refused: the string pointer is NULL"),
        "{}",
        m.last_message()
    );
    unsafe { abi::reset::<Toy>(c) };
    unsafe { abi::enter_initialization_mode::<Toy>(c) };
    assert_eq!(get_string(c, label).1.as_deref(), Some("toy"));

    // Length limit: exactly MAX_STRING_BYTES is accepted, one more byte is refused.
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(
        set_string(c, label, &"x".repeat(MAX_STRING_BYTES)),
        fmi2Status::OK
    );
    assert_eq!(
        set_string(c, label, &"x".repeat(MAX_STRING_BYTES + 1)),
        fmi2Status::Error
    );
    assert!(
        m.last_message().contains(
            "label (valueReference 6) refused: the string is longer than the limit of 4096 bytes"
        ),
        "{}",
        m.last_message()
    );

    // Not UTF-8.
    let m = Master::new();
    let c = m.instantiate();
    let latin1 = CString::new(vec![b'H', 0xf6, b'h', b'e']).unwrap();
    assert_eq!(
        set_strings(c, &[label], &[Some(&latin1)]),
        fmi2Status::Error
    );
    assert!(
        m.last_message().contains("not valid UTF-8"),
        "{}",
        m.last_message()
    );

    // NULL arrays with nvr > 0; nvr = 0 with NULL arrays is fine.
    let m = Master::new();
    let c = m.initialized();
    let mut p: fmi2String = ptr::null();
    unsafe {
        assert_eq!(
            abi::get_strings::<Toy>(c, ptr::null(), 0, ptr::null_mut()),
            fmi2Status::OK
        );
        assert_eq!(
            abi::set_strings::<Toy>(c, ptr::null(), 0, ptr::null()),
            fmi2Status::OK
        );
        assert_eq!(
            abi::get_strings::<Toy>(c, &label, 1, ptr::null_mut()),
            fmi2Status::Error
        );
        assert!(m.last_message().contains("value is NULL"));
    }
    let m = Master::new();
    let c = m.instantiate();
    unsafe {
        assert_eq!(
            abi::set_strings::<Toy>(c, &label, 1, ptr::null()),
            fmi2Status::Error
        );
        assert!(m.last_message().contains("value is NULL"));
    }

    // Unknown and wrong-typed references, both directions.
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(
        unsafe { abi::get_strings::<Toy>(c, &99, 1, &mut p) },
        fmi2Status::Error
    );
    assert!(m.last_message().contains("unknown valueReference 99"));
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(get_string(c, ToyVar::Rate.vr()).0, fmi2Status::Error);
    assert!(
        m.last_message()
            .contains("(rate) is of type Real, not a String"),
        "{}",
        m.last_message()
    );
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(set_string(c, ToyVar::Rate.vr(), "1"), fmi2Status::Error);
    assert!(m.last_message().contains("not a String"));
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(get_real(c, label).0, fmi2Status::Error);
    assert!(
        m.last_message()
            .contains("(label) is of type String, not Real"),
        "{}",
        m.last_message()
    );
}

#[test]
fn string_values_are_part_of_the_fmu_state_and_its_serialization() {
    let label = ToyVar::Label.vr();
    let m = Master::new();
    let c = m.instantiate();
    assert_eq!(set_string(c, label, "saved"), fmi2Status::OK);
    let mut saved: fmi2FMUstate = ptr::null_mut();
    unsafe { assert_eq!(abi::get_fmu_state::<Toy>(c, &mut saved), fmi2Status::OK) };
    assert_eq!(set_string(c, label, "changed"), fmi2Status::OK);
    unsafe { assert_eq!(abi::set_fmu_state::<Toy>(c, saved), fmi2Status::OK) };
    unsafe { abi::enter_initialization_mode::<Toy>(c) };
    assert_eq!(get_string(c, label).1.as_deref(), Some("saved"));

    let bytes = serialized(c, saved);
    let other = m.instantiate();
    let mut restored = restored_from(other, &bytes);
    unsafe { abi::enter_initialization_mode::<Toy>(other) };
    assert_eq!(get_string(other, label).1.as_deref(), Some("saved"));

    // A well-formed blob whose string is over the limit is refused (checksum recomputed).
    let mut instance = Instance::<Toy>::standalone("forger");
    let mut values = instance.values().clone();
    values.1[label as usize] = CString::new("y".repeat(MAX_STRING_BYTES + 1)).unwrap();
    let forged: Vec<u8> = {
        let good = instance.serialize_state().unwrap();
        let (header, payload) = good.split_at(66);
        let pattern = b"toy";
        let at = payload.windows(3).position(|w| w == pattern).unwrap();
        let mut p = payload[..at - 1].to_vec();
        // bincode varint length 4097 = 0xfb + u16 LE.
        p.extend_from_slice(&[0xfb, 0x01, 0x10]);
        p.extend(std::iter::repeat_n(b'y', 4097));
        p.extend_from_slice(&payload[at + 3..]);
        let mut h = header.to_vec();
        h[50..58].copy_from_slice(&(p.len() as u64).to_le_bytes());
        let sum = crate::fmu::hash::checksum(&p);
        h[58..66].copy_from_slice(&sum.to_le_bytes());
        h.extend_from_slice(&p);
        h
    };
    let e = instance.deserialize_state(&forged).unwrap_err();
    assert!(e.contains("invalid string: label refused"), "{e}");
    unsafe {
        abi::free_fmu_state::<Toy>(c, &mut saved);
        abi::free_fmu_state::<Toy>(other, &mut restored);
    }
}

#[test]
fn resource_location_reaches_the_model_decoded() {
    assert_eq!(
        abi::resource_folder("file:///tmp/a%20b/r%C3%A9s/resources"),
        Some("/tmp/a b/rés/resources".into())
    );
    assert_eq!(
        abi::resource_folder("file://localhost/x/resources"),
        Some("/x/resources".into())
    );
    assert_eq!(
        abi::resource_folder("file:/x/resources/"),
        Some("/x/resources/".into())
    );
    assert_eq!(
        abi::resource_folder("/plain/path"),
        Some("/plain/path".into())
    );
    assert_eq!(abi::resource_folder("http://host/x"), None);
    assert_eq!(abi::resource_folder("file://otherhost/x"), None);
    assert_eq!(abi::resource_folder("file:///bad%2"), None);
    assert_eq!(abi::resource_folder("file:///bad%zz"), None);
    assert_eq!(abi::resource_folder("relative/dir"), None);

    let m = Master::new();
    let c = m.instantiate_at("toy", &Toy::guid(), Some("file:///tmp/my%20fmu/resources"));
    assert_eq!(enter_and_exit(c), fmi2Status::OK);
    let instance = unsafe { &*(c as *mut Instance<Toy>) };
    assert_eq!(
        instance.model().unwrap().resources.as_deref(),
        Some(std::path::Path::new("/tmp/my fmu/resources"))
    );
}

#[test]
fn model_warnings_at_initialization_are_logged_and_returned() {
    let m = Master::new();
    let c = m.instantiate();
    // Warnings follow the master's logging settings (errors are always reported).
    unsafe { abi::set_debug_logging::<Toy>(c, 1, 0, ptr::null()) };
    assert_eq!(set_string(c, ToyVar::Label.vr(), "warn"), fmi2Status::OK);
    assert_eq!(enter_and_exit(c), fmi2Status::Warning);
    let log = m.log.0.lock().unwrap().clone();
    assert!(
        log.contains(&(
            fmi2Status::Warning,
            "fmi2ExitInitializationMode: label asks for a warning".into()
        )),
        "{log:?}"
    );
    drop(log);
    assert_eq!(state_of(c), State::StepComplete);
    assert_eq!(step(c, 0.0, 0.1), fmi2Status::OK);
}

#[test]
fn string_start_values_are_in_the_model_description() {
    let xml = model_description::model_description::<Toy>();
    assert!(xml.contains("<String start=\"toy\"/>"), "{xml}");
    assert!(variables::check_table(TOY_VARIABLES).is_ok());
    let input = [Variable::input("s", "", 0.0, "a string input").string("")];
    assert!(variables::check_table(&input)
        .unwrap_err()
        .contains("must be parameters"));
}

#[test]
fn messages_name_the_fmi2_types_and_functions() {
    // The core names its types as FMI 3.0 does; everything an FMI 2.0 master reads says
    // Real/Integer: the logged call, a type mismatch, the model description.
    let m = Master::new();
    let c = m.initialized();
    unsafe { abi::set_debug_logging::<Toy>(c, 1, 0, ptr::null()) };
    assert_eq!(set_real(c, ToyVar::U.vr(), 0.5), fmi2Status::OK);
    assert_eq!(m.last_message(), "fmi2SetReal(nvr = 1)");
    let vr = ToyVar::Count.vr();
    let v: fmi2Integer = 3;
    let s = unsafe { abi::set_values::<Toy, _>(c, Kind::Int32, &vr, 1, &v, |x| x as f64) };
    assert_eq!(s, fmi2Status::Error);
    let log = m.log.0.lock().unwrap().clone();
    assert!(
        log.iter().any(|(_, t)| t == "fmi2SetInteger(nvr = 1)"),
        "{log:?}"
    );
    drop(log);
    let vr = ToyVar::X.vr();
    let mut out: fmi2Integer = 0;
    let s = unsafe { abi::get_values::<Toy, _>(c, Kind::Int32, &vr, 1, &mut out, |x| x as i32) };
    assert_eq!(s, fmi2Status::Error);
    assert!(
        m.last_message()
            .ends_with("valueReference 3 (x) is of type Real, not Integer"),
        "{}",
        m.last_message()
    );
    let xml = model_description::model_description::<Toy>();
    assert!(
        xml.contains("<Integer/>") && xml.contains("<Real unit=\"m\"/>"),
        "{xml}"
    );
    assert!(!xml.contains("Float64") && !xml.contains("Int32"), "{xml}");
}

#[test]
fn fmu_state_messages_spell_fmu_state_as_fmi2_does() {
    let m = Master::new();
    let c = m.initialized();
    assert_eq!(
        unsafe { abi::set_fmu_state::<Toy>(c, ptr::null_mut()) },
        fmi2Status::Error
    );
    assert_eq!(m.last_message(), "fmi2SetFMUstate: FMUstate is NULL");
    let mut not_a_state = [0u64; 4];
    let p = not_a_state.as_mut_ptr() as fmi2FMUstate;
    assert_eq!(
        unsafe { abi::set_fmu_state::<Toy>(c, p) },
        fmi2Status::Error
    );
    assert_eq!(
        m.last_message(),
        "fmi2SetFMUstate: FMUstate was not created by this FMU or was already freed"
    );
    let c = m.initialized();
    assert_eq!(step(c, 0.5, 0.1), fmi2Status::Error);
    assert!(
        m.last_message()
            .ends_with("(roll back with fmi2SetFMUstate)"),
        "{}",
        m.last_message()
    );
}
