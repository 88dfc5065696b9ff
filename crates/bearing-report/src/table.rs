//! A sweep's result table held in memory, column by column.
//!
//! A report reads every column whatever its Arrow type, so it does not break
//! when the sweep adds one: floats and integers become [`Column::Num`],
//! strings (and booleans) [`Column::Text`]. A sweep table is one row per
//! case, thousands of rows at most, so holding it whole is cheap.

use crate::error::ReportError;
use arrow_array::cast::AsArray;
use arrow_array::types::{
    Float32Type, Float64Type, Int8Type, Int16Type, Int32Type, Int64Type, UInt8Type, UInt16Type,
    UInt32Type, UInt64Type,
};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use bearing_table::{Metadata, keys};
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Num(f64),
    Text(String),
}

impl Value {
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Num(x) => Some(*x),
            _ => None,
        }
    }

    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::Text(s) => Some(s),
            _ => None,
        }
    }

    /// A string that is equal for equal values: grouping compares these.
    /// Numbers are rounded to 12 significant digits, so `0.1 + 0.2` and
    /// `0.3` fall in one group.
    pub fn key(&self) -> String {
        match self {
            Value::Null => "\u{0}null".to_string(),
            Value::Num(x) => format!("{:.11e}", x),
            Value::Text(s) => format!("\u{1}{s}"),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Null => f.write_str("—"),
            Value::Num(x) => f.write_str(&crate::format::plain(*x)),
            Value::Text(s) => f.write_str(s),
        }
    }
}

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Num(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::Num(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn get(&self, row: usize) -> Value {
        match self {
            Column::Num(v) => v[row].map_or(Value::Null, Value::Num),
            Column::Text(v) => v[row].clone().map_or(Value::Null, Value::Text),
        }
    }
}

/// A result table: named columns of equal length and the file's key-value
/// metadata.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
    rows: usize,
    /// The file's key-value metadata (`bearing_table::keys`: the sweep
    /// writes its spec text and model name there).
    pub metadata: Metadata,
}

impl Table {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a column; every column must have the same length.
    pub fn push(&mut self, name: impl Into<String>, column: Column) -> &mut Self {
        let name = name.into();
        if self.columns.is_empty() {
            self.rows = column.len();
        }
        assert_eq!(
            column.len(),
            self.rows,
            "column `{name}` has the wrong length"
        );
        assert!(self.index(&name).is_none(), "column `{name}` twice");
        self.names.push(name);
        self.columns.push(column);
        self
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.index(name).map(|i| &self.columns[i])
    }

    /// The cell of column `name` in `row`; `Null` when the column is absent.
    pub fn value(&self, name: &str, row: usize) -> Value {
        self.column(name).map_or(Value::Null, |c| c.get(row))
    }

    pub fn num(&self, name: &str, row: usize) -> Option<f64> {
        self.value(name, row).as_f64()
    }

    pub fn text(&self, name: &str, row: usize) -> Option<String> {
        match self.value(name, row) {
            Value::Text(s) => Some(s),
            _ => None,
        }
    }

    /// Reads every column of a table file (`bearing_table::read_table`).
    pub fn read_parquet(path: &Path) -> Result<Table, ReportError> {
        let file = bearing_table::read_table(path)?;
        if let Some(format) = file.get(keys::FORMAT)
            && format != keys::FORMAT_VERSION
        {
            return Err(ReportError::Table {
                path: path.to_path_buf(),
                message: format!(
                    "a results table of format {format}, written by another version of bearing; this one reads format {} (its column names differ): run its sweep again",
                    keys::FORMAT_VERSION
                ),
            });
        }
        let mut columns: Vec<Column> = file
            .schema
            .fields()
            .iter()
            .map(|f| match is_numeric(f.data_type()) {
                true => Column::Num(Vec::new()),
                false => Column::Text(Vec::new()),
            })
            .collect();
        for batch in &file.batches {
            for (column, array) in columns.iter_mut().zip(batch.columns()) {
                append(column, array).map_err(|message| ReportError::Table {
                    path: path.to_path_buf(),
                    message,
                })?;
            }
        }
        let mut table = Table::new();
        for (field, column) in file.schema.fields().iter().zip(columns) {
            table.push(field.name().clone(), column);
        }
        table.metadata = file.metadata;
        Ok(table)
    }

