//! End-to-end tests of the study runner through the library: tables independent of the
//! thread count, failed runs recorded, the Parquet output read back (columns, units,
//! metadata), resume, refusals, shards and merge, and every shipped study in `studies/`.
//!
//! Models are short (6 m of track, a few speeds) so that the whole file runs in seconds.

use std::path::{Path, PathBuf};

use arrow_array::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::{Value, json};
use trackdyn_solver::{ModelParams, Results};
use trackdyn_study::runner::Silent;
use trackdyn_study::{RunOptions, Shard, Study, StudySpec, merge, run_study};

fn short_model() -> Value {
    json!({
        "track": {"length": 6.0,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
        "train": {"speed": 40.0, "vehicles": [
            {"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0, "stiffness": 1.18e6,
             "damping": 3.92e4, "wheel_mass": 1780.0}]}
    })
}

fn study(name: &str, sweep: Value) -> Study {
    let spec: StudySpec =
        serde_json::from_value(json!({"name": name, "model": short_model(), "sweep": sweep})).expect("spec");
    Study::from_spec(spec, &short_model()).expect("study")
}

/// 4 speeds x 3 pad stiffnesses, one of them invalid (negative): 12 runs, 4 failing.
fn grid_with_failures() -> Study {
    study(
        "grid",
        json!({"grid": [
            {"parameter": "train.speed", "range": {"start": 30, "stop": 60, "step": 10}},
            {"parameter": "track.pads.stiffness", "values": [1.0e8, -1.0, 2.0e8]}
        ]}),
    )
}

fn opts(jobs: usize) -> RunOptions {
    RunOptions { jobs: Some(jobs), ..RunOptions::default() }
}

fn read(path: &Path) -> RecordBatch {
    let f = std::fs::File::open(path).expect("open table");
    let r = ParquetRecordBatchReaderBuilder::try_new(f).expect("parquet").build().expect("reader");
    let batches: Vec<RecordBatch> = r.map(|b| b.expect("batch")).collect();
    arrow_select_concat(&batches)
}

fn arrow_select_concat(b: &[RecordBatch]) -> RecordBatch {
    assert_eq!(b.len(), 1, "the test tables are small enough to come back as one batch");
    b[0].clone()
}

/// Tables equal in schema (names, types, field metadata) and in every column but the wall time.
fn assert_same_table(a: &RecordBatch, b: &RecordBatch) {
    assert_eq!(a.schema().fields(), b.schema().fields(), "schemas differ");
    assert_eq!(a.num_rows(), b.num_rows());
    for (i, f) in a.schema().fields().iter().enumerate() {
        if f.name() == "wall_time_s" {
            continue;
        }
        assert_eq!(a.column(i).to_data(), b.column(i).to_data(), "column {} differs", f.name());
    }
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("tempdir")
}

#[test]
fn one_and_two_threads_give_identical_tables() {
    let s = grid_with_failures();
    let d = tmp();
    let a = run_study(&s, &d.path().join("j1"), &opts(1), &mut Silent).unwrap();
    let b = run_study(&s, &d.path().join("j2"), &opts(2), &mut Silent).unwrap();
    assert_eq!((a.total, a.ran), (12, 12));
    assert_same_table(&read(&a.table), &read(&b.table));
}

#[test]
fn failing_runs_are_recorded_and_the_batch_completes() {
    let s = grid_with_failures();
    let d = tmp();
    let sum = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
    assert_eq!((sum.ok, sum.failed), (8, 4));
    let t = read(&sum.table);
    let col = |n: &str| t.column(t.schema().index_of(n).unwrap()).clone();
    let status = col("status");
    let status = status.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    let error = col("error");
    let error = error.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    let stiff = col("track.pads.stiffness");
    let stiff = stiff.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    let impact = col("impact_factor");
    let impact = impact.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    for r in 0..t.num_rows() {
        if stiff.value(r) < 0.0 {
            assert_eq!(status.value(r), "failed");
            // The message names the field, the constraint and the value.
            let e = error.value(r);
            assert!(e.contains("track.pads.stiffness") && e.contains("> 0") && e.contains("-1"), "{e}");
            assert!(impact.is_null(r));
        } else {
            assert_eq!(status.value(r), "ok");
            assert!(error.is_null(r));
            assert!(impact.value(r).is_finite());
        }
    }
    // Resuming without --retry-failed runs nothing; with it, the failed runs again.
    let again = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
    assert_eq!((again.skipped, again.ran, again.failed), (12, 0, 4));
    let retry = RunOptions { retry_failed: true, ..opts(2) };
    let again = run_study(&s, d.path(), &retry, &mut Silent).unwrap();
    assert_eq!((again.skipped, again.ran, again.failed), (8, 4, 4));
}

use arrow_array::Array;

#[test]
fn parquet_output_has_columns_units_and_metadata() {
    let s = grid_with_failures();
    let d = tmp();
    let sum = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
    let f = std::fs::File::open(&sum.table).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    let kv: Vec<(String, String)> = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
        .collect();
    let schema = builder.schema().clone();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(&names[..5], &["run_id", "status", "error", "train.speed", "track.pads.stiffness"]);
    assert_eq!(names.last(), Some(&"wall_time_s"));
    let unit = |n: &str| schema.field_with_name(n).unwrap().metadata().get("unit").cloned();
    assert_eq!(unit("train.speed").as_deref(), Some("m/s"));
    assert_eq!(unit("track.pads.stiffness").as_deref(), Some("N/m"));
    assert_eq!(unit("wall_time_s").as_deref(), Some("s"));
    // Every fixed result column of the solver, with its unit; then the per-wheel columns.
    for (name, u) in Results::column_names() {
        assert_eq!(unit(name).as_deref(), Some(u), "column {name}");
    }
    assert!(names.iter().any(|n| n.starts_with("wheel_0.")), "{names:?}");
    for n in &names {
        if n.starts_with("wheel_") {
            assert!(unit(n).is_some(), "{n} has no unit");
        }
    }
    // Provenance, in the Parquet key-value metadata and in the Arrow schema metadata.
    for key in ["trackdyn.study", "trackdyn.study_hash", "trackdyn.version", "trackdyn.created"] {
        let v = kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        assert!(v.as_deref().is_some_and(|v| !v.is_empty()), "parquet metadata lacks {key}");
        assert_eq!(schema.metadata().get(key), v.as_ref(), "arrow metadata {key}");
    }
    assert_eq!(schema.metadata()["trackdyn.study_hash"], s.hash_hex());
    // The study in the metadata, and study.json next to the table, are the resolved study:
    // they expand to the same runs.
    let from_meta: StudySpec = serde_json::from_str(&schema.metadata()["trackdyn.study"]).unwrap();
    assert_eq!(from_meta, s.spec);
    let again = Study::load(&d.path().join("study.json")).unwrap();
    assert_eq!(again.runs, s.runs);
    assert_eq!(again.hash, s.hash);
    // Rows in expansion order, with the run ids of the expansion.
    let t = read(&sum.table);
    let ids = t.column(0).as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    let expected: Vec<String> = s.runs.iter().map(|r| r.id.to_string()).collect();
    assert_eq!(ids.iter().map(|v| v.unwrap().to_string()).collect::<Vec<_>>(), expected);
}

#[test]
fn runs_with_different_wheel_counts_share_one_schema() {
    let one = short_model()["train"]["vehicles"].clone();
    let mut two = one.clone();
    let mut second = one[0].clone();
    second["offset"] = json!(2.5);
    two.as_array_mut().unwrap().push(second);
    let s = study("wheels", json!({"parameter": "train.vehicles", "values": [one, two]}));
    let d = tmp();
    let sum = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
    assert_eq!(sum.ok, 2);
    let t = read(&sum.table);
    let c = t.column(t.schema().index_of("wheel_1.contact_force_max_n").expect("union of the wheel columns")).clone();
    assert!(c.is_null(0) && c.is_valid(1), "the one-wheel run has no wheel 1");
    assert!(t.column(t.schema().index_of("wheel_0.contact_force_max_n").unwrap()).is_valid(0));
}

#[test]
fn resume_runs_only_added_values_and_keeps_expansion_order() {
    let d = tmp();
    let small = study("grow", json!({"parameter": "train.speed", "values": [40.0, 50.0]}));
    run_study(&small, d.path(), &opts(1), &mut Silent).unwrap();
    let big = study("grow", json!({"parameter": "train.speed", "values": [30.0, 40.0, 50.0, 60.0]}));
    let sum = run_study(&big, d.path(), &opts(2), &mut Silent).unwrap();
    assert_eq!((sum.total, sum.skipped, sum.ran), (4, 2, 2));
    let d2 = tmp();
    let fresh = run_study(&big, d2.path(), &opts(2), &mut Silent).unwrap();
    assert_same_table(&read(&sum.table), &read(&fresh.table));
}

#[test]
fn foreign_and_locked_directories_are_refused() {
    let d = tmp();
    let a = study("alpha", json!({"parameter": "train.speed", "values": [40.0]}));
    run_study(&a, d.path(), &opts(1), &mut Silent).unwrap();
    let b = study("beta", json!({"parameter": "train.speed", "values": [40.0]}));
    let e = run_study(&b, d.path(), &opts(1), &mut Silent).unwrap_err().to_string();
    assert!(e.contains("holds the results of study `alpha`, not `beta`"), "{e}");
    let e = run_study(&a, d.path(), &RunOptions { shard: Some(Shard { k: 0, n: 2 }), ..opts(1) }, &mut Silent)
        .unwrap_err()
        .to_string();
    assert!(e.contains("give each shard its own"), "{e}");
    let other = tmp();
    std::fs::write(other.path().join("notes.txt"), "mine").unwrap();
    let e = run_study(&a, other.path(), &opts(1), &mut Silent).unwrap_err().to_string();
    assert!(e.contains("not a trackdyn output directory"), "{e}");
    // While one handle holds the lock, a second run on the directory is refused.
    let held = trackdyn_study::outdir::OutDir::open(d.path(), &a, None).unwrap();
    let e = run_study(&a, d.path(), &opts(1), &mut Silent).unwrap_err().to_string();
    assert!(e.contains("in use by another trackdyn process"), "{e}");
    drop(held);
    run_study(&a, d.path(), &opts(1), &mut Silent).unwrap();
}

fn twelve_speeds(name: &str) -> Study {
    study(name, json!({"parameter": "train.speed", "range": {"start": 30, "stop": 52, "step": 2}}))
}

#[test]
fn shards_partition_the_runs() {
    let s = study(
        "part",
        json!({"grid": [
            {"parameter": "train.speed", "linspace": {"start": 20, "stop": 80, "num": 25}},
            {"parameter": "track.pads.stiffness", "values": [1.0e8, 2.0e8]}
        ]}),
    );
    for n in 1..=7u64 {
        let mut seen = vec![0usize; s.runs.len()];
        for k in 0..n {
            let sel = Shard { k, n }.select(&s);
            assert!(sel.windows(2).all(|w| w[0] < w[1]), "shard in expansion order");
            for i in sel {
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "N = {n}: every run in exactly one shard");
    }
    assert!("3/3".parse::<Shard>().is_err() && "1/0".parse::<Shard>().is_err() && "x".parse::<Shard>().is_err());
}

#[test]
fn merge_of_shards_equals_a_single_run_and_reports_missing_and_foreign_shards() {
    let s = twelve_speeds("merge");
    let d = tmp();
    let single = run_study(&s, &d.path().join("single"), &opts(2), &mut Silent).unwrap();
    let n = 3;
    let shard_dirs: Vec<PathBuf> = (0..n).map(|k| d.path().join(format!("shard-{k}"))).collect();
    for (k, dir) in shard_dirs.iter().enumerate() {
        let o = RunOptions { shard: Some(Shard { k: k as u64, n }), ..opts(1) };
        run_study(&s, dir, &o, &mut Silent).unwrap();
    }
    let m = merge(&shard_dirs, &d.path().join("merged")).unwrap();
    assert_eq!(m.total, 12);
    assert_same_table(&read(&m.table), &read(&single.table));

    // A missing shard: the error names it (and only shards that hold runs are named).
    let missing_k = (0..n).rev().find(|&k| !Shard { k, n }.select(&s).is_empty()).unwrap();
    let given: Vec<PathBuf> =
        shard_dirs.iter().enumerate().filter(|(k, _)| *k as u64 != missing_k).map(|(_, d)| d.clone()).collect();
    let e = merge(&given, &d.path().join("m2")).unwrap_err().to_string();
    assert!(e.contains("missing") && e.contains(&format!("shard {missing_k}/{n} (no directory given)")), "{e}");
    // A shard of another study.
    let other = twelve_speeds("other");
    let od = d.path().join("other-0");
    run_study(&other, &od, &RunOptions { shard: Some(Shard { k: 0, n }), ..opts(1) }, &mut Silent).unwrap();
    let e = merge(&[shard_dirs[1].clone(), od], &d.path().join("m3")).unwrap_err().to_string();
    assert!(e.contains("only outputs of the same study can be merged"), "{e}");
    // The same shard twice.
    let e = merge(&[shard_dirs[0].clone(), shard_dirs[0].clone()], &d.path().join("m4")).unwrap_err().to_string();
    assert!(e.contains("appear in both"), "{e}");
}

fn json_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            json_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "json") && !p.to_string_lossy().ends_with(".schema.json") {
            out.push(p);
        }
    }
}

