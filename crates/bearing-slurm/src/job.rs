//! What an array job is made of, and the checks that keep every value
//! safe to write into an `#SBATCH` line or a shell command.

use crate::error::SlurmError;
use std::path::{Path, PathBuf};

/// The usual sbatch knobs, applied to every array task and to the merge
/// job (which always asks for one CPU).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Resources {
    /// `--job-name`; the merge job is `NAME-merge`.
    pub job_name: String,
    /// `--partition`, or the cluster's default partition.
    pub partition: Option<String>,
    /// `--time` of each task, in any Slurm form (`90`, `1:30:00`,
    /// `2-00:00:00`), or the partition's default.
    pub time: Option<String>,
    /// `--cpus-per-task` of each array task, also its `--threads`.
    pub cpus_per_task: u32,
    /// `--mem` of each task (`4G`, `500M`), or the partition's default.
    pub mem: Option<String>,
    /// Further sbatch options, one word each (`--account=NAME`,
    /// `--qos=long`), written as `#SBATCH` lines of both scripts.
    pub extra: Vec<String>,
}

impl Default for Resources {
    fn default() -> Self {
        Resources {
            job_name: "bearing-sweep".to_string(),
            partition: None,
            time: None,
            cpus_per_task: 1,
            mem: None,
            extra: Vec::new(),
        }
    }
}

/// One sweep run as a Slurm job array: task K runs shard K of `shards`
/// into `DIR/part-K.parquet`, then a merge job writes
/// `DIR/results.parquet`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayJob {
    /// The `bearing` executable the tasks run, absolute.
    pub bearing: PathBuf,
    /// The sweep spec, absolute.
    pub spec: PathBuf,
    /// The output folder, absolute: parts, results, scripts, `logs/`.
    pub dir: PathBuf,
    /// Number of shards, one array task each.
    pub shards: u64,
    pub resources: Resources,
    /// The command that wrote the scripts, for their header comment.
    pub command: Option<String>,
}

/// sbatch options that `bearing slurm` writes itself, and the flag that
/// sets each instead of `--sbatch-arg`.
const OWN_OPTIONS: &[(&str, Option<char>, &str)] = &[
    ("array", Some('a'), "--shards"),
    ("output", Some('o'), "--out (logs go to DIR/logs)"),
    ("error", Some('e'), "--out (logs go to DIR/logs)"),
    ("job-name", Some('J'), "--job-name"),
    (
        "dependency",
        Some('d'),
        "--submit (the merge job waits for the array)",
    ),
    ("cpus-per-task", Some('c'), "--cpus-per-task"),
    ("partition", Some('p'), "--partition"),
    ("time", Some('t'), "--time"),
    ("mem", None, "--mem"),
    (
        "open-mode",
        None,
        "nothing: logs are appended, so a resubmitted task keeps the log of the first",
    ),
];

impl ArrayJob {
    /// `DIR/part-K.parquet`, the table of shard `k`.
    pub fn part(&self, k: u64) -> PathBuf {
        self.dir.join(format!("part-{k}.parquet"))
    }

    /// `DIR/results.parquet`, the merged table.
    pub fn results(&self) -> PathBuf {
        self.dir.join("results.parquet")
    }

    /// `DIR/logs`: one log per task (`part-K.out`) and `merge.out`.
    pub fn logs(&self) -> PathBuf {
        self.dir.join("logs")
    }

