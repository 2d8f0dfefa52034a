//! Pools of runs that share one track operator, stepped together (docs/performance.md,
//! "Lanes in the runner").
//!
//! Runs whose track operator Â = K + a₁C + s·a₀M is the same ([`same_operator`]: bitwise the
//! same K, M and C, the same time step and HHT-α parameter) share each step's passes over the
//! track: one product with M and one with C over all their right-hand sides at once
//! ([`SparseRows::mul_lanes`]) and one forward/back substitution of the factor of Â
//! ([`BandedLdlt::solve_lanes`]), each run a "lane" of a [`LaneBlock`]. The rest of a step is
//! each run's own and is done by the same code as a run alone ([`crate::run::simulate`]): placing
//! the wheels, the bodies' right-hand side and the HHT-α wheel history before the shared
//! passes; coupling the wheels to u₀ ([`FastStep::couple`]), advancing the motion, the blow-up
//! checks and the observers after them. The track's state stays in each run's own vectors:
//! per step its M operand (and the DOFs C reads of its h_v) are gathered into the lane blocks
//! and u₀ is copied back out. A pool with one run in flight (and no SIMD level asked for)
//! skips the blocks and takes the scalar passes of a run alone, which give the same bits.
//!
//! **Continuous batching.** A pool ([`run_pool`]) has a number of slots (its width) over one
//! operator and draws its runs from a source, one at a time, as slots free up: a lane retires
//! when its run has taken its steps (runs may differ in their number of steps) or fails, with
//! the error it would have alone, and the next run of the source takes the slot before the
//! next step, from its own start (its static solution, its zero history, its own observers),
//! counting its own steps from 1. A source is typically a queue of the pending runs of one
//! operator shared by several workers, each with its own pool (the study runner); the pool
//! itself starts no thread.
//!
//! **Batch independence.** The lane kernels are per lane bitwise equal to the scalar kernels
//! of a run alone, at every SIMD level, so a run's results and histories are bit-identical
//! whether it runs alone ([`crate::run::simulate::simulate`]), in a pool of one or in any pool,
//! whatever its slot, its neighbours, the step of the pool at which it entered or the SIMD
//! level of the kernels.

use std::borrow::Borrow;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::SolverError;
use crate::linalg::banded::{BandedLdlt, SparseRows, SymBanded};
use crate::linalg::lanes::{LaneBlock, SimdLevel};
use crate::model::Model;
use crate::run::envelope::{Envelope, Watch};
use crate::run::observe::{HistoryRecorder, Observer};
use crate::run::simulate::{Loop, Outcome, RunOptions, SolvePath, simulate_with};
use crate::run::view::StepView;
use crate::step::fast::FastStep;
use crate::step::integrator::Integrator;

/// A hash of what fixes a run's track operator (its K, M and C bit by bit, its time step and
/// HHT-α parameter): runs with different keys never share an operator; runs with equal keys
/// almost surely do, and [`run_group`] checks it bitwise before it lets them share one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct OperatorKey(u64);

/// The entries of a banded matrix's lower band, row by row, as bits.
fn band_bits(a: &SymBanded) -> impl Iterator<Item = u64> + '_ {
    let b = a.bandwidth();
    (0..a.n()).flat_map(move |i| (i.saturating_sub(b)..=i).map(move |j| a.get(i, j).to_bits()))
}

fn same_bits(a: &SymBanded, b: &SymBanded) -> bool {
    a.n() == b.n() && a.bandwidth() == b.bandwidth() && band_bits(a).eq(band_bits(b))
}

/// The key of `model`'s track operator.
pub fn operator_key(model: &Model) -> OperatorKey {
    let mut h = DefaultHasher::new();
    let (tr, s) = (&model.track, &model.solver);
    (s.dt.to_bits(), s.alpha.to_bits()).hash(&mut h);
    for a in [&tr.k, &tr.m, &tr.c] {
        (a.n(), a.bandwidth()).hash(&mut h);
        band_bits(a).for_each(|v| v.hash(&mut h));
    }
    OperatorKey(h.finish())
}

