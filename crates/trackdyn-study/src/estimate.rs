//! The cost of a study before it runs (`trackdyn plan`, Python's `trackdyn.plan`): the time
//! steps of every run (each validated model knows its time step and duration), and from them
//! and a measured cost per run-step an estimate of the CPU time and of the wall time on a
//! number of threads, by playing out the runner's schedule ([`crate::runner`]): its workers
//! take the runs from its own queues, one per track operator, into lane pools that admit the
//! next run as a lane frees up, each step priced at the pool's occupancy. Runs far longer than
//! the others are named, since they decide the wall time. The same schedule, as the run-steps
//! its pools take against its time ([`Forecast`]), gives a running batch its ETA.
//!
//! The cost of a run-step is proportional to the track's DOFs (docs/performance.md: linear in
//! track length) and depends on how many runs share the passes over the operator's factor; the
//! train adds a cost per step for each wheel with a mass beyond the first, each contact spring
//! and each moving force, the same in any group.
//! The constants are CPU time measured on the development machine class (2 cores of an AMD
//! EPYC, `nproc` = 2), see [`COST`]; the check is
//! `scripts/plan_estimate_check.sh`, which runs shipped studies and prints the estimate beside
//! the measured time.

use rayon::prelude::*;
use serde::Serialize;
use trackdyn_solver::run::batch::OperatorKey;

use crate::runner::entry::{Entry, plan_entry, plan_groups};
use crate::runner::queue::{Queues, Task};
use crate::sweep::Study;

/// Measured costs: CPU seconds per time step and per track DOF of a run, by the number of
/// runs stepped together in its lane group, and per run and DOF for its set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostModel {
    /// Per run-step and DOF \[s\] for a group of 1, 2, 3–4, 5–8 and more runs.
    pub per_dof_step: [f64; 4],
    /// Per run and DOF for the set-up (validation, factorisation, static start) \[s\].
    pub per_dof_run: f64,
    /// Per run whatever its size (the runner's bookkeeping: its model built from the study, its
    /// row collected and written) \[s\].
    pub per_run: f64,
    /// Per run-step and wheel that carries a mass beyond a run's first (its coupling to the
    /// track, its share of the dense vehicle system, its result columns), whatever the group
    /// \[s\]. The first is in `per_dof_step`, measured on the report's quarter car.
    pub per_wheel_step: f64,
    /// Per run-step and wheel on a contact spring, on top of `per_wheel_step` (the Newton
    /// iterations of its law, its wheel's own body DOF) \[s\].
    pub per_spring_step: f64,
    /// Per run-step and moving force (a wheel without a mass: its load placed on the rail) \[s\].
    pub per_force_step: f64,
}

/// The costs of the development machine class, refitted to the current build on the quiet
/// 2-core VM (docs/performance.md, "Cost before running"): the CPU times per run-step of
/// `target/release/examples/bench_group` by group size (22.5, 13.8, 9.4 and 7.8 µs per run-step
/// for groups of 1, 2, 4 and 8 over the report's 2212 DOFs) times 1.16, the factor the rigid
/// sweep `figures-6-7` measured by `scripts/plan_estimate_check.sh` needed (a whole run does
/// more than the bench's stepping: the observers of every result column); the run's
/// bookkeeping from the 10,000 short runs of `examples/ten-thousand-runs.json`, the term per
/// wheel from the car build-up, the term per contact spring from the four Hertz studies
/// (`roughness/cosine-dip`, `seed-report/figure-7-hertz`, `roughness/german-low-monte-carlo`,
/// `roughness/wheel-flat`) with the runner's schedule played out (as `estimate` does: 0.8 µs); the
/// set-up and the moving forces' terms as measured before (the HSLM-A subset's estimate is
/// 1.04 times its CPU time on two threads).
pub const COST: CostModel = CostModel {
    per_dof_step: [1.18e-8, 7.2e-9, 4.9e-9, 4.1e-9],
    per_dof_run: 2.8e-6,
    per_run: 5e-4,
    per_wheel_step: 1.6e-6,
    per_spring_step: 8e-7,
    per_force_step: 4.8e-7,
};

