//! End-to-end tests of what users type and read: `--version` with the commit, shell
//! completions, TOML study and model files, `"$schema"` in model files, the JSON Schemas
//! against the tool (every invalid corpus file is refused by both), the table's names, units
//! map and provenance, the plain progress line, and the README's reading snippets run as they
//! stand.
//!
//! The Python checks (the `jsonschema` package; DuckDB, pandas, polars) run with the
//! interpreter `TRACKDYN_PYTHON` (default `python3`). Where it or the packages are missing they
//! are skipped with the reason on stderr, unless `TRACKDYN_REQUIRE_PYTHON` is set, as
//! scripts/check.sh does after installing them.
// A skipped check says why on stderr.
#![allow(clippy::print_stderr)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::json;

mod common;
use common::short_model;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackdyn"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ux-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// The Python interpreter with `modules`, or `None` (with the reason printed) to skip.
fn python(modules: &str) -> Option<String> {
    let py = std::env::var("TRACKDYN_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let ok = Command::new(&py).args(["-c", &format!("import {modules}")]).output().is_ok_and(|o| o.status.success());
    if ok {
        return Some(py);
    }
    let why = format!("`{py} -c 'import {modules}'` fails: pip install {}", modules.replace(',', ""));
    assert!(std::env::var_os("TRACKDYN_REQUIRE_PYTHON").is_none(), "TRACKDYN_REQUIRE_PYTHON is set but {why}");
    eprintln!("skipped: {why}");
    None
}

#[test]
fn version_names_the_commit_of_a_checkout() {
    let o = bin().arg("--version").output().unwrap();
    let (out, _) = text(&o);
    assert!(o.status.success() && out.starts_with(&format!("trackdyn {}", env!("CARGO_PKG_VERSION"))), "{out}");
    let head = Command::new("git").arg("-C").arg(repo()).args(["rev-parse", "HEAD"]).output();
    match head {
        Ok(h) if h.status.success() => {
            let commit = String::from_utf8_lossy(&h.stdout).trim().to_string();
            assert!(out.contains(&format!("(commit {commit})")), "{out} lacks the checkout's commit {commit}");
        }
        _ => eprintln!("skipped the commit check: not a git checkout"),
    }
}

#[test]
fn completions_for_each_shell_name_the_subcommands() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = bin().args(["completions", shell]).output().unwrap();
        let (out, err) = text(&o);
        assert!(o.status.success(), "{shell}: {err}");
        for word in ["trackdyn", "plot-history", "merge", "units"] {
            assert!(out.contains(word), "{shell} completion lacks {word}");
        }
    }
    let o = bin().args(["completions", "tcsh"]).output().unwrap();
    assert!(!o.status.success() && text(&o).1.contains("possible values"), "{}", text(&o).1);
}

#[test]
fn toml_study_and_model_plan_the_same_runs_as_json() {
    let d = scratch("toml");
    let model = short_model();
    std::fs::write(d.join("model.json"), model.to_string()).unwrap();
    let json_study = json!({"name": "t", "model": "model.json",
        "sweep": {"parameter": "train.speed", "values": [30.0, 37.0]}});
    std::fs::write(d.join("study.json"), json_study.to_string()).unwrap();
    std::fs::write(
        d.join("model.toml"),
        r#"[track]
length = 6.0
rail = { bending_stiffness = 1.26e7, mass_per_length = 60.0 }
pads = { stiffness = 1.177e8, spacing = 0.6 }

[train]
speed = 40.0

[[train.vehicles]]
type = "sprung_mass"
load = 99939.375
sprung_mass = 1520.0
stiffness = 1.18e6
damping = 3.92e4
wheel_mass = 1780.0
"#,
    )
    .unwrap();
    std::fs::write(
        d.join("study.toml"),
        "name = \"t\"\nmodel = \"model.toml\"\n\n[sweep]\nparameter = \"train.speed\"\nvalues = [30.0, 37.0]\n",
    )
    .unwrap();
    let plan = |f: &str| {
        let o = bin().arg("plan").arg(d.join(f)).output().unwrap();
        assert!(o.status.success(), "{f}: {}", text(&o).1);
        text(&o).0
    };
    // Same model, same sweep: same run ids, whatever the syntax.
    assert_eq!(plan("study.toml"), plan("study.json"));

    std::fs::write(d.join("bad.toml"), "name = \"t\"\nmodel = model.toml\n").unwrap();
    let o = bin().arg("plan").arg(d.join("bad.toml")).output().unwrap();
    let err = text(&o).1;
    assert!(!o.status.success() && err.contains("invalid TOML at line 2 column 9"), "{err}");
    std::fs::write(d.join("x.yaml"), "name: t\n").unwrap();
    let err = text(&bin().arg("plan").arg(d.join("x.yaml")).output().unwrap()).1;
    assert!(err.contains("JSON (.json) or TOML (.toml)"), "{err}");
}

