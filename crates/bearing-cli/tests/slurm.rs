//! `bearing slurm` as a user runs it (issue 7).
//!
//! Most tests need no Slurm: they read the scripts, run them by hand the
//! way a node runs them (`SLURM_ARRAY_TASK_ID`...), or submit to stand-in
//! `sbatch` and `squeue` commands. The `#[ignore]`d ones submit to a real
//! single-node Slurm (Debian's slurm-wlm and munge), which they start with
//! `scripts/slurm-local.sh start` if none answers, and stop again; they
//! need root. CI runs them with
//! `cargo test -p bearing-cli --test slurm -- --ignored`.

use arrow_array::{RecordBatch, StringArray};
use bearing_sweep::store::{parts_dir, read_batch, without_column};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_bearing");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn smoke() -> PathBuf {
    repo().join("sweeps/smoke.toml")
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn bearing(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("bearing runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs `bash SCRIPT` with `env`, as sbatch would on a node.
fn bash(script: &Path, env: &[(&str, &str)]) -> Output {
    Command::new("bash")
        .arg(script)
        .envs(env.iter().copied())
        .output()
        .expect("bash runs")
}

fn ok(output: &Output) -> String {
    assert!(
        output.status.success(),
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        output.status.code(),
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stdout)
}

/// The table without `wall_s`, and with each `series_file` cut to its file
/// name (and so without the content hash, which covers it): a shard's
/// series live in its own folder (`part-K.series/`), a local run's in the
/// table's, but each case's file has one name.
fn comparable(path: &Path) -> RecordBatch {
    let batch = without_column(&read_batch(path).unwrap(), "wall_s");
    let Ok(i) = batch.schema().index_of("series_file") else {
        return batch;
    };
    let names: StringArray = batch
        .column(i)
        .as_any()
        .downcast_ref::<StringArray>()
        .unwrap()
        .iter()
        .map(|v| {
            v.map(|p| {
                Path::new(p)
                    .file_name()
                    .unwrap()
                    .to_string_lossy()
                    .into_owned()
            })
        })
        .collect();
    let mut columns = batch.columns().to_vec();
    columns[i] = std::sync::Arc::new(names);
    // The content hash covers the paths: checked by merge, not here.
    let mut metadata = batch.schema().metadata().clone();
    metadata.remove(bearing_table::keys::CONTENT_SHA256);
    let schema = std::sync::Arc::new(batch.schema().as_ref().clone().with_metadata(metadata));
    RecordBatch::try_new(schema, columns).unwrap()
}

fn case_ids(path: &Path) -> Vec<String> {
    let batch = read_batch(path).unwrap();
    let ids = batch
        .column_by_name("case_id")
        .unwrap()
        .as_any()
        .downcast_ref::<StringArray>()
        .unwrap();
    ids.iter().map(|v| v.unwrap().to_string()).collect()
}

/// The merge summary says every case is there once and `failed` failed
/// (`merged: R rows of the plan's C cases into F; 0 missing, 0 duplicated,
/// ..., N failed`).
fn assert_merged(stderr: &str, failed: u64) {
    let summary = stderr
        .lines()
        .rfind(|l| l.starts_with("merged: "))
        .unwrap_or_else(|| panic!("no merge summary in\n{stderr}"));
    assert!(summary.contains("; 0 missing, 0 duplicated,"), "{summary}");
    assert!(summary.ends_with(&format!(" {failed} failed")), "{summary}");
}

fn assert_unique(ids: &[String]) {
    let unique: HashSet<&String> = ids.iter().collect();
    assert_eq!(unique.len(), ids.len(), "a case id is there twice");
}

/// The whole sweep on this machine, the reference of every sharded run.
fn local_run(spec: &Path, out: &Path) {
    ok(&bearing(&[
        "sweep",
        s(spec),
        "--threads",
        "2",
        "--quiet",
        "--out",
        s(out),
    ]));
}

/// `bearing slurm SPEC --shards 4 --out DIR` plus `extra`.
fn slurm(spec: &Path, dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["slurm", s(spec), "--shards", "4", "--out", s(dir)];
    args.extend_from_slice(extra);
    bearing(&args)
}

#[test]
fn scripts_are_written_for_review_and_nothing_is_submitted() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    let stdout = ok(&slurm(
        &smoke(),
        &dir,
        &["--time", "10:00", "--sbatch-arg=--account=proj"],
    ));
    let dir = dir.canonicalize().unwrap();
    assert!(stdout.starts_with("plan: 14 cases in 4 shards of 3 or 4 (case i in shard i mod 4)\n"));
    assert!(stdout.ends_with(&format!(
        "review them, then submit with: bash {}/submit.sh   (or run this command with --submit)\n",
        dir.display()
    )));
    assert!(dir.join("logs").is_dir(), "Slurm needs the log folder");
    for name in ["array.sh", "merge.sh", "submit.sh"] {
        let path = dir.join(name);
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&path).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o755, "{name}");
        ok(&Command::new("bash").arg("-n").arg(&path).output().unwrap());
    }
    let array = std::fs::read_to_string(dir.join("array.sh")).unwrap();
    let bin = Path::new(BIN).canonicalize().unwrap();
    for line in [
        "#SBATCH --job-name=bearing-smoke".to_string(),
        "#SBATCH --array=0-3".to_string(),
        format!("#SBATCH --output={}/logs/part-%a.out", dir.display()),
        "#SBATCH --cpus-per-task=1".to_string(),
        "#SBATCH --time=10:00".to_string(),
        "#SBATCH --account=proj".to_string(),
        "set -euo pipefail".to_string(),
        format!(
            "{} sweep {} --shard \"$shard/4\" --threads \"$threads\" --resume --out \"$dir/part-$shard.parquet\" || status=$?",
            bin.display(),
            smoke().display()
        ),
    ] {
        assert!(
            array.lines().any(|l| l == line),
            "no line {line:?} in\n{array}"
        );
    }
    let merge = std::fs::read_to_string(dir.join("merge.sh")).unwrap();
    assert!(merge.contains("#SBATCH --kill-on-invalid-dep=yes\n"));
    assert!(merge.contains("--out \"$dir/results.parquet\"\n"));
}