impl CostModel {
    /// No cost at all: a base for tests that price one term.
    pub const ZERO: CostModel = CostModel {
        per_dof_step: [0.0; 4],
        per_dof_run: 0.0,
        per_run: 0.0,
        per_wheel_step: 0.0,
        per_spring_step: 0.0,
        per_force_step: 0.0,
    };

    /// The cost of one run-step per DOF \[s\] in a group of `lanes` runs.
    pub fn per_dof_step(&self, lanes: usize) -> f64 {
        match lanes {
            0 | 1 => self.per_dof_step[0],
            2 => self.per_dof_step[1],
            3 | 4 => self.per_dof_step[2],
            _ => self.per_dof_step[3],
        }
    }

    /// The cost of one run-step of the train of a run \[s\]: its wheels beyond the first,
    /// contact springs and moving forces (the same in any group: each lane steps its own train).
    fn per_train_step(&self, e: &Entry) -> f64 {
        f64::from(e.wheels.saturating_sub(1)) * self.per_wheel_step
            + f64::from(e.springs) * self.per_spring_step
            + f64::from(e.forces) * self.per_force_step
    }

    /// The CPU time of a run stepped in a group of `lanes` runs, set-up included \[s\].
    fn run_s(&self, e: &Entry, lanes: usize) -> f64 {
        e.cost * self.per_dof_step(lanes) + e.steps as f64 * self.per_train_step(e) + set_up(e, self)
    }

    /// The CPU time of one step of a run in a pool of `lanes` runs \[s\]: its track's DOFs at
    /// the pool's cost per DOF-step, and its train's terms.
    fn step_s(&self, e: &Entry, lanes: usize) -> f64 {
        let dofs = if e.steps == 0 { 0.0 } else { e.cost / e.steps as f64 };
        dofs * self.per_dof_step(lanes) + self.per_train_step(e)
    }
}

/// A run whose steps × DOFs are far above the median run's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LongRun {
    /// Index of the run in the study.
    pub index: usize,
    /// Its time steps.
    pub steps: u64,
    /// Its cost over the median run's cost [-].
    pub ratio: f64,
}

/// The estimated cost of a study, or of the runs of one shard of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Runs estimated (those whose models validate).
    pub runs: usize,
    /// Time steps of all these runs together.
    pub run_steps: u64,
    /// Time steps of the shortest, the median and the longest run.
    pub steps_min: u64,
    /// See `steps_min`.
    pub steps_median: u64,
    /// See `steps_min`.
    pub steps_max: u64,
    /// Lane groups of up to `lane_width` runs sharing an operator, longest first: a count of
    /// the pools' worth of runs (the runner refills a pool's free lanes from its operator's
    /// queue, so a pool may hold more runs over its life).
    pub groups: usize,
    /// Most runs per group (the SIMD lane width of this machine, or as asked).
    pub lane_width: usize,
    /// Estimated CPU time on `threads` threads \[s\] (more threads serve an operator's runs in
    /// more pools, each less full at its end).
    pub cpu_s: f64,
    /// Threads of the estimate.
    pub threads: usize,
    /// Estimated wall time on `threads` threads \[s\]: when the last worker of the played-out
    /// schedule ends (module docs).
    pub wall_s: f64,
    /// The runs costing more than [`LONG_RUN_RATIO`] times the median run, longest first.
    pub long_runs: Vec<LongRun>,
}

/// A run costing more than this many times the median run is named in the plan.
pub const LONG_RUN_RATIO: f64 = 4.0;

