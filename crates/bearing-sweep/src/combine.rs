//! Combining tables into one, sorted by `case_index` with one row per case
//! id, without holding their rows in memory.
//!
//! At the end of a sweep its part files (and the table of an earlier run,
//! when resuming) become one table; `bearing merge` does the same for the
//! tables of a sharded sweep. Read whole, a table of 100,000 cases is
//! about 120 MiB of rows (1.2 KiB a row), the one part of a sweep whose
//! memory grew with its size. So the sources are first read for two
//! columns only, `case_index` and `case_id`, which settle the order and
//! which row of a repeated id is kept (the first met, sources in the order
//! given); the rows are then copied to the output a chunk at a time, each
//! source read in file order and let go once its last kept row is out.
//! What stays in memory is the two columns, and a chunk of each source in
//! use.

use crate::error::SweepError;
use crate::store::{Encoding, TableWriter, check_columns};
use arrow_array::{Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::SchemaRef;
use bearing_table::{CASE_ID, CASE_INDEX, STATUS, STATUS_OK, string_column};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};
use std::collections::{HashSet, VecDeque};
use std::fs::File;
use std::path::{Path, PathBuf};

/// Rows copied to the output at a time, and read from a source at a time.
pub(crate) const CHUNK_ROWS: usize = 4096;

/// The order of the combined table, from the sources' `case_index` and
/// `case_id` columns: which row of which source goes where.
pub struct CombinePlan {
    schema: SchemaRef,
    sources: Vec<PathBuf>,
    /// `(source, row)` of every kept row, in output order.
    rows: Vec<(u32, u32)>,
    /// Rows of each source, as read.
    source_rows: Vec<u64>,
    /// Ids met in more than one row; the first met is kept.
    pub duplicates: Vec<String>,
    /// Ids that `keep` refused, left out (each once).
    pub refused: Vec<String>,
    /// Each source's `case_id` column.
    ids: Vec<StringArray>,
}

/// What [`CombinePlan::write`] wrote.
#[derive(Debug, Clone, Default)]
pub struct Combined {
    pub rows: u64,
    /// Rows whose status is not `ok`.
    pub failed: u64,
    /// `(case_id, error)` of the first failed rows, in output order.
    pub failures: Vec<(String, String)>,
}

impl CombinePlan {
    /// Reads the order columns of `sources` (which must have `schema`'s
    /// columns) and settles the output: sorted by `case_index`, the first
    /// row met of each `case_id` kept if `keep` accepts the id.
    pub fn new(
        schema: &SchemaRef,
        sources: &[PathBuf],
        keep: &dyn Fn(&str) -> bool,
    ) -> Result<Self, SweepError> {
        let mut indices = Vec::with_capacity(sources.len());
        let mut ids = Vec::with_capacity(sources.len());
        for path in sources {
            let (index, id) = read_order_columns(schema, path)?;
            indices.push(index);
            ids.push(id);
        }
        let mut order: Vec<(u64, u32, u32)> = Vec::new();
        for (source, index) in indices.iter().enumerate() {
            order.extend(
                index
                    .values()
                    .iter()
                    .enumerate()
                    .map(|(row, &i)| (i, source as u32, row as u32)),
            );
        }
        order.sort_unstable();
        let mut seen: HashSet<&str> = HashSet::with_capacity(order.len());
        let (mut duplicates, mut refused) = (Vec::new(), Vec::new());
        let mut refused_seen = HashSet::new();
        let mut rows = Vec::with_capacity(order.len());
        for (_, source, row) in order {
            let id = ids[source as usize].value(row as usize);
            if !seen.insert(id) {
                if !duplicates.iter().any(|d: &String| d == id) {
                    duplicates.push(id.to_string());
                }
                continue;
            }
            if !keep(id) {
                if refused_seen.insert(id) {
                    refused.push(id.to_string());
                }
                continue;
            }
            rows.push((source, row));
        }
        drop(seen);
        Ok(Self {
            schema: schema.clone(),
            sources: sources.to_vec(),
            rows,
            source_rows: indices.iter().map(|i| i.len() as u64).collect(),
            duplicates,
            refused,
            ids,
        })
    }

    /// The ids of the rows kept.
    pub fn kept_ids(&self) -> HashSet<&str> {
        self.rows
            .iter()
            .map(|&(s, r)| self.ids[s as usize].value(r as usize))
            .collect()
    }

    /// Rows of each source, as read (kept or not).
    pub fn source_rows(&self) -> &[u64] {
        &self.source_rows
    }