    /// Writes the table as Parquet (float64 and utf8 columns, nullable),
    /// with its metadata. Tests build synthetic sweep tables with this.
    pub fn write_parquet(&self, path: &Path) -> Result<(), ReportError> {
        let fields: Vec<Field> = self
            .names
            .iter()
            .zip(&self.columns)
            .map(|(name, column)| {
                let data_type = match column {
                    Column::Num(_) => DataType::Float64,
                    Column::Text(_) => DataType::Utf8,
                };
                Field::new(name, data_type, true)
            })
            .collect();
        let arrays: Vec<ArrayRef> = self
            .columns
            .iter()
            .map(|column| -> ArrayRef {
                match column {
                    Column::Num(v) => Arc::new(Float64Array::from(v.clone())),
                    Column::Text(v) => Arc::new(StringArray::from(v.clone())),
                }
            })
            .collect();
        let schema = Arc::new(Schema::new(fields));
        let batch = RecordBatch::try_new(schema.clone(), arrays)?;
        let key_values = self
            .metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        let properties = WriterProperties::builder()
            .set_key_value_metadata(Some(key_values))
            .build();
        let parquet_error = |cause| ReportError::Parquet {
            path: path.to_path_buf(),
            cause,
        };
        let file = std::fs::File::create(path).map_err(|e| ReportError::io(path, e))?;
        let mut writer =
            ArrowWriter::try_new(file, schema, Some(properties)).map_err(parquet_error)?;
        writer.write(&batch).map_err(parquet_error)?;
        writer.close().map_err(parquet_error)?;
        Ok(())
    }
}

fn is_numeric(data_type: &DataType) -> bool {
    matches!(data_type, |DataType::Float32| DataType::Float64
        | DataType::Int8
        | DataType::Int16
        | DataType::Int32
        | DataType::Int64
        | DataType::UInt8
        | DataType::UInt16
        | DataType::UInt32
        | DataType::UInt64
        | DataType::Null)
}

fn append(column: &mut Column, array: &ArrayRef) -> Result<(), String> {
    macro_rules! nums {
        ($out:expr, $t:ty) => {
            $out.extend(
                array
                    .as_primitive::<$t>()
                    .iter()
                    .map(|v| v.map(|x| x as f64)),
            )
        };
    }
    match column {
        Column::Num(out) => match array.data_type() {
            DataType::Float32 => nums!(out, Float32Type),
            DataType::Float64 => nums!(out, Float64Type),
            DataType::Int8 => nums!(out, Int8Type),
            DataType::Int16 => nums!(out, Int16Type),
            DataType::Int32 => nums!(out, Int32Type),
            DataType::Int64 => nums!(out, Int64Type),
            DataType::UInt8 => nums!(out, UInt8Type),
            DataType::UInt16 => nums!(out, UInt16Type),
            DataType::UInt32 => nums!(out, UInt32Type),
            DataType::UInt64 => nums!(out, UInt64Type),
            DataType::Null => out.extend(std::iter::repeat_n(None, array.len())),
            other => return Err(format!("numeric column of unsupported type {other}")),
        },
        Column::Text(out) => match array.data_type() {
            DataType::Utf8 => {
                out.extend(array.as_string::<i32>().iter().map(|v| v.map(String::from)))
            }
            DataType::LargeUtf8 => {
                out.extend(array.as_string::<i64>().iter().map(|v| v.map(String::from)))
            }
            DataType::Utf8View => {
                out.extend(array.as_string_view().iter().map(|v| v.map(String::from)))
            }
            DataType::Boolean => {
                out.extend(array.as_boolean().iter().map(|v| v.map(|b| b.to_string())))
            }
            // Anything else is shown as Arrow formats it.
            _ => {
                let formatter = arrow_array::ArrayRef::clone(array);
                for i in 0..formatter.len() {
                    out.push(if formatter.is_null(i) {
                        None
                    } else {
                        Some(format!("{:?}", formatter.slice(i, 1)))
                    });
                }
            }
        },
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_of_another_format_is_refused_with_its_format() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("old.parquet");
        let mut t = Table::new();
        t.push("status", Column::Text(vec![Some("ok".into())]));
        t.metadata.insert(keys::FORMAT.into(), "1".into());
        t.write_parquet(&path).unwrap();
        let e = Table::read_parquet(&path).unwrap_err().to_string();
        assert!(e.contains("a results table of format 1"), "{e}");
        t.metadata
            .insert(keys::FORMAT.into(), keys::FORMAT_VERSION.into());
        t.write_parquet(&path).unwrap();
        assert_eq!(Table::read_parquet(&path).unwrap().rows(), 1);
    }
}
