//! An output directory: its lock, its manifest (which study, which shard, which format), the
//! resolved study, the checksummed part files (checkpoints) and the final `runs.parquet`.
//!
//! ```text
//! DIR/manifest.json       format, study name and hash, shard, tool version, runs.parquet digest
//! DIR/study.json          the resolved study (model inline), itself a runnable study file
//! DIR/parts/part-NNNNNN-DIGEST.parquet   completed runs, one file per flushed batch
//! DIR/runs.parquet        the final table: one row per run, in expansion order
//! DIR/.lock               held (OS file lock) while a process works on DIR
//! ```
//!
//! Guarantees (docs/reliability.md lists the tests that show them):
//! - nothing is created in a directory that is then refused (another study, another shard,
//!   foreign files, a dangling symbolic link): the checks run before anything is written, and
//!   again under the lock;
//! - a new directory starts atomically enough to resume: the manifest is its first file, so a
//!   kill before it leaves only `.lock` (and perhaps `manifest.json.tmp`), which the next run
//!   recognises as an unfinished start of its own and takes over;
//! - every file is written through a temporary name, `fsync` and a rename
//!   ([`crate::parquet_file::write_durably`]);
//! - a part file's name carries the XXH3-64 digest of its bytes, and the manifest the digest of
//!   `runs.parquet`: a file that does not match is never read as data (a corrupted part is set
//!   aside as `*.corrupt` and its runs computed again; a corrupted `runs.parquet` is refused by
//!   `merge`);
//! - a part holds only a few metadata entries (format, study hash, shard, version), so
//!   checkpoints do not grow with the size of the study; the resolved study is written once, in
//!   `study.json` and in `runs.parquet`.

use std::fs::File;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::parquet_file::{self, TableError};
use crate::shard::Shard;
use crate::sweep::Study;

/// The tool version written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The output format: 2 since part files carry their digest in their name and hold no copy
/// of the study; 3 since results and histories follow one naming scheme
/// (`wheel_0.contact_force_max_n` and `wheel_0.contact_force_n`; wheels, bogies and vehicles
/// counted from 0) and tables carry the `trackdyn.units` map. Directories of another format
/// are refused (by `run` and by `merge`).
pub const FORMAT: u32 = 3;

/// Errors opening an output directory.
#[derive(Debug, thiserror::Error)]
pub enum DirError {
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Writing a file.
    #[error(transparent)]
    Write(#[from] TableError),
    /// The directory holds something else.
    #[error("{0}")]
    Refused(String),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> DirError + '_ {
    move |source| DirError::Io { path: path.to_path_buf(), source }
}

/// What `manifest.json` says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The output format ([`FORMAT`]).
    pub format: u32,
    /// The study's name.
    pub study: String,
    /// The resolved study's hash (16 hex digits).
    pub study_hash: String,
    /// `K/N` for a shard; absent for the whole study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// The trackdyn version that last wrote the directory.
    pub trackdyn_version: String,
    /// XXH3-64 (16 hex digits) of `runs.parquet` once it is written for the current study;
    /// absent while the study is unfinished.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_digest: Option<String>,
}

impl Manifest {
    /// The manifest of `study` (and `shard`), with no table yet.
    pub fn of(study: &Study, shard: Option<Shard>) -> Manifest {
        Manifest {
            format: FORMAT,
            study: study.spec.name.clone(),
            study_hash: study.hash_hex(),
            shard: shard.map(|s| s.to_string()),
            trackdyn_version: VERSION.to_string(),
            table_digest: None,
        }
    }

