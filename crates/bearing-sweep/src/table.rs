//! The results table: one row per case, its Arrow schema, and rows to
//! record batches.
//!
//! Columns, in order (`docs/sweep-spec.md` documents each):
//! `case_index`, `case_id`, `status`, `error`, the labels `defect_kind` and
//! `size_mm`, the parameter columns of the plan (user units, named by
//! `bearing_case::flatten_user_columns`), the result columns (SI units:
//! statistics `{channel}_{quantity}_{peak,rms,p2p,crest,kurtosis}`, the
//! envelope, the characteristic frequencies, the static solution, solver
//! statistics) and `wall_s`. Every column that has a unit carries it in its
//! field metadata under `unit`. Result columns are null in a failed row.

use crate::case_id::CaseId;
use crate::columns::{ParamColumn, ParamKind};
use crate::plan::Plan;
use crate::series::all_series;
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{ArrowError, DataType, Field, Schema, SchemaRef};
use bearing_case::ColumnValue;
use bearing_dynamics::{ChannelStats, Quantity, SimulationReport};
use std::collections::HashMap;
use std::sync::Arc;

/// `status` of a case that ran to the end.
pub const STATUS_OK: &str = "ok";
/// `status` of a case that did not resolve, failed, diverged or panicked.
pub const STATUS_FAILED: &str = "failed";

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
}

impl CaseRow {
    pub fn is_ok(&self) -> bool {
        matches!(self.outcome, Outcome::Ok(_))
    }
}

/// The five statistics of a series, as named in column names.
pub const STATS: [&str; 5] = ["peak", "rms", "p2p", "crest", "kurtosis"];

fn stat(stats: &ChannelStats, name: &str) -> f64 {
    match name {
        "peak" => stats.peak,
        "rms" => stats.rms,
        "p2p" => stats.p2p,
        "crest" => stats.crest,
        _ => stats.kurtosis,
    }
}

enum Getter {
    Stat(usize, &'static str),
    Float(fn(&SimulationReport) -> f64),
    Count(fn(&SimulationReport) -> u64),
}

/// A result column: its name, unit and where its value comes from.
struct ResultColumn {
    name: String,
    unit: &'static str,
    getter: Getter,
}

/// Squared envelope spectrum of an acceleration in m/s^2.
const ENVELOPE_UNIT: &str = "m^2/s^4";

fn result_columns() -> Vec<ResultColumn> {
    let mut columns = Vec::new();
    for (series, (channel, quantity)) in all_series().enumerate() {
        for name in STATS {
            let unit = match name {
                "crest" | "kurtosis" => "1",
                _ => si_unit(quantity),
            };
            columns.push(ResultColumn {
                name: format!("{}_{}_{name}", channel.name(), quantity.name()),
                unit,
                getter: Getter::Stat(series, name),
            });
        }
    }
    let float = |name: &str, unit: &'static str, get: fn(&SimulationReport) -> f64| ResultColumn {
        name: name.to_string(),
        unit,
        getter: Getter::Float(get),
    };
    let count = |name: &str, get: fn(&SimulationReport) -> u64| ResultColumn {
        name: name.to_string(),
        unit: "1",
        getter: Getter::Count(get),
    };
    columns.extend([
        float("envelope_peak_frequency_hz", "Hz", |r| {
            r.envelope.peak_frequency_hz
        }),
        float("envelope_median", ENVELOPE_UNIT, |r| r.envelope.median),
        float("envelope_ftf", ENVELOPE_UNIT, |r| r.envelope.ftf),
        float("envelope_bpfo", ENVELOPE_UNIT, |r| r.envelope.bpfo),
        float("envelope_bpfi", ENVELOPE_UNIT, |r| r.envelope.bpfi),
        float("envelope_bsf", ENVELOPE_UNIT, |r| r.envelope.bsf),
        float("envelope_bsf2", ENVELOPE_UNIT, |r| r.envelope.bsf2),
        float("envelope_band_low_hz", "Hz", |r| r.envelope_band.0),
        float("envelope_band_high_hz", "Hz", |r| r.envelope_band.1),
        float("shaft_hz", "Hz", |r| r.frequencies.shaft),
        float("ftf_hz", "Hz", |r| r.frequencies.ftf),
        float("bpfo_hz", "Hz", |r| r.frequencies.bpfo),
        float("bpfi_hz", "Hz", |r| r.frequencies.bpfi),
        float("bsf_hz", "Hz", |r| r.frequencies.bsf),
        float("contact_stiffness_n_per_m1_5", "N/m^1.5", |r| {
            r.stiffness.combined
        }),
        float("static_max_ball_load_n", "N", |r| r.statics.max_ball_load),
        float("static_dx_m", "m", |r| r.statics.relative[0]),
        float("static_dy_m", "m", |r| r.statics.relative[1]),
        float("static_dz_m", "m", |r| r.statics.relative[2]),
        count("sample_count", |r| r.sample_count as u64),
        count("solver_steps", |r| r.solver.steps as u64),
        count("solver_rejected_steps", |r| r.solver.rejected_steps as u64),
        count("solver_rhs_evals", |r| r.solver.rhs_evals as u64),
    ]);
    columns
}

