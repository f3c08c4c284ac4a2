//! MCAP recorder: Foxglove-readable logs written on a background thread ([`super::mcap_writer`]
//! says what the file holds).
//!
//! The file is written as a hidden temporary `.<name>.<pid>.vesselsim-tmp` beside the target
//! and linked into place by [`McapRecorder::finish`] without ever replacing a file that appeared
//! meanwhile (unless overwriting was asked for). [`McapRecorder::finish_stopped`] finalises an
//! interrupted run with a `vesselsim.stopped` metadata record; dropping an unfinished recorder
//! deletes the temporary file; a killed run's temporary is removed by the next run writing
//! the same target.

use super::mcap_writer::{io_err, write_loop, Job, LogWriter};
use super::options::RecordOptions;
use super::{Recorder, Snapshot};
use crate::error::{CoreError, CoreResult};
use crate::vessel::VesselInfo;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// What a log says about its run (stored as MCAP metadata `vesselsim`).
#[derive(Clone, Debug, Default)]
pub struct RecordMeta {
    /// The scenario (TOML text, or a description of an API-built fleet).
    pub scenario: String,
    /// Seed of the per-vessel RNG streams.
    pub seed: u64,
    /// vesselsim version.
    pub version: String,
    /// Further key/value pairs (dt, integrator, …).
    pub extra: BTreeMap<String, String>,
}

/// One group of vessels of one model in a log (a `[[fleet]]` entry of a scenario), and which of
/// its vessels are recorded.
#[derive(Clone, Debug)]
pub struct RecordGroup {
    /// Topic prefix, e.g. `mariner`.
    pub name: String,
    /// The model's self-description (state and input names).
    pub info: VesselInfo,
    /// The fleet's rows (positions in the built fleet) recorded, ascending.
    pub rows: Vec<usize>,
    /// Topic label of each recorded row: its topics are `/<name>/vessel_<label>/…` (the vessel's
    /// index in its scenario group, so a rerun of vessel 4711 logs `vessel_4711`).
    pub labels: Vec<usize>,
}

impl RecordGroup {
    /// Record all `n` vessels of a fleet, labelled 0..n.
    pub fn all(name: impl Into<String>, info: VesselInfo, n: usize) -> Self {
        RecordGroup { name: name.into(), info, rows: (0..n).collect(), labels: (0..n).collect() }
    }
}

/// Suffix of a recorder's temporary files.
pub const TEMP_SUFFIX: &str = ".vesselsim-tmp";

/// The temporary file of `path` for process `pid`: `.<name>.<pid>.vesselsim-tmp`, the name cut
/// (at a character boundary) so that it stays within 255 bytes.
fn temporary_of(path: &Path, pid: u32) -> CoreResult<PathBuf> {
    let name = path.file_name().ok_or_else(|| io_err(format!("output path {}", path.display()), "has no file name"))?;
    let name = name.to_string_lossy();
    let tail = format!(".{pid}{TEMP_SUFFIX}");
    let mut cut = name.len().min(255 - 1 - tail.len());
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    Ok(path.with_file_name(format!(".{}{tail}", &name[..cut])))
}

