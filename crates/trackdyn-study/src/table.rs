//! The run records and their Parquet tables: the part files (checkpoints) and `runs.parquet`.
//!
//! A record is a run's status and its result cells, each cell naming a column of a
//! [`Registry`] (name, unit, type). The result columns are taken from the solver's
//! `Results::columns()` and `Results::extra_columns()` as they come, so a new result field
//! shows up in the table without a change here. Runs with different trains (different wheel
//! counts) give one schema: the union of the column names, in order of first appearance over
//! the runs in expansion order, null where a run has no such value. A NaN result (e.g. the
//! filtered force without a filter) is written as null.
//!
//! Every field carries `trackdyn.role` (`run`, `parameter`, `result`) and, where it has one,
//! `unit` in its Arrow metadata; so a table can be read back without knowing the study.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int64Type};
use arrow_array::{Array, ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde_json::Value as Json;
use trackdyn_solver::{Results, Value};

use crate::parquet_file::ParquetTable;
use crate::run::RunId;
use crate::sweep::Study;

pub use crate::parquet_file::TableError;

fn fmt_err(path: &Path, e: impl std::fmt::Display) -> TableError {
    crate::parquet_file::format_error(path, e)
}

/// Field metadata key of a column's role.
pub const ROLE: &str = "trackdyn.role";

/// The `refine_round` column of `runs.parquet`, written for studies with a `refine` block: 0
/// for a run of the sweep, k for a run added by round k of the refinement.
pub const ROUND_COLUMN: &str = "refine_round";

/// Type of a result column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Float64.
    F64,
    /// Int64 (counts).
    U64,
    /// Boolean.
    Bool,
}

/// A result column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnDef {
    /// Name, with unit suffix.
    pub name: String,
    /// Unit (`1` for dimensionless).
    pub unit: String,
    /// Type.
    pub kind: Kind,
}

/// The result columns seen so far; cells refer to them by index.
#[derive(Debug, Default, Clone)]
pub struct Registry {
    cols: Vec<ColumnDef>,
    index: HashMap<String, u32>,
    /// Whether the column's type was seen with a value (a column registered without one is
    /// Float64 until a value says otherwise).
    confirmed: Vec<bool>,
}

impl Registry {
    /// The index of a column, registering it when new.
    pub fn id(&mut self, name: &str, unit: &str, kind: Kind) -> u32 {
        if let Some(&i) = self.index.get(name) {
            return i;
        }
        let i = self.cols.len() as u32;
        self.cols.push(ColumnDef { name: name.to_string(), unit: unit.to_string(), kind });
        self.index.insert(name.to_string(), i);
        self.confirmed.push(false);
        i
    }

    /// Record that column `i` holds values of `kind` (once seen with a value, it stays).
    fn observe(&mut self, i: u32, kind: Kind, with_value: bool) {
        let i = i as usize;
        if !self.confirmed[i] {
            self.cols[i].kind = kind;
            self.confirmed[i] = with_value;
        }
    }

    /// A column by index.
    pub fn get(&self, i: u32) -> &ColumnDef {
        &self.cols[i as usize]
    }
}

/// Run status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Finished with results.
    Ok,
    /// Invalid parameters, numerical failure or panic.
    Failed,
}

impl Status {
    /// `ok` / `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// One run's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Its id.
    pub id: RunId,
    /// Ok or failed.
    pub status: Status,
    /// The error message of a failed run.
    pub error: Option<String>,
    /// Wall time of the run \[s\].
    pub wall_time_s: f64,
    /// Result cells: (column index in the registry, value); non-finite values left out.
    pub cells: Vec<(u32, Value)>,
}

/// All records known for an output directory, by id.
#[derive(Debug, Default, Clone)]
pub struct Store {
    /// The result columns.
    pub registry: Registry,
    /// The records.
    pub records: HashMap<RunId, RunRecord>,
}

impl Store {
    /// An empty store with the solver's fixed result columns registered (so a table whose
    /// runs all failed still has them).
    pub fn new() -> Store {
        let mut s = Store::default();
        let probe = Results::column_names();
        for (name, unit) in probe {
            s.registry.id(name, unit, Kind::F64);
        }
        s
    }

