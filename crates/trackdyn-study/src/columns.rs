//! A Parquet file read whole into named columns with their units: the input of the plots, the
//! export and the [`crate::summary`].
//!
//! Both `runs.parquet` (one row per run) and a history file (one row per time step) are read
//! the same way. Numeric columns of any width become `f64`, text and booleans keep their kind;
//! nulls stay nulls. The `unit` entry of each field's Arrow metadata and the file's key-value
//! metadata are kept.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::{
    Float32Type, Float64Type, Int8Type, Int16Type, Int32Type, Int64Type, UInt8Type, UInt16Type, UInt32Type, UInt64Type,
};
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;

/// A column asked for that the table does not have, or not as numbers.
#[derive(Debug, thiserror::Error)]
pub enum ColumnError {
    /// No column of that name.
    #[error("{file} has no column `{name}`{hint}; available columns: {available}")]
    Missing {
        /// The table file.
        file: String,
        /// The name asked for.
        name: String,
        /// ` (did you mean `x`?)`, or empty.
        hint: String,
        /// The column names there are, comma-separated.
        available: String,
    },
    /// The column holds text.
    #[error("column `{name}` of {file} holds text, not numbers; numeric columns: {numeric}")]
    NotNumeric {
        /// The name asked for.
        name: String,
        /// The table file.
        file: String,
        /// The numeric column names, comma-separated.
        numeric: String,
    },
}

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// A floating-point column.
    Number(Vec<Option<f64>>),
    /// An integer column (counts, seeds), exactly: an `f64` would round a seed above 2^53.
    Integer(Vec<Option<i128>>),
    /// A text column.
    Text(Vec<Option<String>>),
    /// A boolean column.
    Bool(Vec<Option<bool>>),
}

/// One column: its name, its unit (empty where the file gives none) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Column name, e.g. `train.speed` or `impact_factor`.
    pub name: String,
    /// The `unit` of the field metadata, e.g. `m/s`, `N`, `1`; empty if absent.
    pub unit: String,
    /// The `trackdyn.role` of the field metadata (`run`, `parameter`, `result`); empty if absent.
    pub role: String,
    /// The values, one per row.
    pub values: Values,
}

impl Column {
    /// The value of row `i` as a number: numbers as they are, booleans as 0/1, text `None`.
    pub fn number(&self, i: usize) -> Option<f64> {
        match &self.values {
            Values::Number(v) => v[i],
            Values::Integer(v) => v[i].map(|n| n as f64),
            Values::Bool(v) => v[i].map(|b| f64::from(u8::from(b))),
            Values::Text(_) => None,
        }
    }

    /// The value of row `i` as a label for a legend (`null` for a null).
    pub fn label(&self, i: usize) -> String {
        let s = match &self.values {
            Values::Number(v) => v[i].map(format_number),
            Values::Integer(v) => v[i].map(|n| n.to_string()),
            Values::Text(v) => v[i].clone(),
            Values::Bool(v) => v[i].map(|b| b.to_string()),
        };
        s.unwrap_or_else(|| "null".to_string())
    }

    /// Whether the column can serve as an axis.
    pub fn is_numeric(&self) -> bool {
        !matches!(self.values, Values::Text(_))
    }
}

/// A whole Parquet file: its columns in file order and its key-value metadata.
#[derive(Debug, Clone)]
pub struct Table {
    /// The file it was read from, for messages.
    pub path: PathBuf,
    /// Columns in file order.
    pub columns: Vec<Column>,
    /// Number of rows.
    pub rows: usize,
    /// The file's key-value metadata (Parquet footer), without Arrow's own schema entry.
    pub metadata: BTreeMap<String, String>,
}

impl Table {
    /// Read the whole file (through the study crate's shared Parquet reader): a
    /// `runs.parquet` of an output directory only when it is finished and has the digest its
    /// manifest records ([`crate::outdir::read_table`]).
    pub fn read(path: &Path) -> Result<Table, crate::outdir::DirError> {
        let t = crate::outdir::read_table(path)?;
        let mut columns: Vec<Column> = t
            .schema
            .fields()
            .iter()
            .map(|f| Column {
                name: f.name().clone(),
                unit: f.metadata().get("unit").cloned().unwrap_or_default(),
                role: f.metadata().get("trackdyn.role").cloned().unwrap_or_default(),
                values: empty_values(f.data_type()),
            })
            .collect();
        for batch in &t.batches {
            for (c, a) in columns.iter_mut().zip(batch.columns()) {
                append(&mut c.values, a);
            }
        }
        Ok(Table { path: path.to_path_buf(), columns, rows: t.rows(), metadata: t.metadata })
    }