/// Whether two models have the same track operator Â = K + a₁C + s·a₀M, bit for bit: the
/// same K, M and C entries and the same bits of the time step and of α. Never approximate: a
/// run shares an operator only where it would have built the very same one alone.
pub fn same_operator(a: &Model, b: &Model) -> bool {
    let (ta, tb) = (&a.track, &b.track);
    a.solver.dt.to_bits() == b.solver.dt.to_bits()
        && a.solver.alpha.to_bits() == b.solver.alpha.to_bits()
        && same_bits(&ta.k, &tb.k)
        && same_bits(&ta.m, &tb.m)
        && same_bits(&ta.c, &tb.c)
}

/// How many runs a group should hold on this CPU: 8 with AVX2 or AVX-512 (one AVX-512 vector
/// or two AVX2 vectors per row of the lane kernels: the same cost per run on the development
/// VM, docs/performance.md), 2 with SSE4.2 only, 1 without SIMD (where more lanes per
/// vector pass cost more per run than runs alone).
pub fn lane_width() -> usize {
    match SimdLevel::detect() {
        SimdLevel::Avx512 | SimdLevel::Avx2 => 8,
        SimdLevel::Sse => 2,
        SimdLevel::Scalar => 1,
    }
}

/// How a pool runs ([`run_pool`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoolOptions {
    /// Most runs stepped at once: the pool's slots (at least 1 is used).
    pub width: usize,
    /// Record each run's time histories ([`Outcome::history`]).
    pub history: bool,
    /// The instruction-set level of the lane kernels; `None` (or a level this CPU lacks) for
    /// the narrowest level that holds the runs in flight ([`SimdLevel::for_lanes`]). Every
    /// level gives the same bits; the choice is for speed and for tests.
    pub simd: Option<SimdLevel>,
    /// Which peaks over many places the runs' envelopes watch.
    pub watch: Watch,
}

impl PoolOptions {
    /// `width` slots, no histories, the SIMD level chosen for the runs in flight, every peak
    /// watched.
    pub fn new(width: usize) -> Self {
        PoolOptions { width, history: false, simd: None, watch: Watch::ALL }
    }

    /// The options of a run alone that matches the pool's runs.
    fn alone(&self) -> RunOptions {
        RunOptions { history: self.history, path: SolvePath::Fast, watch: self.watch }
    }
}

/// Run `models` together where they share an operator: the outcome of each, in order, equal
/// bit for bit to [`crate::run::simulate::simulate_with`] of it alone with the same `options`.
/// Models that do not all share one operator are split into groups that do, run one after the
/// other. Lanes step the fast path only: with [`SolvePath::Reference`] each run steps alone.
pub fn run_group(models: &[&Model], options: RunOptions) -> Vec<Result<Outcome, SolverError>> {
    let mut out: Vec<Option<Result<Outcome, SolverError>>> = (0..models.len()).map(|_| None).collect();
    run_group_with(models, options, |i, r| out[i] = Some(r));
    out.into_iter().map(|r| r.expect("every run of the group is reported")).collect()
}

/// [`run_group`] telling `done(i, outcome)` of the run `models[i]` as its lane retires: each
/// operator class is one pool as wide as the class ([`run_pool`]).
pub fn run_group_with(
    models: &[&Model],
    options: RunOptions,
    mut done: impl FnMut(usize, Result<Outcome, SolverError>),
) {
    if options.path != SolvePath::Fast {
        for (i, model) in models.iter().enumerate() {
            done(i, simulate_with(model, options));
        }
        return;
    }
    let (history, watch) = (options.history, options.watch);
    let mut left: Vec<usize> = (0..models.len()).collect();
    while let Some(&first) = left.first() {
        let (class, rest): (Vec<usize>, Vec<usize>) =
            left.iter().partition(|&&i| same_operator(models[first], models[i]));
        let opts = PoolOptions { width: class.len(), history, simd: None, watch };
        let mut members = class.iter().map(|&i| (i, models[i]));
        run_pool(opts, || members.next(), &mut done);
        left = rest;
    }
}

