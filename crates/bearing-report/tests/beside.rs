//! A table of the same study in another model beside the report's own:
//! both seed comparisons, each headed by its model, and the side-by-side
//! table against both Parquet files.

use crate::support::{self, markdown_table};
use bearing_report::{BesideTable, Column, ReportOptions, SeedStudy, Table, write_report};
use std::path::Path;

/// The synthetic study in `model`, every statistic times `factor`.
fn in_model(table: &Table, model: &str, factor: f64) -> Table {
    let mut out = Table::new();
    for name in table.names() {
        let column = match (name.as_str(), table.column(name).unwrap()) {
            ("model", Column::Text(v)) => Column::Text(vec![Some(model.into()); v.len()]),
            (n, Column::Num(v))
                if bearing_report::columns::role(n) == bearing_report::columns::Role::Statistic =>
            {
                Column::Num(v.iter().map(|x| x.map(|x| x * factor)).collect())
            }
            (_, c) => c.clone(),
        };
        out.push(name.clone(), column);
    }
    out.metadata = table.metadata.clone();
    out.metadata
        .insert(bearing_table::keys::MODEL.into(), model.into());
    out
}

/// Writes the rigid-ring study and a ball-resolved copy of it scaled by
/// `factor`, reads both back, and reports the first with the second beside
/// it.
fn report_beside(
    dir: &Path,
    factor: f64,
    edit: &dyn Fn(Table) -> Table,
) -> Result<(Table, Table, String), bearing_report::ReportError> {
    let own = support::table(&support::study(&[]), 1.0);
    let other = edit(in_model(&own, "ball-resolved", factor));
    let (own_path, other_path) = (dir.join("rigid.parquet"), dir.join("ball.parquet"));
    own.write_parquet(&own_path).unwrap();
    other.write_parquet(&other_path).unwrap();
    let own = Table::read_parquet(&own_path).unwrap();
    let beside = BesideTable::read(&other_path).unwrap();
    let other = beside.table.clone();
    let out = dir.join("report");
    let output = write_report(
        &own,
        &ReportOptions {
            source: "rigid.parquet".into(),
            seed: Some(SeedStudy::Paper6307),
            beside: vec![beside],
            ..ReportOptions::default()
        },
        &out,
    )?;
    Ok((own, other, output.markdown))
}

fn mean_of(table: &Table, kind: &str, width: f64, column: &str) -> f64 {
    let values: Vec<f64> = (0..table.rows())
        .filter(|&r| {
            table.text("defect_kind", r).as_deref() == Some(kind)
                && (table.num("size_mm", r).unwrap() - width).abs() < 1e-9
        })
        .filter_map(|r| table.num(column, r))
        .collect();
    values.iter().sum::<f64>() / values.len() as f64
}

fn close(cell: &str, expected: f64, what: &str) {
    let shown: f64 = cell
        .parse()
        .unwrap_or_else(|_| panic!("{what}: `{cell}` is not a number"));
    assert!(
        (shown - expected).abs() <= 1e-3 * expected.abs(),
        "{what}: the report shows {shown}, the table says {expected}"
    );
}

#[test]
fn each_model_gets_its_seed_table_headed_by_its_model() {
    let dir = tempfile::tempdir().unwrap();
    let (own, other, md) = report_beside(dir.path(), 1.5, &|t| t).unwrap();
    let heading = "### Maximum pedestal (outer ring) velocity and acceleration: ";
    let a = md.find(&format!("{heading}`rigid-ring-6dof`")).unwrap();
    let b = md.find(&format!("{heading}`ball-resolved`")).unwrap();
    assert!(a < b && b < md.find("### Ratios to the healthy bearing").unwrap());
    for (model, table) in [("rigid-ring-6dof", &own), ("ball-resolved", &other)] {
        let rows = markdown_table(&md, &format!("{heading}`{model}`"));
        assert_eq!(rows.len(), 1 + 7, "{model}");
        for row in &rows[1..] {
            let width = match row[1].as_str() {
                "—" => 0.0,
                r => 2.0 * r.parse::<f64>().unwrap(),
            };
            let expected = mean_of(
                table,
                &row[0],
                width,
                "pedestal_y_acceleration_peak_m_per_s2",
            );
            close(&row[9], expected * 1e3, &format!("{model} {row:?}"));
        }
    }
    // The findings, evaluated on each table.
    let findings = markdown_table(&md, "### The seed's findings on our data");
    assert_eq!(findings[0][2], "ours: `rigid-ring-6dof`");
    assert_eq!(findings[0][5], "ours: `ball-resolved`");
    for row in &findings[1..] {
        assert_eq!(
            row[2..5],
            row[5..8],
            "scaling every value changes no verdict"
        );
    }
    for heading in [
        "### Discussion: `rigid-ring-6dof`",
        "### Discussion: `ball-resolved`",
        "### Figure: `ball-resolved`",
        "Beside it, in the comparison with the seed paper and under \"Models side by side\": `ball.parquet`, model `ball-resolved`, 18 cases, 18 ran, 0 failed.",
        "Our sweeps run the same study in 2 models",
    ] {
        assert!(md.contains(heading), "no `{heading}`");
    }
    for file in [
        "seed-values.csv",
        "seed-values-ball-resolved.csv",
        "seed-findings.csv",
        "seed-comparison-ball-resolved.png",
        "beside-ball-resolved.csv",
    ] {
        assert!(dir.path().join("report").join(file).exists(), "{file}");
    }
}

