//! `bearing report` as a user runs it: a real sweep, then the real binary
//! on its table, the files it writes and its error text.

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use assert_cmd::Command;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

fn bearing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
}

/// Runs `bearing report TABLE --out OUT ARGS...`, which must succeed, and
/// returns its stdout and the `report.md` it wrote.
fn report_ok<S: AsRef<OsStr>>(table: &Path, out: &Path, args: &[S]) -> (String, String) {
    let output = bearing()
        .arg("report")
        .arg(table)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    (String::from_utf8_lossy(&output.stdout).into_owned(), md)
}

/// A five-case defect study on the 6307 with short records: kind none,
/// outer, ball x width 0.4, 0.8 mm (the healthy case is planned once).
/// `extra` adds axes.
fn spec(dir: &Path, extra: &str) -> PathBuf {
    spec_in(dir, "rigid-ring-6dof", 3000.0, extra)
}

/// The same study in another model or at another speed.
fn spec_in(dir: &Path, model: &str, speed_rpm: f64, extra: &str) -> PathBuf {
    let text = format!(
        r#"
name = "report-test"

[base]
model = "{model}"
[base.bearing]
name = "6307"
[base.operating]
speed_rpm = {speed_rpm}
radial_load_n = 2000
axial_load_n = 3000
[[base.defects]]
kind = "ball"
width_mm = 0.4
depth_mm = 0.1
[base.simulation]
settle_s = 0.01
record_s = 0.05
sample_rate_hz = 20000

[[axes]]
path = "defects[0].kind"
values = ["none", "outer", "ball"]

[[axes]]
path = "defects[0].width_mm"
values = [0.4, 0.8]
{extra}
"#
    );
    let path = dir.join("spec.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn sweep(dir: &Path, extra: &str) -> PathBuf {
    sweep_spec(dir, spec(dir, extra))
}

/// Runs a spec into `dir/results.parquet`.
fn sweep_spec(dir: &Path, spec: PathBuf) -> PathBuf {
    let table = dir.join("results.parquet");
    let status = bearing()
        .arg("sweep")
        .arg(spec)
        .arg("--out")
        .arg(&table)
        .args(["--threads", "2", "--quiet"])
        .output()
        .unwrap();
    assert!(
        table.exists(),
        "sweep wrote no table: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    table
}

/// Every row of a Parquet table as (text column values, float column values).
fn read_column(path: &Path, name: &str) -> Vec<Option<f64>> {
    let file = std::fs::File::open(path).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut out = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        let column = batch
            .column_by_name(name)
            .unwrap_or_else(|| panic!("no column {name}"));
        out.extend(column.as_primitive::<Float64Type>().iter());
    }
    out
}

fn read_text(path: &Path, name: &str) -> Vec<Option<String>> {
    let file = std::fs::File::open(path).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut out = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        let column = batch.column_by_name(name).unwrap();
        out.extend(
            column
                .as_string::<i32>()
                .iter()
                .map(|s| s.map(String::from)),
        );
    }
    out
}

