//! The tables of `report.md` and their CSV copies against the Parquet data.

use crate::support::{self, Case, markdown_table};
use bearing_report::{ReportOptions, Table, write_report};
use std::path::Path;

fn report(
    cases: &[Case],
    healthy_scale: f64,
    options: ReportOptions,
    dir: &Path,
) -> (Table, String) {
    let parquet = dir.join("results.parquet");
    support::table(cases, healthy_scale)
        .write_parquet(&parquet)
        .unwrap();
    let table = Table::read_parquet(&parquet).unwrap();
    let out = dir.join("report");
    let output = write_report(
        &table,
        &ReportOptions {
            source: "results.parquet".into(),
            ..options
        },
        &out,
    )
    .unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_eq!(md, output.markdown);
    (table, md)
}

fn parse(cell: &str) -> f64 {
    cell.parse()
        .unwrap_or_else(|_| panic!("`{cell}` is not a number"))
}

fn close(shown: f64, expected: f64, what: &str) {
    let tolerance = 1e-3 * expected.abs();
    assert!(
        (shown - expected).abs() <= tolerance,
        "{what}: report shows {shown}, data say {expected}"
    );
}

/// The mean of `column` over the ok rows of the Parquet table where `key`
/// columns have the given text values.
fn mean_where(table: &Table, column: &str, filter: &dyn Fn(usize) -> bool) -> Option<f64> {
    let values: Vec<f64> = (0..table.rows())
        .filter(|&r| filter(r) && table.text("status", r).as_deref() == Some("ok"))
        .filter_map(|r| table.num(column, r))
        .collect();
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

#[test]
fn swept_axes_leave_out_twin_columns() {
    let table = support::table(&support::study(&[]), 1.0);
    assert_eq!(
        bearing_report::axes::swept_axes(&table),
        ["defect_kind", "size_mm", "speed_rpm"]
    );
}

#[test]
fn summary_table_matches_the_parquet_data() {
    let dir = tempfile::tempdir().unwrap();
    let (table, md) = report(
        &support::study(&[]),
        1.0,
        ReportOptions::default(),
        dir.path(),
    );
    let rows = markdown_table(&md, "## Summary by defect_kind, size_mm, speed_rpm");
    let header = &rows[0];
    assert_eq!(
        &header[..5],
        ["defect_kind", "size_mm", "speed_rpm", "cases", "failed"]
    );
    // 1 healthy + 3 outer + 3 ball sizes, at 2 speeds.
    assert_eq!(rows.len() - 1, 14);
    let stats = [
        ("peak velocity x (mm/s)", "pedestal_x_velocity_peak_m_per_s"),
        ("peak velocity y (mm/s)", "pedestal_y_velocity_peak_m_per_s"),
        ("rms velocity x (mm/s)", "pedestal_x_velocity_rms_m_per_s"),
        (
            "peak acceleration x (mm/s²)",
            "pedestal_x_acceleration_peak_m_per_s2",
        ),
        (
            "rms acceleration y (mm/s²)",
            "pedestal_y_acceleration_rms_m_per_s2",
        ),
    ];
    for row in &rows[1..] {
        let kind = row[0].clone();
        let size = parse(&row[1]);
        let speed = parse(&row[2]);
        let filter = |r: usize| {
            table.text("defect_kind", r).as_deref() == Some(kind.as_str())
                && (table.num("size_mm", r).unwrap() - size).abs() < 1e-9
                && table.num("speed_rpm", r) == Some(speed)
        };
        let count = (0..table.rows()).filter(|&r| filter(r)).count();
        assert_eq!(row[3], count.to_string(), "cases of {kind} {size} {speed}");
        for (title, column) in stats {
            let i = header
                .iter()
                .position(|h| h == title)
                .unwrap_or_else(|| panic!("no column {title}"));
            let expected = mean_where(&table, column, &filter).unwrap() * 1e3;
            close(
                parse(&row[i]),
                expected,
                &format!("{kind} {size} {speed} {column}"),
            );
        }
    }
}

#[test]
fn ratios_are_to_the_healthy_case_of_the_same_speed() {
    let dir = tempfile::tempdir().unwrap();
    let (table, md) = report(
        &support::study(&[]),
        1.0,
        ReportOptions::default(),
        dir.path(),
    );
    let rows = markdown_table(&md, "### Ratio to the healthy case");
    let i = rows[0]
        .iter()
        .position(|h| h == "peak acceleration y ratio")
        .unwrap();
    for row in &rows[1..] {
        let (kind, size, speed) = (row[0].as_str(), parse(&row[1]), parse(&row[2]));
        let at = |k: &str, s: f64| {
            mean_where(&table, "pedestal_y_acceleration_peak_m_per_s2", &|r| {
                table.text("defect_kind", r).as_deref() == Some(k)
                    && (table.num("size_mm", r).unwrap() - s).abs() < 1e-9
                    && table.num("speed_rpm", r) == Some(speed)
            })
            .unwrap()
        };
        close(
            parse(&row[i]),
            at(kind, size) / at("none", 0.0),
            &format!("ratio {kind} {size} {speed}"),
        );
    }
    // outer, 0.8 mm wide, either speed: (1 + 0.8 * 20) / 1.
    assert!(
        rows.iter()
            .any(|r| r[0] == "outer" && r[1] == "0.8" && r[i] == "17.0")
    );
}

#[test]
fn a_healthy_case_at_round_off_gives_no_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let (_, md) = report(
        &support::study(&[]),
        1e-12,
        ReportOptions::default(),
        dir.path(),
    );
    let rows = markdown_table(&md, "### Ratio to the healthy case");
    for row in &rows[1..] {
        for cell in &row[3..] {
            assert_eq!(cell, "n/a (healthy at round-off)");
        }
    }
    assert!(md.contains("round-off floor"));
    let csv = std::fs::read_to_string(dir.path().join("report/ratios.csv")).unwrap();
    assert!(
        csv.lines()
            .nth(1)
            .unwrap()
            .ends_with("n/a-healthy-at-round-off")
    );
}

