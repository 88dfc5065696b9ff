//! Running one case into a row, on a worker thread: resolve, simulate
//! (catching panics), check the results are finite, and write the case's
//! time series when the spec asks for them.

use crate::error::SweepError;
use crate::plan::{Plan, PlannedCase};
use crate::series::SeriesRecorder;
use crate::series_name::series_file_name;
use crate::table::{CaseRow, Outcome, TableLayout};
use bearing_dynamics::{
    Case, NoSink, SampleSink, SimulationOptions, SimulationReport, Workspace, simulate,
};
use bearing_table::keys;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::time::Instant;

/// Runs one case. The sweep uses [`CoreSimulator`]; tests substitute their
/// own to make a case fail or panic on purpose.
pub trait Simulator: Sync {
    fn simulate(
        &self,
        case: &Case,
        workspace: &mut Workspace,
        sink: &mut dyn SampleSink,
    ) -> Result<SimulationReport, String>;
}

/// `bearing_dynamics::simulate` with the default options.
pub struct CoreSimulator;

impl Simulator for CoreSimulator {
    fn simulate(
        &self,
        case: &Case,
        workspace: &mut Workspace,
        sink: &mut dyn SampleSink,
    ) -> Result<SimulationReport, String> {
        simulate(case, SimulationOptions::default(), workspace, sink).map_err(|e| e.to_string())
    }
}

/// What a worker sends to the writer.
pub(crate) enum Message {
    Row(CaseRow),
    /// An error that stops the sweep (a series file that cannot be written).
    Fatal(SweepError),
}

/// What a worker needs to run a case.
pub(crate) struct Workers<'a> {
    pub plan: &'a Plan,
    pub layout: &'a TableLayout,
    pub simulator: &'a dyn Simulator,
    pub series: Option<&'a SeriesFolder>,
}

/// Where a sweep's series files go.
pub(crate) struct SeriesFolder {
    /// The folder on disk.
    pub dir: PathBuf,
    /// The folder relative to the table's, as `series_file` records it.
    pub name: PathBuf,
}

impl Workers<'_> {
    /// Runs one case into a row; a panic anywhere in it becomes a failed
    /// row, and the worker gets a fresh workspace.
    pub(crate) fn run(
        &self,
        case: &PlannedCase,
        workspace: &mut Workspace,
        recorder: Option<&mut SeriesRecorder>,
    ) -> Message {
        let start = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| {
            self.run_inner(case, workspace, recorder)
        }));
        match result {
            Ok(Ok(mut row)) => {
                row.wall_s = start.elapsed().as_secs_f64();
                Message::Row(row)
            }
            Ok(Err(e)) => Message::Fatal(e),
            Err(panic) => {
                *workspace = Workspace::new();
                Message::Row(CaseRow {
                    case_index: case.index,
                    case_id: case.id,
                    outcome: Outcome::Failed(format!("panicked: {}", panic_message(&panic))),
                    labels: None,
                    params: catch_unwind(|| self.plan.prepare(case).params).unwrap_or_default(),
                    wall_s: start.elapsed().as_secs_f64(),
                    series_file: None,
                })
            }
        }
    }

    fn run_inner(
        &self,
        case: &PlannedCase,
        workspace: &mut Workspace,
        recorder: Option<&mut SeriesRecorder>,
    ) -> Result<CaseRow, SweepError> {
        let prepared = self.plan.prepare(case);
        let mut row = CaseRow {
            case_index: case.index,
            case_id: case.id,
            outcome: Outcome::Failed(String::new()),
            labels: None,
            params: prepared.params,
            wall_s: 0.0,
            series_file: None,
        };
        let resolved = match prepared.resolved {
            Ok(resolved) => resolved,
            Err(message) => {
                row.outcome = Outcome::Failed(format!("the case does not resolve: {message}"));
                return Ok(row);
            }
        };
        row.labels = Some((resolved.labels.defect_kind.clone(), resolved.labels.size_mm));
        let mut recorder = recorder.filter(|_| self.plan.wants_series(case));
        let simulated = {
            let mut no_sink = NoSink;
            let sink: &mut dyn SampleSink = match recorder.as_deref_mut() {
                Some(recorder) => {
                    recorder.start_case(&resolved.case);
                    recorder
                }
                None => &mut no_sink,
            };
            catch_unwind(AssertUnwindSafe(|| {
                self.simulator.simulate(&resolved.case, workspace, sink)
            }))
        };
        let result = match simulated {
            Ok(result) => result,
            Err(panic) => {
                *workspace = Workspace::new();
                Err(format!("panicked: {}", panic_message(&panic)))
            }
        };
        row.outcome = match result {
            Ok(report) => match self.layout.first_non_finite(&report) {
                Some(what) => Outcome::Failed(format!("non-finite result: {what}")),
                None => Outcome::Ok(Box::new(report)),
            },
            Err(message) => Outcome::Failed(message),
        };
        if let (Outcome::Ok(report), Some(recorder)) = (&row.outcome, recorder.as_deref()) {
            row.series_file = self.write_series(case, &resolved, report, recorder)?;
        }
        Ok(row)
    }

    fn write_series(
        &self,
        case: &PlannedCase,
        resolved: &bearing_case::ResolvedCase,
        report: &SimulationReport,
        recorder: &SeriesRecorder,
    ) -> Result<Option<String>, SweepError> {
        let Some(folder) = self.series else {
            return Ok(None);
        };
        let name = series_file_name(case.id, resolved, self.plan.series_id_digits());
        let path = folder.dir.join(&name);
        let json = |v: Result<String, serde_json::Error>| v.unwrap_or_default();
        let metadata = vec![
            (keys::CASE_ID.to_string(), case.id.to_string()),
            (keys::CASE_INDEX.to_string(), case.index.to_string()),
            (
                keys::LABELS.to_string(),
                json(serde_json::to_string(&resolved.labels)),
            ),
            (
                keys::CASE.to_string(),
                json(serde_json::to_string(&resolved.user)),
            ),
            (keys::MODEL.to_string(), report.model.name().to_string()),
            (
                keys::SPEC_SHA256.to_string(),
                self.plan.spec_sha256().to_string(),
            ),
            (
                keys::VERSION.to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
        ];
        recorder.write_parquet(&path, &metadata).map_err(|e| {
            SweepError::Write(format!("writing the series {}: {e}", path.display()))
        })?;
        Ok(Some(folder.name.join(name).to_string_lossy().into_owned()))
    }
}

/// The text of a caught panic.
pub fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}
