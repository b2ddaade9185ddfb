//! Property-based tests of the waypoint reader (`trajectory.file`): generated CSV texts, near
//! misses of valid files and arbitrary bytes. Every input either parses into rows that satisfy
//! the documented contract or is refused with a one-line message naming the file; nothing
//! panics, and no non-finite number gets into the rows or the spline. A fixed seed and a fixed
//! number of cases per property, so that CI runs the same inputs every time (a few seconds in
//! release); `cargo test --release --lib trajectory::fuzz -- --nocapture` prints the counts.

use crate::control::Field;
use std::cell::Cell;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use super::waypoints::{
    parse, resolve, Waypoints, HEADER, MAX_ALTITUDE, MAX_HORIZONTAL, MAX_ROWS, MIN_SPACING,
};
use crate::control::Reference;

/// Cases per property (each one input).
const CASES: u32 = 3000;

/// Runs `test` on `CASES` inputs of `strategy` from a fixed seed; prints how many were tried.
pub fn fuzz<S: Strategy>(
    name: &str,
    seed: u8,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        cases,
        failure_persistence: None,
        // Shrinking a failure is worth a few seconds more, once a property fails.
        max_shrink_time: 10_000,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let tried = Cell::new(0u64);
    let result = runner.run(&strategy, |value| {
        tried.set(tried.get() + 1);
        test(value)
    });
    println!("fuzz {name}: {} inputs tried (seed {seed})", tried.get());
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// A field as a hand-edited or generated file may hold it.
fn field() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => any::<f64>().prop_map(|x| format!("{x}")),
        3 => (-1e5f64..1e5).prop_map(|x| format!("{x:.3}")),
        2 => (-100_000i64..100_000).prop_map(|x| x.to_string()),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => prop::sample::select(vec![
            "", " ", "nan", "NaN", "inf", "-inf", "infinity", "1e400", "-1e400", "1e-400", "0x10",
            "+1", "1_000", "1,5", "١", "1.2.3", "--1", ".", "e5", "\u{feff}1", "\"1\"", "1 2",
        ])
        .prop_map(str::to_string),
        1 => "\\PC{0,6}",
    ]
}

/// A row: usually four fields, sometimes another count or separator.
fn row() -> impl Strategy<Value = String> {
    let sep = prop::sample::select(vec![",", ",", ",", ", ", " ,", ";", "\t"]);
    (prop::collection::vec(field(), 0..7), sep).prop_map(|(fields, sep)| fields.join(sep))
}

fn header() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        HEADER,
        HEADER,
        HEADER,
        "\u{feff}time,north,east,altitude",
        "time, north, east, altitude",
        "TIME,NORTH,EAST,ALTITUDE",
        "time,north,east",
        "time,north,east,altitude,extra",
        "",
        "0,0,0,100",
    ])
    .prop_map(str::to_string)
}

/// A whole text: a header, rows, blank lines and line endings of every kind.
fn csv_text() -> impl Strategy<Value = String> {
    let end = prop::sample::select(vec!["\n", "\n", "\r\n", "\r", "\n\n", "\n  \n"]);
    (header(), prop::collection::vec((row(), end), 0..40)).prop_map(|(h, rows)| {
        let mut text = h;
        text.push('\n');
        for (r, e) in rows {
            text.push_str(&r);
            text.push_str(e);
        }
        text
    })
}

/// The contract of a successful parse, and of a refusal.
fn check_parse(text: &str) -> Result<(), TestCaseError> {
    match parse(text, "f.csv") {
        Ok(rows) => {
            prop_assert!(
                rows.len() >= 2 && rows.len() <= MAX_ROWS,
                "{} rows",
                rows.len()
            );
            prop_assert!(rows.iter().flatten().all(|x| x.is_finite()), "{rows:?}");
            prop_assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "{rows:?}");
            // Whatever parsed builds a finite spline or is refused with a message.
            check_spline(&rows)?;
        }
        Err(e) => {
            prop_assert!(e.subject() == Field::File, "{e}");
            prop_assert!(e.to_string().starts_with("File f.csv: "), "{e}");
            prop_assert!(
                !e.to_string().contains('\n'),
                "a message of more than one line: {e:?}"
            );
        }
    }
    Ok(())
}

