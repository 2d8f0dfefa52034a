//! A [`Summary`] laid out as text (`trackdyn summary`): per group a line of counts and aligned
//! tables of the columns' extremes, the refined peaks and the statistics over the seeds.
//! Numbers have 6 significant digits. A maximum or minimum that several rows reach reads
//! `tie: N runs` in its table and the rows are listed under it (at most [`TIES_SHOWN`]).

use serde_json::{Map, Value};

use crate::columns::{format_number, significant, swept_text};
use crate::summary::{Extreme, Group, Summary};

/// Rows of a tie listed by name; the others are counted.
pub const TIES_SHOWN: usize = 6;

/// Lines of `rows` under `header`, each column as wide as its widest cell and separated by two
/// spaces; the columns flagged in `right` are right-aligned (numbers), the others left.
pub fn aligned(header: &[&str], rows: &[Vec<String>], right: &[bool]) -> Vec<String> {
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        let s: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let pad = " ".repeat(width[k] - c.chars().count());
                if right.get(k).copied().unwrap_or(false) { format!("{pad}{c}") } else { format!("{c}{pad}") }
            })
            .collect();
        format!("  {}", s.join("  ").trim_end())
    };
    let mut out = vec![line(header.to_vec())];
    out.extend(rows.iter().map(|r| line(r.iter().map(String::as_str).collect())));
    out
}

/// A JSON value as a cell: numbers to 6 significant digits, null as `-`, a swept object
/// (stored as JSON text) without its quotes ([`swept_text`]).
fn show(v: &Value) -> String {
    match v {
        Value::Null => "-".to_string(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), format_number),
        Value::String(s) => swept_text(s, format_number, "-"),
        v => swept_text(&v.to_string(), format_number, "-"),
    }
}

/// Swept values as `a = 1, b = 2`; `all` for none.
fn place(m: &Map<String, Value>) -> String {
    if m.is_empty() {
        return "all".to_string();
    }
    m.iter().map(|(k, v)| format!("{k} = {}", show(v))).collect::<Vec<_>>().join(", ")
}

/// A result to 6 significant digits (also in exponent form, where [`format_number`] keeps
/// every digit so that swept values stay apart), `-` when not finite.
fn number(x: f64) -> String {
    if x.is_finite() { significant(x, 6) } else { "-".to_string() }
}

/// The cells of an extreme: its value and where (or `tie: N runs`).
fn extreme_cells(e: Option<&Extreme>) -> (String, String) {
    match e {
        None => ("-".to_string(), "-".to_string()),
        Some(e) if e.ties > 1 => (number(e.value), format!("tie: {} runs", e.ties)),
        Some(e) => (number(e.value), place(&e.at)),
    }
}

/// The lines listing the rows of each tie of `g`'s extremes.
fn tie_lines(g: &Group) -> Vec<String> {
    let mut out = Vec::new();
    for (c, e) in &g.columns {
        for (kind, x) in [("max", &e.max), ("min", &e.min)] {
            let Some(x) = x.as_ref().filter(|x| x.ties > 1) else { continue };
            let mut at: Vec<String> = x.tied_at.iter().take(TIES_SHOWN).map(place).collect();
            if x.ties > TIES_SHOWN {
                at.push(format!("and {} more", x.ties - TIES_SHOWN));
            }
            out.push(format!("  tie: {c} {kind} {} at {} runs: {}", number(x.value), x.ties, at.join("; ")));
        }
    }
    out
}

fn columns_table(g: &Group) -> Vec<String> {
    let rows: Vec<Vec<String>> = g
        .columns
        .iter()
        .map(|(c, e)| {
            let (max, max_at) = extreme_cells(e.max.as_ref());
            let (min, min_at) = extreme_cells(e.min.as_ref());
            vec![c.clone(), e.n.to_string(), max, max_at, min, min_at, e.mean.map_or("-".to_string(), number)]
        })
        .collect();
    let header = ["column", "n", "max", "at", "min", "at", "mean"];
    aligned(&header, &rows, &[false, true, true, false, true, false, true])
}

fn peaks_table(g: &Group) -> Vec<String> {
    let Some(first) = g.peaks.first() else { return Vec::new() };
    let rows: Vec<Vec<String>> = g
        .peaks
        .iter()
        .map(|p| {
            vec![
                p.column.clone(),
                p.kind.to_string(),
                place(&p.at),
                number(p.location),
                format!("± {}", number(p.half_width)),
                number(p.height),
                if p.located { "yes" } else { "no" }.to_string(),
            ]
        })
        .collect();
    let header = ["column", "kind", "at", first.parameter.as_str(), "", "height", "located"];
    let mut out = vec![format!("  extrema along {}:", first.parameter)];
    out.extend(aligned(&header, &rows, &[false, false, false, true, false, true, false]));
    out
}

fn seeds_table(g: &Group) -> Vec<String> {
    let Some(first) = g.seeds.first() else { return Vec::new() };
    let rows: Vec<Vec<String>> = g
        .seeds
        .iter()
        .map(|x| {
            let n = x.n.to_string();
            vec![x.column.clone(), place(&x.at), n, number(x.mean), number(x.std), number(x.p95), number(x.max)]
        })
        .collect();
    let header = ["column", "at", "seeds", "mean", "std", "p95", "max"];
    let mut out = vec![format!("  over the seeds ({}):", first.seed)];
    out.extend(aligned(&header, &rows, &[false, false, true, true, true, true, true]));
    out
}

/// The summary as text: the table's counts, then per group its counts and tables.
pub fn table_lines(s: &Summary) -> Vec<String> {
    let mut out = vec![format!("{}: {} runs, {} ok, {} failed", s.table, s.runs, s.ok, s.failed)];
    for g in &s.groups {
        let name = if g.group.is_empty() { "all runs".to_string() } else { place(&g.group) };
        out.push(String::new());
        out.push(format!("{name}: {} runs, {} ok, {} failed", g.runs, g.ok, g.failed));
        out.extend(columns_table(g));
        out.extend(tie_lines(g));
        out.extend(peaks_table(g));
        out.extend(seeds_table(g));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_have_six_significant_digits() {
        assert_eq!(number(7.016771158885327e-4), "7.01677e-4");
        assert_eq!(number(-2.5e-5), "-2.5e-5");
        assert_eq!(number(123456789.0), "1.23457e8");
        assert_eq!(number(0.058549123), "0.0585491");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(f64::NAN), "-");
    }

    #[test]
    fn swept_objects_read_as_people_write_them() {
        let sleepers = Value::String(r#"{"mass":300.0,"ballast":{"stiffness":132000000.0,"damping":30000.0}}"#.into());
        assert_eq!(show(&sleepers), "{mass: 300, ballast: {stiffness: 1.32e8, damping: 30000}}");
        assert_eq!(show(&Value::String("null".into())), "-");
        assert_eq!(show(&Value::String("hertz".into())), "hertz");
    }

    #[test]
    fn columns_align_to_their_widest_cell() {
        let rows = vec![vec!["a".to_string(), "1.5".to_string()], vec!["longer".to_string(), "12".to_string()]];
        let got = aligned(&["name", "x"], &rows, &[false, true]);
        assert_eq!(got, vec!["  name      x", "  a       1.5", "  longer   12"]);
    }
}