fn markdown_table(markdown: &str, heading: &str) -> Vec<Vec<String>> {
    let start = markdown
        .find(heading)
        .unwrap_or_else(|| panic!("no heading `{heading}`"));
    markdown[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter(|l| !l.starts_with("| ---"))
        .map(|l| {
            l.trim()
                .trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// The PNG signature and the size in its IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

#[test]
fn a_report_of_a_real_sweep_matches_its_table() {
    let dir = tempfile::tempdir().unwrap();
    let table = sweep(dir.path(), "");
    let out = dir.path().join("report");
    let (stdout, md) = report_ok(
        &table,
        &out,
        &["--series", "defect_kind=ball&size_mm=0.8", "--copy-table"],
    );
    assert!(stdout.starts_with("wrote "));
    assert!(
        md.starts_with("# Report: report-test\n"),
        "the title is the spec's name"
    );
    assert!(md.contains("5 cases, 5 ran, 0 failed"));

    // The summary against the table, cell by cell.
    let kinds = read_text(&table, "defect_kind");
    let sizes = read_column(&table, "size_mm");
    let rows = markdown_table(&md, "## Summary by defect_kind, size_mm");
    assert_eq!(rows.len(), 1 + 5);
    for stat in [
        "pedestal_x_velocity_peak_m_per_s",
        "pedestal_y_acceleration_peak_m_per_s2",
        "pedestal_y_velocity_rms_m_per_s",
    ] {
        let values = read_column(&table, stat);
        let (_, rest) = stat.split_once('_').unwrap();
        let (axis, rest) = rest.split_once('_').unwrap();
        let (quantity, rest) = rest.split_once('_').unwrap();
        let (s, _si) = rest.split_once('_').unwrap();
        let unit = if quantity == "velocity" {
            "mm/s"
        } else {
            "mm/s²"
        };
        let title = format!("{s} {quantity} {axis} ({unit})");
        let i = rows[0]
            .iter()
            .position(|h| *h == title)
            .unwrap_or_else(|| panic!("no column `{title}`"));
        for row in &rows[1..] {
            let r = (0..kinds.len())
                .find(|&r| {
                    kinds[r].as_deref() == Some(row[0].as_str()) && sizes[r] == row[1].parse().ok()
                })
                .unwrap_or_else(|| panic!("no row {} {}", row[0], row[1]));
            let expected = values[r].unwrap() * 1e3;
            let shown: f64 = row[i].parse().unwrap();
            assert!(
                (shown - expected).abs() <= 1e-3 * expected.abs(),
                "{stat} {row:?}: {shown} vs {expected}"
            );
        }
    }

    // The re-simulated case is the table's case: same numbers.
    assert!(
        md.contains("reproduces the table's pedestal peaks and RMS values exactly"),
        "{md}"
    );
    for (name, size) in [
        ("main-effect-defect_kind", (900, 450)),
        ("main-effect-size_mm", (900, 450)),
        (
            "heatmap-defect_kind-size_mm-pedestal_y_acceleration_peak_m_per_s2",
            (900, 600),
        ),
    ] {
        assert_eq!(png_size(&out.join(format!("{name}.png"))), size, "{name}");
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("<text"), "{name}.svg");
    }
    let series: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("series-")
        })
        .collect();
    assert_eq!(series.len(), 2, "one PNG and one SVG: {series:?}");
    for csv in ["axes.csv", "summary.csv", "ratios.csv"] {
        assert!(out.join(csv).exists(), "{csv}");
    }
    assert_eq!(
        std::fs::read(out.join("results.parquet")).unwrap(),
        std::fs::read(&table).unwrap()
    );
}

#[test]
fn a_sweep_with_failed_cases_still_reports() {
    let dir = tempfile::tempdir().unwrap();
    // Ten steps are too few for any case: all of the `10` half fail.
    let table = sweep(
        dir.path(),
        "[[axes]]\npath = \"solver.max_steps\"\nvalues = [10, 5000000]\n",
    );
    let out = dir.path().join("report");
    let (_, md) = report_ok(&table, &out, &[] as &[&str]);
    assert!(md.contains("10 cases, 5 ran, 5 failed"), "{md}");
    let failed = markdown_table(&md, "## Failed cases");
    assert_eq!(failed.len(), 1 + 5);
    assert!(
        failed[0].contains(&"max_steps".to_string()),
        "the failed cases show the swept axes"
    );
    assert!(
        failed[1..].iter().all(|r| !r.last().unwrap().is_empty()),
        "each failure has its error"
    );
    assert!(out.join("failed.csv").exists());
    assert!(out.join("main-effect-max_steps.png").exists());
}

#[test]
fn bad_options_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let table = sweep(dir.path(), "");
    let out = dir.path().join("report");
    let cases: [(&[&str], &str); 4] = [
        (
            &["--by", "width_mm"],
            "error: --by: the table has no column `width_mm`; parameter columns: ",
        ),
        (
            &["--series", "0000000000000000"],
            "error: --series: no case of the table matches `0000000000000000`",
        ),
        (
            &["--heatmap-stat", "pedestal_y_jerk_peak"],
            "error: --heatmap-stat: `pedestal_y_jerk_peak` is not a statistic column",
        ),
        (
            &["--compare", "seed-1999"],
            "unknown study `seed-1999`; known: paper-6307",
        ),
    ];
    for (args, message) in cases {
        let output = bearing()
            .arg("report")
            .arg(&table)
            .arg("--out")
            .arg(&out)
            .args(args)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
    assert!(!out.join("report.md").exists());
}

/// The report's own study in `dir/rigid/` and the same study in the
/// ball-resolved model in `dir/ball/`, both tables named `results.parquet`.
fn two_models(dir: &Path) -> (PathBuf, PathBuf) {
    let (rigid, ball) = (dir.join("rigid"), dir.join("ball"));
    std::fs::create_dir_all(&rigid).unwrap();
    std::fs::create_dir_all(&ball).unwrap();
    (
        sweep(&rigid, ""),
        sweep_spec(&ball, spec_in(&ball, "ball-resolved", 3000.0, "")),
    )
}

/// The row of (kind, width) in a table's columns.
fn row_of(kinds: &[Option<String>], sizes: &[Option<f64>], kind: &str, width: f64) -> usize {
    (0..kinds.len())
        .find(|&r| kinds[r].as_deref() == Some(kind) && sizes[r] == Some(width))
        .unwrap_or_else(|| panic!("no row {kind} {width}"))
}

fn close(shown: &str, expected: f64, what: &str) {
    let shown: f64 = shown
        .parse()
        .unwrap_or_else(|_| panic!("{what}: `{shown}` is not a number"));
    assert!(
        (shown - expected).abs() <= 1e-3 * expected.abs(),
        "{what}: the report shows {shown}, the table says {expected}"
    );
}

#[test]
fn a_report_beside_another_model_shows_both_models_tables() {
    let dir = tempfile::tempdir().unwrap();
    let (rigid, ball) = two_models(dir.path());
    assert!(
        read_text(&ball, "model")
            .iter()
            .all(|m| m.as_deref() == Some("ball-resolved")),
        "the beside table's `model` column names its model"
    );
    let out = dir.path().join("report");
    let (_, md) = report_ok(
        &rigid,
        &out,
        &[
            OsStr::new("--compare"),
            OsStr::new("paper-6307"),
            OsStr::new("--beside"),
            ball.as_os_str(),
        ],
    );
    assert!(
        md.contains(
            "Beside it, in the comparison with the seed paper and under \"Models side by side\": \
             `results.parquet`, model `ball-resolved`, 5 cases, 5 ran, 0 failed."
        ),
        "{md}"
    );

    // Each model's seed table, headed by its model, the beside one right
    // after the report's own, each with its own table's numbers.
    let heading = "### Maximum pedestal (outer ring) velocity and acceleration: ";
    let own = md
        .find(&format!("{heading}`rigid-ring-6dof`"))
        .expect("the rigid-ring table");
    let other = md
        .find(&format!("{heading}`ball-resolved`"))
        .expect("the ball-resolved table");
    let ratios = md.find("### Ratios to the healthy bearing").unwrap();
    assert!(own < other && other < ratios, "{md}");
    let stats = [
        (3, "pedestal_x_velocity_peak_m_per_s"),
        (5, "pedestal_y_velocity_peak_m_per_s"),
        (7, "pedestal_x_acceleration_peak_m_per_s2"),
        (9, "pedestal_y_acceleration_peak_m_per_s2"),
    ];
    for (model, table) in [("rigid-ring-6dof", &rigid), ("ball-resolved", &ball)] {
        let rows = markdown_table(&md, &format!("{heading}`{model}`"));
        assert_eq!(rows.len(), 1 + 5, "{model}");
        let kinds = read_text(table, "defect_kind");
        let sizes = read_column(table, "size_mm");
        for row in &rows[1..] {
            let width = match row[1].as_str() {
                "—" => 0.0,
                radius => 2.0 * radius.parse::<f64>().unwrap(),
            };
            let r = row_of(&kinds, &sizes, &row[0], width);
            for (i, stat) in stats {
                let expected = read_column(table, stat)[r].unwrap() * 1e3;
                close(&row[i], expected, &format!("{model} {row:?} {stat}"));
            }
        }
    }
    assert!(out.join("seed-values.csv").exists());
    assert!(out.join("seed-values-ball-resolved.csv").exists());
    assert!(out.join("seed-comparison-ball-resolved.png").exists());

    // The findings, one verdict per model.
    let findings = markdown_table(&md, "### The seed's findings on our data");
    assert_eq!(
        findings[0][2..],
        [
            "ours: `rigid-ring-6dof`",
            "comparisons",
            "failing",
            "ours: `ball-resolved`",
            "comparisons",
            "failing"
        ]
    );
    assert_eq!(findings.len(), 1 + 3);
    assert!(md.contains("In `rigid-ring-6dof`:\n") && md.contains("In `ball-resolved`:\n"));

    // The side-by-side table: both tables' numbers and their ratio.
    let rows = markdown_table(&md, "### `ball-resolved` beside `rigid-ring-6dof`");
    assert_eq!(rows.len(), 1 + 5 * 2, "a row per group and axis");
    assert_eq!(
        rows[0][..6],
        [
            "defect_kind",
            "size_mm",
            "axis",
            "peak velocity: rigid-ring-6dof (mm/s)",
            "ball-resolved (mm/s)",
            "ratio"
        ]
    );
    let (kinds_a, sizes_a) = (
        read_text(&rigid, "defect_kind"),
        read_column(&rigid, "size_mm"),
    );
    let (kinds_b, sizes_b) = (
        read_text(&ball, "defect_kind"),
        read_column(&ball, "size_mm"),
    );
    let mut ratios_checked = 0;
    for row in &rows[1..] {
        let width: f64 = row[1].parse().unwrap();
        let ra = row_of(&kinds_a, &sizes_a, &row[0], width);
        let rb = row_of(&kinds_b, &sizes_b, &row[0], width);
        for (j, measure) in [
            "velocity_peak",
            "velocity_rms",
            "acceleration_peak",
            "acceleration_rms",
        ]
        .iter()
        .enumerate()
        {
            let (quantity, stat) = measure.split_once('_').unwrap();
            let unit = if quantity == "velocity" {
                "m_per_s"
            } else {
                "m_per_s2"
            };
            let column = format!("pedestal_{}_{quantity}_{stat}_{unit}", row[2]);
            let a = read_column(&rigid, &column)[ra].unwrap();
            let b = read_column(&ball, &column)[rb].unwrap();
            let what = format!("{row:?} {column}");
            close(&row[3 + 3 * j], a * 1e3, &what);
            close(&row[4 + 3 * j], b * 1e3, &what);
            let floor = if quantity == "velocity" { 1e-9 } else { 1e-6 };
            if a.abs() < floor || b.abs() < floor {
                assert_eq!(row[5 + 3 * j], "n/a (at round-off)", "{what}");
            } else {
                let shown: f64 = row[5 + 3 * j].parse().unwrap();
                assert!(
                    (shown - b / a).abs() <= 5e-3 * b / a,
                    "{what}: {shown} vs {}",
                    b / a
                );
                ratios_checked += 1;
            }
        }
    }
    assert!(
        ratios_checked >= 16,
        "the defect cases' ratios: {ratios_checked}"
    );
    assert!(out.join("beside-ball-resolved.csv").exists());
}

#[test]
fn bad_beside_tables_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (rigid, ball) = two_models(dir.path());
    let other_speed = dir.path().join("slow");
    std::fs::create_dir_all(&other_speed).unwrap();
    let slow = sweep_spec(
        &other_speed,
        spec_in(&other_speed, "ball-resolved", 1500.0, ""),
    );
    let missing = dir.path().join("missing.parquet");
    let not_parquet = dir.path().join("notes.parquet");
    std::fs::write(&not_parquet, "not a table\n").unwrap();
    // A time series, not a sweep's table.
    let series = dir.path().join("series.parquet");
    let case =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps/cases/cwru-6205-outer.toml");
    let status = bearing()
        .arg("simulate")
        .arg(&case)
        .arg("--series")
        .arg(&series)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );

    let out = dir.path().join("report");
    let name = |p: &Path| p.display().to_string();
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec!["--beside".into(), name(&missing)],
            format!("error: --beside: {}: No such file", name(&missing)),
        ),
        (
            vec!["--beside".into(), name(&not_parquet)],
            format!(
                "error: --beside: {}: not a readable Parquet table",
                name(&not_parquet)
            ),
        ),
        (
            vec!["--beside".into(), name(&series)],
            format!(
                "error: --beside: {}: not a results table of `bearing sweep`: it has no column `case_id`, `status`",
                name(&series)
            ),
        ),
        (
            vec!["--beside".into(), name(&slow)],
            format!(
                "error: --beside: {}: not the same study as `results.parquet`: `speed_rpm` is 3000 in `results.parquet` but 1500 in `results.parquet`",
                name(&slow)
            ),
        ),
        (
            vec!["--beside".into(), name(&ball), "--copy-table".into()],
            format!(
                "error: --copy-table: {} and {} are both named `results.parquet`",
                name(&rigid),
                name(&ball)
            ),
        ),
    ];
    for (args, message) in cases {
        let output = bearing()
            .arg("report")
            .arg(&rigid)
            .arg("--out")
            .arg(&out)
            .args(["--compare", "paper-6307"])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(&message), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?}: nothing is written");
    }
}
