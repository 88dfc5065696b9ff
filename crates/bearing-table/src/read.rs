//! Reading a table back: the one Parquet reader of the workspace, for the
//! sweep's resume and merge, the report and the command line.

use crate::columns::CASE_ID;
use crate::error::TableError;
use arrow_array::{RecordBatch, StringArray};
use arrow_schema::SchemaRef;
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::metadata::ParquetMetaData;
use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

/// A file's key-value metadata ([`crate::keys`]), by key.
pub type Metadata = BTreeMap<String, String>;

/// A table read back from a Parquet file.
#[derive(Debug, Clone)]
pub struct TableFile {
    pub path: PathBuf,
    /// The file's key-value metadata, without the Arrow schema that Arrow
    /// writers store there too.
    pub metadata: Metadata,
    pub schema: SchemaRef,
    pub batches: Vec<RecordBatch>,
}

impl TableFile {
    pub fn get(&self, key: &str) -> Option<&str> {
        self.metadata.get(key).map(String::as_str)
    }

    pub fn num_rows(&self) -> usize {
        self.batches.iter().map(|b| b.num_rows()).sum()
    }

    /// Every `case_id` of the table, in file order.
    pub fn case_ids(&self) -> Result<Vec<String>, TableError> {
        let mut ids = Vec::with_capacity(self.num_rows());
        for batch in &self.batches {
            let column = string_column(batch, CASE_ID).ok_or_else(|| TableError::NotATable {
                path: self.path.clone(),
                message: format!("no {CASE_ID} column"),
            })?;
            ids.extend(column.iter().map(|v| v.unwrap_or_default().to_string()));
        }
        Ok(ids)
    }

    /// The values of a text column, null as empty, in file order.
    pub fn strings(&self, name: &str) -> Vec<String> {
        self.batches
            .iter()
            .filter_map(|b| string_column(b, name))
            .flat_map(|c| c.iter().map(|v| v.unwrap_or_default().to_string()))
            .collect()
    }
}

/// A text column of a batch, if it has one of that name.
pub fn string_column<'a>(batch: &'a RecordBatch, name: &str) -> Option<&'a StringArray> {
    batch
        .column_by_name(name)
        .and_then(|c| c.as_any().downcast_ref::<StringArray>())
}

/// Reads a whole Parquet table and its key-value metadata.
///
/// The file is read into memory in one call and decoded from there: read
/// from a `File`, the Parquet reader duplicates the descriptor, seeks and
/// reads twice for every column chunk, some 6,000 system calls for the
/// ten part files of a 640-case sweep, which were most of the serial
/// combine that keeps a sweep from scaling. The decoded table is in memory
/// anyway.
pub fn read_table(path: &Path) -> Result<TableFile, TableError> {
    let bytes = bytes::Bytes::from(std::fs::read(path).map_err(TableError::io(path))?);
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(bytes).map_err(TableError::parquet(path))?;
    let metadata = key_value_metadata(builder.metadata());
    let schema = builder.schema().clone();
    let reader = builder.build().map_err(TableError::parquet(path))?;
    let batches = reader
        .collect::<Result<Vec<_>, _>>()
        .map_err(TableError::arrow(path))?;
    Ok(TableFile {
        path: path.to_path_buf(),
        metadata,
        schema,
        batches,
    })
}

/// A table's metadata, its full schema and only the columns `columns`
/// (none: the metadata alone), read from the file without loading the
/// rest: what a resume or a merge needs to know of an earlier run's rows.
pub fn read_table_columns(path: &Path, columns: &[&str]) -> Result<TableFile, TableError> {
    let file = File::open(path).map_err(TableError::io(path))?;
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(TableError::parquet(path))?;
    let metadata = key_value_metadata(builder.metadata());
    let schema = builder.schema().clone();
    let batches = if columns.is_empty() {
        Vec::new()
    } else {
        let mask = ProjectionMask::columns(builder.parquet_schema(), columns.iter().copied());
        builder
            .with_projection(mask)
            .build()
            .map_err(TableError::parquet(path))?
            .collect::<Result<Vec<_>, _>>()
            .map_err(TableError::arrow(path))?
    };
    Ok(TableFile {
        path: path.to_path_buf(),
        metadata,
        schema,
        batches,
    })
}

/// The Arrow schema as an Arrow writer stores it among the key-value pairs.
const ARROW_SCHEMA: &str = "ARROW:schema";

fn key_value_metadata(metadata: &ParquetMetaData) -> Metadata {
    metadata
        .file_metadata()
        .key_value_metadata()
        .map(|pairs| {
            pairs
                .iter()
                .filter(|kv| kv.key != ARROW_SCHEMA)
                .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{ArrayRef, Float64Array};
    use arrow_schema::{Field, Schema};
    use parquet::arrow::ArrowWriter;
    use parquet::file::metadata::KeyValue;
    use parquet::file::properties::WriterProperties;
    use std::sync::Arc;

    fn write(path: &Path, columns: Vec<(&str, ArrayRef)>) {
        let schema = Arc::new(Schema::new(
            columns
                .iter()
                .map(|(name, array)| Field::new(*name, array.data_type().clone(), true))
                .collect::<Vec<_>>(),
        ));
        let batch =
            RecordBatch::try_new(schema.clone(), columns.into_iter().map(|c| c.1).collect())
                .unwrap();
        let properties = WriterProperties::builder()
            .set_key_value_metadata(Some(vec![KeyValue::new(
                crate::keys::SPEC_NAME.to_string(),
                "x.toml".to_string(),
            )]))
            .build();
        let mut writer =
            ArrowWriter::try_new(File::create(path).unwrap(), schema, Some(properties)).unwrap();
        writer.write(&batch).unwrap();
        writer.close().unwrap();
    }

    #[test]
    fn a_table_reads_back_with_its_metadata_and_without_the_arrow_schema() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let ids: ArrayRef = Arc::new(StringArray::from(vec!["a", "b"]));
        let x: ArrayRef = Arc::new(Float64Array::from(vec![1.0, 2.0]));
        write(&path, vec![(CASE_ID, ids), ("x", x.clone())]);
        let table = read_table(&path).unwrap();
        assert_eq!(table.num_rows(), 2);
        assert_eq!(table.get(crate::keys::SPEC_NAME), Some("x.toml"));
        assert!(!table.metadata.contains_key(ARROW_SCHEMA));
        assert_eq!(table.case_ids().unwrap(), ["a", "b"]);
        let only_ids = read_table_columns(&path, &[CASE_ID]).unwrap();
        assert_eq!(only_ids.batches[0].num_columns(), 1);
        assert_eq!(only_ids.schema.fields().len(), 2);

        let other = dir.path().join("other.parquet");
        write(&other, vec![("x", x)]);
        let e = read_table(&other).unwrap().case_ids().unwrap_err();
        assert!(
            e.to_string()
                .ends_with("not a bearing sweep table (no case_id column)"),
            "{e}"
        );
        std::fs::write(&other, "not parquet").unwrap();
        let e = read_table(&other).unwrap_err();
        assert!(
            e.to_string().contains("not a readable Parquet table"),
            "{e}"
        );
    }
}
