//! The one Parquet writer and the one Parquet reader of trackdyn: part files, `runs.parquet`,
//! time histories, merges, plots and the comparison example all go through here.
//!
//! Writing: the file is encoded in memory, written to `NAME.tmp` beside its destination,
//! flushed to disk (`fsync`), renamed over the destination and the directory entry flushed,
//! so a reader (or a process that resumes after a kill or a power loss) sees either the old
//! file or the whole new one, never a partial one. The writer returns the XXH3-64 digest of
//! the bytes it wrote, which the output directory keeps to detect a corrupted file later.
//!
//! Reading: the whole file, its key-value metadata and its batches. Text columns come back as
//! `Utf8` whatever the writer used: a table rewritten by pandas or pyarrow holds `LargeUtf8`
//! (`large_string`), and newer Arrow writers may use `Utf8View`.

use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::{Array, ArrayRef, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

/// Errors writing or reading a Parquet file.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file's bytes do not have the digest recorded when it was written.
    #[error("{path}: corrupted: its checksum is {actual:016x}, {expected:016x} when it was written")]
    Checksum {
        /// The file.
        path: String,
        /// The digest recorded.
        expected: u64,
        /// The digest of the bytes now.
        actual: u64,
    },
    /// Arrow or Parquet, or a table that is not what trackdyn wrote.
    #[error("{path}: {msg}")]
    Format {
        /// The file.
        path: String,
        /// What went wrong.
        msg: String,
    },
}

/// A format error about `path`.
pub fn format_error(path: &Path, e: impl std::fmt::Display) -> TableError {
    TableError::Format { path: path.display().to_string(), msg: e.to_string() }
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> TableError + '_ {
    move |source| TableError::Io { path: path.display().to_string(), source }
}

/// XXH3-64 of a file's bytes: the checksum kept for part files and `runs.parquet`.
pub fn digest(bytes: &[u8]) -> u64 {
    twox_hash::XxHash3_64::oneshot(bytes)
}

/// The temporary name a file is written under before its rename: `NAME.tmp` in the same
/// directory (so the rename never crosses a file system).
pub fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Write `bytes` to `path` durably and atomically: a temporary file, `fsync`, rename, and
/// `fsync` of the directory (where the platform allows opening one).
pub fn write_durably(path: &Path, bytes: &[u8]) -> Result<(), TableError> {
    let tmp = temporary_path(path);
    let mut f = std::fs::File::create(&tmp).map_err(io_error(&tmp))?;
    let written = f.write_all(bytes).and_then(|()| f.sync_all());
    if let Err(e) = written {
        // A full disk leaves no half-written temporary file behind.
        let _ = std::fs::remove_file(&tmp);
        return Err(io_error(&tmp)(e));
    }
    drop(f);
    std::fs::rename(&tmp, path).map_err(io_error(path))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
        && let Ok(d) = std::fs::File::open(dir)
    {
        // Flushing the directory entry is best effort: some file systems refuse it.
        let _ = d.sync_all();
    }
    Ok(())
}

/// Write `batch` to `path` (Snappy), with `metadata` in both the Arrow schema metadata and the
/// Parquet key-value metadata, durably and atomically (see [`write_durably`]). Returns the
/// digest of the bytes written.
pub fn write(path: &Path, batch: &RecordBatch, metadata: &[(String, String)]) -> Result<u64, TableError> {
    let bytes = encode(path, batch, metadata)?;
    write_durably(path, &bytes)?;
    Ok(digest(&bytes))
}

/// The bytes of a Parquet file holding `batch` (Snappy), with `metadata` in both the Arrow
/// schema metadata and the Parquet key-value metadata (`path` names the file in messages).
pub fn encode(path: &Path, batch: &RecordBatch, metadata: &[(String, String)]) -> Result<Vec<u8>, TableError> {
    // The units of every column as one JSON map, for readers that do not show field metadata.
    let schema = batch.schema();
    let units = schema.fields().iter().map(|f| (f.name().as_str(), f.metadata().get("unit").map(String::as_str)));
    let mut metadata = metadata.to_vec();
    metadata.push((crate::provenance::UNITS_KEY.to_string(), crate::provenance::units_json(units)));
    let md: HashMap<String, String> = metadata.iter().cloned().collect();
    let schema = Arc::new(batch.schema().as_ref().clone().with_metadata(md));
    let batch = batch.clone().with_schema(schema.clone()).map_err(|e| format_error(path, e))?;
    let kv = metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect();
    let props =
        WriterProperties::builder().set_compression(Compression::SNAPPY).set_key_value_metadata(Some(kv)).build();
    let mut w = ArrowWriter::try_new(Vec::new(), schema, Some(props)).map_err(|e| format_error(path, e))?;
    w.write(&batch).map_err(|e| format_error(path, e))?;
    w.into_inner().map_err(|e| format_error(path, e))
}

