//! A sweep's series as a data set: `bearing dataset export` and
//! `bearing dataset manifest` (docs/datasets.md), the same library calls.

use crate::arrow::ArrowStream;
use crate::errors::{dataset_error, guarded};
use bearing_dataset::split::SplitOptions;
use bearing_dataset::{DatasetError, ExportOptions, export, read_sweep};
use pyo3::prelude::*;
use std::path::PathBuf;

/// Writes the sweep of the table `results` as `root/NAME/` in the
/// bearing-datasets layout; returns the JSON of what was written (`dir`,
/// `n_recordings`, `n_signals`).
#[pyfunction]
#[pyo3(signature = (results, root, name, window, split_by, fractions, seed, series_dir))]
#[allow(clippy::too_many_arguments)]
pub fn export_dataset(
    py: Python<'_>,
    results: PathBuf,
    root: PathBuf,
    name: Option<String>,
    window: Option<usize>,
    split_by: Option<String>,
    fractions: [f64; 3],
    seed: u64,
    series_dir: Option<PathBuf>,
) -> PyResult<String> {
    guarded("export_dataset", || {
        let exported = py.detach(|| {
            let sweep = read_sweep(&results, series_dir.as_deref())?;
            let name = name.or_else(|| sweep.name.clone()).ok_or_else(|| {
                DatasetError::Option("name: the spec has no name; name the data set".into())
            })?;
            let split = match split_by {
                Some(by) => Some((by, SplitOptions::new(fractions, seed)?)),
                None => None,
            };
            let options = ExportOptions {
                name,
                window,
                split,
            };
            export(&sweep, &root, &options)
        });
        let exported = exported.map_err(|e| dataset_error(py, &e))?;
        Ok(serde_json::json!({
            "dir": exported.dir.display().to_string(),
            "n_recordings": exported.n_recordings,
            "n_signals": exported.n_signals,
        })
        .to_string())
    })
}

/// The manifest of the table's series files, one row per file.
#[pyfunction]
#[pyo3(signature = (results, series_dir))]
pub fn series_manifest(
    py: Python<'_>,
    results: PathBuf,
    series_dir: Option<PathBuf>,
) -> PyResult<ArrowStream> {
    guarded("series_manifest", || {
        let batch = py.detach(|| {
            let sweep = read_sweep(&results, series_dir.as_deref())?;
            bearing_dataset::manifest::series_manifest(&sweep)
                .to_batch()
                .map_err(DatasetError::arrow(&results))
        });
        let batch = batch.map_err(|e| dataset_error(py, &e))?;
        Ok(ArrowStream::new(batch.schema(), vec![batch]))
    })
}

/// `bearing analyze RECORD`: the JSON object of docs/analyze.md.
#[pyfunction]
#[pyo3(signature = (record, bearing, speed_rpm, fs, channel, band_hz))]
pub fn analyze(
    py: Python<'_>,
    record: PathBuf,
    bearing: String,
    speed_rpm: Option<f64>,
    fs: Option<f64>,
    channel: Option<String>,
    band_hz: Option<(f64, f64)>,
) -> PyResult<String> {
    guarded("analyze", || {
        let analyzed = py.detach(|| {
            let options = bearing_dataset::analysis::AnalyzeOptions {
                bearing: &bearing,
                speed_rpm,
                fs,
                channel: channel.as_deref(),
                band_hz,
            };
            bearing_dataset::analysis::analyze_file(&record, &options)
        });
        match analyzed {
            Ok(done) => Ok(done.json.to_string()),
            // A record that is not what it should be is a bad argument.
            Err(e @ DatasetError::Invalid(..)) => {
                Err(pyo3::exceptions::PyValueError::new_err(e.to_string()))
            }
            Err(e) => Err(dataset_error(py, &e)),
        }
    })
}

/// `bearing fit RECORD --spec SPEC`: the JSON object of docs/fit.md.
#[pyfunction]
#[pyo3(signature = (record, spec, channel, fs, band_hz, tolerance, refine_points, refine_rounds, refine_starts, out, threads))]
#[allow(clippy::too_many_arguments)]
pub fn fit(
    py: Python<'_>,
    record: PathBuf,
    spec: PathBuf,
    channel: Option<String>,
    fs: Option<f64>,
    band_hz: Option<(f64, f64)>,
    tolerance: f64,
    refine_points: usize,
    refine_rounds: u32,
    refine_starts: usize,
    out: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<String> {
    use bearing_fit::FitError;
    guarded("fit", || {
        let options = bearing_fit::FitOptions {
            channel,
            fs,
            band_hz,
            tolerance,
            refine_points,
            refine_rounds,
            refine_starts,
            table: out,
        };
        let fitted = py.detach(|| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads.unwrap_or(0))
                .build()
                .map_err(|e| FitError::Option(e.to_string()))?;
            pool.install(|| bearing_fit::fit(&record, &spec, &options))
        });
        match fitted {
            Ok(done) => Ok(done.json.to_string()),
            Err(FitError::Record(e @ DatasetError::Invalid(..))) => {
                Err(pyo3::exceptions::PyValueError::new_err(e.to_string()))
            }
            Err(FitError::Record(e)) => Err(dataset_error(py, &e)),
            Err(FitError::Sweep(e)) => Err(crate::errors::sweep_error(py, &e)),
            Err(e) => Err(pyo3::exceptions::PyValueError::new_err(e.to_string())),
        }
    })
}
