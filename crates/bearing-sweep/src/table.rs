//! The results table of a plan: its Arrow schema, and rows to record
//! batches.
//!
//! The columns and their order, names, units and roles are those of
//! `bearing_table` (`docs/sweep-spec.md` documents each): the leading
//! columns, the parameter columns of the plan (user units, declared in
//! `bearing_case::fields`), the result columns (SI units), `wall_s` and,
//! when the spec writes series, `series_file`.
//! Every column that has a unit carries it in its field metadata under
//! `unit`. Result columns are null in a failed row.

use crate::case_id::CaseId;
use crate::columns::{ParamColumn, ParamKind};
use crate::plan::Plan;
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{ArrowError, DataType, Field, Schema, SchemaRef};
use bearing_case::ColumnValue;
use bearing_dynamics::SimulationReport;
use bearing_table::{
    CASE_ID, CASE_INDEX, DEFECT_KIND, ERROR, LEADING, ResultColumn, ResultValue, SERIES_FILE,
    SIZE_MM, STATUS, STATUS_FAILED, STATUS_OK, WALL_S, result_columns_with_bands,
};
use std::collections::HashMap;
use std::sync::Arc;

/// How one case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Ok(Box<SimulationReport>),
    Failed(String),
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRow {
    pub case_index: u64,
    pub case_id: CaseId,
    pub outcome: Outcome,
    /// `defect_kind` and `size_mm` of a case that resolved.
    pub labels: Option<(String, f64)>,
    pub params: Vec<(String, ColumnValue)>,
    pub wall_s: f64,
    /// The case's series file, relative to the table's folder, when one
    /// was written.
    pub series_file: Option<String>,
}

impl CaseRow {
    pub fn is_ok(&self) -> bool {
        matches!(self.outcome, Outcome::Ok(_))
    }
}

fn with_unit(field: Field, unit: Option<&str>) -> Field {
    match unit {
        Some(unit) => field.with_metadata(HashMap::from([("unit".to_string(), unit.to_string())])),
        None => field,
    }
}

/// The table's columns for one plan.
pub struct TableLayout {
    schema: SchemaRef,
    params: Vec<ParamColumn>,
    results: Vec<ResultColumn>,
    series_file: bool,
}

impl TableLayout {
    pub fn new(plan: &Plan) -> Self {
        Self::build(
            plan.columns().to_vec(),
            plan.spec().series.is_some(),
            plan.velocity_bands(),
        )
    }

    /// The layout for these parameter columns, without `series_file` and
    /// bands of its own.
    pub fn with_params(params: Vec<ParamColumn>) -> Self {
        Self::build(params, false, &[])
    }

    /// A parameter whose name is taken by a fixed column is left out (none
    /// of the case format's is). `bands`: the velocity bands the plan's
    /// cases list, each a column after the ISO 15242 ones.
    fn build(mut params: Vec<ParamColumn>, series_file: bool, bands: &[[f64; 2]]) -> Self {
        let results = result_columns_with_bands(bands);
        params.retain(|p| {
            !LEADING.contains(&p.name.as_str())
                && p.name != WALL_S
                && p.name != SERIES_FILE
                && !results.iter().any(|r| r.name == p.name)
        });
        let mut fields = vec![
            Field::new(CASE_INDEX, DataType::UInt64, false),
            Field::new(CASE_ID, DataType::Utf8, false),
            Field::new(STATUS, DataType::Utf8, false),
            Field::new(ERROR, DataType::Utf8, true),
            Field::new(DEFECT_KIND, DataType::Utf8, true),
            with_unit(
                Field::new(SIZE_MM, DataType::Float64, true),
                Some(bearing_case::units::MM.symbol),
            ),
        ];
        for p in &params {
            let data_type = match p.kind {
                ParamKind::Float => DataType::Float64,
                ParamKind::Int => DataType::Int64,
                ParamKind::Text => DataType::Utf8,
            };
            let unit = p.unit.is_some().then_some(p.unit.symbol);
            fields.push(with_unit(Field::new(&p.name, data_type, true), unit));
        }
        for r in &results {
            let data_type = match r.value {
                ResultValue::Count(_) => DataType::UInt64,
                _ => DataType::Float64,
            };
            fields.push(with_unit(
                Field::new(&r.name, data_type, true),
                Some(r.unit.symbol),
            ));
        }
        fields.push(with_unit(
            Field::new(WALL_S, DataType::Float64, false),
            Some(bearing_case::units::S.symbol),
        ));
        if series_file {
            fields.push(Field::new(SERIES_FILE, DataType::Utf8, true));
        }
        Self {
            schema: Arc::new(Schema::new(fields)),
            params,
            results,
            series_file,
        }
    }

    pub fn schema(&self) -> SchemaRef {
        self.schema.clone()
    }

