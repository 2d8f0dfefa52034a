//! `trackdyn simulate`: one run, results as JSON on stdout.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use trackdyn_solver::{Value, simulate};
use trackdyn_study::model_file;

/// Run one simulation and print its results as one JSON object.
///
/// FILE is a model file, or a study file whose base model is used. Keys of the output are the
/// column names of `runs.parquet` (units in the suffix: `_m`, `_n`, `_m_s2`, `_s`), plus
/// `wheels` (per-wheel results), `vehicles` (per-vehicle results) and `wall_time_s`; first
/// come `run_id` (the id a study gives this model) and `parameters` (the --set overrides).
#[derive(clap::Args)]
pub struct Args {
    /// Model or study file (JSON, or TOML when it ends in `.toml`).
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
    let model = model_file::load_model(&a.file, &a.sets)?;
    let mut given = model_file::model_value(&a.file)?;
    model_file::apply_overrides(&mut given, &a.sets)?;
    let run_id = trackdyn_study::run::run_id_of(&given)?;
    let mut parameters = serde_json::Map::new();
    for s in &a.sets {
        if let Some((p, v)) = s.split_once('=') {
            let v = serde_json::from_str(v).unwrap_or_else(|_| serde_json::Value::String(v.to_string()));
            parameters.insert(p.trim().to_string(), v);
        }
    }
    let t0 = std::time::Instant::now();
    let out = simulate::run(&model, a.history.is_some()).context("simulation failed")?;
    let wall = t0.elapsed().as_secs_f64();
    let mut obj = serde_json::Map::new();
    obj.insert("run_id".into(), run_id.to_string().into());
    obj.insert("parameters".into(), serde_json::Value::Object(parameters));
    for c in out.results.columns() {
        let v = match c.value {
            Value::F64(x) => {
                serde_json::Number::from_f64(x).map(serde_json::Value::Number).unwrap_or(serde_json::Value::Null)
            }
            Value::U64(x) => x.into(),
            Value::Bool(x) => x.into(),
        };
        obj.insert(c.name.to_string(), v);
    }
    obj.insert("wall_time_s".into(), serde_json::json!(wall));
    obj.insert("wheels".into(), serde_json::to_value(&out.results.wheels)?);
    obj.insert("vehicles".into(), serde_json::to_value(&out.results.vehicles)?);
    if let (Some(p), Some(h)) = (&a.history, &out.history) {
        let mut meta = vec![("trackdyn.version".to_string(), env!("CARGO_PKG_VERSION").to_string())];
        meta.extend(trackdyn_study::provenance::entries());
        meta.push(("trackdyn.model".to_string(), serde_json::to_string(&model.params())?));
        // The results beside the model: plot-history shades the evaluation window from them.
        meta.push(("trackdyn.results".to_string(), serde_json::to_string(&obj)?));
        trackdyn_study::history::write_history(p, h, &meta)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", p.display()))?;
        eprintln!("wrote {} time steps of {} histories to {}", h[0].2.len(), h.len(), p.display());
    }
    println!("{}", serde_json::to_string_pretty(&serde_json::Value::Object(obj))?);
    Ok(ExitCode::SUCCESS)
}
