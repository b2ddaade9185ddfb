//! Every variable name in a message an FMU gives is a variable that FMU declares.
//!
//! The pure-Rust layers report fields and the adapters in `src/models/` name them; this test
//! drives each adapter with the values its own declaration allows: every parameter, one at a
//! time, at its declared bounds, at 0, ±1, a tiny value and a few multiples of its start (each
//! kept only when inside the declared range, which the core enforces before the model sees a
//! value), Booleans both ways, strings empty and unknown, and, for the controller, each of those
//! under every trajectory kind. Each refusal at instantiation, each warning and each refusal of
//! a first step is collected, and every dotted name in it (`envelope.maxAirspeed`) must be a
//! declared variable of that FMU; the message must name at least one, and none may be the
//! adapters' spelling of a field that no variable sets (a user cannot reach those).

use uav_track_fmu::control::TRAJECTORY_KINDS;
use uav_track_fmu::fmu::{Causality, Context, Kind, Model, Values, Variable, VariableId};
use uav_track_fmu::models::{
    TrackingControllerFmu, TrajectoryGeneratorFmu, UavPlant6DofFmu, UavPlantFmu,
};

/// A variable by its value reference alone.
#[derive(Clone, Copy)]
struct Vr(u32);

impl VariableId for Vr {
    fn vr(self) -> u32 {
        self.0
    }
}

/// The values to try for `v`, all inside its declared range.
fn candidates(v: &Variable) -> Vec<f64> {
    let s = v.start;
    let mut out = vec![
        v.min,
        v.max,
        0.0,
        -1.0,
        1.0,
        1e-9,
        -1e-9,
        0.5 * s,
        2.0 * s,
        -s,
        1e3 * s,
    ];
    if v.kind == Kind::Int32 {
        out = out.into_iter().map(f64::round).collect();
    }
    if v.kind == Kind::Boolean {
        out = vec![0.0, 1.0];
    }
    out.retain(|x| x.is_finite() && *x >= v.min && *x <= v.max && *x != s);
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// The dotted names in `message`: runs of identifier characters and dots with at least one
/// dot and every part two or more characters, starting with a letter (`trajectory.kind`, not
/// `e.g`, `1.5` or `f.csv`'s neighbours such as a file extension of one letter).
fn dotted_names(message: &str) -> Vec<&str> {
    message
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '_'))
        .map(|w| w.trim_matches('.'))
        .filter(|w| {
            w.contains('.')
                && w.starts_with(|c: char| c.is_ascii_alphabetic())
                && w.split('.').all(|p| p.len() >= 2)
                && !w.ends_with(".csv")
        })
        .collect()
}

/// Every message `M` gives for `values`: its refusal or its warnings, then a first step's
/// refusal.
fn messages<M: Model>(values: &Values) -> Vec<String> {
    let mut context = Context {
        start_time: 0.0,
        stop_time: Some(10.0),
        ..Context::default()
    };
    let mut out = Vec::new();
    match M::new_in(values, &mut context) {
        Err(e) => out.push(e),
        Ok(mut model) => {
            for step in [0.2, 0.015] {
                if let Err(e) = model.clone().do_step(values, 0.0, step) {
                    out.push(e);
                }
            }
            let _ = model.do_step(values, 0.0, 0.2);
        }
    }
    out.extend(context.warnings);
    out
}

/// The problems of one `message` of `table`'s FMU (`what` says where it came from).
fn problems(table: &[Variable], what: &str, message: &str) -> Vec<String> {
    let mut out = Vec::new();
    for name in dotted_names(message) {
        if !table.iter().any(|v| v.name == name) {
            out.push(format!(
                "{what}: {message}\n  names {name:?}, not a variable"
            ));
        }
    }
    let names_a_variable = table.iter().any(|d| {
        message
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '_'))
            .any(|w| w.trim_end_matches('.') == d.name)
    });
    if !names_a_variable {
        out.push(format!("{what}: {message}\n  names no variable"));
    }
    if message.contains("not a variable of this FMU") {
        out.push(format!(
            "{what}: {message}\n  names a field no variable sets"
        ));
    }
    out
}