    /// Read `DIR/manifest.json`, if there is one; one of another format is refused.
    pub fn read(dir: &Path) -> Result<Option<Manifest>, DirError> {
        let p = dir.join("manifest.json");
        if !p.exists() {
            return Ok(None);
        }
        let text = crate::input::read_text(&p, crate::input::MAX_MANIFEST_BYTES).map_err(io(&p))?;
        let not_ours =
            |e: serde_json::Error| DirError::Refused(format!("{}: not a trackdyn manifest: {e}", p.display()));
        let v: serde_json::Value = serde_json::from_str(&text).map_err(not_ours)?;
        let format = v.get("format").and_then(serde_json::Value::as_u64).unwrap_or(1);
        if format != u64::from(FORMAT) {
            return Err(DirError::Refused(format!(
                "{} was written in output format {format} (trackdyn {}), and this trackdyn reads format {FORMAT} \
                 (checksummed parts): run the study into a new --out directory",
                dir.display(),
                v.get("trackdyn_version").and_then(serde_json::Value::as_str).unwrap_or("?"),
            )));
        }
        serde_json::from_value(v).map(Some).map_err(not_ours)
    }

    /// The digest of `runs.parquet`, if the manifest has a valid one.
    pub fn table_digest(&self) -> Option<u64> {
        self.table_digest.as_deref().and_then(|d| u64::from_str_radix(d, 16).ok())
    }

    fn write(&self, dir: &Path) -> Result<(), DirError> {
        let text = serde_json::to_string_pretty(self).unwrap_or_default() + "\n";
        write_atomic(&dir.join("manifest.json"), &text)
    }
}

/// Read a table the way every reader of results does (`summary`, `export`, `plot`, `merge`):
/// a `runs.parquet` with a `manifest.json` beside it counts only when it is finished and
/// intact: the manifest records its digest (the study finished) and its bytes have it, and its
/// metadata names the manifest's study hash. Any other Parquet file (a history, a table
/// copied out of its directory) is read as it is.
pub fn read_table(path: &Path) -> Result<parquet_file::ParquetTable, DirError> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let beside = path.file_name().is_some_and(|n| n == "runs.parquet") && dir.join("manifest.json").exists();
    let manifest = if beside { Manifest::read(dir)? } else { None };
    let Some(m) = manifest else { return Ok(parquet_file::read(path)?) };
    let rerun = format!("rerun `trackdyn run STUDY --out {}` to complete it", dir.display());
    let Some(expected) = m.table_digest() else {
        return Err(DirError::Refused(format!(
            "{}: the study is unfinished (its manifest.json records no finished table): {rerun}",
            path.display()
        )));
    };
    let table = parquet_file::read_checked(path, Some(expected)).map_err(|e| match e {
        TableError::Checksum { .. } => {
            DirError::Refused(format!("{e}: {rerun}, which rebuilds it from the checkpoints"))
        }
        e => e.into(),
    })?;
    let hash = table.metadata.get("trackdyn.study_hash").map(String::as_str).unwrap_or("none");
    if hash != m.study_hash {
        return Err(DirError::Refused(format!(
            "{}: the table is of study hash {hash} but its manifest.json says {}: a stale table; {rerun}",
            path.display(),
            m.study_hash
        )));
    }
    Ok(table)
}

/// Write `text` to `path` durably, through a temporary file and a rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), DirError> {
    Ok(parquet_file::write_durably(path, text.as_bytes())?)
}

/// The key-value metadata of `runs.parquet`: provenance, and the resolved study (once per
/// table), so a table can be understood without its directory.
pub fn table_metadata(study: &Study, shard: Option<Shard>) -> Vec<(String, String)> {
    let mut md = part_metadata(study, shard);
    md.push(("trackdyn.study_name".to_string(), study.spec.name.clone()));
    md.push(("trackdyn.study".to_string(), study.resolved_json()));
    md.push(("trackdyn.created".to_string(), chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true)));
    md.extend(crate::provenance::entries());
    md
}

/// The key-value metadata of a part file: a few short entries whatever the study's size.
pub fn part_metadata(study: &Study, shard: Option<Shard>) -> Vec<(String, String)> {
    let mut md = vec![
        ("trackdyn.version".to_string(), VERSION.to_string()),
        ("trackdyn.format".to_string(), FORMAT.to_string()),
        ("trackdyn.study_hash".to_string(), study.hash_hex()),
    ];
    if let Some(s) = shard {
        md.push(("trackdyn.shard".to_string(), s.to_string()));
    }
    md
}

