//! `trackdyn simulate`: one run, results as JSON on stdout.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use trackdyn_study::Single;

/// Run one simulation and print its results as one JSON object.
///
/// FILE is a model file, or a study file whose base model is used. Keys of the output are the
/// column names of `runs.parquet` (units in the suffix: `_m`, `_n`, `_m_s2`, `_s`), plus
/// `wheels` (per-wheel results), `vehicles` (per-vehicle results) and `wall_time_s`; first
/// come `run_id` (the id a study gives this model) and `parameters` (the --set overrides).
#[derive(clap::Args)]
pub struct Args {
    /// Model or study file (JSON, or TOML for a name ending in .toml).
    file: PathBuf,
    /// Override a parameter by dotted path, e.g. `--set train.speed=37`. Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Also write the time histories (probe deflection, contact forces, body accelerations) to
    /// this Parquet file.
    #[arg(long, value_name = "OUT.parquet")]
    history: Option<PathBuf>,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let single = Single::from_file(&a.file, &a.sets)?;
    let out = single.run(a.history.is_some()).context("simulation failed")?;
    let obj = out.results;
    if let (Some(p), Some(h)) = (&a.history, &out.history) {
        let mut meta = vec![("trackdyn.version".to_string(), env!("CARGO_PKG_VERSION").to_string())];
        meta.extend(trackdyn_study::provenance::entries());
        meta.push(("trackdyn.model".to_string(), serde_json::to_string(&single.model.params())?));
        // The results beside the model: plot-history shades the evaluation window from them.
        meta.push(("trackdyn.results".to_string(), serde_json::to_string(&obj)?));
        trackdyn_study::history::write_history(p, h, &meta)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", p.display()))?;
        eprintln!("wrote {} time steps of {} histories to {}", h[0].2.len(), h.len(), p.display());
    }
    println!("{}", serde_json::to_string_pretty(&serde_json::Value::Object(obj))?);
    Ok(ExitCode::SUCCESS)
}
