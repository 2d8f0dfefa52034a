//! The runner: executes a study's pending runs on a rayon pool, checkpoints completed runs as
//! part files, and writes `runs.parquet` when every run has a result.
//!
//! Each run is single-threaded and deterministic, so the table does not depend on the number
//! of threads. The runs start longest first (their cost, steps × DOFs, is known once their
//! models validate), each worker taking the next when it is free, so that the last runs to
//! finish are short ones and no core waits long for the slowest. A run that fails (invalid
//! parameters, a numerical failure, a panic) becomes a `failed` row with its message; the
//! batch goes on. Completed runs are collected on the calling thread and flushed as a part
//! file every `checkpoint_interval` (and at the end), so a kill at any moment loses only the
//! runs in flight and those completed since the last flush. Rerunning resumes: runs with a record are skipped (failed ones are retried only with
//! `retry_failed`).

use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use trackdyn_solver::{Results, simulate};

use crate::outdir::{DirError, OutDir};
use crate::shard::Shard;
use crate::sweep::{Run, Study};
use crate::table::{RunRecord, Status, Store, TableError, write_part, write_runs};

/// Errors of a batch (not of its runs: those are rows).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The output directory.
    #[error(transparent)]
    Dir(#[from] DirError),
    /// Writing or reading a table.
    #[error(transparent)]
    Table(#[from] TableError),
    /// The thread pool could not be built.
    #[error("cannot start {jobs} worker threads: {msg}")]
    Pool {
        /// Threads asked for.
        jobs: usize,
        /// Why not.
        msg: String,
    },
}

/// How to run a batch.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Worker threads; `None` for the available cores (or `RAYON_NUM_THREADS`).
    pub jobs: Option<usize>,
    /// Run again the runs recorded as failed.
    pub retry_failed: bool,
    /// Run only this slice of the study.
    pub shard: Option<Shard>,
    /// Longest time completed runs wait before they are flushed to a part file.
    pub checkpoint_interval: Duration,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { jobs: None, retry_failed: false, shard: None, checkpoint_interval: Duration::from_secs(5) }
    }
}

/// Told about the batch as it goes (called on the calling thread only).
pub trait Progress {
    /// `total` runs in the batch, of which `done` already have a record.
    fn start(&mut self, total: usize, done: usize);
    /// One more run finished.
    fn advance(&mut self, ok: bool);
    /// The batch is over.
    fn finish(&mut self);
}

/// A [`Progress`] that says nothing.
pub struct Silent;

impl Progress for Silent {
    fn start(&mut self, _: usize, _: usize) {}
    fn advance(&mut self, _: bool) {}
    fn finish(&mut self) {}
}

/// What a batch did.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Runs in the batch (the shard's, or the study's).
    pub total: usize,
    /// Runs found already done and skipped.
    pub skipped: usize,
    /// Runs executed now.
    pub ran: usize,
    /// Rows with status ok.
    pub ok: usize,
    /// Rows with status failed.
    pub failed: usize,
    /// The table written.
    pub table: PathBuf,
    /// Wall time of the batch [s].
    pub elapsed_s: f64,
}

/// The key-value metadata of a table.
pub fn table_metadata(study: &Study, shard: Option<Shard>) -> Vec<(String, String)> {
    let mut md = crate::provenance::entries();
    md.extend([
        ("trackdyn.study_name".to_string(), study.spec.name.clone()),
        ("trackdyn.study_hash".to_string(), study.hash_hex()),
        ("trackdyn.study".to_string(), study.resolved_json()),
        ("trackdyn.created".to_string(), chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true)),
    ]);
    if let Some(s) = shard {
        md.push(("trackdyn.shard".to_string(), s.to_string()));
    }
    md
}