#[test]
fn the_scripts_run_as_a_node_runs_them_and_merge_into_the_local_table() {
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local.parquet");
    local_run(&smoke(), &local);
    let dir = tmp.path().join("cluster");
    ok(&slurm(&smoke(), &dir, &[]));
    let array = dir.join("array.sh");
    for k in ["0", "1", "2", "3"] {
        ok(&bash(
            &array,
            &[("SLURM_ARRAY_TASK_ID", k), ("SLURM_CPUS_PER_TASK", "1")],
        ));
    }
    // A second run of a finished task computes nothing.
    let again = bash(&array, &[("SLURM_ARRAY_TASK_ID", "2")]);
    ok(&again);
    assert!(
        text(&again.stderr).contains("sweep: 3 cases: 0 computed"),
        "{}",
        text(&again.stderr)
    );
    let merged = bash(&dir.join("merge.sh"), &[]);
    ok(&merged);
    assert_merged(&text(&merged.stderr), 0);
    let results = dir.join("results.parquet");
    assert_eq!(comparable(&results), comparable(&local));
    assert_unique(&case_ids(&results));
}

#[test]
fn a_shard_with_failed_cases_is_a_successful_task_and_the_merge_counts_them() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("failing.toml");
    // A 20 mm defect does not fit the 6205: a failed row, not an error.
    std::fs::write(
        &spec,
        "[base.bearing]\nname = \"6205\"\n[base.operating]\nspeed_rpm = 1797\nradial_load_n = 500\n\
         [[base.defects]]\nkind = \"outer\"\nwidth_mm = 0.5\ndepth_mm = 0.1\n\
         [base.simulation]\nsettle_s = 0.01\nrecord_s = 0.05\n\
         [[axes]]\npath = \"defects[0].width_mm\"\nvalues = [0.5, 20.0]\n",
    )
    .unwrap();
    let dir = tmp.path().join("cluster");
    let stdout = ok(&bearing(&[
        "slurm",
        s(&spec),
        "--shards",
        "2",
        "--out",
        s(&dir),
    ]));
    assert!(
        stdout.starts_with("plan: 2 cases in 2 shards of 1"),
        "{stdout}"
    );
    let first = ok(&bash(
        &dir.join("array.sh"),
        &[("SLURM_ARRAY_TASK_ID", "0")],
    ));
    assert!(!first.contains("failed cases"), "{first}");
    let second = ok(&bash(
        &dir.join("array.sh"),
        &[("SLURM_ARRAY_TASK_ID", "1")],
    ));
    assert!(
        second.contains(
            "bearing slurm: shard 1/2 is complete, with failed cases: see its error column"
        ),
        "{second}"
    );
    let merged = bash(&dir.join("merge.sh"), &[]);
    ok(&merged);
    assert_merged(&text(&merged.stderr), 1);
}

