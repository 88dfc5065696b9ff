//! `bearing simulate` as a user runs it: the real binary, its stdout, its
//! exit code and its error text.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bearing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
}

/// `bearing simulate CASE --json`, which must succeed: its stdout and the
/// object parsed from it.
fn simulate_json(case: &Path) -> (String, serde_json::Value) {
    let output = bearing()
        .arg("simulate")
        .arg(case)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8(output.stdout).unwrap();
    let value = serde_json::from_str(&stdout).unwrap();
    (stdout, value)
}

fn short_case(dir: &Path, defect: &str) -> PathBuf {
    let text = format!(
        r#"
[bearing]
name = "6205"
[operating]
speed_rpm = 1797
radial_load_n = 500
{defect}
[simulation]
settle_s = 0.01
record_s = 0.05
"#
    );
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn json_output_is_one_object_with_every_documented_field() {
    let case = workspace_root().join("sweeps/cases/cwru-6205-outer.toml");
    let (stdout, v) = simulate_json(&case);
    assert_eq!(
        stdout.trim().lines().count(),
        1,
        "one JSON object on one line"
    );
    for key in ["shaft", "ftf", "bpfo", "bpfi", "bsf"] {
        assert!(v["frequencies_hz"][key].is_f64(), "frequencies_hz.{key}");
    }
    for key in ["inner", "outer", "combined"] {
        assert!(v["stiffness"][key].is_f64(), "stiffness.{key}");
    }
    assert!((v["static"]["max_ball_load_n"].as_f64().unwrap() - 269.869).abs() < 1e-2);
    let shaft = v["static"]["shaft_displacement_m"].as_array().unwrap();
    assert_eq!(shaft.len(), 3);
    assert!((shaft[1].as_f64().unwrap() + 1.49571e-5).abs() < 1e-9);
    for channel in [
        "pedestal_x",
        "pedestal_y",
        "shaft_x",
        "shaft_y",
        "shaft_z",
        "resonator_y",
    ] {
        for quantity in ["displacement", "velocity", "acceleration"] {
            for stat in ["peak", "rms", "p2p", "crest", "kurtosis"] {
                assert!(
                    v["channels"][channel][quantity][stat].is_f64(),
                    "channels.{channel}.{quantity}.{stat}"
                );
            }
        }
    }
    for key in [
        "peak_frequency_hz",
        "median",
        "ftf",
        "bpfo",
        "bpfi",
        "bsf",
        "bsf2",
    ] {
        assert!(v["envelope"][key].is_f64(), "envelope.{key}");
    }
    assert!(v["solver"]["steps"].is_u64());
    assert!(v["solver"]["rhs_evals"].is_u64());
    assert!(v["solver"]["wall_s"].is_f64());
}

#[test]
fn series_parquet_has_time_and_every_channel() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_case(
        dir.path(),
        "[[defects]]\nkind = \"outer\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n",
    );
    let series = dir.path().join("series.parquet");
    bearing()
        .arg("simulate")
        .arg(&case)
        .arg("--series")
        .arg(&series)
        .assert()
        .success();
    let file = std::fs::File::open(&series).unwrap();
    let reader =
        parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let metadata = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .cloned()
        .unwrap_or_default();
    let labels = metadata
        .iter()
        .find(|kv| kv.key == bearing_table::keys::LABELS)
        .unwrap();
    assert!(
        labels
            .value
            .as_deref()
            .unwrap()
            .contains("\"defect_kind\":\"outer\"")
    );
    let schema = reader.schema().clone();
    let batches: Vec<_> = reader.build().unwrap().collect::<Result<_, _>>().unwrap();
    let rows: usize = batches.iter().map(|b| b.num_rows()).sum();
    assert_eq!(rows, 2500, "0.05 s at 50 kHz");
    assert_eq!(schema.field(0).name(), "t_s");
    assert_eq!(schema.fields().len(), 1 + 18);
    assert!(schema.field_with_name("pedestal_y_acceleration").is_ok());
    let t = batches[0]
        .column(0)
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap();
    assert!((t.value(0) - 0.01).abs() < 1e-15 && (t.value(1) - t.value(0) - 2e-5).abs() < 1e-12);
}

