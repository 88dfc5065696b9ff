//! The model fitted to a record (`bearing fit`, `bearing_sweep.fit`,
//! docs/fit.md): a sweep over the parameters a spec names, every case
//! scored by the distance between its features and the record's
//! (`bearing_dynamics::signal::features`), then finer sweeps around the
//! best case, and the parameters of the best case with the spread of the
//! cases that score within a tolerance of it.
//!
//! The spec is an ordinary sweep spec (docs/sweep-spec.md), so a fit
//! plans, names and resolves its cases exactly as `bearing sweep` would,
//! and its table can be read beside a sweep's. The record is read as
//! `bearing analyze` reads it; its envelope band is the kurtogram's (or
//! the caller's), and every case is read in that same band, so that the
//! envelope lines of record and case are the same measurement.

mod refine;
mod table;

use bearing_dataset::record::{Record, read_record};
use bearing_dynamics::FaultFrequencies;
use bearing_dynamics::signal::diagnosis::analyze;
use bearing_dynamics::signal::features::{
    FEATURE_SCALES, Features, SPECTRUM_SCALE, distance, features, spectrum_mismatch,
};
use bearing_sweep::series::{Series, parse_series};
use bearing_sweep::{Plan, SpecSource, SweepError};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// What can go wrong; every variant names the file or the option.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    #[error(transparent)]
    Record(#[from] bearing_dataset::DatasetError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error("{0}: {1}")]
    Spec(String, String),
    #[error("{0}: {1}")]
    Table(PathBuf, String),
    #[error("{0}")]
    Option(String),
}

/// How to fit, as `bearing fit`'s options say it.
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// The record's column; `pedestal_y_acceleration` (or the only signal)
    /// by default. The cases record the same series.
    pub channel: Option<String>,
    /// The sample rate (Hz) of a record without `t_s`.
    pub fs: Option<f64>,
    /// The envelope band (Hz); `None`: the record's kurtogram's.
    pub band_hz: Option<(f64, f64)>,
    /// Cases whose score is within this of the best one's make the
    /// uncertainty (score units: scales of relative mismatch).
    pub tolerance: f64,
    /// Values of each swept axis in a refining sweep, between the best
    /// value's neighbours (odd, so that the best value is one); 0 or 1:
    /// no refining sweep.
    pub refine_points: usize,
    /// Refining sweeps at most from each start, each around the best case
    /// so far of its start (with 5 points, each halves the grid's
    /// spacing).
    pub refine_rounds: u32,
    /// The best cases of the spec's sweep each refined on their own.
    pub refine_starts: usize,
    /// Where to write the scored table (Parquet); never over a file.
    pub table: Option<PathBuf>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            channel: None,
            fs: None,
            band_hz: None,
            tolerance: DEFAULT_TOLERANCE,
            refine_points: DEFAULT_REFINE_POINTS,
            refine_rounds: DEFAULT_REFINE_ROUNDS,
            refine_starts: DEFAULT_REFINE_STARTS,
            table: None,
        }
    }
}

/// Default [`FitOptions::tolerance`].
pub const DEFAULT_TOLERANCE: f64 = 0.5;
/// Default [`FitOptions::refine_points`].
pub const DEFAULT_REFINE_POINTS: usize = 5;
/// Default [`FitOptions::refine_rounds`].
pub const DEFAULT_REFINE_ROUNDS: u32 = 3;
/// Default [`FitOptions::refine_starts`].
pub const DEFAULT_REFINE_STARTS: usize = 3;

/// One case of a fit, scored.
#[derive(Debug, Clone)]
pub struct ScoredCase {
    /// 1 for the spec's own sweep, 2 and on for the refining ones.
    pub round: u32,
    pub case_id: String,
    /// `path = value` of every axis of the spec.
    pub assignment: Vec<(String, toml::Value)>,
    /// The parameter columns of a sweep's table, user units.
    pub params: Vec<(String, bearing_case::ColumnValue)>,
    pub outcome: Result<(Features, f64), String>,
}

impl ScoredCase {
    pub fn score(&self) -> Option<f64> {
        self.outcome.as_ref().ok().map(|(_, s)| *s)
    }
}

/// A fit's result.
#[derive(Debug, Clone)]
pub struct Fit {
    pub record: Record,
    pub band_hz: (f64, f64),
    pub record_features: Features,
    /// Every case of both sweeps, in plan order, round 1 first.
    pub cases: Vec<ScoredCase>,
    /// The index in `cases` of the best-scoring case.
    pub best: usize,
    /// The JSON object of docs/fit.md.
    pub json: Value,
}

/// Fits the spec at `spec` to the record at `record_path` on the current
/// rayon pool (docs/fit.md).
pub fn fit(record_path: &Path, spec: &Path, options: &FitOptions) -> Result<Fit, FitError> {
    check_options(options)?;
    fit_source(record_path, &SpecSource::load(spec)?, options)
}

