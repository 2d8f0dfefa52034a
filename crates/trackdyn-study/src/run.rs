//! A run of a study: its stable [`RunId`], the values of the swept [`Parameter`]s and its
//! resolved model; [`Run::new`] is the one place a run is built, for the sweep's runs and for
//! the runs refinement adds.
//!
//! A run's id is a hash of its canonical resolved model (the model deserialised into the typed
//! parameters and serialised back, every default written out), so it does not depend on key
//! order, on `1` vs `1.0` for a float field, or on the run's position in the sweep: adding
//! values to a sweep keeps the ids of the runs already there.

use std::fmt;

use serde_json::Value;
use trackdyn_solver::{ModelParams, SolverError};

use crate::error::{StudyError, invalid};
use crate::path;

/// Most runs one study may expand to.
pub const MAX_RUNS: usize = 10_000_000;

/// The stable id of a run: 64 bits of XXH3 over its canonical resolved model, shown as 16 hex
/// digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RunId(pub u64);

impl RunId {
    /// The id of a model value already in canonical form (see [`canonical_model`]).
    pub fn of_canonical(c: &Value) -> RunId {
        RunId(hash_text(&c.to_string()))
    }
}

impl fmt::Display for RunId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

impl std::str::FromStr for RunId {
    type Err = std::num::ParseIntError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        u64::from_str_radix(s, 16).map(RunId)
    }
}

/// Hash of a canonical JSON text.
pub fn hash_text(s: &str) -> u64 {
    twox_hash::XxHash3_64::oneshot(s.as_bytes())
}

/// The canonical form of a model value: typed, every default written out, fields in the
/// order of the Rust types.
pub fn canonical_model(v: &Value) -> Result<(ModelParams, Value), SolverError> {
    let p = ModelParams::from_json_value(v)?;
    let c = serde_json::to_value(&p).map_err(|e| SolverError::Format(e.to_string()))?;
    Ok((p, c))
}

/// The id of a model value (any form: it is made canonical first), as `trackdyn simulate`
/// reports it.
pub fn run_id_of(v: &Value) -> Result<RunId, SolverError> {
    let (_, c) = canonical_model(v)?;
    Ok(RunId::of_canonical(&c))
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Dotted path into the model; also the column name.
    pub path: String,
    /// Unit, from the model field's documentation (`m/s`, `N/m`; `1` for dimensionless).
    pub unit: Option<String>,
}

/// The values given to a run: (index into the study's parameters, value), set in this order.
pub type Assignment = Vec<(usize, Value)>;

/// One expanded run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Position in the expansion.
    pub index: usize,
    /// Stable id: the hash of `params` in canonical form.
    pub id: RunId,
    /// The canonical value of each swept parameter (same order as the study's parameters).
    pub values: Vec<Value>,
    /// The run's model parameters, parsed once when the study is expanded and used as they are
    /// for the id, the cost estimate, the run itself and `plan`'s check.
    pub params: ModelParams,
    /// 0 for a run of the sweep; k for a run added by round k of `refine`.
    pub round: u32,
}

impl Run {
    /// The run at `index`, added by round `round` (0 for the sweep): the `base` model with each
    /// `(parameter, value)` of `assignment` set in turn, made canonical; its id is the hash of
    /// that canonical model and its values are read back from it. An error names the run by
    /// its index and its assignment.
    pub fn new(
        base: &Value,
        parameters: &[Parameter],
        assignment: &[(usize, Value)],
        index: usize,
        round: u32,
    ) -> Result<Run, StudyError> {
        let here = || format!("run {index} ({})", describe_assignment(parameters, assignment));
        let mut v = base.clone();
        for (pi, val) in assignment {
            path::set(&mut v, base, &parameters[*pi].path, val.clone()).map_err(|e| invalid(here(), e.to_string()))?;
        }
        let (params, c) = canonical_model(&v).map_err(|e| invalid(here(), e.to_string()))?;
        let id = RunId::of_canonical(&c);
        let values = parameters.iter().map(|p| path::get(&c, &p.path).cloned().unwrap_or(Value::Null)).collect();
        Ok(Run { index, id, values, params, round })
    }
}

/// `path = value, ...` of an assignment (`base model` for none).
pub(crate) fn describe_assignment(params: &[Parameter], asg: &[(usize, Value)]) -> String {
    if asg.is_empty() {
        return "base model".into();
    }
    asg.iter().map(|(i, v)| format!("{} = {v}", params[*i].path)).collect::<Vec<_>>().join(", ")
}
