//! `bearing`: thin glue between the command line and the library crates.
//! Each subcommand lives in `commands/`; this file only parses and
//! dispatches, and turns an error into a message and an exit code.

mod commands;
mod output;
mod signals;

use clap::{Parser, Subcommand};
use std::io::Write as _;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bearing",
    version,
    about = "Rolling-bearing vibration simulation and DOE sweeps"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one case file and print its statistics.
    Simulate(commands::simulate::Args),
    /// List the bearings known by name.
    Catalogue(commands::catalogue::Args),
    /// Run a design-of-experiment sweep into a Parquet table (exit code 1
    /// if any case failed).
    Sweep(commands::sweep::Args),
    /// Combine the tables of a sharded sweep (exit code 1 if a case is
    /// missing or duplicated).
    Merge(commands::merge::Args),
    /// Write a report of a sweep's table: report.md, CSV tables, PNG and
    /// SVG figures.
    Report(commands::report::Args),
    /// Write (and with --submit, submit) a Slurm job array of a sweep
    /// and the merge job after it.
    Slurm(commands::slurm::Args),
    /// A sweep's series as a data set: the bearing-datasets layout with
    /// windows and grouped splits, a manifest of the series files, CSV.
    Dataset(commands::dataset::Args),
    /// Analyse a measured or simulated record: statistics, the
    /// kurtogram's band, the envelope's fault lines and the slip.
    Analyze(commands::analyze::Args),
    /// Fit the model to a record: a sweep scored by its features, refined
    /// around the best case (docs/fit.md).
    Fit(commands::fit::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Catalogue(args) => commands::catalogue::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Merge(args) => commands::merge::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::Slurm(args) => commands::slurm::run(args),
        Command::Dataset(args) => commands::dataset::run(args),
        Command::Analyze(args) => commands::analyze::run(args),
        Command::Fit(args) => commands::fit::run(args),
    };
    let result = result.and_then(|code| Ok(output::flush().map(|()| code)?));
    match result {
        Ok(code) => code,
        Err(error) => match error
            .chain()
            .find_map(|c| c.downcast_ref::<output::StdoutError>())
        {
            // `| head` closed the pipe: what was asked for was printed.
            Some(e) if e.is_closed_pipe() => ExitCode::SUCCESS,
            _ => {
                // A closed stderr leaves only the exit code to tell.
                let _ = writeln!(std::io::stderr(), "error: {}", message(&error));
                ExitCode::from(2)
            }
        },
    }
}

/// The error and its causes, `: `-separated like `{:#}`, without a cause
/// that its parent's message already ends with (`path: No such file`
/// twice).
fn message(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let part = cause.to_string();
        if text.ends_with(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
