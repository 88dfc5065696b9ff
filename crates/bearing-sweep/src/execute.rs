//! Running a plan: a rayon pool of workers, one writer, crash-safe output.
//!
//! Each worker thread owns a `Workspace` (and a series recorder) for the
//! whole sweep and takes the next case of the shard from a shared counter,
//! so cases start in plan order. Finished rows go over a channel to the
//! calling thread, the only writer: it reports progress and writes a part
//! file every `batch_cases` rows or `batch_seconds` seconds. A `kill -9`
//! therefore loses the cases in flight and at most one unwritten batch. At
//! the end the parts are combined into the output table.
//!
//! Cases are computed independently and deterministically, so every column
//! but `wall_s` is the same whatever the thread count or shard layout.
//!
//! A [`Cancel`] (Ctrl-C in a caller that catches it, the Python package's
//! `KeyboardInterrupt`) stops a run between cases rather than in the middle
//! of a batch: the workers take no new case, the ones running finish, and
//! their rows are written to a part before the run returns
//! [`SweepError::Cancelled`]. The parts folder stays, as after a `kill -9`
//! but with nothing lost, so `--resume` continues from there; the table
//! itself is only written once every case is done.

use crate::case_id::CaseId;
use crate::combine::CombinePlan;
use crate::error::SweepError;
use crate::lock::OutputLock;
use crate::plan::{Plan, PlannedCase};
use crate::progress::Progress;
use crate::resume::{Existing, existing_tables};
use crate::series::SeriesRecorder;
use crate::series_name::{series_dir, series_dir_name};
use crate::shard::Shard;
use crate::store::{list_parts, part_path, parts_dir, table_metadata, write_part};
use crate::table::{CaseRow, TableLayout};
pub use crate::worker::{CoreSimulator, Simulator};
use crate::worker::{Message, SeriesFolder, Workers};
use bearing_dynamics::Workspace;
use bearing_table::STATUS_OK;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

/// How to run a plan.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The results table.
    pub out: PathBuf,
    /// Worker threads, at least 1.
    pub threads: usize,
    pub shard: Shard,
    /// Continue from what `out` and its parts folder hold.
    pub resume: bool,
    /// Discard an existing `out` and parts folder.
    pub force: bool,
    /// Stops the run between cases when set (from any thread).
    pub cancel: Cancel,
}

/// A flag that asks a running sweep to stop; clones share it. The default
/// one is never set unless a clone of it is.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// Asks the run to stop: no case starts after this.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct SweepSummary {
    pub out: PathBuf,
    /// Cases of the plan in this run's shard.
    pub shard_cases: u64,
    /// Of those, found done on disk.
    pub already_done: u64,
    /// Computed by this run.
    pub computed: u64,
    /// Rows of the table.
    pub rows: u64,
    /// Failed rows of the table.
    pub failed: u64,
    /// `(case_id, error)` of the first failed rows, in plan order.
    pub failures: Vec<(String, String)>,
    /// Where the time series went, if the spec asks for them.
    pub series_dir: Option<PathBuf>,
    pub elapsed: Duration,
    /// The part files found corrupt by a resume (each error names its
    /// file): set aside, never combined, their cases computed again.
    pub corrupt: Vec<String>,
}

/// The most worker threads a run starts: more than any machine this runs
/// on has cores (each worker owns a workspace of a few MB, and starting
/// 100,000 threads took minutes). A run never starts more workers than it
/// has cases.
pub const MAX_THREADS: usize = 1024;

/// How often the writer looks for a cancel while it waits for rows.
const CANCEL_POLL: Duration = Duration::from_millis(200);

/// How many failures a summary lists.
const LISTED_FAILURES: usize = 20;

