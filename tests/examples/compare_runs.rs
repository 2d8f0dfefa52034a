//! Compare two `runs.parquet` tables run by run, for the cluster test
//! (`scripts/cluster/slurm-local-test.sh`): the merge of a sharded study against a
//! single-machine run of the same study.
//!
//! ```text
//! cargo run --release -p trackdyn-tests --example compare_runs -- A.parquet B.parquet [--ignore COLUMN]...
//! ```
//!
//! The two tables must have the same fields (names, order, types, nullability and the `unit`
//! metadata) and the same set of `run_id`s, and each run's row must be equal in every column
//! but the ignored ones (`wall_time_s` always, since it measures the machine, not the model).
//! An ignored column may be missing from either table, and `--ignore '*PART*'` ignores every
//! column whose name contains PART: a table from a build that adds result columns compares
//! with one from before (`--ignore '*rail_deflection_under_wheel*'`).
//! Rows are matched by `run_id`, so that a difference is reported per run; the order of the
//! rows must also be the same (`runs.parquet` is in expansion order, however the runs were
//! split or scheduled). Exits 0 when equal, 1 with a list of the differences otherwise, 2 on a
//! usage or read error.
//!
//! Values are compared exactly (bit for bit for floats, through Arrow's array equality), with
//! no tolerance: both tables come from the same binary on the same inputs, each run is solved
//! single-threaded and results do not depend on the thread count or on which shard ran them,
//! so any difference at all means a shard ran something else. The files are decoded by
//! trackdyn's one Parquet reader (`trackdyn_study::parquet_file::read`, which only decodes and
//! gives text columns as Utf8); the comparison shares no code with the `merge` under test.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::collections::BTreeMap;
use std::path::Path;
use std::process::ExitCode;

use arrow_array::{Array, RecordBatch, StringArray, UInt64Array};

/// The column that identifies a run in `runs.parquet` (docs/architecture.md, "Data flow").
const RUN_ID: &str = "run_id";
/// Columns never compared: they measure the machine, not the model.
const ALWAYS_IGNORED: &[&str] = &["wall_time_s"];
/// Differences printed before the rest are only counted.
const MAX_REPORTED: usize = 20;

/// A whole table read into memory (the tables this compares are small: one row per run).
pub(crate) struct Table {
    path: String,
    batches: Vec<RecordBatch>,
    /// run id → (batch index, row index).
    rows: BTreeMap<String, (usize, usize)>,
    /// Run ids in row order.
    order: Vec<String>,
}

fn run_id_at(array: &dyn Array, row: usize) -> Option<String> {
    if array.is_null(row) {
        return None;
    }
    let any = array.as_any();
    if let Some(a) = any.downcast_ref::<StringArray>() {
        Some(a.value(row).to_owned())
    } else {
        any.downcast_ref::<UInt64Array>().map(|a| a.value(row).to_string())
    }
}

pub(crate) fn read(path: &str) -> Result<Table, String> {
    let batches = trackdyn_study::parquet_file::read(Path::new(path)).map_err(|e| e.to_string())?.batches;
    let mut rows = BTreeMap::new();
    let mut order = Vec::new();
    for (b, batch) in batches.iter().enumerate() {
        let ids = batch.column_by_name(RUN_ID).ok_or_else(|| format!("{path}: no `{RUN_ID}` column"))?;
        for r in 0..batch.num_rows() {
            let id = run_id_at(ids.as_ref(), r)
                .ok_or_else(|| format!("{path}: `{RUN_ID}` is null or of unsupported type {}", ids.data_type()))?;
            if rows.insert(id.clone(), (b, r)).is_some() {
                return Err(format!("{path}: run {id} appears more than once"));
            }
            order.push(id);
        }
    }
    Ok(Table { path: path.to_owned(), batches, rows, order })
}

/// A column is ignored when its name is one of `ignored`, or matches one written `*PART*`
/// (contains PART).
fn is_ignored(name: &str, ignored: &[String]) -> bool {
    ignored.iter().any(|p| {
        p == name || (p.len() > 2 && p.starts_with('*') && p.ends_with('*') && name.contains(&p[1..p.len() - 1]))
    })
}