#[test]
fn model_files_accept_a_schema_key() {
    let d = scratch("schema_key");
    let mut m = short_model();
    m["$schema"] = json!("../model.schema.json");
    std::fs::write(d.join("m.json"), m.to_string()).unwrap();
    let o = bin().arg("resonance").arg(d.join("m.json")).output().unwrap();
    assert!(o.status.success(), "{}", text(&o).1);
    let o = bin().args(["schema", "--model"]).output().unwrap();
    let committed = std::fs::read_to_string(repo().join("studies/model.schema.json")).unwrap();
    assert_eq!(text(&o).0, committed, "studies/model.schema.json is what `trackdyn schema --model` prints");
}

#[test]
fn the_schemas_reject_what_the_tool_rejects() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/schema-invalid");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&corpus).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    // The tool refuses each of them before any run: exit 2 for a file it cannot read as a
    // study or model, 1 from `plan` for a study whose runs do not validate.
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let o = if name.ends_with(".model.json") {
            bin().arg("resonance").arg(f).output().unwrap()
        } else {
            bin().arg("plan").arg(f).output().unwrap()
        };
        assert!(!o.status.success(), "{name} is accepted by trackdyn: {}", text(&o).0);
    }
    // And so does the schema, while every shipped file validates (scripts/check_schemas.py).
    let Some(py) = python("jsonschema") else { return };
    let o = Command::new(py).arg(repo().join("scripts/check_schemas.py")).arg(repo()).arg(&corpus).output().unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert_eq!(out.lines().filter(|l| l.contains("invalid")).count(), files.len(), "{out}");
}

/// The key-value metadata of a Parquet file.
fn kv(path: &Path) -> HashMap<String, String> {
    let b = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap()).unwrap();
    let kv = b.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    kv.into_iter().map(|e| (e.key, e.value.unwrap_or_default())).collect()
}

#[test]
fn runs_table_names_units_map_provenance_and_readme_snippets() {
    let d = scratch("readme");
    let study = json!({"name": "readme", "model": short_model(),
        "sweep": {"parameter": "train.speed", "values": [30.0, 37.0, 45.0]}});
    std::fs::write(d.join("study.json"), study.to_string()).unwrap();
    let out = d.join("results/fig67");
    // Not a terminal and TERM=dumb: the plain progress line, not silence.
    let o = bin().arg("run").arg(d.join("study.json")).arg("--out").arg(&out).env("TERM", "dumb").output().unwrap();
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.lines().next() == Some("readme: 3 runs"), "{err}");

    let table = out.join("runs.parquet");
    let meta = kv(&table);
    assert_eq!(meta["trackdyn.format"], "3");
    let units: serde_json::Value = serde_json::from_str(&meta["trackdyn.units"]).unwrap();
    assert_eq!(units["train.speed"], "m/s");
    assert_eq!(units["wheel_0.contact_force_max_n"], "N");
    assert_eq!(units["impact_factor"], "1");
    assert!(meta["trackdyn.command_line"].contains(" run ") && meta.contains_key("trackdyn.host"), "{meta:?}");

    // The peak speed, read here with arrow, independently of the snippets.
    let f = std::fs::File::open(&table).unwrap();
    let batch = ParquetRecordBatchReaderBuilder::try_new(f).unwrap().build().unwrap().next().unwrap().unwrap();
    let col = |n: &str| batch.column(batch.schema().index_of(n).unwrap()).as_primitive::<Float64Type>().clone();
    let (speed, impact) = (col("train.speed"), col("impact_factor"));
    let peak = (0..batch.num_rows()).max_by(|&a, &b| impact.value(a).total_cmp(&impact.value(b))).unwrap();
    let peak_speed = format!("{:.1}", speed.value(peak));

    let Some(py) = python("duckdb, pandas, polars, pyarrow") else { return };
    let o = Command::new(py)
        .arg(repo().join("scripts/check_readme_snippets.py"))
        .arg(repo().join("README.md"))
        .arg(&d)
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let snippets: Vec<&str> = out.split("--- snippet ").skip(1).collect();
    assert_eq!(snippets.len(), 3, "{out}");
    for s in snippets {
        assert!(s.contains(&peak_speed), "a README snippet does not print the peak speed {peak_speed}:\n{s}");
    }
    assert!(
        out.contains("│ N ") || out.contains("| N ") || out.lines().any(|l| l.trim_matches(['│', '|', ' ']) == "N"),
        "units map: {out}"
    );
}