/// Runs (or resumes) a sweep with the core simulator.
pub fn run_sweep(
    plan: &Plan,
    options: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<SweepSummary, SweepError> {
    run_sweep_with(plan, options, progress, &CoreSimulator)
}

/// Runs (or resumes) a sweep with a given simulator.
pub fn run_sweep_with(
    plan: &Plan,
    options: &RunOptions,
    progress: &mut dyn Progress,
    simulator: &dyn Simulator,
) -> Result<SweepSummary, SweepError> {
    let started = Instant::now();
    if options.threads == 0 || options.threads > MAX_THREADS {
        return Err(SweepError::Usage(format!(
            "--threads must be 1 to {MAX_THREADS}, got {}",
            options.threads
        )));
    }
    let out = &options.out;
    // Held until the table is written, before anything on disk is read or
    // removed.
    let _lock = OutputLock::acquire(out)?;
    let parts = parts_dir(out);
    let layout = TableLayout::new(plan);
    let metadata = table_metadata(plan, options.shard);
    let Existing {
        tables: existing,
        corrupt,
    } = existing_tables(plan, options, &parts)?;
    let mut done: HashSet<CaseId> = HashSet::new();
    let mut done_failed = 0;
    for table in &existing {
        let statuses = table.strings(bearing_table::STATUS);
        for (id, status) in table.case_ids()?.iter().zip(statuses) {
            if let Ok(id) = id.parse::<CaseId>()
                && done.insert(id)
                && status != STATUS_OK
            {
                done_failed += 1;
            }
        }
    }
    let shard_cases: Vec<&PlannedCase> = plan.shard_cases(options.shard).collect();
    // Same spec, other cases: the table was written by a version with other
    // defaults or another case schema, and its rows would sit beside the
    // new ones under other ids.
    let planned: HashSet<CaseId> = shard_cases.iter().map(|c| c.id).collect();
    if let Some(foreign) = done.iter().find(|id| !planned.contains(id)) {
        let version = existing
            .iter()
            .find_map(|t| t.get(bearing_table::keys::VERSION))
            .unwrap_or("an unknown version");
        return Err(SweepError::Refused(format!(
            "cannot resume {}: it holds case {foreign}, which this plan does not have; it was written by bearing {version} (this is {}), whose cases differ. Write to another --out, or start over with --force",
            out.display(),
            env!("CARGO_PKG_VERSION")
        )));
    }
    let todo: Vec<PlannedCase> = shard_cases
        .iter()
        .filter(|c| !done.contains(&c.id))
        .map(|c| **c)
        .collect();
    let already_done = (shard_cases.len() - todo.len()) as u64;

    let series = plan.spec().series.as_ref().map(|s| SeriesFolder {
        dir: series_dir(out, s),
        name: series_dir_name(out, s),
    });
    if let Some(folder) = &series {
        std::fs::create_dir_all(&folder.dir).map_err(SweepError::io(&folder.dir))?;
    }
    progress.start(shard_cases.len() as u64, already_done, done_failed);

    let mut next_seq = list_parts(&parts)?.last().map_or(0, |(seq, _)| seq + 1);
    if !todo.is_empty() {
        if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(SweepError::io(parent))?;
        }
        std::fs::create_dir_all(&parts).map_err(SweepError::io(&parts))?;
        let workers = Workers {
            plan,
            layout: &layout,
            simulator,
            series: series.as_ref(),
        };
        let writer = Writer {
            layout: &layout,
            metadata: &metadata,
            parts: &parts,
            batch_cases: plan.spec().output.batch_cases as usize,
            batch_seconds: Duration::from_secs_f64(plan.spec().output.batch_seconds),
        };
        let written = run_cases(
            &todo,
            options.threads,
            &workers,
            &writer,
            &mut next_seq,
            &options.cancel,
            progress,
        )?;
        if written < todo.len() {
            progress.finish();
            return Err(SweepError::Cancelled {
                parts,
                done: already_done + written as u64,
                total: shard_cases.len() as u64,
            });
        }
    }
    progress.finish();

    // Combine whatever is on disk into the table, a chunk of rows at a
    // time; a finished table with nothing new is only read through.
    drop(existing);
    let part_files = list_parts(&parts)?;
    let mut sources = Vec::new();
    if out.exists() {
        sources.push(out.clone());
    }
    sources.extend(part_files.iter().map(|(_, path)| path.clone()));
    let order = CombinePlan::new(&layout.schema(), &sources, &|_| true)?;
    let rewrite = !part_files.is_empty() || !out.exists();
    let combined = order.write(rewrite.then_some(out.as_path()), &metadata, LISTED_FAILURES)?;
    if parts.exists() {
        std::fs::remove_dir_all(&parts).map_err(SweepError::io(&parts))?;
    }
    Ok(SweepSummary {
        out: out.clone(),
        shard_cases: shard_cases.len() as u64,
        already_done,
        computed: todo.len() as u64,
        rows: combined.rows,
        failed: combined.failed,
        failures: combined.failures,
        series_dir: series.map(|f| f.dir),
        elapsed: started.elapsed(),
        corrupt: corrupt.iter().map(ToString::to_string).collect(),
    })
}

