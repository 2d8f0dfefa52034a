//! Reading a model, either from a model file or from a study file's base model, and applying
//! `--set PATH=VALUE` overrides.
//!
//! JSON is read strictly: a key given twice in one object is an error (serde would silently
//! keep the last), a UTF-8 byte-order mark at the start is skipped. A study's `model` path is
//! resolved relative to the study file's real location (a symbolic link to a study finds the
//! model beside its target); an absolute path is taken as it is, and a relative one may reach a
//! neighbouring directory with `..` (the shipped studies share base models that way): a study
//! may read any model its user can (docs/reliability.md, "Paths"). A chain of study files
//! that refers back to one of its own files is refused as a cycle.
//!
//! Study and model files are JSON, or TOML when their name ends in `.toml` (the same keys and
//! nesting: tables for objects, arrays of tables for lists of objects). A top-level `$schema`
//! key, for editors, is ignored in model files as in study files.
//!
//! A relative `track.irregularity.file` (a profile CSV) is made relative to the real
//! directory of the file the model is written in (the model file, or the study file for an
//! inline model) before the study layer reads it ([`crate::profile`]).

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
    /// The file is not valid JSON (or TOML).
    #[error("{path}: invalid {format} at line {line} column {column}: {msg}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// `JSON` or `TOML`.
        format: &'static str,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        msg: String,
    },
    /// A value TOML can write but a trackdyn file cannot hold (nan, inf, a date-time).
    #[error("{path}: {msg}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The key path, what is wrong and the value.
        msg: String,
    },
    /// A file type that is neither JSON nor TOML.
    #[error("{0}: study and model files are JSON (.json) or TOML (.toml); convert it to one of them")]
    Unsupported(PathBuf),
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
    /// An entry of a study's `set` block cannot be applied.
    #[error("{path}: set.{key}: {msg}")]
    Set {
        /// The study file.
        path: PathBuf,
        /// The entry's key, a dotted path.
        key: String,
        /// Why it cannot be applied.
        msg: String,
    },
    /// The model is invalid.
    #[error("{path}: {error}")]
    Model {
        /// The file.
        path: PathBuf,
        /// The cause.
        error: SolverError,
    },
}

/// Read and parse a study or model file: TOML when the name ends in `.toml`, JSON otherwise
/// (YAML is refused by name); syntax errors with line and column. In JSON, duplicate keys
/// are refused and a leading UTF-8 byte-order mark skipped.
pub fn read_document(p: &Path) -> Result<Value, ModelFileError> {
    let ext = p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("yaml" | "yml")) {
        return Err(ModelFileError::Unsupported(p.to_path_buf()));
    }
    let text = crate::input::read_text(p, crate::input::MAX_DOCUMENT_BYTES)
        .map_err(|error| ModelFileError::Io { path: p.to_path_buf(), error })?;
    if ext.as_deref() == Some("toml") {
        let table: toml::Table = toml::from_str(&text).map_err(|e| {
            let (line, column) = line_column(&text, e.span().map_or(0, |s| s.start));
            let msg = e.message().trim().to_string();
            ModelFileError::Syntax { path: p.to_path_buf(), format: "TOML", line, column, msg }
        })?;
        return toml_to_json(toml::Value::Table(table), "")
            .map_err(|msg| ModelFileError::Value { path: p.to_path_buf(), msg });
    }
    crate::strict_json::from_str(&text).map_err(|e| ModelFileError::Syntax {
        path: p.to_path_buf(),
        format: "JSON",
        line: e.line(),
        column: e.column(),
        msg: e.to_string().split(" at line").next().unwrap_or_default().to_string(),
    })
}

