//! A content hash of every table and part file, kept in its own metadata
//! (`bearing_sweep.content_sha256`), so that `--resume` and `bearing
//! merge` can tell a file that changed after it was written (a flipped
//! byte, a truncated copy) from a good one. The parquet writer of this
//! version (60.2) writes no page checksums, and a flipped byte in a
//! plain-encoded value decodes to another valid value.
//!
//! The hash is of the values, not of the file's bytes: one SHA-256 per
//! column fed in row order (a validity byte, then the value; a string with
//! its length), then one over the row count and the column digests. It is
//! the same however the rows are split into batches or encoded, so a
//! reader recomputes it from the decoded batches. `wall_s` is left out: it
//! is a timing, not a result, and with it two runs of one plan (a resumed
//! or merged table and a one-run table) would carry different hashes over
//! equal results.

use crate::error::SweepError;
use arrow_array::{Array, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::DataType;
use bearing_table::{CASE_ID, CASE_INDEX, WALL_S, keys};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use sha2::{Digest, Sha256};
use std::fs::File;
use std::path::Path;

/// The content hash of rows given a batch at a time.
#[derive(Clone, Default)]
pub(crate) struct ContentHash {
    columns: Vec<Sha256>,
    rows: u64,
}

impl ContentHash {
    pub(crate) fn update(&mut self, batch: &RecordBatch) -> Result<(), String> {
        if self.columns.is_empty() {
            self.columns = vec![Sha256::new(); batch.num_columns()];
        }
        if self.columns.len() != batch.num_columns() {
            return Err("batches with different columns".into());
        }
        let schema = batch.schema();
        for ((hash, column), field) in self
            .columns
            .iter_mut()
            .zip(batch.columns())
            .zip(schema.fields())
        {
            if field.name() != WALL_S {
                feed(hash, column.as_ref())?;
            }
        }
        self.rows += batch.num_rows() as u64;
        Ok(())
    }

    /// The hash, as lowercase hex.
    pub(crate) fn finish(self) -> String {
        let mut total = Sha256::new();
        total.update(self.rows.to_le_bytes());
        for column in self.columns {
            total.update(column.finalize());
        }
        total
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}

fn feed(hash: &mut Sha256, column: &dyn Array) -> Result<(), String> {
    let valid = |i: usize| [u8::from(column.is_valid(i))];
    macro_rules! numbers {
        ($array:ty) => {{
            let array = column
                .as_any()
                .downcast_ref::<$array>()
                .ok_or("a column of another type")?;
            // A null's slot in the value buffer is unspecified (the
            // writer's leftover, the reader's zero): only its validity
            // byte is hashed.
            for (i, value) in array.values().iter().enumerate() {
                hash.update(valid(i));
                if array.is_valid(i) {
                    hash.update(value.to_le_bytes());
                }
            }
        }};
    }
    match column.data_type() {
        DataType::UInt64 => numbers!(UInt64Array),
        DataType::Int64 => numbers!(Int64Array),
        DataType::Float64 => numbers!(Float64Array),
        DataType::Utf8 => {
            let array = column
                .as_any()
                .downcast_ref::<StringArray>()
                .ok_or("a column of another type")?;
            for i in 0..array.len() {
                hash.update(valid(i));
                let value = if array.is_valid(i) {
                    array.value(i)
                } else {
                    ""
                };
                hash.update((value.len() as u64).to_le_bytes());
                hash.update(value.as_bytes());
            }
        }
        other => return Err(format!("a column of type {other}, which no table has")),
    }
    Ok(())
}

/// Where a case belongs: the plan's `case_index` of a `case_id`, `None`
/// for an id the plan does not have (those are reported elsewhere).
pub(crate) type PlanIndex<'a> = &'a dyn Fn(&str) -> Option<u64>;

/// Reads the whole file at `path`, checks its rows against the content
/// hash in its metadata and each row's `case_index` against the plan's
/// index of its `case_id`. A file without a hash (written by an earlier
/// version) has its rows checked against the plan only.
pub(crate) fn verify(path: &Path, plan_index: PlanIndex<'_>) -> Result<(), SweepError> {
    let corrupt = |message: String| SweepError::Corrupt {
        path: path.to_path_buf(),
        message,
    };
    let file = File::open(path).map_err(SweepError::io(path))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| corrupt(format!("not a readable Parquet file ({e})")))?;
    let expected = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|kv| kv.key == keys::CONTENT_SHA256))
        .and_then(|kv| kv.value.clone());
    let reader = builder
        .with_batch_size(crate::combine::CHUNK_ROWS)
        .build()
        .map_err(|e| corrupt(format!("not a readable Parquet file ({e})")))?;
    let mut hash = ContentHash::default();
    let mut first_row = 0;
    for batch in reader {
        let batch = batch.map_err(|e| corrupt(format!("its rows do not decode ({e})")))?;
        hash.update(&batch).map_err(corrupt)?;
        check_places(&batch, first_row, plan_index).map_err(corrupt)?;
        first_row += batch.num_rows();
    }
    let Some(expected) = expected else {
        return Ok(());
    };
    let found = hash.finish();
    if found != expected {
        return Err(corrupt(format!(
            "its rows do not match the checksum written with them (content sha256 {}, recorded {})",
            &found[..12],
            &expected[..expected.len().min(12)]
        )));
    }
    Ok(())
}

/// Every row's `case_index` is its `case_id`'s in the plan.
fn check_places(
    batch: &RecordBatch,
    first_row: usize,
    plan_index: PlanIndex<'_>,
) -> Result<(), String> {
    let index = batch
        .column_by_name(CASE_INDEX)
        .and_then(|c| c.as_any().downcast_ref::<UInt64Array>());
    let ids = bearing_table::string_column(batch, CASE_ID);
    let (Some(index), Some(ids)) = (index, ids) else {
        return Err(format!("no {CASE_INDEX} or {CASE_ID} column"));
    };
    for (row, (&found, id)) in index.values().iter().zip(ids.iter()).enumerate() {
        let id = id.unwrap_or_default();
        if let Some(planned) = plan_index(id)
            && planned != found
        {
            return Err(format!(
                "row {} (case {id}) has {CASE_INDEX} {found}, and the plan puts that case at {planned}",
                first_row + row
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_schema::{Field, Schema};
    use std::sync::Arc;

    fn hash_of(values: Vec<f64>, valid: Vec<bool>) -> String {
        let column = Float64Array::new(values.into(), Some(valid.into()));
        let schema = Arc::new(Schema::new(vec![Field::new("x", DataType::Float64, true)]));
        let batch = RecordBatch::try_new(schema, vec![Arc::new(column)]).unwrap();
        let mut hash = ContentHash::default();
        hash.update(&batch).unwrap();
        hash.finish()
    }

    /// What a null's buffer slot holds differs between the writer (a
    /// leftover value) and the reader (zero); the hash must not see it, and
    /// must see every valid value.
    #[test]
    fn nulls_hash_by_validity_alone() {
        let written = hash_of(vec![1.0, 7.5, 3.0], vec![true, false, true]);
        let read = hash_of(vec![1.0, 0.0, 3.0], vec![true, false, true]);
        assert_eq!(written, read);
        assert_ne!(
            written,
            hash_of(vec![1.0, 0.0, 3.5], vec![true, false, true])
        );
        assert_ne!(
            written,
            hash_of(vec![1.0, 0.0, 3.0], vec![true, true, true])
        );
    }
}
