//! The runner: executes a study's pending runs on a rayon pool, checkpoints completed runs as
//! part files, and writes `runs.parquet` when every run has a result.
//!
//! A stop request ([`RunOptions::stop`], set by the CLI on SIGINT or SIGTERM) ends the batch
//! early without losing a finished run: nothing new starts, what is finished is flushed at
//! once, and each run in flight is flushed as it finishes.
//!
//! Each run is single-threaded and deterministic, so the table does not depend on the number
//! of threads. Pending runs whose validated models share a track operator (the same track,
//! time step and integrator, compared bit for bit: [`trackdyn_solver::run::batch`]) form a
//! queue, longest first (a run's cost, steps × DOFs, is known once its model validates). A
//! worker serves a queue with a lane pool of up to [`RunOptions::lanes`] slots, one run per
//! lane of the SIMD kernels: when a run ends or fails, the next run of the queue takes its
//! slot at the next step (continuous batching). A free worker takes the queue with the most
//! cost left per worker serving it, joining a queue that another worker serves rather than
//! stay idle (`runner/queue.rs`). A run's row is bit-identical whatever its pool, slot,
//! neighbours or entry step. A run that fails (invalid parameters, a numerical failure, a
//! panic) becomes a `failed` row with its message; the batch goes on. Completed runs are collected on the calling thread and flushed as a part
//! file every `checkpoint_interval` (and at the end), so a kill at any moment loses only the
//! runs in flight and those completed since the last flush. Rerunning resumes: runs with a record are skipped (failed ones are retried only with
//! `retry_failed`).

use std::cell::RefCell;
use std::collections::HashMap;
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use trackdyn_solver::linalg::lanes::SimdLevel;
use trackdyn_solver::run::batch::{self, OperatorKey, PoolOptions};
use trackdyn_solver::{Model, Outcome, Results, SolverError, Watch, simulate_with};

use crate::estimate::{COST, Forecast};
use crate::outdir::{DirError, OutDir, part_metadata, table_metadata};
use crate::run::Run;
use crate::shard::Shard;
use crate::sweep::Study;
use crate::table::{RunRecord, Status, Store, TableError, encode_part, write_runs};

pub(crate) mod entry;
pub(crate) mod queue;

pub use entry::cost;
use entry::{Entry, plan_entry};
use queue::{Queues, Task};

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
    /// Most runs stepped together in one lane pool (its slots); `None` for
    /// [`batch::lane_width`] (from the CPU's SIMD level). 1 runs every run on its own. The
    /// table is the same for any value.
    pub lanes: Option<usize>,
    /// The instruction-set level of the lane kernels; `None` for the narrowest this CPU runs
    /// that holds the runs in flight. The table is the same at every level.
    pub simd: Option<SimdLevel>,
}

impl RunOptions {
    /// The group size in effect (at least 1).
    pub fn lane_width(&self) -> usize {
        self.lanes.unwrap_or_else(batch::lane_width).max(1)
    }
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            jobs: None,
            retry_failed: false,
            shard: None,
            checkpoint_interval: Duration::from_secs(5),
            stop: None,
            lanes: None,
            simd: None,
        }
    }
}

/// What a batch is about to do, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Batch<'a> {
    /// Runs in the batch (the shard's, or the study's).
    pub total: usize,
    /// Of those, the runs that already have a record (skipped).
    pub done: usize,
    /// The `refine` round of the runs to run now: 0 for the sweep's runs.
    pub round: u32,
    /// The time steps of each run to run now (0 for a run whose model does not validate: it
    /// fails at once), the measure of how much of the batch is done.
    pub steps: &'a [u64],
    /// The runner's schedule of these runs played out at the development machine's costs
    /// ([`crate::estimate`]), for an ETA that foresees a tail of long runs stepped alone.
    pub forecast: &'a Forecast,
}

/// Told about the batch as it goes (called on the calling thread only).
pub trait Progress {
    /// The batch starts.
    fn start(&mut self, batch: &Batch);
    /// One more run finished, a run of `steps` time steps (as [`Batch::steps`] gave it).
    fn advance(&mut self, ok: bool, steps: u64);
    /// The time steps the batch's lane pools have taken so far, runs in flight included (told
    /// every few tens of milliseconds while the batch runs; the runs stepped outside a pool
    /// are not in it). Nothing by default.
    fn tick(&mut self, _steps_taken: u64) {}
    /// The batch is over.
    fn finish(&mut self);
}

