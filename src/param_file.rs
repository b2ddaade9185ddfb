//! Files that parameters name, read as untrusted input.
//!
//! A parameter such as `trajectory.file` is a path typed by a person, built by a script or
//! passed on by a planner: it may name `/dev/zero` (endless), `/dev/urandom`, a FIFO nobody
//! writes (a plain `open` blocks for ever), a socket, a directory or a file of gigabytes. Every
//! file a parameter names is read here, and only here, so each of them gets the same bounds:
//!
//! - only a regular file is read; anything else is refused naming the parameter and what the
//!   path is (a character device, a FIFO, …), before and again after opening;
//! - it is opened with `O_NONBLOCK` (and `O_NOCTTY`), so that even a FIFO swapped in between the
//!   check and the open cannot hang the caller; the type is then checked on the opened
//!   descriptor, which is what is read;
//! - its size is checked against a limit before reading ([`MAX_PARAMETER_FILE_BYTES`] unless
//!   the caller gives a smaller one), and the read itself goes through `take(limit + 1)`, so a
//!   file that grows while it is read is still bounded;
//! - relative names are looked up in the FMU's `resources/` folder (`fmuResourceLocation`)
//!   first, then in the working directory, by [`resolve`]; whichever is found is read as above.

use crate::invalid::Invalid;
use std::fs::{File, Metadata, OpenOptions};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest file any parameter may name, bytes (1 MiB). A waypoint file at its row limit
/// (5000 rows of four numbers) is under 0.5 MB; the limit keeps a wrong path from filling memory.
pub const MAX_PARAMETER_FILE_BYTES: u64 = 1 << 20;

/// The folder a `fmuResourceLocation` URI names: `file:///abs/path`, `file://localhost/abs`,
/// `file:/abs` (percent-escapes decoded; a Windows drive keeps its letter), or a plain absolute
/// path as some masters pass. Anything else (another scheme, a relative path, escapes that do
/// not decode to UTF-8) gives None.
pub fn resource_folder(location: &str) -> Option<PathBuf> {
    let rest = if let Some(r) = location.strip_prefix("file://") {
        // An authority: empty or "localhost"; any other host is not a local file.
        let slash = r.find('/')?;
        match &r[..slash] {
            "" | "localhost" => &r[slash..],
            _ => return None,
        }
    } else if let Some(r) = location.strip_prefix("file:") {
        r
    } else if location.starts_with('/') {
        return Some(PathBuf::from(location));
    } else {
        return None;
    };
    let decoded = percent_decode(rest)?;
    // "/C:/x" is the path "C:/x" on Windows.
    let b = decoded.as_bytes();
    let path = if cfg!(windows) && b.len() >= 3 && b[0] == b'/' && b[2] == b':' {
        decoded[1..].to_string()
    } else {
        decoded
    };
    path.starts_with('/')
        .then(|| PathBuf::from(&path))
        .or_else(|| cfg!(windows).then(|| PathBuf::from(&path)))
}

/// `%XX` escapes decoded (RFC 3986); None for a malformed escape or a result that is not UTF-8.
pub fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Where the file `name` that `parameter` gives is: a `file:` URI names its file; an absolute
/// path is taken as it is; a relative path is looked up in `resources` (the FMU's `resources/`
/// folder) first, then in the working directory. Nothing is opened here (`exists` is a `stat`,
/// which does not block on a FIFO).
pub fn resolve<F: Copy>(
    parameter: F,
    name: &str,
    resources: Option<&Path>,
) -> Result<PathBuf, Invalid<F>> {
    if name.trim().is_empty() {
        return Err(Invalid::new(parameter, " is empty: it must name a file"));
    }
    if name.starts_with("file:") {
        return resource_folder(name).ok_or_else(|| {
            Invalid::new(
                parameter,
                format!(" {name:?} is not a local file URI (file:///path)"),
            )
        });
    }
    let path = Path::new(name);
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    let mut looked = Vec::new();
    if let Some(dir) = resources {
        let candidate = dir.join(path);
        if candidate.exists() {
            return Ok(candidate);
        }
        looked.push(candidate.display().to_string());
    }
    let cwd = std::env::current_dir()
        .map_err(|e| Invalid::new(parameter, format!(" {name:?}: no working directory: {e}")))?;
    let candidate = cwd.join(path);
    if candidate.exists() {
        return Ok(candidate);
    }
    looked.push(candidate.display().to_string());
    Err(Invalid::new(
        parameter,
        format!(" {name:?} not found: looked for {}", looked.join(" and ")),
    ))
}