/// The estimate for the runs `indices` of `study` with groups of at most `lane_width` runs on
/// `threads` threads, at the costs `cost`.
pub fn estimate(study: &Study, indices: &[usize], lane_width: usize, threads: usize, cost: &CostModel) -> Estimate {
    let entries: Vec<_> = indices.par_iter().map(|&i| plan_entry(&study.runs[i])).collect();
    let keyed: Vec<_> = entries.iter().map(|e| (e.cost, e.key)).collect();
    let groups = plan_groups(&keyed, lane_width.max(1)).into_iter().filter(|g| entries[g[0]].key.is_some()).count();
    let threads = threads.max(1);
    let Schedule { cpu_s, wall_s, .. } = play_out(&entries, &keyed, lane_width.max(1), threads, cost);
    let valid: Vec<usize> = (0..entries.len()).filter(|&k| entries[k].key.is_some()).collect();
    let mut steps: Vec<u64> = valid.iter().map(|&k| entries[k].steps).collect();
    steps.sort_unstable();
    // A run's own cost, to compare runs: alone, without set-up.
    let alone = |k: usize| cost.run_s(&entries[k], 1) - set_up(&entries[k], cost);
    let mut costs: Vec<f64> = valid.iter().map(|&k| alone(k)).collect();
    costs.sort_by(f64::total_cmp);
    let median_cost = costs.get(costs.len() / 2).copied().unwrap_or(0.0);
    let mut long_runs: Vec<LongRun> = valid
        .iter()
        .filter(|&&k| median_cost > 0.0 && alone(k) > LONG_RUN_RATIO * median_cost)
        .map(|&k| LongRun { index: indices[k], steps: entries[k].steps, ratio: alone(k) / median_cost })
        .collect();
    long_runs.sort_by(|a, b| b.ratio.total_cmp(&a.ratio).then(a.index.cmp(&b.index)));
    Estimate {
        runs: valid.len(),
        run_steps: steps.iter().sum(),
        steps_min: steps.first().copied().unwrap_or(0),
        steps_median: steps.get(steps.len() / 2).copied().unwrap_or(0),
        steps_max: steps.last().copied().unwrap_or(0),
        groups,
        lane_width: lane_width.max(1),
        cpu_s,
        threads,
        wall_s,
        long_runs,
    }
}

/// The runner's schedule played out on the estimated costs: the CPU and wall time of
/// `entries` (`keyed`: their costs and operator keys, as the runner queues them) on `threads`
/// workers with pools of `width` lanes, and its progress. The workers take their tasks from the
/// runner's own queues ([`Queues`]: a run without an operator alone, or a queue to serve), a
/// pool admits its queue's next run whenever a lane is free (the run's set-up on the worker's
/// clock) and steps its lanes at the cost of its occupancy until one retires. The worker whose
/// clock is earliest acts first, so the queues hand out their runs in the order the runner's
/// workers would ask for them.
fn play_out(
    entries: &[Entry],
    keyed: &[(f64, Option<OperatorKey>)],
    width: usize,
    threads: usize,
    cost: &CostModel,
) -> Schedule {
    let queues = Queues::new(keyed);
    let mut workers: Vec<Worker> = (0..threads).map(|_| Worker::default()).collect();
    let mut cpu = 0.0;
    let mut spans = Vec::new();
    while let Some(w) = workers.iter_mut().filter(|w| !w.done).min_by(|a, b| a.clock.total_cmp(&b.clock)) {
        let (spent, run_steps) = w.act(&queues, entries, width, cost);
        if run_steps > 0 {
            spans.push((w.clock, w.clock + spent, run_steps));
        }
        w.clock += spent;
        cpu += spent;
    }
    let wall_s = workers.iter().map(|w| w.clock).fold(0.0, f64::max);
    Schedule { cpu_s: cpu, wall_s, forecast: Forecast::of_moves(&spans) }
}

/// What [`play_out`] gives.
struct Schedule {
    cpu_s: f64,
    wall_s: f64,
    forecast: Forecast,
}

/// The progress of a played-out schedule: the run-steps its pools have taken against its time,
/// for an ETA that knows the schedule's shape. A batch whose long runs end alone takes its
/// last run-steps far slower than its first (one lane on one thread, against full pools on
/// every thread), so the time left is not the run-steps left at the rate so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Forecast {
    /// (time \[s\], run-steps taken by then), both increasing, from (0, 0); empty for a batch
    /// without steps.
    points: Vec<(f64, f64)>,
}

