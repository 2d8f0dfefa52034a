//! What a results table says, as data: per group, the ok and failed runs; for each chosen
//! column the maximum and where it is, the minimum, the mean; the peaks a `refine` block
//! located (location ± half-width, height); and, where a seed is swept, mean, standard
//! deviation, 95th percentile and maximum over the seeds. Pure: the caller reads the table and
//! the study, and prints.
//!
//! Groups are the combinations of the `group_by` parameters (one group without). The columns
//! default to the results of interest ([`default_columns`]): the study's `refine` columns, or
//! `impact_factor` and `contact_force_increase`; and `contact_losses` and
//! `contact_loss_duration_s` when a run loses contact. Rows are grouped by their labels
//! ([`Column::label`]: numbers to 6 significant digits). A maximum or minimum reached by
//! several rows is a tie: all of them are listed. Every number that is not finite, and every
//! statistic of no value, serialises as null. `summary_text::table_lines` lays a summary out as aligned
//! tables, one per group (`crate::summary_text`).

use std::collections::HashMap;

use serde::{Serialize, Serializer};
use serde_json::{Map, Value};

use crate::columns::{Column, ColumnError, Table, Values};
use crate::refine::search::{extrema, located};
use crate::refine::spec::extremum_kinds;
use crate::spec::RefineSpec;

/// What to summarise.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Options {
    /// Group by these swept parameters.
    pub group_by: Vec<String>,
    /// Result columns to summarise; empty: [`default_columns`].
    pub columns: Vec<String>,
    /// The swept seed parameter; `None`: a parameter whose last name part is `seed`.
    pub seed: Option<String>,
}

/// A parameter or column the summary is asked for that the table does not have.
#[derive(Debug, thiserror::Error)]
pub enum SummaryError {
    /// A named parameter (`--group-by`, `--seed`, `refine.parameter`) is not swept.
    #[error("{what} `{name}` is not a swept parameter of {file} (parameters: {parameters})")]
    NotAParameter {
        /// Who names it, e.g. `--group-by`.
        what: String,
        /// The name.
        name: String,
        /// The table file.
        file: String,
        /// The swept parameters there are, comma-separated.
        parameters: String,
    },
    /// A column is missing or not numeric.
    #[error(transparent)]
    Column(#[from] ColumnError),
}

/// The summary of a table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The table file.
    pub table: String,
    /// Rows.
    pub runs: usize,
    /// Rows with status `ok`.
    pub ok: usize,
    /// The other rows.
    pub failed: usize,
    /// The groups, in order of first appearance.
    pub groups: Vec<Group>,
}

/// The summary of one group of rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Group {
    /// The values of the `group_by` parameters (empty: all runs).
    pub group: Map<String, Value>,
    /// Rows.
    pub runs: usize,
    /// Rows with status `ok`.
    pub ok: usize,
    /// The other rows.
    pub failed: usize,
    /// Per summarised column (each name once, in order), its extremes over the ok rows.
    #[serde(serialize_with = "as_map")]
    pub columns: Vec<(String, Extremes)>,
    /// The extrema along the refined parameter, per combination of the other parameters.
    pub peaks: Vec<PeakSummary>,
    /// The statistics over the seed, per combination of the parameters that are neither the
    /// seed nor grouped by.
    pub seeds: Vec<SeedStats>,
}

/// Max, min and mean of a column over the ok rows of a group with a value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extremes {
    /// Rows with a value.
    pub n: usize,
    /// The largest value and where (the first such row); `None` without values.
    pub max: Option<Extreme>,
    /// The smallest value and where (the first such row); `None` without values.
    pub min: Option<Extreme>,
    /// The mean; `None` without values.
    pub mean: Option<f64>,
}

/// A value and the swept parameters of its row; of every row that has it, for a tie.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extreme {
    /// The value, in the column's unit.
    pub value: f64,
    /// The swept parameters of its (first) row.
    pub at: Map<String, Value>,
    /// Rows with exactly this value (1: no tie).
    pub ties: usize,
    /// The swept parameters of every row with this value, in table order, for a tie (empty
    /// without one).
    pub tied_at: Vec<Map<String, Value>>,
}

/// A local extremum along the refined parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakSummary {
    /// The result column.
    pub column: String,
    /// `max` or `min`.
    pub kind: &'static str,
    /// The values of the other swept parameters.
    pub at: Map<String, Value>,
    /// The refined parameter.
    pub parameter: String,
    /// Its value at the best run, in its unit.
    pub location: f64,
    /// The column's value there, in its unit.
    pub height: f64,
    /// The extremum lies within `location ± half_width` (the refined parameter's unit).
    pub half_width: f64,
    /// Whether the bracket is within the `refine` tolerance.
    pub located: bool,
}

