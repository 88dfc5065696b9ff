//! `bearing sweep` and `bearing merge` as a user runs them: exit codes,
//! messages, a real `kill -9` in the middle of a sweep and its resume.

use arrow_array::RecordBatch;
use bearing_sweep::store::{parts_dir, read_batch, without_column};
use bearing_table::read_table;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_bearing");

/// A short CWRU-like base case, inline.
const BASE: &str = r#"
[base.bearing]
name = "6205"
[base.operating]
speed_rpm = 1797
radial_load_n = 500
[[base.defects]]
kind = "outer"
width_mm = 0.5
depth_mm = 0.1
[base.simulation]
settle_s = 0.01
record_s = 0.05
"#;

fn write_spec(dir: &Path, name: &str, top: &str, rest: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, format!("{top}\n{BASE}\n{rest}")).unwrap();
    path
}

fn bearing(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs")
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn comparable(path: &Path) -> RecordBatch {
    without_column(&read_batch(path).unwrap(), "wall_s")
}

fn case_ids(path: &Path) -> Vec<String> {
    let batch = read_batch(path).unwrap();
    let ids = batch
        .column_by_name("case_id")
        .unwrap()
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    ids.iter().map(|v| v.unwrap().to_string()).collect()
}

/// 390 cases of about 10 ms each: several seconds on one thread.
const LONG: &str = r#"
[output]
batch_cases = 8

[[axes]]
path = "defects[0].kind"
values = ["outer", "inner", "ball"]

[[axes]]
path = "defects[0].width_mm"
linspace = { start = 0.2, stop = 1.0, num = 5 }

[[axes]]
path = "operating.speed_rpm"
range = { start = 600, stop = 3000, step = 200 }

[[axes]]
path = "operating.radial_load_n"
values = [300, 600]

[[axes]]
path = "simulation.record_s"
values = [0.1]
"#;

#[test]
fn kill_9_then_resume_gives_the_uninterrupted_table() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), "long.toml", "", LONG);
    let cut = dir.path().join("cut.parquet");
    let mut child = Command::new(BIN)
        .args([
            "sweep",
            s(&spec),
            "--threads",
            "1",
            "--quiet",
            "--out",
            s(&cut),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until two batches are on disk, then SIGKILL.
    let second = parts_dir(&cut).join("part-000001.parquet");
    let start = Instant::now();
    while !second.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no part file appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!cut.exists(), "the sweep was killed before it finished");
    assert!(parts_dir(&cut).exists());

    let resumed = bearing(&[
        "sweep",
        s(&spec),
        "--threads",
        "2",
        "--resume",
        "--out",
        s(&cut),
    ]);
    assert_eq!(resumed.status.code(), Some(0), "{}", stderr(&resumed));
    let message = stderr(&resumed);
    let done: u64 = message
        .split(" already done")
        .next()
        .and_then(|head| head.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{message}"));
    assert!((16..390).contains(&done), "{message}");
    assert!(
        message.contains(&format!("{} computed", 390 - done)),
        "{message}"
    );
    assert!(!parts_dir(&cut).exists());

    let whole = dir.path().join("whole.parquet");
    let uninterrupted = bearing(&[
        "sweep",
        s(&spec),
        "--threads",
        "2",
        "--quiet",
        "--out",
        s(&whole),
    ]);
    assert_eq!(
        uninterrupted.status.code(),
        Some(0),
        "{}",
        stderr(&uninterrupted)
    );
    let ids = case_ids(&cut);
    assert_eq!(ids.len(), 390);
    assert_eq!(
        ids.iter().collect::<HashSet<_>>().len(),
        390,
        "no case twice"
    );
    assert_eq!(comparable(&cut), comparable(&whole));
}

#[test]
fn exit_code_1_when_a_case_fails_and_the_table_is_still_written() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "f.toml",
        "",
        "[[axes]]\npath = \"defects[0].width_mm\"\nvalues = [0.5, 20.0]\n",
    );
    let out = dir.path().join("f.parquet");
    let run = bearing(&["sweep", s(&spec), "--out", s(&out)]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    let message = stderr(&run);
    assert!(message.contains("1 of 2 rows failed"), "{message}");
    assert!(
        message.contains("the case does not resolve: defects[0].width_mm"),
        "{message}"
    );
    assert_eq!(case_ids(&out).len(), 2);

    let ok = write_spec(dir.path(), "ok.toml", "", "");
    let out = dir.path().join("ok.parquet");
    let run = bearing(&["sweep", s(&ok), "--out", s(&out), "--quiet"]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(
        run.stderr.is_empty(),
        "--quiet prints nothing: {}",
        stderr(&run)
    );
}

#[test]
fn bad_specs_and_options_exit_2_naming_the_field_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "bad.toml",
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nrange = { start = 600, stop = 3000, step = 0 }\n",
    );
    let line = std::fs::read_to_string(&spec)
        .unwrap()
        .lines()
        .position(|l| l.contains("step = 0"))
        .unwrap()
        + 1;
    let run = bearing(&["sweep", s(&spec), "--dry-run"]);
    assert_eq!(run.status.code(), Some(2));
    let expected = format!(
        "{}: line {line}: axes[0].range.step: must not be zero",
        spec.display()
    );
    assert!(stderr(&run).contains(&expected), "{}", stderr(&run));

    let ok = write_spec(dir.path(), "ok.toml", "", "");
    let run = bearing(&["sweep", s(&ok), "--shard", "2/2", "--dry-run"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(stderr(&run).contains("K is 0 to 1"), "{}", stderr(&run));
    let run = bearing(&["sweep", s(&ok), "--threads", "0"]);
    assert_eq!(run.status.code(), Some(2));
}

#[test]
fn dry_run_prints_the_plan_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "d.toml",
        "",
        "[[axes]]\npath = \"defects[0].kind\"\nvalues = [\"none\", \"outer\"]\n[[axes]]\npath = \"defects[0].width_mm\"\nvalues = [0.2, 0.4]\n",
    );
    let out = dir.path().join("d.parquet");
    let run = bearing(&[
        "sweep",
        s(&spec),
        "--dry-run",
        "--out",
        s(&out),
        "--shard",
        "1/2",
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let text = String::from_utf8(run.stdout).unwrap();
    assert!(
        text.contains("factorial: 4 combinations, 3 cases (1 duplicates of earlier cases dropped)"),
        "{text}"
    );
    assert!(text.contains("shard     1/2: 1 cases"), "{text}");
    assert!(
        text.contains("defects[0].kind = \"outer\", defects[0].width_mm = 0.2"),
        "{text}"
    );
    assert!(!out.exists() && !parts_dir(&out).exists());
}

/// `--dry-run` resolves every case: the ones that would fail are listed
/// with their reasons, and a plan none of whose cases resolves (a base
/// case missing a field) exits 2 before anything runs.
#[test]
fn dry_run_reports_the_cases_that_do_not_resolve() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "w.toml",
        "",
        "[[axes]]\npath = \"defects[0].width_mm\"\nvalues = [0.5, 20.0, 30.0]\n",
    );
    let run = bearing(&["sweep", s(&spec), "--dry-run"]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let text = String::from_utf8(run.stdout).unwrap();
    assert!(
        text.contains("invalid   2 of 3 cases do not resolve; each becomes a failed row:"),
        "{text}"
    );
    assert!(text.contains("defects[0].width_mm"), "{text}");

    let spec = write_spec(
        dir.path(),
        "nodepth.toml",
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [1000, 2000]\n",
    );
    let text = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("depth_mm = 0.1\n", "");
    std::fs::write(&spec, text).unwrap();
    let run = bearing(&["sweep", s(&spec), "--dry-run"]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let message = stderr(&run);
    assert!(
        message.contains("none of the 2 cases resolves; the base case does not resolve"),
        "{message}"
    );
    assert!(message.contains("depth_mm"), "{message}");
}

#[test]
fn shards_merge_into_the_whole_and_gaps_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "m.toml",
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [900, 1200, 1500, 1800, 2100]\n",
    );
    let whole = dir.path().join("whole.parquet");
    assert_eq!(
        bearing(&["sweep", s(&spec), "--out", s(&whole), "--quiet"])
            .status
            .code(),
        Some(0)
    );
    let parts: Vec<PathBuf> = (0..2)
        .map(|k| {
            let path = dir.path().join(format!("part-{k}.parquet"));
            let shard = format!("{k}/2");
            let run = bearing(&[
                "sweep",
                s(&spec),
                "--shard",
                &shard,
                "--threads",
                "1",
                "--quiet",
                "--out",
                s(&path),
            ]);
            assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
            path
        })
        .collect();
    let merged = dir.path().join("merged.parquet");
    let run = bearing(&["merge", s(&parts[0]), s(&parts[1]), "--out", s(&merged)]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("5 rows of the plan's 5 cases"),
        "{}",
        stderr(&run)
    );
    assert_eq!(comparable(&merged), comparable(&whole));

    let gap = dir.path().join("gap.parquet");
    let run = bearing(&["merge", s(&parts[0]), s(&parts[0]), "--out", s(&gap)]);
    assert_eq!(run.status.code(), Some(1));
    let message = stderr(&run);
    assert!(
        message.contains("2 missing, 3 duplicated, 0 unknown"),
        "{message}"
    );
    for id in case_ids(&parts[1]) {
        assert!(message.contains(&id), "missing {id} is listed: {message}");
    }
}

