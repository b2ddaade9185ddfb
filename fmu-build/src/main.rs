//! `cargo run --release -p fmu-build` — the one packaging step of the project.
//!
//! Builds the FMU `cdylib`s (same profile as this binary unless `--profile` says otherwise), then
//! writes `target/fmu/<modelIdentifier>.fmu` for each FMU with
//! `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<ext>`,
//! `documentation/index.html` and the files of `fmus/<crate>/resources/` in `resources/`, then `target/ssp/PaperScenario.ssp`, `LightTurbulence.ssp` and
//! `Aerosonde6Dof.ssp` (the closed loops with both FMUs inside, [`fmu_build::ssp`], their
//! parameter values from `scenarios/*.json`), and
//! `JsbsimPlant.fmu` (Python, `fmus/jsbsim-plant/build.py`) when `.venv` exists. The
//! model descriptions come from the variable declarations in the library, and are checked against
//! the copies kept in `modelDescription/<id>.xml` (FMI 2.0) and `modelDescription/fmi3/<id>.xml`
//! (FMI 3.0); `--update-model-descriptions` rewrites them.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use clap::Parser;

use fmu_build::parameter_set::project_systems;
use fmu_build::readme::readme_with_variable_table;
use fmu_build::ssp;
use uav_track_fmu::fmi2::model_description::{
    documentation_html, model_description, variable_table_markdown,
};
use uav_track_fmu::fmi3;
use uav_track_fmu::fmu::Model;
use uav_track_fmu::models::{
    TrackingControllerFmu, TrajectoryGeneratorFmu, UavPlant6DofFmu, UavPlantFmu,
};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// One FMU: its model type's artifacts and the cargo package that builds its library.
#[derive(Clone)]
struct FmuSpec {
    identifier: &'static str,
    package: &'static str,
    library: &'static str,
    model_description: String,
    documentation: String,
    variable_table: String,
    fmi3_description: fn() -> String,
    fmi3_documentation: fn() -> String,
}

fn spec<M: Model>(package: &'static str, library: &'static str) -> FmuSpec {
    FmuSpec {
        identifier: M::MODEL_IDENTIFIER,
        package,
        library,
        model_description: model_description::<M>(),
        documentation: documentation_html::<M>(),
        variable_table: variable_table_markdown::<M>(),
        fmi3_description: fmi3::model_description::model_description::<M>,
        fmi3_documentation: fmi3::model_description::documentation_html::<M>,
    }
}

fn fmus() -> Vec<FmuSpec> {
    vec![
        spec::<UavPlantFmu>("uav-plant-fmu", "uav_plant"),
        spec::<UavPlant6DofFmu>("uav-plant-6dof-fmu", "uav_plant_6dof"),
        spec::<TrackingControllerFmu>("tracking-controller-fmu", "tracking_controller"),
        spec::<TrajectoryGeneratorFmu>("trajectory-generator-fmu", "trajectory_generator"),
    ]
}

/// FMI 2.0 platform folder and shared-library naming of the machine we build on.
fn platform() -> (&'static str, &'static str, &'static str) {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => ("linux64", "lib", "so"),
        ("linux", _) => ("linux32", "lib", "so"),
        ("macos", _) => ("darwin64", "lib", "dylib"),
        ("windows", "x86_64") => ("win64", "", "dll"),
        _ => ("win32", "", "dll"),
    }
}

/// The packaging step: builds the FMU libraries and writes the `.fmu` and `.ssp` archives.
#[derive(Parser)]
#[command(name = "fmu-build", about, long_about = None)]
struct Options {
    /// cargo profile the FMU libraries are built with (by default this binary's)
    #[arg(long, value_name = "release|dev", default_value = default_profile())]
    profile: String,
    /// folder of the .fmu files (default: target/fmu), the .ssp files in DIR/ssp
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// package the libraries already built, without running cargo build
    #[arg(long)]
    skip_build: bool,
    /// rewrite the kept model descriptions and docs/variables.md tables
    #[arg(long = "update-model-descriptions")]
    update_descriptions: bool,
}

