//! Adaptive refinement: runs added around the local extrema of result columns along one swept
//! parameter, until each extremum is located within a tolerance.
//!
//! The study's sweep runs first (round 0). Then, round after round, within every group of runs
//! that share the values of the other swept parameters: the group's ok runs are sorted along
//! the refined parameter `x`; every interior local extremum of each named column (a run whose
//! value beats its left neighbour's and is not beaten by its right neighbour's) that is not
//! yet located gets one new run, inside its bracket `a < b < c` (the best run `b` and its
//! neighbours). The new `x` is the vertex of the parabola through the three runs; where that
//! lands closer than `tolerance / 2` to `b`, the point `tolerance / 2` beyond `b` on the wider
//! side (which confirms `b` or replaces it); where it lands that close to `a` or `c`, the
//! golden-section point of the wider side (at least `tolerance / 2` from `b`). It is rounded to a multiple of
//! `tolerance / 10` and to 12 significant digits. An extremum is located when `c - a <=
//! tolerance`: it then lies within `max(b - a, c - b) <= tolerance` of the best run `b`.
//! A group stops when all its extrema are located or it has had `max_runs` added runs (the
//! proposals of a round past the budget are dropped in their fixed order).
//!
//! Every step uses the recorded results and IEEE arithmetic only, so a study gives the same
//! runs on any machine and thread count. Refined runs are ordinary rows (their round in the
//! `refine_round` column) and are checkpointed like any run: a resumed refinement replays the
//! rounds from the recorded results, finds their runs done, and goes on where it stopped. With
//! `--shard`, only the shard's sweep runs are run; refinement needs the whole sweep, so it runs
//! when `trackdyn run` is given the merged directory.

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use serde_json::Value;
use trackdyn_solver::Results;

use crate::path;
use crate::runner::{Progress, RunError, RunOptions, Summary, run_study};
use crate::spec::{Extrema, RefineSpec, StudySpec, SweepSpec};
use crate::sweep::{Parameter, Run, RunId, Study, StudyError, canonical_model, clean, hash_text, invalid_at, num};
use crate::table::{RunRecord, Status, Store};

/// 1 - 1/φ, the golden-section fraction.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A checked `refine` block.
#[derive(Debug, Clone, PartialEq)]
pub struct Refine {
    /// The block as written.
    pub spec: RefineSpec,
    /// Index of the refined parameter in [`Study::parameters`].
    pub param: usize,
}

/// Where `p` is swept: `Some(true)` by a parameter node outside any zip or hypercube,
/// `Some(false)` inside one, `None` not found.
fn swept_alone(n: &SweepSpec, p: &str, inside: bool) -> Option<bool> {
    if n.parameter.as_deref() == Some(p) {
        return Some(!inside);
    }
    if n.lhs.as_ref().is_some_and(|l| l.parameters.iter().any(|q| q.parameter == p)) {
        return Some(false);
    }
    let children = n.grid.iter().flatten().map(|c| (c, inside)).chain(n.zip.iter().flatten().map(|c| (c, true)));
    children.filter_map(|(c, inside)| swept_alone(c, p, inside)).next()
}

/// Is `name` a result column (a fixed one, or a per-wheel / per-vehicle one)?
fn is_result_column(name: &str) -> bool {
    let known = Results::column_names();
    if known.iter().any(|(n, _)| *n == name) {
        return true;
    }
    ["wheel_", "vehicle_"].iter().any(|pre| {
        name.strip_prefix(pre)
            .and_then(|r| r.split_once('.'))
            .is_some_and(|(i, rest)| !i.is_empty() && i.bytes().all(|b| b.is_ascii_digit()) && !rest.is_empty())
    })
}

