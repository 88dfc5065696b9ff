//! The three scripts as text. Nothing here touches the disk or runs
//! anything: [`ArrayJob::render`] is a pure function of the job, so the
//! scripts are reviewed (and tested) exactly as they will be submitted.

use crate::error::SlurmError;
use crate::job::{ArrayJob, Resources};
use std::fmt::Write;
use std::path::Path;

/// The scripts of an array job, to write with [`crate::write_scripts`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scripts {
    /// The folder they belong in, the job's `DIR`.
    pub dir: std::path::PathBuf,
    /// `array.sh`: the sbatch array, task K runs shard K.
    pub array: String,
    /// `merge.sh`: merges the parts into `results.parquet`.
    pub merge: String,
    /// `submit.sh`: the array, then the merge after it.
    pub submit: String,
}

/// File names of the scripts in `DIR`.
pub const ARRAY_SCRIPT: &str = "array.sh";
pub const MERGE_SCRIPT: &str = "merge.sh";
pub const SUBMIT_SCRIPT: &str = "submit.sh";

impl ArrayJob {
    /// Validates the job and writes its scripts as text.
    pub fn render(&self) -> Result<Scripts, SlurmError> {
        self.validate()?;
        Ok(Scripts {
            dir: self.dir.clone(),
            array: self.array_script(),
            merge: self.merge_script(),
            submit: self.submit_script(),
        })
    }

    fn header(&self, out: &mut String, what: &str) {
        let version = env!("CARGO_PKG_VERSION");
        let _ = writeln!(out, "#!/usr/bin/env bash");
        let _ = writeln!(
            out,
            "# {what} of the sweep {}, written by `bearing slurm` {version}",
            self.spec.display()
        );
        if let Some(command) = &self.command {
            let _ = writeln!(out, "# with: {}", command.replace(['\n', '\r'], " "));
        }
        let _ = writeln!(out, "#");
    }

    fn array_script(&self) -> String {
        let n = self.shards;
        let dir = self.dir.display();
        let mut s = String::new();
        self.header(&mut s, &format!("Slurm job array ({n} shards)"));
        let _ = write!(
            s,
            "\
# Task K runs shard K (the cases whose case_index mod {n} is K: long and
# short cases spread over every shard) into {dir}/part-K.parquet.
# A task that was preempted, cancelled or failed is run again with the same
# script and computes only the cases its part lacks (--resume):
#   sbatch {dir}/{ARRAY_SCRIPT}              every shard (finished ones end at once)
#   sbatch --array=K {dir}/{ARRAY_SCRIPT}    shard K alone
# {dir}/{SUBMIT_SCRIPT} does either, then the merge job.
"
        );
        let _ = writeln!(s, "#SBATCH --job-name={}", self.resources.job_name);
        let _ = writeln!(s, "#SBATCH --array=0-{}", n - 1);
        let _ = writeln!(s, "#SBATCH --output={dir}/logs/part-%a.out");
        let _ = writeln!(s, "#SBATCH --open-mode=append");
        directives(&mut s, &self.resources, self.resources.cpus_per_task);
        let _ = write!(
            s,
            "\
set -euo pipefail
shard=${{SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is a Slurm array task}}
threads=${{SLURM_CPUS_PER_TASK:-1}}
dir={dir_q}
echo \"bearing slurm: shard $shard/{n}, job ${{SLURM_JOB_ID:-?}} on $(hostname), $threads threads, $(date -u +%FT%TZ)\"
# One task a shard at a time: a resubmission while an earlier task of the
# shard still runs has nothing to do (its merge job waits for that task).
exec 9>>\"$dir/logs/part-$shard.lock\"
if command -v flock >/dev/null && ! flock --nonblock 9; then
    echo \"bearing slurm: shard $shard/{n} is being computed by another task: nothing to do\"
    exit 0
fi
status=0
{bearing} sweep {spec} --shard \"$shard/{n}\" --threads \"$threads\" --resume --out \"$dir/part-$shard.parquet\" || status=$?
# Exit code 1: the part is complete, some of its cases failed (rows with
# status = 'failed'). The task did its work, and the merge job must run.
if ((status == 1)); then
    echo \"bearing slurm: shard $shard/{n} is complete, with failed cases: see its error column\"
    exit 0
fi
exit \"$status\"
",
            dir_q = quote(&self.dir),
            bearing = quote(&self.bearing),
            spec = quote(&self.spec),
        );
        s
    }