fn default_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "dev"
    } else {
        "release"
    }
}

/// The options, or the process ended: `--help` printed (exit 0), or a bad argument as one line
/// on stderr (exit 2).
fn parse_args() -> Options {
    Options::try_parse().unwrap_or_else(|e| {
        if !e.use_stderr() {
            let _ = e.print();
            std::process::exit(0);
        }
        let text = e.to_string();
        let first = text.lines().next().unwrap_or_default();
        eprintln!(
            "fmu-build: {} (see --help)",
            first.strip_prefix("error: ").unwrap_or(first)
        );
        std::process::exit(2);
    })
}

/// Where the workspace and its target folder are, found at run time (never compiled in: a copy
/// of the tree must package its own libraries into its own `target/fmu`).
struct Workspace {
    root: PathBuf,
    target: PathBuf,
}

/// The workspace of the manifest `cargo run` names in `CARGO_MANIFEST_DIR` (set at run time for
/// the binary it runs), else the one containing the current directory; asks `cargo metadata`,
/// which applies `CARGO_TARGET_DIR` and the cargo configuration.
fn workspace() -> Result<Workspace, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    command.args(["metadata", "--format-version", "1", "--no-deps"]);
    if let Some(dir) = std::env::var_os("CARGO_MANIFEST_DIR") {
        command
            .arg("--manifest-path")
            .arg(Path::new(&dir).join("Cargo.toml"));
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "cargo metadata failed (run fmu-build inside the uav-track-fmu workspace): {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout)
        .map_err(|e| format!("cannot read cargo metadata: {e}"))?;
    let path = |key: &str| {
        metadata[key]
            .as_str()
            .map(PathBuf::from)
            .ok_or_else(|| format!("cargo metadata gave no {key}"))
    };
    let root = path("workspace_root")?;
    let ours = metadata["packages"]
        .as_array()
        .is_some_and(|p| p.iter().any(|p| p["name"] == "uav-track-fmu"));
    if !ours {
        return Err(format!(
            "{} is not the uav-track-fmu workspace; run fmu-build inside it",
            root.display()
        ));
    }
    Ok(Workspace {
        root,
        target: path("target_directory")?,
    })
}

fn build_libraries(root: &Path, profile: &str, specs: &[FmuSpec]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(["build", "--profile", profile]);
    for s in specs {
        command.args(["-p", s.package]);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    status
        .success()
        .then_some(())
        .ok_or_else(|| format!("cargo build failed ({status})"))
}

/// FMI 3.0 platform folder (architecture-os) of the machine we build on.
fn fmi3_platform() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => "x86_64-linux",
        ("linux", "aarch64") => "aarch64-linux",
        ("linux", _) => "x86-linux",
        ("macos", "aarch64") => "aarch64-darwin",
        ("macos", _) => "x86_64-darwin",
        ("windows", "x86_64") => "x86_64-windows",
        _ => "x86-windows",
    }
}

fn write_fmu(
    path: &Path,
    spec: &FmuSpec,
    library: &Path,
    resources: &[(String, Vec<u8>)],
) -> Result<(), String> {
    write_fmu_for(path, spec, library, platform().0, resources)
}