    /// A record of a finished run.
    pub fn ok_record(&mut self, id: RunId, results: &Results, wall_time_s: f64) -> RunRecord {
        let mut cells = Vec::new();
        for c in results.columns() {
            let (kind, keep) = match c.value {
                Value::F64(x) => (Kind::F64, x.is_finite()),
                Value::U64(_) => (Kind::U64, true),
                Value::Bool(_) => (Kind::Bool, true),
            };
            let i = self.registry.id(c.name, c.unit, kind);
            self.registry.observe(i, kind, true);
            if keep {
                cells.push((i, c.value));
            }
        }
        for (name, unit, x) in results.extra_columns() {
            let i = self.registry.id(&name, unit, Kind::F64);
            if x.is_finite() {
                cells.push((i, Value::F64(x)));
            }
        }
        RunRecord { id, status: Status::Ok, error: None, wall_time_s, cells }
    }

    /// Keep a record; a failed one never replaces an ok one.
    pub fn insert(&mut self, r: RunRecord) {
        if r.status == Status::Failed && self.records.get(&r.id).is_some_and(|o| o.status == Status::Ok) {
            return;
        }
        self.records.insert(r.id, r);
    }

    /// Read the records of a part file or `runs.parquet` into the store; returns how many.
    pub fn read(&mut self, path: &Path) -> Result<usize, TableError> {
        let table = crate::parquet_file::read(path)?;
        self.read_table(path, &table)
    }

    /// The records of a table already read (`path` for messages). A table that is not what
    /// trackdyn wrote (a column missing or of another type) is an error, never a panic.
    pub fn read_table(&mut self, path: &Path, table: &ParquetTable) -> Result<usize, TableError> {
        let schema = &table.schema;
        let typed = |name: &str, want: &DataType| -> Result<Option<usize>, TableError> {
            match schema.index_of(name) {
                Err(_) => Ok(None),
                Ok(i) if schema.field(i).data_type() == want => Ok(Some(i)),
                Ok(i) => {
                    Err(fmt_err(path, format!("column {name}: expected {want}, got {}", schema.field(i).data_type())))
                }
            }
        };
        let (Some(ids), Some(status)) = (typed("run_id", &DataType::Utf8)?, typed("status", &DataType::Utf8)?) else {
            return Err(fmt_err(path, "not a trackdyn table: no run_id or status column"));
        };
        let (error, wall) = (typed("error", &DataType::Utf8)?, typed("wall_time_s", &DataType::Float64)?);
        let mut results = Vec::new();
        for (i, f) in schema.fields().iter().enumerate() {
            if f.metadata().get(ROLE).map(String::as_str) != Some("result") {
                continue;
            }
            let kind = match f.data_type() {
                DataType::Float64 => Kind::F64,
                DataType::Int64 => Kind::U64,
                DataType::Boolean => Kind::Bool,
                t => return Err(fmt_err(path, format!("column {}: unexpected type {t}", f.name()))),
            };
            let unit = f.metadata().get("unit").cloned().unwrap_or_default();
            results.push((i, self.registry.id(f.name(), &unit, kind), kind));
        }
        let mut n = 0;
        for batch in &table.batches {
            for &(i, ci, kind) in &results {
                let arr = batch.column(i);
                self.registry.observe(ci, kind, arr.null_count() < arr.len());
            }
            let (ids, status) = (batch.column(ids).as_string::<i32>(), batch.column(status).as_string::<i32>());
            let error = error.map(|e| batch.column(e).as_string::<i32>());
            let wall = wall.map(|w| batch.column(w).as_primitive::<Float64Type>());
            for row in 0..batch.num_rows() {
                if ids.is_null(row) || status.is_null(row) {
                    return Err(fmt_err(path, format!("row {row}: run_id or status is null")));
                }
                let id: RunId = ids.value(row).parse().map_err(|e| fmt_err(path, format!("run_id: {e}")))?;
                let st = match status.value(row) {
                    "ok" => Status::Ok,
                    "failed" => Status::Failed,
                    s => return Err(fmt_err(path, format!("row {row}: status must be ok or failed, got `{s}`"))),
                };
                let err = error.and_then(|e| (!e.is_null(row)).then(|| e.value(row).to_string()));
                let w = wall.filter(|w| !w.is_null(row)).map_or(f64::NAN, |w| w.value(row));
                let mut cells = Vec::new();
                for &(i, ci, kind) in &results {
                    let arr = batch.column(i);
                    if arr.is_null(row) {
                        continue;
                    }
                    cells.push((
                        ci,
                        match kind {
                            Kind::F64 => Value::F64(arr.as_primitive::<Float64Type>().value(row)),
                            Kind::U64 => Value::U64(arr.as_primitive::<Int64Type>().value(row) as u64),
                            Kind::Bool => Value::Bool(arr.as_boolean().value(row)),
                        },
                    ));
                }
                self.insert(RunRecord { id, status: st, error: err, wall_time_s: w, cells });
                n += 1;
            }
        }
        Ok(n)
    }
}

