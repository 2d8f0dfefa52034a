//! `trackdyn summary`: what a results table says, without code: counts, extremes, refined
//! peaks, statistics over a swept seed.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use serde_json::{Map, Value, json};
use trackdyn_study::Study;
use trackdyn_study::refine::{extrema, located};

use crate::plot::table::{Column, Table, Values, format_number};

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

/// A cell as JSON: numbers, text, booleans, null.
fn cell(c: &Column, i: usize) -> Value {
    match &c.values {
        Values::Number(v) => v[i].and_then(serde_json::Number::from_f64).map_or(Value::Null, Value::Number),
        Values::Text(v) => v[i].clone().map_or(Value::Null, Value::String),
        Values::Bool(v) => v[i].map_or(Value::Null, Value::Bool),
    }
}

fn where_of(params: &[&Column], i: usize) -> Value {
    Value::Object(params.iter().map(|c| (c.name.clone(), cell(c, i))).collect())
}

/// Rows split by the labels of `by`, groups in order of first appearance.
fn split(rows: &[usize], by: &[&Column]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut index: HashMap<Vec<String>, usize> = HashMap::new();
    for &i in rows {
        let key: Vec<String> = by.iter().map(|c| c.label(i)).collect();
        let g = *index.entry(key).or_insert_with(|| {
            out.push(Vec::new());
            out.len() - 1
        });
        out[g].push(i);
    }
    out
}