/// Studies with at most this many runs are run in full by the test.
const SMALL: usize = 4;

#[test]
fn every_shipped_study_parses_validates_and_expands_and_the_small_ones_run() {
    let root = crate::cli_harness::repo().join("studies");
    let mut files = Vec::new();
    json_files(&root, &mut files);
    files.sort();
    let mut studies = 0;
    for f in &files {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        if v.get("model").is_none() {
            let m = ModelParams::from_json_value(&v).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            m.validate().unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            continue;
        }
        studies += 1;
        let s = Study::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(!s.runs.is_empty());
        let invalid = s.invalid_runs();
        assert!(invalid.is_empty(), "{}: {invalid:?}", f.display());
        if s.runs.len() <= SMALL {
            let d = tmp();
            let sum = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
            assert_eq!((sum.ok, sum.failed), (s.runs.len(), 0), "{}", f.display());
        }
    }
    assert!(studies >= 4, "the shipped studies: figures 6-7 (panel, continuous), pad stiffness, pad spacing");
    let fig = Study::load(&root.join("seed-report/figures-6-7.json")).unwrap();
    assert_eq!(fig.runs.len(), 141);
    let speeds: Vec<f64> = fig.runs.iter().map(|r| r.values[0].as_f64().unwrap()).collect();
    assert_eq!(speeds, (10..=150).map(f64::from).collect::<Vec<_>>());
}

