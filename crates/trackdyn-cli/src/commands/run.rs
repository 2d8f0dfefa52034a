//! `trackdyn run`: run a study into an output directory, resuming what is already there.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use serde_json::json;
use trackdyn_study::{RunOptions, Shard, Study, run_refined};

use crate::progress::Reporter;

/// Run every run of a study (or of one shard of it), in parallel, into DIR/runs.parquet.
///
/// Completed runs are checkpointed in DIR/parts; running the same command again resumes:
/// runs already done are skipped, failed ones retried only with --retry-failed, and values
/// added to the sweep run alone. A study with a `refine` block then adds its refinement
/// rounds (not with --shard: run the merged directory again to refine it). Exit code 0 when every run succeeded, 1 when some failed
/// (see the `error` column), 2 on an error.
#[derive(clap::Args)]
pub struct Args {
    /// Study file (JSON).
    study: PathBuf,
    /// Output directory. Default: results/<study name>.
    #[arg(long, short, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads. Default: the available cores.
    #[arg(long, short, value_name = "N")]
    jobs: Option<usize>,
    /// Run again the runs recorded as failed.
    #[arg(long)]
    retry_failed: bool,
    /// Run only shard K of N (0 <= K < N), a deterministic slice by run id; combine the shard
    /// directories with `trackdyn merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Longest time [s] completed runs wait before they are checkpointed.
    #[arg(long, value_name = "SECONDS", default_value_t = 5.0)]
    checkpoint_interval: f64,
    /// Override a parameter of the base model by dotted path, e.g. `--set
    /// track.pads.damping=2e4`. Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Print a JSON summary on stdout: study, runs, ok, failed, skipped, ran, wall time, table.
    #[arg(long)]
    json: bool,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let study = Study::load_with(&a.study, &a.sets)?;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&study.spec.name));
    if !(a.checkpoint_interval.is_finite() && a.checkpoint_interval >= 0.0) {
        anyhow::bail!("--checkpoint-interval must be a number of seconds >= 0, got {}", a.checkpoint_interval);
    }
    let opts = RunOptions {
        jobs: a.jobs,
        retry_failed: a.retry_failed,
        shard: a.shard,
        checkpoint_interval: Duration::from_secs_f64(a.checkpoint_interval),
    };
    let label = match a.shard {
        Some(s) => format!("{} (shard {s})", study.spec.name),
        None => study.spec.name.clone(),
    };
    let mut reporter = Reporter::new(&label, a.quiet);
    let s = run_refined(&study, &out, &opts, &mut reporter)?;
    if a.json {
        let v = json!({
            "study": study.spec.name, "shard": a.shard.map(|s| s.to_string()),
            "runs": s.total, "ok": s.ok, "failed": s.failed, "skipped": s.skipped, "ran": s.ran,
            "wall_time_s": s.elapsed_s, "table": s.table.display().to_string(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    }
    if !a.quiet {
        eprintln!(
            "{label}: {} runs, {} ok, {} failed ({} already done, {} run now) in {:.1} s -> {}",
            s.total,
            s.ok,
            s.failed,
            s.skipped,
            s.ran,
            s.elapsed_s,
            s.table.display()
        );
    }
    if s.failed > 0 {
        eprintln!(
            "{} runs failed: their messages are in the `error` column; rerun with --retry-failed to try them again",
            s.failed
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
