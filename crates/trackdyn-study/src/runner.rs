//! The runner: executes a study's pending runs on a rayon pool, checkpoints completed runs as
//! part files, and writes `runs.parquet` when every run has a result.
//!
//! A stop request ([`RunOptions::stop`], set by the CLI on SIGINT or SIGTERM) ends the batch
//! early without losing a finished run: nothing new starts, what is finished is flushed at
//! once, and each run in flight is flushed as it finishes.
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
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use trackdyn_solver::{Results, simulate};

use crate::outdir::{DirError, OutDir, part_metadata, table_metadata};
use crate::shard::Shard;
use crate::sweep::{Run, Study};
use crate::table::{RunRecord, Status, Store, TableError, encode_part, write_runs};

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
    /// A stop request (set by a signal handler): no new run starts, the finished ones are
    /// checkpointed at once, those in flight as they finish, and the batch returns with
    /// [`Summary::interrupted`] set and no `runs.parquet`.
    pub stop: Option<Arc<AtomicBool>>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            jobs: None,
            retry_failed: false,
            shard: None,
            checkpoint_interval: Duration::from_secs(5),
            stop: None,
        }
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
    /// Runs executed now (and recorded).
    pub ran: usize,
    /// Rows with status ok.
    pub ok: usize,
    /// Rows with status failed.
    pub failed: usize,
    /// The table written (not written when `interrupted`).
    pub table: PathBuf,
    /// Wall time of the batch [s].
    pub elapsed_s: f64,
    /// The batch stopped at a stop request, its finished runs checkpointed: rerun to resume.
    pub interrupted: bool,
    /// Part files that failed their checksum, set aside (their runs were run again).
    pub set_aside: Vec<PathBuf>,
}