/// A parameter's column has the type of its values: booleans a Boolean column, whole numbers
/// an Int64 one, numbers with a fraction a Float64 one, each with the values of the runs in
/// expansion order.
#[test]
fn parameter_columns_have_the_type_of_their_values() {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, Int64Type};
    use arrow_schema::DataType;
    let s = study(
        "types",
        json!({"grid": [
            {"parameter": "solver.convective_terms", "values": [true, false]},
            {"parameter": "track.mesh.elements_per_pad_spacing", "values": [2, 3]},
            {"parameter": "train.speed", "values": [40.0, 42.5]}
        ]}),
    );
    let d = tmp();
    let sum = run_study(&s, d.path(), &opts(2), &mut Silent).unwrap();
    assert_eq!(sum.ok, 8);
    let t = read(&sum.table);
    let col = |n: &str| t.column(t.schema().index_of(n).unwrap()).clone();
    let want = |k: usize| s.runs.iter().map(move |r| r.values[k].clone()).collect::<Vec<_>>();
    let conv = col("solver.convective_terms");
    assert_eq!(conv.data_type(), &DataType::Boolean);
    let got: Vec<Value> = conv.as_boolean().iter().map(|v| json!(v.unwrap())).collect();
    assert_eq!(got, want(0));
    let el = col("track.mesh.elements_per_pad_spacing");
    assert_eq!(el.data_type(), &DataType::Int64);
    let got: Vec<Value> = el.as_primitive::<Int64Type>().iter().map(|v| json!(v.unwrap())).collect();
    assert_eq!(got, want(1));
    let v = col("train.speed");
    assert_eq!(v.data_type(), &DataType::Float64);
    let got: Vec<Value> = v.as_primitive::<Float64Type>().iter().map(|v| json!(v.unwrap())).collect();
    assert_eq!(got, want(2));
}

