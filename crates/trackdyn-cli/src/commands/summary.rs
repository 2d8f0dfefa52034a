//! `trackdyn summary`: what a results table says, without code: counts, extremes, refined
//! peaks, statistics over a swept seed. The analysis is the study crate's
//! [`trackdyn_study::summary`]; this command reads its inputs and prints.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use serde_json::Value;
use trackdyn_study::Study;
use trackdyn_study::columns::{Table, format_number};
use trackdyn_study::summary::{self, Options};

/// Summarise DIR/runs.parquet: per group, the ok and failed runs; for each chosen column the
/// maximum and where it is, the minimum, the mean; the peaks a `refine` block located (location
/// ± half-width, height); and, where a seed is swept, mean, standard deviation, 95th
/// percentile and maximum over the seeds.
///
/// Groups are the combinations of the --group-by parameters (one group without). The columns
/// default to the study's `refine` columns, or `impact_factor`.
#[derive(clap::Args)]
pub struct Args {
    /// Output directory of `trackdyn run` (or a runs.parquet file).
    dir: PathBuf,
    /// Group by this swept parameter. Repeatable.
    #[arg(long = "group-by", value_name = "P")]
    group_by: Vec<String>,
    /// Result column to summarise. Repeatable.
    #[arg(long = "column", short = 'c', value_name = "C")]
    columns: Vec<String>,
    /// The swept seed parameter. Default: a parameter whose last name part is `seed`.
    #[arg(long, value_name = "P")]
    seed: Option<String>,
    /// Print JSON (keys in a fixed order) instead of text.
    #[arg(long)]
    json: bool,
}

/// The table file of a directory or file argument.
pub fn table_path(p: &Path) -> PathBuf {
    if p.is_dir() { p.join("runs.parquet") } else { p.to_path_buf() }
}

/// The summary of a table as JSON (the study crate's [`trackdyn_study::summary`], with the
/// table and its study read from `a.dir`).
pub fn summarise(a: &Args) -> anyhow::Result<Value> {
    let path = table_path(&a.dir);
    let t = Table::read(&path)?;
    let study_file = path.with_file_name("study.json");
    let study = if study_file.exists() { Some(Study::load(&study_file).context("reading the study")?) } else { None };
    let refine = study.as_ref().and_then(|s| s.spec.refine.as_ref());
    let opts = Options { group_by: a.group_by.clone(), columns: a.columns.clone(), seed: a.seed.clone() };
    Ok(serde_json::to_value(summary::summarise(&t, refine, &opts)?)?)
}

/// A value for the text output: numbers to 6 significant digits.
fn show(v: &Value) -> String {
    match v {
        Value::Object(m) if m.is_empty() => "all runs".to_string(),
        Value::Object(m) => m.iter().map(|(k, v)| format!("{k} = {}", show(v))).collect::<Vec<_>>().join(", "),
        Value::Null => "null".to_string(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), format_number),
        v => v.to_string(),
    }
}

fn print_text(s: &Value) {
    println!("{}: {} runs, {} ok, {} failed", s["table"].as_str().unwrap_or(""), s["runs"], s["ok"], s["failed"]);
    for g in s["groups"].as_array().into_iter().flatten() {
        println!("{}: {} runs, {} ok, {} failed", show(&g["group"]), g["runs"], g["ok"], g["failed"]);
        for (c, e) in g["columns"].as_object().into_iter().flatten() {
            println!(
                "  {c}: max {} at {}; min {} at {}; mean {} ({} runs)",
                show(&e["max"]["value"]),
                show(&e["max"]["at"]),
                show(&e["min"]["value"]),
                show(&e["min"]["at"]),
                show(&e["mean"]),
                e["n"]
            );
        }
        for p in g["peaks"].as_array().into_iter().flatten() {
            println!(
                "  {} {} at {} = {} ± {}{}: {} (at {})",
                p["kind"].as_str().unwrap_or(""),
                p["column"].as_str().unwrap_or(""),
                p["parameter"].as_str().unwrap_or(""),
                show(&p["location"]),
                show(&p["half_width"]),
                if p["located"] == true { "" } else { " (not located)" },
                show(&p["height"]),
                show(&p["at"]),
            );
        }
        for x in g["seeds"].as_array().into_iter().flatten() {
            println!(
                "  {} over {} {} seeds ({}): mean {}, std {}, p95 {}, max {}",
                x["column"].as_str().unwrap_or(""),
                x["n"],
                x["seed"].as_str().unwrap_or(""),
                show(&x["at"]),
                show(&x["mean"]),
                show(&x["std"]),
                show(&x["p95"]),
                show(&x["max"])
            );
        }
    }
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let s = summarise(&a)?;
    if s["runs"] == 0 {
        bail!("{}: the table has no rows", s["table"].as_str().unwrap_or(""));
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        print_text(&s);
    }
    Ok(ExitCode::SUCCESS)
}
