//! Writing an output file (`export -o`, `plot -o`, `plot-history -o`): never over one of the
//! command's inputs nor over a file of a trackdyn output directory, and through a temporary
//! file renamed into place, so that a full disk or a kill leaves the old file or none, never
//! a truncated one.

use std::path::Path;

use anyhow::bail;

/// Names of the files an output directory is made of.
const DIRECTORY_FILES: [&str; 3] = ["runs.parquet", "manifest.json", "study.json"];

/// Write `bytes` to `out`, refusing to replace one of `inputs` or a file of an output
/// directory.
pub fn write(out: &Path, bytes: &[u8], inputs: &[&Path]) -> anyhow::Result<()> {
    if let Ok(target) = std::fs::canonicalize(out) {
        for i in inputs {
            if std::fs::canonicalize(i).is_ok_and(|c| c == target) {
                bail!("{} is an input of this command: give another output file", out.display());
            }
        }
        let in_outdir = target.parent().is_some_and(|d| d.join("manifest.json").is_file());
        if in_outdir && target.file_name().is_some_and(|n| DIRECTORY_FILES.iter().any(|f| n == *f)) {
            bail!("{} belongs to a trackdyn output directory: give another output file", out.display());
        }
    }
    trackdyn_study::parquet_file::write_durably(out, bytes)?;
    Ok(())
}
