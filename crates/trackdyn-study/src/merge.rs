//! Merge: the outputs of a study's shards (or of partial runs of it) combined into the table a
//! single-machine run would have written.
//!
//! An input counts only when its `runs.parquet` is finished and intact: the manifest records
//! the table's digest when the table is written, and the table's own metadata names the study
//! hash; a table that fails its checksum, or that belongs to another version of the study than
//! its manifest (a stale copy), is refused with the directory named, never read as data.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use crate::error::StudyError;
use crate::outdir::{DirError, Manifest, OutDir, part_metadata, table_metadata};
use crate::parquet_file::{self, ParquetTable, TableError};
use crate::run::{Run, RunId};
use crate::shard::Shard;
use crate::sweep::Study;
use crate::table::{RunRecord, Status, Store, encode_part, write_runs};

/// Errors of a merge.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// An input or the output directory.
    #[error(transparent)]
    Dir(#[from] DirError),
    /// A table.
    #[error(transparent)]
    Table(#[from] TableError),
    /// The resolved study of an input.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The inputs do not make up the study.
    #[error("{0}")]
    Inconsistent(String),
}

/// What a merge did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Runs in the merged table.
    pub total: usize,
    /// Of which failed.
    pub failed: usize,
    /// The table written.
    pub table: PathBuf,
}

fn inconsistent(msg: String) -> MergeError {
    MergeError::Inconsistent(msg)
}

/// The manifests of `dirs`, all of one study.
fn manifests(dirs: &[PathBuf]) -> Result<Vec<Manifest>, MergeError> {
    let mut out: Vec<Manifest> = Vec::new();
    for d in dirs {
        let m = Manifest::read(d)?.ok_or_else(|| {
            inconsistent(format!("{}: no manifest.json: not a trackdyn output directory", d.display()))
        })?;
        if let Some(m0) = out.first()
            && m.study_hash != m0.study_hash
        {
            return Err(inconsistent(format!(
                "{} holds study `{}` (hash {}) but {} holds study `{}` (hash {}): only outputs of the same study can be merged",
                d.display(),
                m.study,
                m.study_hash,
                dirs[0].display(),
                m0.study,
                m0.study_hash
            )));
        }
        out.push(m);
    }
    Ok(out)
}

/// The finished table of an input, checked against its manifest; `None` while unfinished.
fn finished_table(dir: &Path, m: &Manifest) -> Result<Option<(PathBuf, ParquetTable)>, MergeError> {
    let path = dir.join("runs.parquet");
    let (true, Some(expected)) = (path.exists(), m.table_digest()) else { return Ok(None) };
    let table = parquet_file::read_checked(&path, Some(expected)).map_err(|e| match e {
        TableError::Checksum { .. } => inconsistent(format!(
            "{e}: rerun `trackdyn run STUDY --out {}` to rebuild it from the checkpoints",
            dir.display()
        )),
        e => e.into(),
    })?;
    let hash = table.metadata.get("trackdyn.study_hash").map(String::as_str).unwrap_or("none");
    if hash != m.study_hash {
        return Err(inconsistent(format!(
            "{}: the table is of study hash {hash} but its manifest.json says {}: a stale table; rerun \
             `trackdyn run STUDY --out {}` to rebuild it",
            path.display(),
            m.study_hash,
            dir.display()
        )));
    }
    Ok(Some((path, table)))
}

/// Merge the outputs `dirs` (shards of one study, or partial runs of it) into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeSummary, MergeError> {
    if dirs.is_empty() {
        return Err(inconsistent("nothing to merge: give the shard directories".into()));
    }
    let manifests = manifests(dirs)?;
    let (d0, m0) = (&dirs[0], &manifests[0]);
    let study = Study::load(&d0.join("study.json"))?;
    if study.hash_hex() != m0.study_hash {
        return Err(inconsistent(format!(
            "{}: study.json does not match manifest.json (hash {} vs {})",
            d0.display(),
            study.hash_hex(),
            m0.study_hash
        )));
    }
    let shards: Vec<Option<Shard>> = manifests.iter().map(|m| m.shard.as_ref().and_then(|s| s.parse().ok())).collect();
    let mut store = Store::new();
    let mut from: HashMap<RunId, usize> = HashMap::new();
    let mut duplicates: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut incomplete = Vec::new();
    for (di, (d, m)) in dirs.iter().zip(&manifests).enumerate() {
        let Some((path, table)) = finished_table(d, m)? else {
            incomplete.push(di);
            continue;
        };
        let mut one = Store::new();
        one.read_table(&path, &table)?;
        for id in one.records.keys() {
            if let Some(&prev) = from.get(id) {
                *duplicates.entry((prev, di)).or_default() += 1;
            } else {
                from.insert(*id, di);
            }
        }
        store.read_table(&path, &table)?;
    }
    let mut problems = Vec::new();
    for ((a, b), n) in &duplicates {
        problems.push(format!(
            "{n} runs appear in both {} and {}: give each shard once",
            dirs[*a].display(),
            dirs[*b].display()
        ));
    }
    if let Some(line) = missing(&study, &store, dirs, &shards, &incomplete) {
        problems.push(line);
    }
    if !problems.is_empty() {
        return Err(inconsistent(format!("cannot merge: {}", problems.join("; "))));
    }
    let mut od = OutDir::open(out, &study, None)?;
    let all: Vec<usize> = (0..study.runs.len()).collect();
    // The merged records also go in as a part file, so the merged directory resumes like any.
    let rows: Vec<&RunRecord> = study.runs.iter().map(|r| &store.records[&r.id]).collect();
    od.write_part(&encode_part(out, &store, &rows, &part_metadata(&study, None))?)?;
    let digest = write_runs(&od.table(), &study, &all, &store, &table_metadata(&study, None))?;
    od.finish(digest)?;
    let failed = study.runs.iter().filter(|r| store.records[&r.id].status == Status::Failed).count();
    Ok(MergeSummary { total: all.len(), failed, table: od.table() })
}

/// The line that says which runs are missing and what to rerun, if any are.
fn missing(
    study: &Study,
    store: &Store,
    dirs: &[PathBuf],
    shards: &[Option<Shard>],
    incomplete: &[usize],
) -> Option<String> {
    let missing: Vec<&Run> = study.runs.iter().filter(|r| !store.records.contains_key(&r.id)).collect();
    if missing.is_empty() {
        return None;
    }
    let mut line = format!("{} of {} runs are missing", missing.len(), study.runs.len());
    if let Some(n) = shards.iter().flatten().map(|s| s.n).next() {
        let need: BTreeSet<u64> = missing.iter().map(|r| r.id.0 % n).collect();
        let rerun: Vec<String> = need
            .iter()
            .map(|&k| {
                let s = Shard { k, n };
                match shards.iter().position(|x| *x == Some(s)) {
                    Some(di) => format!("shard {s} (in {}, unfinished)", dirs[di].display()),
                    None => format!("shard {s} (no directory given)"),
                }
            })
            .collect();
        line += &format!("; rerun `trackdyn run STUDY --shard K/N --out DIR` for: {}", rerun.join(", "));
    } else if !incomplete.is_empty() {
        let names: Vec<String> = incomplete.iter().map(|&i| dirs[i].display().to_string()).collect();
        line += &format!("; unfinished (no finished runs.parquet): {}", names.join(", "));
    }
    Some(line)
}