/// The options checked before anything is read or run.
fn check_options(options: &FitOptions) -> Result<(), FitError> {
    if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
        return Err(FitError::Option(format!(
            "tolerance: need a finite number >= 0, got {}",
            options.tolerance
        )));
    }
    if let Some(table) = &options.table
        && table.exists()
    {
        return Err(FitError::Table(
            table.clone(),
            "exists: a fit writes a new table and never over a file".into(),
        ));
    }
    Ok(())
}

/// [`fit`] with the spec given as a source.
pub fn fit_source(
    record_path: &Path,
    source: &SpecSource,
    options: &FitOptions,
) -> Result<Fit, FitError> {
    check_options(options)?;
    let record = read_record(record_path, options.channel.as_deref(), options.fs)?;
    let series = parse_series(&record.channel)
        .filter(|s| s.len() == 1)
        .ok_or_else(|| {
            FitError::Option(format!(
                "channel `{}`: the cases must record it, so it must be one series a case \
                 records (`pedestal_y_acceleration`, ...); give --channel",
                record.channel
            ))
        })?[0];
    let plan =
        Plan::build(source).map_err(|e| FitError::Spec(source.name.clone(), e.to_string()))?;
    let base = plan.prepare(
        plan.cases()
            .first()
            .ok_or_else(|| FitError::Spec(source.name.clone(), "the spec has no cases".into()))?,
    );
    let base = base
        .resolved
        .map_err(|e| FitError::Spec(source.name.clone(), format!("its first case: {e}")))?;
    let kinematic = FaultFrequencies::new(&base.case.geometry, base.case.operating.shaft_speed);
    let band_hz = match options.band_hz {
        Some(band) => band,
        None => analyze(&record.values, record.sample_rate, &kinematic, None, None).band_hz,
    };
    let record_features = features(&record.values, record.sample_rate, &kinematic, band_hz);

    let mut cases = score_plan(&plan, 1, series, &record_features, band_hz);
    let mut rounds = 1;
    // Each start is refined on its own: parameters that trade against
    // each other (a pit's width and the resonance both shape the
    // spectrum) leave valleys in the score, and the first grid's best
    // case may sit in the wrong one.
    for start in best_starts(&cases, options.refine_starts) {
        let mut current = start;
        for depth in 2..=options.refine_rounds + 1 {
            if options.refine_points < 2 {
                break;
            }
            let Some(refined) =
                refine::refined_source(source, &plan, &cases, current, options.refine_points)?
            else {
                break;
            };
            let refined_plan = Plan::build(&refined)
                .map_err(|e| FitError::Spec(source.name.clone(), format!("refining sweep: {e}")))?;
            let known: std::collections::HashSet<String> =
                cases.iter().map(|c| c.case_id.clone()).collect();
            let more: Vec<ScoredCase> =
                score_plan(&refined_plan, depth, series, &record_features, band_hz)
                    .into_iter()
                    .filter(|c| !known.contains(&c.case_id))
                    .collect();
            if more.is_empty() {
                // Nothing new around this start: the grid is as fine as
                // the values run allow.
                break;
            }
            let first_new = cases.len();
            cases.extend(more);
            rounds = rounds.max(depth);
            current = std::iter::once(current)
                .chain(first_new..cases.len())
                .filter(|&i| cases[i].score().is_some_and(f64::is_finite))
                .min_by(|&a, &b| {
                    let (a, b) = (cases[a].score().unwrap(), cases[b].score().unwrap());
                    a.total_cmp(&b)
                })
                .unwrap_or(current);
        }
    }
    let best = best_of(&cases).ok_or_else(|| {
        let first = cases
            .iter()
            .find_map(|c| c.outcome.as_ref().err().cloned())
            .unwrap_or_default();
        FitError::Spec(
            source.name.clone(),
            format!("no case ran (the first error: {first})"),
        )
    })?;
    if let Some(path) = &options.table {
        table::write(path, &cases, &record_features)?;
    }
    let json = fit_json(
        record_path,
        source,
        &record,
        band_hz,
        &record_features,
        &cases,
        best,
        rounds,
        options,
    );
    Ok(Fit {
        record,
        band_hz,
        record_features,
        cases,
        best,
        json,
    })
}

/// Runs and scores every case of `plan` in parallel, in plan order.
fn score_plan(
    plan: &Plan,
    round: u32,
    series: Series,
    record: &Features,
    band_hz: (f64, f64),
) -> Vec<ScoredCase> {
    let paths: Vec<String> = plan
        .spec()
        .axes
        .iter()
        .map(|a| a.path.to_string())
        .collect();
    plan.cases()
        .par_iter()
        .map(|case| {
            let prepared = plan.prepare(case);
            let assignment = paths
                .iter()
                .cloned()
                .zip(plan.assignment(case.combination))
                .collect();
            let outcome = prepared.resolved.and_then(|resolved| {
                let case = &resolved.case;
                if band_hz.1 > case.recording.sample_rate / 2.0 {
                    return Err(format!(
                        "the band's {} Hz is above the case's Nyquist frequency",
                        band_hz.1
                    ));
                }
                let run = bearing_sweep::one_case::run_case(&resolved, Some(&[series]))
                    .map_err(|e| e.to_string())?;
                let recorder = run.series.expect("asked for");
                let signal = recorder.values(series).expect("recorded");
                let kinematic = FaultFrequencies::new(&case.geometry, case.operating.shaft_speed);
                let found = features(signal, case.recording.sample_rate, &kinematic, band_hz);
                let score = distance(record, &found);
                Ok((found, score))
            });
            ScoredCase {
                round,
                case_id: case.id.to_string(),
                assignment,
                params: prepared.params,
                outcome,
            }
        })
        .collect()
}

