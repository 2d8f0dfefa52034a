//! The corpus of bad inputs (`tests/corpus/cases.json`, files in `tests/corpus/inputs/`) run
//! through the `trackdyn` binary, and the command-line cases that need a setup of their own:
//! output confined to what is given (nothing created in a refused directory), a dangling
//! `--out` link, a symbolic link to a study, an OS error printed once, Ctrl-C and SIGTERM
//! during a batch, and SIGKILLs in the first milliseconds of a new output directory.
//!
//! Every case must end with a clear message and a normal exit status: never a panic (101),
//! an abort (134) or a hang.

#[path = "cli_harness.rs"]
mod cli_harness;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cli_harness::{Ran, check_corpus, corpus_dir, exit_code, run, trackdyn};

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn p(path: &Path) -> String {
    path.display().to_string()
}

const LIMIT: Duration = Duration::from_secs(60);

#[test]
fn every_corpus_case_fails_cleanly_with_its_message() {
    let (n, failures) = check_corpus("cases.json");
    assert!(n >= 40, "the corpus holds the cases of the hardening issue and more: {n}");
    assert!(failures.is_empty(), "{} of {n} corpus cases failed:\n{}", failures.len(), failures.join("\n"));
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into())
        .collect();
    v.sort();
    v
}

#[test]
fn a_refused_out_directory_is_left_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let foreign = tmp.path().join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let study = p(&corpus_dir().join("inputs/bom-study.json"));
    let r = run(&args(&["run", &study, "--out", &p(&foreign)]), tmp.path(), LIMIT);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("is not empty and is not a trackdyn output directory"), "{}", r.stderr);
    assert_eq!(entries(&foreign), ["notes.txt"], "no .lock, no parts/ in a refused directory");
    // A directory of another study is refused the same way, and keeps its files as they were.
    let other = tmp.path().join("other");
    let cyc = corpus_dir().join("inputs/negative-speed.json");
    let r = run(&args(&["run", &p(&cyc), "--out", &p(&other), "--quiet"]), tmp.path(), LIMIT);
    assert_eq!(r.code, 1, "a failed run is a row: {}", r.stderr);
    let before = entries(&other);
    let r = run(&args(&["run", &study, "--out", &p(&other)]), tmp.path(), LIMIT);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("holds the results of study `negative-speed`, not `bom`"), "{}", r.stderr);
    assert_eq!(entries(&other), before);
}

#[cfg(unix)]
#[test]
fn a_dangling_out_link_is_named_and_a_linked_study_finds_its_model_beside_the_target() {
    let tmp = tempfile::tempdir().unwrap();
    let link = tmp.path().join("out");
    std::os::unix::fs::symlink(tmp.path().join("nowhere"), &link).unwrap();
    let study = p(&corpus_dir().join("inputs/bom-study.json"));
    let r = run(&args(&["run", &study, "--out", &p(&link)]), tmp.path(), LIMIT);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("is a symbolic link to") && r.stderr.contains("which does not exist"), "{}", r.stderr);
    assert!(!r.stderr.contains("File exists"), "{}", r.stderr);
    // The study refers to `model.json`: found beside the link's target, not beside the link.
    let linked = tmp.path().join("linked-study.json");
    std::os::unix::fs::symlink(corpus_dir().join("inputs/bom-study.json"), &linked).unwrap();
    let r = run(&args(&["plan", &p(&linked)]), tmp.path(), LIMIT);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("study `bom`") && r.stdout.contains("2 runs"), "{}", r.stdout);
}

#[test]
fn an_os_error_is_printed_once() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let study = p(&corpus_dir().join("inputs/bom-study.json"));
    let r = run(&args(&["run", &study, "--out", &p(&file.join("sub"))]), tmp.path(), LIMIT);
    assert_eq!(r.code, 2);
    assert_eq!(r.stderr.matches("os error").count(), 1, "{}", r.stderr);
}

/// A study of `n` runs of the corpus model, each some tenths of a second.
fn write_slow_study(dir: &Path, n: usize) -> String {
    let model = std::fs::read_to_string(corpus_dir().join("inputs/model.json")).unwrap();
    let study = format!(
        r#"{{"name": "slow", "model": {model}, "sweep": {{"grid": [
            {{"parameter": "track.length", "values": [24.0]}},
            {{"parameter": "train.speed", "linspace": {{"start": 20, "stop": 40, "num": {n}}}}}]}}}}"#
    );
    let path = dir.join("slow.json");
    std::fs::write(&path, study).unwrap();
    p(&path)
}

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill").args([&format!("-{sig}"), &pid.to_string()]).status().unwrap().success();
    assert!(ok, "kill -{sig}");
}

/// Runs of the interrupted batch: 10–100 ms each depending on the machine's load, so that the
/// signal at 0.7 s comes mid-batch on a quiet machine too (40 runs were all done by 1.5 s there,
/// and the batch then ended with 0 before the signal came).
const RUNS: usize = 200;

/// Start a batch, signal it after `after`, and return how it ended.
fn interrupted_run(sig: &str, after: Duration) -> (Ran, tempfile::TempDir, String) {
    let tmp = tempfile::tempdir().unwrap();
    let study = write_slow_study(tmp.path(), RUNS);
    let out = p(&tmp.path().join("out"));
    let child = Command::new(trackdyn())
        .args(["run", &study, "--out", &out, "--jobs", "1", "--checkpoint-interval", "1e300", "--quiet"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    signal(child.id(), sig);
    let t0 = Instant::now();
    let o = child.wait_with_output().unwrap();
    assert!(t0.elapsed() < LIMIT, "the batch took {:?} to stop", t0.elapsed());
    let r = Ran {
        code: exit_code(&o.status),
        stdout: String::from_utf8_lossy(&o.stdout).into(),
        stderr: String::from_utf8_lossy(&o.stderr).into(),
    };
    (r, tmp, study)
}

#[cfg(unix)]
#[test]
fn ctrl_c_and_sigterm_keep_the_finished_runs_and_say_how_to_resume() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let (r, tmp, study) = interrupted_run(sig, Duration::from_millis(700));
        assert_eq!(r.code, code, "SIG{sig}: {}", r.stderr);
        assert!(r.stderr.contains("resume with `trackdyn run"), "{}", r.stderr);
        // "interrupted: N of RUNS runs are checkpointed": those N are skipped by the resume.
        let done: usize = r
            .stderr
            .split("interrupted: ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no count in {}", r.stderr));
        assert!(!tmp.path().join("out/runs.parquet").exists(), "an interrupted batch writes no final table");
        let out = p(&tmp.path().join("out"));
        let again = run(&args(&["run", &study, "--out", &out]), tmp.path(), LIMIT);
        assert_eq!(again.code, 0, "{}", again.stderr);
        assert!(again.stderr.contains(&format!("({done} already done, {} run now)", RUNS - done)), "{}", again.stderr);
    }
}

#[test]
fn a_sigkill_in_the_first_milliseconds_leaves_a_directory_that_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = p(&corpus_dir().join("inputs/bom-study.json"));
    for i in 0..24u64 {
        let out = p(&tmp.path().join(format!("out-{i}")));
        let mut child = Command::new(trackdyn())
            .args(["run", &study, "--out", &out, "--quiet"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Spread the kills over the start: process start-up, directory creation, manifest.
        std::thread::sleep(Duration::from_micros(500 * i));
        let _ = child.kill();
        let _ = child.wait();
        let r = run(&args(&["run", &study, "--out", &out, "--quiet"]), tmp.path(), LIMIT);
        assert_eq!(r.code, 0, "kill after {} us: {}", 500 * i, r.stderr);
    }
}