    fn merge_script(&self) -> String {
        let n = self.shards;
        let mut s = String::new();
        self.header(&mut s, "Merge job");
        let _ = write!(
            s,
            "\
# Runs once every array task succeeded (submit.sh and `bearing slurm
# --submit` pass --dependency=afterok:ARRAY_JOB_ID; it is cancelled if a
# task fails) and combines the {n} parts into {results}.
# Exit code 1 if a case of the plan is missing or duplicated.
",
            results = self.results().display()
        );
        let _ = writeln!(s, "#SBATCH --job-name={}-merge", self.resources.job_name);
        let _ = writeln!(s, "#SBATCH --output={}/logs/merge.out", self.dir.display());
        let _ = writeln!(s, "#SBATCH --open-mode=append");
        let _ = writeln!(s, "#SBATCH --kill-on-invalid-dep=yes");
        directives(&mut s, &self.resources, 1);
        let _ = write!(
            s,
            "\
set -euo pipefail
dir={dir}
parts=()
for ((k = 0; k < {n}; k++)); do parts+=(\"$dir/part-$k.parquet\"); done
exec 9>>\"$dir/logs/merge.lock\"
if command -v flock >/dev/null; then flock 9; fi
exec {bearing} merge --force \"${{parts[@]}}\" --out \"$dir/results.parquet\"
",
            dir = quote(&self.dir),
            bearing = quote(&self.bearing),
        );
        s
    }

    fn submit_script(&self) -> String {
        let mut s = String::new();
        self.header(&mut s, "Submission");
        let _ = write!(
            s,
            "\
# Submits the array job, then the merge job after it and after the tasks
# of earlier submissions of this array that are still queued or running.
# Arguments go to the array's sbatch: `--array=2` or `--array=1,3` runs
# only those shards again (the other parts must be complete, or on their
# way, for the merge to succeed).
set -euo pipefail
script={array}
earlier=$(squeue --me --noheader --array --format='%i|%o' | awk -F'|' -v s=\"$script\" '$2 == s {{ printf \":%s\", $1 }}')
array=$(sbatch --parsable \"$@\" \"$script\")
array=${{array%%;*}}
merge=$(sbatch --parsable --dependency=afterok:\"$array$earlier\" {merge})
merge=${{merge%%;*}}
echo \"array job $array\"
echo \"merge job $merge (afterok:$array$earlier)\"
",
            array = quote(&self.dir.join(ARRAY_SCRIPT)),
            merge = quote(&self.dir.join(MERGE_SCRIPT)),
        );
        s
    }
}

/// The resource lines shared by both jobs.
fn directives(s: &mut String, r: &Resources, cpus: u32) {
    let _ = writeln!(s, "#SBATCH --cpus-per-task={cpus}");
    for (name, value) in [
        ("partition", &r.partition),
        ("time", &r.time),
        ("mem", &r.mem),
    ] {
        if let Some(value) = value {
            let _ = writeln!(s, "#SBATCH --{name}={value}");
        }
    }
    for arg in &r.extra {
        let _ = writeln!(s, "#SBATCH {arg}");
    }
}

/// A path as one shell word, in single quotes unless it needs none.
pub fn quote(path: &Path) -> String {
    let text = path.to_string_lossy();
    let plain = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+,:@=".contains(c));
    if plain {
        text.into_owned()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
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
            resources: Resources {
                job_name: "bearing-big".into(),
                ..Resources::default()
            },
            command: Some("bearing slurm big.toml --shards 4 --out /scratch/bearings/big".into()),
        }
    }

    /// The lines of a script that are neither comments nor blank.
    fn code(script: &str) -> Vec<&str> {
        script
            .lines()
            .filter(|l| !l.is_empty() && (!l.starts_with('#') || l.starts_with("#SBATCH")))
            .collect()
    }

    #[test]
    fn the_array_script_runs_shard_k_with_resume() {
        let scripts = job().render().unwrap();
        assert_eq!(
            code(&scripts.array),
            [
                "#SBATCH --job-name=bearing-big",
                "#SBATCH --array=0-3",
                "#SBATCH --output=/scratch/bearings/big/logs/part-%a.out",
                "#SBATCH --open-mode=append",
                "#SBATCH --cpus-per-task=1",
                "set -euo pipefail",
                "shard=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is a Slurm array task}",
                "threads=${SLURM_CPUS_PER_TASK:-1}",
                "dir=/scratch/bearings/big",
                "echo \"bearing slurm: shard $shard/4, job ${SLURM_JOB_ID:-?} on $(hostname), $threads threads, $(date -u +%FT%TZ)\"",
                "exec 9>>\"$dir/logs/part-$shard.lock\"",
                "if command -v flock >/dev/null && ! flock --nonblock 9; then",
                "    echo \"bearing slurm: shard $shard/4 is being computed by another task: nothing to do\"",
                "    exit 0",
                "fi",
                "status=0",
                "/opt/bearing/bin/bearing sweep /projects/bearings/sweeps/big.toml --shard \"$shard/4\" --threads \"$threads\" --resume --out \"$dir/part-$shard.parquet\" || status=$?",
                "if ((status == 1)); then",
                "    echo \"bearing slurm: shard $shard/4 is complete, with failed cases: see its error column\"",
                "    exit 0",
                "fi",
                "exit \"$status\"",
            ]
        );
        assert!(scripts.array.starts_with("#!/usr/bin/env bash\n"));
        assert!(
            scripts.array.contains(
                "# with: bearing slurm big.toml --shards 4 --out /scratch/bearings/big\n"
            )
        );
    }

    #[test]
    fn the_merge_script_merges_every_part_and_dies_with_a_failed_array() {
        let scripts = job().render().unwrap();
        assert_eq!(
            code(&scripts.merge),
            [
                "#SBATCH --job-name=bearing-big-merge",
                "#SBATCH --output=/scratch/bearings/big/logs/merge.out",
                "#SBATCH --open-mode=append",
                "#SBATCH --kill-on-invalid-dep=yes",
                "#SBATCH --cpus-per-task=1",
                "set -euo pipefail",
                "dir=/scratch/bearings/big",
                "parts=()",
                "for ((k = 0; k < 4; k++)); do parts+=(\"$dir/part-$k.parquet\"); done",
                "exec 9>>\"$dir/logs/merge.lock\"",
                "if command -v flock >/dev/null; then flock 9; fi",
                "exec /opt/bearing/bin/bearing merge --force \"${parts[@]}\" --out \"$dir/results.parquet\"",
            ]
        );
    }

    #[test]
    fn resources_go_to_both_jobs_and_the_merge_takes_one_cpu() {
        let mut job = job();
        job.resources = Resources {
            job_name: "big".into(),
            partition: Some("compute".into()),
            time: Some("2:00:00".into()),
            cpus_per_task: 8,
            mem: Some("4G".into()),
            extra: vec!["--account=proj42".into(), "--qos=long".into()],
        };
        let scripts = job.render().unwrap();
        let tail = [
            "#SBATCH --partition=compute",
            "#SBATCH --time=2:00:00",
            "#SBATCH --mem=4G",
            "#SBATCH --account=proj42",
            "#SBATCH --qos=long",
        ];
        let array = code(&scripts.array);
        assert_eq!(array[4], "#SBATCH --cpus-per-task=8");
        assert_eq!(array[5..10], tail);
        let merge = code(&scripts.merge);
        assert_eq!(merge[4], "#SBATCH --cpus-per-task=1");
        assert_eq!(merge[5..10], tail);
    }

    #[test]
    fn one_shard_is_an_array_of_one_task() {
        let mut job = job();
        job.shards = 1;
        let scripts = job.render().unwrap();
        assert!(scripts.array.contains("#SBATCH --array=0-0\n"));
        assert!(scripts.array.contains("--shard \"$shard/1\""));
        assert!(scripts.merge.contains("k < 1;"));
    }

    #[test]
    fn the_submit_script_chains_the_merge_after_the_array() {
        let scripts = job().render().unwrap();
        assert_eq!(
            code(&scripts.submit),
            [
                "set -euo pipefail",
                "script=/scratch/bearings/big/array.sh",
                "earlier=$(squeue --me --noheader --array --format='%i|%o' | awk -F'|' -v s=\"$script\" '$2 == s { printf \":%s\", $1 }')",
                "array=$(sbatch --parsable \"$@\" \"$script\")",
                "array=${array%%;*}",
                "merge=$(sbatch --parsable --dependency=afterok:\"$array$earlier\" /scratch/bearings/big/merge.sh)",
                "merge=${merge%%;*}",
                "echo \"array job $array\"",
                "echo \"merge job $merge (afterok:$array$earlier)\"",
            ]
        );
    }

    #[test]
    fn paths_with_spaces_or_quotes_are_quoted_for_the_shell() {
        let mut job = job();
        job.spec = "/projects/bearings/my sweeps/it's big.toml".into();
        job.bearing = "/opt/bearing $HOME/bearing".into();
        let scripts = job.render().unwrap();
        assert!(scripts.array.contains(
            "\n'/opt/bearing $HOME/bearing' sweep '/projects/bearings/my sweeps/it'\\''s big.toml' --shard"
        ));
    }

    #[test]
    fn quoting() {
        assert_eq!(quote(Path::new("/a/b-c_d.e")), "/a/b-c_d.e");
        assert_eq!(quote(Path::new("/a b")), "'/a b'");
        assert_eq!(quote(Path::new("/it's")), r"'/it'\''s'");
        assert_eq!(quote(Path::new("/$x`y`")), "'/$x`y`'");
        assert_eq!(quote(Path::new("")), "''");
    }

    #[test]
    fn an_invalid_job_renders_nothing() {
        let mut job = job();
        job.shards = 0;
        assert!(job.render().is_err());
    }
}