/// `from_rows` gives a spline whose knots and whose values between them are finite, or refuses.
fn check_spline(rows: &[[f64; 4]]) -> Result<(), TestCaseError> {
    for looped in [false, true] {
        match Waypoints::from_rows(rows, looped, "f.csv") {
            Ok(w) => {
                prop_assert!(w.validate().is_ok(), "{rows:?}");
                let (t0, t1) = w.span();
                for k in 0..=8 {
                    let t = t0 + (t1 - t0) * k as f64 / 8.0;
                    let p = w.at(t);
                    let all = [p.position, p.velocity, p.acceleration, p.jerk];
                    prop_assert!(
                        all.iter().all(|v| v.iter().all(|x| x.is_finite())),
                        "not finite at t = {t} (looped {looped}): {p:?} from {rows:?}"
                    );
                }
            }
            Err(e) => prop_assert!(e.to_string().starts_with("File f.csv: "), "{e}"),
        }
    }
    Ok(())
}

#[test]
fn generated_csv_texts_parse_or_are_refused_with_a_message() {
    fuzz("waypoint CSV texts", 1, CASES, csv_text(), |text| {
        check_parse(&text)
    });
}

#[test]
fn arbitrary_bytes_parse_or_are_refused_with_a_message() {
    let bytes = prop::collection::vec(any::<u8>(), 0..400);
    fuzz("waypoint CSV bytes", 2, CASES, bytes, |b| {
        check_parse(&String::from_utf8_lossy(&b))
    });
}

/// Rows of a flight inside the documented bounds (|north|, |east| <= 1e7 m, |altitude| <= 1e5
/// m, times at least 1 µs apart), some of them at the bounds.
fn rows() -> impl Strategy<Value = Vec<[f64; 4]>> {
    let horizontal = prop_oneof![4 => -1e4f64..1e4, 1 => -MAX_HORIZONTAL..=MAX_HORIZONTAL,
                                 1 => Just(MAX_HORIZONTAL), 1 => Just(-MAX_HORIZONTAL)];
    let altitude = prop_oneof![4 => 0.0f64..500.0, 1 => -MAX_ALTITUDE..=MAX_ALTITUDE];
    // A little above the least spacing: t += dt rounds the difference by up to an ulp of t.
    let tight = 1.5 * MIN_SPACING;
    let gap = prop_oneof![4 => 0.01f64..100.0, 1 => tight..0.01, 1 => Just(tight)];
    let start = prop_oneof![3 => Just(0.0), 1 => -1e6f64..1e6];
    let points = prop::collection::vec((gap, horizontal.clone(), horizontal, altitude), 2..60);
    (start, points).prop_map(|(start, v)| {
        let mut t = start;
        v.into_iter()
            .map(|(dt, n, e, h)| {
                t += dt;
                [t, n, e, h]
            })
            .collect()
    })
}

/// Rows of any finite numbers, in any order.
fn wild_rows() -> impl Strategy<Value = Vec<[f64; 4]>> {
    let finite = any::<f64>().prop_filter("finite", |x| x.is_finite());
    let value = prop_oneof![2 => -2e7f64..2e7, 1 => finite.clone()];
    let time = prop_oneof![2 => -10.0f64..1e3, 1 => finite];
    prop::collection::vec((time, value.clone(), value.clone(), value), 2..30)
        .prop_map(|v| v.into_iter().map(|(t, n, e, h)| [t, n, e, h]).collect())
}

fn written(rows: &[[f64; 4]]) -> String {
    let mut text = format!("{HEADER}\n");
    for r in rows {
        text.push_str(&format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]));
    }
    text
}

#[test]
fn written_rows_read_back_exactly() {
    // f64's Display is the shortest text that reads back to the same number, so a file written
    // with it (as examples/trajectory_curves.py writes one) round-trips bit for bit.
    fuzz("waypoint CSV round trip", 3, CASES, rows(), |rows| {
        let back =
            parse(&written(&rows), "f.csv").map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&back, &rows);
        check_spline(&rows)
    });
}

#[test]
fn rows_of_any_finite_numbers_are_read_or_refused_with_a_message() {
    fuzz(
        "waypoint rows of any numbers",
        5,
        CASES,
        wild_rows(),
        |rows| {
            let text = written(&rows);
            check_parse(&text)?;
            // The reader and the builder agree on what is acceptable.
            prop_assert_eq!(
                parse(&text, "f.csv").is_ok(),
                Waypoints::from_rows(&rows, false, "f.csv").is_ok()
            );
            Ok(())
        },
    );
}

#[test]
fn any_name_resolves_or_is_refused_with_a_message() {
    let name = prop_oneof![
        "\\PC{0,30}",
        "file:[/%a-zA-Z0-9 ]{0,20}",
        "(file://|file:|/|\\./|\\.\\./)[%0-9a-fA-F/ .]{0,12}",
    ];
    fuzz("trajectory.file names", 4, CASES, name, |name| {
        match resolve(&name, Some(std::path::Path::new("/nonexistent-resources"))) {
            Ok(_) => {}
            Err(e) => prop_assert!(e.subject() == Field::File, "{e}"),
        }
        Ok(())
    });
}