/// Statistics of a column over a swept seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedStats {
    /// The result column.
    pub column: String,
    /// The seed parameter.
    pub seed: String,
    /// The values of the parameters that are neither the seed nor grouped by.
    pub at: Map<String, Value>,
    /// Ok rows with a value.
    pub n: usize,
    /// Mean (NaN, serialised as null, without values), in the column's unit.
    pub mean: f64,
    /// Sample standard deviation (n - 1; 0 for one value), in the column's unit.
    pub std: f64,
    /// 95th percentile, in the column's unit.
    pub p95: f64,
    /// Maximum, in the column's unit.
    pub max: f64,
}

fn as_map<S: Serializer>(cols: &[(String, Extremes)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(cols.iter().map(|(k, v)| (k, v)))
}

/// A cell as JSON: numbers, text, booleans, null.
fn cell(c: &Column, i: usize) -> Value {
    match &c.values {
        Values::Number(v) => v[i].and_then(serde_json::Number::from_f64).map_or(Value::Null, Value::Number),
        Values::Integer(v) => v[i].and_then(integer_json).map_or(Value::Null, Value::Number),
        Values::Text(v) => v[i].clone().map_or(Value::Null, Value::String),
        Values::Bool(v) => v[i].map_or(Value::Null, Value::Bool),
    }
}

/// An integer as JSON, exactly (serde_json holds i64 and u64; the reader's i128 came from one).
fn integer_json(n: i128) -> Option<serde_json::Number> {
    i64::try_from(n).map(Into::into).or_else(|_| u64::try_from(n).map(Into::into)).ok()
}

fn where_of(params: &[&Column], i: usize) -> Map<String, Value> {
    params.iter().map(|c| (c.name.clone(), cell(c, i))).collect()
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

/// What the table and its study tell the summary.
struct Ctx<'a> {
    params: Vec<&'a Column>,
    status: &'a Column,
    columns: Vec<&'a Column>,
    /// The columns of the peaks: those asked for, or the `refine` columns (not the loss
    /// columns a default adds).
    peak_columns: Vec<&'a Column>,
    refine: Option<(&'a Column, &'a RefineSpec)>,
    seed: Option<&'a Column>,
    group_by: Vec<&'a Column>,
}

impl Ctx<'_> {
    fn ok(&self, i: usize) -> bool {
        self.status.label(i) == "ok"
    }

    /// Max (with where), min (with where) and mean of a column over the ok rows.
    fn extremes(&self, rows: &[usize], c: &Column) -> Extremes {
        let vals: Vec<(usize, f64)> =
            rows.iter().filter(|&&i| self.ok(i)).filter_map(|&i| c.number(i).map(|x| (i, x))).collect();
        if vals.is_empty() {
            return Extremes { n: 0, max: None, min: None, mean: None };
        }
        let best = |max: bool| {
            let mut b = vals[0];
            for &p in &vals[1..] {
                if (max && p.1 > b.1) || (!max && p.1 < b.1) {
                    b = p;
                }
            }
            let tied: Vec<usize> = vals.iter().filter(|p| p.1 == b.1).map(|p| p.0).collect();
            let tied_at =
                if tied.len() > 1 { tied.iter().map(|&i| where_of(&self.params, i)).collect() } else { Vec::new() };
            Some(Extreme { value: b.1, at: where_of(&self.params, b.0), ties: tied.len(), tied_at })
        };
        let mean = vals.iter().map(|p| p.1).sum::<f64>() / vals.len() as f64;
        Extremes { n: vals.len(), max: best(true), min: best(false), mean: Some(mean) }
    }

    /// The extrema along the refined parameter, per combination of the other parameters.
    fn peaks(&self, rows: &[usize]) -> Vec<PeakSummary> {
        let Some((x, spec)) = self.refine else { return Vec::new() };
        let others: Vec<&Column> = self.params.iter().copied().filter(|c| c.name != x.name).collect();
        let mut out = Vec::new();
        for g in split(rows, &others) {
            for c in &self.peak_columns {
                let mut pts: Vec<(f64, f64)> = g
                    .iter()
                    .filter(|&&i| self.ok(i))
                    .filter_map(|&i| Some((x.number(i)?, c.number(i).filter(|y| y.is_finite())?)))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                for &max in extremum_kinds(spec.extrema) {
                    for p in extrema(&pts, max, spec.top) {
                        out.push(PeakSummary {
                            column: c.name.clone(),
                            kind: if max { "max" } else { "min" },
                            at: where_of(&others, g[0]),
                            parameter: x.name.clone(),
                            location: p.location,
                            height: p.height,
                            half_width: p.half_width,
                            located: located(&p, spec.tolerance),
                        });
                    }
                }
            }
        }
        out
    }

    /// Statistics over the seed, per combination of the parameters that are neither the seed
    /// nor grouped by.
    fn seeds(&self, rows: &[usize]) -> Vec<SeedStats> {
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
                let (mean, std, p95, max) =
                    if v.is_empty() { (f64::NAN, f64::NAN, f64::NAN, f64::NAN) } else { stats(&v) };
                out.push(SeedStats {
                    column: c.name.clone(),
                    seed: seed.name.clone(),
                    at: where_of(&others, g[0]),
                    n: v.len(),
                    mean,
                    std,
                    p95,
                    max,
                });
            }
        }
        out
    }

    fn group(&self, rows: &[usize]) -> Group {
        let ok = rows.iter().filter(|&&i| self.ok(i)).count();
        let mut columns: Vec<(String, Extremes)> = Vec::new();
        for c in &self.columns {
            if !columns.iter().any(|(n, _)| *n == c.name) {
                columns.push((c.name.clone(), self.extremes(rows, c)));
            }
        }
        Group {
            group: where_of(&self.group_by, rows[0]),
            runs: rows.len(),
            ok,
            failed: rows.len() - ok,
            columns,
            peaks: self.peaks(rows),
            seeds: self.seeds(rows),
        }
    }
}