/// A study's `outputs` keep the result columns it names (a `*` matching any characters) and
/// always `steps` and `dt_s`, beside the run columns and the swept parameters; the other
/// result columns are left out, and what is kept equals the table of the same study without
/// `outputs`.
#[test]
fn outputs_keep_the_named_result_columns_and_always_steps_and_dt() {
    let spec = |outputs: Option<Value>| {
        let mut v = json!({"name": "outs", "model": short_model(),
                           "sweep": {"parameter": "train.speed", "values": [40.0, 50.0]}});
        if let Some(o) = outputs {
            v["outputs"] = o;
        }
        Study::from_spec(serde_json::from_value::<StudySpec>(v).unwrap(), &short_model()).unwrap()
    };
    let (all, some) = (spec(None), spec(Some(json!(["impact_factor", "wheel_0.contact_force_*"]))));
    let (da, ds) = (tmp(), tmp());
    let ta = read(&run_study(&all, da.path(), &opts(1), &mut Silent).unwrap().table);
    let ts = read(&run_study(&some, ds.path(), &opts(1), &mut Silent).unwrap().table);
    let names = |t: &RecordBatch| t.schema().fields().iter().map(|f| f.name().clone()).collect::<Vec<_>>();
    let (na, ns) = (names(&ta), names(&ts));
    for n in ["run_id", "status", "train.speed", "steps", "dt_s", "impact_factor", "wall_time_s"] {
        assert!(ns.iter().any(|c| c == n), "{n} missing from {ns:?}");
    }
    assert!(ns.iter().any(|c| c.starts_with("wheel_0.contact_force_")), "no wheel_0.contact_force_* in {ns:?}");
    for n in ["contact_force_max_n", "rail_deflection_max_m", "pad_force_max_n"] {
        assert!(na.iter().any(|c| c == n) && !ns.iter().any(|c| c == n), "{n}: kept by outputs, or absent without");
    }
    assert!(ns.len() < na.len());
    for n in ns.iter().filter(|n| *n != "wall_time_s") {
        let (x, y) = (ts.column_by_name(n).unwrap(), ta.column_by_name(n).unwrap());
        assert_eq!(x.to_data(), y.to_data(), "column {n} differs from the study without outputs");
    }
}