impl Forecast {
    /// No forecast (an ETA falls back on the rate of the time steps so far).
    pub const NONE: Forecast = Forecast { points: Vec::new() };

    /// The forecast of the runs a runner is about to run (`keyed`: their costs and operator
    /// keys, as it queues them), as [`estimate`] plays them out.
    pub(crate) fn of_entries(
        entries: &[Entry],
        keyed: &[(f64, Option<OperatorKey>)],
        width: usize,
        threads: usize,
        cost: &CostModel,
    ) -> Forecast {
        play_out(entries, keyed, width.max(1), threads.max(1), cost).forecast
    }

    /// The curve of the moves `spans` of a schedule's workers (start \[s\], end \[s\],
    /// run-steps taken at an even pace between them; all at once at a move of no time), in any
    /// order.
    pub fn of_moves(spans: &[(f64, f64, u64)]) -> Forecast {
        if spans.is_empty() {
            return Forecast::default();
        }
        // (time, change of the pace [run-steps/s], run-steps taken at once)
        let mut events: Vec<(f64, f64, f64)> = Vec::with_capacity(2 * spans.len());
        for &(a, b, n) in spans {
            if b > a {
                let pace = n as f64 / (b - a);
                events.extend([(a, pace, 0.0), (b, -pace, 0.0)]);
            } else {
                events.push((a, 0.0, n as f64));
            }
        }
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (mut t, mut pace, mut taken) = (0.0, 0.0, 0.0);
        let mut points = vec![(0.0, 0.0)];
        for (at, change, jump) in events {
            taken += pace * (at - t) + jump;
            (t, pace) = (at, pace + change);
            points.push((t, taken));
        }
        Forecast { points }
    }

    /// The schedule's time when it had taken `run_steps` \[s\]: interpolated along the curve,
    /// its end beyond it.
    fn time_at(&self, run_steps: f64) -> f64 {
        let Some(k) = self.points.iter().position(|p| p.1 >= run_steps) else {
            return self.points.last().map_or(0.0, |p| p.0);
        };
        if k == 0 {
            return 0.0;
        }
        let ((t0, s0), (t1, s1)) = (self.points[k - 1], self.points[k]);
        if s1 > s0 { t0 + (t1 - t0) * (run_steps - s0) / (s1 - s0) } else { t1 }
    }

    /// The seconds left of a batch that has taken `run_steps` in `elapsed_s`: the schedule's
    /// time left from where it had taken as many, at the pace the batch has kept against it
    /// (`elapsed_s` over the schedule's time there). `None` while the schedule had taken none
    /// by then (nothing to compare the pace with) or for a batch without steps.
    pub fn eta_s(&self, run_steps: u64, elapsed_s: f64) -> Option<f64> {
        let end = self.points.last()?.0;
        let at = self.time_at(run_steps as f64);
        (at > 0.0).then(|| (end - at).max(0.0) * elapsed_s / at)
    }
}

/// A worker of [`play_out`]: its clock \[s\], the queue it serves and its pool's lanes (run,
/// steps left).
#[derive(Default)]
struct Worker {
    clock: f64,
    serving: Option<usize>,
    /// The served queue answered that it is empty (it is not asked again, as in a pool).
    exhausted: bool,
    lanes: Vec<(usize, u64)>,
    /// No task is left for it.
    done: bool,
}

