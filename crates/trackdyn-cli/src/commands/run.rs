//! `trackdyn run`: run a study into an output directory, resuming what is already there.

use std::path::{Path, PathBuf};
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
/// rounds (not with --shard: run the merged directory again to refine it). Exit code 0 when
/// every run succeeded, 1 when some failed (see the `error` column), 2 on an error.
///
/// Ctrl-C (SIGINT) or SIGTERM stops the batch: no new run starts, the finished runs are
/// checkpointed at once and each run still in flight as it finishes; the command then says how
/// to resume and exits 130 (SIGINT) or 143 (SIGTERM). A second signal ends it at once (what was
/// checkpointed stays).
#[derive(clap::Args)]
pub struct Args {
    /// Study file (JSON, or TOML for a name ending in .toml).
    study: PathBuf,
    /// Output directory. Default: results/NAME, NAME being the study's name (when it is a
    /// plain file name).
    #[arg(long, short, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads, at least 1. Default: the available cores. More than the available cores
    /// are reduced to that number: each run is single-threaded and compute-bound, so extra
    /// threads only share the same cores.
    #[arg(long, short, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    jobs: Option<u32>,
    /// Run again the runs recorded as failed.
    #[arg(long)]
    retry_failed: bool,
    /// Run only shard K of N (0 <= K < N), a deterministic slice by run id; combine the shard
    /// directories with `trackdyn merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Longest time \[s\] completed runs wait before they are checkpointed.
    #[arg(long, value_name = "SECONDS", default_value_t = 5.0, allow_negative_numbers = true)]
    checkpoint_interval: f64,
    /// Override a parameter of the base model by dotted path, after the study's `set` block:
    /// VALUE is JSON (a number, `true`, `null`, a quoted string, an object) or else a bare
    /// string, e.g. `--set track.pads.damping=2e4` or `--set 'train.contact={"law": "hertz",
    /// "wheel_radius": 0.43}'`. Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Print a JSON summary on stdout: study, runs, ok, failed, skipped, ran, wall time, table.
    #[arg(long)]
    json: bool,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
}

/// The default output directory `results/NAME`, for a study name that is a plain file name
/// (not empty, no path separator, not `.` or `..`), so that the output stays in `results/`.
fn default_out(name: &str) -> anyhow::Result<PathBuf> {
    let plain = !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\', '\0'])
        && Path::new(name).components().count() == 1;
    if !plain {
        anyhow::bail!(
            "the study name `{name}` is not a plain file name, so it cannot name the output directory \
             results/NAME: give --out DIR"
        );
    }
    Ok(PathBuf::from("results").join(name))
}

/// The worker threads: the request, at most the available cores (with a note when reduced).
fn jobs(requested: Option<u32>, quiet: bool) -> Option<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let n = requested? as usize;
    if n > cores && !quiet {
        eprintln!("--jobs {n}: this machine has {cores} cores; running {cores} worker threads");
    }
    Some(n.min(cores))
}

/// The command's end after a stop request: how to resume, and the status of a Unix tool stopped
/// by that signal (128 + its number).
fn interrupted(a: &Args, out: &Path, done: usize, total: usize, signal: i32) -> ExitCode {
    let shard = a.shard.map(|s| format!(" --shard {s}")).unwrap_or_default();
    eprintln!(
        "interrupted: {done} of {total} runs are checkpointed in {}; resume with `trackdyn run {}{shard} --out {}`",
        out.display(),
        a.study.display(),
        out.display()
    );
    ExitCode::from(u8::try_from(128 + signal).unwrap_or(130))
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let study = Study::load_with(&a.study, &a.sets)?;
    let out = match &a.out {
        Some(o) => o.clone(),
        None => default_out(&study.spec.name)?,
    };
    if !(a.checkpoint_interval.is_finite() && a.checkpoint_interval >= 0.0) {
        anyhow::bail!("--checkpoint-interval must be a number of seconds >= 0, got {}", a.checkpoint_interval);
    }
    let stop = crate::signals::install()?;
    let opts = RunOptions {
        jobs: jobs(a.jobs, a.quiet),
        retry_failed: a.retry_failed,
        shard: a.shard,
        // Any interval past Duration's range (about 5.8e11 years) means: only at the end.
        checkpoint_interval: Duration::try_from_secs_f64(a.checkpoint_interval).unwrap_or(Duration::MAX),
        stop: Some(stop.flag()),
        lanes: None,
        simd: None,
    };
    let label = match a.shard {
        Some(s) => format!("{} (shard {s})", study.spec.name),
        None => study.spec.name.clone(),
    };
    let mut reporter = Reporter::new(&label, a.quiet);
    let s = run_refined(&study, &out, &opts, &mut reporter)?;
    for p in &s.set_aside {
        eprintln!("warning: {} failed its checksum: set aside, its runs were run again", p.display());
    }
    if s.interrupted {
        return Ok(interrupted(&a, &out, s.skipped + s.ran, s.total, stop.signal()));
    }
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
        let (noun, pronoun) = if s.failed == 1 { ("run", "it") } else { ("runs", "them") };
        eprintln!(
            "{} {noun} failed: the messages are in the `error` column; rerun with --retry-failed to try {pronoun} again",
            s.failed
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