fn field(name: &str, dt: DataType, nullable: bool, role: &str, unit: Option<&str>) -> Field {
    let mut md = HashMap::from([(ROLE.to_string(), role.to_string())]);
    if let Some(u) = unit {
        md.insert("unit".to_string(), u.to_string());
    }
    Field::new(name, dt, nullable).with_metadata(md)
}

/// The result columns of `rows`, each row's cells in their order, the union in order of first
/// appearance; the solver's fixed columns first.
fn result_columns(store: &Store, rows: &[&RunRecord]) -> Vec<u32> {
    let mut seen = vec![false; store.registry.cols.len()];
    let mut order = Vec::new();
    for (name, _) in Results::column_names() {
        if let Some(&i) = store.registry.index.get(name) {
            seen[i as usize] = true;
            order.push(i);
        }
    }
    for r in rows {
        for (i, _) in &r.cells {
            if !seen[*i as usize] {
                seen[*i as usize] = true;
                order.push(*i);
            }
        }
    }
    order
}

fn result_arrays(store: &Store, cols: &[u32], rows: &[&RunRecord]) -> Vec<(Field, ArrayRef)> {
    let pos: HashMap<u32, usize> = cols.iter().enumerate().map(|(k, &c)| (c, k)).collect();
    let mut grid: Vec<Vec<Option<Value>>> = vec![vec![None; rows.len()]; cols.len()];
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in &row.cells {
            if let Some(&k) = pos.get(c) {
                grid[k][r] = Some(*v);
            }
        }
    }
    cols.iter()
        .zip(grid)
        .map(|(&c, vals)| {
            let def = store.registry.get(c);
            let (dt, arr): (DataType, ArrayRef) = match def.kind {
                Kind::F64 => (
                    DataType::Float64,
                    Arc::new(Float64Array::from(
                        vals.iter()
                            .map(|v| if let Some(Value::F64(x)) = v { Some(*x) } else { None })
                            .collect::<Vec<_>>(),
                    )),
                ),
                Kind::U64 => (
                    DataType::Int64,
                    Arc::new(Int64Array::from(
                        vals.iter()
                            .map(|v| if let Some(Value::U64(x)) = v { Some(*x as i64) } else { None })
                            .collect::<Vec<_>>(),
                    )),
                ),
                Kind::Bool => (
                    DataType::Boolean,
                    Arc::new(BooleanArray::from(
                        vals.iter()
                            .map(|v| if let Some(Value::Bool(x)) = v { Some(*x) } else { None })
                            .collect::<Vec<_>>(),
                    )),
                ),
            };
            (field(&def.name, dt, true, "result", Some(&def.unit)), arr)
        })
        .collect()
}

fn run_arrays(rows: &[&RunRecord]) -> [(Field, ArrayRef); 3] {
    [
        (
            field("run_id", DataType::Utf8, false, "run", None),
            Arc::new(StringArray::from(rows.iter().map(|r| r.id.to_string()).collect::<Vec<_>>())),
        ),
        (
            field("status", DataType::Utf8, false, "run", None),
            Arc::new(StringArray::from(rows.iter().map(|r| r.status.as_str()).collect::<Vec<_>>())),
        ),
        (
            field("error", DataType::Utf8, true, "run", None),
            Arc::new(StringArray::from(rows.iter().map(|r| r.error.as_deref()).collect::<Vec<_>>())),
        ),
    ]
}

fn wall_array(rows: &[&RunRecord]) -> (Field, ArrayRef) {
    (
        field("wall_time_s", DataType::Float64, false, "run", Some("s")),
        Arc::new(Float64Array::from(rows.iter().map(|r| r.wall_time_s).collect::<Vec<_>>())),
    )
}

fn batch(path: &Path, columns: Vec<(Field, ArrayRef)>) -> Result<RecordBatch, TableError> {
    let (fields, arrays): (Vec<Field>, Vec<ArrayRef>) = columns.into_iter().unzip();
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| fmt_err(path, e))
}