/// What a path that is not a regular file is, for messages ("a character device"); None for a
/// regular file.
fn not_regular(meta: &Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return Some("a character device");
        }
        if t.is_block_device() {
            return Some("a block device");
        }
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

fn refuse_kind<F: Copy>(
    parameter: F,
    shown: &std::path::Display,
    meta: &Metadata,
) -> Result<(), Invalid<F>> {
    match not_regular(meta) {
        None => Ok(()),
        Some(what) => Err(Invalid::new(
            parameter,
            format!(" {shown}: is {what}, not a regular file; only regular files are read"),
        )),
    }
}

fn open_error<F: Copy>(parameter: F, shown: &std::path::Display, e: std::io::Error) -> Invalid<F> {
    match e.kind() {
        std::io::ErrorKind::NotFound => Invalid::new(parameter, format!(" {shown}: not found")),
        _ => Invalid::new(parameter, format!(" {shown}: cannot be read: {e}")),
    }
}

/// Opens `path` for reading without blocking (a FIFO or a terminal cannot hold the caller).
fn open_nonblocking(path: &Path) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    options.open(path)
}

/// At most `limit` bytes of `reader`; more than that is refused (read through
/// `take(limit + 1)`, so an endless or growing source stops one byte past the limit).
pub fn read_capped<F: Copy>(
    reader: impl Read,
    limit: u64,
    parameter: F,
    shown: &str,
) -> Result<Vec<u8>, Invalid<F>> {
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Invalid::new(parameter, format!(" {shown}: cannot be read: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(Invalid::new(
            parameter,
            format!(
                " {shown}: grew past the {} limit while it was read",
                limit_text(limit)
            ),
        ));
    }
    Ok(bytes)
}

/// "1048576 bytes (1 MiB)".
fn limit_text(limit: u64) -> String {
    if limit >= 1 << 20 && limit.is_multiple_of(1 << 20) {
        format!("{limit}-byte ({} MiB)", limit >> 20)
    } else {
        format!("{limit}-byte")
    }
}

/// The bytes of the regular file at `path`, which `parameter` named, at most `limit` bytes
/// (see the module's documentation for every bound).
pub fn read_bounded<F: Copy>(parameter: F, path: &Path, limit: u64) -> Result<Vec<u8>, Invalid<F>> {
    let shown = path.display();
    // stat first: a socket cannot even be opened, and nothing else need be.
    let meta = std::fs::metadata(path).map_err(|e| open_error(parameter, &shown, e))?;
    refuse_kind(parameter, &shown, &meta)?;
    let file = open_nonblocking(path).map_err(|e| open_error(parameter, &shown, e))?;
    // Then what was opened: the path may have been replaced in between.
    let meta = file
        .metadata()
        .map_err(|e| open_error(parameter, &shown, e))?;
    refuse_kind(parameter, &shown, &meta)?;
    if meta.len() > limit {
        return Err(Invalid::new(
            parameter,
            format!(
                " {shown}: {} bytes is larger than the {} limit for a file a parameter names",
                meta.len(),
                limit_text(limit)
            ),
        ));
    }
    read_capped(file, limit, parameter, &shown.to_string())
}