#[test]
fn a_task_whose_shard_another_task_computes_has_nothing_to_do() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    ok(&slurm(&smoke(), &dir, &[]));
    // `flock` holds the shard's lock while the task tries to take it.
    let lock = dir.join("logs/part-1.lock");
    let task = format!("SLURM_ARRAY_TASK_ID=1 bash {}", s(&dir.join("array.sh")));
    let output = Command::new("flock")
        .arg(&lock)
        .args(["-c", &task])
        .output()
        .unwrap();
    let stdout = ok(&output);
    assert!(
        stdout
            .contains("bearing slurm: shard 1/4 is being computed by another task: nothing to do"),
        "{stdout}"
    );
    assert!(!dir.join("part-1.parquet").exists());
}

/// Stand-ins for `sbatch` (job ids from 100 on) and `squeue` (one task of
/// an earlier submission of `array` still queued) in a folder for `PATH`.
fn stand_in_slurm(bin: &Path, array: &Path) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let calls = bin.join("calls");
    let sbatch = format!(
        "#!/bin/sh\necho sbatch \"$@\" >> '{calls}'\necho $((100 + $(grep -c sbatch '{calls}') - 1))\n",
        calls = calls.display()
    );
    let squeue = format!(
        "#!/bin/sh\necho squeue \"$@\" >> '{calls}'\nprintf '7_3|{array}\\n8|/elsewhere/array.sh\\n'\n",
        calls = calls.display(),
        array = array.display()
    );
    std::fs::create_dir_all(bin).unwrap();
    for (name, body) in [("sbatch", sbatch), ("squeue", squeue)] {
        let path = bin.join(name);
        std::fs::write(&path, body).unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    calls
}

fn with_path(command: &mut Command, bin: &Path) -> Output {
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    command.env("PATH", path).output().unwrap()
}

#[test]
fn submit_chains_the_merge_job_after_the_array_and_earlier_tasks() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    std::fs::create_dir(&dir).unwrap();
    let dir = dir.canonicalize().unwrap();
    let bin = tmp.path().join("bin");
    let calls = stand_in_slurm(&bin, &dir.join("array.sh"));

    let mut command = Command::new(BIN);
    command.args([
        "slurm",
        s(&smoke()),
        "--shards",
        "4",
        "--out",
        s(&dir),
        "--submit",
    ]);
    let stdout = ok(&with_path(&mut command, &bin));
    assert!(
        stdout.contains(&format!(
            "array job 100: 4 tasks, logs in {}/logs\n\
             merge job 101: after every task of 100 and the earlier tasks still queued (7_3) succeeded, writes {}/results.parquet\n",
            dir.display(),
            dir.display()
        )),
        "{stdout}"
    );
    // submit.sh does the same in bash, here for shard 2 alone.
    let mut command = Command::new("bash");
    command.arg(dir.join("submit.sh")).arg("--array=2");
    let stdout = ok(&with_path(&mut command, &bin));
    assert_eq!(stdout, "array job 102\nmerge job 103 (afterok:102:7_3)\n");
    let d = dir.display();
    assert_eq!(
        std::fs::read_to_string(&calls).unwrap(),
        format!(
            "squeue --me --noheader --array --format=%i|%o\n\
             sbatch --parsable {d}/array.sh\n\
             sbatch --parsable --dependency=afterok:100:7_3 {d}/merge.sh\n\
             squeue --me --noheader --array --format=%i|%o\n\
             sbatch --parsable --array=2 {d}/array.sh\n\
             sbatch --parsable --dependency=afterok:102:7_3 {d}/merge.sh\n"
        )
    );
}

#[test]
fn bad_options_are_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    let spec = smoke();
    for (extra, shards, message) in [
        (
            vec![],
            "15",
            format!(
                "error: --shards 15: the plan of {} has 14 cases, so some shards would be empty; use at most --shards 14\n",
                smoke().display()
            ),
        ),
        (
            vec!["--sbatch-arg", "--array=0-1"],
            "4",
            "error: --sbatch-arg `--array=0-1`: bearing slurm writes this option itself: set it with --shards\n".to_string(),
        ),
        (
            vec!["--time", "1h"],
            "4",
            "error: --time `1h`: write minutes (`90`), `HH:MM:SS` (`1:30:00`) or `D-HH:MM:SS` (`2-00:00:00`)\n".to_string(),
        ),
    ] {
        let mut args = vec!["slurm", s(&spec), "--shards", shards, "--out", s(&dir)];
        args.extend(extra);
        let output = bearing(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert_eq!(text(&output.stderr), message);
        assert!(!dir.exists(), "{args:?} made the folder");
    }
    let spaced = tmp.path().join("my runs");
    let output = slurm(&smoke(), &spaced, &[]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        text(&output.stderr).contains("a space in a folder name cannot go into an #SBATCH line"),
        "{}",
        text(&output.stderr)
    );
}