/// Run the runs that `next` gives, up to `opts.width` at a time over the track operator of
/// the first: `next()` is asked for a run (its caller's index and its model, owned or
/// borrowed) whenever a slot is free, until it answers `None` (it is not asked again), and
/// `done(index, outcome)` is told of each run as its lane retires. The outcomes are bit for
/// bit those of [`crate::run::simulate::simulate`] (or
/// [`crate::run::simulate::simulate_with_history`]) of each run alone. A run whose operator is
/// not the first's ([`same_operator`]) is run alone at once, and so is every run when the
/// operator cannot be factored (each then fails as it would alone).
pub fn run_pool<M: Borrow<Model>>(
    opts: PoolOptions,
    next: impl FnMut() -> Option<(usize, M)>,
    done: impl FnMut(usize, Result<Outcome, SolverError>),
) {
    run_pool_counting(opts, next, done, &AtomicU64::new(0));
}

/// [`run_pool`], adding to `steps` the time steps its lanes take as they take them (one add
/// per step of the pool, its lanes in flight), so that whoever watches a long batch sees the
/// runs in flight progress, not only the runs that ended. The runs a pool hands to
/// [`simulate_with`] alone (another operator, an operator that cannot be factored) are not
/// counted.
pub fn run_pool_counting<M: Borrow<Model>>(
    opts: PoolOptions,
    mut next: impl FnMut() -> Option<(usize, M)>,
    mut done: impl FnMut(usize, Result<Outcome, SolverError>),
    steps: &AtomicU64,
) {
    let Some((index, first)) = next() else { return };
    let op = Operator::of(first.borrow());
    let fac = match op.int.effective_matrix(&op.k, &op.m, &op.c).ldlt() {
        Ok(f) => f,
        Err(_) => {
            done(index, simulate_with(first.borrow(), opts.alone()));
            while let Some((index, model)) = next() {
                done(index, simulate_with(model.borrow(), opts.alone()));
            }
            return;
        }
    };
    let shared = Shared::new(first.borrow(), &fac, opts.simd);
    let mut pool =
        Pool { opts: PoolOptions { width: opts.width.max(1), ..opts }, op, fac: &fac, shared, lanes: Vec::new() };
    pool.admit(index, first, &mut done);
    pool.run(&mut next, &mut done, steps);
}

/// What fixes a pool's operator (as [`same_operator`] compares it), and its integrator.
struct Operator {
    int: Integrator,
    dt: f64,
    alpha: f64,
    k: SymBanded,
    m: SymBanded,
    c: SymBanded,
}

impl Operator {
    fn of(model: &Model) -> Self {
        let (tr, s) = (&model.track, &model.solver);
        let int = Integrator::new(s.dt, s.alpha);
        Operator { int, dt: s.dt, alpha: s.alpha, k: tr.k.clone(), m: tr.m.clone(), c: tr.c.clone() }
    }

    /// Whether `model` has this operator, bit for bit.
    fn matches(&self, model: &Model) -> bool {
        let (tr, s) = (&model.track, &model.solver);
        s.dt.to_bits() == self.dt.to_bits()
            && s.alpha.to_bits() == self.alpha.to_bits()
            && same_bits(&tr.k, &self.k)
            && same_bits(&tr.m, &self.m)
            && same_bits(&tr.c, &self.c)
    }
}

/// The observers of a run alone ([`crate::run::simulate::simulate`]): the envelope, then the history
/// recorder when asked for, in that order.
struct Observers {
    env: Envelope,
    rec: Option<HistoryRecorder>,
}

impl Observers {
    fn new(model: &Model, opts: &PoolOptions) -> Self {
        let rec = opts.history.then(|| HistoryRecorder::new(model));
        Observers { env: Envelope::watching(model, opts.watch), rec }
    }

    fn outcome(self, model: &Model) -> Outcome {
        Outcome { results: self.env.finish(model), history: self.rec.map(|r| r.columns) }
    }
}

impl Observer for Observers {
    fn start(&mut self, model: &Model, k: &BandedLdlt) {
        self.env.start(model, k);
        if let Some(r) = self.rec.as_mut() {
            r.start(model, k);
        }
    }