impl Refine {
    /// Check a `refine` block against the expanded sweep.
    pub fn check(
        r: &RefineSpec,
        spec: &StudySpec,
        base: &Value,
        parameters: &[Parameter],
        runs: &[Run],
    ) -> Result<Refine, StudyError> {
        let p = &r.parameter;
        let Some(param) = parameters.iter().position(|q| &q.path == p) else {
            let swept: Vec<&str> = parameters.iter().map(|q| q.path.as_str()).collect();
            let swept = if swept.is_empty() { "none".to_string() } else { format!("`{}`", swept.join("`, `")) };
            return Err(invalid_at("refine.parameter", format!("`{p}` is not swept (swept: {swept})")));
        };
        if spec.sweep.as_ref().and_then(|s| swept_alone(s, p, false)) != Some(true) {
            return Err(invalid_at(
                "refine.parameter",
                format!("`{p}` is swept in a zip or lhs node: refine needs it swept by a parameter node of its own"),
            ));
        }
        if let Some(bad) = runs.iter().map(|run| &run.values[param]).find(|v| !v.is_number()) {
            return Err(invalid_at("refine.parameter", format!("`{p}` must be numeric, but it takes the value {bad}")));
        }
        // Refined values are fractional: the field must accept one.
        let probe = runs.first().and_then(|run| run.values[param].as_f64()).unwrap_or(1.0) + 0.5;
        let mut v = base.clone();
        let real = path::set(&mut v, base, p, num(probe)).is_ok()
            && canonical_model(&v).ok().and_then(|(_, c)| path::get(&c, p).and_then(Value::as_f64)) == Some(probe);
        if !real {
            return Err(invalid_at(
                "refine.parameter",
                format!("`{p}` is not a real-valued field (it does not take the value {probe})"),
            ));
        }
        if r.columns.is_empty() {
            return Err(invalid_at("refine.columns", "is empty: name the result columns to refine"));
        }
        for (i, c) in r.columns.iter().enumerate() {
            if !is_result_column(c) {
                return Err(invalid_at(format!("refine.columns[{i}]"), format!("unknown result column `{c}`")));
            }
        }
        if !(r.tolerance.is_finite() && r.tolerance > 0.0) {
            return Err(invalid_at("refine.tolerance", format!("must be > 0, got {}", r.tolerance)));
        }
        if r.max_runs == 0 {
            return Err(invalid_at("refine.max_runs", "must be >= 1, got 0"));
        }
        if r.top == Some(0) {
            return Err(invalid_at("refine.top", "must be >= 1, got 0"));
        }
        Ok(Refine { spec: r.clone(), param })
    }

    /// The extremum kinds asked for: `true` for maxima, `false` for minima.
    pub fn kinds(&self) -> Vec<bool> {
        match self.spec.extrema {
            Extrema::Max => vec![true],
            Extrema::Min => vec![false],
            Extrema::Both => vec![true, false],
        }
    }
}

/// A located (or partly located) extremum of sampled points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Maximum (true) or minimum.
    pub max: bool,
    /// Index, in the sorted points, of the best point `b`.
    pub at: usize,
    /// `x` of the best point.
    pub location: f64,
    /// Its value.
    pub height: f64,
    /// The extremum lies within `location ± half_width` (the farther of the neighbours).
    pub half_width: f64,
    /// Bracket width `c - a`.
    pub bracket: f64,
}

/// The interior local extrema of `points` (sorted by x, finite): index `i` with a value that
/// beats `i - 1` and is not beaten by `i + 1`; for `top`, only the `top` most extreme of them
/// (ties: the lower x), returned in x order.
pub fn extrema(points: &[(f64, f64)], max: bool, top: Option<u64>) -> Vec<Peak> {
    let s = |i: usize| if max { points[i].1 } else { -points[i].1 };
    let mut found: Vec<usize> =
        (1..points.len().saturating_sub(1)).filter(|&i| s(i) > s(i - 1) && s(i) >= s(i + 1)).collect();
    if let Some(t) = top {
        found.sort_by(|&i, &j| s(j).total_cmp(&s(i)).then(i.cmp(&j)));
        found.truncate(t as usize);
        found.sort_unstable();
    }
    found
        .into_iter()
        .map(|i| {
            let (a, b, c) = (points[i - 1].0, points[i].0, points[i + 1].0);
            Peak { max, at: i, location: b, height: points[i].1, half_width: (b - a).max(c - b), bracket: c - a }
        })
        .collect()
}

/// Is the bracket no wider than `tol` (with room for the rounding of the values)?
pub fn located(p: &Peak, tol: f64) -> bool {
    p.bracket <= tol * (1.0 + 1e-9)
}

