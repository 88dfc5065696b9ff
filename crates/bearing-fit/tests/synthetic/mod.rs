//! Records simulated with known parameters and fitted back: the fit's
//! tests (`tests/fit.rs`) and its benchmark (`benches/fit.rs`).

use bearing_fit::{FitOptions, fit};
use bearing_sweep::one_case::run_case;
use bearing_sweep::series::parse_series;
use std::path::Path;

const BASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../sweeps/cases/cwru-6205-outer.toml"
);

/// Resonator stiffnesses of the first grid (N/m), and the truth's,
/// between two of them.
pub const STIFFNESS_GRID: [f64; 4] = [8.0e8, 8.8e8, 9.6e8, 10.4e8];
pub const TRUE_STIFFNESS: f64 = 9.4e8;
/// The records' length (s).
pub const RECORD_S: f64 = 0.5;

/// The cwru-6205-outer case with a `kind` pit `width_mm` wide, a
/// resonator of `stiffness` N/m, the cage slipping 1 % with a 0.5 %
/// fluctuation, [`RECORD_S`] records, and the data set's accelerometer floor
/// (`seed` draws the noise and the slip).
pub fn case_text(kind: &str, width_mm: f64, stiffness: f64, seed: u64) -> String {
    let text = std::fs::read_to_string(BASE).expect("the shipped case");
    let text = text
        .replace("kind = \"outer\"", &format!("kind = \"{kind}\""))
        .replace("width_mm = 0.5 ", &format!("width_mm = {width_mm} "))
        .replace(
            "resonator_stiffness_n_per_m = 8.9e8",
            &format!("resonator_stiffness_n_per_m = {stiffness:e}"),
        )
        .replace(
            "axial_load_n = 0.0",
            &format!("axial_load_n = 0.0\nslip = 0.01\nslip_std = 0.005\nslip_seed = {seed}"),
        )
        .replace("record_s = 0.5 ", &format!("record_s = {RECORD_S} "));
    // A ball pit has no angle on a raceway.
    let text = if kind == "ball" {
        text.lines()
            .filter(|line| !line.starts_with("angle_deg"))
            .collect::<Vec<_>>()
            .join("\n")
    } else {
        text
    };
    format!("{text}\n[noise]\nacceleration_rms_m_per_s2 = 0.5\nseed = {seed}\n")
}

/// Simulates the truth and writes its pedestal acceleration as a CSV
/// record.
pub fn write_record(dir: &Path, kind: &str, width_mm: f64) -> std::path::PathBuf {
    let case = dir.join("truth.toml");
    std::fs::write(&case, case_text(kind, width_mm, TRUE_STIFFNESS, 7)).unwrap();
    let resolved = bearing_case::load_case(&case).expect("the truth resolves");
    let series = parse_series("pedestal_y_acceleration").unwrap();
    let run = run_case(&resolved, Some(&series)).expect("the truth runs");
    let recorder = run.series.unwrap();
    let values = recorder.values(series[0]).unwrap();
    let mut csv = String::from("t_s,pedestal_y_acceleration\n");
    for (t, v) in recorder.time().iter().zip(values) {
        csv.push_str(&format!("{t:e},{v:e}\n"));
    }
    let path = dir.join("record.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

/// The width (mm) and resonator stiffness (N/m) fitted to a record of a
/// `kind` pit `truth_mm` wide, from the widths `grid_mm` by the
/// resonator's [`STIFFNESS_GRID`] and the refining sweeps.
pub fn fitted(kind: &str, truth_mm: f64, grid_mm: &[f64]) -> (f64, f64, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let record = write_record(dir.path(), kind, truth_mm);
    std::fs::write(dir.path().join("base.toml"), case_text(kind, 0.5, 8.9e8, 1)).unwrap();
    let list = |values: &[f64]| {
        values
            .iter()
            .map(|w| format!("{w:e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let spec = dir.path().join("fit.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"fit\"\nbase = \"base.toml\"\n\
             [[axes]]\npath = \"defects[0].width_mm\"\nvalues = [{}]\n\
             [[axes]]\npath = \"support.resonator_stiffness_n_per_m\"\nvalues = [{}]\n",
            list(grid_mm),
            list(&STIFFNESS_GRID)
        ),
    )
    .unwrap();
    let options = FitOptions {
        table: Some(dir.path().join("fit.parquet")),
        ..FitOptions::default()
    };
    let result = fit(&record, &spec, &options).expect("the fit runs");
    assert!(dir.path().join("fit.parquet").exists());
    let best = &result.json["best"]["parameters"];
    let width = best["defects[0].width_mm"].as_f64().unwrap();
    let stiffness = best["support.resonator_stiffness_n_per_m"]
        .as_f64()
        .unwrap();
    (width, stiffness, result.json)
}
