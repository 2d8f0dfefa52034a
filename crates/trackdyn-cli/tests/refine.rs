//! End-to-end tests of refinement and the study conveniences: a refined table that does not
//! depend on the thread count, on a SIGKILL and resume in the middle of the refinement, or on
//! running the sweep as shards; `summary` (failures, seeds, stable JSON), `export --csv`,
//! `run --set`, the `--json` summaries of `run`, `merge` and `simulate`, and the Latin hypercube.
//!
//! The model is 6 m of rail on pads (a run takes milliseconds), so the file runs in seconds.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int64Type};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use serde_json::{Value, json};

mod common;
use common::{assert_same_table, read, short_model};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackdyn"))
}

/// Speeds 10..100 m/s in steps of 5 (19 runs), maxima and minima of the impact factor refined
/// to 0.05 m/s, at most 30 added runs.
fn refined_study(dir: &Path) -> PathBuf {
    let s = json!({
        "name": "refined", "model": short_model(),
        "sweep": {"parameter": "train.speed", "range": {"start": 10, "stop": 100, "step": 5}},
        "refine": {"parameter": "train.speed", "columns": ["impact_factor"], "extrema": "both",
                   "tolerance": 0.05, "max_runs": 30}
    });
    write(dir, "refined.json", &s)
}

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run trackdyn")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn col<'a>(t: &'a RecordBatch, name: &str) -> &'a ArrayRef {
    t.column(t.schema().index_of(name).unwrap_or_else(|_| panic!("no column {name}")))
}

fn rounds(t: &RecordBatch) -> Vec<i64> {
    col(t, "refine_round").as_primitive::<Int64Type>().values().to_vec()
}

