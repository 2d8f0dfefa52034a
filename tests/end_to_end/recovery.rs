//! Faults around the output directory, through the library: part files rewritten by another
//! tool (text as `large_string`), corrupted parts and tables, stale tables in a merge, the size
//! of checkpoints, unfinished starts, directories of the old format, and a stop request.
//!
//! Models are short (6 m of track), so the file runs in seconds.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use arrow_array::cast::AsArray;
use arrow_array::{Array, ArrayRef, LargeStringArray, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use serde_json::{Value, json};
use trackdyn_study::parquet_file::{self, digest};
use trackdyn_study::runner::{Batch, Progress, Silent};
use trackdyn_study::table::Store;
use trackdyn_study::{RunOptions, Shard, Study, StudySpec, merge, run_study};

fn short_model() -> Value {
    json!({
        "track": {"length": 6.0,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
        "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
    })
}

fn study_with(name: &str, description: Option<String>, speeds: &[f64]) -> Study {
    let spec: StudySpec = serde_json::from_value(json!({
        "name": name, "description": description, "model": short_model(),
        "sweep": {"grid": [
            {"parameter": "train.speed", "values": speeds},
            {"parameter": "track.pads.stiffness", "values": [1.0e8, -1.0, 2.0e8]}]}
    }))
    .unwrap();
    Study::from_spec(spec, &short_model()).unwrap()
}

fn grid() -> Study {
    study_with("grid", None, &[30.0, 40.0, 50.0, 60.0])
}

fn opts() -> RunOptions {
    RunOptions { jobs: Some(2), ..RunOptions::default() }
}

fn parts(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("parts"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "parquet"))
        .collect();
    v.sort();
    v
}

/// The records of a table, wall times left out (they measure the machine).
fn records(path: &Path) -> Vec<(String, String, Option<String>, String)> {
    let mut s = Store::new();
    s.read(path).unwrap();
    let mut v: Vec<_> = s
        .records
        .values()
        .map(|r| (r.id.to_string(), r.status.as_str().to_string(), r.error.clone(), format!("{:?}", r.cells)))
        .collect();
    v.sort();
    v
}

fn table(path: &Path) -> RecordBatch {
    let t = parquet_file::read(path).unwrap();
    assert_eq!(t.batches.len(), 1, "small tables come back as one batch");
    t.batches[0].clone()
}

fn same_but_wall_time(a: &RecordBatch, b: &RecordBatch) {
    assert_eq!(a.schema().fields(), b.schema().fields());
    for (i, f) in a.schema().fields().iter().enumerate() {
        if f.name() != "wall_time_s" {
            assert_eq!(a.column(i).to_data(), b.column(i).to_data(), "column {}", f.name());
        }
    }
}

fn flip_a_byte(path: &Path) {
    let mut b = std::fs::read(path).unwrap();
    let i = b.len() / 3;
    b[i] ^= 0x5a;
    std::fs::write(path, b).unwrap();
}

/// The file as pandas/pyarrow rewrite it: every text column as `large_string`.
fn with_large_strings(path: &Path) -> Vec<u8> {
    let t = parquet_file::read(path).unwrap();
    let batch = &t.batches[0];
    let fields: Vec<Field> = t
        .schema
        .fields()
        .iter()
        .map(|f| {
            let f = f.as_ref().clone();
            if f.data_type() == &DataType::Utf8 { f.with_data_type(DataType::LargeUtf8) } else { f }
        })
        .collect();
    let columns: Vec<ArrayRef> = batch
        .columns()
        .iter()
        .map(|c| match c.data_type() {
            DataType::Utf8 => {
                std::sync::Arc::new(c.as_string::<i32>().iter().collect::<LargeStringArray>()) as ArrayRef
            }
            _ => c.clone(),
        })
        .collect();
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), columns).unwrap();
    let mut w = ArrowWriter::try_new(Vec::new(), schema, None).unwrap();
    w.write(&batch).unwrap();
    w.into_inner().unwrap()
}

#[test]
fn tables_and_parts_rewritten_with_large_strings_read_as_the_originals() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    let sum = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    let original = table(&sum.table);
    // runs.parquet rewritten: the same records.
    let rewritten = d.path().join("rewritten.parquet");
    std::fs::write(&rewritten, with_large_strings(&sum.table)).unwrap();
    assert_eq!(records(&rewritten), records(&sum.table));
    // A part rewritten (and named by its new digest): the resume reads it, runs nothing, and
    // writes the same table.
    let [part] = parts(d.path()).try_into().unwrap();
    let bytes = with_large_strings(&part);
    std::fs::remove_file(&part).unwrap();
    std::fs::write(d.path().join(format!("parts/part-000009-{:016x}.parquet", digest(&bytes))), bytes).unwrap();
    let again = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    assert_eq!((again.skipped, again.ran, again.set_aside.len()), (12, 0, 0));
    same_but_wall_time(&original, &table(&again.table));
}