    /// Rows as one record batch, in the given order.
    pub fn batch(&self, rows: &[CaseRow]) -> Result<RecordBatch, ArrowError> {
        let mut columns: Vec<ArrayRef> = Vec::with_capacity(self.schema.fields().len());
        columns.push(Arc::new(UInt64Array::from_iter_values(
            rows.iter().map(|r| r.case_index),
        )));
        columns.push(Arc::new(StringArray::from_iter_values(
            rows.iter().map(|r| r.case_id.to_string()),
        )));
        columns.push(Arc::new(StringArray::from_iter_values(
            rows.iter()
                .map(|r| if r.is_ok() { STATUS_OK } else { STATUS_FAILED }),
        )));
        columns.push(Arc::new(StringArray::from_iter(rows.iter().map(
            |r| match &r.outcome {
                Outcome::Failed(message) => Some(message.as_str()),
                Outcome::Ok(_) => None,
            },
        ))));
        columns.push(Arc::new(StringArray::from_iter(
            rows.iter().map(|r| r.labels.as_ref().map(|l| l.0.as_str())),
        )));
        columns.push(Arc::new(Float64Array::from_iter(
            rows.iter().map(|r| r.labels.as_ref().map(|l| l.1)),
        )));

        let lookups: Vec<HashMap<&str, &ColumnValue>> = rows
            .iter()
            .map(|r| r.params.iter().map(|(k, v)| (k.as_str(), v)).collect())
            .collect();
        for p in &self.params {
            let cell = |i: usize| lookups[i].get(p.name.as_str()).copied();
            let array: ArrayRef =
                match p.kind {
                    ParamKind::Float => Arc::new(Float64Array::from_iter((0..rows.len()).map(
                        |i| match cell(i) {
                            Some(ColumnValue::F64(v)) => Some(*v),
                            Some(ColumnValue::I64(v)) => Some(*v as f64),
                            _ => None,
                        },
                    ))),
                    ParamKind::Int => Arc::new(Int64Array::from_iter((0..rows.len()).map(|i| {
                        match cell(i) {
                            Some(ColumnValue::I64(v)) => Some(*v),
                            _ => None,
                        }
                    }))),
                    ParamKind::Text => Arc::new(StringArray::from_iter((0..rows.len()).map(|i| {
                        cell(i).map(|v| match v {
                            ColumnValue::Str(s) => s.clone(),
                            ColumnValue::F64(x) => x.to_string(),
                            ColumnValue::I64(x) => x.to_string(),
                        })
                    }))),
                };
            columns.push(array);
        }

        let reports: Vec<Option<&SimulationReport>> = rows
            .iter()
            .map(|r| match &r.outcome {
                Outcome::Ok(report) => Some(report.as_ref()),
                Outcome::Failed(_) => None,
            })
            .collect();
        for r in &self.results {
            let array: ArrayRef = match r.value {
                ResultValue::Statistic(statistic) => Arc::new(Float64Array::from_iter(
                    reports
                        .iter()
                        .map(|rep| rep.map(|rep| statistic.value(rep))),
                )),
                ResultValue::Float(get) => Arc::new(Float64Array::from_iter(
                    reports.iter().map(|rep| rep.map(get)),
                )),
                ResultValue::Count(get) => Arc::new(UInt64Array::from_iter(
                    reports.iter().map(|rep| rep.map(get)),
                )),
                // Null where the case does not list the band.
                ResultValue::Band([low, high]) => {
                    Arc::new(Float64Array::from_iter(reports.iter().map(|rep| {
                        rep.and_then(|rep| {
                            rep.velocity_bands
                                .iter()
                                .find(|b| b.low_hz == low && b.high_hz == high)
                                .map(|b| b.rms)
                        })
                    })))
                }
            };
            columns.push(array);
        }
        columns.push(Arc::new(Float64Array::from_iter_values(
            rows.iter().map(|r| r.wall_s),
        )));
        if self.series_file {
            columns.push(Arc::new(StringArray::from_iter(
                rows.iter().map(|r| r.series_file.as_deref()),
            )));
        }
        RecordBatch::try_new(self.schema.clone(), columns)
    }

    /// The name of the first non-finite result of a report, if any: such a
    /// case is recorded as failed.
    pub fn first_non_finite(&self, report: &SimulationReport) -> Option<String> {
        first_non_finite_of(&self.results, report)
    }
}

/// The first of `results` that is not finite in `report`, named with its
/// value; counts are always finite, and a band the case does not report
/// or cannot (past the Nyquist frequency) is NaN by design.
pub(crate) fn first_non_finite_of(
    results: &[ResultColumn],
    report: &SimulationReport,
) -> Option<String> {
    results.iter().find_map(|r| {
        if matches!(r.value, ResultValue::Count(_) | ResultValue::Band(_)) {
            return None;
        }
        let value = r.float(report);
        (!value.is_finite()).then(|| format!("{} is {value}", r.name))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_parameters_do_not_collide_with_fixed_columns() {
        let results = bearing_table::result_column_names();
        for column in bearing_case::fields::columns(2) {
            let name = column.name;
            assert!(
                !LEADING.contains(&name.as_str()) && name != WALL_S && name != SERIES_FILE,
                "{name}"
            );
            assert!(!results.contains(&name), "{name}");
        }
    }
}