#[test]
fn the_side_by_side_table_shows_both_tables_and_their_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let (own, other, md) = report_beside(dir.path(), 1.25, &|t| t).unwrap();
    let rows = markdown_table(&md, "### `ball-resolved` beside `rigid-ring-6dof`");
    // Grouped as the summary is, by the swept axes.
    assert_eq!(rows[0][..3], ["defect_kind", "size_mm", "speed_rpm"]);
    assert_eq!(rows[0][3], "axis");
    assert_eq!(
        rows.len(),
        1 + 14 * 2,
        "7 kinds and sizes x 2 speeds x 2 axes"
    );
    let measures = [
        "velocity_peak",
        "velocity_rms",
        "acceleration_peak",
        "acceleration_rms",
    ];
    for row in &rows[1..] {
        let width: f64 = row[1].parse().unwrap();
        let speed: f64 = row[2].parse().unwrap();
        let at = |table: &Table, column: &str| {
            let values: Vec<f64> = (0..table.rows())
                .filter(|&r| {
                    table.text("defect_kind", r).as_deref() == Some(row[0].as_str())
                        && table.num("size_mm", r) == Some(width)
                        && table.num("speed_rpm", r) == Some(speed)
                })
                .filter_map(|r| table.num(column, r))
                .collect();
            values.iter().sum::<f64>() / values.len() as f64
        };
        for (j, measure) in measures.iter().enumerate() {
            let (quantity, stat) = measure.split_once('_').unwrap();
            let unit = if quantity == "velocity" {
                "m_per_s"
            } else {
                "m_per_s2"
            };
            let column = format!("pedestal_{}_{quantity}_{stat}_{unit}", row[3]);
            let what = format!("{row:?} {column}");
            close(&row[4 + 3 * j], at(&own, &column) * 1e3, &what);
            close(&row[5 + 3 * j], at(&other, &column) * 1e3, &what);
            assert_eq!(row[6 + 3 * j], "1.25", "{what}");
        }
    }
    assert!(
        md.contains("(112 of 112 pairs), `ball-resolved` over `rigid-ring-6dof` runs from 1.25"),
        "{md}"
    );
}

#[test]
fn a_beside_table_of_another_study_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let other_load = |t: Table| {
        let mut out = Table::new();
        for name in t.names() {
            let column = match name.as_str() {
                "radial_load_n" => Column::Num(vec![Some(1000.0); t.rows()]),
                _ => t.column(name).unwrap().clone(),
            };
            out.push(name.clone(), column);
        }
        out
    };
    let error = report_beside(dir.path(), 1.0, &other_load)
        .expect_err("refused")
        .to_string();
    let path = dir.path().join("ball.parquet");
    assert!(
        error.starts_with(&format!(
            "--beside: {}: not the same study as `rigid.parquet`: `radial_load_n` is 2000 in `rigid.parquet` but 1000 in `ball.parquet`",
            path.display()
        )),
        "{error}"
    );
    assert!(!dir.path().join("report").exists());

    // Without the statistics the report needs.
    let no_stats = |t: Table| {
        let mut out = Table::new();
        for name in t.names().iter().filter(|n| !n.starts_with("pedestal_")) {
            out.push(name.clone(), t.column(name).unwrap().clone());
        }
        out
    };
    let error = report_beside(dir.path(), 1.0, &no_stats)
        .expect_err("refused")
        .to_string();
    assert!(
        error.contains(
            "ball.parquet: the table lacks the statistics `pedestal_x_velocity_peak_m_per_s`"
        ),
        "{error}"
    );
    assert!(!dir.path().join("report").exists());
}
