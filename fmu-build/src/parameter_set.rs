//! The scenario files (`scenarios/*.json`, the project's one parameter-set format): read into
//! the `controller` and `plant` sections of the SSV parameter sets, every value finite or the
//! file refused with a message. A file may extend another (`"extends": "paper.json"`, a path
//! relative to its folder): the named file's values first, its own on top.

use std::fs;
use std::path::{Path, PathBuf};

use crate::ssp;

/// One section of a parameter set: (variable name, value), in the file's order.
pub type Section = Vec<(String, f64)>;

/// The folder of the scenario files, below the workspace root.
pub const SCENARIOS: &str = "scenarios";

/// How many files a chain of `extends` may name: a cycle is refused, not followed.
const MAX_EXTENDS: usize = 8;

/// The `controller` and `plant` sections of a parameter-set JSON text (the format of
/// `uav_track.parameter_sets`): an object with `controller`, `plant`, `comment` and `extends`,
/// each section an object of numbers and booleans (true = 1). Anything else (not JSON, another
/// top level, an unknown section, a string or a number out of range) is refused naming `shown`
/// and the problem; every value returned is finite.
pub fn parameter_sections(text: &str, shown: &str) -> Result<(Section, Section), String> {
    parsed(text, shown).map(|(_, controller, plant)| (controller, plant))
}

/// [`parameter_sections`] and the file the text extends, if it names one.
fn parsed(text: &str, shown: &str) -> Result<(Option<String>, Section, Section), String> {
    let json: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("{shown}: not JSON: {e}"))?;
    let top = json.as_object().ok_or_else(|| {
        format!("{shown}: expected a JSON object with \"controller\" and/or \"plant\"")
    })?;
    if let Some(unknown) = top
        .keys()
        .find(|k| !matches!(k.as_str(), "controller" | "plant" | "comment" | "extends"))
    {
        return Err(format!(
            "{shown}: unknown section {unknown:?} (sections: controller, plant, comment, extends)"
        ));
    }
    for key in ["comment", "extends"] {
        if top.get(key).is_some_and(|c| !c.is_string()) {
            return Err(format!("{shown}: {key:?} must be a string"));
        }
    }
    let section = |key: &str| -> Result<Section, String> {
        let Some(map) = top.get(key) else {
            return Ok(Vec::new());
        };
        let map = map
            .as_object()
            .ok_or_else(|| format!("{shown}: {key:?} is not an object"))?;
        map.iter()
            .map(|(name, value)| {
                let number = match value {
                    serde_json::Value::Bool(b) => Some(f64::from(u8::from(*b))),
                    v => v.as_f64().filter(|x| x.is_finite()),
                };
                number.map(|x| (name.clone(), x)).ok_or_else(|| {
                    format!(
                        "{shown}: {key}.{name} = {value} is not a finite number or a boolean (an \
                         SSV parameter set here holds only those)"
                    )
                })
            })
            .collect()
    };
    let extends = top
        .get("extends")
        .and_then(|e| e.as_str())
        .map(String::from);
    Ok((extends, section("controller")?, section("plant")?))
}

/// `base` with `top`'s values on top: a name in both keeps its place in `base`.
fn merged(mut base: Section, top: Section) -> Section {
    for (name, value) in top {
        match base.iter_mut().find(|(n, _)| *n == name) {
            Some(kept) => kept.1 = value,
            None => base.push((name, value)),
        }
    }
    base
}

