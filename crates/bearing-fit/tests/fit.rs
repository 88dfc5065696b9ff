//! Synthetic truth: records simulated with known parameters under the
//! data-set noise floor, fitted back (issue 28, docs/fit.md).

mod synthetic;

use bearing_fit::{FitOptions, fit};
use synthetic::{TRUE_STIFFNESS, fitted};

/// Width within 10 %, and with `resonance`, the resonance frequency
/// (`sqrt(k / m)`) within 2 %.
fn assert_recovered(kind: &str, truth_mm: f64, grid_mm: &[f64], resonance: bool) {
    let (width, stiffness, json) = fitted(kind, truth_mm, grid_mm);
    let frequency_error = (stiffness / TRUE_STIFFNESS).sqrt() - 1.0;
    println!(
        "{kind} {truth_mm} mm: fitted {width} mm, resonance {:+.2} %, {} cases, score {}",
        100.0 * frequency_error,
        json["cases"],
        json["best"]["score"]
    );
    assert!(
        (width / truth_mm - 1.0).abs() < 0.10,
        "{kind}: truth {truth_mm} mm, fitted {width} mm: {json}"
    );
    assert!(
        !resonance || frequency_error.abs() < 0.02,
        "{kind}: resonance off by {:.2} %: {json}",
        100.0 * frequency_error
    );
    assert_eq!(json["failed"], 0, "{json}");
}

// Neither truth is on the first grid: the refining sweeps find it. An
// outer pit's impacts are alike, and the spectrum places the resonance;
// an inner or a ball pit's swing with the load zone from segment to
// segment, and a record's spectrum does not pin the resonance to 2 %
// (docs/fit.md): their resonance is printed, not held.

#[test]
fn an_outer_pit_s_width_and_the_resonance_are_recovered_at_two_sizes() {
    assert_recovered("outer", 0.62, &[0.3, 0.45, 0.6, 0.75, 0.9], true);
    assert_recovered("outer", 0.33, &[0.2, 0.3, 0.4, 0.5, 0.6], true);
}

#[test]
fn an_inner_pit_s_width_is_recovered_at_two_sizes() {
    assert_recovered("inner", 0.62, &[0.3, 0.45, 0.6, 0.75, 0.9], false);
    assert_recovered("inner", 0.33, &[0.2, 0.3, 0.4, 0.5, 0.6], false);
}

#[test]
fn a_ball_pit_s_width_is_recovered_at_two_sizes() {
    assert_recovered("ball", 0.62, &[0.3, 0.45, 0.6, 0.75, 0.9], false);
    assert_recovered("ball", 0.33, &[0.2, 0.3, 0.4, 0.5, 0.6], false);
}

#[test]
fn a_fit_never_writes_over_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("fit.parquet");
    std::fs::write(&table, "not ours").unwrap();
    let options = FitOptions {
        table: Some(table.clone()),
        ..FitOptions::default()
    };
    let error = fit(
        &dir.path().join("record.csv"),
        &dir.path().join("fit.toml"),
        &options,
    )
    .unwrap_err()
    .to_string();
    assert!(
        error.contains("fit.parquet") && error.contains("never over a file"),
        "{error}"
    );
    assert_eq!(std::fs::read_to_string(&table).unwrap(), "not ours");
}
