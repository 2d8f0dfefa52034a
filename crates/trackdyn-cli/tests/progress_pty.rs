//! The progress bar as a terminal shows it: `trackdyn run` under a pseudo-terminal of 80
//! columns (`script` from util-linux gives the child one; `stty` sets its width), resuming a
//! sweep and adding `refine` rounds. Every frame the bar draws must fit the 80 columns (a line
//! that wraps leaves a trail of half-lines on the screen), carry the round of the batch it
//! counts and say once, not cumulatively, what an earlier invocation did.

#![allow(clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{Value, json};

mod common;
use common::short_model;

/// A study name long enough that the label cannot fit beside the counts at 80 columns.
const NAME: &str = "a-study-name-long-enough-to-need-cutting-on-an-eighty-column-terminal";

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p
}

/// The text of a terminal stream's frames: escape sequences removed, split at carriage returns
/// and line feeds.
fn frames(raw: &str) -> Vec<String> {
    let mut out = String::new();
    let mut chars = raw.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\x1b' {
            // CSI: ESC [ parameters, then one final byte in @..~.
            if chars.peek() == Some(&'[') {
                chars.next();
                for d in chars.by_ref() {
                    if ('@'..='~').contains(&d) {
                        break;
                    }
                }
            }
            continue;
        }
        out.push(c);
    }
    out.split(['\r', '\n']).filter(|l| !l.trim().is_empty()).map(str::to_string).collect()
}

#[test]
fn the_bar_fits_80_columns_and_names_the_refine_round() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: `script` (util-linux) is not installed, so no pseudo-terminal can be opened");
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let mut model = short_model();
    // Runs of some tens of milliseconds, so that the bar draws during each batch.
    model["track"]["length"] = json!(30.0);
    let sweep = json!({"parameter": "train.speed", "range": {"start": 10, "stop": 100, "step": 10}});
    let first = write(d.path(), "sweep.json", &json!({"name": NAME, "model": model, "sweep": sweep}));
    let refine = json!({"parameter": "train.speed", "columns": ["impact_factor"], "tolerance": 0.5, "max_runs": 8});
    let second =
        write(d.path(), "refined.json", &json!({"name": NAME, "model": model, "sweep": sweep, "refine": refine}));
    let out = d.path().join("out");
    let bin = env!("CARGO_BIN_EXE_trackdyn");
    let ok = Command::new(bin).args(["run", "-q", "--jobs", "1", "--out"]).arg(&out).arg(&first).status().unwrap();
    assert!(ok.success());
    // The resumed run, with its refinement, on an 80-column terminal.
    let inner = format!(
        "stty cols 80 rows 24; exec '{bin}' run --jobs 1 --checkpoint-interval 0 --out '{}' '{}'",
        out.display(),
        second.display()
    );
    let r = Command::new("script").args(["-qefc", &inner, "/dev/null"]).env("TERM", "xterm").output().unwrap();
    let raw = String::from_utf8_lossy(&r.stdout);
    assert!(r.status.success(), "{raw}\n{}", String::from_utf8_lossy(&r.stderr));
    let frames = frames(&raw);
    let bars: Vec<&String> = frames.iter().filter(|f| f.contains(" ETA ")).collect();
    assert!(bars.iter().any(|f| f.contains("refine round 1:")), "no frame of round 1 in {frames:#?}");
    for f in &bars {
        assert!(f.chars().count() <= 80, "a line wider than the terminal ({} columns): {f:?}", f.chars().count());
        assert!(f.matches("done before").count() <= 1 && f.matches("refine round").count() <= 1, "{f:?}");
    }
    // The counts are never the part that is cut.
    assert!(bars.iter().all(|f| f.contains(" runs, ") && f.contains(" failed ETA ")), "{bars:#?}");
}
