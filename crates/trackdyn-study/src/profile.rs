//! Loading the profile files a model names (`track.irregularity.file`) into its parameters:
//! the solver reads no files, so the study layer reads each one (a regular file within
//! [`crate::input::MAX_PROFILE_BYTES`]), parses it with the solver's
//! [`trackdyn_solver::model::irregularity::parse_profile`] and hands the points over. A file that
//! cannot be read or parsed is handed over as its error, which the model's validation
//! reports under `track.irregularity.file`.
//!
//! A relative path is relative to where it is written: the model or study file that holds
//! it (made absolute when that file is read, [`crate::model_file::resolve_files`]), the
//! study file for a swept value, the working directory for `--set`.

use std::path::Path;
use std::sync::Arc;

use trackdyn_solver::ModelParams;
use trackdyn_solver::model::irregularity::parse_profile;
use trackdyn_solver::params::{IrregularityParams, ProfilePoints};

use crate::input::{MAX_PROFILE_BYTES, read_text};

/// The points of the profile file `file`, or (constraint, value) for the message.
pub fn read_profile(file: &str) -> Result<Arc<ProfilePoints>, (String, String)> {
    let quoted = format!("\"{file}\"");
    let text =
        read_text(Path::new(file), MAX_PROFILE_BYTES).map_err(|e| (format!("cannot be read ({e})"), quoted.clone()))?;
    let (x, z) = parse_profile(&text).map_err(|(c, v)| (format!("{quoted}: {c}"), v))?;
    Ok(Arc::new(ProfilePoints { x, z }))
}

/// Load the profile file of `params`, if it names one and it is not loaded yet.
pub fn load_into(params: &mut ModelParams) {
    if let Some(IrregularityParams::Profile { file, points }) = &mut params.track.irregularity
        && points.is_none()
    {
        *points = Some(read_profile(file));
    }
}

/// Make the profile files a sweep names relative to `dir`, the real directory of the study
/// file it is written in (values of `track.irregularity.file`, and the `file` of swept
/// `track.irregularity` objects); absolute paths stay as they are.
pub fn resolve_swept_files(node: &mut crate::spec::SweepSpec, dir: &Path) {
    let resolve = |f: &mut String| {
        if !Path::new(f.as_str()).is_absolute() {
            *f = dir.join(f.as_str()).to_string_lossy().into_owned();
        }
    };
    match node.parameter.as_deref() {
        Some("track.irregularity.file") => {
            for v in node.values.iter_mut().flatten() {
                if let serde_json::Value::String(f) = v {
                    resolve(f);
                }
            }
        }
        Some("track.irregularity") => {
            for v in node.values.iter_mut().flatten() {
                if let Some(serde_json::Value::String(f)) = v.get_mut("file") {
                    resolve(f);
                }
            }
        }
        _ => {}
    }
    for child in node.grid.iter_mut().chain(node.zip.iter_mut()).flatten() {
        resolve_swept_files(child, dir);
    }
}