/// The indices of the `count` lowest finite scores, lowest first.
fn best_starts(cases: &[ScoredCase], count: usize) -> Vec<usize> {
    let mut ranked: Vec<usize> = (0..cases.len())
        .filter(|&i| cases[i].score().is_some_and(f64::is_finite))
        .collect();
    ranked.sort_by(|&a, &b| {
        cases[a]
            .score()
            .unwrap()
            .total_cmp(&cases[b].score().unwrap())
    });
    ranked.truncate(count);
    ranked
}

/// The index of the lowest finite score, the first of equals.
fn best_of(cases: &[ScoredCase]) -> Option<usize> {
    (0..cases.len())
        .filter(|&i| cases[i].score().is_some_and(f64::is_finite))
        .min_by(|&a, &b| {
            let (a, b) = (cases[a].score().unwrap(), cases[b].score().unwrap());
            a.total_cmp(&b)
        })
}

fn features_json(f: &Features) -> Value {
    let mut object: serde_json::Map<String, Value> = FEATURE_SCALES
        .iter()
        .zip(f.values())
        .map(|(&(name, _), v)| (name.to_string(), json!(v)))
        .collect();
    object.insert("band_powers".into(), json!(f.band_powers));
    object.into()
}

fn number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

#[allow(clippy::too_many_arguments)]
fn fit_json(
    record_path: &Path,
    source: &SpecSource,
    record: &Record,
    band_hz: (f64, f64),
    record_features: &Features,
    cases: &[ScoredCase],
    best: usize,
    rounds: u32,
    options: &FitOptions,
) -> Value {
    let winner = &cases[best];
    let (best_features, best_score) = winner.outcome.clone().expect("the best case ran");
    let within: Vec<&ScoredCase> = cases
        .iter()
        .filter(|c| {
            c.score()
                .is_some_and(|s| s <= best_score + options.tolerance)
        })
        .collect();
    // The swept axes: those with more than one value among the cases.
    let mut uncertainty = serde_json::Map::new();
    let mut parameters = serde_json::Map::new();
    for (k, (path, value)) in winner.assignment.iter().enumerate() {
        parameters.insert(path.clone(), toml_json(value));
        let all: Vec<&toml::Value> = cases.iter().map(|c| &c.assignment[k].1).collect();
        if all.iter().all(|v| *v == all[0]) {
            continue;
        }
        let values: Vec<f64> = within
            .iter()
            .filter_map(|c| number(&c.assignment[k].1))
            .collect();
        if values.is_empty() {
            continue;
        }
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
        uncertainty.insert(
            path.clone(),
            json!({
                "min": values.iter().copied().fold(f64::INFINITY, f64::min),
                "max": values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                "mean": mean,
                "std": var.sqrt(),
            }),
        );
    }
    let failed = cases.iter().filter(|c| c.outcome.is_err()).count();
    json!({
        "record": record_path.display().to_string(),
        "channel": record.channel,
        "sample_rate_hz": record.sample_rate,
        "samples": record.values.len(),
        "spec": source.name,
        "band_hz": [band_hz.0, band_hz.1],
        "band_from": if options.band_hz.is_some() { "--band-hz" } else { "kurtogram" },
        "scales": scales_json(),
        "record_features": features_json(record_features),
        "cases": cases.len(),
        "failed": failed,
        "rounds": rounds,
        "best": {
            "case_id": winner.case_id,
            "round": winner.round,
            "score": best_score,
            "spectrum_mismatch": spectrum_mismatch(record_features, &best_features),
            "parameters": parameters,
            "features": features_json(&best_features),
        },
        "uncertainty": {
            "tolerance": options.tolerance,
            "cases_within": within.len(),
            "parameters": uncertainty,
        },
        "table": options.table.as_ref().map(|p| p.display().to_string()),
    })
}

fn scales_json() -> Value {
    let mut scales: serde_json::Map<String, Value> = FEATURE_SCALES
        .iter()
        .map(|&(name, scale)| (name.to_string(), json!(scale)))
        .collect();
    scales.insert("spectrum".into(), json!(SPECTRUM_SCALE));
    scales.into()
}

fn toml_json(value: &toml::Value) -> Value {
    match value {
        toml::Value::Float(x) => json!(x),
        toml::Value::Integer(i) => json!(i),
        toml::Value::String(s) => json!(s),
        toml::Value::Boolean(b) => json!(b),
        other => json!(other.to_string()),
    }
}
