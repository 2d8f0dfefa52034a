//! Records the git commit the crate is built from as `TRACKDYN_GIT_COMMIT` (empty when it is
//! not built from a git checkout of this repository, e.g. from a source tarball). An
//! environment variable of the same name, set at build time, takes precedence: packagers who
//! build from a tarball can still stamp the commit.

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git").arg("-C").arg(root).args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    Some(String::from_utf8(out.stdout).ok()?.trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=TRACKDYN_GIT_COMMIT");
    if let Ok(c) = std::env::var("TRACKDYN_GIT_COMMIT") {
        println!("cargo:rustc-env=TRACKDYN_GIT_COMMIT={c}");
        return;
    }
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest.join("../..");
    // Only this repository's own checkout counts: a tarball unpacked inside some other git
    // repository must not pick up that repository's commit.
    let top = git(&root, &["rev-parse", "--show-toplevel"]).map(PathBuf::from);
    let ours = match (top.and_then(|t| t.canonicalize().ok()), root.canonicalize().ok()) {
        (Some(t), Some(r)) => t == r,
        _ => false,
    };
    let commit = if ours { git(&root, &["rev-parse", "HEAD"]).unwrap_or_default() } else { String::new() };
    if ours {
        // Rebuild when HEAD moves: HEAD itself (a checkout), the branch it points to (a
        // commit) and the packed refs.
        let abs = |p: String| if Path::new(&p).is_absolute() { PathBuf::from(p) } else { root.join(p) };
        if let Some(d) = git(&root, &["rev-parse", "--git-dir"]) {
            println!("cargo:rerun-if-changed={}", abs(d).join("HEAD").display());
        }
        if let Some(common) = git(&root, &["rev-parse", "--git-common-dir"]).map(abs) {
            println!("cargo:rerun-if-changed={}", common.join("packed-refs").display());
            if let Some(r) = git(&root, &["symbolic-ref", "-q", "HEAD"]) {
                println!("cargo:rerun-if-changed={}", common.join(r).display());
            }
        }
    }
    println!("cargo:rustc-env=TRACKDYN_GIT_COMMIT={commit}");
}