/// Every column but the wall time equal, the floats bit for bit (nulls in the same rows).
fn assert_same_bits(a: &RecordBatch, b: &RecordBatch) {
    assert_eq!(a.schema().fields(), b.schema().fields(), "schemas differ");
    for (i, f) in a.schema().fields().iter().enumerate() {
        if f.name() == "wall_time_s" {
            continue;
        }
        let (x, y) = (a.column(i), b.column(i));
        match x.as_any().downcast_ref::<arrow_array::Float64Array>() {
            Some(xf) => {
                let yf = y.as_any().downcast_ref::<arrow_array::Float64Array>().expect("both f64");
                let bits = |c: &arrow_array::Float64Array| {
                    (0..c.len()).map(|r| (!c.is_null(r)).then(|| c.value(r).to_bits())).collect::<Vec<_>>()
                };
                assert_eq!(bits(xf), bits(yf), "column {} differs", f.name());
            }
            None => assert_eq!(x.to_data(), y.to_data(), "column {} differs", f.name()),
        }
    }
}

/// A row does not depend on the group its run was stepped in. Speeds 40 and 41 m/s share an
/// automatic time step on this track (its pad-passing term 0.6 m/(80·V) rounds down to
/// 2^(−199/16) s for both), 54, 55 and 56 m/s another (2^(−206/16) s): with two sprung masses
/// that is two track operators of four and six runs, and five runs that fail validation (a
/// negative sprung mass). Groups of one (every run alone), of three and of eight, on one and
/// two threads, give the same table bit for bit.
#[test]
fn rows_are_bit_identical_whatever_the_lane_grouping() {
    let s = study(
        "lanes",
        json!({"grid": [
            {"parameter": "train.speed", "values": [40.0, 41.0, 54.0, 55.0, 56.0]},
            {"parameter": "train.vehicles[0].sprung_mass", "values": [1520.0, 2500.0, -5.0]}
        ]}),
    );
    let keys: Vec<_> = s
        .runs
        .iter()
        .filter_map(|r| r.params.validate().ok())
        .map(|m| trackdyn_solver::run::batch::operator_key(&m))
        .collect();
    let distinct: std::collections::HashSet<_> = keys.iter().collect();
    assert_eq!((keys.len(), distinct.len()), (10, 2), "two operators");
    let d = tmp();
    let with = |lanes: usize, jobs: usize| {
        let o = RunOptions { lanes: Some(lanes), ..opts(jobs) };
        let sum = run_study(&s, &d.path().join(format!("l{lanes}j{jobs}")), &o, &mut Silent).unwrap();
        assert_eq!((sum.ok, sum.failed), (10, 5));
        read(&sum.table)
    };
    let alone = with(1, 1);
    assert_same_bits(&alone, &with(3, 2));
    assert_same_bits(&alone, &with(8, 1));
    assert_same_bits(&alone, &with(8, 2));
}

