//! The library's floors (ARCHITECTURE.md): which top-level module may use which. Read from the
//! sources as text — every `crate::<module>` path and every `crate::<macro>!` of the non-test
//! code — so that an import running back up a floor, or a new circle, fails here with the file
//! that made it. Doc comments and test code are not counted: a doc link up or a test that
//! borrows a plant's random generator does not make the code depend on it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Each top-level module of `src/` and the modules it may use. Physics and law at the bottom,
/// the FMI core above them, the version shells above the core, the FMU adapters on top.
const ALLOWED: &[(&str, &[&str])] = &[
    ("invalid", &[]),
    ("angle", &[]),
    ("airframe", &["invalid"]),
    ("steps", &[]),
    ("ring", &[]),
    ("link", &["ring", "invalid"]),
    ("param_file", &["invalid"]),
    ("plant", &["invalid", "angle", "airframe", "steps", "link"]),
    (
        "plant6dof",
        &["invalid", "angle", "airframe", "steps", "link", "plant"],
    ),
    (
        "control",
        &[
            "invalid",
            "angle",
            "airframe",
            "steps",
            "ring",
            "link",
            "param_file",
        ],
    ),
    ("scenario", &["control", "plant"]),
    ("fmu", &[]),
    ("fmi2", &["fmu", "param_file"]),
    ("fmi3", &["fmu"]),
    (
        "models",
        &[
            "invalid",
            "angle",
            "airframe",
            "steps",
            "link",
            "param_file",
            "plant",
            "plant6dof",
            "control",
            "fmu",
        ],
    ),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `text` without comments and without its test code: an inline `#[cfg(test)] mod … { … }`
/// (by brace depth) and the items after a `#[cfg(test)]` attribute.
fn non_test_code(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<i32> = None;
    let mut depth = 0i32;
    let mut pending_cfg_test = false;
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let trimmed = code.trim();
        if trimmed.starts_with("#[cfg(test)]") {
            pending_cfg_test = true;
            continue;
        }
        let opens = code.matches('{').count() as i32;
        let closes = code.matches('}').count() as i32;
        if pending_cfg_test && skip_depth.is_none() && !trimmed.is_empty() {
            pending_cfg_test = false;
            if opens > closes {
                skip_depth = Some(depth);
            }
            depth += opens - closes;
            continue;
        }
        depth += opens - closes;
        if let Some(d) = skip_depth {
            if depth <= d {
                skip_depth = None;
            }
            continue;
        }
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// Files that only tests compile: `#[cfg(test)] mod name;` in a parent names them.
fn test_only_files(files: &[PathBuf]) -> BTreeSet<PathBuf> {
    let mut set = BTreeSet::new();
    for file in files {
        let text = fs::read_to_string(file).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for pair in lines.windows(2) {
            let (attribute, item) = (pair[0].trim(), pair[1].trim());
            let Some(name) = item
                .strip_prefix("mod ")
                .or_else(|| item.strip_prefix("pub mod "))
                .and_then(|m| m.strip_suffix(';'))
            else {
                continue;
            };
            if attribute == "#[cfg(test)]" {
                let dir = if file.ends_with("mod.rs") || file.ends_with("lib.rs") {
                    file.parent().unwrap().to_path_buf()
                } else {
                    file.with_extension("")
                };
                set.insert(dir.join(format!("{name}.rs")));
                set.insert(dir.join(name).join("mod.rs"));
            }
        }
    }
    set
}

/// `file` as `src/…`, the way a reader finds it.
fn shown(src: &Path, file: &Path) -> String {
    format!("src/{}", file.strip_prefix(src).unwrap_or(file).display())
}

fn top_module(src: &Path, file: &Path) -> String {
    let relative = file.strip_prefix(src).unwrap();
    let first = relative.components().next().unwrap().as_os_str();
    first.to_string_lossy().trim_end_matches(".rs").to_string()
}

/// Every `name` in `text` that follows `crate::` (or `$crate::`, as macros write it).
fn crate_paths(text: &str) -> impl Iterator<Item = &str> {
    text.match_indices("crate::").map(move |(i, m)| {
        let rest = &text[i + m.len()..];
        let end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        &rest[..end]
    })
}

#[test]
fn no_module_uses_one_above_its_floor() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let test_only = test_only_files(&files);

    // Exported macros live at the crate root: map each to the module that defines it.
    let mut macro_home = BTreeMap::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        for line in text.lines() {
            if let Some(rest) = line.trim().strip_prefix("macro_rules! ") {
                let name = rest.trim_end_matches(|c: char| c == '{' || c.is_whitespace());
                macro_home.insert(name.to_string(), top_module(&src, file));
            }
        }
    }
    let allowed: BTreeMap<&str, BTreeSet<&str>> = ALLOWED
        .iter()
        .map(|(m, uses)| (*m, uses.iter().copied().collect()))
        .collect();

    let mut problems = Vec::new();
    let mut seen_modules = BTreeSet::new();
    for file in &files {
        if test_only.contains(file) || file.ends_with("lib.rs") {
            continue;
        }
        let module = top_module(&src, file);
        seen_modules.insert(module.clone());
        let Some(may_use) = allowed.get(module.as_str()) else {
            problems.push(format!(
                "{}: module `{module}` has no floor in tests/layers.rs",
                shown(&src, file)
            ));
            continue;
        };
        let code = non_test_code(&fs::read_to_string(file).unwrap());
        for name in crate_paths(&code) {
            let used = macro_home
                .get(name)
                .cloned()
                .unwrap_or_else(|| name.to_string());
            if used == module || used.is_empty() {
                continue;
            }
            if !may_use.contains(used.as_str()) {
                problems.push(format!(
                    "{}: `{module}` uses `{used}` (crate::{name}), which is not below it",
                    shown(&src, file)
                ));
            }
        }
    }
    for (module, _) in ALLOWED {
        assert!(
            seen_modules.contains(*module),
            "tests/layers.rs names `{module}`, which src/ no longer has"
        );
    }
    problems.sort();
    problems.dedup();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_floors_have_no_circle() {
    // With every edge pointing to a module listed earlier, no circle can form.
    let position: BTreeMap<&str, usize> = ALLOWED
        .iter()
        .enumerate()
        .map(|(i, (m, _))| (*m, i))
        .collect();
    for (i, (module, uses)) in ALLOWED.iter().enumerate() {
        for used in *uses {
            let j = position
                .get(used)
                .unwrap_or_else(|| panic!("`{module}` may use `{used}`, which has no floor"));
            assert!(
                *j < i,
                "`{module}` may use `{used}`, which is not listed before it"
            );
        }
    }
}