impl Worker {
    /// The worker's next move, as the runner's worker makes it: take a task, or admit a run
    /// into a free lane of its pool, or step the pool until a lane retires, or leave an empty
    /// queue. Returns the CPU time it spent \[s\] and the run-steps its lanes took.
    fn act(&mut self, queues: &Queues, entries: &[Entry], width: usize, cost: &CostModel) -> (f64, u64) {
        let Some(q) = self.serving else {
            match queues.take() {
                None => self.done = true,
                Some(Task::Alone(k)) => return (set_up(&entries[k], cost), 0),
                Some(Task::Serve(q)) => (self.serving, self.exhausted) = (Some(q), false),
            }
            return (0.0, 0);
        };
        // One run admitted per move: while it is set up, the other workers draw from the
        // queues too (two workers starting on one queue share its runs).
        if !self.exhausted && self.lanes.len() < width {
            match queues.pop(q) {
                Some(k) => {
                    self.lanes.push((k, entries[k].steps));
                    return (set_up(&entries[k], cost), 0);
                }
                None => self.exhausted = true,
            }
        }
        let Some(steps) = self.lanes.iter().map(|l| l.1).min() else {
            queues.leave(q);
            self.serving = None;
            return (0.0, 0);
        };
        let n = self.lanes.len();
        let spent = steps as f64 * self.lanes.iter().map(|&(k, _)| cost.step_s(&entries[k], n)).sum::<f64>();
        for lane in &mut self.lanes {
            lane.1 -= steps;
        }
        self.lanes.retain(|l| l.1 > 0);
        (spent, steps * n as u64)
    }
}

/// The set-up CPU time of a run \[s\]: per DOF (its cost over its steps), and per run.
fn set_up(e: &Entry, cost: &CostModel) -> f64 {
    if e.steps == 0 { 0.0 } else { e.cost / e.steps as f64 * cost.per_dof_run + cost.per_run }
}