/// Drives `M` as the module says from `base` and checks every message; returns how many
/// messages were checked and how many named the variable that was set.
fn check<M: Model>(base: &Values, failures: &mut Vec<String>) -> (usize, usize) {
    let table = M::VARIABLES;
    let id = M::MODEL_IDENTIFIER;
    // What the base itself gives (the `file` kind without a file) is checked once, here.
    let from_base = messages::<M>(base);
    for message in &from_base {
        failures.extend(problems(
            table,
            &format!("{id} at its start values"),
            message,
        ));
    }
    let (mut seen, mut named_the_set_one) = (0, 0);
    for (vr, v) in table.iter().enumerate() {
        if v.causality != Causality::Parameter {
            continue;
        }
        let mut tries: Vec<Values> = Vec::new();
        if v.kind == Kind::String {
            for text in ["", "bogus"] {
                let mut values = base.clone();
                values.set_string(Vr(vr as u32), text);
                tries.push(values);
            }
        } else {
            for x in candidates(v) {
                let mut values = base.clone();
                values.0[vr] = x;
                tries.push(values);
            }
        }
        for values in tries {
            for message in messages::<M>(&values) {
                if from_base.contains(&message) {
                    continue;
                }
                seen += 1;
                let what = format!("{id} with {} set", v.name);
                failures.extend(problems(table, &what, &message));
                if message.contains(v.name) {
                    named_the_set_one += 1;
                } else if std::env::var_os("SHOW_MESSAGES").is_some() {
                    eprintln!("{what}: {message}");
                }
            }
        }
    }
    (seen, named_the_set_one)
}

#[test]
fn every_variable_name_in_a_message_is_declared() {
    let mut failures = Vec::new();
    let mut total = (0, 0);
    let mut add = |(a, b): (usize, usize)| {
        total.0 += a;
        total.1 += b;
    };
    add(check::<UavPlantFmu>(
        &Values::from_start(UavPlantFmu::VARIABLES),
        &mut failures,
    ));
    add(check::<UavPlant6DofFmu>(
        &Values::from_start(UavPlant6DofFmu::VARIABLES),
        &mut failures,
    ));
    add(check::<TrajectoryGeneratorFmu>(
        &Values::from_start(TrajectoryGeneratorFmu::VARIABLES),
        &mut failures,
    ));
    let table = TrackingControllerFmu::VARIABLES;
    let kind = table
        .iter()
        .position(|v| v.name == "trajectory.kind")
        .expect("the controller declares trajectory.kind") as u32;
    for k in TRAJECTORY_KINDS {
        let mut base = Values::from_start(table);
        base.set_string(Vr(kind), k);
        add(check::<TrackingControllerFmu>(&base, &mut failures));
    }
    failures.sort();
    failures.dedup();
    eprintln!("{} messages, {} name the variable set", total.0, total.1);
    assert!(
        failures.is_empty(),
        "{} of {} messages:\n{}",
        failures.len(),
        total.0,
        failures.join("\n")
    );
    // The inputs reach the checks: most refusals name the parameter that was set.
    assert!(total.0 > 100, "only {} messages", total.0);
    assert!(
        2 * total.1 > total.0,
        "{} of {} messages name the variable set",
        total.1,
        total.0
    );
}

#[test]
fn the_dotted_names_of_a_message_are_found() {
    assert_eq!(
        dotted_names("envelope.maxAirspeed must be > envelope.minAirspeed, got 1.5 (e.g. x)."),
        ["envelope.maxAirspeed", "envelope.minAirspeed"]
    );
    assert_eq!(
        dotted_names("trajectory.file f.csv: line 3"),
        ["trajectory.file"]
    );
}