#[test]
fn chosen_channels_only() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_case(dir.path(), "");
    let series = dir.path().join("s.parquet");
    bearing()
        .args([
            "simulate",
            case.to_str().unwrap(),
            "--series",
            series.to_str().unwrap(),
        ])
        .args(["--channels", "pedestal_y,resonator_y_acceleration"])
        .assert()
        .success();
    let file = std::fs::File::open(&series).unwrap();
    let reader =
        parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let names: Vec<String> = reader
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    assert_eq!(
        names,
        [
            "t_s",
            "pedestal_y_displacement",
            "pedestal_y_velocity",
            "pedestal_y_acceleration",
            "resonator_y_acceleration"
        ]
    );
    let output = bearing()
        .args([
            "simulate",
            case.to_str().unwrap(),
            "--series",
            series.to_str().unwrap(),
        ])
        .args(["--channels", "pedestal_w"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("unknown series `pedestal_w`"));
}

/// Each bad case: the exit code is 2 and the message names the field.
#[test]
fn bad_case_files_are_rejected_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "[bearing]\nname = \"6205\"\ncolour = \"red\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n",
            "colour",
        ),
        (
            "[bearing]\nname = \"6205\"\n[operating]\nspeed_rpm = \"fast\"\nradial_load_n = 500\n",
            "operating.speed_rpm",
        ),
        (
            "[bearing]\nname = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = -500\n",
            "operating.radial_load_n",
        ),
        (
            "[bearing]\nball_count = 0\nball_diameter_mm = 7.94\npitch_diameter_mm = 39.04\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n",
            "bearing.ball_count",
        ),
        (
            "[bearing]\nname = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n[[defects]]\nkind = \"outer\"\nwidth_mm = 20\ndepth_mm = 0.1\n",
            "defects[0].width_mm",
        ),
        (
            "[bearing]\nname = \"6205\"\nclearance_um = 900\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n",
            "bearing.clearance_um",
        ),
        (
            "[bearing]\nname = \"6666\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n",
            "bearing.name",
        ),
    ];
    for (index, (text, field)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad-{index}.toml"));
        std::fs::write(&path, text).unwrap();
        let output = bearing().arg("simulate").arg(&path).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(
            output.status.code(),
            Some(2),
            "case {index} ({field}): {stderr}"
        );
        assert!(
            stderr.contains(field),
            "case {index}: message does not name `{field}`: {stderr}"
        );
        assert!(
            stderr.contains("line "),
            "case {index}: message has no line: {stderr}"
        );
    }
}

/// A pure axial load leaves the pedestal where it was: the summary and the
/// JSON say `0`, not the `-0` that `-F_y / k_p` gives.
#[test]
fn a_pure_axial_load_prints_no_negative_zero_in_the_summary_or_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("axial.toml");
    std::fs::write(
        &path,
        "[bearing]\nname = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = 0\naxial_load_n = 500\n[simulation]\nsettle_s = 0.01\nrecord_s = 0.02\n",
    )
    .unwrap();
    let output = bearing().arg("simulate").arg(&path).output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    let statics = stdout
        .lines()
        .find(|line| line.starts_with("static"))
        .expect("a static line");
    assert!(statics.contains("pedestal y_p 0.0000e0 m"), "{statics}");
    assert!(!statics.contains("-0.0000e0"), "{statics}");

    // Nor does the JSON object, anywhere.
    let (json, v) = simulate_json(&path);
    assert_eq!(v["static"]["pedestal_position_m"][1], 0.0);
    assert!(
        !json.contains("-0.0,") && !json.contains("-0.0]") && !json.contains("-0.0}"),
        "{json}"
    );
}

#[test]
fn json_output_says_the_noise_and_the_summary_prints_it() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_case(
        dir.path(),
        "[[defects]]\nkind = \"outer\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n[noise]\nacceleration_rms_m_per_s2 = 0.5\nseed = 7\n",
    );
    let (_, v) = simulate_json(&case);
    assert_eq!(v["noise"]["seed"], 7);
    assert_eq!(v["noise"]["stream_key"].as_str().unwrap().len(), 16);
    for channel in ["pedestal_x", "pedestal_y", "shaft_z", "resonator_y"] {
        assert_eq!(v["noise"]["levels"][channel]["acceleration"], 0.5);
        assert_eq!(v["noise"]["levels"][channel]["velocity"], 0.0);
    }
    let summary = bearing().arg("simulate").arg(&case).output().unwrap();
    let text = String::from_utf8(summary.stdout).unwrap();
    assert!(
        text.contains("noise       white Gaussian, seed 7"),
        "{text}"
    );

    // Without `[noise]` there is no `noise` key.
    let clean = short_case(
        dir.path(),
        "[[defects]]\nkind = \"outer\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n",
    );
    let (_, v) = simulate_json(&clean);
    assert!(v.get("noise").is_none());
}

