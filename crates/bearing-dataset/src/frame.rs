//! A small column table (text, float, integer, boolean columns, each with
//! a description) and its two encodings: Parquet, as pandas reads it
//! (object, float64, int64, bool), and CSV.

use crate::error::DatasetError;
use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;
use std::path::Path;
use std::sync::Arc;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Text(Vec<String>),
    Float(Vec<f64>),
    Int(Vec<i64>),
    Bool(Vec<bool>),
}

impl Values {
    pub fn len(&self) -> usize {
        match self {
            Values::Text(v) => v.len(),
            Values::Float(v) => v.len(),
            Values::Int(v) => v.len(),
            Values::Bool(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` as text: the CSV cell, and the key a split groups by.
    pub fn text(&self, i: usize) -> String {
        match self {
            Values::Text(v) => v[i].clone(),
            Values::Float(v) => format_f64(v[i]),
            Values::Int(v) => v[i].to_string(),
            Values::Bool(v) => if v[i] { "True" } else { "False" }.to_string(),
        }
    }

    fn array(&self) -> ArrayRef {
        match self {
            Values::Text(v) => Arc::new(StringArray::from(v.clone())),
            Values::Float(v) => Arc::new(Float64Array::from(v.clone())),
            Values::Int(v) => Arc::new(Int64Array::from(v.clone())),
            Values::Bool(v) => Arc::new(BooleanArray::from(v.clone())),
        }
    }

    fn data_type(&self) -> DataType {
        match self {
            Values::Text(_) => DataType::Utf8,
            Values::Float(_) => DataType::Float64,
            Values::Int(_) => DataType::Int64,
            Values::Bool(_) => DataType::Boolean,
        }
    }
}

/// A float as CSV writes it: the shortest text that reads back to the same
/// number (`1.5e-23`, `1797e0`), so a reader parsing it exactly
/// (`pandas.read_csv`) gets the bits back.
pub fn format_f64(x: f64) -> String {
    format!("{x:e}")
}

/// One named, described column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub description: String,
    pub values: Values,
}

/// Columns of equal length, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    pub columns: Vec<Column>,
}

impl Frame {
    pub fn push(&mut self, name: &str, description: impl Into<String>, values: Values) {
        debug_assert!(self.columns.iter().all(|c| c.name != name), "{name} twice");
        self.columns.push(Column {
            name: name.to_string(),
            description: description.into(),
            values,
        });
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    pub fn num_rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    pub fn to_batch(&self) -> Result<RecordBatch, arrow_schema::ArrowError> {
        let fields: Vec<Field> = self
            .columns
            .iter()
            .map(|c| Field::new(&c.name, c.values.data_type(), false))
            .collect();
        let arrays = self.columns.iter().map(|c| c.values.array()).collect();
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
    }

    /// The frame as one Parquet file (zstd), written beside and renamed.
    pub fn write_parquet(&self, path: &Path) -> Result<(), DatasetError> {
        let batch = self.to_batch().map_err(DatasetError::arrow(path))?;
        write_batches(path, batch.schema(), &[batch])
    }

    /// The frame as CSV: a header of the names, then one line a row; a
    /// cell with a comma, quote or line break is quoted.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let names: Vec<String> = self.columns.iter().map(|c| quote(&c.name)).collect();
        out.push_str(&names.join(","));
        out.push('\n');
        for i in 0..self.num_rows() {
            let cells: Vec<String> = self
                .columns
                .iter()
                .map(|c| quote(&c.values.text(i)))
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

fn quote(cell: &str) -> String {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\""))
    } else {
        cell.to_string()
    }
}

/// Writes `batches` to `path`, one row group each, through a temporary
/// file renamed at the end so a reader never sees half a file.
pub fn write_batches(
    path: &Path,
    schema: arrow_schema::SchemaRef,
    batches: &[RecordBatch],
) -> Result<(), DatasetError> {
    let properties = WriterProperties::builder()
        .set_compression(Compression::ZSTD(
            ZstdLevel::try_new(3).map_err(DatasetError::parquet(path))?,
        ))
        .build();
    let temporary = path.with_extension("parquet.tmp");
    let file = std::fs::File::create(&temporary).map_err(DatasetError::io(&temporary))?;
    let mut writer = ArrowWriter::try_new(file, schema, Some(properties))
        .map_err(DatasetError::parquet(path))?;
    for batch in batches {
        writer.write(batch).map_err(DatasetError::parquet(path))?;
        // One batch, one row group: `signal_row_group` counts them.
        writer.flush().map_err(DatasetError::parquet(path))?;
    }
    writer.close().map_err(DatasetError::parquet(path))?;
    std::fs::rename(&temporary, path).map_err(DatasetError::io(path))
}

/// Writes `text` to `path`.
pub fn write_text(path: &Path, text: &str) -> Result<(), DatasetError> {
    std::fs::write(path, text).map_err(DatasetError::io(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_what_needs_it_and_floats_read_back_exactly() {
        let mut frame = Frame::default();
        frame.push(
            "a",
            "",
            Values::Text(vec!["x,y".into(), "say \"hi\"".into()]),
        );
        frame.push("b", "", Values::Float(vec![0.1 + 0.2, -4.74761e-23]));
        frame.push("c", "", Values::Bool(vec![true, false]));
        let csv = frame.to_csv();
        assert_eq!(
            csv,
            "a,b,c\n\"x,y\",3.0000000000000004e-1,True\n\"say \"\"hi\"\"\",-4.74761e-23,False\n"
        );
        for x in [0.1 + 0.2, -4.74761e-23, 1797.0, f64::MIN_POSITIVE, 0.0] {
            assert_eq!(format_f64(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }
}
