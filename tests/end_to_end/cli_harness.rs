//! Running the `trackdyn` binary from the workspace-level tests, and the corpus cases of
//! `tests/corpus/*.json`.
//!
//! The binary belongs to another package, so Cargo does not hand its path to these tests: the
//! one in the target directory of this build profile is used when it is newer than every
//! source file of the crates (`cargo test --workspace` builds it), and built here with
//! `cargo build -p trackdyn-cli` otherwise.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use serde_json::Value;

/// The `trackdyn` binary of this build profile, built on first use.
pub fn trackdyn() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable");
        // target/<profile>/deps/<test> -> target/<profile>
        let profile_dir = exe.parent().and_then(Path::parent).expect("target directory").to_path_buf();
        let bin = profile_dir.join(format!("trackdyn{}", std::env::consts::EXE_SUFFIX));
        let built = std::fs::metadata(&bin).and_then(|m| m.modified()).ok();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        if built.is_some_and(|b| newest(&root.join("crates")).is_none_or(|s| s <= b)) {
            return bin;
        }
        let mut build = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        build.args(["build", "--quiet", "-p", "trackdyn-cli", "--bin", "trackdyn"]);
        if profile_dir.file_name().is_some_and(|n| n == "release") {
            build.arg("--release");
        }
        let status = build.current_dir(env!("CARGO_MANIFEST_DIR")).status().expect("cargo build");
        assert!(status.success(), "building the trackdyn binary failed");
        bin
    })
}

/// The newest modification time of the Rust sources and manifests under `dir`.
fn newest(dir: &Path) -> Option<std::time::SystemTime> {
    let mut best = None;
    for e in std::fs::read_dir(dir).ok()?.filter_map(Result::ok) {
        let p = e.path();
        let t = if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "target") { None } else { newest(&p) }
        } else if p.extension().is_some_and(|x| x == "rs" || x == "toml") {
            e.metadata().and_then(|m| m.modified()).ok()
        } else {
            None
        };
        best = best.max(t);
    }
    best
}

/// The outcome of one command.
pub struct Ran {
    /// Exit status (128 + signal number when killed by a signal).
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Run `trackdyn args` in `cwd`; a run longer than `limit` is killed and fails the test.
pub fn run(args: &[String], cwd: &Path, limit: Duration) -> Ran {
    let mut child = Command::new(trackdyn())
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start trackdyn");
    let t0 = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            panic!("`trackdyn {}` hangs: still running after {limit:?}", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out: Output = child.wait_with_output().expect("output");
    Ran { code: exit_code(&out.status), stdout: lossy(&out.stdout), stderr: lossy(&out.stderr) }
}

fn lossy(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The exit status as a shell reports it: the code, or 128 + the signal that ended it.
pub fn exit_code(s: &std::process::ExitStatus) -> i32 {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = s.signal() {
            return 128 + sig;
        }
    }
    s.code().unwrap_or(-1)
}

/// `tests/corpus/`.
pub fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus")
}

fn strings(v: &Value, key: &str) -> Vec<String> {
    v.get(key).and_then(Value::as_array).into_iter().flatten().filter_map(Value::as_str).map(str::to_string).collect()
}

/// Run every case of `tests/corpus/FILE` and return the failures (empty when all pass).
pub fn check_corpus(file: &str) -> (usize, Vec<String>) {
    let path = corpus_dir().join(file);
    let text = std::fs::read_to_string(&path).expect("corpus file");
    let doc: Value = serde_json::from_str(&text).expect("corpus JSON");
    let cases = doc["cases"].as_array().expect("cases");
    let inputs = corpus_dir().join("inputs");
    let mut failures = Vec::new();
    for case in cases {
        let name = format!("[{}] {}", case["item"].as_str().unwrap_or("?"), case["name"].as_str().unwrap_or("?"));
        let tmp = tempfile::tempdir().expect("tempdir");
        let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("../studies");
        let fill = |a: &str| {
            a.replace("{corpus}", &inputs.display().to_string())
                .replace("{tmp}", &tmp.path().display().to_string())
                .replace("{studies}", &studies.display().to_string())
        };
        let args: Vec<String> = strings(case, "args").iter().map(|a| fill(a)).collect();
        let r = run(&args, tmp.path(), Duration::from_secs(60));
        let mut wrong = Vec::new();
        if r.code == 101 || r.code == 134 || r.stderr.contains("panicked") {
            wrong.push(format!("crashed (exit {})", r.code));
        }
        if let Some(code) = case["code"].as_i64()
            && i64::from(r.code) != code
        {
            wrong.push(format!("exit {} instead of {code}", r.code));
        }
        for f in strings(case, "stderr") {
            if !r.stderr.contains(&fill(&f)) {
                wrong.push(format!("stderr lacks `{f}`"));
            }
        }
        for f in strings(case, "not_stderr") {
            if r.stderr.contains(&f) {
                wrong.push(format!("stderr has `{f}`"));
            }
        }
        for f in strings(case, "once") {
            let n = r.stderr.matches(&f).count();
            if n != 1 {
                wrong.push(format!("`{f}` appears {n} times"));
            }
        }
        if case["creates_nothing"].as_bool() == Some(true) {
            let left: Vec<String> = std::fs::read_dir(tmp.path())
                .expect("read tmp")
                .filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            if !left.is_empty() {
                wrong.push(format!("created {left:?}"));
            }
        }
        if !wrong.is_empty() {
            failures.push(format!("{name}: {}\n    args: {args:?}\n    stderr: {}", wrong.join("; "), r.stderr.trim()));
        }
    }
    (cases.len(), failures)
}