/// The bytes of a part file holding `rows`: run columns, wall time, and their result columns
/// (`dir` names the output directory in messages).
pub fn encode_part(
    dir: &Path,
    store: &Store,
    rows: &[&RunRecord],
    metadata: &[(String, String)],
) -> Result<Vec<u8>, TableError> {
    let mut cols: Vec<(Field, ArrayRef)> = run_arrays(rows).into_iter().collect();
    cols.push(wall_array(rows));
    let rc = result_columns(store, rows);
    cols.extend(result_arrays(store, &rc, rows));
    crate::parquet_file::encode(dir, &batch(dir, cols)?, metadata)
}

fn param_array(study: &Study, k: usize, runs: &[usize]) -> (Field, ArrayRef) {
    let p = &study.parameters[k];
    let vals: Vec<&Json> = runs.iter().map(|&i| &study.runs[i].values[k]).collect();
    let unit = p.unit.as_deref();
    let f = |dt| field(&p.path, dt, true, "parameter", unit);
    // Integers go to Int64, or to UInt64 where one does not fit it (a seed of 2^63 or more);
    // a column that needs both (a negative value beside such a seed) is written as text below,
    // which keeps every digit where Float64 would round them.
    let integers = vals.iter().all(|v| v.is_i64() || v.is_u64() || v.is_null()) && vals.iter().any(|v| !v.is_null());
    if integers && vals.iter().all(|v| v.is_i64() || v.is_null()) {
        return (f(DataType::Int64), Arc::new(Int64Array::from(vals.iter().map(|v| v.as_i64()).collect::<Vec<_>>())));
    }
    if integers && vals.iter().all(|v| v.is_u64() || v.is_null()) {
        return (f(DataType::UInt64), Arc::new(UInt64Array::from(vals.iter().map(|v| v.as_u64()).collect::<Vec<_>>())));
    }
    if !integers && vals.iter().all(|v| v.is_number() || v.is_null()) {
        return (
            f(DataType::Float64),
            Arc::new(Float64Array::from(vals.iter().map(|v| v.as_f64()).collect::<Vec<_>>())),
        );
    }
    if vals.iter().all(|v| v.is_boolean() || v.is_null()) {
        return (
            f(DataType::Boolean),
            Arc::new(BooleanArray::from(vals.iter().map(|v| v.as_bool()).collect::<Vec<_>>())),
        );
    }
    let s: Vec<Option<String>> = vals
        .iter()
        .map(|v| match v {
            Json::Null => None,
            Json::String(s) => Some(s.clone()),
            other => Some(other.to_string()),
        })
        .collect();
    (f(DataType::Utf8), Arc::new(StringArray::from(s)))
}

