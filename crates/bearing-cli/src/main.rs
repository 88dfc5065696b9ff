//! `bearing`: thin glue between the command line and the library crates.
//! Each subcommand lives in `commands/`; this file only parses and
//! dispatches, and turns an error into a message and an exit code.

mod commands;

use clap::{Parser, Subcommand};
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Catalogue(args) => commands::catalogue::run(args),
    };
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(2)
        }
    }
}
