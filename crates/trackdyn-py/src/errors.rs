//! The errors of the study and solver crates as the Python exceptions of `trackdyn`
//! (defined in `python/trackdyn/_errors.py`): `ModelError` (a `ValueError`) for invalid input,
//! with the field path, the constraint and the value where the error names them;
//! `SimulationError` (a `RuntimeError`) for a run that fails numerically; `OutputError` for an
//! output directory or table that cannot be used; `OSError` (`FileNotFoundError`, ...) for the
//! file system. The message is the text the `trackdyn` command prints after `error: `.

use std::path::Path;

use pyo3::exceptions::{PyOSError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trackdyn_solver::SolverError;
use trackdyn_study::StudyError;
use trackdyn_study::model_file::ModelFileError;
use trackdyn_study::runner::RunError;

/// The name a model given as a dict has in messages.
pub const DICT_SOURCE: &str = "<model dict>";

/// `trackdyn.<class>(message, **attrs)` as an error to raise.
fn raise(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let cls = py.import("trackdyn._errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(k, v)?;
        }
        Ok(PyErr::from_value(cls.call((message.clone(),), Some(&kwargs))?))
    })();
    made.unwrap_or_else(|e| e)
}

fn text(py: Python<'_>, s: &str) -> Py<PyAny> {
    s.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None())
}

fn file_attr(py: Python<'_>, file: Option<&Path>) -> (&'static str, Py<PyAny>) {
    ("file", file.map_or_else(|| py.None(), |f| text(py, &f.display().to_string())))
}

/// An I/O error as the `OSError` subclass of its errno, with the file name.
fn os_error(path: &str, e: &std::io::Error) -> PyErr {
    match e.raw_os_error() {
        Some(errno) => PyOSError::new_err((errno, e.to_string(), path.to_string())),
        None => PyOSError::new_err(format!("{path}: {e}")),
    }
}

/// The field path a solver format message starts with (`train.speed: invalid type ...`), if
/// it does: a dotted path is one word of letters, digits, `_`, `.`, `[`, `]`.
fn leading_path(msg: &str) -> Option<&str> {
    let (head, _) = msg.split_once(": ")?;
    let is_path = !head.is_empty() && head.chars().all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c));
    is_path.then_some(head)
}

/// A solver error of the model in `file` (`None`: a model given as a value).
pub fn solver_error(py: Python<'_>, e: &SolverError, file: Option<&Path>, message: String) -> PyErr {
    match e {
        SolverError::Invalid(fields) => {
            let list = PyList::empty(py);
            for f in fields {
                let d = PyDict::new(py);
                let _ = d.set_item("path", &f.path);
                let _ = d.set_item("constraint", &f.constraint);
                let _ = d.set_item("value", &f.value);
                let _ = list.append(d);
            }
            let first = &fields[0];
            let attrs = [
                ("path", text(py, &first.path)),
                ("constraint", text(py, &first.constraint)),
                ("value", text(py, &first.value)),
                ("errors", list.into_any().unbind()),
                file_attr(py, file),
            ];
            raise(py, "ModelError", message, &attrs)
        }
        SolverError::Format(msg) => {
            let path = leading_path(msg).map_or_else(|| py.None(), |p| text(py, p));
            raise(py, "ModelError", message, &[("path", path), file_attr(py, file)])
        }
        SolverError::Unsupported { field, .. } => {
            raise(py, "ModelError", message, &[("path", text(py, field)), file_attr(py, file)])
        }
        SolverError::Singular(_) => raise(py, "SimulationError", message, &[]),
        SolverError::Numerical { step, time_s, .. } => {
            let step = step.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None());
            let time = time_s.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None());
            raise(py, "SimulationError", message, &[("step", step), ("time_s", time)])
        }
    }
}

/// An error reading a model (or a study's base model).
pub fn model_file_error(py: Python<'_>, e: &ModelFileError) -> PyErr {
    let message = e.to_string();
    match e {
        ModelFileError::Io { path, error } => os_error(&path.display().to_string(), error),
        ModelFileError::Model { path, error } => {
            let file = (path.as_os_str() != DICT_SOURCE).then_some(path.as_path());
            solver_error(py, error, file, message)
        }
        ModelFileError::Override(msg) => {
            // `unknown parameter path `P`...`, or `P=VALUE: ...`.
            let path = msg
                .split_once("unknown parameter path `")
                .and_then(|(_, rest)| rest.split_once('`'))
                .map(|(p, _)| p)
                .or_else(|| msg.split_once('=').map(|(p, _)| p).filter(|p| leading_path(&format!("{p}: ")).is_some()));
            let path = path.map_or_else(|| py.None(), |p| text(py, p));
            raise(py, "ModelError", message, &[("path", path)])
        }
        ModelFileError::Syntax { path, line, column, .. } => {
            let line = line.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None());
            let col = column.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None());
            raise(py, "ModelError", message, &[file_attr(py, Some(path.as_path())), ("line", line), ("column", col)])
        }
        ModelFileError::Unsupported(p) | ModelFileError::NotAModel(p) => {
            raise(py, "ModelError", message, &[file_attr(py, Some(p.as_path()))])
        }
        ModelFileError::Reference { path, .. } => {
            raise(py, "ModelError", message, &[("path", text(py, "model")), file_attr(py, Some(path.as_path()))])
        }
        ModelFileError::Value { path, msg } => {
            let key = leading_path(msg).map_or_else(|| py.None(), |k| text(py, k));
            raise(py, "ModelError", message, &[("path", key), file_attr(py, Some(path.as_path()))])
        }
        ModelFileError::Set { path, key, .. } => {
            let field = text(py, &format!("set.{key}"));
            raise(py, "ModelError", message, &[("path", field), file_attr(py, Some(path.as_path()))])
        }
        ModelFileError::Cycle(_) => raise(py, "ModelError", message, &[("path", text(py, "model"))]),
    }
}

/// An error loading or expanding the study in `file`.
pub fn study_error(py: Python<'_>, e: &StudyError, file: &Path) -> PyErr {
    match e {
        StudyError::File(e) => model_file_error(py, e),
        StudyError::Invalid { path, .. } => {
            let prefix = format!("{}: ", file.display());
            let field = path.strip_prefix(&prefix).unwrap_or(path);
            raise(py, "ModelError", e.to_string(), &[("path", text(py, field)), file_attr(py, Some(file))])
        }
    }
}

/// An error of a batch: its output directory or tables.
pub fn run_error(py: Python<'_>, e: &RunError) -> PyErr {
    use trackdyn_study::outdir::DirError;
    use trackdyn_study::parquet_file::TableError;
    match e {
        RunError::Dir(DirError::Io { path, source }) => os_error(&path.display().to_string(), source),
        RunError::Dir(DirError::Write(TableError::Io { path, source }))
        | RunError::Table(TableError::Io { path, source }) => os_error(path, source),
        RunError::Pool { .. } => PyRuntimeError::new_err(e.to_string()),
        _ => raise(py, "OutputError", e.to_string(), &[]),
    }
}
