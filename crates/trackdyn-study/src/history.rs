//! Writing a run's time histories to Parquet: one row per time step, one Float64 column per
//! history, each with its unit in the field metadata and all units in the `trackdyn.units`
//! key-value entry.

use std::collections::HashMap;
use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

/// Write `columns` (name, unit, samples) to `path`, with `metadata` in the file's key-value
/// metadata. The file is written to a temporary name and renamed, so a reader never sees a
/// partial file.
pub fn write_history(
    path: &Path,
    columns: &[(String, &str, Vec<f64>)],
    metadata: &[(String, String)],
) -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let fields: Vec<Field> = columns
        .iter()
        .map(|(n, u, _)| {
            Field::new(n, DataType::Float64, false).with_metadata(HashMap::from([("unit".to_string(), u.to_string())]))
        })
        .collect();
    let mut metadata = metadata.to_vec();
    let units = columns.iter().map(|(n, u, _)| (n.as_str(), Some(*u)));
    metadata.push((crate::provenance::UNITS_KEY.to_string(), crate::provenance::units_json(units)));
    let md: HashMap<String, String> = metadata.iter().cloned().collect();
    let schema = Arc::new(Schema::new(fields).with_metadata(md));
    let arrays: Vec<ArrayRef> =
        columns.iter().map(|(_, _, v)| Arc::new(Float64Array::from(v.clone())) as ArrayRef).collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let kv = metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect();
    let props =
        WriterProperties::builder().set_compression(Compression::SNAPPY).set_key_value_metadata(Some(kv)).build();
    let tmp = path.with_extension("parquet.tmp");
    let mut w = ArrowWriter::try_new(File::create(&tmp)?, schema, Some(props))?;
    w.write(&batch)?;
    w.close()?;
    std::fs::rename(&tmp, path)?;
    Ok(())
}
