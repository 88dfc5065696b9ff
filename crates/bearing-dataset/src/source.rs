//! A sweep read back: the ok rows of its results table, each with its
//! series file, through the workspace's one Parquet reader.

use crate::error::DatasetError;
use arrow_array::{
    Array, BooleanArray, Float64Array, Int32Array, Int64Array, RecordBatch, StringArray,
    UInt32Array, UInt64Array,
};
use bearing_dynamics::{Channel, Quantity};
use bearing_sweep::series::Series;
use bearing_table::{CASE_ID, Role, SERIES_FILE, STATUS, STATUS_OK, read_table, role};
use std::path::{Path, PathBuf};

/// One cell of a results table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Float(f64),
    Int(i64),
    Text(String),
    Null,
}

/// One row of a results table: its columns by name, in table order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseRow {
    pub cells: Vec<(String, Cell)>,
}

impl CaseRow {
    pub fn get(&self, name: &str) -> Option<&Cell> {
        self.cells.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    pub fn float(&self, name: &str) -> Option<f64> {
        match self.get(name)? {
            Cell::Float(x) => Some(*x),
            Cell::Int(x) => Some(*x as f64),
            _ => None,
        }
    }

    pub fn text(&self, name: &str) -> Option<&str> {
        match self.get(name)? {
            Cell::Text(s) => Some(s),
            _ => None,
        }
    }
}

/// One recorded series of a case (a column of its series file), SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub channel: Channel,
    pub quantity: Quantity,
    pub values: Vec<f64>,
}

impl Signal {
    /// `pedestal_y_acceleration`, the column name in the series file.
    pub fn name(&self) -> String {
        bearing_sweep::series::series_column(self.channel, self.quantity)
    }
}

/// A case of the sweep with its series: one recording of the data set.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub case_id: String,
    pub row: CaseRow,
    pub series_path: PathBuf,
    pub time_s: Vec<f64>,
    pub signals: Vec<Signal>,
}

impl Recording {
    pub fn n_samples(&self) -> usize {
        self.time_s.len()
    }
}

/// A sweep's recordings, in table order, and what was left out.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub table: PathBuf,
    pub series_dir: PathBuf,
    pub name: Option<String>,
    pub recordings: Vec<Recording>,
    /// Ok cases without a series file (a `[series]` selection with
    /// `every` or `case_ids`).
    pub without_series: usize,
    /// Failed cases: no series, no recording.
    pub failed: usize,
}

/// The folder of a table's series: `series_dir` if given, else the one its
/// spec (stored in the table) gives it, beside the table
/// (`bearing_sweep::series_name::series_dir`).
pub fn series_dir_of(
    table: &Path,
    metadata: &bearing_table::Metadata,
) -> Result<PathBuf, DatasetError> {
    let plan = bearing_sweep::Plan::of_table(table, metadata)?;
    let series = plan.spec().series.as_ref().ok_or_else(|| {
        DatasetError::invalid(
            table,
            "its spec writes no series (add a [series] table, docs/sweep-spec.md)",
        )
    })?;
    Ok(bearing_sweep::series_name::series_dir(table, series))
}

/// Reads the table at `table` and the series file of each of its ok cases,
/// the one its `series_file` column names (relative to the table's folder;
/// in `series_dir` when given, for a series folder that moved).
pub fn read_sweep(table: &Path, series_dir: Option<&Path>) -> Result<Sweep, DatasetError> {
    let file = read_table(table)?;
    if file.schema.field_with_name(SERIES_FILE).is_err() {
        return Err(DatasetError::invalid(
            table,
            format!(
                "it has no {SERIES_FILE} column: it was written without a [series] table, or by a bearing older than {SERIES_FILE}; run its sweep again"
            ),
        ));
    }
    let moved = series_dir.map(Path::to_path_buf);
    let series_dir = match series_dir {
        Some(dir) => dir.to_path_buf(),
        None => series_dir_of(table, &file.metadata)?,
    };
    let table_dir = table.parent().unwrap_or(Path::new(""));
    let name = bearing_sweep::Plan::of_table(table, &file.metadata)
        .ok()
        .and_then(|plan| plan.spec().name.clone());
    let mut recordings = Vec::new();
    let (mut without_series, mut failed) = (0, 0);
    for batch in &file.batches {
        for i in 0..batch.num_rows() {
            let row = row_of(batch, i);
            if row.text(STATUS) != Some(STATUS_OK) {
                failed += 1;
                continue;
            }
            let case_id = row
                .text(CASE_ID)
                .ok_or_else(|| DatasetError::invalid(table, format!("a row without {CASE_ID}")))?
                .to_string();
            let Some(relative) = row.text(SERIES_FILE).map(Path::new) else {
                without_series += 1;
                continue;
            };
            let path = match (&moved, relative.file_name()) {
                (Some(dir), Some(name)) => dir.join(name),
                _ => table_dir.join(relative),
            };
            if !path.exists() {
                return Err(DatasetError::invalid(
                    &path,
                    format!("the series file of case {case_id} (its {SERIES_FILE}) does not exist"),
                ));
            }
            let (time_s, signals) = read_series(&path)?;
            recordings.push(Recording {
                case_id,
                row,
                series_path: path,
                time_s,
                signals,
            });
        }
    }
    Ok(Sweep {
        table: table.to_path_buf(),
        series_dir,
        name,
        recordings,
        without_series,
        failed,
    })
}

