//! The validated study (`StudySpec` → [`Study`]): the base model resolved, the sweep checked
//! and expanded into runs, each built by [`Run::new`] with its stable [`RunId`].
//!
//! Expansion order: a grid's first child varies slowest; a zip takes its children's runs
//! together.

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value;
use trackdyn_solver::{ModelParams, Watch};

use crate::decimal::{clean, num};
use crate::error::{StudyError, invalid};
use crate::model_file;
use crate::path;
use crate::refine::spec::Refine;
use crate::run::{Assignment, MAX_RUNS, Parameter, Run, RunId, canonical_model, describe_assignment, hash_text};
use crate::spec::{LhsSpec, SpacedSpec, StudySpec, SweepSpec};

/// Most memory the expanded runs of a study may take [bytes] (estimated from the size of the
/// base model, before they are expanded): 4 GB.
pub const MAX_EXPANSION_BYTES: f64 = 4.0e9;

/// A checked, expanded study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The resolved study: as written, with the base model inline in canonical form.
    pub spec: StudySpec,
    /// The canonical base model.
    pub base: Value,
    /// The swept parameters, in order of appearance in the sweep.
    pub parameters: Vec<Parameter>,
    /// The runs, in expansion order.
    pub runs: Vec<Run>,
    /// Hash of the resolved study (name, canonical base model, sweep, outputs, refine).
    pub hash: u64,
    /// The checked `refine` block, if any.
    pub refine: Option<Refine>,
}

impl Study {
    /// Read a study file (JSON syntax errors with line and column; unknown keys with their
    /// path), resolve its model and expand it.
    pub fn load(file: &Path) -> Result<Study, StudyError> {
        Study::load_with(file, &[])
    }

    /// [`Study::load`], with `PATH=VALUE` overrides of the base model (as `--set` gives them).
    pub fn load_with(file: &Path, sets: &[String]) -> Result<Study, StudyError> {
        let v = model_file::read_document(file)?;
        let mut spec: StudySpec = serde_path_to_error::deserialize(&v).map_err(|e| {
            let p = e.path().to_string();
            invalid(format!("{}: {}", file.display(), if p == "." { "study" } else { &p }), e.inner().to_string())
        })?;
        if let Some(node) = spec.sweep.as_mut() {
            let real = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
            crate::profile::resolve_swept_files(node, real.parent().unwrap_or(Path::new(".")));
        }
        let model = match &spec.model {
            Value::String(rel) => model_file::referenced_model(file, rel)?,
            Value::Object(_) => {
                let real = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
                model_file::inline_model(&spec.model, real.parent().unwrap_or(Path::new(".")))
            }
            other => {
                return Err(invalid(
                    format!("{}: model", file.display()),
                    format!("must be a model object or the path of a model file, got {other}"),
                ));
            }
        };
        let mut model = model;
        let mut spec = spec;
        if let Some(set) = spec.set.take() {
            crate::set_block::apply(&mut model, &set)
                .map_err(|(key, e)| invalid(format!("{}: set.{key}", file.display()), e.to_string()))?;
        }
        model_file::apply_overrides(&mut model, sets)?;
        Study::from_spec(spec, &model)
    }