/// SI unit of a quantity as written in field metadata.
pub fn si_unit(quantity: Quantity) -> &'static str {
    crate::series::quantity_unit(quantity)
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
}

/// Columns before the parameters.
const LEADING: [&str; 6] = [
    "case_index",
    "case_id",
    "status",
    "error",
    "defect_kind",
    "size_mm",
];

impl TableLayout {
    pub fn new(plan: &Plan) -> Self {
        Self::with_params(plan.columns().to_vec())
    }

    /// The layout for these parameter columns. A parameter whose name is
    /// taken by a fixed column is left out (none of the case format's is).
    pub fn with_params(mut params: Vec<ParamColumn>) -> Self {
        let results = result_columns();
        params.retain(|p| {
            !LEADING.contains(&p.name.as_str())
                && p.name != "wall_s"
                && !results.iter().any(|r| r.name == p.name)
        });
        let mut fields = vec![
            Field::new("case_index", DataType::UInt64, false),
            Field::new("case_id", DataType::Utf8, false),
            Field::new("status", DataType::Utf8, false),
            Field::new("error", DataType::Utf8, true),
            Field::new("defect_kind", DataType::Utf8, true),
            with_unit(Field::new("size_mm", DataType::Float64, true), Some("mm")),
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
            let data_type = match r.getter {
                Getter::Count(_) => DataType::UInt64,
                _ => DataType::Float64,
            };
            fields.push(with_unit(
                Field::new(&r.name, data_type, true),
                Some(r.unit),
            ));
        }
        fields.push(with_unit(
            Field::new("wall_s", DataType::Float64, false),
            Some("s"),
        ));
        Self {
            schema: Arc::new(Schema::new(fields)),
            params,
            results,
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
            let array: ArrayRef = match r.getter {
                Getter::Stat(series, name) => {
                    Arc::new(Float64Array::from_iter(reports.iter().map(|rep| {
                        rep.map(|rep| stat(&rep.channels.stats[series], name))
                    })))
                }
                Getter::Float(get) => Arc::new(Float64Array::from_iter(
                    reports.iter().map(|rep| rep.map(get)),
                )),
                Getter::Count(get) => Arc::new(UInt64Array::from_iter(
                    reports.iter().map(|rep| rep.map(get)),
                )),
            };
            columns.push(array);
        }
        columns.push(Arc::new(Float64Array::from_iter_values(
            rows.iter().map(|r| r.wall_s),
        )));
        RecordBatch::try_new(self.schema.clone(), columns)
    }

    /// The name of the first non-finite result of a report, if any: such a
    /// case is recorded as failed.
    pub fn first_non_finite(&self, report: &SimulationReport) -> Option<String> {
        self.results.iter().find_map(|r| {
            let value = match r.getter {
                Getter::Stat(series, name) => stat(&report.channels.stats[series], name),
                Getter::Float(get) => get(report),
                Getter::Count(_) => return None,
            };
            (!value.is_finite()).then(|| format!("{} is {value}", r.name))
        })
    }
}

/// The names of the result columns, in table order.
pub fn result_column_names() -> Vec<String> {
    result_columns().into_iter().map(|c| c.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_statistics_come_channel_major() {
        let names = result_column_names();
        assert_eq!(names[0], "shaft_x_displacement_peak");
        assert_eq!(names[4], "shaft_x_displacement_kurtosis");
        assert!(names.contains(&"pedestal_y_acceleration_rms".to_string()));
        assert_eq!(names.len(), 6 * 3 * 5 + 23);
    }

    #[test]
    fn case_parameters_do_not_collide_with_fixed_columns() {
        let results = result_column_names();
        for column in bearing_case::fields::columns(2) {
            let name = column.name;
            assert!(
                !LEADING.contains(&name.as_str()) && name != "wall_s",
                "{name}"
            );
            assert!(!results.contains(&name), "{name}");
        }
    }
}
