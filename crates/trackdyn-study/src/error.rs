//! The error of reading, checking or expanding a study.

use crate::model_file::ModelFileError;

/// Errors reading, checking or expanding a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study or its model file cannot be read or parsed.
    #[error(transparent)]
    File(#[from] ModelFileError),
    /// Something in the study is wrong; `path` locates it in the study file.
    #[error("{path}: {msg}")]
    Invalid {
        /// Where, e.g. `sweep.grid[1].range.step`.
        path: String,
        /// What is wrong, with the value.
        msg: String,
    },
}

/// An invalid-study error at `path` (for the modules that check parts of a study).
pub(crate) fn invalid(path: impl Into<String>, msg: impl Into<String>) -> StudyError {
    StudyError::Invalid { path: path.into(), msg: msg.into() }
}