/// Run one run: validate its model, simulate, catch any panic.
pub fn execute(run: &Run) -> (Result<Results, String>, f64) {
    let t0 = Instant::now();
    let r = std::panic::catch_unwind(AssertUnwindSafe(|| {
        let model = run.params.validate().map_err(|e| e.to_string())?;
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

/// Estimated cost of a run [steps × DOFs]: its model is validated (a small part of a run); 0
/// for one that does not validate (it fails at once).
pub fn cost(run: &Run) -> f64 {
    std::panic::catch_unwind(AssertUnwindSafe(|| {
        let model = run.params.validate().ok()?;
        Some(model.solver.steps as f64 * model.track.ndof as f64)
    }))
    .ok()
    .flatten()
    .unwrap_or(0.0)
}

/// Load the records of a directory's part files. A part whose bytes fail the digest in its
/// name is set aside (renamed `*.corrupt`) and its runs count as not done, so they run again;
/// the parts set aside are returned with the store.
pub fn load_parts(out: &OutDir) -> Result<(Store, Vec<PathBuf>), RunError> {
    let mut store = Store::new();
    let mut set_aside = Vec::new();
    for part in out.parts()? {
        match crate::parquet_file::read_checked(&part.path, Some(part.digest)) {
            Ok(table) => {
                store.read_table(&part.path, &table)?;
            }
            Err(TableError::Checksum { .. }) => set_aside.push(out.set_aside(&part)?),
            Err(e) => return Err(e.into()),
        }
    }
    Ok((store, set_aside))
}

/// The study's runs of this batch (its shard, or all) and, of those, the ones to run now.
fn select(study: &Study, store: &Store, opts: &RunOptions) -> (Vec<usize>, Vec<usize>) {
    let selected: Vec<usize> = match opts.shard {
        Some(s) => s.select(study),
        None => (0..study.runs.len()).collect(),
    };
    let pending = selected
        .iter()
        .copied()
        .filter(|&i| match store.records.get(&study.runs[i].id) {
            None => true,
            Some(r) => r.status == Status::Failed && opts.retry_failed,
        })
        .collect();
    (selected, pending)
}

/// Run `pending` on `pool`, longest first, each worker taking the next run from a shared
/// counter (a parallel iterator would split the list into contiguous halves instead), until
/// done or `abort`.
fn work(
    study: &Study,
    pending: &[usize],
    pool: &rayon::ThreadPool,
    halt: &(dyn Fn() -> bool + Sync),
    tx: mpsc::Sender<Finished>,
) {
    let costs: Vec<f64> = pool.install(|| pending.par_iter().map(|&i| cost(&study.runs[i])).collect());
    let mut order: Vec<usize> = (0..pending.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    let next = AtomicUsize::new(0);
    pool.broadcast(|_| {
        let tx = tx.clone();
        while !halt() {
            let Some(&k) = order.get(next.fetch_add(1, Ordering::Relaxed)) else { break };
            let i = pending[k];
            let (r, wall) = execute(&study.runs[i]);
            let _ = tx.send((i, r, wall));
        }
    });
}

type Finished = (usize, Result<Results, String>, f64);

/// The calling thread's side of a batch: records the runs as they finish and flushes them as
/// part files every `checkpoint_interval`, at a stop request (then at once, and each run still
/// in flight as it finishes) and at the end. Returns whether a stop was requested.
fn collect(
    study: &Study,
    out: &OutDir,
    store: &mut Store,
    opts: &RunOptions,
    progress: &mut dyn Progress,
    abort: &AtomicBool,
    rx: mpsc::Receiver<Finished>,
) -> Result<bool, RunError> {
    let metadata = part_metadata(study, opts.shard);
    let mut buffer: Vec<RunRecord> = Vec::new();
    let mut last_flush = Instant::now();
    let mut stopping = false;
    let mut failure = None;
    loop {
        let msg = rx.recv_timeout(Duration::from_millis(50));
        let disconnected = matches!(msg, Err(mpsc::RecvTimeoutError::Disconnected));
        if let Ok((i, r, wall)) = msg {
            let id = study.runs[i].id;
            let rec = match r {
                Ok(results) => store.ok_record(id, &results, wall),
                Err(e) => RunRecord { id, status: Status::Failed, error: Some(e), wall_time_s: wall, cells: vec![] },
            };
            progress.advance(rec.status == Status::Ok);
            buffer.push(rec);
        }
        if !stopping && opts.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
            stopping = true;
            abort.store(true, Ordering::Relaxed);
        }
        let due = disconnected || stopping || last_flush.elapsed() >= opts.checkpoint_interval;
        if failure.is_none() && due && !buffer.is_empty() {
            let rows: Vec<&RunRecord> = buffer.iter().collect();
            let written = encode_part(&out.path, store, &rows, &metadata).map_err(RunError::from);
            match written.and_then(|bytes| Ok(out.write_part(&bytes)?)) {
                Ok(_) => buffer.drain(..).for_each(|r| store.insert(r)),
                Err(e) => {
                    abort.store(true, Ordering::Relaxed);
                    failure = Some(e);
                }
            }
        }
        if last_flush.elapsed() >= opts.checkpoint_interval {
            last_flush = Instant::now();
        }
        if disconnected {
            break;
        }
    }
    failure.map_or(Ok(stopping), Err)
}

/// Run `study` (or its shard) into `dir`, resuming what is there.
pub fn run_study(
    study: &Study,
    dir: &std::path::Path,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    let t0 = Instant::now();
    let mut out = OutDir::open(dir, study, opts.shard)?;
    let (mut store, set_aside) = load_parts(&out)?;
    let (selected, pending) = select(study, &store, opts);
    let skipped = selected.len() - pending.len();
    progress.start(selected.len(), skipped);
    let jobs = opts.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("trackdyn-run-{i}"))
        .build()
        .map_err(|e| RunError::Pool { jobs, msg: e.to_string() })?;
    let abort = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Finished>();
    let halt = || abort.load(Ordering::Relaxed) || opts.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed));
    let collected = std::thread::scope(|scope| {
        let (pending, abort, pool, halt) = (&pending, &abort, &pool, &halt);
        scope.spawn(move || work(study, pending, pool, halt, tx));
        collect(study, &out, &mut store, opts, progress, abort, rx)
    });
    progress.finish();
    let interrupted = collected?;
    let done = selected.iter().filter(|&&i| store.records.contains_key(&study.runs[i].id)).count();
    let failed = selected
        .iter()
        .filter(|&&i| store.records.get(&study.runs[i].id).is_some_and(|r| r.status == Status::Failed))
        .count();
    let mut summary = Summary {
        total: selected.len(),
        skipped,
        ran: done - skipped,
        ok: done - failed,
        failed,
        table: out.table(),
        elapsed_s: 0.0,
        interrupted,
        set_aside,
    };
    if !interrupted {
        let metadata = table_metadata(study, opts.shard);
        compact(&out, &store, &part_metadata(study, opts.shard))?;
        let digest = write_runs(&out.table(), study, &selected, &store, &metadata)?;
        out.finish(digest)?;
    }
    summary.elapsed_s = t0.elapsed().as_secs_f64();
    Ok(summary)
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
    out.write_part(&encode_part(&out.path, store, &rows, metadata)?)?;
    for p in parts {
        std::fs::remove_file(&p.path).map_err(|source| DirError::Io { path: p.path.clone(), source })?;
    }
    Ok(())
}
