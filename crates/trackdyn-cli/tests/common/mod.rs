//! Fixtures shared by the CLI's integration tests (each test file is its own crate and uses a
//! part of them, hence the `dead_code` allowance).
#![allow(dead_code)]

use std::path::Path;

use arrow_array::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::{Value, json};

/// The short model of the end-to-end tests (6 m of track, one sprung mass): runs in well under
/// a second.
pub fn short_model() -> Value {
    json!({
        "track": {"length": 6.0,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
        "train": {"speed": 40.0, "vehicles": [
            {"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0, "stiffness": 1.18e6,
             "damping": 3.92e4, "wheel_mass": 1780.0}]}
    })
}

/// A small Parquet table as one record batch.
pub fn read(path: &Path) -> RecordBatch {
    let f = std::fs::File::open(path).expect("open table");
    let r = ParquetRecordBatchReaderBuilder::try_new(f).expect("parquet").build().expect("reader");
    let b: Vec<RecordBatch> = r.map(|b| b.expect("batch")).collect();
    assert_eq!(b.len(), 1, "the test tables are small enough to come back as one batch");
    b[0].clone()
}

/// Two tables equal in schema and in every column but `wall_time_s`.
pub fn assert_same_table(a: &RecordBatch, b: &RecordBatch) {
    assert_eq!(a.schema().fields(), b.schema().fields(), "schemas differ");
    assert_eq!(a.num_rows(), b.num_rows());
    for (i, f) in a.schema().fields().iter().enumerate() {
        if f.name() != "wall_time_s" {
            assert_eq!(a.column(i).to_data(), b.column(i).to_data(), "column {} differs", f.name());
        }
    }
}