#[test]
fn resume_against_an_edited_spec_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "r.toml",
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [900]\n",
    );
    let out = dir.path().join("r.parquet");
    assert_eq!(
        bearing(&["sweep", s(&spec), "--out", s(&out), "--quiet"])
            .status
            .code(),
        Some(0)
    );

    let again = bearing(&["sweep", s(&spec), "--out", s(&out)]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        stderr(&again).contains("already exists: --resume continues it, --force starts over"),
        "{}",
        stderr(&again)
    );

    write_spec(
        dir.path(),
        "r.toml",
        "",
        "[[axes]]\npath = \"operating.speed_rpm\"\nvalues = [950]\n",
    );
    let run = bearing(&["sweep", s(&spec), "--out", s(&out), "--resume"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr(&run).contains("written by a different spec"),
        "{}",
        stderr(&run)
    );
}

fn float_column(batch: &RecordBatch, name: &str) -> Vec<f64> {
    batch
        .column_by_name(name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap()
        .values()
        .to_vec()
}

#[test]
fn noise_is_a_swept_field_and_a_sweep_case_measures_as_simulate_does() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "noisy.toml",
        "name = \"noisy\"",
        r#"
[[axes]]
path = "noise.snr_db"
values = [20.0, 0.0]

[[axes]]
path = "noise.seed"
values = [0, 1]

[series]
channels = ["pedestal_y_acceleration"]
"#,
    );
    let table = dir.path().join("noisy.parquet");
    let output = bearing(&["sweep", s(&spec), "--quiet", "--out", s(&table)]);
    assert!(output.status.success(), "{}", stderr(&output));
    let batch = read_batch(&table).unwrap();
    assert_eq!(batch.num_rows(), 4);
    let snr = float_column(&batch, "snr_db");
    let rms = float_column(&batch, "pedestal_y_acceleration_rms_m_per_s2");
    assert_eq!(snr, [20.0, 20.0, 0.0, 0.0]);
    // 0 dB doubles the power: rms times sqrt(2), against 1.005 at 20 dB.
    for (quiet, loud) in [(0, 2), (1, 3)] {
        let ratio = rms[loud] / rms[quiet];
        assert!(
            (ratio / 2f64.sqrt() * 1.005f64.sqrt() - 1.0).abs() < 0.05,
            "{ratio}"
        );
    }
    assert_ne!(rms[0], rms[1], "two seeds, two draws");

    // The last case again, as a single case file through `simulate`: the
    // same noisy series, bit for bit. Its file is the one its row names,
    // in the table's own series folder.
    let files = read_table(&table)
        .unwrap()
        .strings(bearing_table::SERIES_FILE);
    assert!(
        files[3].starts_with("noisy.series/outer-") && files[3].contains("-seed1-"),
        "{}",
        files[3]
    );
    let series = dir.path().join(&files[3]);
    let case_json = read_table(&series)
        .unwrap()
        .get(bearing_table::keys::CASE)
        .unwrap()
        .to_string();
    assert!(case_json.contains("\"snr_db\":0.0") && case_json.contains("\"seed\":1"));
    let case = dir.path().join("case.json");
    std::fs::write(&case, case_json).unwrap();
    let single = dir.path().join("single.parquet");
    let output = bearing(&[
        "simulate",
        s(&case),
        "--series",
        s(&single),
        "--channels",
        "pedestal_y_acceleration",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let from_sweep = float_column(&read_batch(&series).unwrap(), "pedestal_y_acceleration");
    let from_simulate = float_column(&read_batch(&single).unwrap(), "pedestal_y_acceleration");
    assert_eq!(from_sweep.len(), 2500);
    assert_eq!(from_sweep, from_simulate);
}