/// A TOML value as JSON, refusing what JSON refuses: `nan` and `inf` are not numbers of a
/// trackdyn file (serde would turn them into JSON nulls, "absent", silently), and a date-time
/// is no value of one. `at` is the key path, for the message.
fn toml_to_json(v: toml::Value, at: &str) -> Result<Value, String> {
    let key = |k: &str| if at.is_empty() { k.to_string() } else { format!("{at}.{k}") };
    Ok(match v {
        toml::Value::String(s) => Value::String(s),
        toml::Value::Integer(i) => Value::from(i),
        toml::Value::Float(x) => match serde_json::Number::from_f64(x) {
            Some(n) => Value::Number(n),
            None => return Err(format!("{at}: must be a finite number, got {x}")),
        },
        toml::Value::Boolean(b) => Value::Bool(b),
        toml::Value::Datetime(d) => {
            return Err(format!("{at}: a date-time is not a value of a trackdyn file, got {d}"));
        }
        toml::Value::Array(a) => Value::Array(
            a.into_iter().enumerate().map(|(i, e)| toml_to_json(e, &format!("{at}[{i}]"))).collect::<Result<_, _>>()?,
        ),
        toml::Value::Table(t) => Value::Object(
            t.into_iter().map(|(k, e)| Ok((k.clone(), toml_to_json(e, &key(&k))?))).collect::<Result<_, String>>()?,
        ),
    })
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Longest chain of study files referring to one another.
const MAX_REFERENCES: usize = 16;

/// The model JSON of a file: a model file as is, or a study file's `model` (inline object, or
/// a path relative to the study file) with the study's `set` block applied.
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

/// The file a `model` path names: an absolute path as it is, a relative one relative to the
/// real directory of the study file.
fn referenced_path(study_file: &Path, real: &Path, reference: &str) -> Result<PathBuf, ModelFileError> {
    let bad = |msg: String| ModelFileError::Reference { path: study_file.to_path_buf(), msg };
    if reference.trim().is_empty() {
        return Err(bad("must be the path of a model file, got an empty string".into()));
    }
    let target = real.parent().unwrap_or(Path::new("/")).join(reference);
    if !target.exists() {
        return Err(bad(format!(
            "no model file `{reference}`: a relative path is relative to the study file, so it names {}",
            target.display()
        )));
    }
    Ok(target)
}

fn model_value_in(p: &Path, chain: &mut Vec<PathBuf>) -> Result<Value, ModelFileError> {
    let real = real_path(p)?;
    if chain.contains(&real) || chain.len() >= MAX_REFERENCES {
        let names: Vec<String> = chain.iter().chain([&real]).map(|c| c.display().to_string()).collect();
        return Err(ModelFileError::Cycle(names.join(" -> ")));
    }
    chain.push(real.clone());
    let mut v = read_document(p)?;
    let dir = real.parent().unwrap_or(Path::new("/"));
    if v.get("track").is_some() || v.get("train").is_some() {
        if let Some(o) = v.as_object_mut() {
            o.remove("$schema");
        }
        resolve_files(&mut v, dir);
        return Ok(v);
    }
    let mut model = match v.get("model") {
        Some(Value::Object(_)) => inline_model(&v["model"], dir),
        Some(Value::String(rel)) => {
            let target = referenced_path(p, &real, rel)?;
            model_value_in(&target, chain)?
        }
        _ => return Err(ModelFileError::NotAModel(p.to_path_buf())),
    };
    if let Some(Value::Object(set)) = v.get("set") {
        crate::set_block::apply(&mut model, set).map_err(|(key, e)| ModelFileError::Set {
            path: p.to_path_buf(),
            key,
            msg: e.to_string(),
        })?;
    }
    Ok(model)
}

/// Make the files a model names (`track.irregularity.file`) relative to `dir`, the real
/// directory of the file the model was written in, so that the solver, which reads them,
/// finds them wherever the command runs. An absolute path is left as it is. A `--set` or a
/// swept value is applied afterwards and taken as given (relative to the current directory).
pub fn resolve_files(model: &mut Value, dir: &Path) {
    if let Some(Value::String(f)) = model.pointer_mut("/track/irregularity/file")
        && !Path::new(f.as_str()).is_absolute()
    {
        *f = dir.join(f.as_str()).to_string_lossy().into_owned();
    }
}

/// A study's inline `model` object with its files resolved relative to the study file's real
/// directory `dir` ([`resolve_files`]).
pub fn inline_model(model: &Value, dir: &Path) -> Value {
    let mut m = model.clone();
    resolve_files(&mut m, dir);
    m
}

pub use crate::path::with_defaults;

/// Apply `PATH=VALUE` overrides; VALUE is JSON (`37`, `true`, `null`, `"x"`) or a bare string.
pub fn apply_overrides(v: &mut Value, sets: &[String]) -> Result<(), ModelFileError> {
    for s in sets {
        // Each override sees the ones before it: `track.irregularity={...}` then a field of it.
        let reference = with_defaults(v).unwrap_or_else(|| v.clone());
        let (p, val) =
            s.split_once('=').ok_or_else(|| ModelFileError::Override(format!("`{s}`: expected PATH=VALUE")))?;
        let val = override_value(p.trim(), val)?;
        path::set(v, &reference, p.trim(), val).map_err(|e| ModelFileError::Override(e.to_string()))?;
    }
    Ok(())
}

/// The value of `--set PATH=TEXT`: JSON, or else the text as a string. A number too large
/// for a 64-bit float (`1e400`) is an error, not a string, and so is malformed JSON: a text
/// that starts like an object, an array or a quoted string.
fn override_value(path: &str, text: &str) -> Result<Value, ModelFileError> {
    match crate::strict_json::from_str(text) {
        Ok(v) => Ok(v),
        Err(_) if text.trim().parse::<f64>().is_ok() => Err(ModelFileError::Override(format!(
            "{path}={text}: the number must be finite and within a 64-bit float (magnitude below about 1.8e308)"
        ))),
        Err(e) if text.trim_start().starts_with(['{', '[', '"']) => {
            let what = e.to_string();
            Err(ModelFileError::Override(format!(
                "{path}={text}: invalid JSON at column {}: {}",
                e.column(),
                what.split(" at line").next().unwrap_or_default()
            )))
        }
        Err(_) => Ok(Value::String(text.to_string())),
    }
}

/// Load, override and validate the model of a model or study file.
pub fn load_model(p: &Path, sets: &[String]) -> Result<Model, ModelFileError> {
    let mut v = model_value(p)?;
    apply_overrides(&mut v, sets)?;
    let wrap = |error| ModelFileError::Model { path: p.to_path_buf(), error };
    let mut params = ModelParams::from_json_value(&v).map_err(wrap)?;
    crate::profile::load_into(&mut params);
    params.validate().map_err(wrap)
}

#[cfg(test)]
mod toml_tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn toml_reads_as_the_same_document_as_json() {
        let d = tempfile::tempdir().unwrap();
        let json = write(
            d.path(),
            "m.json",
            r#"{"train": {"speed": 37.5, "vehicles": [{"type": "moving_force", "load": 1e5}]}}"#,
        );
        let toml = write(
            d.path(),
            "m.toml",
            "[train]\nspeed = 37.5\n\n[[train.vehicles]]\ntype = \"moving_force\"\nload = 1e5\n",
        );
        assert_eq!(read_document(&toml).unwrap(), read_document(&json).unwrap());
    }

    #[test]
    fn toml_syntax_errors_give_line_and_column() {
        let d = tempfile::tempdir().unwrap();
        let p = write(d.path(), "s.toml", "name = \"x\"\n[sweep]\nparameter = train.speed\n");
        let e = read_document(&p).unwrap_err().to_string();
        // The bare word `train.speed` starts at line 3, column 13.
        assert!(e.contains("invalid TOML at line 3 column 13"), "{e}");
    }

    #[test]
    fn yaml_is_refused_by_name_and_schema_key_ignored_in_models() {
        let d = tempfile::tempdir().unwrap();
        let e = read_document(&write(d.path(), "s.yaml", "name: x\n")).unwrap_err().to_string();
        assert!(e.contains("JSON (.json) or TOML (.toml)"), "{e}");
        let m = write(d.path(), "m.json", r#"{"$schema": "../model.schema.json", "train": {"speed": 1}}"#);
        assert_eq!(model_value(&m).unwrap(), serde_json::json!({"train": {"speed": 1}}));
    }

    #[test]
    fn profile_files_resolve_relative_to_the_file_that_names_them() {
        let d = tempfile::tempdir().unwrap();
        let real = std::fs::canonicalize(d.path()).unwrap();
        std::fs::create_dir(d.path().join("sub")).unwrap();
        let irr = |f: &str| format!(r#"{{"track": {{"irregularity": {{"kind": "profile", "file": "{f}"}}}}}}"#);
        let m = write(&d.path().join("sub"), "m.json", &irr("p.csv"));
        let got = model_value(&m).unwrap();
        let want = real.join("sub").join("p.csv").to_string_lossy().into_owned();
        assert_eq!(got["track"]["irregularity"]["file"], Value::String(want));
        // A study's inline model: relative to the study file; a study naming the model file:
        // relative to the model file, not to the study.
        let s = write(d.path(), "s.json", &format!(r#"{{"name": "x", "model": {}}}"#, irr("q.csv")));
        let want = real.join("q.csv").to_string_lossy().into_owned();
        assert_eq!(model_value(&s).unwrap()["track"]["irregularity"]["file"], Value::String(want));
        let s2 = write(d.path(), "s2.json", r#"{"name": "x", "model": "sub/m.json"}"#);
        let want = real.join("sub").join("p.csv").to_string_lossy().into_owned();
        assert_eq!(model_value(&s2).unwrap()["track"]["irregularity"]["file"], Value::String(want));
        // An absolute path stays as it is.
        let abs = real.join("abs.csv").to_string_lossy().into_owned();
        let m = write(d.path(), "a.json", &irr(&abs));
        assert_eq!(model_value(&m).unwrap()["track"]["irregularity"]["file"], Value::String(abs));
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\ncé d", 7), (2, 4));
        assert_eq!(line_column("x", 0), (1, 1));
    }
}