/// A part file: its number, its path and the digest its name records.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Part {
    /// Sequence number (1, 2, ...).
    pub n: u64,
    /// The file.
    pub path: PathBuf,
    /// XXH3-64 of its bytes when it was written.
    pub digest: u64,
}

/// An output directory held by this process (the lock is released when it is dropped, or when
/// the process dies, however it dies).
#[derive(Debug)]
pub struct OutDir {
    /// The directory.
    pub path: PathBuf,
    manifest: Manifest,
    _lock: File,
}

/// Names an unfinished start of an output directory can leave behind (a kill before its
/// manifest was in place): the lock file, the manifest's temporary file, an empty `parts`.
fn leftover_of_a_start(dir: &Path, name: &str) -> bool {
    match name {
        ".lock" | "manifest.json.tmp" => true,
        "parts" => std::fs::read_dir(dir.join("parts")).is_ok_and(|mut d| d.next().is_none()),
        _ => false,
    }
}

/// Whether `dir`, which has no `manifest.json`, is an output directory of the study of
/// `ours` that lost it: its `study.json` resolves to the same study hash. Its parts are then
/// resumed as they are (each checked against the digest its name records) and `open` writes
/// the manifest again. A `study.json` of another study is refused, saying which.
fn lost_its_manifest(dir: &Path, ours: &Manifest) -> Result<bool, DirError> {
    let file = dir.join("study.json");
    if !file.is_file() || !dir.join("parts").is_dir() {
        return Ok(false);
    }
    match Study::load(&file) {
        Ok(s) if s.hash_hex() == ours.study_hash => Ok(true),
        Ok(s) => Err(DirError::Refused(format!(
            "{} lost its manifest.json and holds the results of study `{}` (hash {}), not `{}` (hash {}): \
             run that study with --out {} to rebuild the manifest, or choose another --out directory",
            dir.display(),
            s.spec.name,
            s.hash_hex(),
            ours.study,
            ours.study_hash,
            dir.display()
        ))),
        Err(_) => Ok(false),
    }
}

/// Refuse `dir` for `ours` without writing anything: a dangling symbolic link, a file, a
/// directory of another study, shard or format, or one with foreign content.
fn check(dir: &Path, ours: &Manifest) -> Result<(), DirError> {
    if let Ok(m) = std::fs::symlink_metadata(dir)
        && m.file_type().is_symlink()
        && std::fs::metadata(dir).is_err()
    {
        let target = std::fs::read_link(dir).map(|t| t.display().to_string()).unwrap_or_else(|_| "?".into());
        return Err(DirError::Refused(format!(
            "{} is a symbolic link to {target}, which does not exist: create that directory or choose another --out",
            dir.display()
        )));
    }
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(DirError::Refused(format!(
            "{} exists and is not a directory: choose another --out",
            dir.display()
        )));
    }
    match Manifest::read(dir)? {
        Some(m) if m.study != ours.study => Err(DirError::Refused(format!(
            "{} holds the results of study `{}`, not `{}`: choose another --out directory",
            dir.display(),
            m.study,
            ours.study
        ))),
        Some(m) if m.shard != ours.shard => {
            let name = |s: &Option<String>| s.as_ref().map_or("the whole study".to_string(), |s| format!("shard {s}"));
            Err(DirError::Refused(format!(
                "{} holds {} of study `{}`, and this run is {}: give each shard its own --out directory",
                dir.display(),
                name(&m.shard),
                m.study,
                name(&ours.shard)
            )))
        }
        Some(_) => Ok(()),
        None if lost_its_manifest(dir, ours)? => Ok(()),
        None => {
            let foreign = std::fs::read_dir(dir)
                .map_err(io(dir))?
                .filter_map(Result::ok)
                .any(|e| !leftover_of_a_start(dir, &e.file_name().to_string_lossy()));
            if foreign {
                return Err(DirError::Refused(format!(
                    "{} is not empty and is not a trackdyn output directory (no manifest.json): choose another --out directory",
                    dir.display()
                )));
            }
            Ok(())
        }
    }
}