pub(crate) fn compare(a: &Table, b: &Table, ignored: &[String]) -> Vec<String> {
    let mut diffs = Vec::new();
    let (Some(first_a), Some(first_b)) = (a.batches.first(), b.batches.first()) else {
        if a.rows.len() != b.rows.len() {
            diffs.push(format!("{} has {} runs, {} has {}", a.path, a.rows.len(), b.path, b.rows.len()));
        }
        return diffs;
    };
    let (schema_a, schema_b) = (first_a.schema(), first_b.schema());
    // The compared fields: an ignored column may be missing from either table (a new column).
    let kept = |s: &arrow_schema::Schema| -> Vec<(usize, arrow_schema::Field)> {
        let fields = s.fields().iter().enumerate();
        fields.filter(|(_, f)| !is_ignored(f.name(), ignored)).map(|(i, f)| (i, f.as_ref().clone())).collect()
    };
    let (fields_a, fields_b) = (kept(&schema_a), kept(&schema_b));
    let only = |v: &[(usize, arrow_schema::Field)]| v.iter().map(|(_, f)| f.clone()).collect::<Vec<_>>();
    if only(&fields_a) != only(&fields_b) {
        diffs.push(format!(
            "the fields differ:\n  {}: {:?}\n  {}: {:?}",
            a.path,
            only(&fields_a),
            b.path,
            only(&fields_b)
        ));
        return diffs;
    }
    for id in a.rows.keys().filter(|id| !b.rows.contains_key(*id)) {
        diffs.push(format!("run {id} is only in {}", a.path));
    }
    for id in b.rows.keys().filter(|id| !a.rows.contains_key(*id)) {
        diffs.push(format!("run {id} is only in {}", b.path));
    }
    let same_set = a.rows.len() == b.rows.len() && a.rows.keys().all(|id| b.rows.contains_key(id));
    if same_set && a.order != b.order {
        let at = a.order.iter().zip(&b.order).position(|(x, y)| x != y).unwrap_or(0);
        diffs.push(format!("same runs in another row order: row {at} is run {} vs run {}", a.order[at], b.order[at]));
    }
    for (id, &(ba, ra)) in &a.rows {
        let Some(&(bb, rb)) = b.rows.get(id) else { continue };
        for ((c, field), (cb, _)) in fields_a.iter().zip(&fields_b) {
            let va = a.batches[ba].column(*c).slice(ra, 1);
            let vb = b.batches[bb].column(*cb).slice(rb, 1);
            if va.to_data() != vb.to_data() {
                diffs.push(format!("run {id}, column {}: {va:?} vs {vb:?}", field.name()));
            }
        }
    }
    diffs
}

fn main() -> ExitCode {
    let mut paths = Vec::new();
    let mut ignored: Vec<String> = ALWAYS_IGNORED.iter().map(|s| (*s).to_owned()).collect();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--ignore" {
            match args.next() {
                Some(column) => ignored.push(column),
                None => {
                    eprintln!("compare_runs: --ignore needs a column name");
                    return ExitCode::from(2);
                }
            }
        } else {
            paths.push(arg);
        }
    }
    let [path_a, path_b] = paths.as_slice() else {
        eprintln!("usage: compare_runs A.parquet B.parquet [--ignore COLUMN]...");
        return ExitCode::from(2);
    };
    let (a, b) = match (read(path_a), read(path_b)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("compare_runs: {e}");
            return ExitCode::from(2);
        }
    };
    let diffs = compare(&a, &b, &ignored);
    if diffs.is_empty() {
        let compared = a.batches.first().map_or(0, |batch| {
            let fields = batch.schema_ref().fields().iter();
            fields.filter(|f| !is_ignored(f.name(), &ignored)).count()
        });
        println!(
            "compare_runs: equal: {} runs, {compared} columns compared (ignored: {})",
            a.rows.len(),
            ignored.join(", ")
        );
        return ExitCode::SUCCESS;
    }
    eprintln!("compare_runs: {} and {} differ ({} differences):", a.path, b.path, diffs.len());
    for d in diffs.iter().take(MAX_REPORTED) {
        eprintln!("  {d}");
    }
    if diffs.len() > MAX_REPORTED {
        eprintln!("  ... and {} more", diffs.len() - MAX_REPORTED);
    }
    ExitCode::from(1)
}