/// The files an FMU ships in its `resources/` folder: every file below
/// `fmus/<crate>/resources/` (the FMU's crate folder), by its path relative to that folder,
/// sorted (the same tree gives the same archive). TrackingController ships its sample waypoint
/// file there; a user's own waypoint files go beside it.
fn resources_of(root: &Path, spec: &FmuSpec) -> Result<Vec<(String, Vec<u8>)>, String> {
    let crate_dir = spec.package.strip_suffix("-fmu").unwrap_or(spec.package);
    let dir = root.join("fmus").join(crate_dir).join("resources");
    let mut files = Vec::new();
    let mut pending = vec![dir.clone()];
    while let Some(folder) = pending.pop() {
        let Ok(entries) = fs::read_dir(&folder) else {
            continue; // no resources folder: an FMU without resources
        };
        for entry in entries {
            let path = entry
                .map_err(|e| format!("cannot list {}: {e}", folder.display()))?
                .path();
            if path.is_dir() {
                pending.push(path);
                continue;
            }
            let relative = path
                .strip_prefix(&dir)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            let name: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            let bytes =
                fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            files.push((format!("resources/{}", name.join("/")), bytes));
        }
    }
    files.sort();
    Ok(files)
}

fn write_fmu_for(
    path: &Path,
    spec: &FmuSpec,
    library: &Path,
    folder: &str,
    resources: &[(String, Vec<u8>)],
) -> Result<(), String> {
    let (_, _, extension) = platform();
    let binary =
        fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    let file =
        fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let text = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let entries: [(String, &[u8], SimpleFileOptions); 3] = [
        (
            "modelDescription.xml".into(),
            spec.model_description.as_bytes(),
            text,
        ),
        (
            format!("binaries/{folder}/{}.{extension}", spec.identifier),
            &binary,
            text.unix_permissions(0o755),
        ),
        (
            "documentation/index.html".into(),
            spec.documentation.as_bytes(),
            text,
        ),
    ];
    let resources = resources
        .iter()
        .map(|(name, bytes)| (name.clone(), bytes.as_slice(), text));
    for (name, bytes, options) in entries.into_iter().chain(resources) {
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
    Ok(())
}

/// The kept model descriptions of one FMU: FMI 2.0 in `modelDescription/`, FMI 3.0 in
/// `modelDescription/fmi3/`.
fn kept_paths(root: &Path, identifier: &str) -> [PathBuf; 2] {
    let dir = root.join("modelDescription");
    let file = format!("{identifier}.xml");
    [dir.join(&file), dir.join("fmi3").join(&file)]
}

/// Compares (or rewrites) the generated interface documents kept in the repository — the
/// FMI 2.0 and FMI 3.0 copies in `modelDescription/` and the variable table in
/// `docs/variables.md`;
/// returns whether all were current.
fn check_kept_description(root: &Path, spec: &FmuSpec, update: bool) -> Result<bool, String> {
    let [kept, kept_fmi3] = kept_paths(root, spec.identifier);
    let readme = root.join("docs").join("variables.md");
    let readme_text = fs::read_to_string(&readme).unwrap_or_default();
    let readme_new =
        readme_with_variable_table(&readme_text, spec.identifier, &spec.variable_table);
    let mut current = true;
    for (path, old, new) in [
        (
            &kept,
            fs::read_to_string(&kept).unwrap_or_default(),
            spec.model_description.clone(),
        ),
        (
            &kept_fmi3,
            fs::read_to_string(&kept_fmi3).unwrap_or_default(),
            (spec.fmi3_description)(),
        ),
        (&readme, readme_text, readme_new),
    ] {
        if old == new {
            continue;
        }
        if update {
            if let Some(dir) = path.parent() {
                fs::create_dir_all(dir)
                    .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
            fs::write(path, new).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            println!("updated {}", path.display());
        } else {
            current = false;
        }
    }
    Ok(current)
}

fn run() -> Result<(), String> {
    let options = parse_args();
    let Workspace { root, target } = workspace()?;
    let specs = fmus();
    if !options.skip_build {
        build_libraries(&root, &options.profile, &specs)?;
    }
    let profile_dir = if options.profile == "dev" {
        "debug"
    } else {
        options.profile.as_str()
    };
    let out = options.out.clone().unwrap_or_else(|| target.join("fmu"));
    fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let (_, prefix, extension) = platform();
    for spec in &specs {
        if !check_kept_description(&root, spec, options.update_descriptions)? {
            eprintln!(
                "warning: modelDescription/{id}.xml, modelDescription/fmi3/{id}.xml or its docs/variables.md \
                 table is stale; the FMUs get the descriptions generated from the code. Run \
                 `cargo run -p fmu-build -- --update-model-descriptions`.",
                id = spec.identifier
            );
        }
        let library = target
            .join(profile_dir)
            .join(format!("{prefix}{}.{extension}", spec.library));
        let path = out.join(format!("{}.fmu", spec.identifier));
        write_fmu(&path, spec, &library, &resources_of(&root, spec)?)?;
        println!("wrote {}", path.display());
    }
    // FMI 3.0 Co-Simulation: the same libraries (they export both symbol sets), the FMI 3.0
    // model description, `binaries/x86_64-linux/` as FMI 3.0 names the platform.
    let fmi3_dir = out.join("fmi3");
    fs::create_dir_all(&fmi3_dir)
        .map_err(|e| format!("cannot create {}: {e}", fmi3_dir.display()))?;
    for spec in &specs {
        let library = target
            .join(profile_dir)
            .join(format!("{prefix}{}.{extension}", spec.library));
        let path = fmi3_dir.join(format!("{}.fmu", spec.identifier));
        let fmi3 = FmuSpec {
            model_description: (spec.fmi3_description)(),
            documentation: (spec.fmi3_documentation)(),
            ..spec.clone()
        };
        write_fmu_for(
            &path,
            &fmi3,
            &library,
            fmi3_platform(),
            &resources_of(&root, spec)?,
        )?;
        println!("wrote {}", path.display());
    }
    // The closed loop as SSP, with the FMUs just written inside (`--out DIR`: DIR/ssp).
    let ssp_dir = options
        .out
        .as_ref()
        .map(|o| o.join("ssp"))
        .unwrap_or_else(|| target.join("ssp"));
    for system in project_systems(&root)? {
        let path = ssp_dir.join(format!("{}.ssp", system.name));
        write_ssp(&path, &system, &out)?;
        println!("wrote {}", path.display());
    }
    build_jsbsim_plant(&root, &out)
}

/// `JsbsimPlant.fmu` is Python (PythonFMU, FMI 2.0 only): `fmus/jsbsim-plant/build.py` packs it
/// with the project's `.venv` (made by `scripts/python-env.sh`, which installs jsbsim); a tree
/// without `.venv` gets the Rust FMUs only, and says so.
fn build_jsbsim_plant(root: &Path, out: &Path) -> Result<(), String> {
    let python = root.join(".venv").join("bin").join("python");
    if !python.is_file() {
        println!(
            "skipped JsbsimPlant.fmu: no {} (run scripts/python-env.sh)",
            python.display()
        );
        return Ok(());
    }
    let script = root.join("fmus").join("jsbsim-plant").join("build.py");
    let status = Command::new(&python)
        .arg(&script)
        .arg("--out")
        .arg(out)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !status.success() {
        return Err(format!("{} failed ({status})", script.display()));
    }
    Ok(())
}

/// `system` as an SSP archive: its documents, and each component's `.fmu` from `fmu_dir`.
fn write_ssp(path: &Path, system: &ssp::SystemStructure, fmu_dir: &Path) -> Result<(), String> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let file =
        fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let deflated = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, text) in system.documents()? {
        zip.start_file(name.as_str(), deflated)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(text.as_bytes())
            .map_err(|e| format!("{name}: {e}"))?;
    }
    for c in &system.components {
        let file_name = Path::new(&c.source).file_name().unwrap_or_default();
        let fmu = fmu_dir.join(file_name);
        let bytes = fs::read(&fmu).map_err(|e| format!("cannot read {}: {e}", fmu.display()))?;
        // An FMU is already a zip: stored, not compressed again.
        zip.start_file(c.source.as_str(), SimpleFileOptions::default())
            .map_err(|e| format!("{}: {e}", c.source))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("{}: {e}", c.source))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