/// The columns of a row that describe its case (labels and parameters)
/// or are characteristic frequencies, in table order.
pub fn case_columns(row: &CaseRow) -> impl Iterator<Item = &(String, Cell)> {
    row.cells.iter().filter(|(name, _)| {
        role(name).describes_case()
            || (role(name) == Role::Output && FREQUENCIES.contains(&name.as_str()))
    })
}

/// The characteristic frequencies among a table's output columns.
pub const FREQUENCIES: [&str; 5] = ["shaft_hz", "ftf_hz", "bpfo_hz", "bpfi_hz", "bsf_hz"];

/// `t_s` and every series of one series file.
pub fn read_series(path: &Path) -> Result<(Vec<f64>, Vec<Signal>), DatasetError> {
    let file = read_table(path)?;
    let mut time_s = Vec::new();
    let mut signals: Vec<Signal> = Vec::new();
    for field in file.schema.fields() {
        let name = field.name();
        if name == "t_s" {
            continue;
        }
        let parsed = bearing_sweep::series::parse_series(name)
            .filter(|s| s.len() == 1)
            .ok_or_else(|| {
                DatasetError::invalid(path, format!("column `{name}` is not a series"))
            })?;
        // A tachometer channel is not a vibration signal of the data set.
        let Series::Body(channel, quantity) = parsed[0] else {
            continue;
        };
        signals.push(Signal {
            channel,
            quantity,
            values: Vec::new(),
        });
    }
    for batch in &file.batches {
        time_s.extend(floats(batch, "t_s", path)?);
        for signal in &mut signals {
            signal.values.extend(floats(batch, &signal.name(), path)?);
        }
    }
    Ok((time_s, signals))
}

fn floats<'a>(batch: &'a RecordBatch, name: &str, path: &Path) -> Result<&'a [f64], DatasetError> {
    batch
        .column_by_name(name)
        .and_then(|c| c.as_any().downcast_ref::<Float64Array>())
        .map(|a| a.values().as_ref())
        .ok_or_else(|| DatasetError::invalid(path, format!("no float column `{name}`")))
}

fn row_of(batch: &RecordBatch, i: usize) -> CaseRow {
    let schema = batch.schema();
    let cells = schema
        .fields()
        .iter()
        .zip(batch.columns())
        .map(|(field, column)| (field.name().clone(), cell(column.as_ref(), i)))
        .collect();
    CaseRow { cells }
}

fn cell(column: &dyn Array, i: usize) -> Cell {
    if column.is_null(i) {
        return Cell::Null;
    }
    let any = column.as_any();
    if let Some(a) = any.downcast_ref::<Float64Array>() {
        Cell::Float(a.value(i))
    } else if let Some(a) = any.downcast_ref::<Int64Array>() {
        Cell::Int(a.value(i))
    } else if let Some(a) = any.downcast_ref::<UInt64Array>() {
        Cell::Int(a.value(i) as i64)
    } else if let Some(a) = any.downcast_ref::<Int32Array>() {
        Cell::Int(i64::from(a.value(i)))
    } else if let Some(a) = any.downcast_ref::<UInt32Array>() {
        Cell::Int(i64::from(a.value(i)))
    } else if let Some(a) = any.downcast_ref::<StringArray>() {
        Cell::Text(a.value(i).to_string())
    } else if let Some(a) = any.downcast_ref::<BooleanArray>() {
        Cell::Text(a.value(i).to_string())
    } else {
        Cell::Null
    }
}