/// What the writer needs to write parts.
struct Writer<'a> {
    layout: &'a TableLayout,
    metadata: &'a [(String, String)],
    parts: &'a Path,
    batch_cases: usize,
    batch_seconds: Duration,
}

impl Writer<'_> {
    fn flush(&self, pending: &mut Vec<CaseRow>, seq: &mut u64) -> Result<(), SweepError> {
        if pending.is_empty() {
            return Ok(());
        }
        pending.sort_by_key(|r| r.case_index);
        let path = part_path(self.parts, *seq);
        let batch = self
            .layout
            .batch(pending)
            .map_err(SweepError::arrow(&path))?;
        write_part(&path, self.layout.schema(), &[batch], self.metadata)?;
        *seq += 1;
        pending.clear();
        Ok(())
    }
}

/// Runs `todo` and writes its rows; returns how many were written, all of
/// them unless `cancel` was set.
fn run_cases(
    todo: &[PlannedCase],
    threads: usize,
    workers: &Workers<'_>,
    writer: &Writer<'_>,
    seq: &mut u64,
    cancel: &Cancel,
    progress: &mut dyn Progress,
) -> Result<usize, SweepError> {
    let threads = threads.min(todo.len()).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("sweep-worker-{i}"))
        .build()
        .map_err(|e| SweepError::Usage(format!("cannot start {threads} threads: {e}")))?;
    let next = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<Message>();
    std::thread::scope(|scope| {
        let (next, abort) = (&next, &abort);
        scope.spawn(move || {
            pool.broadcast(|_| {
                let sender = sender.clone();
                let mut workspace = Workspace::new();
                let mut recorder = workers
                    .plan
                    .spec()
                    .series
                    .as_ref()
                    .map(|s| SeriesRecorder::new(&s.selected));
                while !abort.load(Ordering::Relaxed) && !cancel.is_cancelled() {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(case) = todo.get(k) else { break };
                    let message = workers.run(case, &mut workspace, recorder.as_mut());
                    if sender.send(message).is_err() {
                        break;
                    }
                }
            });
            // `sender` drops here: the writer sees the channel close once
            // every worker is done.
        });

        let mut pending: Vec<CaseRow> = Vec::new();
        let mut received = 0;
        // When the oldest unwritten row arrived: no row waits longer than
        // `batch_seconds` to reach disk.
        let mut oldest: Option<Instant> = None;
        let mut fatal = None;
        loop {
            // Woken at least every `CANCEL_POLL`, so a cancel writes the
            // finished rows at once rather than when the running cases end.
            let wait = oldest
                .map_or(CANCEL_POLL, |t| {
                    writer.batch_seconds.saturating_sub(t.elapsed())
                })
                .min(CANCEL_POLL);
            match receiver.recv_timeout(wait) {
                Ok(Message::Row(row)) => {
                    received += 1;
                    progress.case_done(!row.is_ok());
                    oldest.get_or_insert_with(Instant::now);
                    pending.push(row);
                }
                Ok(Message::Fatal(e)) => {
                    fatal = Some(e);
                    break;
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            let due = pending.len() >= writer.batch_cases
                || oldest.is_some_and(|t| t.elapsed() >= writer.batch_seconds)
                || (cancel.is_cancelled() && !pending.is_empty());
            if due {
                if let Err(e) = writer.flush(&mut pending, seq) {
                    fatal = Some(e);
                    break;
                }
                oldest = None;
            }
        }
        if fatal.is_some() {
            abort.store(true, Ordering::Relaxed);
        }
        // Rows that made it here are good whatever stopped the run.
        let last = writer.flush(&mut pending, seq);
        drop(receiver);
        match (fatal, last) {
            (Some(e), _) | (None, Err(e)) => Err(e),
            (None, Ok(())) => Ok(received),
        }
    })
}