/// The columns a summary shows unless told: the `refine` columns of the study, or
/// `impact_factor` and `contact_force_increase` (those of them the table has; `impact_factor`
/// alone, to name in the error, when it has neither); then `contact_losses` and
/// `contact_loss_duration_s` where an ok run lost contact (the columns' values above 0).
pub fn default_columns(t: &Table, refine: Option<&RefineSpec>, status: &Column) -> Vec<String> {
    let has = |n: &str| t.columns.iter().any(|c| c.name == n && c.is_numeric());
    let mut names: Vec<String> = match refine {
        Some(r) => r.columns.clone(),
        None => ["impact_factor", "contact_force_increase"].iter().filter(|n| has(n)).map(|n| n.to_string()).collect(),
    };
    if names.is_empty() {
        names.push("impact_factor".to_string());
    }
    let lost = t
        .column("contact_losses")
        .ok()
        .is_some_and(|c| (0..t.rows).any(|i| status.label(i) == "ok" && c.number(i).is_some_and(|x| x > 0.0)));
    for n in ["contact_losses", "contact_loss_duration_s"] {
        if lost && has(n) && !names.iter().any(|m| m == n) {
            names.push(n.to_string());
        }
    }
    names
}

/// The summary of table `t` (a `runs.parquet`), with the `refine` block of its study if it has
/// one.
pub fn summarise(t: &Table, refine: Option<&RefineSpec>, opts: &Options) -> Result<Summary, SummaryError> {
    let file = t.path.display().to_string();
    let params: Vec<&Column> = t.columns.iter().filter(|c| c.role == "parameter").collect();
    let param = |p: &str, what: &str| -> Result<&Column, SummaryError> {
        params.iter().copied().find(|c| c.name == p).ok_or_else(|| SummaryError::NotAParameter {
            what: what.to_string(),
            name: p.to_string(),
            file: file.clone(),
            parameters: params.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", "),
        })
    };
    let group_by = opts.group_by.iter().map(|p| param(p, "--group-by")).collect::<Result<Vec<_>, _>>()?;
    let seed = match &opts.seed {
        Some(p) => Some(param(p, "--seed")?),
        None => params.iter().copied().find(|c| c.name.rsplit('.').next() == Some("seed")),
    };
    let status = t.column("status")?;
    let names: Vec<String> =
        if !opts.columns.is_empty() { opts.columns.clone() } else { default_columns(t, refine, status) };
    let columns = names.iter().map(|n| t.numeric_column(n)).collect::<Result<Vec<_>, _>>()?;
    let peak_columns = match refine {
        Some(r) if opts.columns.is_empty() => columns.iter().copied().filter(|c| r.columns.contains(&c.name)).collect(),
        _ => columns.clone(),
    };
    let refine = match refine {
        Some(r) => Some((param(&r.parameter, "refine.parameter")?, r)),
        None => None,
    };
    let ctx = Ctx { params, status, columns, peak_columns, refine, seed, group_by };
    let all: Vec<usize> = (0..t.rows).collect();
    let ok = all.iter().filter(|&&i| ctx.ok(i)).count();
    let groups: Vec<Group> = split(&all, &ctx.group_by).iter().map(|g| ctx.group(g)).collect();
    Ok(Summary { table: file, runs: t.rows, ok, failed: t.rows - ok, groups })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::Values;

    fn col(name: &str, role: &str, values: Values) -> Column {
        Column { name: name.to_string(), unit: String::new(), role: role.to_string(), values }
    }

    fn nums(v: &[f64]) -> Values {
        Values::Number(v.iter().map(|&x| Some(x)).collect())
    }

    /// Four runs at 10..40 m/s: the impact factor peaks at 20 and 40 (a tie), the wheel loses
    /// contact once at 20 and at 30 (a tie), run 4's status is `failed` in `failed`.
    fn table(losses: &[f64], status: [&str; 4]) -> Table {
        let status = Values::Text(status.iter().map(|s| Some(s.to_string())).collect());
        Table {
            path: "runs.parquet".into(),
            columns: vec![
                col("status", "run", status),
                col("train.speed", "parameter", nums(&[10.0, 20.0, 30.0, 40.0])),
                col("impact_factor", "result", nums(&[0.1, 0.3, 0.2, 0.3])),
                col("contact_losses", "result", nums(losses)),
                col("contact_loss_duration_s", "result", nums(&[0.0, 2e-3, 1e-3, 0.0])),
            ],
            rows: 4,
            metadata: Default::default(),
        }
    }

    #[test]
    fn ties_list_every_row_at_the_value() {
        let t = table(&[0.0, 1.0, 1.0, 0.0], ["ok"; 4]);
        let s = summarise(&t, None, &Options::default()).unwrap();
        let g = &s.groups[0];
        let names: Vec<&str> = g.columns.iter().map(|(n, _)| n.as_str()).collect();
        // contact_force_increase is not in the table; the wheel lost contact, so the losses show.
        assert_eq!(names, ["impact_factor", "contact_losses", "contact_loss_duration_s"]);
        let speeds = |e: &Extreme| e.tied_at.iter().map(|m| m["train.speed"].as_f64().unwrap()).collect::<Vec<_>>();
        let imp = &g.columns[0].1;
        let max = imp.max.as_ref().unwrap();
        assert_eq!((max.value, max.ties, speeds(max)), (0.3, 2, vec![20.0, 40.0]));
        let min = imp.min.as_ref().unwrap();
        assert_eq!((min.value, min.ties, min.tied_at.len()), (0.1, 1, 0));
        assert_eq!(min.at["train.speed"].as_f64(), Some(10.0));
        let losses = &g.columns[1].1;
        assert_eq!(speeds(losses.max.as_ref().unwrap()), vec![20.0, 30.0]);
        assert_eq!(speeds(losses.min.as_ref().unwrap()), vec![10.0, 40.0]);
    }

    #[test]
    fn losses_show_only_where_an_ok_run_lost_contact() {
        let none = summarise(&table(&[0.0; 4], ["ok"; 4]), None, &Options::default()).unwrap();
        assert_eq!(none.groups[0].columns.len(), 1);
        // The one run that lost contact failed: its row does not count, nor does it tie.
        let failed = table(&[0.0, 0.0, 0.0, 1.0], ["ok", "ok", "ok", "failed"]);
        let s = summarise(&failed, None, &Options::default()).unwrap();
        assert_eq!(s.groups[0].columns.len(), 1);
        let max = s.groups[0].columns[0].1.max.clone().unwrap();
        assert_eq!((max.value, max.ties), (0.3, 1));
        assert_eq!(max.at["train.speed"].as_f64(), Some(20.0));
        // Asked columns are shown as asked, losses or not.
        let opts = Options { columns: vec!["contact_losses".into()], ..Options::default() };
        let s = summarise(&table(&[0.0; 4], ["ok"; 4]), None, &opts).unwrap();
        assert_eq!(s.groups[0].columns[0].0, "contact_losses");
    }

    #[test]
    fn the_text_is_an_aligned_table_that_names_ties() {
        let opts = Options { columns: vec!["impact_factor".into()], ..Options::default() };
        let s = summarise(&table(&[0.0; 4], ["ok"; 4]), None, &opts).unwrap();
        let got = crate::summary_text::table_lines(&s);
        let want = [
            "runs.parquet: 4 runs, 4 ok, 0 failed",
            "",
            "all runs: 4 runs, 4 ok, 0 failed",
            "  column         n  max  at           min  at                 mean",
            "  impact_factor  4  0.3  tie: 2 runs  0.1  train.speed = 10  0.225",
            "  tie: impact_factor max 0.3 at 2 runs: train.speed = 20; train.speed = 40",
        ];
        assert_eq!(got, want);
    }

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