/// [`read_bounded`], as UTF-8 text (a byte-order mark is left for the parser).
pub fn read_text<F: Copy>(parameter: F, path: &Path, limit: u64) -> Result<String, Invalid<F>> {
    let bytes = read_bounded(parameter, path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        Invalid::new(
            parameter,
            format!(
                " {}: unreadable: not UTF-8 text (byte {})",
                path.display(),
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("param-file-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn an_endless_source_stops_one_byte_past_the_limit() {
        // std::io::repeat never ends, like /dev/zero or a file growing under us.
        let e = read_capped(std::io::repeat(b'1'), 1000, "p.file", "src")
            .unwrap_err()
            .named(|f| f);
        assert!(e.contains("grew past the 1000-byte limit"), "{e}");
        let ok = read_capped(&b"abc"[..], 3, "p.file", "src").unwrap();
        assert_eq!(ok, b"abc");
        assert!(read_capped(&b"abcd"[..], 3, "p.file", "src").is_err());
    }

    #[test]
    fn only_regular_files_within_the_limit_are_read() {
        let d = temp_dir("kinds");
        let good = d.join("good.csv");
        std::fs::write(&good, b"hello").unwrap();
        assert_eq!(read_bounded("p.file", &good, 5).unwrap(), b"hello");
        let e = read_bounded("p.file", &good, 4).unwrap_err().named(|f| f);
        assert!(
            e.starts_with("p.file ") && e.contains("5 bytes is larger than the 4-byte limit"),
            "{e}"
        );
        let e = read_bounded("p.file", &d, 100).unwrap_err().named(|f| f);
        assert!(e.contains("is a directory, not a regular file"), "{e}");
        let e = read_bounded("p.file", &d.join("missing"), 100)
            .unwrap_err()
            .named(|f| f);
        assert!(e.ends_with(": not found"), "{e}");
        let big = d.join("big");
        File::create(&big)
            .unwrap()
            .set_len(MAX_PARAMETER_FILE_BYTES + 1)
            .unwrap();
        let e = read_bounded("p.file", &big, MAX_PARAMETER_FILE_BYTES)
            .unwrap_err()
            .named(|f| f);
        assert!(
            e.contains("1048577 bytes is larger than the 1048576-byte (1 MiB) limit"),
            "{e}"
        );
        #[cfg(unix)]
        {
            let e = read_bounded("p.file", Path::new("/dev/zero"), 100)
                .unwrap_err()
                .named(|f| f);
            assert!(e.contains("/dev/zero: is a character device"), "{e}");
            let fifo = d.join("fifo");
            let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
            assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
            // Nobody writes it: refused at once, never opened for a blocking read.
            let e = read_bounded("p.file", &fifo, 100).unwrap_err().named(|f| f);
            assert!(e.contains("is a FIFO (named pipe)"), "{e}");
            // Opening it as read_bounded would (if the stat had been raced) does not block.
            let f = open_nonblocking(&fifo).unwrap();
            assert!(not_regular(&f.metadata().unwrap()).is_some());
            let socket = d.join("sock");
            let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
            let e = read_bounded("p.file", &socket, 100)
                .unwrap_err()
                .named(|f| f);
            assert!(e.contains("is a socket"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn names_are_looked_up_in_resources_then_the_working_directory() {
        let d = temp_dir("resolve");
        std::fs::write(d.join("a.csv"), b"x").unwrap();
        assert_eq!(
            resolve("p.file", "a.csv", Some(&d)).unwrap(),
            d.join("a.csv")
        );
        let e = resolve("p.file", "b.csv", Some(&d))
            .unwrap_err()
            .named(|f| f);
        assert!(
            e.starts_with("p.file \"b.csv\" not found: looked for"),
            "{e}"
        );
        assert!(resolve("p.file", " ", None)
            .unwrap_err()
            .named(|f| f)
            .contains("p.file is empty"));
        assert!(resolve("p.file", "http://x/y", None).is_err());
        let _ = std::fs::remove_dir_all(&d);
    }
}