/// Remove temporary files of `path` left by processes that no longer run (Linux: no
/// `/proc/<pid>`); returns the ones removed.
fn remove_stale_temporaries(path: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    if !Path::new("/proc/self").exists() {
        return removed;
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let Ok(entries) = std::fs::read_dir(&dir) else { return removed };
    for e in entries.flatten() {
        let f = e.file_name().to_string_lossy().to_string();
        let Some(stem) = f.strip_suffix(TEMP_SUFFIX) else { continue };
        let Some((_, pid)) = stem.rsplit_once('.') else { continue };
        let Ok(pid) = pid.parse::<u32>() else { continue };
        let ours = temporary_of(path, pid).ok().and_then(|p| p.file_name().map(|n| n.to_string_lossy() == f));
        if ours == Some(true)
            && pid != std::process::id()
            && !Path::new(&format!("/proc/{pid}")).exists()
            && std::fs::remove_file(e.path()).is_ok()
        {
            removed.push(e.path());
        }
    }
    removed
}

/// Writes snapshots to an MCAP file on a background thread.
pub struct McapRecorder {
    sender: Option<SyncSender<Job>>,
    worker: Option<JoinHandle<CoreResult<u64>>>,
    tmp_path: PathBuf,
    path: PathBuf,
    overwrite: bool,
    finished: bool,
    rows: Vec<Vec<usize>>,
    stale: Vec<PathBuf>,
}

impl McapRecorder {
    /// Create a recorder for the vessel `groups`, writing `opts`' topics to `path`.
    ///
    /// Errors with [`CoreError::OutputExists`] if `path` exists and `overwrite` is false.
    pub fn create(
        path: &Path,
        groups: &[RecordGroup],
        meta: &RecordMeta,
        opts: &RecordOptions,
        overwrite: bool,
    ) -> CoreResult<Self> {
        let opts = opts.clone().validated()?;
        if path.exists() && !overwrite {
            return Err(CoreError::OutputExists { path: path.display().to_string() });
        }
        for g in groups {
            if g.rows.len() != g.labels.len() {
                return Err(io_err("MCAP recorder", format!("group {}: rows and labels differ in length", g.name)));
            }
        }
        let stale = remove_stale_temporaries(path);
        let tmp_path = temporary_of(path, std::process::id())?;
        let file = File::create(&tmp_path).map_err(|e| io_err(format!("creating {}", tmp_path.display()), e))?;
        let wopts = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(opts.compression_level)
            .profile("")
            .library(format!("vesselsim {}", meta.version));
        let setup = || -> CoreResult<LogWriter> {
            let mut w = wopts.create(BufWriter::new(file)).map_err(|e| io_err("starting the MCAP file", e))?;
            let mut md = BTreeMap::new();
            md.insert("scenario".to_string(), meta.scenario.clone());
            md.insert("seed".to_string(), meta.seed.to_string());
            md.insert("version".to_string(), meta.version.clone());
            let names: Vec<String> =
                groups.iter().map(|g| format!("{}:{}x{}", g.name, g.info.name, g.rows.len())).collect();
            md.insert("groups".to_string(), names.join(","));
            md.insert("start_time_ns".to_string(), opts.start_time_ns.to_string());
            md.insert("origin".to_string(), format!("{},{}", opts.origin.lat_deg, opts.origin.lon_deg));
            for (k, v) in &meta.extra {
                md.insert(k.clone(), v.clone());
            }
            w.write_metadata(&mcap::records::Metadata { name: "vesselsim".into(), metadata: md })
                .map_err(|e| io_err("writing MCAP metadata", e))?;
            LogWriter::new(w, groups.to_vec(), opts.clone())
        };
        let log = match setup() {
            Ok(v) => v,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp_path);
                return Err(e);
            }
        };
        let (sender, receiver) = sync_channel::<Job>(16);
        let rows = groups.iter().map(|g| g.rows.clone()).collect();
        let worker = std::thread::Builder::new()
            .name("vesselsim-mcap".into())
            .spawn(move || write_loop(log, receiver))
            .map_err(|e| io_err("starting the MCAP writer thread", e))?;
        Ok(McapRecorder {
            sender: Some(sender),
            worker: Some(worker),
            tmp_path,
            path: path.to_path_buf(),
            overwrite,
            finished: false,
            rows,
            stale,
        })
    }

    /// Temporary files of this target left by killed runs, removed when this one was created.
    pub fn removed_stale(&self) -> &[PathBuf] {
        &self.stale
    }

    /// Finalise the log of a run that stopped early: a `vesselsim.stopped` metadata record
    /// (`t` (s), `step`, `reason`), then as [`McapRecorder::finish`].
    pub fn finish_stopped(self, t: f64, step: u64, reason: &str) -> CoreResult<u64> {
        let mut md = BTreeMap::new();
        md.insert("t".to_string(), t.to_string());
        md.insert("step".to_string(), step.to_string());
        md.insert("reason".to_string(), reason.to_string());
        if let Some(s) = &self.sender {
            let _ = s.send(Job::Stopped(md));
        }
        self.finish()
    }

    /// Flush, close and rename the file into place. Returns the number of messages written.
    pub fn finish(mut self) -> CoreResult<u64> {
        self.sender.take();
        let result = match self.worker.take() {
            Some(h) => h.join().map_err(|_| io_err("MCAP writer thread", "panicked"))?,
            None => Err(io_err("MCAP writer", "already finished")),
        };
        let count = match result {
            Ok(c) => c,
            Err(e) => {
                let _ = std::fs::remove_file(&self.tmp_path);
                self.finished = true;
                return Err(e);
            }
        };
        let placed = if self.overwrite {
            std::fs::rename(&self.tmp_path, &self.path)
        } else {
            // a hard link never replaces an existing file: two runs finishing together cannot
            // overwrite each other
            std::fs::hard_link(&self.tmp_path, &self.path).and_then(|_| std::fs::remove_file(&self.tmp_path))
        };
        self.finished = true;
        if let Err(e) = placed {
            let _ = std::fs::remove_file(&self.tmp_path);
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                return Err(CoreError::OutputExists { path: self.path.display().to_string() });
            }
            return Err(io_err(format!("moving {} to {}", self.tmp_path.display(), self.path.display()), e));
        }
        Ok(count)
    }

    /// Path of the temporary file being written.
    pub fn temporary_path(&self) -> &Path {
        &self.tmp_path
    }
}

impl Recorder for McapRecorder {
    fn rows(&self, group: usize) -> Option<&[usize]> {
        self.rows.get(group).map(|r| r.as_slice())
    }

    fn record(&mut self, group: usize, snapshot: &Snapshot) -> CoreResult<()> {
        match &self.sender {
            Some(s) => s.send(Job::Snapshot(group, snapshot.clone())).map_err(|_| {
                // the writer thread stopped: report its error
                match self.worker.take().map(|h| h.join()) {
                    Some(Ok(Err(e))) => e,
                    _ => io_err("MCAP writer thread", "stopped"),
                }
            }),
            None => Err(io_err("MCAP recorder", "already finished")),
        }
    }
}

impl Drop for McapRecorder {
    fn drop(&mut self) {
        if !self.finished {
            self.sender.take();
            if let Some(h) = self.worker.take() {
                let _ = h.join();
            }
            let _ = std::fs::remove_file(&self.tmp_path);
        }
    }
}
