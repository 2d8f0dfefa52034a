//! `trackdyn plan`: validate a study and list its runs, without solving.

use std::path::PathBuf;
use std::process::ExitCode;

use serde_json::Value;
use trackdyn_study::{Shard, Study};

/// Validate a study and print its runs: their number, the swept parameters and their values.
///
/// Every run's model is built and checked; runs with invalid values are listed (they would be
/// recorded as failed by `trackdyn run`) and make the exit code 1. The plan ends with the
/// estimated cost: the time steps of the runs (each model knows its time step and duration),
/// and the CPU and wall time of the runner's schedule played out on them (runs sharing a track
/// operator stepped together in pools of up to 8 with AVX2 or AVX-512, each worker's pool
/// taking the next run of its operator as a lane frees up) at costs per run-step measured on
/// the 2-core development VM (docs/performance.md, "Cost before running"); runs costing more
/// than 4 times the median run are named.
#[derive(clap::Args)]
pub struct Args {
    /// Study file (JSON, or TOML for a name ending in .toml).
    study: PathBuf,
    /// Print JSON (with every run's id and values) instead of text.
    #[arg(long)]
    json: bool,
    /// Count the runs of shard K of N too.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Override a parameter of the base model by dotted path, as `trackdyn run --set` does
    /// (after the study's `set` block), e.g. `--set track.pads.damping=2e4` or `--set
    /// 'train.contact={"law": "hertz", "wheel_radius": 0.43}'`. Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Threads to estimate for, as `trackdyn run --jobs` (default: all cores): the wall time and
    /// also the CPU time depend on them (more workers, more pools, each emptier at its end).
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let study = Study::load_with(&a.study, &a.sets)?;
    let invalid = study.invalid_runs();
    let shard_runs = a.shard.map(|s| s.select(&study));
    let est = trackdyn_study::plan::estimate_for(&study, a.shard, a.jobs.filter(|&j| j > 0));
    if a.json {
        let v = trackdyn_study::plan::plan_json_with(&study, a.shard, &invalid, &est);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("study `{}` (hash {}): {} runs", study.spec.name, study.hash_hex(), study.runs.len());
        for (k, p) in study.parameters.iter().enumerate() {
            let vals = study.distinct_values(k);
            let show: Vec<String> = if vals.len() > 12 {
                let mut s: Vec<String> = vals[..3].iter().map(Value::to_string).collect();
                s.push("...".into());
                s.extend(vals[vals.len() - 2..].iter().map(Value::to_string));
                s
            } else {
                vals.iter().map(Value::to_string).collect()
            };
            let unit = p.unit.as_deref().map(|u| format!(" [{u}]")).unwrap_or_default();
            let noun = if vals.len() == 1 { "value" } else { "values" };
            println!("  {}{unit}: {} {noun}: {}", p.path, vals.len(), show.join(", "));
        }
        if let (Some(s), Some(sel)) = (a.shard, &shard_runs) {
            println!("  shard {s}: {} runs", sel.len());
        }
        for line in est.lines(|i| study.describe(&study.runs[i])) {
            println!("{line}");
        }
        if let Some(r) = &study.spec.refine {
            println!(
                "  refine: up to {} more runs per combination of the other parameters, not in the estimate",
                r.max_runs
            );
        }
    }
    if !invalid.is_empty() {
        for (i, e) in &invalid {
            eprintln!("run {i} ({}): {e}", study.describe(&study.runs[*i]));
        }
        eprintln!("{} of {} runs have invalid models", invalid.len(), study.runs.len());
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