/// `--series x.csv` writes CSV, the same values as the Parquet file; an
/// extension it does not write is refused before anything is simulated.
#[test]
fn series_csv_equals_the_parquet_and_other_extensions_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let case = short_case(dir.path(), "");
    let parquet = dir.path().join("s.parquet");
    let csv = dir.path().join("s.csv");
    for out in [&parquet, &csv] {
        bearing()
            .args([
                "simulate",
                case.to_str().unwrap(),
                "--series",
                out.to_str().unwrap(),
            ])
            .args(["--channels", "pedestal_y_acceleration"])
            .assert()
            .success();
    }
    let table = bearing_table::read_table(&parquet).unwrap();
    let column = |name: &str| -> Vec<f64> {
        table
            .batches
            .iter()
            .flat_map(|b| {
                let a = b.column_by_name(name).unwrap();
                let a = a
                    .as_any()
                    .downcast_ref::<arrow_array::Float64Array>()
                    .unwrap();
                a.values().to_vec()
            })
            .collect()
    };
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,pedestal_y_acceleration_m_per_s2"));
    let (t, y) = (column("t_s"), column("pedestal_y_acceleration"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), t.len());
    for (i, row) in rows.iter().enumerate() {
        let (a, b) = row.split_once(',').unwrap();
        assert_eq!(a.parse::<f64>().unwrap().to_bits(), t[i].to_bits());
        assert_eq!(b.parse::<f64>().unwrap().to_bits(), y[i].to_bits());
    }

    let wrong = dir.path().join("s.mat");
    let output = bearing()
        .args([
            "simulate",
            case.to_str().unwrap(),
            "--series",
            wrong.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("s.mat: writes .parquet or .csv files only"),
        "{stderr}"
    );
    assert!(!wrong.exists());
}

