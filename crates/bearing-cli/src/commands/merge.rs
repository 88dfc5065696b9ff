//! `bearing merge PARTS... --out FILE`: combine the tables of a sharded
//! sweep. Exit code 0 when every case of the plan is there exactly once, 1
//! when some are missing, duplicated or not in the plan (the merged table
//! is still written), 2 when the inputs cannot be merged.

use bearing_sweep::merge;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Shard tables, or `.parts` folders of shards that did not finish.
    #[arg(required = true, value_name = "PARTS")]
    parts: Vec<PathBuf>,
    /// The merged table.
    #[arg(long, value_name = "FILE.parquet")]
    out: PathBuf,
    /// Replace an existing --out (only a table written by bearing).
    #[arg(long)]
    force: bool,
    /// Print errors only.
    #[arg(long, short)]
    quiet: bool,
}

/// Missing or duplicated ids listed.
const LISTED: usize = 20;

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let report = merge(&args.parts, &args.out, args.force)?;
    if !args.quiet {
        for (path, rows) in &report.inputs {
            eprintln!("input: {} ({rows} rows)", path.display());
        }
        eprintln!(
            "merged: {} rows of the plan's {} cases into {}; {} missing, {} duplicated, {} unknown, {} failed",
            report.rows,
            report.plan_cases,
            report.out.display(),
            report.missing.len(),
            report.duplicates.len(),
            report.unknown.len(),
            report.failed
        );
        if !report.missing.is_empty() {
            eprintln!("missing cases (case_index case_id):");
            for (index, id) in report.missing.iter().take(LISTED) {
                eprintln!("  {index:>6}  {id}");
            }
            if report.missing.len() > LISTED {
                eprintln!("  ... and {} more", report.missing.len() - LISTED);
            }
        }
        if !report.unknown.is_empty() {
            eprintln!("case ids this plan does not have (left out; written by another version?):");
            for id in report.unknown.iter().take(LISTED) {
                eprintln!("  {id}");
            }
            if report.unknown.len() > LISTED {
                eprintln!("  ... and {} more", report.unknown.len() - LISTED);
            }
        }
        if !report.duplicates.is_empty() {
            eprintln!("duplicated case ids (the first row was kept):");
            for id in report.duplicates.iter().take(LISTED) {
                eprintln!("  {id}");
            }
            if report.duplicates.len() > LISTED {
                eprintln!("  ... and {} more", report.duplicates.len() - LISTED);
            }
        }
    }
    Ok(if report.is_complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