    fn observe(&mut self, model: &Model, s: &StepView<'_>) {
        self.env.observe(model, s);
        if let Some(r) = self.rec.as_mut() {
            r.observe(model, s);
        }
    }
}

/// One run of a pool.
struct Lane<'f, M: Borrow<Model>> {
    /// Its index in the caller's numbering.
    index: usize,
    lp: Loop<M>,
    fast: FastStep<'f>,
    obs: Observers,
    /// The track vector of the step (scratch between steps).
    un: Vec<f64>,
    /// The run's next step (its own count: 1 at its entry, whatever the pool's).
    step: usize,
}

impl<M: Borrow<Model>> Lane<'_, M> {
    /// The rest of the lane's step once `un` holds u₀: as the loop of a run alone.
    fn finish_step(&mut self, (t, front): (f64, f64)) -> Result<(), SolverError> {
        let step = self.step;
        self.fast.couple(&self.lp.input(), &mut self.un).map_err(|e| e.at_step(step, t))?;
        self.lp.finish((step, t, front), &mut self.un, crate::step::StepSolver::out(&self.fast), &mut [&mut self.obs])
    }

    /// Whether the run has taken all its steps.
    fn ended(&self) -> bool {
        self.step > self.lp.model().solver.steps
    }

    /// The run's outcome once it has taken its steps.
    fn outcome(self) -> Result<Outcome, SolverError> {
        let end = self.lp.end();
        let obs = self.obs;
        let model = self.lp.into_model();
        end.map(|()| obs.outcome(model.borrow()))
    }
}

/// The shared passes of a pool: the lane blocks of the M operand, of h_v at the DOFs C
/// reads, and of the right-hand side (then u₀).
struct Shared<'a> {
    fac: &'a BandedLdlt,
    m: SparseRows,
    c: SparseRows,
    /// The DOFs whose h_v the product with C reads.
    c_cols: Vec<usize>,
    /// The level asked for, if any.
    simd: Option<SimdLevel>,
    x: LaneBlock,
    hv: LaneBlock,
    r: LaneBlock,
}

impl<'a> Shared<'a> {
    fn new(model: &Model, fac: &'a BandedLdlt, simd: Option<SimdLevel>) -> Self {
        let (m, c) = (model.track.m.to_sparse(), model.track.c.to_sparse());
        let c_cols = c.columns();
        let simd = simd.filter(|l| l.is_available());
        let z = || LaneBlock::zeros(0, 1);
        Shared { fac, m, c, c_cols, simd, x: z(), hv: z(), r: z() }
    }

    /// Size the blocks for `lanes` lanes (when the number in flight changed).
    fn fit(&mut self, lanes: usize) {
        let n = self.fac.n();
        if (self.x.n(), self.x.lanes()) != (n, lanes) {
            let level = self.simd.unwrap_or_else(|| SimdLevel::for_lanes(lanes));
            let z = || LaneBlock::zeros_at(n, lanes, level).expect("the level is available");
            (self.x, self.hv, self.r) = (z(), z(), z());
        }
    }

    /// Gather the lanes' operands from their motions.
    fn gather<M: Borrow<Model>>(&mut self, lanes: &[Lane<'_, M>]) {
        let xa: Vec<&[f64]> = lanes.iter().map(|lane| lane.lp.track.inertia_history()).collect();
        self.x.gather(&xa);
        if 2 * self.c_cols.len() > self.x.n() {
            let hv: Vec<&[f64]> = lanes.iter().map(|lane| lane.lp.track.hv()).collect();
            self.hv.gather(&hv);
            return;
        }
        for (l, lane) in lanes.iter().enumerate() {
            let hv = lane.lp.track.hv();
            for &j in &self.c_cols {
                self.hv.set(j, l, hv[j]);
            }
        }
    }

    /// u₀ = Â⁻¹(M·x_a + C·h_v) of every lane, as `Loop::track_rhs` and the fast path's solve
    /// of a run alone.
    fn solve(&mut self) {
        self.m.mul_lanes(&self.x, &mut self.r);
        self.c.mul_add_lanes(&self.hv, &mut self.r);
        self.fac.solve_lanes(&mut self.r);
    }
}

/// A pool in flight: its operator, the factor of Â, the shared passes and the lanes.
struct Pool<'f, M: Borrow<Model>> {
    opts: PoolOptions,
    op: Operator,
    fac: &'f BandedLdlt,
    shared: Shared<'f>,
    lanes: Vec<Lane<'f, M>>,
}

