//! The scored table (docs/fit.md): one row a case of both sweeps, its
//! parameter columns as a sweep's table names them, the features, the
//! spectrum's mismatch, the score, and the error of a case that did not run.

use crate::{FitError, ScoredCase};
use bearing_case::ColumnValue;
use bearing_dataset::frame::{Frame, Values};
use bearing_dynamics::signal::features::{FEATURE_SCALES, Features, spectrum_mismatch};
use std::path::Path;

/// Writes the table of `cases` to `path` (a new file).
pub(crate) fn write(path: &Path, cases: &[ScoredCase], record: &Features) -> Result<(), FitError> {
    let mut frame = Frame::default();
    frame.push(
        "round",
        "1: the spec's sweep, 2: the refining one",
        Values::Int(cases.iter().map(|c| i64::from(c.round)).collect()),
    );
    frame.push(
        "case_id",
        "the sweep's case id",
        Values::Text(cases.iter().map(|c| c.case_id.clone()).collect()),
    );
    let mut names: Vec<&str> = Vec::new();
    for case in cases {
        for (name, _) in &case.params {
            if !names.contains(&name.as_str()) {
                names.push(name);
            }
        }
    }
    for name in names {
        let cells: Vec<Option<&ColumnValue>> = cases
            .iter()
            .map(|c| c.params.iter().find(|(n, _)| n == name).map(|(_, v)| v))
            .collect();
        let values = if cells.iter().all(|v| matches!(v, Some(ColumnValue::I64(_)))) {
            Values::Int(
                cells
                    .iter()
                    .map(|v| match v {
                        Some(ColumnValue::I64(i)) => *i,
                        _ => unreachable!("all integers"),
                    })
                    .collect(),
            )
        } else if cells.iter().any(|v| matches!(v, Some(ColumnValue::Str(_)))) {
            Values::Text(
                cells
                    .iter()
                    .map(|v| match v {
                        Some(ColumnValue::Str(s)) => s.clone(),
                        Some(ColumnValue::F64(x)) => x.to_string(),
                        Some(ColumnValue::I64(i)) => i.to_string(),
                        None => String::new(),
                    })
                    .collect(),
            )
        } else {
            Values::Float(
                cells
                    .iter()
                    .map(|v| match v {
                        Some(ColumnValue::F64(x)) => *x,
                        Some(ColumnValue::I64(i)) => *i as f64,
                        _ => f64::NAN,
                    })
                    .collect(),
            )
        };
        frame.push(name, "a parameter, as a sweep's table has it", values);
    }
    for (k, &(name, scale)) in FEATURE_SCALES.iter().enumerate() {
        frame.push(
            name,
            format!("a feature of the case's record; scale {scale}"),
            Values::Float(
                cases
                    .iter()
                    .map(|c| c.outcome.as_ref().map_or(f64::NAN, |(f, _)| f.values()[k]))
                    .collect(),
            ),
        );
    }
    frame.push(
        "spectrum_mismatch",
        "the twelfth-octave spectrum's term of the score",
        Values::Float(
            cases
                .iter()
                .map(|c| {
                    c.outcome
                        .as_ref()
                        .map_or(f64::NAN, |(f, _)| spectrum_mismatch(record, f))
                })
                .collect(),
        ),
    );
    frame.push(
        "score",
        "distance to the record's features (docs/fit.md)",
        Values::Float(
            cases
                .iter()
                .map(|c| c.score().unwrap_or(f64::NAN))
                .collect(),
        ),
    );
    frame.push(
        "error",
        "why the case did not run; empty when it did",
        Values::Text(
            cases
                .iter()
                .map(|c| c.outcome.as_ref().err().cloned().unwrap_or_default())
                .collect(),
        ),
    );
    frame
        .write_parquet(path)
        .map_err(|e| FitError::Table(path.to_path_buf(), e.to_string()))
}