/// Sample statistics of `v` (non-empty): mean, standard deviation (n - 1; 0 for one value),
/// 95th percentile (linear between order statistics, as numpy's default), maximum.
pub fn stats(v: &[f64]) -> (f64, f64, f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = if v.len() > 1 { (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() } else { 0.0 };
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let h = 0.95 * (n - 1.0);
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let p95 = if lo + 1 < s.len() { s[lo] + frac * (s[lo + 1] - s[lo]) } else { s[lo] };
    (mean, std, p95, s[s.len() - 1])
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// What the table and its study tell the summary.
struct Ctx<'a> {
    t: &'a Table,
    params: Vec<&'a Column>,
    status: &'a Column,
    columns: Vec<&'a Column>,
    refine: Option<(&'a Column, trackdyn_study::spec::RefineSpec)>,
    seed: Option<&'a Column>,
    group_by: Vec<&'a Column>,
}

impl Ctx<'_> {
    fn ok(&self, i: usize) -> bool {
        self.status.label(i) == "ok"
    }

    /// Max (with where), min (with where) and mean of a column over the ok rows.
    fn extremes(&self, rows: &[usize], c: &Column) -> Value {
        let vals: Vec<(usize, f64)> =
            rows.iter().filter(|&&i| self.ok(i)).filter_map(|&i| c.number(i).map(|x| (i, x))).collect();
        if vals.is_empty() {
            return json!({"n": 0, "max": null, "min": null, "mean": null});
        }
        let best = |max: bool| {
            let mut b = vals[0];
            for &p in &vals[1..] {
                if (max && p.1 > b.1) || (!max && p.1 < b.1) {
                    b = p;
                }
            }
            json!({"value": num(b.1), "at": where_of(&self.params, b.0)})
        };
        let mean = vals.iter().map(|p| p.1).sum::<f64>() / vals.len() as f64;
        json!({"n": vals.len(), "max": best(true), "min": best(false), "mean": num(mean)})
    }

    /// The extrema along the refined parameter, per combination of the other parameters.
    fn peaks(&self, rows: &[usize]) -> Vec<Value> {
        let Some((x, spec)) = &self.refine else { return Vec::new() };
        let others: Vec<&Column> = self.params.iter().copied().filter(|c| c.name != x.name).collect();
        let kinds: &[bool] = match spec.extrema {
            trackdyn_study::spec::Extrema::Max => &[true],
            trackdyn_study::spec::Extrema::Min => &[false],
            trackdyn_study::spec::Extrema::Both => &[true, false],
        };
        let mut out = Vec::new();
        for g in split(rows, &others) {
            for c in &self.columns {
                let mut pts: Vec<(f64, f64)> = g
                    .iter()
                    .filter(|&&i| self.ok(i))
                    .filter_map(|&i| Some((x.number(i)?, c.number(i).filter(|y| y.is_finite())?)))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                for &max in kinds {
                    for p in extrema(&pts, max, spec.top) {
                        out.push(json!({
                            "column": c.name, "kind": if max { "max" } else { "min" },
                            "at": where_of(&others, g[0]), "parameter": x.name,
                            "location": num(p.location), "height": num(p.height),
                            "half_width": num(p.half_width), "located": located(&p, spec.tolerance),
                        }));
                    }
                }
            }
        }
        out
    }

    /// Statistics over the seed, per combination of the parameters that are neither the seed
    /// nor grouped by.
    fn seeds(&self, rows: &[usize]) -> Vec<Value> {
        let Some(seed) = self.seed else { return Vec::new() };
        let others: Vec<&Column> = self
            .params
            .iter()
            .copied()
            .filter(|c| c.name != seed.name && !self.group_by.iter().any(|g| g.name == c.name))
            .collect();
        let mut out = Vec::new();
        for g in split(rows, &others) {
            for c in &self.columns {
                let v: Vec<f64> = g.iter().filter(|&&i| self.ok(i)).filter_map(|&i| c.number(i)).collect();
                let mut o = Map::new();
                o.insert("column".into(), json!(c.name));
                o.insert("seed".into(), json!(seed.name));
                o.insert("at".into(), where_of(&others, g[0]));
                o.insert("n".into(), json!(v.len()));
                let (mean, std, p95, max) =
                    if v.is_empty() { (f64::NAN, f64::NAN, f64::NAN, f64::NAN) } else { stats(&v) };
                for (k, x) in [("mean", mean), ("std", std), ("p95", p95), ("max", max)] {
                    o.insert(k.into(), num(x));
                }
                out.push(Value::Object(o));
            }
        }
        out
    }

    fn group(&self, rows: &[usize]) -> Value {
        let ok = rows.iter().filter(|&&i| self.ok(i)).count();
        let cols: Map<String, Value> = self.columns.iter().map(|c| (c.name.clone(), self.extremes(rows, c))).collect();
        json!({
            "group": where_of(&self.group_by, rows[0]),
            "runs": rows.len(), "ok": ok, "failed": rows.len() - ok,
            "columns": cols, "peaks": self.peaks(rows), "seeds": self.seeds(rows),
        })
    }
}

/// The summary of a table as JSON.
pub fn summarise(a: &Args) -> anyhow::Result<Value> {
    let path = table_path(&a.dir);
    let t = Table::read(&path)?;
    let study_file = path.with_file_name("study.json");
    let study = if study_file.exists() { Some(Study::load(&study_file).context("reading the study")?) } else { None };
    let refine_spec = study.as_ref().and_then(|s| s.spec.refine.clone());
    let params: Vec<&Column> = t.columns.iter().filter(|c| c.role == "parameter").collect();
    let param = |p: &str, what: &str| -> anyhow::Result<&Column> {
        params.iter().copied().find(|c| c.name == p).ok_or_else(|| {
            let names: Vec<&str> = params.iter().map(|c| c.name.as_str()).collect();
            anyhow::anyhow!(
                "{what} `{p}` is not a swept parameter of {} (parameters: {})",
                path.display(),
                names.join(", ")
            )
        })
    };
    let group_by = a.group_by.iter().map(|p| param(p, "--group-by")).collect::<anyhow::Result<Vec<_>>>()?;
    let seed = match &a.seed {
        Some(p) => Some(param(p, "--seed")?),
        None => params.iter().copied().find(|c| c.name.rsplit('.').next() == Some("seed")),
    };
    let names: Vec<String> = if !a.columns.is_empty() {
        a.columns.clone()
    } else if let Some(r) = &refine_spec {
        r.columns.clone()
    } else {
        vec!["impact_factor".to_string()]
    };
    let columns = names.iter().map(|n| t.numeric_column(n)).collect::<anyhow::Result<Vec<_>>>()?;
    let refine = match refine_spec {
        Some(r) => Some((param(&r.parameter, "refine.parameter")?, r)),
        None => None,
    };
    let status = t.column("status")?;
    let ctx = Ctx { t: &t, params, status, columns, refine, seed, group_by };
    let all: Vec<usize> = (0..ctx.t.rows).collect();
    let ok = all.iter().filter(|&&i| ctx.ok(i)).count();
    let groups: Vec<Value> = split(&all, &ctx.group_by).iter().map(|g| ctx.group(g)).collect();
    Ok(json!({
        "table": path.display().to_string(), "runs": t.rows, "ok": ok, "failed": t.rows - ok, "groups": groups,
    }))
}

/// The refined extrema of `columns` (default: the study's `refine` columns) in DIR, as
/// `summary --json` gives them in its one group's `peaks`.
pub fn peaks_of(dir: &Path, columns: &[String]) -> anyhow::Result<Vec<Value>> {
    let a = Args { dir: dir.to_path_buf(), group_by: Vec::new(), columns: columns.to_vec(), seed: None, json: true };
    let s = summarise(&a)?;
    Ok(s["groups"][0]["peaks"].as_array().cloned().unwrap_or_default())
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

#[cfg(test)]
mod tests {
    use super::stats;

    #[test]
    fn statistics_match_hand_computed_values() {
        // 1..=10: mean 5.5, sample variance 55/6, numpy percentile(95) = 9.55, max 10.
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        let (m, s, p, x) = stats(&v);
        assert_eq!((m, x), (5.5, 10.0));
        assert!((p - 9.55).abs() < 1e-12, "{p}");
        assert!((s - (55.0f64 / 6.0).sqrt()).abs() < 1e-15);
        assert_eq!(stats(&[3.0]), (3.0, 0.0, 3.0, 3.0));
    }
}