    /// Writes the combined table to `target` (crash-safe, as every table)
    /// with `metadata`, or only reads it through when `target` is `None`;
    /// lists the first `listed_failures` failed rows.
    pub fn write(
        &self,
        target: Option<&Path>,
        metadata: &[(String, String)],
        listed_failures: usize,
    ) -> Result<Combined, SweepError> {
        let mut writer = match target {
            Some(path) => Some(TableWriter::create(
                path,
                self.schema.clone(),
                metadata,
                Encoding::Table,
            )?),
            None => None,
        };
        // How many kept rows each source has left to give, and whether it
        // gives them in file order (a sorted table) or not (a part file,
        // rows in the order its cases finished).
        let mut left = vec![0usize; self.sources.len()];
        let mut in_order = vec![true; self.sources.len()];
        let mut last_row = vec![None::<u32>; self.sources.len()];
        for &(source, row) in &self.rows {
            let s = source as usize;
            left[s] += 1;
            if last_row[s].is_some_and(|last| row < last) {
                in_order[s] = false;
            }
            last_row[s] = Some(row);
        }
        let mut open: Vec<Option<SourceReader>> = (0..self.sources.len()).map(|_| None).collect();
        let mut combined = Combined::default();
        for chunk in self.rows.chunks(CHUNK_ROWS) {
            // Every row of the chunk loaded, then located among the loaded
            // batches of the sources.
            for &(source, row) in chunk {
                let s = source as usize;
                if open[s].is_none() {
                    open[s] = Some(SourceReader::open(&self.schema, &self.sources[s])?);
                }
                open[s]
                    .as_mut()
                    .expect("just opened")
                    .load_through(row as usize)?;
            }
            let mut batches: Vec<&RecordBatch> = Vec::new();
            let mut slots: Vec<(usize, usize, usize)> = Vec::new(); // (source, batch, slot)
            let mut indices = Vec::with_capacity(chunk.len());
            for &(source, row) in chunk {
                let s = source as usize;
                let reader = open[s].as_ref().expect("loaded above");
                let (batch, offset) = reader.locate(row as usize);
                let slot = match slots.iter().find(|(ss, b, _)| *ss == s && *b == batch) {
                    Some(&(_, _, slot)) => slot,
                    None => {
                        batches.push(&reader.loaded[batch]);
                        slots.push((s, batch, batches.len() - 1));
                        batches.len() - 1
                    }
                };
                indices.push((slot, offset));
            }
            let out = arrow_select::interleave::interleave_record_batch(&batches, &indices)
                .map_err(|e| SweepError::Refused(format!("combining tables: {e}")))?;
            tally(&out, &mut combined, listed_failures);
            if let Some(writer) = writer.as_mut() {
                writer.write(&out)?;
            }
            // Let go of what no later row needs.
            for &(source, row) in chunk {
                left[source as usize] -= 1;
                let _ = row;
            }
            let last_in_chunk = chunk.iter().fold(
                vec![None::<usize>; self.sources.len()],
                |mut last, &(s, r)| {
                    last[s as usize] = Some(r as usize);
                    last
                },
            );
            for (s, reader) in open.iter_mut().enumerate() {
                if left[s] == 0 {
                    *reader = None;
                } else if let (true, Some(reader), Some(row)) =
                    (in_order[s], reader.as_mut(), last_in_chunk[s])
                {
                    reader.release_before(row);
                }
            }
        }
        if let Some(writer) = writer {
            writer.finish()?;
        }
        Ok(combined)
    }
}

/// Counts a chunk's rows and failures into `combined`.
fn tally(batch: &RecordBatch, combined: &mut Combined, listed_failures: usize) {
    combined.rows += batch.num_rows() as u64;
    let (Some(status), Some(ids), Some(errors)) = (
        string_column(batch, STATUS),
        string_column(batch, CASE_ID),
        string_column(batch, "error"),
    ) else {
        return;
    };
    for row in 0..batch.num_rows() {
        if status.is_valid(row) && status.value(row) == STATUS_OK {
            continue;
        }
        combined.failed += 1;
        if combined.failures.len() < listed_failures {
            let text = |column: &StringArray| {
                if column.is_valid(row) {
                    column.value(row).to_string()
                } else {
                    String::new()
                }
            };
            combined.failures.push((text(ids), text(errors)));
        }
    }
}