/// The next `x` inside the bracket of the extremum at `i` of `points` (see the module doc).
pub fn next_x(points: &[(f64, f64)], i: usize, max: bool, tol: f64) -> f64 {
    let sg = if max { 1.0 } else { -1.0 };
    let (x1, y1) = (points[i - 1].0, sg * points[i - 1].1);
    let (x2, y2) = (points[i].0, sg * points[i].1);
    let (x3, y3) = (points[i + 1].0, sg * points[i + 1].1);
    let (l, r) = (x2 - x1, x3 - x2);
    let h = tol / 2.0;
    let wide_right = r >= l;
    let golden = if wide_right { x2 + GOLDEN * r } else { x2 - GOLDEN * l };
    // y2 > y1 and y2 >= y3 with l, r > 0 make the denominator positive: a concave parabola
    // whose vertex lies in [x1, x3].
    let den = l * (y2 - y3) + r * (y2 - y1);
    let mut u = x2 - 0.5 * (l * l * (y2 - y3) - r * r * (y2 - y1)) / den;
    let near = |u: f64, x: f64| (u - x).abs() < h;
    let beside_b = if wide_right { x2 + h } else { x2 - h };
    if near(u, x2) {
        // The parabola says `b` is the extremum: a run `tolerance / 2` beyond it on the wider
        // side confirms it (or moves the best run there).
        u = beside_b;
    } else if !u.is_finite() || near(u, x1) || near(u, x3) {
        u = if near(golden, x2) { beside_b } else { golden };
    }
    let q = tol / 10.0;
    clean((u / q).round() * q)
}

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
fn new_run(study: &Study, mut values: Vec<Value>, round: u32) -> Option<Run> {
    let mut v = study.base.clone();
    for (p, val) in study.parameters.iter().zip(&values) {
        path::set(&mut v, &study.base, &p.path, val.clone()).ok()?;
    }
    let (params, c) = canonical_model(&v).ok()?;
    for (p, val) in study.parameters.iter().zip(values.iter_mut()) {
        *val = path::get(&c, &p.path).cloned().unwrap_or(Value::Null);
    }
    Some(Run { index: study.runs.len(), id: RunId(hash_text(&c.to_string())), values, params, round })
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
        // The last round's table is not the study's: a stop during this round must leave no
        // final-looking table (the manifest records none either until the round ends).
        match std::fs::remove_file(&s.table) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(crate::outdir::DirError::Io { path: s.table.clone(), source: e }.into()),
        }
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