#[test]
fn a_corrupted_part_is_set_aside_and_its_runs_computed_again() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    let sum = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    let original = table(&sum.table);
    let [part] = parts(d.path()).try_into().unwrap();
    flip_a_byte(&part);
    let again = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    assert_eq!((again.skipped, again.ran), (0, 12), "every run of the corrupted part runs again");
    assert_eq!(again.set_aside.len(), 1);
    assert!(again.set_aside[0].to_string_lossy().ends_with(".parquet.corrupt"), "{:?}", again.set_aside);
    same_but_wall_time(&original, &table(&again.table));
}

fn set_table_digest(dir: &Path, d: u64) {
    let p = dir.join("manifest.json");
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    m["table_digest"] = json!(format!("{d:016x}"));
    std::fs::write(&p, serde_json::to_string(&m).unwrap()).unwrap();
}

#[test]
fn merge_refuses_a_corrupted_or_stale_table() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    let dirs: Vec<PathBuf> = (0..2).map(|k| d.path().join(format!("s{k}"))).collect();
    for (k, dir) in dirs.iter().enumerate() {
        let o = RunOptions { shard: Some(Shard { k: k as u64, n: 2 }), ..opts() };
        run_study(&s, dir, &o, &mut Silent).unwrap();
    }
    let t0 = dirs[0].join("runs.parquet");
    let good = std::fs::read(&t0).unwrap();
    flip_a_byte(&t0);
    let e = merge(&dirs, &d.path().join("m1")).unwrap_err().to_string();
    assert!(e.contains("runs.parquet: corrupted") && e.contains("rerun `trackdyn run STUDY --out"), "{e}");
    assert!(!d.path().join("m1").exists(), "nothing created for a refused merge");
    // A table of another version of the study (one more speed), with its digest: stale.
    let newer = study_with("grid", None, &[30.0, 40.0, 50.0, 60.0, 70.0]);
    let other = d.path().join("newer");
    run_study(&newer, &other, &RunOptions { shard: Some(Shard { k: 0, n: 2 }), ..opts() }, &mut Silent).unwrap();
    let stale = std::fs::read(other.join("runs.parquet")).unwrap();
    std::fs::write(&t0, &stale).unwrap();
    set_table_digest(&dirs[0], digest(&stale));
    let e = merge(&dirs, &d.path().join("m2")).unwrap_err().to_string();
    assert!(e.contains(&format!("of study hash {}", newer.hash_hex())) && e.contains("stale"), "{e}");
    // The good table back: the merge goes through.
    std::fs::write(&t0, &good).unwrap();
    set_table_digest(&dirs[0], digest(&good));
    assert_eq!(merge(&dirs, &d.path().join("m3")).unwrap().total, 12);
}

#[test]
fn checkpoints_do_not_grow_with_the_study() {
    let d = tempfile::tempdir().unwrap();
    let small = study_with("size", None, &[30.0]);
    let big = study_with("size", Some("x".repeat(1 << 20)), &[30.0]);
    let a = run_study(&small, &d.path().join("a"), &opts(), &mut Silent).unwrap();
    let b = run_study(&big, &d.path().join("b"), &opts(), &mut Silent).unwrap();
    assert_eq!((a.total, b.total), (3, 3));
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    let [pa] = parts(&d.path().join("a")).try_into().unwrap();
    let [pb] = parts(&d.path().join("b")).try_into().unwrap();
    assert!(size(&d.path().join("b/study.json")) > 1 << 20);
    // The same three records: within a few bytes (compression of the wall times), not 1 MiB.
    assert!(size(&pb).abs_diff(size(&pa)) < 256, "{} vs {} bytes", size(&pa), size(&pb));
}

#[test]
fn an_unfinished_start_is_taken_over_and_foreign_files_are_not() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    // What a kill before the manifest leaves: the lock and the manifest's temporary file.
    let a = d.path().join("a");
    std::fs::create_dir(&a).unwrap();
    std::fs::write(a.join(".lock"), "").unwrap();
    std::fs::write(a.join("manifest.json.tmp"), "{\"form").unwrap();
    assert_eq!(run_study(&s, &a, &opts(), &mut Silent).unwrap().ok, 8);
    // What older versions left: the lock and an empty parts/.
    let b = d.path().join("b");
    std::fs::create_dir_all(b.join("parts")).unwrap();
    std::fs::write(b.join(".lock"), "").unwrap();
    assert_eq!(run_study(&s, &b, &opts(), &mut Silent).unwrap().ok, 8);
    // A file of someone else's: refused, nothing added.
    let c = d.path().join("c");
    std::fs::create_dir(&c).unwrap();
    std::fs::write(c.join("notes.txt"), "mine").unwrap();
    let e = run_study(&s, &c, &opts(), &mut Silent).unwrap_err().to_string();
    assert!(e.contains("is not empty and is not a trackdyn output directory"), "{e}");
    assert_eq!(std::fs::read_dir(&c).unwrap().count(), 1);
}