    /// Checks every value before it is written into a script: a message
    /// names the flag and the fix.
    pub fn validate(&self) -> Result<(), SlurmError> {
        if self.shards == 0 {
            return Err(SlurmError::option("--shards", "0", "at least 1 shard"));
        }
        let r = &self.resources;
        if r.cpus_per_task == 0 {
            return Err(SlurmError::option(
                "--cpus-per-task",
                "0",
                "at least 1 CPU per task",
            ));
        }
        absolute("--bearing", &self.bearing)?;
        absolute("SPEC", &self.spec)?;
        absolute("--out", &self.dir)?;
        // The folder goes into `#SBATCH --output=DIR/logs/part-%a.out`,
        // which sbatch reads without shell quoting and where `%` is a
        // pattern; `|` separates the fields of the squeue output that
        // submit.sh reads.
        let dir = self.dir.to_string_lossy();
        if let Some(c) = dir
            .chars()
            .find(|&c| c == '%' || c == '|' || unsafe_in_directive(c))
        {
            return Err(SlurmError::option(
                "--out",
                &dir,
                &format!(
                    "{} in a folder name cannot go into an #SBATCH line; choose a folder without spaces, quotes, `%` or `|`",
                    describe(c)
                ),
            ));
        }
        word("--job-name", &r.job_name)?;
        if let Some(partition) = &r.partition {
            word("--partition", partition)?;
        }
        if let Some(time) = &r.time {
            check_time(time)?;
        }
        if let Some(mem) = &r.mem {
            check_mem(mem)?;
        }
        for arg in &r.extra {
            check_extra(arg)?;
        }
        Ok(())
    }
}

fn absolute(flag: &str, path: &Path) -> Result<(), SlurmError> {
    let text = path.to_string_lossy();
    if !path.is_absolute() {
        return Err(SlurmError::option(
            flag,
            &text,
            "must be an absolute path: tasks run in another working directory",
        ));
    }
    if text.contains(['\n', '\r']) || path.to_str().is_none() {
        return Err(SlurmError::option(
            flag,
            &text,
            "must be valid UTF-8 without line breaks",
        ));
    }
    Ok(())
}

/// Characters an `#SBATCH` line cannot hold unquoted.
fn unsafe_in_directive(c: char) -> bool {
    c.is_whitespace() || c.is_control() || matches!(c, '"' | '\'' | '\\' | '#')
}

fn describe(c: char) -> String {
    match c {
        ' ' => "a space".to_string(),
        '\n' | '\r' => "a line break".to_string(),
        '\t' => "a tab".to_string(),
        c => format!("`{c}`"),
    }
}

/// A value that goes into an `#SBATCH` line as one word.
fn word(flag: &str, value: &str) -> Result<(), SlurmError> {
    if value.is_empty() {
        return Err(SlurmError::option(flag, value, "must not be empty"));
    }
    if let Some(c) = value.chars().find(|&c| unsafe_in_directive(c)) {
        return Err(SlurmError::option(
            flag,
            value,
            &format!(
                "{} cannot go into an #SBATCH line: write one word",
                describe(c)
            ),
        ));
    }
    Ok(())
}

/// Slurm's time forms: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`.
fn check_time(time: &str) -> Result<(), SlurmError> {
    let numbers = |s: &str, most: usize| {
        let fields: Vec<&str> = s.split(':').collect();
        fields.len() <= most
            && fields
                .iter()
                .all(|f| !f.is_empty() && f.bytes().all(|b| b.is_ascii_digit()))
    };
    let ok = match time.split_once('-') {
        Some((days, rest)) => numbers(days, 1) && numbers(rest, 3),
        None => numbers(time, 3),
    };
    if ok {
        Ok(())
    } else {
        Err(SlurmError::option(
            "--time",
            time,
            "write minutes (`90`), `HH:MM:SS` (`1:30:00`) or `D-HH:MM:SS` (`2-00:00:00`)",
        ))
    }
}

/// A size with an optional unit: `4000`, `500M`, `4G`, `1T`.
fn check_mem(mem: &str) -> Result<(), SlurmError> {
    let digits = mem.trim_end_matches(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't']);
    let suffix = mem.len() - digits.len();
    if !digits.is_empty() && suffix <= 1 && digits.bytes().all(|b| b.is_ascii_digit()) {
        Ok(())
    } else {
        Err(SlurmError::option(
            "--mem",
            mem,
            "write a size in megabytes (`4000`) or with a unit K, M, G or T (`4G`)",
        ))
    }
}

