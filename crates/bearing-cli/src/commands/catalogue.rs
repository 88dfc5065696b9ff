//! `bearing catalogue`: the named bearings and what the catalogue assumes.

use bearing_dynamics::FaultFrequencies;
use bearing_dynamics::catalogue::{
    ASSUMED_DIAMETRAL_CLEARANCE, ASSUMED_ELASTIC_MODULUS, ASSUMED_GROOVE_RATIO,
    ASSUMED_POISSON_RATIO, CATALOGUE,
};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let rows: Vec<serde_json::Value> = CATALOGUE
        .iter()
        .map(|entry| {
            let geometry = entry.geometry();
            // Orders: frequencies per unit shaft frequency.
            let orders = FaultFrequencies::new(&geometry, 2.0 * std::f64::consts::PI);
            serde_json::json!({
                "name": entry.name,
                "source": entry.source,
                "is_estimate": entry.is_estimate,
                "ball_count": entry.ball_count,
                "ball_diameter_mm": entry.ball_diameter * 1e3,
                "pitch_diameter_mm": entry.pitch_diameter * 1e3,
                "contact_angle_deg": entry.contact_angle.to_degrees(),
                "orders": {"ftf": orders.ftf, "bpfo": orders.bpfo, "bpfi": orders.bpfi, "bsf": orders.bsf},
            })
        })
        .collect();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{:<20} {:>2} {:>9} {:>9}  {:>7} {:>7} {:>7} {:>7}  source",
        "name", "Z", "D mm", "d_m mm", "FTF", "BPFO", "BPFI", "BSF"
    );
    for row in &rows {
        let o = &row["orders"];
        println!(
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
    println!(
        "\nOrders are multiples of the shaft frequency. Every entry assumes f_i = f_o = {ASSUMED_GROOVE_RATIO}, P_d = {} um, E = {} GPa, nu = {ASSUMED_POISSON_RATIO}: the data sets do not publish them; a case file can override each.",
        ASSUMED_DIAMETRAL_CLEARANCE * 1e6,
        ASSUMED_ELASTIC_MODULUS / 1e9
    );
    Ok(ExitCode::SUCCESS)
}