/// A duration for people: "0.4 s", "42 s", "3.5 min", "2.1 h".
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        "?".to_string()
    } else if s < 10.0 {
        format!("{s:.1} s")
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// A count with thousands separators: 1783538 → "1,783,538".
fn count(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

impl Estimate {
    /// The estimate as lines of text for `trackdyn plan`; runs are described by `describe`
    /// (their index → the swept values). At most three long runs are named.
    pub fn lines(&self, describe: impl Fn(usize) -> String) -> Vec<String> {
        let mut out = vec![format!(
            "  estimate: {} run-steps ({} to {} steps per run, median {}) in {} lane groups of up to {} runs",
            count(self.run_steps),
            count(self.steps_min),
            count(self.steps_max),
            count(self.steps_median),
            self.groups,
            self.lane_width,
        )];
        out.push(format!(
            "  about {} of CPU, {} on {} thread{} (costs measured on the 2-core development VM: docs/performance.md)",
            duration(self.cpu_s),
            duration(self.wall_s),
            self.threads,
            if self.threads == 1 { "" } else { "s" },
        ));
        if !self.long_runs.is_empty() {
            out.push(format!(
                "  warning: {} run{} cost{} more than {} times the median run:",
                self.long_runs.len(),
                if self.long_runs.len() == 1 { "" } else { "s" },
                if self.long_runs.len() == 1 { "s" } else { "" },
                LONG_RUN_RATIO,
            ));
            for r in self.long_runs.iter().take(3) {
                out.push(format!(
                    "    run {} ({}): {} steps, {:.1}x the median",
                    r.index,
                    describe(r.index),
                    count(r.steps),
                    r.ratio
                ));
            }
            if self.long_runs.len() > 3 {
                out.push(format!("    and {} more", self.long_runs.len() - 3));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_counts_read_as_people_write_them() {
        assert_eq!(duration(0.42), "0.4 s");
        assert_eq!(duration(42.4), "42 s");
        assert_eq!(duration(210.0), "3.5 min");
        assert_eq!(duration(9000.0), "2.5 h");
        assert_eq!(count(1_783_538), "1,783,538");
        assert_eq!(count(999), "999");
        assert_eq!(count(1000), "1,000");
    }

    /// A 6 m rail on pads with a given time step of 1e-4 s: runs at 40, 41, 42 and 43 m/s
    /// share the operator (same track, dt and integrator), the run at 5 m/s too; the speeds set
    /// the durations. With costs of 1 s per DOF-step whatever the group, the CPU estimate is
    /// the steps × DOFs of the runs, however they are grouped.
    fn study(speeds: &[f64]) -> Study {
        let d = tempfile::tempdir().unwrap();
        let model = serde_json::json!({
            "track": {"length": 6.0, "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                      "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
            "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]},
            "solver": {"time_step": 1.0e-4}
        });
        let spec = serde_json::json!({"name": "e", "model": model,
            "sweep": {"parameter": "train.speed", "values": speeds}});
        let f = d.path().join("s.json");
        std::fs::write(&f, spec.to_string()).unwrap();
        Study::load(&f).unwrap()
    }

    #[test]
    fn steps_groups_and_long_runs_of_a_study() {
        let s = study(&[40.0, 41.0, 42.0, 43.0, 5.0]);
        let all: Vec<usize> = (0..5).collect();
        let unit = CostModel { per_dof_step: [1.0; 4], ..CostModel::ZERO };
        let models: Vec<_> = s.runs.iter().map(|r| r.params.validate().unwrap()).collect();
        let steps: Vec<u64> = models.iter().map(|m| m.solver().steps() as u64).collect();
        let dof = models[0].track().ndof() as f64;
        // The wheel crosses 6 m: 6/V s at 1e-4 s a step, so 8 times the steps at 5 m/s as at 40.
        let ratio = steps[4] as f64 / steps[0] as f64;
        assert!((ratio - 8.0).abs() < 0.01, "{steps:?}");
        let e = estimate(&s, &all, 8, 1, &unit);
        assert_eq!((e.runs, e.groups, e.lane_width), (5, 1, 8));
        assert_eq!(e.run_steps, steps.iter().sum::<u64>());
        assert_eq!((e.steps_min, e.steps_max), (steps[3], steps[4]));
        assert!((e.cpu_s / (e.run_steps as f64 * dof) - 1.0).abs() < 1e-12);
        // The 5 m/s run costs 8 times the median run (41 m/s, the third cheapest): it is named,
        // alone.
        assert_eq!(e.long_runs.len(), 1);
        assert_eq!((e.long_runs[0].index, e.long_runs[0].steps), (4, steps[4]));
        assert!((e.long_runs[0].ratio - steps[4] as f64 / steps[1] as f64).abs() < 1e-12);
        // Groups of two: three groups (the long run with the next, then two pairs); on two
        // threads the long run's group sets the wall time.
        let e2 = estimate(&s, &all, 2, 2, &unit);
        assert_eq!(e2.groups, 3);
        assert_eq!(e2.cpu_s, e.cpu_s);
        assert!((e2.wall_s / ((steps[4] + steps[0]) as f64 * dof) - 1.0).abs() < 1e-12, "{e2:?}");
        // A shard's runs only.
        let e3 = estimate(&s, &[0, 1], 8, 1, &unit);
        assert_eq!((e3.runs, e3.run_steps, e3.long_runs.len()), (2, steps[0] + steps[1], 0));
    }

    /// The runner's schedule, derived by hand from its rules: four runs of one operator
    /// (40 to 43 m/s, so steps S0 > S1 > S2 > S3), a set-up of 1 s each, a cost per DOF-step
    /// that falls with the pool's occupancy. On two threads both workers serve the one queue,
    /// admitting one run at a time in turn (r0 and r2 to the first, r1 and r3 to the second),
    /// so each pool steps two lanes until its shorter run ends and its longer one alone; on one
    /// thread one pool takes all four, and steps 4, 3, 2 and 1 lanes as they end.
    #[test]
    fn the_estimate_plays_out_the_runners_pools() {
        let s = study(&[40.0, 41.0, 42.0, 43.0]);
        let all: Vec<usize> = (0..4).collect();
        let c = [4e-6, 2e-6, 1.5e-6, 1e-6];
        let cost = CostModel { per_dof_step: c, per_run: 1.0, ..CostModel::ZERO };
        let models: Vec<_> = s.runs.iter().map(|r| r.params.validate().unwrap()).collect();
        let st: Vec<f64> = models.iter().map(|m| m.solver().steps() as f64).collect();
        let dof = models[0].track().ndof() as f64;
        assert!(st[0] > st[1] && st[1] > st[2] && st[2] > st[3], "{st:?}");
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;

        let e2 = estimate(&s, &all, 8, 2, &cost);
        let first = 2.0 + 2.0 * st[2] * dof * c[1] + (st[0] - st[2]) * dof * c[0];
        let second = 2.0 + 2.0 * st[3] * dof * c[1] + (st[1] - st[3]) * dof * c[0];
        assert!(close(e2.wall_s, first.max(second)), "{e2:?}: {first} | {second}");
        assert!(close(e2.cpu_s, first + second), "{e2:?}");

        let e1 = estimate(&s, &all, 8, 1, &cost);
        let lanes =
            4.0 * st[3] * c[2] + 3.0 * (st[2] - st[3]) * c[2] + 2.0 * (st[1] - st[2]) * c[1] + (st[0] - st[1]) * c[0];
        let one = 4.0 + dof * lanes;
        assert!(close(e1.cpu_s, one) && close(e1.wall_s, one), "{e1:?}: {one}");
        // Two pools of two lanes cost more CPU than one of four, and end sooner.
        assert!(e2.cpu_s > e1.cpu_s && e2.wall_s < e1.wall_s);
    }

    /// Two runs of one operator (20 and 40 m/s, so S0 ≈ 2·S1 steps) on one thread, without
    /// set-up costs: one pool steps both lanes until the shorter ends, at 2·dof·c₂ s a step,
    /// then the longer alone at dof·c₁ s a step, three times slower per run-step. The curve
    /// reaches 2·S1 run-steps at the first phase's end and S0 + S1 at the second's; halfway
    /// through the first phase the forecast's ETA is the schedule's time left, scaled by the
    /// batch's pace against it (here twice as slow), where a rate of run-steps would promise
    /// the rest at the first phase's pace.
    #[test]
    fn the_forecast_foresees_a_run_ending_alone() {
        let s = study(&[20.0, 40.0]);
        let c = [3e-6, 1e-6, 1e-6, 1e-6];
        let cost = CostModel { per_dof_step: c, ..CostModel::ZERO };
        let entries: Vec<Entry> = s.runs.iter().map(plan_entry).collect();
        let (s0, s1) = (entries[0].steps as f64, entries[1].steps as f64);
        let dof = entries[0].cost / s0;
        assert!(s0 > s1 && s1 > 0.0, "{s0} {s1}");
        let keyed: Vec<_> = entries.iter().map(|e| (e.cost, e.key)).collect();
        let f = Forecast::of_entries(&entries, &keyed, 8, 1, &cost);
        let first = s1 * 2.0 * dof * c[1];
        let end = first + (s0 - s1) * dof * c[0];
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
        assert!(close(f.time_at(2.0 * s1), first), "{f:?}");
        assert!(close(f.time_at(s0 + s1), end), "{f:?}");
        // Halfway through the first phase: the schedule's time there, and twice the time
        // left at a pace twice as slow.
        let mid = 0.5 * s1 * 2.0 * dof * c[1];
        assert!(close(f.time_at(s1), mid));
        let eta = f.eta_s(s1 as u64, 2.0 * mid).expect("an eta");
        assert!(close(eta, 2.0 * (end - mid)), "{eta} against {}", 2.0 * (end - mid));
        let at_rate = s0 * 2.0 * mid / s1;
        assert!(eta > 1.5 * at_rate, "{eta} against the rate's {at_rate}");
        // Before any step there is nothing to scale by; past the end, nothing is left.
        assert_eq!(f.eta_s(0, 1.0), None);
        assert_eq!(f.eta_s((s0 + s1) as u64, 5.0), Some(0.0));
        assert_eq!(Forecast::NONE.eta_s(10, 1.0), None);
    }

    /// One run of `vehicles` (and `contact`, if any) on the 6 m rail of [`study`], at 40 m/s.
    fn train_study(vehicles: serde_json::Value, contact: Option<serde_json::Value>) -> Study {
        let d = tempfile::tempdir().unwrap();
        let mut train = serde_json::json!({"speed": 40.0, "vehicles": vehicles});
        if let Some(c) = contact {
            train["contact"] = c;
        }
        let model = serde_json::json!({
            "track": {"length": 6.0, "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                      "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
            "train": train,
            "solver": {"time_step": 1.0e-4}
        });
        let spec = serde_json::json!({"name": "t", "model": model,
            "sweep": {"parameter": "train.speed", "values": [40.0]}});
        let f = d.path().join("s.json");
        std::fs::write(&f, spec.to_string()).unwrap();
        Study::load(&f).unwrap()
    }

    #[test]
    fn wheels_beyond_the_first_springs_and_moving_forces_are_priced_per_step() {
        // Costs of 1 s per wheel-step beyond the first, 10 per spring-step, 100 per
        // moving-force-step, nothing else: each run's CPU is its steps times its train's price.
        let c = CostModel { per_wheel_step: 1.0, per_spring_step: 10.0, per_force_step: 100.0, ..CostModel::ZERO };
        let sprung = serde_json::json!([{"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0,
            "stiffness": 1.18e6, "damping": 3.92e4, "wheel_mass": 1780.0}]);
        let bogie = serde_json::json!([{"type": "bogie", "load": 1.5e5, "mass": 3040.0, "pitch_inertia": 1500.0,
            "wheelbase": 2.5, "primary_stiffness": 1.18e6, "primary_damping": 3.92e4, "wheel_mass": 1780.0}]);
        let force = serde_json::json!([{"type": "moving_force", "load": 1.0e5}]);
        let linear = serde_json::json!({"law": "linear", "stiffness": 1.0e9});
        let cases = [
            // The report's quarter car: its one wheel is in the per-DOF cost.
            (train_study(sprung.clone(), None), 0.0),
            // On a contact spring: the spring.
            (train_study(sprung, Some(linear.clone())), 10.0),
            // A bogie: its second wheel; with springs, both springs too.
            (train_study(bogie.clone(), None), 1.0),
            (train_study(bogie, Some(linear)), 21.0),
            // A moving force: no wheel with a mass, one force.
            (train_study(force, None), 100.0),
        ];
        for (s, per_step) in &cases {
            let e = estimate(s, &[0], 8, 1, &c);
            assert_eq!(e.runs, 1);
            assert!((e.cpu_s - per_step * e.run_steps as f64).abs() < 1e-9 * e.cpu_s.max(1.0), "{per_step}: {e:?}");
        }
    }

    #[test]
    fn the_plan_text_names_the_long_runs() {
        let e = Estimate {
            runs: 3,
            run_steps: 1_200_000,
            steps_min: 100_000,
            steps_median: 100_000,
            steps_max: 1_000_000,
            groups: 2,
            lane_width: 8,
            cpu_s: 95.0,
            threads: 2,
            wall_s: 80.0,
            long_runs: vec![LongRun { index: 2, steps: 1_000_000, ratio: 10.0 }],
        };
        let got = e.lines(|i| format!("train.speed = {}", 10 * i));
        assert_eq!(
            got[0],
            "  estimate: 1,200,000 run-steps (100,000 to 1,000,000 steps per run, median 100,000) in 2 lane groups of up to 8 runs"
        );
        assert!(got[1].starts_with("  about 95 s of CPU, 80 s on 2 threads"), "{}", got[1]);
        assert_eq!(got[2], "  warning: 1 run costs more than 4 times the median run:");
        assert_eq!(got[3], "    run 2 (train.speed = 20): 1,000,000 steps, 10.0x the median");
        assert_eq!(got.len(), 4);
    }

    #[test]
    fn the_group_size_picks_its_cost() {
        let c = CostModel { per_dof_step: [1.0, 2.0, 3.0, 4.0], ..CostModel::ZERO };
        let got: Vec<f64> = [1, 2, 3, 4, 5, 8, 16].iter().map(|&w| c.per_dof_step(w)).collect();
        assert_eq!(got, [1.0, 2.0, 3.0, 3.0, 4.0, 4.0, 4.0]);
    }
}
