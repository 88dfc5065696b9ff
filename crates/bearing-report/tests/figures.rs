//! Every figure a report lists exists, decodes, has its size and is not
//! blank.

use crate::support::{self, assert_png, assert_svg};
use bearing_report::series::simulate_series;
use bearing_report::{ReportOptions, write_report};
use std::path::Path;

/// A short run of the paper's ball-defect case: enough for every figure.
const SHORT_CASE: &str = r#"
[bearing]
name = "6307"
[operating]
speed_rpm = 3000
radial_load_n = 2000
axial_load_n = 3000
[[defects]]
kind = "ball"
radius_mm = 0.4
depth_mm = 0.1
[simulation]
settle_s = 0.01
record_s = 0.06
sample_rate_hz = 20000
"#;

/// The size each kind of figure is drawn at.
fn expected_size(path: &Path) -> (u32, u32) {
    let name = path.file_name().unwrap().to_string_lossy();
    if name.starts_with("main-effect-") {
        (900, 450)
    } else if name.starts_with("envelope-") {
        (900, 500)
    } else if name.starts_with("series-") {
        (1000, 1000)
    } else {
        (900, 600)
    }
}

fn check_figures(files: &[std::path::PathBuf]) -> usize {
    let mut figures = 0;
    for file in files {
        assert!(file.exists(), "{} is listed but missing", file.display());
        match file.extension().and_then(|e| e.to_str()) {
            Some("png") => {
                assert_png(file, expected_size(file));
                let svg = file.with_extension("svg");
                assert!(files.contains(&svg), "{}: no SVG twin", file.display());
                figures += 1;
            }
            Some("svg") => assert_svg(file, expected_size(file)),
            _ => {}
        }
    }
    figures
}

#[test]
fn every_figure_is_a_valid_non_blank_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let case = bearing_case::parse_case_toml(SHORT_CASE).unwrap();
    let series = simulate_series("short-ball", &case).unwrap();
    assert_eq!(series.time.len(), 1200);
    let table = support::table(&support::study(&[]), 1.0);
    let options = ReportOptions {
        source: "synthetic.parquet".into(),
        series: vec![series],
        ..Default::default()
    };
    let output = write_report(&table, &options, dir.path()).unwrap();
    // Main effects of 3 axes, one heat map, one time-series and one
    // spectrum figure.
    assert_eq!(check_figures(&output.files), 6);
    for stem in [
        "main-effect-defect_kind",
        "main-effect-size_mm",
        "main-effect-speed_rpm",
        "heatmap-defect_kind-size_mm-pedestal_y_acceleration_peak_m_per_s2",
        "series-short-ball",
        "envelope-short-ball",
    ] {
        assert!(
            output.markdown.contains(&format!("]({stem}.png)")),
            "report.md links {stem}.png"
        );
        assert!(dir.path().join(format!("{stem}.svg")).exists());
    }
    for marker in ["FTF", "BPFO", "BPFI", "BSF", "2xBSF"] {
        let svg = std::fs::read_to_string(dir.path().join("envelope-short-ball.svg")).unwrap();
        assert!(svg.contains(marker), "the spectrum marks {marker}");
    }
}

#[test]
fn a_sweep_whose_cases_all_failed_at_one_level_still_renders() {
    let dir = tempfile::tempdir().unwrap();
    // Every ball case fails.
    let fail: Vec<usize> = (12..18).collect();
    let table = support::table(&support::study(&fail), 1.0);
    let output = write_report(&table, &ReportOptions::default(), dir.path()).unwrap();
    assert_eq!(check_figures(&output.files), 4);
    assert!(output.markdown.contains("6 failed"));
}

#[test]
fn a_single_case_table_renders_without_axes() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<support::Case> = support::study(&[]).into_iter().take(1).collect();
    let table = support::table(&cases, 1.0);
    let output = write_report(&table, &ReportOptions::default(), dir.path()).unwrap();
    assert!(output.markdown.contains("No parameter varies"));
    assert_eq!(check_figures(&output.files), 0);
}
