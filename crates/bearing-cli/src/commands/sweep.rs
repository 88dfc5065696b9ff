//! `bearing sweep SPEC`: plan, run (or resume, or one shard of) a sweep and
//! write its table. Exit code 0 when every case is ok, 1 when some case
//! failed (the table is still complete), 2 for a bad spec, bad options or
//! an I/O error.

use anyhow::Context;
use bearing_sweep::progress::{self, format_duration};
use bearing_sweep::{Cancel, Plan, RunOptions, Shard, SpecSource, SweepSummary, run_sweep};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The sweep spec (TOML, or JSON with the same schema; format in
    /// docs/sweep-spec.md).
    spec: PathBuf,
    /// The results table [default: results/<spec name>.parquet].
    #[arg(long, value_name = "FILE.parquet")]
    out: Option<PathBuf>,
    /// Worker threads, 1 to 1024 [default: every core]; never more than
    /// the cases to run.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=bearing_sweep::MAX_THREADS as u64))]
    threads: Option<u64>,
    /// Continue an interrupted sweep from the table and its `.parts`
    /// folder: cases on disk are neither computed nor written again.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Delete an existing table and `.parts` folder and start over.
    #[arg(long)]
    force: bool,
    /// Run shard K of N (K from 0): the cases whose case_index mod N is K.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Print the plan's size and its first cases, and run nothing.
    #[arg(long)]
    dry_run: bool,
    /// Print errors only: no progress, no summary.
    #[arg(long, short)]
    quiet: bool,
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    text.parse()
}