#[test]
fn refined_table_is_the_same_for_any_thread_count_after_a_kill_and_from_shards() {
    let d = tempfile::tempdir().unwrap();
    let study = refined_study(d.path());
    let j1 = d.path().join("j1");
    let out = run(&["run", s(&study), "--out", s(&j1), "--jobs", "1", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let reference = read(&j1.join("runs.parquet"));
    let r = rounds(&reference);
    // The 19 sweep runs come first (round 0), then the refined ones, round after round.
    assert!(r[..19].iter().all(|&k| k == 0) && r[19..].iter().all(|&k| k > 0), "{r:?}");
    assert!(r.windows(2).all(|w| w[0] <= w[1]), "{r:?}");
    assert!(reference.num_rows() > 19 + 4 && reference.num_rows() <= 19 + 30, "{}", reference.num_rows());

    let j2 = d.path().join("j2");
    assert!(run(&["run", s(&study), "--out", s(&j2), "--jobs", "2", "-q"]).status.success());
    assert_same_table(&reference, &read(&j2.join("runs.parquet")));

    // SIGKILL once the first refinement round is in the table, then resume.
    let killed = d.path().join("killed");
    let mut child = bin()
        .args(["run", s(&study), "--out", s(&killed), "--jobs", "1", "--checkpoint-interval", "0", "-q"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let table = killed.join("runs.parquet");
    loop {
        assert!(t0.elapsed() < Duration::from_secs(120), "no refinement round appeared");
        assert!(child.try_wait().unwrap().is_none(), "the refinement ended before it could be killed");
        // runs.parquet is replaced by a rename, and removed when the next round starts: a copy
        // that opens reads whole.
        let copy = d.path().join("copy.parquet");
        if std::fs::copy(&table, &copy).is_ok() && read(&copy).num_rows() > 19 {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // The round that was running had removed the last round's table: a killed refinement
    // leaves no final-looking table (or, killed in the instant before, one of fewer rows).
    let at_kill = if table.exists() { read(&table).num_rows() } else { 0 };
    assert!(at_kill < reference.num_rows(), "killed after the refinement ended: {at_kill} rows");
    let resumed = run(&["run", s(&study), "--out", s(&killed), "--jobs", "2", "-q"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert_same_table(&reference, &read(&table));

    // The documented shard path: sweep shards, merge, then `run` on the merged directory.
    let mut dirs = Vec::new();
    for k in 0..2 {
        let dk = d.path().join(format!("s{k}"));
        let o = run(&["run", s(&study), "--shard", &format!("{k}/2"), "--out", s(&dk), "-q"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(rounds(&read(&dk.join("runs.parquet"))).iter().all(|&k| k == 0), "a shard runs no refinement");
        dirs.push(dk);
    }
    let merged = d.path().join("merged");
    assert!(run(&["merge", "-q", s(&dirs[0]), s(&dirs[1]), "--out", s(&merged)]).status.success());
    assert_eq!(read(&merged.join("runs.parquet")).num_rows(), 19);
    assert!(run(&["run", s(&study), "--out", s(&merged), "-q"]).status.success());
    assert_same_table(&reference, &read(&merged.join("runs.parquet")));
}

#[test]
fn bad_refine_blocks_are_refused_by_plan_and_run() {
    let d = tempfile::tempdir().unwrap();
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(refined_study(d.path())).unwrap()).unwrap();
    v["refine"]["columns"] = json!(["impact"]);
    let p = write(d.path(), "bad.json", &v);
    let o = d.path().join("o");
    for args in [vec!["plan", s(&p)], vec!["run", s(&p), "--out", s(&o)]] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2));
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("refine.columns[0]") && e.contains("`impact`"), "{e}");
    }
}

/// Speeds 30, 40, 50 × pad stiffness 1e8, -1 (invalid), 2e8: 9 runs, 3 failed.
fn run_with_failures(dir: &Path) -> PathBuf {
    let st = json!({
        "name": "failing", "model": short_model(),
        "sweep": {"grid": [{"parameter": "train.speed", "values": [30.0, 40.0, 50.0]},
                           {"parameter": "track.pads.stiffness", "values": [1.0e8, -1.0, 2.0e8]}]}
    });
    let p = write(dir, "failing.json", &st);
    let out = dir.join("failing");
    let o = run(&["run", s(&p), "--out", s(&out), "-q", "--json"]);
    assert_eq!(o.status.code(), Some(1), "some runs fail");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["study", "shard", "runs", "ok", "failed", "skipped", "ran", "wall_time_s", "table"]);
    assert_eq!((v["runs"].as_u64(), v["ok"].as_u64(), v["failed"].as_u64()), (Some(9), Some(6), Some(3)));
    out
}

#[test]
fn summary_counts_failures_and_says_where_the_extremes_are() {
    let d = tempfile::tempdir().unwrap();
    let out = run_with_failures(d.path());
    let args = ["summary", s(&out), "--group-by", "track.pads.stiffness", "--json"];
    let first = run(&args);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    // Stable: the same bytes twice, keys in the documented order.
    assert_eq!(first.stdout, run(&args).stdout);
    let v: Value = serde_json::from_slice(&first.stdout).unwrap();
    let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&v), ["table", "runs", "ok", "failed", "groups"]);
    assert_eq!((v["runs"].as_u64(), v["ok"].as_u64(), v["failed"].as_u64()), (Some(9), Some(6), Some(3)));
    let groups = v["groups"].as_array().unwrap();
    assert_eq!(groups.len(), 3);
    assert_eq!(keys(&groups[0]), ["group", "runs", "ok", "failed", "columns", "peaks", "seeds"]);
    // The expected extremes come from the table itself, read here with arrow.
    let t = read(&out.join("runs.parquet"));
    let stiff = col(&t, "track.pads.stiffness").as_primitive::<Float64Type>();
    let speed = col(&t, "train.speed").as_primitive::<Float64Type>();
    let impact = col(&t, "impact_factor").as_primitive::<Float64Type>();
    for g in groups {
        let k = g["group"]["track.pads.stiffness"].as_f64().unwrap();
        let rows: Vec<usize> = (0..t.num_rows()).filter(|&i| stiff.value(i) == k).collect();
        assert_eq!(g["runs"].as_u64(), Some(3));
        let c = &g["columns"]["impact_factor"];
        if k < 0.0 {
            assert_eq!((g["ok"].as_u64(), g["failed"].as_u64()), (Some(0), Some(3)));
            assert_eq!(c["n"], 0);
            assert!(c["max"].is_null());
            continue;
        }
        assert_eq!((g["ok"].as_u64(), g["failed"].as_u64()), (Some(3), Some(0)));
        let best = *rows.iter().max_by(|&&a, &&b| impact.value(a).total_cmp(&impact.value(b))).unwrap();
        let worst = *rows.iter().min_by(|&&a, &&b| impact.value(a).total_cmp(&impact.value(b))).unwrap();
        // serde_json's default float parser may land one ulp off the printed shortest form:
        // compare to 4 ulps.
        let close = |v: &Value, want: f64| {
            let got = v.as_f64().unwrap();
            assert!((got - want).abs() <= 4.0 * f64::EPSILON * want.abs(), "{got} vs {want}");
        };
        close(&c["max"]["value"], impact.value(best));
        assert_eq!(c["max"]["at"]["train.speed"].as_f64(), Some(speed.value(best)));
        close(&c["min"]["value"], impact.value(worst));
        assert_eq!(c["min"]["at"]["train.speed"].as_f64(), Some(speed.value(worst)));
        let mean = rows.iter().map(|&i| impact.value(i)).sum::<f64>() / 3.0;
        // A sum of three in another order: a few ulps of the largest term.
        let big = rows.iter().map(|&i| impact.value(i).abs()).fold(0.0, f64::max);
        assert!((c["mean"].as_f64().unwrap() - mean).abs() <= 8.0 * f64::EPSILON * big);
    }
    let text = run(&["summary", s(&out)]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("9 runs, 6 ok, 3 failed"), "{text}");
    let bad = run(&["summary", s(&out), "--group-by", "train.sped"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("`train.sped` is not a swept parameter"));
}

/// A hand-made runs.parquet: speeds 30 and 40, seeds 1..=10, impact factor = seed (speed 30)
/// and 2 × seed (speed 40); one more row at speed 30, failed.
fn seed_table(path: &Path) {
    let role = |r: &str| std::collections::HashMap::from([("trackdyn.role".to_string(), r.to_string())]);
    let mut speed = Vec::new();
    let mut seed = Vec::new();
    let mut impact = Vec::new();
    for v in [30.0, 40.0] {
        for k in 1..=10 {
            speed.push(v);
            seed.push(k as f64);
            impact.push(Some(k as f64 * if v == 30.0 { 1.0 } else { 2.0 }));
        }
    }
    speed.push(30.0);
    seed.push(11.0);
    impact.push(None);
    let n = speed.len();
    let status: Vec<&str> = (0..n).map(|i| if i + 1 == n { "failed" } else { "ok" }).collect();
    let fields = vec![
        Field::new("run_id", DataType::Utf8, false).with_metadata(role("run")),
        Field::new("status", DataType::Utf8, false).with_metadata(role("run")),
        Field::new("train.speed", DataType::Float64, true).with_metadata(role("parameter")),
        Field::new("track.irregularity.seed", DataType::Float64, true).with_metadata(role("parameter")),
        Field::new("impact_factor", DataType::Float64, true).with_metadata(role("result")),
    ];
    let cols: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from((0..n).map(|i| format!("{i:016x}")).collect::<Vec<_>>())),
        Arc::new(StringArray::from(status)),
        Arc::new(Float64Array::from(speed)),
        Arc::new(Float64Array::from(seed)),
        Arc::new(Float64Array::from(impact)),
    ];
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), cols).unwrap();
    let mut w = ArrowWriter::try_new(std::fs::File::create(path).unwrap(), schema, None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

#[test]
fn summary_over_a_swept_seed() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("seeds.parquet");
    seed_table(&p);
    let out = run(&["summary", s(&p), "--group-by", "train.speed", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let g = v["groups"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    assert_eq!((g[0]["runs"].as_u64(), g[0]["failed"].as_u64()), (Some(11), Some(1)));
    // Over seeds 1..=10 of x_k = c k: mean 5.5 c, sample std c sqrt(55/6), 95th percentile
    // (linear between order statistics) 9.55 c, max 10 c.
    for (grp, c) in g.iter().zip([1.0, 2.0]) {
        let st = &grp["seeds"][0];
        assert_eq!(st["seed"], "track.irregularity.seed");
        assert_eq!(st["n"], 10);
        let close = |k: &str, want: f64| {
            let got = st[k].as_f64().unwrap();
            assert!((got - want).abs() <= 1e-12 * want, "{k}: {got} vs {want}");
        };
        close("mean", 5.5 * c);
        close("std", c * (55.0f64 / 6.0).sqrt());
        close("p95", 9.55 * c);
        close("max", 10.0 * c);
    }
}

/// A minimal RFC 4180 reader: fields split at commas outside quotes, `""` inside quotes.
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let (mut row, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = text.chars().peekable();
    while let Some(ch) = chars.next() {
        match (ch, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => row.push(std::mem::take(&mut field)),
            ('\n', false) => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (c, _) => field.push(c),
        }
    }
    rows
}

#[test]
fn export_csv_reads_back_to_the_table() {
    let d = tempfile::tempdir().unwrap();
    let out = run_with_failures(d.path());
    let csv = d.path().join("runs.csv");
    assert!(run(&["export", s(&out), "--csv", "-o", s(&csv)]).status.success());
    let rows = parse_csv(&std::fs::read_to_string(&csv).unwrap());
    let t = read(&out.join("runs.parquet"));
    let names: Vec<String> = t.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(rows[0], names);
    assert_eq!(rows.len(), t.num_rows() + 1);
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    let impact = col(&t, "impact_factor").as_primitive::<Float64Type>();
    let error = col(&t, "error").as_string::<i32>();
    for i in 0..t.num_rows() {
        let r = &rows[i + 1];
        assert_eq!(r.len(), names.len(), "row {i}: {r:?}");
        if impact.is_null(i) {
            assert_eq!(r[at("impact_factor")], "");
            assert_eq!(r[at("error")], error.value(i), "the message, commas and all, in one cell");
        } else {
            assert_eq!(r[at("impact_factor")].parse::<f64>().unwrap(), impact.value(i), "bit-exact");
        }
    }
    // Without -o, to stdout; the format from the extension, --csv only an alias.
    assert_eq!(run(&["export", s(&out), "--csv"]).stdout, std::fs::read(&csv).unwrap());
    assert_eq!(run(&["export", s(&out)]).stdout, std::fs::read(&csv).unwrap());
    let plain = d.path().join("plain.csv");
    let o = run(&["export", s(&out), "-o", s(&plain)]);
    assert!(o.status.success());
    // The file is named on stderr with its size, as plot does (stdout stays empty).
    let said = String::from_utf8_lossy(&o.stderr);
    assert_eq!(said.trim_end(), format!("wrote {}: {} runs, {} columns", plain.display(), t.num_rows(), names.len()));
    assert!(o.stdout.is_empty());
    assert_eq!(std::fs::read(&plain).unwrap(), std::fs::read(&csv).unwrap());
    let refused = run(&["export", s(&out), "-o", s(&d.path().join("runs.xlsx"))]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("FILE.csv"));
    // `;` between cells: the same cells (the parser reads `;` as the separator), and the error
    // messages, which hold commas, stay unquoted unless they hold a `;`.
    let semi = run(&["export", s(&out), "--delimiter", ";"]).stdout;
    let semi = String::from_utf8(semi).unwrap();
    let as_commas = parse_csv(&semi.replace(',', "\u{1}").replace(';', ",")).into_iter();
    let back: Vec<Vec<String>> =
        as_commas.map(|r| r.into_iter().map(|c| c.replace(',', ";").replace('\u{1}', ",")).collect()).collect();
    assert_eq!(back, rows);
    assert!(semi.lines().next().unwrap().split(';').count() == names.len());
}

#[test]
fn run_set_merge_json_and_simulate_echo() {
    let d = tempfile::tempdir().unwrap();
    let st = json!({"name": "set", "model": short_model(),
                    "sweep": {"parameter": "train.speed", "values": [20.0, 25.0]}});
    let p = write(d.path(), "set.json", &st);
    let out = d.path().join("set");
    let o = run(&["run", s(&p), "--out", s(&out), "-q", "--set", "track.pads.damping=2e4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let resolved: Value = serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(resolved["model"]["track"]["pads"]["damping"], 2e4);
    let bad = run(&["run", s(&p), "--out", s(&d.path().join("x")), "--set", "track.pads.dampng=1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("did you mean `track.pads.damping`"));

    // simulate echoes the run id a study gives the same model, and its parameters.
    let plan: Value = serde_json::from_slice(&run(&["plan", s(&p), "--json"]).stdout).unwrap();
    let sim = run(&["simulate", s(&p), "--set", "train.speed=25"]);
    assert!(sim.status.success(), "{}", String::from_utf8_lossy(&sim.stderr));
    let sim: Value = serde_json::from_slice(&sim.stdout).unwrap();
    assert_eq!(sim["run_id"], plan["run_list"][1]["run_id"]);
    assert_eq!(sim["parameters"], json!({"train.speed": 25}));

    let shard = |k: u32| {
        let dk = d.path().join(format!("m{k}"));
        assert!(run(&["run", s(&p), "--shard", &format!("{k}/2"), "--out", s(&dk), "-q"]).status.success());
        dk
    };
    let (a, b) = (shard(0), shard(1));
    let m = run(&["merge", "-q", "--json", s(&a), s(&b), "--out", s(&d.path().join("merged"))]);
    assert!(m.status.success());
    let v: Value = serde_json::from_slice(&m.stdout).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["directories", "runs", "ok", "failed", "wall_time_s", "table"]);
    assert_eq!((v["directories"].as_u64(), v["runs"].as_u64(), v["ok"].as_u64()), (Some(2), Some(2), Some(2)));
}

#[test]
fn latin_hypercube_is_seeded_and_stratified() {
    let d = tempfile::tempdir().unwrap();
    let lhs = |seed: u64| {
        let st = json!({"name": "lhs", "model": short_model(), "sweep": {"lhs": {"num": 8, "seed": seed, "parameters": [
            {"parameter": "train.speed", "start": 20.0, "stop": 60.0},
            {"parameter": "track.pads.stiffness", "start": 5e7, "stop": 5e8, "log": true}]}}});
        let p = write(d.path(), "lhs.json", &st);
        let out = run(&["plan", s(&p), "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["run_list"].as_array().unwrap().iter().map(|r| r["values"].clone()).collect::<Vec<_>>()
    };
    let runs = lhs(42);
    assert_eq!(runs.len(), 8);
    assert_eq!(runs, lhs(42), "same seed, same runs");
    assert_ne!(runs, lhs(43));
    // Each eighth of each range (of the logarithm for the stiffness) holds exactly one run.
    let strata = |f: &dyn Fn(&Value) -> f64| {
        let mut k: Vec<usize> = runs.iter().map(|r| (f(r) * 8.0).floor() as usize).collect();
        k.sort_unstable();
        k
    };
    assert_eq!(strata(&|r| (r["train.speed"].as_f64().unwrap() - 20.0) / 40.0), (0..8).collect::<Vec<_>>());
    let log = |r: &Value| (r["track.pads.stiffness"].as_f64().unwrap() / 5e7).ln() / 10f64.ln();
    assert_eq!(strata(&log), (0..8).collect::<Vec<_>>());
}

#[test]
fn plot_peaks_draws_each_stiffness_refined_extremum_against_it() {
    let d = tempfile::tempdir().unwrap();
    let st = json!({"name": "peaks", "model": short_model(),
        "sweep": {"grid": [{"parameter": "track.pads.stiffness", "values": [1.0e8, 2.0e8, 4.0e8]},
                           {"parameter": "train.speed", "range": {"start": 10, "stop": 100, "step": 10}}]},
        "refine": {"parameter": "train.speed", "columns": ["impact_factor"], "tolerance": 0.5, "max_runs": 10, "top": 1}});
    let study = write(d.path(), "peaks.json", &st);
    let out = d.path().join("out");
    assert!(run(&["run", s(&study), "--out", s(&out), "-q"]).status.success());
    let summary: Value = serde_json::from_slice(&run(&["summary", s(&out), "--json"]).stdout).unwrap();
    let peaks = summary["groups"][0]["peaks"].as_array().unwrap();
    let stiffnesses: std::collections::BTreeSet<String> =
        peaks.iter().map(|p| p["at"]["track.pads.stiffness"].to_string()).collect();
    assert_eq!(stiffnesses.len(), 3, "one located maximum per stiffness: {peaks:?}");
    let svg = d.path().join("peaks.svg");
    let o = run(&["plot", s(&out), "--peaks", "--x", "track.pads.stiffness", "-o", s(&svg)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    // Two panels, one line each (location, height), a point per stiffness.
    let lines: Vec<usize> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .map(|n| n.attribute("points").unwrap_or_default().split_whitespace().count())
        .collect();
    assert_eq!(lines, [3, 3]);
    let texts: Vec<String> =
        doc.descendants().filter(|n| n.is_text()).filter_map(|n| n.text()).map(str::to_string).collect();
    let has = |t: &str| texts.iter().any(|x| x.trim() == t);
    assert!(has("Train speed of the extremum [m/s]") && has("Height of the extremum [–]"), "{texts:?}");
    assert!(has("Pad stiffness [N/m]"), "{texts:?}");
    // The refined parameter itself is not an x axis for its own peaks.
    let o = run(&["plot", s(&out), "--peaks", "--x", "train.speed", "-o", s(&svg)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the refined parameter"));
}
