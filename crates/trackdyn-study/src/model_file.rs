//! Reading a model, either from a model file or from a study file's base model, and applying
//! `--set PATH=VALUE` overrides.

use std::path::{Path, PathBuf};

use serde_json::Value;
use trackdyn_solver::{Model, ModelParams, SolverError};

use crate::path;

/// Errors reading a model.
#[derive(Debug, thiserror::Error)]
pub enum ModelFileError {
    /// The file cannot be read.
    #[error("cannot read {path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        error: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("{path}: invalid JSON at line {line} column {column}: {msg}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        msg: String,
    },
    /// Neither a model (with `track` and `train`) nor a study (with `model`).
    #[error("{0}: neither a model file (keys `track`, `train`) nor a study file (key `model`)")]
    NotAModel(PathBuf),
    /// A `--set` override is malformed or names an unknown path.
    #[error("--set {0}")]
    Override(String),
    /// The model is invalid.
    #[error("{path}: {error}")]
    Model {
        /// The file.
        path: PathBuf,
        /// The cause.
        error: SolverError,
    },
}

/// Read and parse a JSON file, with line and column on syntax errors.
pub fn read_json(p: &Path) -> Result<Value, ModelFileError> {
    let text = std::fs::read_to_string(p).map_err(|error| ModelFileError::Io { path: p.to_path_buf(), error })?;
    serde_json::from_str(&text).map_err(|e| ModelFileError::Syntax {
        path: p.to_path_buf(),
        line: e.line(),
        column: e.column(),
        msg: e.to_string().split(" at line").next().unwrap_or_default().to_string(),
    })
}

/// The model JSON of a file: a model file as is, or a study file's `model` (inline object, or
/// a path relative to the study file).
pub fn model_value(p: &Path) -> Result<Value, ModelFileError> {
    let v = read_json(p)?;
    if v.get("track").is_some() || v.get("train").is_some() {
        return Ok(v);
    }
    match v.get("model") {
        Some(Value::Object(_)) => Ok(v["model"].clone()),
        Some(Value::String(rel)) => {
            let base = p.parent().unwrap_or(Path::new("."));
            model_value(&base.join(rel))
        }
        _ => Err(ModelFileError::NotAModel(p.to_path_buf())),
    }
}

/// The model with every default written out (optional fields as nulls), as JSON: the
/// reference for valid paths.
pub fn with_defaults(v: &Value) -> Option<Value> {
    let m = ModelParams::from_json_value(v).ok()?;
    serde_json::to_value(m).ok()
}

/// Apply `PATH=VALUE` overrides; VALUE is JSON (`37`, `true`, `null`, `"x"`) or a bare string.
pub fn apply_overrides(v: &mut Value, sets: &[String]) -> Result<(), ModelFileError> {
    let reference = with_defaults(v).unwrap_or_else(|| v.clone());
    for s in sets {
        let (p, val) =
            s.split_once('=').ok_or_else(|| ModelFileError::Override(format!("`{s}`: expected PATH=VALUE")))?;
        let val: Value = serde_json::from_str(val).unwrap_or_else(|_| Value::String(val.to_string()));
        path::set(v, &reference, p.trim(), val).map_err(|e| ModelFileError::Override(e.to_string()))?;
    }
    Ok(())
}

/// Load, override and validate the model of a model or study file.
pub fn load_model(p: &Path, sets: &[String]) -> Result<Model, ModelFileError> {
    let mut v = model_value(p)?;
    apply_overrides(&mut v, sets)?;
    let wrap = |error| ModelFileError::Model { path: p.to_path_buf(), error };
    ModelParams::from_json_value(&v).map_err(wrap)?.validate().map_err(wrap)
}
