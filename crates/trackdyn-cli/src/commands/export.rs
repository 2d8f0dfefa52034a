//! `trackdyn export`: a results table as CSV, for spreadsheets.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};

use crate::commands::summary::table_path;
use trackdyn_study::columns::{Table, Values};

/// Write DIR/runs.parquet (or any trackdyn Parquet file) as CSV: a header of the column names,
/// one line per row, numbers in the shortest form that reads back to the same value, empty
/// cells for nulls, text quoted where it holds a comma, a quote or a line break (RFC 4180).
#[derive(clap::Args)]
pub struct Args {
    /// Output directory of `trackdyn run` (or a Parquet file).
    dir: PathBuf,
    /// Write CSV (the one format for now).
    #[arg(long, required = true)]
    csv: bool,
    /// Output file. Default: standard output.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// A number as CSV: integers without a fraction, others in the shortest round-trip form.
pub fn format_number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") }
}

/// A text cell, quoted when it must be.
pub fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// The CSV text of a table.
pub fn to_csv(t: &Table) -> String {
    let mut out = t.columns.iter().map(|c| quote(&c.name)).collect::<Vec<_>>().join(",");
    out.push('\n');
    for i in 0..t.rows {
        let cells: Vec<String> = t
            .columns
            .iter()
            .map(|c| match &c.values {
                Values::Number(v) => v[i].map(format_number).unwrap_or_default(),
                Values::Text(v) => v[i].as_deref().map(quote).unwrap_or_default(),
                Values::Bool(v) => v[i].map(|b| b.to_string()).unwrap_or_default(),
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    if !a.csv {
        bail!("give the format: --csv");
    }
    let path = table_path(&a.dir);
    let text = to_csv(&Table::read(&path)?);
    match &a.output {
        Some(f) => std::fs::write(f, text).with_context(|| format!("writing {}", f.display()))?,
        None => std::io::stdout().lock().write_all(text.as_bytes()).context("writing to standard output")?,
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_text_as_a_spreadsheet_reads_them() {
        assert_eq!(format_number(36.0), "36");
        assert_eq!(format_number(0.1), "0.1");
        assert_eq!(format_number(1e-7), "1e-7");
        assert_eq!(format_number(-2.5e20), "-2.5e20");
        assert_eq!("1e-7".parse::<f64>().unwrap(), 1e-7);
        assert_eq!(quote("plain"), "plain");
        assert_eq!(quote("a, b"), "\"a, b\"");
        assert_eq!(quote("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