/// The `refine_round` column of `runs.parquet`, written for studies with a `refine` block.
pub const ROUND_COLUMN: &str = "refine_round";

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Refine `f` sampled at `xs` the way [`propose`] does for one group and one column:
    /// the located extrema and the number of added points.
    fn refine_fn(f: impl Fn(f64) -> f64, xs: &[f64], max: bool, tol: f64, budget: usize) -> (Vec<Peak>, usize) {
        let mut pts: Vec<(f64, f64)> = xs.iter().map(|&x| (x, f(x))).collect();
        let mut added = 0;
        loop {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut next: Vec<f64> = extrema(&pts, max, None)
                .iter()
                .filter(|p| !located(p, tol))
                .map(|p| next_x(&pts, p.at, max, tol))
                .collect();
            next.dedup();
            next.truncate(budget - added);
            if next.is_empty() {
                return (extrema(&pts, max, None), added);
            }
            added += next.len();
            pts.extend(next.into_iter().map(|x| (x, f(x))));
        }
    }

    fn grid5() -> Vec<f64> {
        (0..29).map(|i| 10.0 + 5.0 * i as f64).collect()
    }

    #[test]
    fn sharp_and_broad_peaks_are_located_within_the_tolerance() {
        // Lorentzian resonances of half-width g at x0 on a 5-unit grid: the maximum is at x0
        // exactly, so the located peak must be within `tol` of it and its height within the
        // drop of a Lorentzian `tol` off its centre (1 - 1/(1 + (tol/g)^2)).
        let tol = 0.05;
        for &x0 in &[33.1, 35.02, 36.3, 37.77, 38.9] {
            for &g in &[0.3, 1.0, 3.0] {
                let f = |x: f64| 1.0 / (1.0 + ((x - x0) / g).powi(2));
                let (peaks, added) = refine_fn(f, &grid5(), true, tol, 40);
                assert_eq!(peaks.len(), 1, "x0 {x0} g {g}: {peaks:?}");
                let p = peaks[0];
                assert!(located(&p, tol), "x0 {x0} g {g}: {p:?} after {added} runs");
                assert!((p.location - x0).abs() <= p.half_width && p.half_width <= tol, "x0 {x0} g {g}: {p:?}");
                let drop = 1.0 - 1.0 / (1.0 + (tol / g).powi(2));
                assert!(1.0 - p.height <= drop, "x0 {x0} g {g}: {p:?}");
                // Halving both sides of the 10-unit bracket down to 0.05 would take ~2 x 8 runs;
                // the parabolic steps must do better than 12.
                assert!(added <= 12, "x0 {x0} g {g}: {added} runs");
            }
        }
    }

    #[test]
    fn minima_and_the_budget() {
        let f = |x: f64| (x - 61.37).powi(2) / 100.0 - 3.0;
        let (peaks, added) = refine_fn(f, &grid5(), false, 0.1, 40);
        assert_eq!(peaks.len(), 1);
        assert!((peaks[0].location - 61.37).abs() <= 0.1 && located(&peaks[0], 0.1), "{peaks:?} {added}");
        // A parabola: the vertex step lands on it at once, then one run on each side closes
        // the bracket.
        assert!(added <= 3, "{added}");
        let (_, added) = refine_fn(f, &grid5(), false, 0.1, 2);
        assert_eq!(added, 2);
        // No interior extremum (monotone): nothing to refine.
        let (peaks, added) = refine_fn(|x| x, &grid5(), true, 0.1, 40);
        assert!(peaks.is_empty() && added == 0);
    }

    #[test]
    fn top_keeps_the_most_extreme() {
        let pts: Vec<(f64, f64)> =
            [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 5.0), (4.0, 0.0), (5.0, 3.0), (6.0, 0.0)].to_vec();
        let all: Vec<f64> = extrema(&pts, true, None).iter().map(|p| p.location).collect();
        assert_eq!(all, vec![1.0, 3.0, 5.0]);
        let top: Vec<f64> = extrema(&pts, true, Some(2)).iter().map(|p| p.location).collect();
        assert_eq!(top, vec![3.0, 5.0]);
        let minima: Vec<f64> = extrema(&pts, false, None).iter().map(|p| p.location).collect();
        assert_eq!(minima, vec![2.0, 4.0]);
    }

    fn model() -> Value {
        json!({
            "track": {"length": 6.0,
                      "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                      "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
            "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
        })
    }

    fn with_refine(sweep: Value, refine: Value) -> Result<Study, StudyError> {
        let spec: StudySpec =
            serde_json::from_value(json!({"name": "r", "model": model(), "sweep": sweep, "refine": refine})).unwrap();
        Study::from_spec(spec, &model())
    }

    /// `extrema` picks what is refined: on f(V) = cos(2π(V − 20)/24), sampled at 20..50 m/s
    /// every 5 m/s, the interior minimum is at 32 m/s and the interior maximum at 44 m/s (the
    /// maximum at 20 m/s is an end, not refined). "min" adds runs only between the samples
    /// around 32, "max" only around 44, "both" around each.
    #[test]
    fn extrema_min_max_and_both_refine_around_the_minima_the_maxima_or_both() {
        let f = |v: f64| (2.0 * std::f64::consts::PI * (v - 20.0) / 24.0).cos();
        let speed = json!({"parameter": "train.speed", "values": [20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0]});
        let added = |extrema: &str| -> Vec<f64> {
            let refine = json!({"parameter": "train.speed", "columns": ["impact_factor"], "extrema": extrema,
                                "tolerance": 0.1, "max_runs": 10});
            let study = with_refine(speed.clone(), refine).unwrap();
            let mut store = Store::new();
            let ci = store.registry.id("impact_factor", "1", crate::table::Kind::F64);
            for r in &study.runs {
                let v = r.values[0].as_f64().unwrap();
                store.insert(RunRecord {
                    id: r.id,
                    status: Status::Ok,
                    error: None,
                    wall_time_s: 0.0,
                    cells: vec![(ci, trackdyn_solver::Value::F64(f(v)))],
                });
            }
            let mut xs: Vec<f64> = propose(&study, &store, 1).iter().map(|r| r.values[0].as_f64().unwrap()).collect();
            xs.sort_by(f64::total_cmp);
            xs
        };
        let near_min = |x: &f64| (25.0..40.0).contains(x) && *x > 25.0;
        let near_max = |x: &f64| *x > 40.0 && *x < 50.0;
        let min = added("min");
        assert!(!min.is_empty() && min.iter().all(near_min), "min: {min:?}");
        let max = added("max");
        assert!(!max.is_empty() && max.iter().all(near_max), "max: {max:?}");
        let both = added("both");
        assert!(both.iter().any(near_min) && both.iter().any(near_max), "both: {both:?}");
        assert!(both.iter().all(|x| near_min(x) || near_max(x)), "both: {both:?}");
    }

    #[test]
    fn bad_refine_blocks_are_refused_naming_field_and_value() {
        let speed = json!({"parameter": "train.speed", "values": [20.0, 30.0, 40.0]});
        let ok = json!({"parameter": "train.speed", "columns": ["impact_factor"], "tolerance": 0.1, "max_runs": 5});
        let s = with_refine(speed.clone(), ok.clone()).unwrap();
        assert_eq!(s.refine.as_ref().map(|r| r.param), Some(0));
        let err = |sweep: &Value, patch: Value| {
            let mut r = ok.clone();
            for (k, v) in patch.as_object().unwrap() {
                r[k] = v.clone();
            }
            with_refine(sweep.clone(), r).unwrap_err().to_string()
        };
        let e = err(&speed, json!({"columns": ["impact_fctor"]}));
        assert!(e.contains("refine.columns[0]") && e.contains("`impact_fctor`"), "{e}");
        let e = err(&speed, json!({"parameter": "track.pads.stiffness"}));
        assert!(e.contains("refine.parameter") && e.contains("`track.pads.stiffness` is not swept"), "{e}");
        let e = err(&speed, json!({"tolerance": 0.0}));
        assert!(e.contains("refine.tolerance") && e.contains("> 0, got 0"), "{e}");
        let e = err(&speed, json!({"tolerance": -0.5}));
        assert!(e.contains("refine.tolerance") && e.contains("got -0.5"), "{e}");
        let e = err(&speed, json!({"max_runs": 0}));
        assert!(e.contains("refine.max_runs") && e.contains("got 0"), "{e}");
        let kinds = json!({"grid": [speed.clone(),
            {"parameter": "train.vehicles[0].type", "values": ["moving_force"]}]});
        let e = err(&kinds, json!({"parameter": "train.vehicles[0].type"}));
        assert!(e.contains("refine.parameter") && e.contains("numeric") && e.contains("\"moving_force\""), "{e}");
        let zipped = json!({"zip": [speed.clone(), {"parameter": "track.length", "values": [6.0, 7.0, 8.0]}]});
        let e = err(&zipped, json!({}));
        assert!(e.contains("refine.parameter") && e.contains("zip"), "{e}");
        let steps = json!({"parameter": "track.mesh.elements_per_pad_spacing", "values": [2, 4]});
        let e = err(&steps, json!({"parameter": "track.mesh.elements_per_pad_spacing"}));
        assert!(e.contains("refine.parameter") && e.contains("not a real-valued field"), "{e}");
    }

    #[test]
    fn the_hash_changes_with_the_refine_block_only_when_there_is_one() {
        let speed = json!({"parameter": "train.speed", "values": [20.0, 30.0, 40.0]});
        let spec: StudySpec = serde_json::from_value(json!({"name": "r", "model": model(), "sweep": speed})).unwrap();
        let plain = Study::from_spec(spec, &model()).unwrap();
        let r = json!({"parameter": "train.speed", "columns": ["impact_factor"], "tolerance": 0.1, "max_runs": 5});
        let refined = with_refine(speed, r).unwrap();
        assert_ne!(plain.hash, refined.hash);
        assert_eq!(plain.runs, refined.runs);
    }
}