#[test]
fn parts_of_another_shard_count_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cluster");
    ok(&slurm(&smoke(), &dir, &[]));
    ok(&bash(
        &dir.join("array.sh"),
        &[("SLURM_ARRAY_TASK_ID", "0")],
    ));
    let output = bearing(&["slurm", s(&smoke()), "--shards", "2", "--out", s(&dir)]);
    assert_eq!(output.status.code(), Some(2));
    let part = dir.canonicalize().unwrap().join("part-0.parquet");
    assert_eq!(
        text(&output.stderr),
        format!(
            "error: {} holds shard 0/4, not 0/2: it was written with another --shards; run with that --shards, or use another --out, or delete the folder's part-*.parquet to start over\n",
            part.display()
        )
    );
}

// ---------------------------------------------------------------------
// A real single-node Slurm.

/// One cluster test at a time: they share two cores and the daemons.
static SERIAL: Mutex<()> = Mutex::new(());

/// A running Slurm for one test: the one that answers, or one started by
/// `scripts/slurm-local.sh` and stopped again when the test ends.
struct Cluster {
    started: bool,
    _serial: MutexGuard<'static, ()>,
}

fn script() -> PathBuf {
    repo().join("scripts/slurm-local.sh")
}

fn controller_answers() -> bool {
    Command::new("scontrol")
        .arg("ping")
        .output()
        .is_ok_and(|o| text(&o.stdout).contains("is UP"))
}

fn cluster() -> Cluster {
    let serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let started = !controller_answers();
    if started {
        let output = Command::new("bash")
            .arg(script())
            .arg("start")
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "this test needs a Slurm: `scripts/slurm-local.sh start` (root, Debian's slurm-wlm and munge) failed:\n{}",
            text(&output.stderr)
        );
    }
    Cluster {
        started,
        _serial: serial,
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        if self.started {
            let _ = Command::new("bash").arg(script()).arg("stop").output();
        }
    }
}

/// `(id, state)` of every task of a job, finished ones included.
fn states(job: &str) -> Vec<(String, String)> {
    let output = Command::new("squeue")
        .args([
            "--noheader",
            "--array",
            "--states=all",
            "--format=%i|%T",
            "--jobs",
            job,
        ])
        .output()
        .unwrap();
    text(&output.stdout)
        .lines()
        .filter_map(|l| l.split_once('|'))
        .map(|(id, state)| (id.to_string(), state.to_string()))
        .collect()
}

fn finished(state: &str) -> bool {
    !matches!(
        state,
        "PENDING"
            | "RUNNING"
            | "CONFIGURING"
            | "COMPLETING"
            | "SUSPENDED"
            | "REQUEUED"
            | "RESIZING"
    )
}

