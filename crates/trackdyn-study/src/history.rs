//! Writing a run's time histories to Parquet: one row per time step, one Float64 column per
//! history, each with its unit in the field metadata.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};

use crate::parquet_file::{self, TableError};

/// Write `columns` (name, unit, samples) to `path`, with `metadata` in the file's key-value
/// metadata, through the shared writer: durable and atomic, so a reader never sees a partial
/// file.
pub fn write_history(
    path: &Path,
    columns: &[(String, &str, Vec<f64>)],
    metadata: &[(String, String)],
) -> Result<(), TableError> {
    let fields: Vec<Field> = columns
        .iter()
        .map(|(n, u, _)| {
            Field::new(n, DataType::Float64, false).with_metadata(HashMap::from([("unit".to_string(), u.to_string())]))
        })
        .collect();
    let arrays: Vec<ArrayRef> =
        columns.iter().map(|(_, _, v)| Arc::new(Float64Array::from(v.clone())) as ArrayRef).collect();
    let batch =
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| parquet_file::format_error(path, e))?;
    parquet_file::write(path, &batch, metadata).map(|_| ())
}
