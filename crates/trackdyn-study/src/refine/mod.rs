//! Adaptive refinement: runs added around the local extrema of result columns along one swept
//! parameter, until each extremum is located within a tolerance. [`spec`] checks the `refine`
//! block, [`search`] is the one-dimensional peak search; this module drives the rounds above
//! the runner.
//!
//! The study's sweep runs first (round 0). Then, round after round, within every group of runs
//! that share the values of the other swept parameters: the group's ok runs are sorted along
//! the refined parameter `x`; every interior local extremum of each named column that is not
//! yet located gets one new run inside its bracket, placed by [`search::next_x`].
//! A group stops when all its extrema are located or it has had `max_runs` added runs (the
//! proposals of a round past the budget are dropped in their fixed order).
//!
//! Every step uses the recorded results and IEEE arithmetic only, so a study gives the same
//! runs on any machine and thread count. Refined runs are ordinary rows (their round in the
//! `refine_round` column) and are checkpointed like any run: a resumed refinement replays the
//! rounds from the recorded results, finds their runs done, and goes on where it stopped. With
//! `--shard`, only the shard's sweep runs are run; refinement needs the whole sweep, so it runs
//! when `trackdyn run` is given the merged directory.

pub mod search;
pub mod spec;

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use serde_json::Value;

use crate::decimal::num;
use crate::run::{Run, RunId};
use crate::runner::{Progress, RunError, RunOptions, Summary, run_study};
use crate::sweep::Study;
use crate::table::{RunRecord, Status, Store};

use self::search::{extrema, located, next_x};

/// A group's runs: indices into the study's runs, with the values of the other parameters.
fn groups(study: &Study, param: usize) -> Vec<Vec<usize>> {
    let mut order: Vec<Vec<usize>> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    for (i, r) in study.runs.iter().enumerate() {
        let key: Vec<&Value> = r.values.iter().enumerate().filter(|(k, _)| *k != param).map(|(_, v)| v).collect();
        let key = serde_json::to_string(&key).unwrap_or_default();
        let g = *index.entry(key).or_insert_with(|| {
            order.push(Vec::new());
            order.len() - 1
        });
        order[g].push(i);
    }
    order
}

/// The value of result column `name` in a record, as a number.
pub fn cell(store: &Store, rec: &RunRecord, name: &str) -> Option<f64> {
    rec.cells.iter().find(|(ci, _)| store.registry.get(*ci).name == name).and_then(|(_, v)| match *v {
        trackdyn_solver::Value::F64(x) => Some(x),
        trackdyn_solver::Value::U64(x) => Some(x as f64),
        trackdyn_solver::Value::Bool(_) => None,
    })
}

/// The runs of the next round (numbered `round`), given the records of every run so far.
pub fn propose(study: &Study, store: &Store, round: u32) -> Vec<Run> {
    let Some(rf) = &study.refine else { return Vec::new() };
    let (k, tol) = (rf.param, rf.spec.tolerance);
    let mut out = Vec::new();
    let mut ids: std::collections::HashSet<RunId> = study.runs.iter().map(|r| r.id).collect();
    for members in groups(study, k) {
        let added = members.iter().filter(|&&i| study.runs[i].round > 0).count() as u64;
        let mut budget = rf.spec.max_runs.saturating_sub(added);
        let xs = |i: usize| study.runs[i].values[k].as_f64();
        for col in &rf.spec.columns {
            let mut pts: Vec<(f64, f64)> = members
                .iter()
                .filter_map(|&i| {
                    let rec = store.records.get(&study.runs[i].id).filter(|r| r.status == Status::Ok)?;
                    Some((xs(i)?, cell(store, rec, col).filter(|y| y.is_finite())?))
                })
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            for max in rf.kinds() {
                for p in extrema(&pts, max, rf.spec.top) {
                    if budget == 0 || located(&p, tol) {
                        continue;
                    }
                    let x = next_x(&pts, p.at, max, tol);
                    let mut values = study.runs[members[0]].values.clone();
                    values[k] = num(x);
                    let Some(run) = new_run(study, values, round) else { continue };
                    if ids.insert(run.id) {
                        budget -= 1;
                        out.push(run);
                    }
                }
            }
        }
    }
    out
}

/// A run of the study with these parameter values (None when its model does not resolve).
fn new_run(study: &Study, values: Vec<Value>, round: u32) -> Option<Run> {
    let assignment: Vec<(usize, Value)> = values.into_iter().enumerate().collect();
    Run::new(&study.base, &study.parameters, &assignment, study.runs.len(), round).ok()
}

/// Run a study and then, if it has a `refine` block and no shard is asked for, its refinement
/// rounds, into `dir`; resumes what is there. The summary covers every run, sweep and refined.
pub fn run_refined(
    study: &Study,
    dir: &Path,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    let t0 = Instant::now();
    let mut s = run_study(study, dir, opts, progress)?;
    if study.refine.is_none() || opts.shard.is_some() || s.interrupted {
        return Ok(s);
    }
    let mut current = study.clone();
    let mut ran = s.ran;
    for round in 1.. {
        let mut store = Store::new();
        store.read(&s.table)?;
        let next = propose(&current, &store, round);
        if next.is_empty() {
            break;
        }
        for mut r in next {
            r.index = current.runs.len();
            current.runs.push(r);
        }
        let set_aside = std::mem::take(&mut s.set_aside);
        s = run_study(&current, dir, opts, progress)?;
        s.set_aside.splice(0..0, set_aside);
        ran += s.ran;
        if s.interrupted {
            // A stop request ends the rounds like the batch: rerun to resume.
            break;
        }
    }
    s.ran = ran;
    s.skipped = s.total - ran.min(s.total);
    s.elapsed_s = t0.elapsed().as_secs_f64();
    Ok(s)
}
