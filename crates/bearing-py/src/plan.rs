//! Tables without running anything: a plan (`bearing sweep --dry-run` as
//! rows) and a results table read back.

use crate::arrow::ArrowStream;
use crate::errors::{guarded, sweep_error};
use crate::inputs::{Given, spec_failure, spec_source};
use arrow_array::{ArrayRef, RecordBatch, StringArray};
use arrow_schema::{ArrowError, Field, Schema};
use bearing_sweep::{CaseRow, Outcome, Plan, SweepError, TableLayout};
use bearing_table::read_table;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// The plan of a spec: one row per case, in plan order, with the columns a
/// results table has before its results (`case_index`, `case_id`, the
/// labels and every parameter in user units) and `error`, why the case
/// does not resolve (null when it does; such a case is a `failed` row
/// when it runs).
#[pyfunction]
pub fn plan(py: Python<'_>, kind: &str, text: String, threads: usize) -> PyResult<ArrowStream> {
    let given = Given::new(kind, text)?;
    guarded("plan", || {
        let source = spec_source(py, &given)?;
        let built = py.detach(|| {
            let plan = Plan::build_with_threads(&source, threads)?;
            plan_table(&plan).map_err(|e| SweepError::Write(format!("the plan table: {e}")))
        });
        let batch = built.map_err(|e| spec_failure(py, &given, e))?;
        Ok(ArrowStream::new(batch.schema(), vec![batch]))
    })
}

/// The leading and parameter columns of the plan's results table, built
/// by the table's own layout, and `error`.
fn plan_table(plan: &Plan) -> Result<RecordBatch, ArrowError> {
    let layout = TableLayout::new(plan);
    let mut rows = Vec::with_capacity(plan.len());
    let mut errors = Vec::with_capacity(plan.len());
    for case in plan.cases() {
        let prepared = plan.prepare(case);
        let labels = match &prepared.resolved {
            Ok(resolved) => Some((resolved.labels.defect_kind.clone(), resolved.labels.size_mm)),
            Err(_) => None,
        };
        errors.push(prepared.resolved.err());
        rows.push(CaseRow {
            case_index: case.index,
            case_id: case.id,
            outcome: Outcome::Failed(String::new()),
            labels,
            params: prepared.params,
            wall_s: 0.0,
            series_file: None,
        });
    }
    let whole = layout.batch(&rows)?;
    let schema = whole.schema();
    let wanted = ["case_index", "case_id", "defect_kind", "size_mm"]
        .into_iter()
        .map(str::to_string)
        .chain(plan.columns().iter().map(|c| c.name.clone()));
    let keep: Vec<usize> = wanted
        .filter_map(|name| schema.index_of(&name).ok())
        .collect();
    let kept = whole.project(&keep)?;
    let mut fields: Vec<Field> = kept
        .schema()
        .fields()
        .iter()
        .map(|f| f.as_ref().clone())
        .collect();
    fields.push(Field::new("error", arrow_schema::DataType::Utf8, true));
    let mut columns: Vec<ArrayRef> = kept.columns().to_vec();
    columns.push(Arc::new(StringArray::from(errors)));
    RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)
}

/// A results table (or any Parquet file) as the library reads it, with its
/// key-value metadata in the schema's.
#[pyfunction]
pub fn read_results(py: Python<'_>, path: PathBuf) -> PyResult<ArrowStream> {
    guarded("read_results", || {
        let table = py
            .detach(|| read_table(&path))
            .map_err(|e| sweep_error(py, &SweepError::from(e)))?;
        Ok(ArrowStream::new(table.schema, table.batches))
    })
}