/// Write `runs.parquet`: one row per run of `runs` (indices into the study, in expansion
/// order), each of which must have a record in `store`; returns the file's digest.
pub fn write_runs(
    path: &Path,
    study: &Study,
    runs: &[usize],
    store: &Store,
    metadata: &[(String, String)],
) -> Result<u64, TableError> {
    let mut rows = Vec::with_capacity(runs.len());
    for &i in runs {
        let id = study.runs[i].id;
        rows.push(store.records.get(&id).ok_or_else(|| fmt_err(path, format!("run {i} ({id}) has no result")))?);
    }
    let mut cols: Vec<(Field, ArrayRef)> = run_arrays(&rows).into_iter().collect();
    for k in 0..study.parameters.len() {
        cols.push(param_array(study, k, runs));
    }
    if study.refine.is_some() {
        let rounds: Vec<i64> = runs.iter().map(|&i| i64::from(study.runs[i].round)).collect();
        let f = field(ROUND_COLUMN, DataType::Int64, false, "run", None);
        cols.push((f, Arc::new(Int64Array::from(rounds))));
    }
    let mut rc = result_columns(store, &rows);
    if let Some(outputs) = &study.spec.outputs {
        rc.retain(|&c| {
            let n = &store.registry.get(c).name;
            n == "steps" || n == "dt_s" || outputs.iter().any(|o| crate::sweep::matches(o, n))
        });
    }
    cols.extend(result_arrays(store, &rc, &rows));
    cols.push(wall_array(&rows));
    crate::parquet_file::write(path, &batch(path, cols)?, metadata)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(id: u64, status: Status, error: Option<&str>) -> RunRecord {
        RunRecord { id: RunId(id), status, error: error.map(String::from), wall_time_s: 1.0, cells: vec![] }
    }

    /// A one-row table holding run `id` (ok) and the result column `extra_count` of type `dt`.
    fn one_row(id: &str, dt: DataType, values: ArrayRef) -> ParquetTable {
        let schema = Arc::new(Schema::new(vec![
            field("run_id", DataType::Utf8, false, "run", None),
            field("status", DataType::Utf8, false, "run", None),
            field("extra_count", dt, true, "result", Some("-")),
        ]));
        let cols: Vec<ArrayRef> =
            vec![Arc::new(StringArray::from(vec![id])), Arc::new(StringArray::from(vec!["ok"])), values];
        let batch = RecordBatch::try_new(schema.clone(), cols).unwrap();
        ParquetTable { schema, batches: vec![batch], metadata: Default::default(), digest: 0 }
    }

    /// A study sweeping `parameter` over `values` on a 6 m track with a German-low random
    /// profile under a moving force.
    fn random_profile_sweep(parameter: &str, values: Json) -> Study {
        let model = serde_json::json!({
            "track": {"length": 6.0,
                      "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                      "pads": {"stiffness": 1.177e8, "spacing": 0.6},
                      "irregularity": {"kind": "random", "spectrum": "german_low",
                                       "wavelength_min": 1.0, "wavelength_max": 5.0, "seed": 1}},
            "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
        });
        let spec = serde_json::json!({"name": "sweep", "model": model.clone(),
            "sweep": {"parameter": parameter, "values": values}});
        Study::from_spec(serde_json::from_value(spec).unwrap(), &model).unwrap()
    }

    /// A swept seed keeps every digit in its parameter column: seeds below 2^63 as Int64,
    /// a sweep that reaches 2^63 or more as UInt64 (Int64 would drop those values as null, and
    /// Float64 round 2^64 - 1 to 2^64).
    #[test]
    fn a_swept_seed_of_2_to_the_63_or_more_keeps_its_value() {
        let study = |seeds: Json| random_profile_sweep("track.irregularity.seed", seeds);
        let big = study(serde_json::json!([7, 9_223_372_036_854_775_808_u64, u64::MAX]));
        let (f, a) = param_array(&big, 0, &[0, 1, 2]);
        assert_eq!(f.data_type(), &DataType::UInt64);
        let v = a.as_primitive::<arrow_array::types::UInt64Type>();
        assert_eq!((v.null_count(), v.values().to_vec()), (0, vec![7, 1 << 63, u64::MAX]));
        let small = study(serde_json::json!([7, 9_223_372_036_854_775_807_i64]));
        let (f, a) = param_array(&small, 0, &[0, 1]);
        assert_eq!(f.data_type(), &DataType::Int64);
        assert_eq!(a.as_primitive::<Int64Type>().values().to_vec(), vec![7, i64::MAX]);
    }

    /// A table of the run columns `run_id`, `status` and `error` (the column given), one row
    /// per (id, status, error) of `rows`.
    fn run_rows(rows: &[(u64, &str, Option<&str>)], error: ArrayRef) -> ParquetTable {
        let schema = Arc::new(Schema::new(vec![
            field("run_id", DataType::Utf8, false, "run", None),
            field("status", DataType::Utf8, false, "run", None),
            field("error", error.data_type().clone(), true, "run", None),
        ]));
        let ids: Vec<String> = rows.iter().map(|r| RunId(r.0).to_string()).collect();
        let cols: Vec<ArrayRef> = vec![
            Arc::new(StringArray::from(ids)),
            Arc::new(StringArray::from(rows.iter().map(|r| r.1).collect::<Vec<_>>())),
            error,
        ];
        let batch = RecordBatch::try_new(schema.clone(), cols).unwrap();
        ParquetTable { schema, batches: vec![batch], metadata: Default::default(), digest: 0 }
    }

    /// A failed run's message is read back, and an ok run (a null message) has none.
    #[test]
    fn the_error_column_reads_as_each_run_wrote_it() {
        let rows = [(1, "failed", Some("boom")), (2, "ok", None)];
        let errors: ArrayRef = Arc::new(StringArray::from(rows.iter().map(|r| r.2).collect::<Vec<_>>()));
        let mut s = Store::new();
        assert_eq!(s.read_table(Path::new("part.parquet"), &run_rows(&rows, errors)).unwrap(), 2);
        assert_eq!(s.records[&RunId(1)].error.as_deref(), Some("boom"));
        assert_eq!(s.records[&RunId(2)].error, None);
        assert_eq!(s.records[&RunId(1)].status, Status::Failed);
    }

    /// A run column of another type than trackdyn writes (an `error` of integers) is an error
    /// naming the column and both types, not a panic in the reader.
    #[test]
    fn a_run_column_of_another_type_is_refused() {
        let errors: ArrayRef = Arc::new(Int64Array::from(vec![Some(3)]));
        let e = Store::new().read_table(Path::new("part.parquet"), &run_rows(&[(1, "failed", None)], errors));
        let e = e.unwrap_err().to_string();
        assert!(e.contains("column error: expected Utf8, got Int64"), "{e}");
    }

    /// A swept integer that some runs leave unset (a random profile's optional `components`)
    /// stays an Int64 column with nulls in those rows.
    #[test]
    fn an_integer_parameter_with_unset_runs_stays_integer() {
        let study = random_profile_sweep("track.irregularity.components", serde_json::json!([null, 64]));
        let (f, a) = param_array(&study, 0, &[0, 1]);
        assert_eq!(f.data_type(), &DataType::Int64);
        let v = a.as_primitive::<Int64Type>();
        assert_eq!((v.is_null(0), v.value(1)), (true, 64));
    }

    /// A column's type is fixed by the first table that holds a value in it: a later part where
    /// the same column is all null, written with another type (a part whose runs all lacked
    /// it), does not retype it; a column seen only as nulls takes the type of the next part.
    #[test]
    fn a_column_keeps_the_type_of_its_first_values() {
        let path = Path::new("part.parquet");
        let (a, b) = (RunId(1).to_string(), RunId(2).to_string());
        let mut s = Store::new();
        s.read_table(path, &one_row(&a, DataType::Int64, Arc::new(Int64Array::from(vec![3])))).unwrap();
        s.read_table(path, &one_row(&b, DataType::Float64, Arc::new(Float64Array::from(vec![None::<f64>])))).unwrap();
        let i = s.registry.id("extra_count", "-", Kind::F64);
        assert_eq!(s.registry.get(i).kind, Kind::U64);
        let mut t = Store::new();
        t.read_table(path, &one_row(&a, DataType::Float64, Arc::new(Float64Array::from(vec![None::<f64>])))).unwrap();
        t.read_table(path, &one_row(&b, DataType::Int64, Arc::new(Int64Array::from(vec![3])))).unwrap();
        let i = t.registry.id("extra_count", "-", Kind::F64);
        assert_eq!(t.registry.get(i).kind, Kind::U64);
    }

    /// A part file gives back each run's wall time as written: a resume or a merge rewrites
    /// the table from the parts, so a wall time lost on reading would be lost for good.
    #[test]
    fn a_part_gives_back_each_run_s_wall_time() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = Store::new();
        let (mut a, mut b) = (record(1, Status::Ok, None), record(2, Status::Failed, Some("boom")));
        (a.wall_time_s, b.wall_time_s) = (2.5, 0.125);
        let bytes = encode_part(dir.path(), &s, &[&a, &b], &[]).unwrap();
        let path = dir.path().join("part.parquet");
        std::fs::write(&path, bytes).unwrap();
        let table = crate::parquet_file::read(&path).unwrap();
        assert_eq!(s.read_table(&path, &table).unwrap(), 2);
        assert_eq!((s.records[&RunId(1)].wall_time_s, s.records[&RunId(2)].wall_time_s), (2.5, 0.125));
    }

    /// A run's record can arrive twice (parts merged, a failed run retried): an ok record is
    /// never replaced by a failed one; a failed record is replaced by an ok one, and by a
    /// newer failure (its message is the latest).
    #[test]
    fn a_failed_record_never_replaces_an_ok_one() {
        let mut s = Store::new();
        s.insert(record(1, Status::Ok, None));
        s.insert(record(1, Status::Failed, Some("a late failure")));
        assert_eq!(s.records[&RunId(1)].status, Status::Ok);
        s.insert(record(2, Status::Failed, Some("first")));
        s.insert(record(2, Status::Failed, Some("second")));
        assert_eq!(s.records[&RunId(2)].error.as_deref(), Some("second"));
        s.insert(record(2, Status::Ok, None));
        assert_eq!((s.records[&RunId(2)].status, s.records[&RunId(2)].error.as_deref()), (Status::Ok, None));
    }
}