fn check_extra(arg: &str) -> Result<(), SlurmError> {
    word("--sbatch-arg", arg)?;
    if !arg.starts_with('-') {
        return Err(SlurmError::option(
            "--sbatch-arg",
            arg,
            "must be an sbatch option such as `--account=NAME`",
        ));
    }
    let (long, short) = match arg.strip_prefix("--") {
        Some(rest) => (rest.split('=').next().unwrap_or(""), None),
        None => ("", arg[1..].chars().next()),
    };
    for &(name, letter, flag) in OWN_OPTIONS {
        if long == name || (short.is_some() && short == letter) {
            return Err(SlurmError::option(
                "--sbatch-arg",
                arg,
                &format!("bearing slurm writes this option itself: set it with {flag}"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> ArrayJob {
        ArrayJob {
            bearing: "/opt/bearing/bin/bearing".into(),
            spec: "/projects/bearings/sweeps/big.toml".into(),
            dir: "/scratch/bearings/big".into(),
            shards: 4,
            resources: Resources::default(),
            command: None,
        }
    }

    fn message(job: &ArrayJob) -> String {
        job.validate().unwrap_err().to_string()
    }

    #[test]
    fn a_plain_job_is_valid() {
        job().validate().unwrap();
    }

    #[test]
    fn zero_shards_or_cpus_name_their_flag() {
        let mut j = job();
        j.shards = 0;
        assert_eq!(message(&j), "--shards `0`: at least 1 shard");
        let mut j = job();
        j.resources.cpus_per_task = 0;
        assert_eq!(message(&j), "--cpus-per-task `0`: at least 1 CPU per task");
    }

    #[test]
    fn relative_paths_are_refused() {
        let mut j = job();
        j.dir = "results/big".into();
        assert_eq!(
            message(&j),
            "--out `results/big`: must be an absolute path: tasks run in another working directory"
        );
    }

    #[test]
    fn a_folder_with_a_space_or_percent_is_refused() {
        let mut j = job();
        j.dir = "/scratch/my runs".into();
        assert!(message(&j).starts_with("--out `/scratch/my runs`: a space in a folder name"));
        j.dir = "/scratch/100%".into();
        assert!(message(&j).contains("`%` in a folder name"));
    }

    #[test]
    fn times_in_every_slurm_form_pass_and_others_fail() {
        for good in ["90", "30:00", "1:30:00", "2-0", "2-12:00", "2-00:00:00"] {
            check_time(good).unwrap_or_else(|e| panic!("{good}: {e}"));
        }
        for bad in ["", "1h", "1:2:3:4", "-5", "1-", "1::00", "2-1:00:00:00"] {
            assert!(check_time(bad).is_err(), "{bad} passed");
        }
    }

    #[test]
    fn memory_sizes() {
        for good in ["4000", "500M", "4G", "1t"] {
            check_mem(good).unwrap();
        }
        for bad in ["", "G", "4GB", "4.5G", "-1"] {
            assert!(check_mem(bad).is_err(), "{bad} passed");
        }
    }

    #[test]
    fn extra_options_that_bearing_writes_itself_are_refused() {
        let mut j = job();
        j.resources.extra = vec!["--account=proj".into(), "--qos=long".into()];
        j.validate().unwrap();
        for (arg, flag) in [
            ("--array=0-9", "--shards"),
            ("-p", "--partition"),
            ("--time=10", "--time"),
            ("-o", "--out"),
            ("--dependency=afterok:1", "--submit"),
        ] {
            j.resources.extra = vec![arg.into()];
            let m = message(&j);
            assert!(m.contains(&format!("set it with {flag}")), "{arg}: {m}");
        }
        j.resources.extra = vec!["account=proj".into()];
        assert!(message(&j).contains("must be an sbatch option"));
        j.resources.extra = vec!["--comment=two words".into()];
        assert!(message(&j).contains("a space cannot go into an #SBATCH line"));
    }
}