/// A whole Parquet file read into memory.
#[derive(Debug, Clone)]
pub struct ParquetTable {
    /// The schema, text columns as `Utf8`, with each field's metadata.
    pub schema: SchemaRef,
    /// The rows, in batches of that schema.
    pub batches: Vec<RecordBatch>,
    /// The file's key-value metadata and the Arrow schema's (the file's entries win), without
    /// Arrow's own `ARROW:schema` entry.
    pub metadata: BTreeMap<String, String>,
    /// Digest of the file's bytes (see [`digest`]).
    pub digest: u64,
}

impl ParquetTable {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.batches.iter().map(RecordBatch::num_rows).sum()
    }
}

/// Read the whole file at `path`.
pub fn read(path: &Path) -> Result<ParquetTable, TableError> {
    read_checked(path, None)
}

/// Read the whole file at `path`, which must have the digest `expected` when one is given
/// (checked before the bytes are decoded, so a corrupted file is reported as such).
pub fn read_checked(path: &Path, expected: Option<u64>) -> Result<ParquetTable, TableError> {
    let bytes = crate::input::read_bounded(path, crate::input::MAX_TABLE_BYTES).map_err(io_error(path))?;
    let digest = digest(&bytes);
    if let Some(expected) = expected.filter(|&e| e != digest) {
        return Err(TableError::Checksum { path: path.display().to_string(), expected, actual: digest });
    }
    let builder = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
        .map_err(|e| format_error(path, format!("not a readable Parquet file: {e}")))?;
    let mut metadata = BTreeMap::new();
    if let Some(kv) = builder.metadata().file_metadata().key_value_metadata() {
        for e in kv.iter().filter(|e| e.key != "ARROW:schema") {
            metadata.insert(e.key.clone(), e.value.clone().unwrap_or_default());
        }
    }
    for (k, v) in builder.schema().metadata() {
        metadata.entry(k.clone()).or_insert_with(|| v.clone());
    }
    let schema = normalized_schema(builder.schema());
    let reader = builder.build().map_err(|e| format_error(path, e))?;
    let mut batches = Vec::new();
    for batch in reader {
        let batch = batch.map_err(|e| format_error(path, e))?;
        let columns: Vec<ArrayRef> = batch.columns().iter().map(normalized_column).collect();
        batches.push(RecordBatch::try_new(schema.clone(), columns).map_err(|e| format_error(path, e))?);
    }
    Ok(ParquetTable { schema, batches, metadata, digest })
}

fn is_text(t: &DataType) -> bool {
    matches!(t, DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View)
}

fn normalized_schema(schema: &SchemaRef) -> SchemaRef {
    let fields: Vec<Field> = schema
        .fields()
        .iter()
        .map(|f| {
            if is_text(f.data_type()) { f.as_ref().clone().with_data_type(DataType::Utf8) } else { f.as_ref().clone() }
        })
        .collect();
    Arc::new(Schema::new(fields).with_metadata(schema.metadata().clone()))
}

fn normalized_column(a: &ArrayRef) -> ArrayRef {
    match a.data_type() {
        DataType::LargeUtf8 => Arc::new(a.as_string::<i64>().iter().collect::<StringArray>()),
        DataType::Utf8View => Arc::new(a.as_string_view().iter().collect::<StringArray>()),
        _ => a.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{Float64Array, LargeStringArray};

    #[test]
    fn large_strings_read_back_as_utf8_and_the_digest_is_of_the_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let schema = Arc::new(Schema::new(vec![
            Field::new("s", DataType::LargeUtf8, true),
            Field::new("x", DataType::Float64, false),
        ]));
        let batch = RecordBatch::try_new(
            schema,
            vec![
                Arc::new(LargeStringArray::from(vec![Some("a"), None])) as ArrayRef,
                Arc::new(Float64Array::from(vec![1.5, 2.5])),
            ],
        )
        .unwrap();
        let d = write(&path, &batch, &[("k".into(), "v".into())]).unwrap();
        assert!(!temporary_path(&path).exists());
        let t = read(&path).unwrap();
        assert_eq!(t.digest, d);
        assert_eq!(d, digest(&std::fs::read(&path).unwrap()));
        assert_eq!(t.schema.field(0).data_type(), &DataType::Utf8);
        let s = t.batches[0].column(0).as_string::<i32>();
        assert_eq!((s.value(0), s.is_null(1)), ("a", true));
        assert_eq!(t.metadata.get("k").map(String::as_str), Some("v"));
        assert_eq!(t.rows(), 2);
    }
}