/// Cases listed by `--dry-run`.
const SHOWN: usize = 10;

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let source = SpecSource::load(&args.spec)?;
    let threads = match args.threads {
        Some(n) => n as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    // Planning is all computation: more threads than cores only costs.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let plan = Plan::build_with_threads(&source, threads.min(cores))?;
    let out = args.out.clone().unwrap_or_else(|| default_out(&args.spec));
    let shard = args.shard.unwrap_or(Shard::ALL);
    if args.dry_run {
        let text = plan_text(&plan, &out, shard);
        crate::output::write(format_args!("{text}"))?;
        // Nothing would run: say why, as a spec error would.
        if !plan.is_empty() && plan.unresolved().len() == plan.len() {
            let why = match plan.base_error() {
                Some(error) => format!("the base case does not resolve: {error}"),
                None => format!("the first: {}", plan.unresolved()[0].1),
            };
            eprintln!(
                "error: {}: none of the {} cases resolves; {why}",
                args.spec.display(),
                plan.len()
            );
            return Ok(ExitCode::from(2));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let options = RunOptions {
        out: out.clone(),
        threads,
        shard,
        resume: args.resume,
        force: args.force,
        // Ctrl-C or SIGTERM stop the run between cases, with every
        // finished row written (`signals.rs`).
        cancel: Cancel::default(),
    };
    crate::signals::cancel_on_signal(&options.cancel);
    let mut reporter = progress::for_stderr(args.quiet);
    let summary = run_sweep(&plan, &options, reporter.as_mut())
        .with_context(|| format!("sweep {}", args.spec.display()))?;
    // Said even with --quiet: a file on disk was damaged.
    for corrupt in &summary.corrupt {
        eprintln!("warning: {corrupt}; set aside, its cases were computed again");
    }
    if !args.quiet {
        print_summary(&summary);
    }
    Ok(if summary.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `results/<spec file stem>.parquet`.
fn default_out(spec: &Path) -> PathBuf {
    let stem = spec.file_stem().unwrap_or_default().to_string_lossy();
    PathBuf::from("results").join(format!("{stem}.parquet"))
}

fn plan_text(plan: &Plan, out: &Path, shard: Shard) -> String {
    let mut text = String::new();
    let spec = plan.spec();
    let source = plan.source();
    let _ = writeln!(
        text,
        "spec      {} (sha256 {})",
        source.name,
        &plan.spec_sha256()[..12]
    );
    if let Some(name) = &spec.name {
        let _ = writeln!(text, "name      {name}");
    }
    let dropped = plan.combinations() - plan.len() as u64;
    let design = spec.design;
    let seed = match design.kind {
        bearing_sweep::DesignKind::Lhs | bearing_sweep::DesignKind::Random => {
            format!(", {} samples, seed {}", design.samples, design.seed)
        }
        _ => String::new(),
    };
    let _ = writeln!(
        text,
        "design    {}{seed}: {} combinations, {} cases ({dropped} duplicates of earlier cases dropped); cap {}",
        design.kind.name(),
        plan.combinations(),
        plan.len(),
        spec.max_cases
    );
    let cases: Vec<_> = plan.shard_cases(shard).collect();
    let _ = writeln!(text, "shard     {shard}: {} cases", cases.len());
    let _ = writeln!(
        text,
        "table     {} ({} parameter columns, {} result columns)",
        out.display(),
        plan.columns().len(),
        bearing_table::result_column_names().len()
    );
    if let Some(series) = &spec.series {
        let wanted = cases.iter().filter(|c| plan.wants_series(c)).count();
        let dir = bearing_sweep::series_name::series_dir(out, series);
        let _ = writeln!(
            text,
            "series    {} series of {wanted} cases in {}",
            series.selected.len(),
            dir.display()
        );
    }
    let _ = writeln!(text, "models    {}", plan.models().join(", "));
    let unresolved: Vec<_> = plan
        .unresolved()
        .iter()
        .filter(|(index, _)| shard.contains(*index))
        .collect();
    if !unresolved.is_empty() {
        let _ = writeln!(
            text,
            "invalid   {} of {} cases do not resolve; each becomes a failed row:",
            unresolved.len(),
            cases.len()
        );
        for (index, error) in unresolved.iter().take(SHOWN) {
            let id = plan.cases()[*index as usize].id;
            let _ = writeln!(text, "  {index:>6}  {id}  {error}");
        }
        if unresolved.len() > SHOWN {
            let _ = writeln!(text, "  ... and {} more", unresolved.len() - SHOWN);
        }
    }
    text.push_str("\nfirst cases:\n");
    for case in cases.iter().take(SHOWN) {
        let axes: Vec<String> = plan
            .describe(case)
            .into_iter()
            .map(|(path, value)| format!("{path} = {value}"))
            .collect();
        let status = match plan.prepare(case).resolved {
            Ok(_) => String::new(),
            Err(e) => format!("  [does not resolve: {e}]"),
        };
        let _ = writeln!(
            text,
            "  {:>6}  {}  {}{status}",
            case.index,
            case.id,
            axes.join(", ")
        );
    }
    if cases.len() > SHOWN {
        let _ = writeln!(text, "  ... and {} more", cases.len() - SHOWN);
    }
    text
}

fn print_summary(summary: &SweepSummary) {
    let secs = summary.elapsed.as_secs_f64();
    let rate = if secs > 0.0 {
        summary.computed as f64 / secs
    } else {
        0.0
    };
    eprintln!(
        "sweep: {} cases: {} computed in {} ({rate:.1} cases/s), {} already done; {} of {} rows failed",
        summary.shard_cases,
        summary.computed,
        format_duration(secs),
        summary.already_done,
        summary.failed,
        summary.rows
    );
    eprintln!("table: {}", summary.out.display());
    if let Some(dir) = &summary.series_dir {
        eprintln!("series: {}", dir.display());
    }
    if !summary.failures.is_empty() {
        eprintln!("failed cases:");
        for (id, error) in &summary.failures {
            eprintln!("  {id}  {error}");
        }
        if summary.failed as usize > summary.failures.len() {
            eprintln!(
                "  ... and {} more (status = 'failed' in the table)",
                summary.failed as usize - summary.failures.len()
            );
        }
    }
}