impl OutDir {
    /// Create or reopen `dir` for `study` (and `shard`): refuse it when it holds another study,
    /// shard or format or foreign files (before anything is created in it), lock it, and write
    /// the manifest (first, so that a directory with a manifest is always resumable) and the
    /// resolved study.
    pub fn open(dir: &Path, study: &Study, shard: Option<Shard>) -> Result<OutDir, DirError> {
        let ours = Manifest::of(study, shard);
        check(dir, &ours)?;
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let lock_path = dir.join(".lock");
        let lock = File::options().create(true).truncate(false).write(true).open(&lock_path).map_err(io(&lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(DirError::Refused(format!(
                    "{} is in use by another trackdyn process (it holds {}); wait for it to finish",
                    dir.display(),
                    lock_path.display()
                )));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(&lock_path)(e)),
        }
        // Again under the lock: another process may have started the directory meanwhile.
        check(dir, &ours)?;
        ours.write(dir)?;
        write_atomic(&dir.join("study.json"), &(study.resolved_json() + "\n"))?;
        let parts = dir.join("parts");
        std::fs::create_dir_all(&parts).map_err(io(&parts))?;
        Ok(OutDir { path: dir.to_path_buf(), manifest: ours, _lock: lock })
    }

    /// The part files, oldest first; leftover temporary files (a kill during a write) are
    /// removed.
    pub fn parts(&self) -> Result<Vec<Part>, DirError> {
        list_parts(&self.path)
    }

    /// Write the bytes of a part file as the next part, named by their digest.
    pub fn write_part(&self, bytes: &[u8]) -> Result<PathBuf, DirError> {
        let next = self.parts()?.last().map_or(1, |p| p.n + 1);
        let path = part_path(&self.path, next, parquet_file::digest(bytes));
        parquet_file::write_durably(&path, bytes)?;
        Ok(path)
    }

    /// Set a part that fails its checksum aside (`NAME.corrupt`, kept for inspection), so its
    /// runs count as not done; returns the new name.
    pub fn set_aside(&self, part: &Part) -> Result<PathBuf, DirError> {
        let mut name = part.path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
        name.push(".corrupt");
        let to = part.path.with_file_name(name);
        std::fs::rename(&part.path, &to).map_err(io(&part.path))?;
        Ok(to)
    }

    /// Record the digest of the `runs.parquet` just written in the manifest.
    pub fn finish(&mut self, table_digest: u64) -> Result<(), DirError> {
        self.manifest.table_digest = Some(format!("{table_digest:016x}"));
        self.manifest.write(&self.path)
    }

    /// `DIR/runs.parquet`.
    pub fn table(&self) -> PathBuf {
        self.path.join("runs.parquet")
    }
}

/// `DIR/parts/part-NNNNNN-DIGEST.parquet`.
pub fn part_path(dir: &Path, n: u64, digest: u64) -> PathBuf {
    dir.join("parts").join(format!("part-{n:06}-{digest:016x}.parquet"))
}

/// The part files of `dir`, oldest first (temporary files of an interrupted write removed).
pub fn list_parts(dir: &Path) -> Result<Vec<Part>, DirError> {
    let pd = dir.join("parts");
    let mut out = Vec::new();
    if !pd.exists() {
        return Ok(out);
    }
    for e in std::fs::read_dir(&pd).map_err(io(&pd))? {
        let p = e.map_err(io(&pd))?.path();
        let name = p.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        if name.ends_with(".tmp") {
            std::fs::remove_file(&p).map_err(io(&p))?;
            continue;
        }
        let parsed = name.strip_prefix("part-").and_then(|r| r.strip_suffix(".parquet")).and_then(|r| {
            let (n, d) = r.split_once('-')?;
            Some((n.parse().ok()?, u64::from_str_radix(d, 16).ok()?))
        });
        if let Some((n, digest)) = parsed {
            out.push(Part { n, path: p, digest });
        }
    }
    out.sort();
    Ok(out)
}