/// Waits until every task of `job` has finished; its final states.
fn wait_finished(job: &str, dir: &Path, limit: Duration) -> Vec<(String, String)> {
    let start = Instant::now();
    loop {
        let now = states(job);
        if !now.is_empty() && now.iter().all(|(_, state)| finished(state)) {
            return now;
        }
        if start.elapsed() > limit {
            panic!("job {job} not done after {limit:?}: {now:?}\n{}", logs(dir));
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

fn logs(dir: &Path) -> String {
    let mut all = String::new();
    if let Ok(entries) = std::fs::read_dir(dir.join("logs")) {
        let mut paths: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
        paths.sort();
        for path in paths
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "out"))
        {
            all += &format!(
                "--- {}\n{}",
                path.display(),
                std::fs::read_to_string(path).unwrap()
            );
        }
    }
    all
}

/// The job ids in `bearing slurm --submit`'s output.
fn job_ids(stdout: &str) -> (String, String) {
    let id = |prefix: &str| {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no `{prefix}` line in\n{stdout}"));
        line[prefix.len()..].split(':').next().unwrap().to_string()
    };
    (id("array job "), id("merge job "))
}

fn all_completed(states: &[(String, String)], dir: &Path) {
    assert!(
        states.iter().all(|(_, state)| state == "COMPLETED"),
        "{states:?}\n{}",
        logs(dir)
    );
}

#[test]
#[ignore = "needs root and a real Slurm: scripts/slurm-local.sh start (run by .ci/run)"]
fn issue_7_a_4_shard_array_of_the_smoke_spec_merges_into_the_local_table() {
    let _cluster = cluster();
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local.parquet");
    local_run(&smoke(), &local);
    let dir = tmp.path().join("cluster");

    let start = Instant::now();
    let (array, merge) = job_ids(&ok(&slurm(&smoke(), &dir, &["--submit"])));
    let merge_state = wait_finished(&merge, &dir, Duration::from_secs(120));
    let wall = start.elapsed();
    all_completed(&merge_state, &dir);
    let tasks = states(&array);
    assert_eq!(tasks.len(), 4, "{tasks:?}");
    all_completed(&tasks, &dir);
    eprintln!(
        "4-shard smoke array on a single-node Slurm: submitted to merged in {:.1} s",
        wall.as_secs_f64()
    );

    let results = dir.join("results.parquet");
    assert_eq!(comparable(&results), comparable(&local));
    assert_unique(&case_ids(&results));
    // Each shard keeps its labelled series beside its table
    // (part-K.series/); together they are the local run's, by name.
    let names = |d: &Path| -> Vec<_> {
        std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect()
    };
    let mut shards: Vec<_> = (0..4)
        .flat_map(|k| names(&dir.join(format!("part-{k}.series"))))
        .collect();
    shards.sort();
    let mut local = names(&tmp.path().join("local.series"));
    local.sort();
    assert_eq!(shards, local);
    assert_eq!(local.len(), 7);
}

#[test]
#[ignore = "needs root and a real Slurm: scripts/slurm-local.sh start (run by .ci/run)"]
fn issue_7_a_cancelled_task_resubmitted_computes_only_its_missing_cases() {
    let _cluster = cluster();
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/slurm-cancel.toml");
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local.parquet");
    local_run(&spec, &local);
    let dir = tmp.path().join("cluster");

    let (array, first_merge) = job_ids(&ok(&slurm(&spec, &dir, &["--submit"])));
    // Cancel task 1 once it has written three part files (6 of its 94
    // cases) and before it is done.
    let parts = parts_dir(&dir.join("part-1.parquet"));
    let start = Instant::now();
    loop {
        // Whole part files only, not one being written (`.tmp`).
        let written = std::fs::read_dir(&parts).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "parquet"))
            })
            .count()
        });
        if written >= 3 {
            break;
        }
        assert!(
            !dir.join("part-1.parquet").exists(),
            "task 1 ended before it was cancelled"
        );
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "task 1 wrote nothing\n{}",
            logs(&dir)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    ok(&Command::new("scancel")
        .arg(format!("{array}_1"))
        .output()
        .unwrap());
    let cancelled = wait_finished(&format!("{array}_1"), &dir, Duration::from_secs(60));
    assert_eq!(cancelled[0].1, "CANCELLED", "{cancelled:?}");
    assert!(
        !dir.join("part-1.parquet").exists(),
        "task 1 finished after all"
    );

    // The same command again, while the other tasks still run: the new
    // merge job waits for them too.
    let again = ok(&slurm(&spec, &dir, &["--submit"]));
    assert!(
        again.contains("and the earlier tasks still queued ("),
        "{again}"
    );
    let (_, merge) = job_ids(&again);
    let merge_state = wait_finished(&merge, &dir, Duration::from_secs(240));
    all_completed(&merge_state, &dir);
    // The first merge job could never run: Slurm dropped it.
    let first = wait_finished(&first_merge, &dir, Duration::from_secs(60));
    assert_eq!(first[0].1, "CANCELLED", "{first:?}");

    // Task 1's second run started from the parts the first one left.
    let log = std::fs::read_to_string(dir.join("logs/part-1.out")).unwrap();
    let summary = log
        .lines()
        .rfind(|l| l.starts_with("sweep: 94 cases: "))
        .unwrap_or_else(|| panic!("no summary in\n{log}"));
    let computed: u64 = summary["sweep: 94 cases: ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (1..=88).contains(&computed),
        "the resubmitted task computed {computed} of 94 cases: {summary}"
    );
    let merged = std::fs::read_to_string(dir.join("logs/merge.out")).unwrap();
    assert!(
        merged.contains("375 rows of the plan's 375 cases"),
        "{merged}"
    );
    assert_merged(&merged, 0);

    let results = dir.join("results.parquet");
    assert_eq!(comparable(&results), comparable(&local));
    assert_unique(&case_ids(&results));
    for k in 0..4 {
        assert_unique(&case_ids(&dir.join(format!("part-{k}.parquet"))));
    }
}
