//! `trackdyn merge`: combine shard outputs into one table.

use std::path::PathBuf;
use std::process::ExitCode;

/// Merge the output directories of the shards of one study into DIR/runs.parquet, the table a
/// single-machine run would have written (wall times aside).
///
/// Refuses directories of different studies; reports missing or duplicated runs and the
/// shards to rerun.
#[derive(clap::Args)]
pub struct Args {
    /// Shard output directories.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output directory of the merged study.
    #[arg(long, short, value_name = "DIR")]
    out: PathBuf,
    /// Print a JSON summary on stdout: directories, runs, ok, failed, wall time, table.
    #[arg(long)]
    json: bool,
    /// No summary line.
    #[arg(long, short)]
    quiet: bool,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let t0 = std::time::Instant::now();
    let s = trackdyn_study::merge(&a.dirs, &a.out)?;
    if a.json {
        let v = serde_json::json!({
            "directories": a.dirs.len(), "runs": s.total, "ok": s.total - s.failed, "failed": s.failed,
            "wall_time_s": t0.elapsed().as_secs_f64(), "table": s.table.display().to_string(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    }
    if !a.quiet {
        eprintln!(
            "merged {} directories: {} runs, {} failed -> {}",
            a.dirs.len(),
            s.total,
            s.failed,
            s.table.display()
        );
    }
    Ok(if s.failed > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
