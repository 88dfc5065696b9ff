//! Simulating one case and running a sweep, with the GIL released.
//!
//! A sweep runs on a thread of its own while the calling thread waits
//! without the GIL, waking a few times a second to report progress and
//! to let Python look at its signals: a Ctrl-C (or any `KeyboardInterrupt`
//! delivered to the main thread) sets the sweep's cancellation flag, the
//! cases running finish and are written, and the call raises
//! `SweepInterrupted`, leaving the parts that `resume=True` continues from.

use crate::arrow::ArrowStream;
use crate::errors::{guarded, panicked, simulation_error, sweep_error};
use crate::inputs::{Given, resolve_case, spec_failure, spec_source};
use arrow_array::{Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use bearing_sweep::one_case::{CaseRun, report_json, run_case, series_metadata};
use bearing_sweep::progress::Progress;
use bearing_sweep::series::parse_series_list;
use bearing_sweep::{CaseId, Plan, RunOptions, Shard, SweepError, SweepSummary, run_sweep};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// What `simulate` hands the Python layer: the `--json` object (JSON
/// text), the series, the envelope spectrum, the case id, the labels and
/// the resolved case (JSON text).
type Simulated = (
    String,
    Option<ArrowStream>,
    ArrowStream,
    String,
    String,
    String,
);

/// Simulates one case as `bearing simulate --json [--series]` does.
#[pyfunction]
#[pyo3(signature = (kind, text, series, channels = None))]
pub fn simulate(
    py: Python<'_>,
    kind: &str,
    text: String,
    series: bool,
    channels: Option<Vec<String>>,
) -> PyResult<Simulated> {
    let given = Given::new(kind, text)?;
    guarded("simulate", || {
        let resolved = resolve_case(py, &given)?;
        let selected = parse_series_list(channels.as_deref().unwrap_or_default())
            .map_err(|e| PyValueError::new_err(format!("channels: {e}")))?;
        let record = (series || channels.is_some()).then_some(selected.as_slice());
        let run = py
            .detach(|| catch_unwind(AssertUnwindSafe(|| run_case(&resolved, record))))
            .map_err(|p| {
                simulation_error(
                    py,
                    format!(
                        "the simulation panicked: {}",
                        bearing_sweep::panic_message(&p)
                    ),
                )
            })?
            .map_err(|e| {
                let prefix = match &given {
                    Given::Path(path) => format!("{}: ", path.display()),
                    _ => String::new(),
                };
                simulation_error(py, format!("{prefix}simulation failed: {e}"))
            })?;
        let report = report_json(&run.report, run.wall_s).to_string();
        let metadata = series_metadata(&resolved, &run.report);
        let spectrum = spectrum_stream(&run);
        let series = match run.series {
            Some(recorder) => {
                let batch = recorder
                    .into_batch(&metadata)
                    .map_err(|e| simulation_error(py, format!("the series as a table: {e}")))?;
                Some(ArrowStream::new(batch.schema(), vec![batch]))
            }
            None => None,
        };
        let json = |v: Result<String, serde_json::Error>| v.unwrap_or_default();
        Ok((
            report,
            series,
            spectrum,
            CaseId::of_resolved(&resolved.user).to_string(),
            json(serde_json::to_string(&resolved.labels)),
            json(serde_json::to_string(&resolved.user)),
        ))
    })
}

/// `frequency_hz` and `squared_envelope_m2_per_s4`, the engine's squared
/// envelope spectrum of the resonator's acceleration.
fn spectrum_stream(run: &CaseRun) -> ArrowStream {
    let unit = |name: &str, unit: &str| {
        Field::new(name, DataType::Float64, false)
            .with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]))
    };
    let schema = Arc::new(Schema::new(vec![
        unit("frequency_hz", "Hz"),
        unit("squared_envelope_m2_per_s4", "m^2/s^4"),
    ]));
    let bins = run.envelope_spectrum.len();
    let frequency: Float64Array = (0..bins)
        .map(|k| k as f64 * run.envelope_bin_width_hz)
        .collect();
    let amplitude = Float64Array::from(run.envelope_spectrum.clone());
    let batch = RecordBatch::try_new(
        schema.clone(),
        vec![Arc::new(frequency), Arc::new(amplitude)],
    )
    .expect("two float columns of one length");
    ArrowStream::new(schema, vec![batch])
}

/// How often the waiting thread wakes to report progress and look at
/// signals.
const POLL: Duration = Duration::from_millis(100);