/// An outer pit of the 6205 rig at `speed` (its `[operating]` speed
/// lines), the cage slipping 2 %, one second at 20 kHz under the 0.5
/// m/s^2 floor of the data sets: `case.toml` in `dir`.
fn slipping_outer_case(dir: &Path, speed: &str) -> PathBuf {
    let path = dir.join("case.toml");
    let text = format!(
        "[bearing]\nname = \"6205\"\n[operating]\n{speed}\nradial_load_n = 500\nslip = 0.02\n\
         [[defects]]\nkind = \"outer\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n\
         [simulation]\nsettle_s = 0.05\nrecord_s = 1.0\nsample_rate_hz = 20000\n\
         [noise]\nacceleration_rms_m_per_s2 = 0.5\n"
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// `bearing simulate CASE --channels CHANNELS --series PATH`, which must
/// succeed.
fn write_series(case: &Path, channels: &str, path: &Path) {
    let written = bearing()
        .args(["simulate", "--channels", channels, "--series"])
        .arg(path)
        .arg(case)
        .output()
        .unwrap();
    assert!(
        written.status.success(),
        "{}",
        String::from_utf8_lossy(&written.stderr)
    );
}

/// `bearing analyze RECORD ARGS... --json`, which must succeed: its report.
fn analyze_json(record: &Path, args: &[&str]) -> serde_json::Value {
    let output = bearing()
        .arg("analyze")
        .arg(record)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

/// `bearing analyze RECORD ARGS...`, which must fail: its exit code and
/// message.
fn analyze_error(record: &Path, args: &[&str]) -> (Option<i32>, String) {
    let output = bearing()
        .arg("analyze")
        .arg(record)
        .args(args)
        .output()
        .unwrap();
    assert!(!output.status.success());
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Issue 28: `bearing analyze` reads a record written by `simulate
/// --series`, Parquet or CSV, or put in a CWRU-style MAT file, and finds the outer pit's BPFO line and the
/// cage's 2 % slip (within 0.2 %) from the pedestal acceleration under an
/// accelerometer floor alone; bad input names the file and what is wrong.
#[test]
fn analyze_finds_the_defect_line_and_the_slip_of_a_written_record() {
    let dir = tempfile::tempdir().unwrap();
    let case = slipping_outer_case(dir.path(), "speed_rpm = 1797");
    let mut by_name = serde_json::Value::Null;
    for record in ["record.parquet", "record.csv"] {
        let path = dir.path().join(record);
        write_series(
            &case,
            "pedestal_y_acceleration,pedestal_x_acceleration",
            &path,
        );
        let report = analyze_json(&path, &["--bearing", "6205", "--speed-rpm", "1797"]);
        assert_eq!(report["sample_rate_hz"], 20000.0);
        // Of two signals, the vertical one, under its series or CSV name.
        assert!(
            report["channel"]
                .as_str()
                .unwrap()
                .starts_with("pedestal_y_acceleration"),
            "{report}"
        );
        let bpfo = &report["lines"]["bpfo"];
        let kinematic = bpfo["kinematic_hz"].as_f64().unwrap();
        let found = bpfo["found_hz"].as_f64().unwrap();
        assert!((found / (0.98 * kinematic) - 1.0).abs() < 0.002, "{report}");
        assert!(bpfo["over_median"].as_f64().unwrap() > 10.0, "{report}");
        let slip = report["slip"]["found"].as_f64().unwrap();
        assert!((slip - 0.02).abs() <= 0.002, "{report}");
        assert_eq!(report["slip"]["from"], "bpfo");
        assert_eq!(report["envelope"]["band_from"], "kurtogram");
        if record.ends_with(".parquet") {
            by_name = report;
        }
    }
    // The bearing from the case file itself: the same analysis; and the
    // envelope's figure.
    let figures = dir.path().join("figures");
    let from_case = analyze_json(
        &dir.path().join("record.parquet"),
        &[
            "--bearing",
            case.to_str().unwrap(),
            "--speed-rpm",
            "1797",
            "--figures",
            figures.to_str().unwrap(),
        ],
    );
    for file in ["envelope.png", "envelope.svg"] {
        let size = std::fs::metadata(figures.join(file)).map_or(0, |m| m.len());
        assert!(size > 1000, "{file}: {size} bytes");
    }
    assert_eq!(from_case["bearing"], "6205");
    assert_eq!(from_case["lines"], by_name["lines"]);
    // The CSV's column named, and a band given.
    let csv = dir.path().join("record.csv");
    let report = analyze_json(
        &csv,
        &[
            "--bearing",
            "6205",
            "--speed-rpm",
            "1797",
            "--channel",
            "pedestal_y_acceleration_m_per_s2",
            "--band-hz",
            "3000-7000",
        ],
    );
    assert_eq!(report["envelope"]["band_from"], "--band-hz");
    assert!(
        (report["slip"]["found"].as_f64().unwrap() - 0.02).abs() <= 0.002,
        "{report}"
    );
    // The same record as a CWRU MAT file: the drive-end variable by
    // default and the speed from its `X097RPM`.
    let parquet = dir.path().join("record.parquet");
    let read = bearing_dataset::record::read_record(&parquet, None, None).unwrap();
    let fan_end =
        bearing_dataset::record::read_record(&parquet, Some("pedestal_x_acceleration"), None)
            .unwrap();
    let mat = dir.path().join("X097.mat");
    std::fs::write(
        &mat,
        bearing_dataset::mat::mat_bytes(
            "a CWRU-style record",
            &[
                ("X097_FE_time".into(), fan_end.values),
                ("X097_DE_time".into(), read.values),
                ("X097RPM".into(), vec![1797.0]),
            ],
        ),
    )
    .unwrap();
    let report = analyze_json(&mat, &["--bearing", "6205", "--fs", "20000"]);
    assert_eq!(report["channel"], "X097_DE_time");
    assert_eq!(report["speed_from"], "the record's RPM variable");
    assert!(
        (report["slip"]["found"].as_f64().unwrap() - 0.02).abs() <= 0.002,
        "{report}"
    );
    // Several signals and none the default: say which.
    let two = dir.path().join("two.csv");
    std::fs::write(&two, "t_s,a,b\n0,1,2\n0.1,1,2\n").unwrap();
    let (_, stderr) = analyze_error(&two, &["--bearing", "6205", "--speed-rpm", "1797"]);
    assert!(stderr.contains("say which with --channel"), "{stderr}");
    // Bad input: the file and the problem.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "t_s,a\n0,1\n0.1,x\n").unwrap();
    let (code, stderr) = analyze_error(&bad, &["--bearing", "6205", "--speed-rpm", "1797"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("bad.csv") && stderr.contains("line 3: `a`: `x` is not a number"),
        "{stderr}"
    );
    let (_, stderr) = analyze_error(&csv, &["--bearing", "6299x", "--speed-rpm", "1797"]);
    assert!(stderr.contains("not in the catalogue"), "{stderr}");
}

/// Issue 28: a run-up record with its tachometer channel is read in shaft
/// orders: no --speed-rpm needed, the largest order line is the slipped
/// BPFO, and the slip is read there within 0.3 % (in Hz a ramp smears
/// every line).
#[test]
fn analyze_reads_a_run_up_in_orders_from_its_tachometer() {
    let dir = tempfile::tempdir().unwrap();
    let case = slipping_outer_case(dir.path(), "speed_rpm = 1000\nend_speed_rpm = 2000");
    let path = dir.path().join("ramp.parquet");
    write_series(
        &case,
        "pedestal_y_acceleration,shaft_speed_rad_per_s",
        &path,
    );
    let report = analyze_json(&path, &["--bearing", "6205"]);
    assert!(
        (report["speed_rpm"].as_f64().unwrap() - 1500.0).abs() < 1.0,
        "{report}"
    );
    let orders = &report["order_envelope"];
    let bpfo_order = report["frequencies_hz"]["bpfo"].as_f64().unwrap()
        / report["frequencies_hz"]["shaft"].as_f64().unwrap();
    let peak = orders["peak_order"].as_f64().unwrap();
    let width = orders["bin_width_orders"].as_f64().unwrap();
    let harmonic = (peak / (0.98 * bpfo_order)).round().max(1.0);
    assert!(
        (peak - harmonic * 0.98 * bpfo_order).abs() <= width,
        "{report}"
    );
    assert_eq!(report["slip"]["from"], "bpfo order");
    let slip = report["slip"]["found"].as_f64().unwrap();
    assert!((slip - 0.02).abs() <= 0.003, "{report}");
}

/// Issue 28: `bearing fit` says what it found, and refuses a record's
/// channel the cases cannot record, a spec it cannot read and a table it
/// would write over, each naming the file or the option.
#[test]
fn fit_prints_the_best_case_and_refuses_what_it_cannot_do() {
    let dir = tempfile::tempdir().unwrap();
    let case = slipping_outer_case(dir.path(), "speed_rpm = 1797");
    let record = dir.path().join("record.parquet");
    write_series(
        &case,
        "pedestal_y_acceleration,pedestal_x_velocity",
        &record,
    );
    let spec = dir.path().join("fit.toml");
    std::fs::write(
        &spec,
        "base = \"case.toml\"\n[[axes]]\npath = \"defects[0].width_mm\"\nvalues = [0.3, 0.5, 0.7]\n\
         [[axes]]\npath = \"simulation.record_s\"\nvalues = [0.2]\n",
    )
    .unwrap();
    let run = |args: &[&str]| {
        bearing()
            .arg("fit")
            .arg(&record)
            .arg("--spec")
            .arg(&spec)
            .args(args)
            .output()
            .unwrap()
    };
    let table = dir.path().join("fit.parquet");
    let out = run(&["--refine-rounds", "1", "--out", table.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("fitted with") && text.contains("defects[0].width_mm"),
        "{text}"
    );
    assert!(text.contains("simulation.record_s"), "{text}");
    assert!(table.exists());
    let again = run(&["--out", table.to_str().unwrap()]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("never over a file"));
    let velocity = run(&["--channel", "pedestal_x_velocity", "--refine-points", "0"]);
    assert!(
        velocity.status.success(),
        "{}",
        String::from_utf8_lossy(&velocity.stderr)
    );
    let unknown = run(&["--channel", "t_s"]);
    let message = String::from_utf8_lossy(&unknown.stderr);
    assert!(
        !unknown.status.success() && message.contains("channel"),
        "{message}"
    );
    std::fs::write(
        &spec,
        "base = \"case.toml\"\n[[axes]]\npath = \"defects[0].widht_mm\"\nvalues = [0.3]\n",
    )
    .unwrap();
    let bad = run(&[]);
    let message = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && message.contains("fit.toml") && message.contains("widht_mm"),
        "{message}"
    );
}