#[test]
fn a_directory_of_the_previous_format_is_refused_by_run_and_merge() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    let p = d.path().join("manifest.json");
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    m.as_object_mut().unwrap().remove("format");
    std::fs::write(&p, m.to_string()).unwrap();
    let e = run_study(&s, d.path(), &opts(), &mut Silent).unwrap_err().to_string();
    assert!(
        e.contains("output format 1") && e.contains(&format!("reads format {}", trackdyn_study::outdir::FORMAT)),
        "{e}"
    );
    let e = merge(&[d.path().to_path_buf()], &d.path().join("m")).unwrap_err().to_string();
    assert!(e.contains("output format 1"), "{e}");
}

#[test]
fn a_stop_request_keeps_what_is_finished_and_the_rerun_completes() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    // Asked to stop before the first run: nothing runs, no table, and the batch says so.
    let stop = Arc::new(AtomicBool::new(true));
    let sum = run_study(&s, d.path(), &RunOptions { stop: Some(stop), ..opts() }, &mut Silent).unwrap();
    assert!(sum.interrupted);
    assert_eq!(sum.ran, 0, "no run starts after a stop request");
    assert!(!d.path().join("runs.parquet").exists());
    let again = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    assert!(!again.interrupted);
    assert_eq!((again.skipped, again.ran, again.ok), (sum.ran, 12 - sum.ran, 8));
}

/// Asks the batch to stop when the `n`-th run has finished (as a signal handler would).
struct StopAfter {
    n: usize,
    seen: usize,
    flag: Arc<AtomicBool>,
}

impl Progress for StopAfter {
    fn start(&mut self, _: &Batch) {}
    fn advance(&mut self, _: bool, _: u64) {
        self.seen += 1;
        if self.seen == self.n {
            self.flag.store(true, Ordering::Relaxed);
        }
    }
    fn finish(&mut self) {}
}

#[test]
fn a_stop_mid_batch_checkpoints_every_finished_run_before_the_interval() {
    let s = grid();
    let d = tempfile::tempdir().unwrap();
    let flag = Arc::new(AtomicBool::new(false));
    // No checkpoint before the end (the interval is past any batch): only the stop flushes.
    let o =
        RunOptions { stop: Some(flag.clone()), checkpoint_interval: std::time::Duration::MAX, jobs: Some(1), ..opts() };
    let mut progress = StopAfter { n: 3, seen: 0, flag };
    let sum = run_study(&s, d.path(), &o, &mut progress).unwrap();
    assert!(sum.interrupted);
    // The three finished runs, and those the worker finished before it saw the flag: the
    // flag is set on the collecting thread as it reads the third outcome, while the worker
    // goes on (a lane pool's runs may end at one step, and on a loaded machine the worker can
    // start the next pool before the collector has read them). Not the whole batch: the four
    // runs that fail validation come last, after both pools.
    assert!((3..12).contains(&sum.ran), "{}", sum.ran);
    let mut kept = 0;
    for p in parts(d.path()) {
        let mut store = Store::new();
        kept += store.read(&p).unwrap();
    }
    assert_eq!(kept, sum.ran, "every finished run is in a part file");
    let again = run_study(&s, d.path(), &opts(), &mut Silent).unwrap();
    assert_eq!((again.skipped, again.ran), (sum.ran, 12 - sum.ran));
}

/// A table whose run_id or status is null in a row (written by another tool) is refused with
/// a message that names the row and says which, whichever of the two is the null one (the
/// other valid: a run id of 16 hex digits, status `ok`).
#[test]
fn a_null_run_id_or_status_is_refused_naming_the_row() {
    use arrow_array::StringArray;
    use std::collections::BTreeMap;
    use trackdyn_study::parquet_file::ParquetTable;
    let schema = Arc::new(Schema::new(vec![
        Field::new("run_id", DataType::Utf8, true),
        Field::new("status", DataType::Utf8, true),
    ]));
    let id = "00000000000000ab";
    for (ids, status) in [([Some(id), None], [Some("ok"), Some("ok")]), ([Some(id), Some(id)], [Some("ok"), None])] {
        let columns: Vec<ArrayRef> =
            vec![Arc::new(StringArray::from(ids.to_vec())), Arc::new(StringArray::from(status.to_vec()))];
        let batch = RecordBatch::try_new(schema.clone(), columns).unwrap();
        let t = ParquetTable { schema: schema.clone(), batches: vec![batch], metadata: BTreeMap::new(), digest: 0 };
        let err = Store::new().read_table(Path::new("runs.parquet"), &t).unwrap_err().to_string();
        assert!(err.contains("row 1: run_id or status is null"), "{ids:?} {status:?}: {err}");
    }
}
