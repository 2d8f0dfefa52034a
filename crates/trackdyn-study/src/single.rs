//! One run outside a study, as `trackdyn simulate` and Python's `trackdyn.simulate` make it:
//! the model of a file (or a JSON value) with `PATH=VALUE` overrides, the id a study would
//! give it, and its results as the JSON object the command prints.
//!
//! The object's keys: `run_id`, `parameters` (the overrides, each VALUE as JSON or else as a
//! string), the result columns of `runs.parquet` by name (a non-finite value as `null`),
//! `wall_time_s`, `wheels` and `vehicles` (per-wheel and per-vehicle results).

use std::path::Path;
use std::time::Instant;

use serde_json::{Map, Value};
use trackdyn_solver::{Model, ModelParams, SolverError, simulate_with};

use crate::model_file::{self, ModelFileError};
use crate::run::{RunId, run_id_of};

/// A run ready to simulate: the validated model, its id and the overrides it was given.
#[derive(Debug, Clone)]
pub struct Single {
    /// The validated model.
    pub model: Model,
    /// The id a study gives this model.
    pub run_id: RunId,
    /// The overrides as `{path: value}`.
    pub parameters: Map<String, Value>,
}

/// A finished single run.
#[derive(Debug, Clone)]
pub struct SingleOutcome {
    /// The results as the JSON object `trackdyn simulate` prints.
    pub results: Map<String, Value>,
    /// Time histories (name, unit, samples), when asked for.
    pub history: Option<Vec<(String, &'static str, Vec<f64>)>>,
}

impl Single {
    /// The model of a model file, or of a study file's base model, with `sets` applied.
    pub fn from_file(file: &Path, sets: &[String]) -> Result<Single, ModelFileError> {
        let v = model_file::model_value(file)?;
        Single::from_value(v, sets, file)
    }

    /// The model of the JSON value `v` (a model document: `track`, `train`, ...), with `sets`
    /// applied; `source` names it in errors. Relative profile files are taken as given (to the
    /// current directory).
    pub fn from_value(mut v: Value, sets: &[String], source: &Path) -> Result<Single, ModelFileError> {
        if let Some(o) = v.as_object_mut() {
            o.remove("$schema");
        }
        model_file::apply_overrides(&mut v, sets)?;
        let wrap = |error| ModelFileError::Model { path: source.to_path_buf(), error };
        let mut params = ModelParams::from_json_value(&v).map_err(wrap)?;
        crate::profile::load_into(&mut params);
        let model = params.validate().map_err(wrap)?;
        let run_id = run_id_of(&v).map_err(wrap)?;
        Ok(Single { model, run_id, parameters: parameters(sets) })
    }

    /// Simulate: the results object, and the histories when `history` is set.
    pub fn run(&self, history: bool) -> Result<SingleOutcome, SolverError> {
        let t0 = Instant::now();
        let out = simulate_with(&self.model, trackdyn_solver::RunOptions { history, ..Default::default() })?;
        let wall = t0.elapsed().as_secs_f64();
        let mut obj = Map::new();
        obj.insert("run_id".into(), self.run_id.to_string().into());
        obj.insert("parameters".into(), Value::Object(self.parameters.clone()));
        for c in out.results.columns() {
            let v = match c.value {
                trackdyn_solver::Value::F64(x) => serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number),
                trackdyn_solver::Value::U64(x) => x.into(),
                trackdyn_solver::Value::Bool(x) => x.into(),
            };
            obj.insert(c.name.to_string(), v);
        }
        obj.insert("wall_time_s".into(), serde_json::json!(wall));
        let json = |e: serde_json::Error| SolverError::Format(e.to_string());
        obj.insert("wheels".into(), serde_json::to_value(&out.results.wheels).map_err(json)?);
        obj.insert("vehicles".into(), serde_json::to_value(&out.results.vehicles).map_err(json)?);
        Ok(SingleOutcome { results: obj, history: out.history })
    }
}

/// The overrides `PATH=VALUE` as `{path: value}`: VALUE as JSON, or else as a string.
fn parameters(sets: &[String]) -> Map<String, Value> {
    let mut parameters = Map::new();
    for s in sets {
        if let Some((p, v)) = s.split_once('=') {
            let v = serde_json::from_str(v).unwrap_or_else(|_| Value::String(v.to_string()));
            parameters.insert(p.trim().to_string(), v);
        }
    }
    parameters
}
