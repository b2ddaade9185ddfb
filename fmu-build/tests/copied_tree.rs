//! fmu-build works on the tree it is run in: a copy of the repository (with a `target/` of its
//! own, or with `CARGO_TARGET_DIR` set) packages the copy's libraries into the copy's FMU
//! folder, never the original's. Before, the workspace was `env!("CARGO_MANIFEST_DIR")`, compiled
//! in, and a copy packaged the original's libraries into the original's `target/fmu`.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

const LIBRARIES: [(&str, &str); 4] = [
    ("UavPlant", "uav_plant"),
    ("UavPlant6Dof", "uav_plant_6dof"),
    ("TrackingController", "tracking_controller"),
    ("TrajectoryGenerator", "trajectory_generator"),
];

fn library_file(name: &str) -> String {
    let (prefix, extension) = match std::env::consts::OS {
        "macos" => ("lib", "dylib"),
        "windows" => ("", "dll"),
        _ => ("lib", "so"),
    };
    format!("{prefix}{name}.{extension}")
}

fn copy_tree(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if [
            ".git",
            "target",
            ".venv",
            "out",
            "__pycache__",
            ".pytest_cache",
        ]
        .iter()
        .any(|skip| name == *skip)
        {
            continue;
        }
        let kind = entry.file_type().unwrap();
        if kind.is_dir() {
            copy_tree(&entry.path(), &to.join(&name));
        } else if kind.is_file() {
            fs::copy(entry.path(), to.join(&name)).unwrap();
        }
    }
}

/// Fake FMU libraries under `<target>/release` whose bytes say where they come from.
fn plant_libraries(target: &Path, marker: &str) {
    let dir = target.join("release");
    fs::create_dir_all(&dir).unwrap();
    for (_, library) in LIBRARIES {
        fs::write(
            dir.join(library_file(library)),
            format!("{marker} {library}"),
        )
        .unwrap();
    }
}

/// The packaged binary of each FMU in `folder`.
fn packaged_binaries(folder: &Path) -> Vec<String> {
    LIBRARIES
        .iter()
        .map(|(identifier, _)| {
            let path = folder.join(format!("{identifier}.fmu"));
            let file = fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let mut zip = zip::ZipArchive::new(file).unwrap();
            let index = (0..zip.len())
                .find(|&i| {
                    zip.by_index(i)
                        .unwrap()
                        .name()
                        .unwrap()
                        .starts_with("binaries/")
                })
                .expect("a binaries/ entry");
            let mut text = String::new();
            zip.by_index(index)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
        .collect()
}

fn fingerprint(folder: &Path) -> Vec<(PathBuf, Option<std::time::SystemTime>)> {
    LIBRARIES
        .iter()
        .map(|(identifier, _)| {
            let path = folder.join(format!("{identifier}.fmu"));
            let modified = fs::metadata(&path).and_then(|m| m.modified()).ok();
            (path, modified)
        })
        .collect()
}

fn run_fmu_build(cwd: &Path, target_dir: Option<&Path>) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_fmu-build"));
    command
        .current_dir(cwd)
        .args(["--skip-build", "--profile", "release"])
        // Set by `cargo test` for this test: the copy must be found from the current directory.
        .env_remove("CARGO_MANIFEST_DIR")
        .env_remove("CARGO_TARGET_DIR");
    if let Some(dir) = target_dir {
        command.env("CARGO_TARGET_DIR", dir);
    }
    let output = command.output().unwrap();
    assert!(
        output.status.success(),
        "fmu-build in {}: {}\n{}",
        cwd.display(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn a_copied_tree_packages_its_own_libraries_into_its_own_target() {
    let original = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let original_fmus = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| original.join("target"))
        .join("fmu");
    let before = fingerprint(&original_fmus);
    let scratch = std::env::temp_dir().join(format!("fmu-build-copy-{}", std::process::id()));
    let _ = fs::remove_dir_all(&scratch);
    let copy = scratch.join("tree");
    copy_tree(original, &copy);

    // The copy's own target/, found from the current directory (a subfolder of the copy).
    plant_libraries(&copy.join("target"), "copy");
    run_fmu_build(&copy.join("src"), None);
    let packaged = packaged_binaries(&copy.join("target/fmu"));
    assert_eq!(packaged, LIBRARIES.map(|(_, l)| format!("copy {l}")));

    // CARGO_TARGET_DIR elsewhere: the libraries are read from there and the FMUs written there.
    let elsewhere = scratch.join("elsewhere");
    plant_libraries(&elsewhere, "elsewhere");
    run_fmu_build(&copy, Some(&elsewhere));
    let packaged = packaged_binaries(&elsewhere.join("fmu"));
    assert_eq!(packaged, LIBRARIES.map(|(_, l)| format!("elsewhere {l}")));

    assert_eq!(
        fingerprint(&original_fmus),
        before,
        "the original's FMUs were touched"
    );
    fs::remove_dir_all(&scratch).unwrap();
}

#[test]
fn outside_the_workspace_it_says_so_in_one_line() {
    let scratch = std::env::temp_dir().join(format!("fmu-build-outside-{}", std::process::id()));
    fs::create_dir_all(&scratch).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .current_dir(&scratch)
        .arg("--skip-build")
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with("fmu-build: cargo metadata failed (run fmu-build inside"),
        "{stderr}"
    );
    fs::remove_dir_all(&scratch).unwrap();
}