/// The `controller` and `plant` sections of the scenario file `path`, the files it extends
/// read first.
pub fn read_scenario(path: &Path) -> Result<(Section, Section), String> {
    let mut chain: Vec<PathBuf> = vec![path.to_path_buf()];
    let mut sections = Vec::new();
    loop {
        let file = chain.last().expect("the chain starts with path");
        let text =
            fs::read_to_string(file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
        let (extends, controller, plant) = parsed(&text, &file.display().to_string())?;
        sections.push((controller, plant));
        let Some(base) = extends else { break };
        let next = file.parent().unwrap_or(Path::new(".")).join(base);
        if chain.len() >= MAX_EXTENDS || chain.contains(&next) {
            return Err(format!(
                "{}: extends {} in a chain of more than {MAX_EXTENDS} files or a cycle",
                path.display(),
                next.display()
            ));
        }
        chain.push(next);
    }
    Ok(sections
        .into_iter()
        .rev()
        .reduce(|(bc, bp), (c, p)| (merged(bc, c), merged(bp, p)))
        .expect("at least the file itself"))
}

/// The systems fmu-build writes as SSP archives, each from its scenario file in `scenarios/`:
/// `PaperScenario.ssp` (`paper.json`), `LightTurbulence.ssp` (`light_turbulence.json`) and
/// `Aerosonde6Dof.ssp` (`aerosonde_6dof.json`).
pub fn project_systems(root: &Path) -> Result<Vec<ssp::SystemStructure>, String> {
    type Build = fn(Section, Section) -> Result<ssp::SystemStructure, String>;
    let systems: [(&str, Build); 3] = [
        ("paper.json", ssp::paper_scenario),
        ("light_turbulence.json", ssp::light_turbulence_scenario),
        ("aerosonde_6dof.json", ssp::aerosonde_6dof_scenario),
    ];
    systems
        .into_iter()
        .map(|(file, build)| {
            let path = root.join(SCENARIOS).join(file);
            let (controller, plant) = read_scenario(&path)?;
            build(controller, plant).map_err(|e| format!("{}: {e}", path.display()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    //! Property-based tests of the parameter-set reader: generated JSON documents (valid sets,
    //! near misses, any JSON value) and arbitrary text. Every input is read into finite values
    //! or refused with a one-line message naming the file; valid sets read back exactly as
    //! written. A fixed seed and case count (`cargo test --release -p fmu-build --
    //! --nocapture` prints the counts).
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
    use serde_json::{json, Map, Value};
    use std::cell::Cell;

    const CASES: u32 = 3000;

    fn fuzz<S: Strategy>(
        name: &str,
        seed: u8,
        strategy: S,
        test: impl Fn(S::Value) -> Result<(), TestCaseError>,
    ) where
        S::Value: std::fmt::Debug,
    {
        let config = Config {
            cases: CASES,
            failure_persistence: None,
            ..Config::default()
        };
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]);
        let mut runner = TestRunner::new_with_rng(config, rng);
        let tried = Cell::new(0u64);
        let result = runner.run(&strategy, |v| {
            tried.set(tried.get() + 1);
            test(v)
        });
        println!("fuzz {name}: {} inputs tried (seed {seed})", tried.get());
        if let Err(e) = result {
            panic!("{name}: {e}");
        }
    }

    /// Any JSON value, a few levels deep.
    fn value() -> impl Strategy<Value = Value> {
        let leaf = prop_oneof![
            Just(Value::Null),
            any::<bool>().prop_map(Value::from),
            any::<f64>().prop_map(|x| json!(x)),
            any::<i64>().prop_map(Value::from),
            any::<u64>().prop_map(Value::from),
            "\\PC{0,8}".prop_map(Value::from),
        ];
        leaf.prop_recursive(4, 32, 6, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..6).prop_map(Value::from),
                prop::collection::btree_map(name(), inner, 0..6)
                    .prop_map(|m| Value::Object(m.into_iter().collect())),
            ]
        })
    }

    fn name() -> impl Strategy<Value = String> {
        prop_oneof![
            3 => prop::sample::select(vec![
                "controller", "plant", "comment", "ell", "k1", "link.latency",
                "environment.windEast", "airframe.mass", "initial.north", "trajectory.kind",
            ])
            .prop_map(str::to_string),
            1 => "\\PC{0,10}",
        ]
    }

    /// Documents shaped like parameter sets: the sections with any values, sometimes others.
    fn document() -> impl Strategy<Value = Value> {
        let section = prop::collection::btree_map(name(), value(), 0..8)
            .prop_map(|m| Value::Object(m.into_iter().collect()));
        let top = prop::collection::btree_map(
            prop::sample::select(vec!["controller", "plant", "comment", "extra"]),
            prop_oneof![3 => section, 1 => value()],
            0..4,
        )
        .prop_map(|m| Value::Object(m.into_iter().map(|(k, v)| (k.to_string(), v)).collect()));
        prop_oneof![4 => top, 1 => value()]
    }

    fn check(text: &str) -> Result<(), TestCaseError> {
        match parameter_sections(text, "set.json") {
            Ok((c, p)) => {
                prop_assert!(
                    c.iter().chain(&p).all(|(_, x)| x.is_finite()),
                    "{c:?} {p:?}"
                );
                // And on into the SSP writer: a system or a message, never a panic.
                match ssp::aerosonde_6dof_scenario(c, p) {
                    Ok(system) => {
                        let docs = system.documents();
                        prop_assert!(docs.is_ok() || !docs.unwrap_err().is_empty());
                    }
                    Err(e) => prop_assert!(!e.is_empty() && !e.contains('\n'), "{e:?}"),
                }
            }
            Err(e) => {
                prop_assert!(e.starts_with("set.json: "), "{e}");
                prop_assert!(!e.contains('\n'), "{e:?}");
            }
        }
        Ok(())
    }

    #[test]
    fn generated_documents_are_read_or_refused_with_a_message() {
        fuzz("parameter-set JSON documents", 11, document(), |doc| {
            check(&doc.to_string())?;
            check(&serde_json::to_string_pretty(&doc).unwrap())
        });
    }

    #[test]
    fn arbitrary_and_truncated_texts_are_read_or_refused_with_a_message() {
        let text = prop_oneof![
            "\\PC{0,80}",
            // A valid document cut anywhere, or with a literal JSON does not have.
            (
                document(),
                any::<prop::sample::Index>(),
                prop::sample::select(vec![
                    "",
                    "NaN",
                    "Infinity",
                    "-Infinity",
                    "1e400",
                    "-1e999",
                    "1e-400",
                    "[",
                    "}",
                    "99999999999999999999999999999999999999",
                    "\"\\ud800\"",
                ])
            )
                .prop_map(|(doc, cut, extra)| {
                    let s = doc.to_string();
                    let mut at = cut.index(s.len() + 1);
                    while !s.is_char_boundary(at) {
                        at -= 1;
                    }
                    format!("{}{extra}{}", &s[..at], &s[at..])
                }),
        ];
        fuzz("parameter-set JSON texts", 12, text, |t| check(&t));
    }

    #[test]
    fn written_sets_read_back_exactly() {
        // (the JSON value written, the number it must read back as)
        let section = || {
            let value = prop_oneof![
                any::<bool>().prop_map(|b| (Value::from(b), f64::from(u8::from(b)))),
                any::<f64>()
                    .prop_filter("finite", |x| x.is_finite())
                    .prop_map(|x| (json!(x), x)),
            ];
            prop::collection::btree_map(name(), value, 0..10)
        };
        fuzz(
            "parameter-set JSON round trip",
            13,
            (section(), section()),
            |(c, p)| {
                let as_json = |m: &std::collections::BTreeMap<String, (Value, f64)>| {
                    Value::Object(
                        m.iter()
                            .map(|(k, (v, _))| (k.clone(), v.clone()))
                            .collect::<Map<_, _>>(),
                    )
                };
                let doc = json!({"comment": "generated", "controller": as_json(&c), "plant": as_json(&p)});
                let (rc, rp) =
                    parameter_sections(&serde_json::to_string_pretty(&doc).unwrap(), "set.json")
                        .map_err(TestCaseError::fail)?;
                let expect = |m: &std::collections::BTreeMap<String, (Value, f64)>| -> Section {
                    m.iter().map(|(k, (_, x))| (k.clone(), *x)).collect()
                };
                prop_assert_eq!(rc, expect(&c));
                prop_assert_eq!(rp, expect(&p));
                Ok(())
            },
        );
    }

    #[test]
    fn a_file_extends_another_and_a_cycle_is_refused() {
        let dir = std::env::temp_dir().join(format!("fmu-build-extends-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, text: &str| fs::write(dir.join(name), text).unwrap();
        write(
            "base.json",
            r#"{"plant": {"a": 1, "b": 2}, "controller": {"k1": 0.2}}"#,
        );
        write(
            "top.json",
            r#"{"extends": "base.json", "plant": {"b": 3, "c": true}}"#,
        );
        let (controller, plant) = read_scenario(&dir.join("top.json")).unwrap();
        assert_eq!(controller, vec![("k1".to_string(), 0.2)]);
        let names = |s: &[(&str, f64)]| {
            s.iter()
                .map(|(n, x)| (n.to_string(), *x))
                .collect::<Section>()
        };
        assert_eq!(plant, names(&[("a", 1.0), ("b", 3.0), ("c", 1.0)]));
        write("loop.json", r#"{"extends": "loop.json"}"#);
        let e = read_scenario(&dir.join("loop.json")).unwrap_err();
        assert!(e.contains("a cycle") && !e.contains('\n'), "{e}");
        write("lost.json", r#"{"extends": "nowhere.json"}"#);
        let e = read_scenario(&dir.join("lost.json")).unwrap_err();
        assert!(e.contains("nowhere.json"), "{e}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_shipped_set_is_read_and_refusals_name_the_problem() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let systems = project_systems(&root).expect("scenarios/*.json");
        assert_eq!(systems.len(), 3);
        for (text, needle) in [
            ("[1, 2]", "expected a JSON object"),
            ("{\"controlr\": {}}", "unknown section \"controlr\""),
            (
                "{\"plant\": {\"x\": \"1\"}}",
                "plant.x = \"1\" is not a finite number",
            ),
            ("{\"plant\": {\"x\": 1e400}}", "not JSON"),
            ("{\"plant\": {\"x\": NaN}}", "not JSON"),
            ("{\"comment\": 3}", "\"comment\" must be a string"),
            ("{\"extends\": 3}", "\"extends\" must be a string"),
            ("{\"plant\": []}", "\"plant\" is not an object"),
        ] {
            let e = parameter_sections(text, "set.json").unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }
}