    /// Check and expand a study whose base model is `model`, with the spec's `set` block
    /// applied to it. The resolved spec holds the model with the block applied, and no block.
    pub fn from_spec(mut spec: StudySpec, model: &Value) -> Result<Study, StudyError> {
        if spec.name.trim().is_empty() {
            return Err(invalid("name", "must not be empty"));
        }
        let mut model = model.clone();
        if let Some(set) = spec.set.take() {
            crate::set_block::apply(&mut model, &set)
                .map_err(|(key, e)| invalid(format!("set.{key}"), e.to_string()))?;
        }
        let (_, base) = canonical_model(&model).map_err(|e| invalid("model", e.to_string()))?;
        let mut parameters: Vec<Parameter> = Vec::new();
        let assignments = match &spec.sweep {
            None => vec![Vec::new()],
            Some(node) => {
                let n = count(node, "sweep")?;
                if n > MAX_RUNS {
                    return Err(invalid("sweep", format!("expands to {n} runs, more than the {MAX_RUNS} allowed")));
                }
                // Each expanded run keeps its parsed model: about twice its JSON text (measured:
                // 1e6 runs of the corpus model, 0.5 kB of JSON, took 1 GB).
                let per_run = 2.0 * base.to_string().len() as f64 + 256.0;
                if n as f64 * per_run > MAX_EXPANSION_BYTES {
                    return Err(invalid(
                        "sweep",
                        format!(
                            "expands to {n} runs of about {per_run:.0} bytes each in memory, {:.1} GB, more than the {:.0} GB allowed: use fewer runs",
                            n as f64 * per_run / 1e9,
                            MAX_EXPANSION_BYTES / 1e9
                        ),
                    ));
                }
                expand(node, "sweep", &base, &mut parameters)?
            }
        };
        if let Some(outputs) = &spec.outputs {
            check_outputs(outputs)?;
        }
        for p in &mut parameters {
            p.unit = trackdyn_solver::params::unit_of(&p.path).map(str::to_string);
        }
        let mut runs = Vec::with_capacity(assignments.len());
        let mut seen: HashMap<RunId, usize> = HashMap::with_capacity(assignments.len());
        for (index, asg) in assignments.into_iter().enumerate() {
            let run = Run::new(&base, &parameters, &asg, index, 0)?;
            if let Some(first) = seen.insert(run.id, index) {
                return Err(invalid(
                    "sweep",
                    format!(
                        "runs {first} and {index} resolve to the same model ({}): remove the duplicate value",
                        describe_assignment(&parameters, &asg)
                    ),
                ));
            }
            runs.push(run);
        }
        let refine = match &spec.refine {
            Some(r) => Some(Refine::check(r, &spec, &base, &parameters, &runs)?),
            None => None,
        };
        spec.schema = None;
        spec.model = base.clone();
        let mut hashed =
            serde_json::json!({"name": spec.name, "model": base, "sweep": spec.sweep, "outputs": spec.outputs});
        if let Some(r) = &spec.refine {
            hashed["refine"] = serde_json::to_value(r).unwrap_or(Value::Null);
        }
        let hash = hash_text(&hashed.to_string());
        Ok(Study { spec, base, parameters, runs, hash, refine })
    }

    /// The resolved model of a run, ready to validate (parsed when the study was expanded).
    pub fn model_of<'a>(&self, run: &'a Run) -> &'a ModelParams {
        &run.params
    }

    /// The runs whose models fail validation (physically invalid values), with the message.
    /// `run` records them as failed rows; `plan` reports them.
    pub fn invalid_runs(&self) -> Vec<(usize, String)> {
        self.runs
            .iter()
            .filter_map(|r| match r.params.validate() {
                Ok(_) => None,
                Err(e) => Some((r.index, e.to_string())),
            })
            .collect()
    }

    /// The distinct values of parameter `k`, in order of first appearance: one pass with a set
    /// of their JSON texts (the values are canonical, so equal values have equal texts), so
    /// linear in the number of runs.
    pub fn distinct_values(&self, k: usize) -> Vec<Value> {
        let mut seen = std::collections::HashSet::new();
        let mut out = Vec::new();
        for r in &self.runs {
            if seen.insert(r.values[k].to_string()) {
                out.push(r.values[k].clone());
            }
        }
        out
    }

    /// The hash as 16 hex digits.
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash)
    }

    /// The resolved study as pretty JSON (a valid study file: the model inline).
    pub fn resolved_json(&self) -> String {
        serde_json::to_string_pretty(&self.spec).unwrap_or_default()
    }

    /// `path = value, ...` of a run.
    pub fn describe(&self, run: &Run) -> String {
        self.parameters.iter().zip(&run.values).map(|(p, v)| format!("{} = {v}", p.path)).collect::<Vec<_>>().join(", ")
    }
}

