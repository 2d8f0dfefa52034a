//! `trackdyn.simulate`: one run, as `trackdyn simulate` makes it ([`trackdyn_study::Single`]).

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyBytes;
use trackdyn_study::{Single, SingleOutcome};

use crate::errors;

/// One history column: name, unit, samples as little-endian f64 bytes.
type Column = (String, &'static str, Py<PyBytes>);

/// Run one simulation of the model in `file`, or of the model JSON text `model` (exactly one
/// of the two), with `sets` (`PATH=VALUE`) applied. Returns the results as the JSON text
/// `trackdyn simulate` prints, and with `history` the history columns. The run steps on its
/// own thread, the GIL released; Ctrl-C raises `KeyboardInterrupt` at once (the run then
/// ends in the background and its result is dropped).
#[pyfunction]
#[pyo3(signature = (file, model, sets, history))]
pub fn simulate(
    py: Python<'_>,
    file: Option<PathBuf>,
    model: Option<String>,
    sets: Vec<String>,
    history: bool,
) -> PyResult<(String, Option<Vec<Column>>)> {
    let single = match (&file, model) {
        (Some(f), None) => Single::from_file(f, &sets),
        (None, Some(text)) => {
            let v: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("model: not JSON: {e}")))?;
            Single::from_value(v, &sets, std::path::Path::new(errors::DICT_SOURCE))
        }
        _ => return Err(pyo3::exceptions::PyTypeError::new_err("give exactly one of file and model")),
    }
    .map_err(|e| errors::model_file_error(py, &e))?;
    let (done, signal) = crate::wait::wait(py, move || single.run(history), || false)?;
    if let Some(e) = signal {
        return Err(e);
    }
    let out: SingleOutcome = match done {
        Some(Ok(o)) => o,
        Some(Err(e)) => {
            let msg = format!("simulation failed: {e}");
            return Err(errors::solver_error(py, &e, file.as_deref(), msg));
        }
        None => return Err(pyo3::exceptions::PyRuntimeError::new_err("the simulation returned nothing")),
    };
    let json = serde_json::to_string_pretty(&serde_json::Value::Object(out.results))
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let columns = out.history.map(|h| {
        h.into_iter()
            .map(|(name, unit, v)| {
                let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
                (name, unit, PyBytes::new(py, &bytes).unbind())
            })
            .collect()
    });
    Ok((json, columns))
}