    /// The column `name`, or an error that lists the columns there are.
    pub fn column(&self, name: &str) -> Result<&Column, ColumnError> {
        if let Some(c) = self.columns.iter().find(|c| c.name == name) {
            return Ok(c);
        }
        let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        let hint = match crate::path::nearest(name, &names).first() {
            Some(n) => format!(" (did you mean `{n}`?)"),
            None => String::new(),
        };
        Err(ColumnError::Missing {
            file: self.path.display().to_string(),
            name: name.to_string(),
            hint,
            available: names.join(", "),
        })
    }

    /// The column `name`, which must be numeric (an axis).
    pub fn numeric_column(&self, name: &str) -> Result<&Column, ColumnError> {
        let c = self.column(name)?;
        if !c.is_numeric() {
            let numeric: Vec<&str> = self.columns.iter().filter(|c| c.is_numeric()).map(|c| c.name.as_str()).collect();
            return Err(ColumnError::NotNumeric {
                name: name.to_string(),
                file: self.path.display().to_string(),
                numeric: numeric.join(", "),
            });
        }
        Ok(c)
    }
}

/// A column type's empty values; types that cannot be plotted read as text.
fn empty_values(t: &DataType) -> Values {
    match t {
        DataType::Boolean => Values::Bool(Vec::new()),
        t if t.is_integer() => Values::Integer(Vec::new()),
        t if t.is_numeric() => Values::Number(Vec::new()),
        _ => Values::Text(Vec::new()),
    }
}

/// Append the rows of one batch's column.
fn append(values: &mut Values, a: &ArrayRef) {
    let valid = |i: usize| a.is_valid(i);
    match values {
        Values::Bool(v) => {
            let b = a.as_boolean();
            v.extend((0..a.len()).map(|i| valid(i).then(|| b.value(i))));
        }
        Values::Number(v) => {
            let get: Box<dyn Fn(usize) -> f64> = match a.data_type() {
                DataType::Float64 => Box::new(|i| a.as_primitive::<Float64Type>().value(i)),
                DataType::Float32 => Box::new(|i| f64::from(a.as_primitive::<Float32Type>().value(i))),
                // Other numeric types (decimals, 16-bit floats) do not occur in trackdyn's files.
                _ => Box::new(|_| f64::NAN),
            };
            v.extend((0..a.len()).map(|i| valid(i).then(|| get(i))));
        }
        Values::Integer(v) => {
            // Every integer type widens to i128 without loss.
            let get: Box<dyn Fn(usize) -> i128> = match a.data_type() {
                DataType::Int8 => Box::new(|i| a.as_primitive::<Int8Type>().value(i).into()),
                DataType::Int16 => Box::new(|i| a.as_primitive::<Int16Type>().value(i).into()),
                DataType::Int32 => Box::new(|i| a.as_primitive::<Int32Type>().value(i).into()),
                DataType::Int64 => Box::new(|i| a.as_primitive::<Int64Type>().value(i).into()),
                DataType::UInt8 => Box::new(|i| a.as_primitive::<UInt8Type>().value(i).into()),
                DataType::UInt16 => Box::new(|i| a.as_primitive::<UInt16Type>().value(i).into()),
                DataType::UInt32 => Box::new(|i| a.as_primitive::<UInt32Type>().value(i).into()),
                DataType::UInt64 => Box::new(|i| a.as_primitive::<UInt64Type>().value(i).into()),
                t => unreachable!("{t} is not an integer type"),
            };
            v.extend((0..a.len()).map(|i| valid(i).then(|| get(i))));
        }
        Values::Text(v) => {
            let get: Box<dyn Fn(usize) -> String> = match a.data_type() {
                // The shared reader gives every text column as Utf8.
                DataType::Utf8 => Box::new(|i| a.as_string::<i32>().value(i).to_string()),
                t => {
                    let t = t.to_string();
                    Box::new(move |_| format!("<{t}>"))
                }
            };
            v.extend((0..a.len()).map(|i| valid(i).then(|| get(i))));
        }
    }
}

