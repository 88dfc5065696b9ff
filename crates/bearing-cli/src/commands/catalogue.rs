//! `bearing catalogue`: the named bearings and what the catalogue assumes.

use crate::output::outln;
use bearing_dynamics::catalogue::{
    ASSUMED_DIAMETRAL_CLEARANCE, ASSUMED_ELASTIC_MODULUS, ASSUMED_GROOVE_RATIO,
    ASSUMED_POISSON_RATIO,
};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let rows = bearing_case::catalogue_json();
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{:<20} {:>2} {:>9} {:>9}  {:>7} {:>7} {:>7} {:>7}  source",
        "name",
        "Z",
        "D mm",
        "d_m mm",
        "FTF",
        "BPFO",
        "BPFI",
        "BSF"
    );
    for row in &rows {
        let o = &row["orders"];
        outln!(
            "{:<20} {:>2} {:>9.4} {:>9.4}  {:>7.4} {:>7.4} {:>7.4} {:>7.4}  {}{}",
            row["name"].as_str().unwrap_or_default(),
            row["ball_count"],
            row["ball_diameter_mm"].as_f64().unwrap_or_default(),
            row["pitch_diameter_mm"].as_f64().unwrap_or_default(),
            o["ftf"].as_f64().unwrap_or_default(),
            o["bpfo"].as_f64().unwrap_or_default(),
            o["bpfi"].as_f64().unwrap_or_default(),
            o["bsf"].as_f64().unwrap_or_default(),
            row["source"].as_str().unwrap_or_default(),
            if row["is_estimate"].as_bool() == Some(true) {
                " [estimate]"
            } else {
                ""
            },
        );
    }
    outln!(
        "\nOrders are multiples of the shaft frequency. Every entry assumes f_i = f_o = {ASSUMED_GROOVE_RATIO}, P_d = {} um, E = {} GPa, nu = {ASSUMED_POISSON_RATIO}: the data sets do not publish them; a case file can override each.",
        ASSUMED_DIAMETRAL_CLEARANCE * 1e6,
        ASSUMED_ELASTIC_MODULUS / 1e9
    );
    Ok(ExitCode::SUCCESS)
}