/// A source's `case_index` and `case_id` columns, after checking its
/// columns against `schema`.
fn read_order_columns(
    schema: &SchemaRef,
    path: &Path,
) -> Result<(UInt64Array, StringArray), SweepError> {
    let file = File::open(path).map_err(SweepError::io(path))?;
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(SweepError::parquet(path))?;
    check_columns(schema, path, builder.schema())?;
    let mask = ProjectionMask::columns(builder.parquet_schema(), [CASE_INDEX, CASE_ID]);
    let reader = builder
        .with_projection(mask)
        .build()
        .map_err(SweepError::parquet(path))?;
    let (mut index, mut ids) = (Vec::new(), Vec::new());
    for batch in reader {
        let batch = batch.map_err(SweepError::arrow(path))?;
        let column = |name: &str| {
            batch
                .column_by_name(name)
                .cloned()
                .ok_or_else(|| SweepError::Refused(format!("{}: no {name} column", path.display())))
        };
        index.push(column(CASE_INDEX)?);
        ids.push(column(CASE_ID)?);
    }
    if index.is_empty() {
        // A table without rows (a shard of fewer cases than shards).
        return Ok((
            UInt64Array::from(Vec::<u64>::new()),
            StringArray::from(Vec::<&str>::new()),
        ));
    }
    let concat = |arrays: &[arrow_array::ArrayRef]| {
        let refs: Vec<&dyn Array> = arrays.iter().map(|a| a.as_ref()).collect();
        arrow_select::concat::concat(&refs).map_err(SweepError::arrow(path))
    };
    let index = concat(&index)?;
    let ids = concat(&ids)?;
    let index = index
        .as_any()
        .downcast_ref::<UInt64Array>()
        .cloned()
        .unwrap_or_else(|| UInt64Array::from(Vec::<u64>::new()));
    let ids = ids
        .as_any()
        .downcast_ref::<StringArray>()
        .cloned()
        .unwrap_or_else(|| StringArray::from(Vec::<&str>::new()));
    Ok((index, ids))
}

/// One source read in file order, a chunk of rows at a time.
struct SourceReader {
    path: PathBuf,
    schema: SchemaRef,
    reader: ParquetRecordBatchReader,
    /// Loaded batches, the first starting at row `first_row`.
    loaded: VecDeque<RecordBatch>,
    first_row: usize,
    /// One past the last loaded row.
    end_row: usize,
}

impl SourceReader {
    fn open(schema: &SchemaRef, path: &Path) -> Result<Self, SweepError> {
        let file = File::open(path).map_err(SweepError::io(path))?;
        let reader = ParquetRecordBatchReaderBuilder::try_new(file)
            .map_err(SweepError::parquet(path))?
            .with_batch_size(CHUNK_ROWS)
            .build()
            .map_err(SweepError::parquet(path))?;
        Ok(Self {
            path: path.to_path_buf(),
            schema: schema.clone(),
            reader,
            loaded: VecDeque::new(),
            first_row: 0,
            end_row: 0,
        })
    }

    /// Reads on until row `row` is loaded.
    fn load_through(&mut self, row: usize) -> Result<(), SweepError> {
        while self.end_row <= row {
            let batch = self
                .reader
                .next()
                .ok_or_else(|| {
                    SweepError::Refused(format!(
                        "{}: the file changed while it was being combined (row {row} is gone)",
                        self.path.display()
                    ))
                })?
                .map_err(SweepError::arrow(&self.path))?;
            // The plan's schema, without the file's metadata.
            let batch = RecordBatch::try_new(self.schema.clone(), batch.columns().to_vec())
                .map_err(SweepError::arrow(&self.path))?;
            self.end_row += batch.num_rows();
            self.loaded.push_back(batch);
        }
        Ok(())
    }

    /// The loaded batch holding `row`, and the row's offset in it.
    fn locate(&self, row: usize) -> (usize, usize) {
        let mut start = self.first_row;
        for (i, batch) in self.loaded.iter().enumerate() {
            if row < start + batch.num_rows() {
                return (i, row - start);
            }
            start += batch.num_rows();
        }
        unreachable!("row {row} of {} was loaded", self.path.display())
    }

