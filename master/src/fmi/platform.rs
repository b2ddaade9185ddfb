//! Where an FMU's binary is and what it needs: the platform folder and library suffix,
//! libpython for a PythonFMU, the `file://` URI of its resources.

use std::path::Path;

use crate::description::Version;

/// The platform folder of `binaries/` and the library suffix.
pub(super) fn platform(version: Version) -> (&'static str, &'static str) {
    let (fmi2, fmi3) = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        ("linux64", "x86_64-linux")
    } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
        ("linux64", "aarch64-linux")
    } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
        ("darwin64", "aarch64-darwin")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "x86_64-darwin")
    } else if cfg!(target_os = "windows") {
        ("win64", "x86_64-windows")
    } else {
        ("unknown", "unknown")
    };
    let suffix = if cfg!(target_os = "windows") {
        ".dll"
    } else if cfg!(target_os = "macos") {
        ".dylib"
    } else {
        ".so"
    };
    (if version == Version::Fmi2 { fmi2 } else { fmi3 }, suffix)
}

/// A PythonFMU binary runs Python but does not link libpython: it expects a Python process.
/// Here the interpreter's library is loaded once, with its symbols global, from
/// `$UAV_TRACK_MASTER_LIBPYTHON` (uav_track.native_master sets it to its own interpreter's
/// library, and `PYTHONPATH` to its `sys.path`); the FMU initializes the interpreter itself.
pub(super) fn load_python() -> Result<(), String> {
    static LOADED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = std::env::var_os("UAV_TRACK_MASTER_LIBPYTHON").ok_or(
                "a PythonFMU FMU needs libpython: set UAV_TRACK_MASTER_LIBPYTHON to its path \
                 (uav_track.native_master does)",
            )?;
            #[cfg(unix)]
            {
                use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
                // SAFETY: loading the Python library runs no FMU code; it stays loaded.
                let library = unsafe { Library::open(Some(&path), RTLD_NOW | RTLD_GLOBAL) }
                    .map_err(|e| {
                        format!("cannot load libpython {}: {e}", path.to_string_lossy())
                    })?;
                std::mem::forget(library);
                Ok(())
            }
            #[cfg(not(unix))]
            {
                let _ = path;
                Err("PythonFMU FMUs are run by this master on Unix only".to_string())
            }
        })
        .clone()
}

/// `file://` URI of a folder, percent-encoded as Python's `pathlib.Path.as_uri` does.
pub fn file_uri(path: &Path) -> String {
    let mut out = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}
