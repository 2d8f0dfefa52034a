//! Reading input files within bounds: every file trackdyn reads (study and model files,
//! profile CSVs, `manifest.json`, `runs.parquet` and part files) must be a regular file (a
//! link is followed to one) no larger than the bound of its kind, checked before a byte is
//! read. A FIFO would block the reader forever and `/dev/zero` would be read until memory
//! runs out; both are refused by name instead.

use std::io::Read;
use std::path::Path;

/// Largest study or model file [bytes]: 16 MiB, a thousand times the largest shipped one.
pub const MAX_DOCUMENT_BYTES: u64 = 16 << 20;
/// Largest irregularity profile file [bytes]: 64 MiB, above the text of the most points a
/// profile may hold ([`trackdyn_solver::model::irregularity::MAX_PROFILE_POINTS`], about 40 bytes a
/// line at full precision).
pub const MAX_PROFILE_BYTES: u64 = 64 << 20;
/// Largest `manifest.json` [bytes]: it holds a few short fields.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;
/// Largest Parquet table read (`runs.parquet`, a part, a history) [bytes]: 8 GiB. The table
/// is read whole into memory, so this is also what reading one may cost.
pub const MAX_TABLE_BYTES: u64 = 8 << 30;

fn refused(msg: String) -> std::io::Error {
    std::io::Error::other(msg)
}

/// What a file that is not a regular file is, for the message.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() { "a directory" } else { "not a regular file" }
}

/// Check that `path` is a regular file (after links) of at most `limit` bytes, without
/// opening it (opening a FIFO blocks).
pub fn check(path: &Path, limit: u64) -> std::io::Result<u64> {
    let m = std::fs::metadata(path)?;
    if !m.is_file() {
        return Err(refused(format!("is {}: trackdyn reads only regular files", kind_of(m.file_type()))));
    }
    if m.len() > limit {
        return Err(refused(format!("is {} bytes, more than the {limit} bytes a file of this kind may hold", m.len())));
    }
    Ok(m.len())
}

/// The bytes of `path`, a regular file of at most `limit` bytes ([`check`]); a file that
/// grows past the bound while it is read is refused too.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let len = check(path, limit)?;
    let mut bytes = Vec::with_capacity(len as usize);
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(refused(format!("grew past the {limit} bytes a file of this kind may hold while it was read")));
    }
    Ok(bytes)
}

/// The text of `path` ([`read_bounded`]), which must be UTF-8.
pub fn read_text(path: &Path, limit: u64) -> std::io::Result<String> {
    String::from_utf8(read_bounded(path, limit)?)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, format!("is not UTF-8 text ({e})")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_and_kind_are_checked_before_reading() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("a.json");
        std::fs::write(&f, "0123456789").unwrap();
        assert_eq!(read_text(&f, 10).unwrap(), "0123456789");
        let e = read_text(&f, 9).unwrap_err().to_string();
        assert!(e.contains("is 10 bytes, more than the 9 bytes"), "{e}");
        let e = read_text(d.path(), 9).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text(Path::new("/dev/zero"), 9).unwrap_err().to_string();
            assert!(e.contains("is a character device"), "{e}");
            let link = d.path().join("zero.json");
            std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
            let e = read_text(&link, 1 << 20).unwrap_err().to_string();
            assert!(e.contains("is a character device"), "{e}");
        }
    }
}
