//! `trackdyn export`: a results table as CSV, for spreadsheets.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};

use crate::commands::summary::table_path;
use trackdyn_study::columns::{Table, Values};

/// Write DIR/runs.parquet (or any trackdyn Parquet file) as CSV: a header of the column names,
/// one line per row, numbers in the shortest form that reads back to the same value (with a
/// decimal point, whatever the delimiter), empty cells for nulls, text quoted where it holds
/// the delimiter, a quote or a line break (RFC 4180).
///
/// The format follows the output file's extension (`-o runs.csv`); CSV is the one format, and
/// also what goes to standard output without `-o`.
#[derive(clap::Args)]
#[command(after_long_help = "Examples:\n  trackdyn export results/fig67 -o fig67.csv\n  \
    trackdyn export results/fig67 -o fig67.csv --delimiter ';'   # spreadsheets set to a decimal comma")]
pub struct Args {
    /// Output directory of `trackdyn run` (or a Parquet file).
    dir: PathBuf,
    /// Write CSV: the default, accepted for scripts that name the format.
    #[arg(long)]
    csv: bool,
    /// Output file, its format by its extension (`.csv`). Default: standard output.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
    /// The character between cells, e.g. `';'` for spreadsheets whose locale writes decimal
    /// commas (numbers keep their decimal point).
    #[arg(long, value_name = "CHAR", default_value = ",", value_parser = parse_delimiter)]
    delimiter: char,
}

/// One character that can separate cells: not a quote, a line break or a letter or digit
/// (which would make numbers ambiguous).
fn parse_delimiter(s: &str) -> Result<char, String> {
    let mut cs = s.chars();
    match (cs.next(), cs.next()) {
        (Some(c), None) if !c.is_alphanumeric() && !matches!(c, '"' | '\n' | '\r' | '.' | '-' | '+') => Ok(c),
        _ => Err(format!(
            "`{s}`: give one character that is not a letter, a digit, a quote, `.`, `-`, `+` or a line break, e.g. ';'"
        )),
    }
}

/// A number as CSV: integers without a fraction, others in the shortest round-trip form.
pub fn format_number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") }
}

/// A text cell, quoted when it holds `delimiter`, a quote or a line break.
pub fn quote(s: &str, delimiter: char) -> String {
    if s.contains([delimiter, '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// The CSV text of a table, cells separated by `delimiter`.
pub fn to_csv(t: &Table, delimiter: char) -> String {
    let sep = delimiter.to_string();
    let mut out = t.columns.iter().map(|c| quote(&c.name, delimiter)).collect::<Vec<_>>().join(&sep);
    out.push('\n');
    for i in 0..t.rows {
        let cells: Vec<String> = t
            .columns
            .iter()
            .map(|c| match &c.values {
                Values::Number(v) => v[i].map(format_number).unwrap_or_default(),
                Values::Integer(v) => v[i].map(|n| n.to_string()).unwrap_or_default(),
                Values::Text(v) => v[i].as_deref().map(|s| quote(s, delimiter)).unwrap_or_default(),
                Values::Bool(v) => v[i].map(|b| b.to_string()).unwrap_or_default(),
            })
            .collect();
        out.push_str(&cells.join(&sep));
        out.push('\n');
    }
    out
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    if let Some(f) = &a.output {
        let ext = f.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        if ext.as_deref() != Some("csv") {
            bail!("cannot tell the format of {}: name the output FILE.csv (CSV is the one format)", f.display());
        }
    }
    let _ = a.csv;
    let path = table_path(&a.dir);
    let table = Table::read(&path)?;
    let text = to_csv(&table, a.delimiter);
    match &a.output {
        Some(f) => {
            crate::output::write(f, text.as_bytes(), &[&path])?;
            eprintln!("wrote {}: {} runs, {} columns", f.display(), table.rows, table.columns.len());
        }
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
        assert_eq!(quote("plain", ','), "plain");
        assert_eq!(quote("a, b", ','), "\"a, b\"");
        assert_eq!(quote("a, b", ';'), "a, b");
        assert_eq!(quote("a; b", ';'), "\"a; b\"");
        assert_eq!(quote("say \"x\"", ','), "\"say \"\"x\"\"\"");
        assert_eq!(parse_delimiter(";"), Ok(';'));
        assert_eq!(parse_delimiter("\t"), Ok('\t'));
        assert!(parse_delimiter(";;").is_err() && parse_delimiter("\"").is_err() && parse_delimiter("1").is_err());
    }
}