/// Continuous batching in the runner: runs that enter a pool mid-way, in the slots of runs
/// that failed together, give the rows they give alone. A 6 m track under the sprung mass
/// at 120 m/s over a 5 cm cosine dip, 5 cm long, at a step of 2^(−281/16) s set in the model
/// (the automatic rule, resolving the dip's curvature jump under the rigid law, would refuse
/// the run for its step count), fails at step 4806 of its 11 292 (measured with `trackdyn
/// simulate`: the contact force passes 1000 times the static load), and a
/// 0.1 mm dip runs to the end; the probe at three places does not touch the dynamics, so the
/// three deep-dip runs fail at the same step and, with the three shallow ones, share one
/// operator. Pools of one, two, three, four and eight slots on one and two threads, and
/// pools of three at every SIMD level this CPU runs: in the narrower pools the queue's next
/// runs enter at step 4807 beside lanes under way, two or three lanes fail at once in the
/// wider ones. Every table is the same bit for bit.
#[test]
fn rows_are_bit_identical_when_runs_enter_mid_group_and_lanes_fail_together() {
    let mut model = short_model();
    model["train"]["speed"] = json!(120.0);
    model["train"]["start_position"] = json!(-1.0);
    model["solver"]["time_step"] = json!(2f64.powf(-281.0 / 16.0));
    model["track"]["irregularity"] = json!({"kind": "cosine_dip", "depth": 0.05, "length": 0.05, "centre": 2.0});
    let sweep = json!({"grid": [
        {"parameter": "track.irregularity.depth", "values": [0.05, 1e-4]},
        {"parameter": "output.probe", "values": [2.5, 3.0, 3.5]}
    ]});
    let spec: StudySpec = serde_json::from_value(json!({"name": "mid", "model": model, "sweep": sweep})).expect("spec");
    let s = Study::from_spec(spec, &model).expect("study");
    let keys: std::collections::HashSet<_> = (s.runs.iter())
        .map(|r| trackdyn_solver::run::batch::operator_key(&r.params.validate().expect("validates")))
        .collect();
    assert_eq!(keys.len(), 1, "one operator");
    let d = tmp();
    let with = |lanes: usize, jobs: usize, simd: Option<trackdyn_solver::linalg::lanes::SimdLevel>| {
        let o = RunOptions { lanes: Some(lanes), simd, ..opts(jobs) };
        let name = format!("l{lanes}j{jobs}{}", simd.map_or("", |l| l.name()));
        let sum = run_study(&s, &d.path().join(name), &o, &mut Silent).unwrap();
        let table = read(&sum.table);
        let errors = table.column_by_name("error").expect("error column");
        let errors = errors.as_any().downcast_ref::<arrow_array::StringArray>().expect("strings");
        let at_4806 =
            (0..errors.len()).filter(|&r| !errors.is_null(r) && errors.value(r).contains("step 4806 ")).count();
        assert_eq!((sum.ok, sum.failed, at_4806), (3, 3, 3), "{lanes} lanes, {jobs} jobs");
        table
    };
    let alone = with(1, 1, None);
    for (lanes, jobs) in [(2, 1), (3, 2), (4, 1), (4, 2), (8, 1), (8, 2)] {
        assert_same_bits(&alone, &with(lanes, jobs, None));
    }
    for level in trackdyn_solver::linalg::lanes::SimdLevel::available() {
        assert_same_bits(&alone, &with(3, 2, Some(level)));
    }
}