/// `x` to `digits` significant digits (at least 1), no trailing zeros: fixed-point from 1e-3
/// to 1e6, exponent form outside (`53.48`, `7.01677e-4`, `1.177e8`); 0 and non-finite values as
/// Rust writes them.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let trim = |s: &str| {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s.to_string() }
    };
    let (a, d) = (x.abs(), digits.max(1) as i64 - 1);
    if !(1e-3..1e6).contains(&a) {
        let s = format!("{x:.*e}", d as usize);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{e}", trim(m));
    }
    trim(&format!("{:.*}", (d - a.log10().floor() as i64).max(0) as usize, x))
}

/// A number as a short label: up to 6 significant digits, no trailing zeros.
pub fn format_number(x: f64) -> String {
    // In exponent form every digit, so that swept values stay apart as labels.
    if x != 0.0 && x.is_finite() && !(1e-3..1e6).contains(&x.abs()) { format!("{x:e}") } else { significant(x, 6) }
}

/// A swept value stored as text (a JSON object, array or null: a model field swept over
/// whole objects, e.g. `track.sleepers`), as people write it: objects and arrays without
/// quotes, their numbers by `number`, nulls as `null_as` (`{mass: 300, ballast: {stiffness:
/// 1.32e8}}`); other text as it is.
pub fn swept_text(text: &str, number: fn(f64) -> String, null_as: &str) -> String {
    use serde_json::Value;
    fn show(v: &Value, number: fn(f64) -> String, null_as: &str) -> String {
        let list = |items: Vec<String>| items.join(", ");
        match v {
            Value::Null => null_as.to_string(),
            Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), number),
            Value::String(s) => s.clone(),
            Value::Bool(b) => b.to_string(),
            Value::Array(a) => format!("[{}]", list(a.iter().map(|v| show(v, number, null_as)).collect())),
            Value::Object(o) => {
                format!("{{{}}}", list(o.iter().map(|(k, v)| format!("{k}: {}", show(v, number, null_as))).collect()))
            }
        }
    }
    match serde_json::from_str::<Value>(text) {
        Ok(v @ (Value::Null | Value::Object(_) | Value::Array(_))) => show(&v, number, null_as),
        _ => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// Integer columns read exactly, whatever their width and sign: a seed of 2^64 - 1 labels
    /// (and so exports and summarises) as its own digits, not as the f64 1.8446744073709552e19.
    #[test]
    fn integer_columns_read_every_digit() {
        let seeds: ArrayRef = Arc::new(arrow_array::UInt64Array::from(vec![Some(u64::MAX), None, Some(7)]));
        let counts: ArrayRef = Arc::new(arrow_array::Int64Array::from(vec![i64::MIN, 3, (1 << 53) + 1]));
        let read = |a: &ArrayRef| {
            let mut v = empty_values(a.data_type());
            append(&mut v, a);
            Column { name: "c".into(), unit: "-".into(), role: "parameter".into(), values: v }
        };
        let (s, c) = (read(&seeds), read(&counts));
        let labels = |c: &Column| (0..3).map(|i| c.label(i)).collect::<Vec<_>>();
        assert_eq!(labels(&s), ["18446744073709551615", "null", "7"]);
        assert_eq!(labels(&c), ["-9223372036854775808", "3", "9007199254740993"]);
        assert!(s.is_numeric() && c.is_numeric());
        assert_eq!((s.number(0), s.number(1), c.number(1)), (Some(u64::MAX as f64), None, Some(3.0)));
    }

    #[test]
    fn format_number_is_short_and_exact_enough() {
        assert_eq!(format_number(37.0), "37");
        assert_eq!(format_number(37.17), "37.17");
        assert_eq!(format_number(1.177e8), "1.177e8");
        assert_eq!(format_number(4.8), "4.8");
        assert_eq!(format_number(0.6), "0.6");
        assert_eq!(format_number(-2.5e-5), "-2.5e-5");
    }
}
