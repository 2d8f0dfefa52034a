//! Reading a model, either from a model file or from a study file's base model, and applying
//! `--set PATH=VALUE` overrides.
//!
//! JSON is read strictly: a key given twice in one object is an error (serde would silently
//! keep the last), a UTF-8 byte-order mark at the start is skipped. A study's `model` path is
//! resolved relative to the study file's real location (a symbolic link to a study finds the
//! model beside its target); it must be a relative path, and it may reach a neighbouring
//! directory with `..` (the shipped studies share base models that way). A chain of study files
//! that refers back to one of its own files is refused as a cycle.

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
    /// A study's `model` reference is not a usable path.
    #[error("{path}: model: {msg}")]
    Reference {
        /// The study file.
        path: PathBuf,
        /// What is wrong, with the value.
        msg: String,
    },
    /// Study files whose `model` references lead back to one of them.
    #[error("model references form a cycle: {0}")]
    Cycle(String),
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

/// Read and parse a JSON file, with line and column on syntax errors; duplicate keys are
/// refused and a leading UTF-8 byte-order mark skipped.
pub fn read_json(p: &Path) -> Result<Value, ModelFileError> {
    let text = std::fs::read_to_string(p).map_err(|error| ModelFileError::Io { path: p.to_path_buf(), error })?;
    crate::strict_json::from_str(&text).map_err(|e| ModelFileError::Syntax {
        path: p.to_path_buf(),
        line: e.line(),
        column: e.column(),
        msg: e.to_string().split(" at line").next().unwrap_or_default().to_string(),
    })
}

/// Longest chain of study files referring to one another.
const MAX_REFERENCES: usize = 16;

/// The model JSON of a file: a model file as is, or a study file's `model` (inline object, or
/// a path relative to the study file).
pub fn model_value(p: &Path) -> Result<Value, ModelFileError> {
    model_value_in(p, &mut Vec::new())
}

/// The model a study file's `model` path `reference` names.
pub fn referenced_model(study_file: &Path, reference: &str) -> Result<Value, ModelFileError> {
    let mut chain = vec![real_path(study_file)?];
    let target = referenced_path(study_file, &chain[0], reference)?;
    model_value_in(&target, &mut chain)
}

fn real_path(p: &Path) -> Result<PathBuf, ModelFileError> {
    std::fs::canonicalize(p).map_err(|error| ModelFileError::Io { path: p.to_path_buf(), error })
}

/// The file a `model` path names: relative to the real directory of the study file.
fn referenced_path(study_file: &Path, real: &Path, reference: &str) -> Result<PathBuf, ModelFileError> {
    let bad = |msg: String| ModelFileError::Reference { path: study_file.to_path_buf(), msg };
    if reference.trim().is_empty() {
        return Err(bad("must be the path of a model file, got an empty string".into()));
    }
    let rel = Path::new(reference);
    if rel.has_root() || rel.is_absolute() {
        return Err(bad(format!("must be a path relative to the study file, got the absolute path `{reference}`")));
    }
    Ok(real.parent().unwrap_or(Path::new("/")).join(rel))
}

fn model_value_in(p: &Path, chain: &mut Vec<PathBuf>) -> Result<Value, ModelFileError> {
    let real = real_path(p)?;
    if chain.contains(&real) || chain.len() >= MAX_REFERENCES {
        let names: Vec<String> = chain.iter().chain([&real]).map(|c| c.display().to_string()).collect();
        return Err(ModelFileError::Cycle(names.join(" -> ")));
    }
    chain.push(real.clone());
    let v = read_json(p)?;
    if v.get("track").is_some() || v.get("train").is_some() {
        return Ok(v);
    }
    match v.get("model") {
        Some(Value::Object(_)) => Ok(v["model"].clone()),
        Some(Value::String(rel)) => {
            let target = referenced_path(p, &real, rel)?;
            model_value_in(&target, chain)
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
        let val = override_value(p.trim(), val)?;
        path::set(v, &reference, p.trim(), val).map_err(|e| ModelFileError::Override(e.to_string()))?;
    }
    Ok(())
}

/// The value of `--set PATH=TEXT`: JSON, or else the text as a string; a number too large
/// for a 64-bit float (`1e400`) is an error, not a string.
fn override_value(path: &str, text: &str) -> Result<Value, ModelFileError> {
    match crate::strict_json::from_str(text) {
        Ok(v) => Ok(v),
        Err(_) if text.trim().parse::<f64>().is_ok() => Err(ModelFileError::Override(format!(
            "{path}={text}: the number must be finite and within a 64-bit float (magnitude below about 1.8e308)"
        ))),
        Err(_) => Ok(Value::String(text.to_string())),
    }
}

/// Load, override and validate the model of a model or study file.
pub fn load_model(p: &Path, sets: &[String]) -> Result<Model, ModelFileError> {
    let mut v = model_value(p)?;
    apply_overrides(&mut v, sets)?;
    let wrap = |error| ModelFileError::Model { path: p.to_path_buf(), error };
    ModelParams::from_json_value(&v).map_err(wrap)?.validate().map_err(wrap)
}