/// Run one run: build and validate its model, simulate, catch any panic.
pub fn execute(study: &Study, run: &Run) -> (Result<Results, String>, f64) {
    let t0 = Instant::now();
    let r = std::panic::catch_unwind(AssertUnwindSafe(|| {
        let params = study.model_of(run).map_err(|e| e.to_string())?;
        let model = params.validate().map_err(|e| e.to_string())?;
        simulate::run(&model, false).map(|o| o.results).map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        Err(format!("panic: {msg}"))
    });
    (r, t0.elapsed().as_secs_f64())
}

/// Estimated cost of a run [steps × DOFs]: its model is built and validated (a small part of
/// a run); 0 for one that does not validate (it fails at once).
pub fn cost(study: &Study, run: &Run) -> f64 {
    std::panic::catch_unwind(AssertUnwindSafe(|| {
        let model = study.model_of(run).ok()?.validate().ok()?;
        Some(model.solver.steps as f64 * model.track.ndof as f64)
    }))
    .ok()
    .flatten()
    .unwrap_or(0.0)
}

/// Load the records of a directory's part files.
pub fn load_parts(out: &OutDir) -> Result<Store, RunError> {
    let mut store = Store::new();
    for (_, p) in out.parts()? {
        store.read(&p)?;
    }
    Ok(store)
}

/// Run `study` (or its shard) into `dir`, resuming what is there.
pub fn run_study(
    study: &Study,
    dir: &std::path::Path,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    let t0 = Instant::now();
    let out = OutDir::open(dir, study, opts.shard)?;
    let mut store = load_parts(&out)?;
    let selected: Vec<usize> = match opts.shard {
        Some(s) => s.select(study),
        None => (0..study.runs.len()).collect(),
    };
    let pending: Vec<usize> = selected
        .iter()
        .copied()
        .filter(|&i| match store.records.get(&study.runs[i].id) {
            None => true,
            Some(r) => r.status == Status::Failed && opts.retry_failed,
        })
        .collect();
    let skipped = selected.len() - pending.len();
    progress.start(selected.len(), skipped);
    let jobs = opts.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("trackdyn-run-{i}"))
        .build()
        .map_err(|e| RunError::Pool { jobs, msg: e.to_string() })?;
    let metadata = table_metadata(study, opts.shard);
    let abort = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, Result<Results, String>, f64)>();
    let mut failure: Option<RunError> = None;
    std::thread::scope(|scope| {
        let pending = &pending;
        let abort = &abort;
        scope.spawn(move || {
            // Longest first, then each worker takes the next run from a shared counter (a
            // parallel iterator would split the list into contiguous halves instead).
            let costs: Vec<f64> = pool.install(|| pending.par_iter().map(|&i| cost(study, &study.runs[i])).collect());
            let mut order: Vec<usize> = (0..pending.len()).collect();
            order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
            let next = AtomicUsize::new(0);
            pool.broadcast(|_| {
                let tx = tx.clone();
                while !abort.load(Ordering::Relaxed) {
                    let Some(&k) = order.get(next.fetch_add(1, Ordering::Relaxed)) else { break };
                    let i = pending[k];
                    let (r, wall) = execute(study, &study.runs[i]);
                    let _ = tx.send((i, r, wall));
                }
            });
            drop(tx);
        });
        let mut buffer: Vec<RunRecord> = Vec::new();
        let mut last_flush = Instant::now();
        let flush = |store: &mut Store, buffer: &mut Vec<RunRecord>| -> Result<(), RunError> {
            if buffer.is_empty() {
                return Ok(());
            }
            let path = out.next_part()?;
            write_part(&path, store, &buffer.iter().collect::<Vec<_>>(), &metadata)?;
            for r in buffer.drain(..) {
                store.insert(r);
            }
            Ok(())
        };
        loop {
            let msg = rx.recv_timeout(Duration::from_millis(100));
            let disconnected = matches!(msg, Err(mpsc::RecvTimeoutError::Disconnected));
            if let Ok((i, r, wall)) = msg {
                let id = study.runs[i].id;
                let rec = match r {
                    Ok(results) => store.ok_record(id, &results, wall),
                    Err(e) => {
                        RunRecord { id, status: Status::Failed, error: Some(e), wall_time_s: wall, cells: vec![] }
                    }
                };
                progress.advance(rec.status == Status::Ok);
                buffer.push(rec);
            }
            if failure.is_none()
                && (disconnected || last_flush.elapsed() >= opts.checkpoint_interval)
                && let Err(e) = flush(&mut store, &mut buffer)
            {
                abort.store(true, Ordering::Relaxed);
                failure = Some(e);
            }
            if last_flush.elapsed() >= opts.checkpoint_interval {
                last_flush = Instant::now();
            }
            if disconnected {
                break;
            }
        }
    });
    progress.finish();
    if let Some(e) = failure {
        return Err(e);
    }
    compact(&out, &store, &metadata)?;
    write_runs(&out.table(), study, &selected, &store, &metadata)?;
    let failed = selected.iter().filter(|&&i| store.records[&study.runs[i].id].status == Status::Failed).count();
    Ok(Summary {
        total: selected.len(),
        skipped,
        ran: pending.len(),
        ok: selected.len() - failed,
        failed,
        table: out.table(),
        elapsed_s: t0.elapsed().as_secs_f64(),
    })
}

/// Replace many part files by one holding every record (written before the old ones are
/// removed, so a kill in between leaves duplicates, which reading resolves, and never a loss).
fn compact(out: &OutDir, store: &Store, metadata: &[(String, String)]) -> Result<(), RunError> {
    let parts = out.parts()?;
    if parts.len() <= 1 {
        return Ok(());
    }
    let mut rows: Vec<&RunRecord> = store.records.values().collect();
    rows.sort_by_key(|r| r.id);
    write_part(&out.next_part()?, store, &rows, metadata)?;
    for (_, p) in parts {
        std::fs::remove_file(&p).map_err(|source| DirError::Io { path: p.clone(), source })?;
    }
    Ok(())
}