    /// Drops the loaded batches that end before `row`.
    fn release_before(&mut self, row: usize) {
        while let Some(front) = self.loaded.front() {
            if self.first_row + front.num_rows() > row {
                break;
            }
            self.first_row += front.num_rows();
            self.loaded.pop_front();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::{read_batch, write_part, write_table};
    use arrow_array::Float64Array;
    use arrow_schema::{DataType, Field, Schema};
    use std::sync::Arc;

    fn schema() -> SchemaRef {
        Arc::new(Schema::new(vec![
            Field::new("case_index", DataType::UInt64, false),
            Field::new("case_id", DataType::Utf8, false),
            Field::new("status", DataType::Utf8, false),
            Field::new("error", DataType::Utf8, true),
            Field::new("value", DataType::Float64, false),
        ]))
    }

    /// Rows for `indices`, tagged with `tag` in their value so the row that
    /// was kept can be told.
    fn batch(indices: &[u64], tag: f64) -> RecordBatch {
        let id = |i: u64| format!("{i:016x}");
        let failed = |i: u64| i.is_multiple_of(97);
        RecordBatch::try_new(
            schema(),
            vec![
                Arc::new(UInt64Array::from(indices.to_vec())),
                Arc::new(StringArray::from_iter_values(
                    indices.iter().map(|&i| id(i)),
                )),
                Arc::new(StringArray::from_iter_values(
                    indices
                        .iter()
                        .map(|&i| if failed(i) { "failed" } else { STATUS_OK }),
                )),
                Arc::new(StringArray::from(
                    indices
                        .iter()
                        .map(|&i| failed(i).then(|| format!("case {i} failed")))
                        .collect::<Vec<_>>(),
                )),
                Arc::new(Float64Array::from_iter_values(
                    indices.iter().map(|&i| i as f64 + tag),
                )),
            ],
        )
        .unwrap()
    }

    /// A sorted earlier table of 10,000 rows with holes, part files that
    /// fill the holes out of order, overlap the table and each other, and
    /// span several chunks: the output is every index once, sorted, each
    /// from the first source that has it, and the same as the naive sort
    /// of everything in memory.
    #[test]
    fn streams_sorted_unique_rows_from_many_sources() {
        let dir = std::env::temp_dir().join(format!("bearing-combine-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let earlier: Vec<u64> = (0..12_000).filter(|i| i % 5 != 0).collect();
        let mut sources = vec![dir.join("earlier.parquet")];
        write_table(&sources[0], schema(), &[batch(&earlier, 0.0)], &[]).unwrap();
        // Parts: the multiples of 5 in shuffled blocks, 300 rows a part,
        // and every part repeating a few rows of the earlier table.
        let mut holes: Vec<u64> = (0..12_000).filter(|i| i % 5 == 0).collect();
        holes.reverse();
        for (p, block) in holes.chunks(300).enumerate() {
            let mut rows = block.to_vec();
            rows.rotate_left(p % 7);
            rows.extend([1 + 5 * p as u64, 2 + 5 * p as u64]);
            let path = dir.join(format!("part-{p:06}.parquet"));
            write_part(&path, schema(), &[batch(&rows, 0.5)], &[]).unwrap();
            sources.push(path);
        }
        let refuse = |id: &str| id != format!("{:016x}", 4242);
        let order = CombinePlan::new(&schema(), &sources, &refuse).unwrap();
        let out = dir.join("combined.parquet");
        let combined = order.write(Some(&out), &[], 5).unwrap();

        let table = read_batch(&out).unwrap();
        let index = table
            .column_by_name("case_index")
            .unwrap()
            .as_any()
            .downcast_ref::<UInt64Array>()
            .unwrap();
        let value = table
            .column_by_name("value")
            .unwrap()
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap();
        let expected: Vec<u64> = (0..12_000).filter(|&i| i != 4242).collect();
        assert_eq!(index.values().to_vec(), expected);
        for (i, v) in index.values().iter().zip(value.values()) {
            // The earlier table wins where it has the row.
            let tag = if i % 5 == 0 { 0.5 } else { 0.0 };
            assert_eq!(*v, *i as f64 + tag, "row {i}");
        }
        assert_eq!(combined.rows, expected.len() as u64);
        let failed = expected.iter().filter(|i| *i % 97 == 0).count() as u64;
        assert_eq!(combined.failed, failed);
        assert_eq!(combined.failures.len(), 5);
        assert_eq!(
            combined.failures[0],
            (format!("{:016x}", 0), "case 0 failed".into())
        );
        assert_eq!(order.refused, vec![format!("{:016x}", 4242)]);
        // Every part repeated two rows of the earlier table.
        assert_eq!(order.duplicates.len(), 2 * (sources.len() - 1));
        assert_eq!(order.source_rows()[0], earlier.len() as u64);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn no_source_gives_an_empty_table() {
        let dir =
            std::env::temp_dir().join(format!("bearing-combine-empty-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("empty.parquet");
        let order = CombinePlan::new(&schema(), &[], &|_| true).unwrap();
        let combined = order.write(Some(&out), &[], 5).unwrap();
        assert_eq!(combined.rows, 0);
        assert_eq!(read_batch(&out).unwrap().num_rows(), 0);
        std::fs::remove_dir_all(&dir).ok();
    }
}