/// A [`Progress`] that says nothing.
pub struct Silent;

impl Progress for Silent {
    fn start(&mut self, _: &Batch) {}
    fn advance(&mut self, _: bool, _: u64) {}
    fn finish(&mut self) {}
}

/// A [`Progress`] with the steps of each pending run, by its index in the study, and the
/// steps the pools have taken.
struct Tracker<'a> {
    progress: &'a mut dyn Progress,
    steps: std::collections::HashMap<usize, u64>,
    taken: &'a AtomicU64,
}

impl Tracker<'_> {
    fn advance(&mut self, run: usize, ok: bool) {
        let steps = self.steps.get(&run).copied().unwrap_or(0);
        self.progress.advance(ok, steps);
    }

    fn tick(&mut self) {
        self.progress.tick(self.taken.load(Ordering::Relaxed));
    }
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
    /// Wall time of the batch \[s\].
    pub elapsed_s: f64,
    /// The batch stopped at a stop request, its finished runs checkpointed: rerun to resume.
    pub interrupted: bool,
    /// Part files that failed their checksum, set aside (their runs were run again).
    pub set_aside: Vec<PathBuf>,
}

/// The message of a caught panic.
fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    let msg = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    format!("panic: {msg}")
}

/// Run one run: validate its model, simulate watching what `watch` asks for
/// ([`crate::sweep::Study::watch`]), catch any panic.
pub fn execute(run: &Run, watch: Watch) -> (Result<Results, String>, f64) {
    let t0 = Instant::now();
    let r = std::panic::catch_unwind(AssertUnwindSafe(|| {
        let model = run.params.validate().map_err(|e| e.to_string())?;
        let opts = trackdyn_solver::RunOptions { watch, ..Default::default() };
        simulate_with(&model, opts).map(|o| o.results).map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    (r, t0.elapsed().as_secs_f64())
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

/// Run `pending` on `pool`: its runs queued by operator ([`Queues`]), each worker taking the
/// next task when it is free, until done or `halt`; each run's outcome goes to `tx`, and the
/// pools add the steps they take to `taken`.
fn work(
    study: &Study,
    (pending, entries): (&[usize], Vec<(f64, Option<OperatorKey>)>),
    pool_opts: PoolOptions,
    pool: &rayon::ThreadPool,
    halt: &(dyn Fn() -> bool + Sync),
    (tx, taken): (mpsc::Sender<Finished>, &AtomicU64),
) {
    let queues = Queues::new(&entries);
    pool.broadcast(|_| {
        let tx = tx.clone();
        while !halt() {
            match queues.take() {
                None => break,
                Some(Task::Alone(k)) => {
                    let (r, wall) = execute(&study.runs[pending[k]], pool_opts.watch);
                    let _ = tx.send((pending[k], r, wall));
                }
                Some(Task::Serve(q)) => {
                    let feed = Feed {
                        study,
                        pending,
                        queues: &queues,
                        q,
                        halt,
                        tx: &tx,
                        taken,
                        in_flight: RefCell::default(),
                    };
                    feed.serve(pool_opts);
                    queues.leave(q);
                }
            }
        }
    });
}

/// A worker's side of one queue: it feeds the queue's runs to a lane pool and sends each
/// run's outcome as it ends.
struct Feed<'a> {
    study: &'a Study,
    pending: &'a [usize],
    queues: &'a Queues,
    /// The queue served.
    q: usize,
    halt: &'a (dyn Fn() -> bool + Sync),
    tx: &'a mpsc::Sender<Finished>,
    /// The time steps the batch's pools have taken.
    taken: &'a AtomicU64,
    /// The runs in the pool (by their place in `pending`) and when each entered.
    in_flight: RefCell<HashMap<usize, Instant>>,
}

impl Feed<'_> {
    /// Serve the queue with a pool until it is empty (or `halt`). A panic inside the pool
    /// ends it; the runs it had not finished are run again one by one (so that the panic is
    /// blamed on its own run), and a fresh pool goes on with the queue.
    fn serve(&self, opts: PoolOptions) {
        loop {
            let pooled = std::panic::catch_unwind(AssertUnwindSafe(|| {
                trackdyn_solver::run_pool_counting(opts, || self.next(), |k, r| self.done(k, r), self.taken);
            }));
            if pooled.is_ok() {
                return;
            }
            let unfinished: Vec<usize> = self.in_flight.borrow_mut().drain().map(|(k, _)| k).collect();
            for k in unfinished {
                let (r, wall) = execute(&self.study.runs[self.pending[k]], opts.watch);
                let _ = self.tx.send((self.pending[k], r, wall));
            }
        }
    }

    /// The queue's next run with its validated model; one that does not validate (or panics
    /// validating) fails at once and the next is taken. `None` when the queue is empty or at
    /// `halt`.
    fn next(&self) -> Option<(usize, Model)> {
        loop {
            if (self.halt)() {
                return None;
            }
            let k = self.queues.pop(self.q)?;
            let t0 = Instant::now();
            match std::panic::catch_unwind(AssertUnwindSafe(|| self.study.runs[self.pending[k]].params.validate())) {
                Ok(Ok(model)) => {
                    self.in_flight.borrow_mut().insert(k, t0);
                    return Some((k, model));
                }
                Ok(Err(e)) => self.send(k, Err(e.to_string()), t0),
                Err(p) => self.send(k, Err(panic_message(p)), t0),
            }
        }
    }

    /// Run `k` ended: its outcome, with its wall time since it entered the pool.
    fn done(&self, k: usize, r: Result<Outcome, SolverError>) {
        let t0 = self.in_flight.borrow_mut().remove(&k).unwrap_or_else(Instant::now);
        self.send(k, r.map(|o| o.results).map_err(|e| e.to_string()), t0);
    }

    fn send(&self, k: usize, r: Result<Results, String>, t0: Instant) {
        let _ = self.tx.send((self.pending[k], r, t0.elapsed().as_secs_f64()));
    }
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
    progress: &mut Tracker,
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
        progress.tick();
        let disconnected = matches!(msg, Err(mpsc::RecvTimeoutError::Disconnected));
        if let Ok((i, r, wall)) = msg {
            let id = study.runs[i].id;
            let rec = match r {
                Ok(results) => store.ok_record(id, &results, wall),
                Err(e) => RunRecord { id, status: Status::Failed, error: Some(e), wall_time_s: wall, cells: vec![] },
            };
            progress.advance(i, rec.status == Status::Ok);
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
    let jobs = opts.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("trackdyn-run-{i}"))
        .build()
        .map_err(|e| RunError::Pool { jobs, msg: e.to_string() })?;
    let entries: Vec<Entry> = pool.install(|| pending.par_iter().map(|&i| plan_entry(&study.runs[i])).collect());
    let steps: Vec<u64> = entries.iter().map(|e| e.steps).collect();
    let round = pending.iter().map(|&i| study.runs[i].round).max().unwrap_or(0);
    let keyed: Vec<(f64, Option<OperatorKey>)> = entries.iter().map(|e| (e.cost, e.key)).collect();
    let forecast = Forecast::of_entries(&entries, &keyed, opts.lane_width(), pool.current_num_threads(), &COST);
    progress.start(&Batch { total: selected.len(), done: skipped, round, steps: &steps, forecast: &forecast });
    let taken = AtomicU64::new(0);
    let steps_of = pending.iter().copied().zip(steps.iter().copied()).collect();
    let mut tracker = Tracker { progress, steps: steps_of, taken: &taken };
    let abort = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Finished>();
    let halt = || abort.load(Ordering::Relaxed) || opts.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed));
    let collected = std::thread::scope(|scope| {
        let (pending, abort, pool, halt) = (&pending, &abort, &pool, &halt);
        let pool_opts = PoolOptions { width: opts.lane_width(), history: false, simd: opts.simd, watch: study.watch() };
        let taken = &taken;
        scope.spawn(move || work(study, (pending, keyed), pool_opts, pool, halt, (tx, taken)));
        collect(study, &out, &mut store, opts, &mut tracker, abort, rx)
    });
    tracker.progress.finish();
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
        let mut metadata = table_metadata(study, opts.shard);
        metadata.push(("trackdyn.lanes".to_string(), lanes_provenance(opts)));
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

/// The table's `trackdyn.lanes` entry: the group size and the SIMD level of the lane kernels,
/// e.g. "8 (avx512)".
fn lanes_provenance(opts: &RunOptions) -> String {
    format!("{} ({})", opts.lane_width(), SimdLevel::detect().name())
}