#[test]
fn csv_copies_hold_the_same_numbers_in_si() {
    let dir = tempfile::tempdir().unwrap();
    let (_, md) = report(
        &support::study(&[]),
        1.0,
        ReportOptions::default(),
        dir.path(),
    );
    let rows = markdown_table(&md, "## Summary by");
    let csv = std::fs::read_to_string(dir.path().join("report/summary.csv")).unwrap();
    let csv: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(csv.len(), rows.len());
    let j = csv[0]
        .iter()
        .position(|h| *h == "pedestal_x_acceleration_peak_m_per_s2")
        .unwrap();
    let i = rows[0]
        .iter()
        .position(|h| h == "peak acceleration x (mm/s²)")
        .unwrap();
    for (md_row, csv_row) in rows[1..].iter().zip(&csv[1..]) {
        assert_eq!(md_row[0], csv_row[0]);
        close(
            parse(&md_row[i]),
            parse(csv_row[j]) * 1e3,
            "csv vs markdown",
        );
    }
}

#[test]
fn by_groups_the_summary_and_names_a_bad_column() {
    let dir = tempfile::tempdir().unwrap();
    let options = ReportOptions {
        by: Some(vec!["defect_kind".into()]),
        ..Default::default()
    };
    let (_, md) = report(&support::study(&[]), 1.0, options, dir.path());
    let rows = markdown_table(&md, "## Summary by defect_kind");
    let kinds: Vec<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(kinds, ["none", "outer", "ball"]);
    assert_eq!(rows[2][1], "6", "outer cases");

    let table = support::table(&support::study(&[]), 1.0);
    let options = ReportOptions {
        by: Some(vec!["width_mm".into()]),
        ..Default::default()
    };
    let error = write_report(&table, &options, &dir.path().join("bad"))
        .unwrap_err()
        .to_string();
    assert!(
        error.starts_with("--by: the table has no column `width_mm`"),
        "{error}"
    );
    assert!(error.contains("size_mm"), "{error}");
    assert!(
        !dir.path().join("bad").exists(),
        "nothing is written for bad options"
    );
}

#[test]
fn failed_cases_are_listed_and_the_report_still_renders() {
    let dir = tempfile::tempdir().unwrap();
    // Both outer 0.4 mm cases fail, and one ball case.
    let cases = support::study(&[8, 9, 15]);
    let (table, md) = report(&cases, 1.0, ReportOptions::default(), dir.path());
    assert!(md.contains("18 cases, 15 ran, 3 failed"), "{md}");
    let failed = markdown_table(&md, "## Failed cases");
    assert_eq!(
        failed[0],
        [
            "case_index",
            "case_id",
            "defect_kind",
            "size_mm",
            "speed_rpm",
            "error"
        ]
    );
    let ids: Vec<&str> = failed[1..].iter().map(|r| r[1].as_str()).collect();
    let expected: Vec<String> = [8, 9, 15]
        .iter()
        .map(|&i| table.text("case_id", i).unwrap())
        .collect();
    assert_eq!(ids, expected);
    assert!(failed[1][5].starts_with("integration failed"));
    let summary = markdown_table(&md, "## Summary by");
    let outer = summary
        .iter()
        .find(|r| r[0] == "outer" && r[1] == "0.8" && r[2] == "1500")
        .unwrap();
    assert_eq!((outer[3].as_str(), outer[4].as_str()), ("1", "1"));
    assert_eq!(outer[5], "—", "a group with no case that ran has no values");
    assert!(dir.path().join("report/failed.csv").exists());
}