enum Kind<'a> {
    Param(&'a str),
    Grid(&'a [SweepSpec]),
    Zip(&'a [SweepSpec]),
    Lhs(&'a LhsSpec),
}

fn kind<'a>(n: &'a SweepSpec, loc: &str) -> Result<Kind<'a>, StudyError> {
    let mut k = Vec::new();
    if let Some(p) = &n.parameter {
        k.push(Kind::Param(p));
    }
    if let Some(g) = &n.grid {
        k.push(Kind::Grid(g));
    }
    if let Some(z) = &n.zip {
        k.push(Kind::Zip(z));
    }
    if let Some(l) = &n.lhs {
        k.push(Kind::Lhs(l));
    }
    let has_values = n.values.is_some() || n.range.is_some() || n.linspace.is_some() || n.logspace.is_some();
    match k.len() {
        1 => {
            let k = k.pop().unwrap_or(Kind::Grid(&[]));
            if has_values && !matches!(k, Kind::Param(_)) {
                return Err(invalid(
                    loc,
                    "values, range, linspace and logspace belong with a parameter, not a grid, zip or lhs",
                ));
            }
            match k {
                Kind::Grid(c) | Kind::Zip(c) if c.is_empty() => {
                    Err(invalid(loc, "an empty grid or zip sweeps nothing"))
                }
                k => Ok(k),
            }
        }
        0 => Err(invalid(loc, "a sweep node needs one of `parameter`, `grid`, `zip`, `lhs`")),
        _ => Err(invalid(loc, "a sweep node takes exactly one of `parameter`, `grid`, `zip`, `lhs`")),
    }
}

/// The number of runs of a node, without expanding it.
fn count(n: &SweepSpec, loc: &str) -> Result<usize, StudyError> {
    Ok(match kind(n, loc)? {
        Kind::Param(_) => values_of(n, loc)?.len(),
        Kind::Lhs(l) => crate::lhs::check(l, &format!("{loc}.lhs"))?,
        Kind::Grid(c) => {
            let mut total = 1usize;
            for (i, c) in c.iter().enumerate() {
                total = total.saturating_mul(count(c, &format!("{loc}.grid[{i}]"))?);
            }
            total
        }
        Kind::Zip(c) => {
            let mut len = None;
            for (i, c) in c.iter().enumerate() {
                let l = count(c, &format!("{loc}.zip[{i}]"))?;
                match len {
                    None => len = Some(l),
                    Some(l0) if l0 != l => {
                        return Err(invalid(
                            format!("{loc}.zip"),
                            format!("all children must have the same length: zip[0] has {l0} runs, zip[{i}] has {l}"),
                        ));
                    }
                    _ => {}
                }
            }
            len.unwrap_or(0)
        }
    })
}

fn expand(n: &SweepSpec, loc: &str, base: &Value, params: &mut Vec<Parameter>) -> Result<Vec<Assignment>, StudyError> {
    match kind(n, loc)? {
        Kind::Param(p) => {
            let mut scratch = base.clone();
            path::set(&mut scratch, base, p, Value::Null)
                .map_err(|e| invalid(format!("{loc}.parameter"), e.to_string()))?;
            if params.iter().any(|q| q.path == p) {
                return Err(invalid(format!("{loc}.parameter"), format!("`{p}` is swept twice")));
            }
            params.push(Parameter { path: p.to_string(), unit: None });
            let pi = params.len() - 1;
            Ok(values_of(n, loc)?.into_iter().map(|v| vec![(pi, v)]).collect())
        }
        Kind::Lhs(l) => {
            let loc = format!("{loc}.lhs");
            let first = params.len();
            for (i, lp) in l.parameters.iter().enumerate() {
                let p = &lp.parameter;
                let mut scratch = base.clone();
                path::set(&mut scratch, base, p, Value::Null)
                    .map_err(|e| invalid(format!("{loc}.parameters[{i}].parameter"), e.to_string()))?;
                if params.iter().any(|q| &q.path == p) {
                    return Err(invalid(format!("{loc}.parameters[{i}].parameter"), format!("`{p}` is swept twice")));
                }
                params.push(Parameter { path: p.clone(), unit: None });
            }
            let samples = crate::lhs::sample(l);
            Ok(samples
                .into_iter()
                .map(|row| row.into_iter().enumerate().map(|(k, x)| (first + k, num(clean(x)))).collect())
                .collect())
        }
        Kind::Grid(children) => {
            let mut acc: Vec<Assignment> = vec![Vec::new()];
            for (i, c) in children.iter().enumerate() {
                let sub = expand(c, &format!("{loc}.grid[{i}]"), base, params)?;
                let mut next = Vec::with_capacity(acc.len() * sub.len());
                for a in &acc {
                    for s in &sub {
                        let mut r = a.clone();
                        r.extend(s.iter().cloned());
                        next.push(r);
                    }
                }
                acc = next;
            }
            Ok(acc)
        }
        Kind::Zip(children) => {
            count(n, loc)?;
            let mut acc: Option<Vec<Assignment>> = None;
            for (i, c) in children.iter().enumerate() {
                let sub = expand(c, &format!("{loc}.zip[{i}]"), base, params)?;
                acc = Some(match acc {
                    None => sub,
                    Some(a) => a
                        .into_iter()
                        .zip(sub)
                        .map(|(mut a, s)| {
                            a.extend(s);
                            a
                        })
                        .collect(),
                });
            }
            Ok(acc.unwrap_or_default())
        }
    }
}

/// The values of a parameter node.
fn values_of(n: &SweepSpec, loc: &str) -> Result<Vec<Value>, StudyError> {
    let given = [n.values.is_some(), n.range.is_some(), n.linspace.is_some(), n.logspace.is_some()];
    let p = n.parameter.as_deref().unwrap_or("?");
    match given.iter().filter(|&&g| g).count() {
        0 => {
            return Err(invalid(
                loc,
                format!("parameter `{p}` needs one of `values`, `range`, `linspace`, `logspace`"),
            ));
        }
        1 => {}
        _ => {
            return Err(invalid(
                loc,
                format!("parameter `{p}` takes only one of `values`, `range`, `linspace`, `logspace`"),
            ));
        }
    }
    let finite = |name: &str, x: f64| {
        if x.is_finite() { Ok(()) } else { Err(invalid(format!("{loc}.{name}"), format!("must be finite, got {x}"))) }
    };
    let out = if let Some(v) = &n.values {
        if v.is_empty() {
            return Err(invalid(format!("{loc}.values"), "is empty"));
        }
        v.clone()
    } else if let Some(r) = &n.range {
        finite("range.start", r.start)?;
        finite("range.stop", r.stop)?;
        finite("range.step", r.step)?;
        if r.step == 0.0 {
            return Err(invalid(format!("{loc}.range.step"), "must not be 0"));
        }
        let steps = (r.stop - r.start) / r.step;
        if steps < -1e-9 {
            return Err(invalid(
                format!("{loc}.range.step"),
                format!("has the wrong sign to go from {} to {}, got {}", r.start, r.stop, r.step),
            ));
        }
        let count = (steps + 1e-9).floor() + 1.0;
        if count > MAX_RUNS as f64 {
            return Err(invalid(format!("{loc}.range"), format!("gives {count:.0} values, more than {MAX_RUNS}")));
        }
        (0..count as usize).map(|i| num(clean(r.start + i as f64 * r.step))).collect()
    } else if let Some(s) = &n.linspace {
        spaced(s, &format!("{loc}.linspace"), false)?
    } else if let Some(s) = &n.logspace {
        spaced(s, &format!("{loc}.logspace"), true)?
    } else {
        Vec::new()
    };
    Ok(out)
}

fn spaced(s: &SpacedSpec, loc: &str, log: bool) -> Result<Vec<Value>, StudyError> {
    if !(s.start.is_finite() && s.stop.is_finite()) {
        return Err(invalid(loc, format!("start and stop must be finite, got {} and {}", s.start, s.stop)));
    }
    if s.num == 0 {
        return Err(invalid(format!("{loc}.num"), "must be >= 1, got 0"));
    }
    if s.num as usize > MAX_RUNS {
        return Err(invalid(format!("{loc}.num"), format!("must be <= {MAX_RUNS}, got {}", s.num)));
    }
    if log && !(s.start > 0.0 && s.stop > 0.0) {
        return Err(invalid(loc, format!("start and stop must be > 0, got {} and {}", s.start, s.stop)));
    }
    let n = s.num as usize;
    Ok((0..n)
        .map(|i| {
            let t = if n == 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
            let x = if i + 1 == n && n > 1 {
                s.stop
            } else if log {
                (s.start.ln() + t * (s.stop.ln() - s.start.ln())).exp()
            } else {
                s.start + t * (s.stop - s.start)
            };
            num(clean(x))
        })
        .collect())
}

/// Does `name` match the `outputs` pattern (`*` matches any characters)?
pub fn matches(pattern: &str, name: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    if parts.len() == 1 {
        return pattern == name;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !name.starts_with(first) || !name[first.len()..].ends_with(last) || name.len() < first.len() + last.len() {
        return false;
    }
    let mut rest = &name[first.len()..name.len() - last.len()];
    for mid in &parts[1..parts.len() - 1] {
        match rest.find(mid) {
            Some(i) => rest = &rest[i + mid.len()..],
            None => return false,
        }
    }
    true
}

impl Study {
    /// What the runs' envelopes watch at every step: the peaks over many places that the
    /// table keeps (`outputs`) or refinement reads; all of them without an `outputs` list.
    pub fn watch(&self) -> Watch {
        let Some(outputs) = &self.spec.outputs else { return Watch::ALL };
        let refined: &[String] = self.spec.refine.as_ref().map_or(&[], |r| &r.columns);
        Watch::for_columns(|name| {
            if name == "zone_" {
                outputs.iter().chain(refined).any(|p| may_match_prefix(p, name))
            } else {
                refined.iter().any(|c| c == name) || outputs.iter().any(|p| matches(p, name))
            }
        })
    }
}

/// Whether `pattern` (`*` matches any characters) can match some name that begins with
/// `prefix`.
fn may_match_prefix(pattern: &str, prefix: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern.starts_with(prefix),
        Some((lit, _)) => lit.starts_with(prefix) || prefix.starts_with(lit),
    }
}

fn check_outputs(outputs: &[String]) -> Result<(), StudyError> {
    let known = trackdyn_solver::Results::column_names();
    for (i, o) in outputs.iter().enumerate() {
        if o.contains('*') || known.iter().any(|(n, _)| n == o) {
            continue;
        }
        let names = serde_json::Value::Object(known.iter().map(|(n, _)| (n.to_string(), Value::Null)).collect());
        let sugg = path::suggest(o, &names);
        let hint = if sugg.is_empty() { String::new() } else { format!(" (did you mean `{}`?)", sugg.join("`, `")) };
        return Err(invalid(format!("outputs[{i}]"), format!("unknown result column `{o}`{hint}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::run_id_of;
    use proptest::prelude::*;
    use serde_json::json;

    fn model() -> Value {
        crate::test_model::moving_force_model()
    }

    fn param(p: &str, values: Vec<Value>) -> SweepSpec {
        SweepSpec { parameter: Some(p.into()), values: Some(values), ..Default::default() }
    }

    fn study(sweep: SweepSpec) -> Result<Study, StudyError> {
        let spec = StudySpec {
            schema: None,
            name: "t".into(),
            description: None,
            model: Value::Null,
            set: None,
            sweep: Some(sweep),
            outputs: None,
            refine: None,
        };
        Study::from_spec(spec, &model())
    }

    fn range(start: f64, stop: f64, step: f64) -> SweepSpec {
        SweepSpec {
            parameter: Some("train.speed".into()),
            range: Some(crate::spec::RangeSpec { start, stop, step }),
            ..Default::default()
        }
    }

    #[test]
    fn range_is_inclusive_and_free_of_drift() {
        let s = study(range(10.0, 150.0, 1.0)).unwrap();
        assert_eq!(s.runs.len(), 141);
        let s = study(range(0.1, 0.7, 0.1)).unwrap();
        let v: Vec<f64> = s.runs.iter().map(|r| r.values[0].as_f64().unwrap()).collect();
        // 0.1 + 6 * 0.1 = 0.7000000000000001 in floating point: the stop must still count,
        // and the values must be the decimal ones a user wrote.
        assert_eq!(v, vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
        assert!(study(range(10.0, 1.0, 1.0)).unwrap_err().to_string().contains("wrong sign"));
        assert!(study(range(10.0, 20.0, 0.0)).unwrap_err().to_string().contains("must not be 0"));
    }

    #[test]
    fn logspace_hits_its_endpoints() {
        let s = study(SweepSpec {
            parameter: Some("track.pads.stiffness".into()),
            logspace: Some(SpacedSpec { start: 1e7, stop: 1e9, num: 3 }),
            ..Default::default()
        })
        .unwrap();
        let v: Vec<f64> = s.runs.iter().map(|r| r.values[0].as_f64().unwrap()).collect();
        assert_eq!(v, vec![1e7, 1e8, 1e9]);
    }

    #[test]
    fn errors_name_the_path_and_suggest() {
        let e = study(param("train.sped", vec![json!(1.0)])).unwrap_err().to_string();
        assert!(e.contains("sweep.parameter") && e.contains("did you mean `train.speed`"), "{e}");
        let e = study(SweepSpec {
            zip: Some(vec![
                param("train.speed", vec![json!(1.0), json!(2.0)]),
                param("track.length", vec![json!(5.0)]),
            ]),
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("sweep.zip") && e.contains("same length"), "{e}");
        let e = study(param("train.speed", vec![])).unwrap_err().to_string();
        assert!(e.contains("sweep.values: is empty"), "{e}");
        let e = study(param("train.speed", vec![json!("fast")])).unwrap_err().to_string();
        assert!(e.contains("run 0 (train.speed = \"fast\")") && e.contains("train.speed"), "{e}");
        let e = study(param("train.speed", vec![json!(1), json!(1.0)])).unwrap_err().to_string();
        assert!(e.contains("same model"), "{e}");
        let e = study(SweepSpec { grid: Some(vec![]), ..Default::default() }).unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn outputs_patterns() {
        assert!(matches("wheel_*", "wheel_0.contact_force_max_n"));
        assert!(matches("wheel_*.contact_force_max_n", "wheel_12.contact_force_max_n"));
        assert!(!matches("wheel_*.contact_force_max_n", "wheel_1.contact_force_min_n"));
        assert!(matches("impact_factor", "impact_factor"));
        assert!(!matches("impact", "impact_factor"));
    }

    /// The peaks a study watches follow its `outputs` (patterns included) and the columns its
    /// refinement reads; without `outputs`, everything.
    #[test]
    fn watch_follows_outputs_and_refine() {
        let watch = |outputs: Option<&[&str]>, refined: &[&str]| {
            let mut s = study(range(10.0, 30.0, 10.0)).unwrap();
            s.spec.outputs = outputs.map(|o| o.iter().map(|p| p.to_string()).collect());
            if !refined.is_empty() {
                s.spec.refine = Some(crate::spec::RefineSpec {
                    parameter: "train.speed".into(),
                    columns: refined.iter().map(|c| c.to_string()).collect(),
                    extrema: Default::default(),
                    tolerance: 1.0,
                    max_runs: 1,
                    top: None,
                });
            }
            let w = s.watch();
            [w.pad_force, w.slab_deflection, w.foundation_load, w.parts]
        };
        assert_eq!(watch(None, &[]), [true; 4]);
        assert_eq!(watch(Some(&["impact_factor", "contact_force_*"]), &[]), [false; 4]);
        assert_eq!(watch(Some(&["impact_factor"]), &["pad_force_max_n"]), [true, false, false, false]);
        assert_eq!(watch(Some(&["*_max_m"]), &[]), [false, true, false, true]);
        assert_eq!(watch(Some(&["foundation_load_max_n_m"]), &[]), [false, false, true, false]);
        assert_eq!(watch(Some(&["zone_*"]), &[]), [false, false, false, true]);
        assert_eq!(watch(Some(&["zo*"]), &[]), [false, false, false, true]);
        assert_eq!(watch(Some(&["ballast_force_max_n"]), &[]), [false, false, false, true]);
        assert_eq!(watch(Some(&["*"]), &[]), [true; 4]);
        assert_eq!(watch(Some(&["wheel_*"]), &[]), [false; 4]);
    }

    /// Sizes of a grid of zips: each zip has `k` parameters of length `len`.
    fn grid_of_zips(shape: &[(usize, usize)]) -> SweepSpec {
        let fields =
            ["train.speed", "track.length", "track.pads.stiffness", "track.pads.spacing", "track.rail.mass_per_length"];
        let mut f = 0;
        let mut children = Vec::new();
        for &(k, len) in shape {
            let mut zip = Vec::new();
            for _ in 0..k {
                let base = [40.0, 6.0, 1e8, 0.6, 60.0][f];
                zip.push(param(fields[f], (0..len).map(|i| json!(base * (1.0 + 0.01 * i as f64))).collect()));
                f += 1;
            }
            children.push(if k == 1 { zip.pop().unwrap() } else { SweepSpec { zip: Some(zip), ..Default::default() } });
        }
        SweepSpec { grid: Some(children), ..Default::default() }
    }

    fn reorder_keys(v: &Value) -> Value {
        match v {
            Value::Object(m) => {
                let mut pairs: Vec<_> = m.iter().collect();
                pairs.reverse();
                Value::Object(pairs.into_iter().map(|(k, v)| (k.clone(), reorder_keys(v))).collect())
            }
            Value::Array(a) => Value::Array(a.iter().map(reorder_keys).collect()),
            other => other.clone(),
        }
    }

    #[test]
    fn distinct_values_are_linear_in_the_runs() {
        // 60,000 runs, 30,000 distinct values, each twice. A pairwise scan (the former `plan`)
        // makes ~9e8 value comparisons here, several seconds; one pass with a hash set takes
        // tens of milliseconds. The 2 s bound leaves a factor > 20 for a loaded machine.
        let s = study(param("train.speed", vec![json!(40.0)])).unwrap();
        let mut big = s.clone();
        big.runs = (0..60_000)
            .map(|i| Run { index: i, values: vec![json!((i % 30_000) as f64)], ..s.runs[0].clone() })
            .collect();
        let t0 = std::time::Instant::now();
        let d = big.distinct_values(0);
        let took = t0.elapsed();
        assert_eq!(d.len(), 30_000);
        assert_eq!((d[0].clone(), d[29_999].clone()), (json!(0.0), json!(29_999.0)));
        assert!(took.as_secs_f64() < 2.0, "distinct values of 60,000 runs took {took:?}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]

        #[test]
        fn run_count_is_the_product_and_ids_are_unique(shape in proptest::collection::vec((1usize..3, 1usize..5), 1..3)) {
            let total_fields: usize = shape.iter().map(|s| s.0).sum();
            prop_assume!(total_fields <= 5);
            let s = study(grid_of_zips(&shape)).unwrap();
            let expected: usize = shape.iter().map(|s| s.1).product();
            prop_assert_eq!(s.runs.len(), expected);
            let ids: std::collections::HashSet<_> = s.runs.iter().map(|r| r.id).collect();
            prop_assert_eq!(ids.len(), expected);
            // Every run's id is the id of its own resolved model, rebuilt independently from
            // the base model and the run's values.
            for r in &s.runs {
                let mut v = s.base.clone();
                for (p, val) in s.parameters.iter().zip(&r.values) {
                    path::set(&mut v, &s.base, &p.path, val.clone()).unwrap();
                }
                prop_assert_eq!(run_id_of(&v).unwrap(), r.id);
                prop_assert_eq!(&serde_json::to_value(&r.params).unwrap(), &canonical_model(&v).unwrap().1);
            }
        }

        #[test]
        fn ids_ignore_key_order_and_integer_spelling(speed in 1u32..300, stiff in 1u32..1000) {
            let mut a = model();
            a["train"]["speed"] = json!(speed);
            a["track"]["pads"]["stiffness"] = json!(stiff as f64 * 1e6);
            let mut b = reorder_keys(&a);
            b["train"]["speed"] = json!(speed as f64);
            prop_assert_eq!(run_id_of(&a).unwrap(), run_id_of(&b).unwrap());
            let mut c = a.clone();
            c["train"]["speed"] = json!(speed as f64 + 0.5);
            prop_assert_ne!(run_id_of(&a).unwrap(), run_id_of(&c).unwrap());
        }

        #[test]
        fn ids_do_not_depend_on_position_in_the_sweep(n in 2usize..8, extra in 1usize..4) {
            let vals = |k: usize| (0..k).map(|i| json!(20.0 + i as f64)).collect::<Vec<_>>();
            let small = study(param("train.speed", vals(n))).unwrap();
            let mut more = vals(n + extra);
            more.reverse();
            let big = study(param("train.speed", more)).unwrap();
            let big_ids: std::collections::HashSet<_> = big.runs.iter().map(|r| r.id).collect();
            for r in &small.runs {
                prop_assert!(big_ids.contains(&r.id));
            }
        }
    }
}