/// Runs (or resumes) a sweep into `out`; returns its summary as JSON text.
/// `scratch`: `out` is a temporary file, so a spec that writes series
/// files beside it is refused. `progress(done, total, failed)` is called
/// on the calling thread as cases finish.
#[pyfunction]
#[pyo3(signature = (kind, text, out, threads, resume, force, scratch, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    kind: &str,
    text: String,
    out: PathBuf,
    threads: Option<usize>,
    resume: bool,
    force: bool,
    scratch: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let given = Given::new(kind, text)?;
    guarded("sweep", || {
        let source = spec_source(py, &given)?;
        let threads =
            threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let plan = py
            .detach(|| Plan::build_with_threads(&source, threads))
            .map_err(|e| spec_failure(py, &given, e))?;
        if scratch && plan.spec().series.is_some() {
            return Err(PyValueError::new_err(format!(
                "{}: its [series] writes time series files beside the table: give out=",
                source.name
            )));
        }
        let options = RunOptions {
            out,
            threads,
            shard: Shard::ALL,
            resume,
            force,
            cancel: Default::default(),
        };
        let (result, stopped) = run_watched(py, &plan, &options, progress.as_ref());
        match (stopped, result) {
            // Interrupted and cancelled: what finished is on disk.
            (Some(stop), Ok(Err(e @ SweepError::Cancelled { .. })))
                if stop.is_instance_of::<PyKeyboardInterrupt>(py) =>
            {
                Err(sweep_error(py, &e))
            }
            (Some(stop), _) => Err(stop),
            (None, Err(panic)) => Err(panicked("the sweep", &panic)),
            (None, Ok(Err(e))) => Err(sweep_error(py, &e)),
            (None, Ok(Ok(summary))) => Ok(summary_json(&summary)),
        }
    })
}

type Finish = std::thread::Result<Result<SweepSummary, SweepError>>;

/// Runs the sweep on its own thread and waits for it without the GIL;
/// returns its result and the exception (a `KeyboardInterrupt`, or one the
/// progress callback raised) that cancelled it, if any.
fn run_watched(
    py: Python<'_>,
    plan: &Plan,
    options: &RunOptions,
    progress: Option<&Bound<'_, PyAny>>,
) -> (Finish, Option<PyErr>) {
    let counters = Counters::default();
    let finished = Finished::default();
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let _finished = SetOnDrop(&finished);
            let mut reporter = CountingProgress(&counters);
            catch_unwind(AssertUnwindSafe(|| run_sweep(plan, options, &mut reporter)))
        });
        let mut stopped: Option<PyErr> = None;
        let mut shown = None;
        loop {
            let done = py.detach(|| finished.wait(POLL));
            if let (None, Some(callback)) = (&stopped, progress) {
                let now = counters.snapshot();
                if now.1 > 0 && shown != Some(now) {
                    shown = Some(now);
                    if let Err(e) = callback.call1(now) {
                        options.cancel.cancel();
                        stopped = Some(e);
                    }
                }
            }
            // After the callback, so that an interrupt during it counts now.
            if stopped.is_none()
                && let Err(e) = py.check_signals()
            {
                options.cancel.cancel();
                stopped = Some(e);
            }
            if done {
                break;
            }
        }
        // A panic is caught inside; `join` fails only if catching did.
        let result = worker.join().unwrap_or_else(Err);
        (result, stopped)
    })
}

/// Cases done, in all and failed, as the sweep reports them.
#[derive(Default)]
struct Counters {
    done: AtomicU64,
    total: AtomicU64,
    failed: AtomicU64,
}

impl Counters {
    /// `(done, total, failed)`.
    fn snapshot(&self) -> (u64, u64, u64) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
            self.failed.load(Ordering::Relaxed),
        )
    }
}

struct CountingProgress<'a>(&'a Counters);

impl Progress for CountingProgress<'_> {
    fn start(&mut self, total: u64, done: u64, failed: u64) {
        self.0.total.store(total, Ordering::Relaxed);
        self.0.done.store(done, Ordering::Relaxed);
        self.0.failed.store(failed, Ordering::Relaxed);
    }

    fn case_done(&mut self, failed: bool) {
        self.0.done.fetch_add(1, Ordering::Relaxed);
        self.0
            .failed
            .fetch_add(u64::from(failed), Ordering::Relaxed);
    }

    fn finish(&mut self) {}
}

/// Set when the sweep's thread ends, however it ends.
#[derive(Default)]
struct Finished {
    done: Mutex<bool>,
    signal: Condvar,
}

impl Finished {
    /// Waits up to `timeout`; whether the sweep has ended.
    fn wait(&self, timeout: Duration) -> bool {
        let done = self.done.lock().unwrap_or_else(|e| e.into_inner());
        let (done, _) = self
            .signal
            .wait_timeout_while(done, timeout, |done| !*done)
            .unwrap_or_else(|e| e.into_inner());
        *done
    }
}

struct SetOnDrop<'a>(&'a Finished);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        *self.0.done.lock().unwrap_or_else(|e| e.into_inner()) = true;
        self.0.signal.notify_all();
    }
}

fn summary_json(summary: &SweepSummary) -> String {
    serde_json::json!({
        "out": summary.out.display().to_string(),
        "shard_cases": summary.shard_cases,
        "already_done": summary.already_done,
        "computed": summary.computed,
        "rows": summary.rows,
        "failed": summary.failed,
        "failures": summary.failures,
        "series_dir": summary.series_dir.as_ref().map(|d| d.display().to_string()),
        "elapsed_s": summary.elapsed.as_secs_f64(),
    })
    .to_string()
}
