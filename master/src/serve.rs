//! Flights on request: one JSON object per line in, one per line out.
//!
//! Request: `{"plant": PATH, "controller": PATH, "run": RUN, "series": false}`, where a PATH is
//! an extracted FMU folder or a `.fmu` archive (extracted once, removed at exit) and RUN is what
//! campaign.py gives `campaign_run.fly` (`run`, `scenario`, `name_map`, `plant`, `controller`).
//! Answer: `{"row": ROW, "cpu": SECONDS, "flew": BOOL}` (plus `"series"` when asked), ROW with
//! the keys of campaign_run.fly's result, `flew` whether the co-simulation ran to its end; `{"error": TEXT}` for a line that is not a request.
//!
//! The instance pair of each (plant, controller) is kept between flights and reset, as a
//! campaign worker keeps its pair; after a failed flight it is freed and the next flight
//! instantiates again. An FMU that crashes takes this process with it, not the caller.

use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::{json, Value as Json};

use crate::campaign::{self, Run};
use crate::flight::Pair;
use crate::fmi::Unit;

#[derive(Deserialize)]
struct Request {
    plant: PathBuf,
    controller: PathBuf,
    run: Json,
    #[serde(default)]
    series: bool,
}

/// A `.fmu` archive extracted into a temporary folder, removed when dropped.
struct Extracted(PathBuf);

impl Drop for Extracted {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn extract(archive: &Path, counter: usize) -> Result<Extracted, String> {
    let file = std::fs::File::open(archive)
        .map_err(|e| format!("{}: cannot read: {e}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{}: not an FMU archive: {e}", archive.display()))?;
    let folder =
        std::env::temp_dir().join(format!("uav-track-master-{}-{counter}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    let extracted = Extracted(folder);
    zip.extract(&extracted.0)
        .map_err(|e| format!("{}: cannot extract: {e}", archive.display()))?;
    Ok(extracted)
}

/// CPU time of this process, seconds.
pub fn process_cpu() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec out pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

#[derive(Default)]
pub struct Server {
    pairs: HashMap<(PathBuf, PathBuf), Pair>,
    extracted: HashMap<PathBuf, Extracted>,
}

impl Server {
    fn folder(&mut self, path: &Path) -> Result<PathBuf, String> {
        if path.is_dir() {
            return Ok(path.to_path_buf());
        }
        if !path.exists() {
            return Err(format!(
                "FileNotFoundError: {}: no such file or folder",
                path.display()
            ));
        }
        let n = self.extracted.len();
        if !self.extracted.contains_key(path) {
            let e = extract(path, n)?;
            self.extracted.insert(path.to_path_buf(), e);
        }
        Ok(self.extracted[path].0.clone())
    }

    fn pair(&mut self, plant: &Path, controller: &Path) -> Result<&mut Pair, String> {
        let key = (self.folder(plant)?, self.folder(controller)?);
        if !self.pairs.contains_key(&key) {
            let p = Unit::load(&key.0, "plant")?;
            let c = Unit::load(&key.1, "controller")?;
            self.pairs.insert(key.clone(), Pair::new(p, c));
        }
        Ok(self.pairs.get_mut(&key).expect("inserted above"))
    }

    /// Answers one request line.
    pub fn handle(&mut self, line: &str) -> Json {
        let cpu = process_cpu();
        let request: Request = match serde_json::from_str(line) {
            Ok(r) => r,
            Err(e) => return json!({"error": format!("not a flight request: {e}")}),
        };
        let id = request.run.get("run").cloned().unwrap_or(Json::Null);
        let failed = |message: String| json!({"row": {"run": id, "status": "failed", "message": message, "reference": ""}, "cpu": process_cpu() - cpu});
        let run: Run = match serde_json::from_value(request.run.clone()) {
            Ok(r) => r,
            Err(e) => return failed(format!("ValueError: not a run: {e}")),
        };
        let key = match (
            self.folder(&request.plant),
            self.folder(&request.controller),
        ) {
            (Ok(p), Ok(c)) => (p, c),
            (Err(e), _) | (_, Err(e)) => return failed(e),
        };
        let pair = match self.pair(&request.plant, &request.controller) {
            Ok(p) => p,
            Err(e) => return failed(e),
        };
        let flown = campaign::fly(pair, &run, request.series);
        if flown.drop_pair {
            if let Some(mut p) = self.pairs.remove(&key) {
                p.close();
            }
        }
        let mut answer =
            json!({"row": Json::Object(flown.row), "cpu": process_cpu() - cpu, "flew": flown.flew});
        if let Some(r) = &flown.recorded {
            answer["series"] = campaign::series_json(r);
        }
        answer
    }

    /// Frees every pair (terminating what can be) and removes the extracted archives.
    pub fn close(&mut self) {
        for (_, mut p) in self.pairs.drain() {
            p.close();
        }
        self.extracted.clear();
    }
}

/// Serves requests from stdin until it closes. The answers go to the original stdout; the
/// process's stdout is pointed at stderr first, so that an FMU printing cannot corrupt them.
pub fn serve() -> std::io::Result<()> {
    let mut out: Box<dyn Write> = protocol_output()?;
    let mut server = Server::default();
    let stdin = std::io::stdin();
    for line in stdin.lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let answer = server.handle(&line);
        serde_json::to_writer(&mut out, &answer)?;
        out.write_all(b"\n")?;
        out.flush()?;
    }
    server.close();
    Ok(())
}

#[cfg(unix)]
fn protocol_output() -> std::io::Result<Box<dyn Write>> {
    use std::os::fd::FromRawFd;
    std::io::stdout().flush()?;
    // SAFETY: plain descriptor duplication; the new descriptor is owned by the File.
    unsafe {
        let fd = libc::dup(1);
        if fd < 0 || libc::dup2(2, 1) < 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Box::new(std::io::BufWriter::new(
            std::fs::File::from_raw_fd(fd),
        )))
    }
}

#[cfg(not(unix))]
fn protocol_output() -> std::io::Result<Box<dyn Write>> {
    Ok(Box::new(std::io::stdout()))
}