impl<'f, M: Borrow<Model>> Pool<'f, M> {
    /// Start run `index` in a free slot, from its static state (told to its observers), or
    /// report it: failed at its start, or run alone when its operator is not the pool's.
    fn admit(&mut self, index: usize, model: M, done: &mut impl FnMut(usize, Result<Outcome, SolverError>)) {
        if !self.op.matches(model.borrow()) {
            done(index, simulate_with(model.borrow(), self.opts.alone()));
            return;
        }
        let mut obs = Observers::new(model.borrow(), &self.opts);
        let ndof = model.borrow().track.ndof;
        match Loop::start(model, self.op.int, &mut [&mut obs], SolvePath::Fast) {
            Ok(lp) => {
                lp.tell_static(&mut [&mut obs]);
                let lane = Lane { index, lp, fast: FastStep::new(self.fac), obs, un: vec![0.0; ndof], step: 1 };
                self.lanes.push(lane);
            }
            Err(e) => done(index, Err(e)),
        }
    }

    /// Fill the free slots from `next` and step the lanes until `next` is exhausted and every
    /// lane has retired.
    fn run(
        &mut self,
        next: &mut impl FnMut() -> Option<(usize, M)>,
        done: &mut impl FnMut(usize, Result<Outcome, SolverError>),
        steps: &AtomicU64,
    ) {
        let mut exhausted = false;
        loop {
            while !exhausted && self.lanes.len() < self.opts.width {
                match next() {
                    Some((index, model)) => self.admit(index, model, done),
                    None => exhausted = true,
                }
            }
            self.retire_ended(done);
            if !exhausted && self.lanes.len() < self.opts.width {
                continue;
            }
            if self.lanes.is_empty() {
                return;
            }
            let stepped = self.lanes.len() as u64;
            self.step(done);
            steps.fetch_add(stepped, Ordering::Relaxed);
        }
    }

    /// Report and remove the lanes whose runs have taken all their steps, keeping the
    /// others in order.
    fn retire_ended(&mut self, done: &mut impl FnMut(usize, Result<Outcome, SolverError>)) {
        let mut k = 0;
        while k < self.lanes.len() {
            if self.lanes[k].ended() {
                let lane = self.lanes.remove(k);
                done(lane.index, lane.outcome());
            } else {
                k += 1;
            }
        }
    }

    /// One step of every lane: each its own step number; a lane that fails is reported and
    /// removed.
    fn step(&mut self, done: &mut impl FnMut(usize, Result<Outcome, SolverError>)) {
        let times: Vec<(f64, f64)> = self.lanes.iter_mut().map(|lane| lane.lp.begin(lane.step)).collect();
        match &mut self.lanes[..] {
            // One run in flight (and no level asked for): the scalar passes of a run alone, on
            // its own vectors. The same bits as a lane of one; no copies into and out of the
            // blocks, and the scalar product is faster than the lane kernel at one lane.
            [lane] if self.shared.simd.is_none() => {
                lane.lp.track_rhs(&mut lane.un);
                self.fac.solve_in_place(&mut lane.un);
            }
            lanes => {
                self.shared.fit(lanes.len());
                self.shared.gather(lanes);
                self.shared.solve();
                self.shared.r.scatter(&mut lanes.iter_mut().map(|lane| &mut lane.un[..]).collect::<Vec<_>>());
            }
        }
        let mut failed = Vec::new();
        for (l, lane) in self.lanes.iter_mut().enumerate() {
            match lane.finish_step(times[l]) {
                Ok(()) => lane.step += 1,
                Err(e) => failed.push((l, e)),
            }
        }
        for (l, e) in failed.into_iter().rev() {
            done(self.lanes.remove(l).index, Err(e));
        }
    }
}

#[cfg(test)]
mod tests;
