//! The only I/O of the crate: writing the scripts, and handing them to
//! sbatch.

use crate::error::SlurmError;
use crate::script::{ARRAY_SCRIPT, MERGE_SCRIPT, SUBMIT_SCRIPT, Scripts};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where [`write_scripts`] put the scripts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptPaths {
    pub array: PathBuf,
    pub merge: PathBuf,
    pub submit: PathBuf,
}

impl ScriptPaths {
    /// The paths of the scripts in `dir`.
    pub fn in_dir(dir: &Path) -> Self {
        ScriptPaths {
            array: dir.join(ARRAY_SCRIPT),
            merge: dir.join(MERGE_SCRIPT),
            submit: dir.join(SUBMIT_SCRIPT),
        }
    }
}

/// Writes the scripts into `scripts.dir` (made if missing, with the
/// `logs/` folder Slurm opens the task logs in: a missing one makes a task
/// fail without a log), each replaced in one rename and executable.
/// Rewriting them while jobs run is safe: sbatch keeps its own copy.
pub fn write_scripts(scripts: &Scripts) -> Result<ScriptPaths, SlurmError> {
    let logs = scripts.dir.join("logs");
    std::fs::create_dir_all(&logs).map_err(SlurmError::io(&logs))?;
    let paths = ScriptPaths::in_dir(&scripts.dir);
    for (path, text) in [
        (&paths.array, &scripts.array),
        (&paths.merge, &scripts.merge),
        (&paths.submit, &scripts.submit),
    ] {
        write_executable(path, text)?;
    }
    Ok(paths)
}

fn write_executable(path: &Path, text: &str) -> Result<(), SlurmError> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    let temporary = path.with_file_name(name);
    std::fs::write(&temporary, text).map_err(SlurmError::io(&temporary))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&temporary, std::fs::Permissions::from_mode(0o755))
            .map_err(SlurmError::io(&temporary))?;
    }
    std::fs::rename(&temporary, path).map_err(SlurmError::io(path))
}

/// The Slurm commands [`submit`] runs: normally `sbatch` and `squeue`,
/// found on `PATH`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Programs {
    pub sbatch: PathBuf,
    pub squeue: PathBuf,
}

impl Default for Programs {
    fn default() -> Self {
        Programs {
            sbatch: "sbatch".into(),
            squeue: "squeue".into(),
        }
    }
}

/// The job ids of a submitted sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submitted {
    pub array: u64,
    pub merge: u64,
    /// Tasks of earlier submissions of the same array script, still queued
    /// or running, that the merge job waits for too (`123_4`).
    pub earlier: Vec<String>,
}

/// The arguments of the array's sbatch: `extra` (such as `--array=2`)
/// override the script's `#SBATCH` lines.
pub fn array_command(paths: &ScriptPaths, extra: &[String]) -> Vec<OsString> {
    let mut args: Vec<OsString> = vec!["--parsable".into()];
    args.extend(extra.iter().map(OsString::from));
    args.push(paths.array.clone().into());
    args
}

/// The arguments of the merge job's sbatch: after array job `array` and
/// the `earlier` tasks all succeeded (`afterok` over every task).
pub fn merge_command(paths: &ScriptPaths, array: u64, earlier: &[String]) -> Vec<OsString> {
    let mut dependency = format!("--dependency=afterok:{array}");
    for task in earlier {
        dependency.push(':');
        dependency.push_str(task);
    }
    vec![
        "--parsable".into(),
        dependency.into(),
        paths.merge.clone().into(),
    ]
}

/// The arguments of the squeue that lists this user's queued and running
/// jobs, one line per array task: `ID|SCRIPT`.
pub fn queue_command() -> Vec<OsString> {
    ["--me", "--noheader", "--array", "--format=%i|%o"]
        .map(OsString::from)
        .to_vec()
}

/// The tasks in `queue` (the output of [`queue_command`]) that run the
/// script `array`.
pub fn earlier_tasks(queue: &str, array: &Path) -> Vec<String> {
    let script = array.to_string_lossy();
    queue
        .lines()
        .filter_map(|line| line.trim().split_once('|'))
        .filter(|(_, command)| *command == script)
        .map(|(id, _)| id.to_string())
        .collect()
}

/// The job id that `sbatch --parsable` prints: `ID` or `ID;CLUSTER`.
pub fn parse_job_id(stdout: &str) -> Option<u64> {
    let line = stdout.lines().map(str::trim).rfind(|l| !l.is_empty())?;
    let id = line.split(';').next()?.trim();
    id.parse().ok()
}

/// Submits the array, then the merge job after it and after the tasks of
/// earlier submissions still in the queue (so that resubmitting one shard
/// while the others run merges once they are all done). `array_args` go to
/// the array's sbatch only.
pub fn submit(
    paths: &ScriptPaths,
    programs: &Programs,
    array_args: &[String],
) -> Result<Submitted, SlurmError> {
    let queue = run(&programs.squeue, &queue_command(), &paths.submit)?;
    let earlier = earlier_tasks(&queue, &paths.array);
    let array = job_id(
        &programs.sbatch,
        &array_command(paths, array_args),
        &paths.submit,
    )?;
    let merge = job_id(
        &programs.sbatch,
        &merge_command(paths, array, &earlier),
        &paths.submit,
    )
    .map_err(|source| SlurmError::MergeNotSubmitted {
        array,
        merge: paths.merge.clone(),
        source: Box::new(source),
    })?;
    Ok(Submitted {
        array,
        merge,
        earlier,
    })
}

fn job_id(sbatch: &Path, args: &[OsString], submit: &Path) -> Result<u64, SlurmError> {
    let stdout = run(sbatch, args, submit)?;
    parse_job_id(&stdout).ok_or_else(|| SlurmError::JobId {
        command: command_text(sbatch, args),
        stdout: stdout.trim().to_string(),
    })
}

fn command_text(program: &Path, args: &[OsString]) -> String {
    std::iter::once(program.as_os_str())
        .chain(args.iter().map(OsString::as_os_str))
        .map(|a| a.to_string_lossy())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs a Slurm command and returns its standard output.
fn run(program: &Path, args: &[OsString], submit: &Path) -> Result<String, SlurmError> {
    let output = Command::new(program)
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|source| SlurmError::NoSlurm {
            program: program.display().to_string(),
            submit: submit.to_path_buf(),
            source,
        })?;
    if !output.status.success() {
        return Err(SlurmError::Failed {
            command: command_text(program, args),
            status: output.status.to_string(),
            stderr: String::from_utf8_lossy(&output.stderr).trim().to_string(),
        });
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn job_ids_with_and_without_a_cluster() {
        assert_eq!(parse_job_id("4242\n"), Some(4242));
        assert_eq!(parse_job_id("4242;cluster-a\n"), Some(4242));
        assert_eq!(parse_job_id("sbatch: warning: x\n77\n"), Some(77));
        assert_eq!(parse_job_id(""), None);
        assert_eq!(parse_job_id("Submitted batch job 12\n"), None);
    }

    #[test]
    fn commands() {
        let paths = ScriptPaths::in_dir(Path::new("/s/big"));
        assert_eq!(
            array_command(&paths, &["--array=2".into()]),
            ["--parsable", "--array=2", "/s/big/array.sh"].map(OsString::from)
        );
        assert_eq!(
            merge_command(&paths, 17, &[]),
            ["--parsable", "--dependency=afterok:17", "/s/big/merge.sh"].map(OsString::from)
        );
        assert_eq!(
            merge_command(&paths, 17, &["11_2".into(), "11_3".into()])[1],
            "--dependency=afterok:17:11_2:11_3"
        );
    }

    #[test]
    fn earlier_tasks_are_those_of_the_same_script() {
        let queue = "11_2|/s/big/array.sh\n11_3|/s/big/array.sh\n12|/s/big/merge.sh\n\
                     9_0|/s/other/array.sh\n13|/s/big/array.sh.old\n";
        assert_eq!(
            earlier_tasks(queue, Path::new("/s/big/array.sh")),
            ["11_2", "11_3"]
        );
        assert!(earlier_tasks("", Path::new("/s/big/array.sh")).is_empty());
    }

    /// A stand-in for a Slurm command: appends its arguments to `log` and
    /// prints `output` (a shell word list).
    #[cfg(unix)]
    fn stand_in(dir: &Path, name: &str, output: &str) -> PathBuf {
        use std::os::unix::fs::PermissionsExt;
        let path = dir.join(name);
        let log = dir.join("calls");
        let text = format!(
            "#!/bin/sh\necho {name} \"$@\" >> '{log}'\n{output}\n",
            log = log.display()
        );
        std::fs::write(&path, text).unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
        path
    }

    #[cfg(unix)]
    #[test]
    fn submit_with_stand_ins_for_sbatch_and_squeue() {
        let dir = tempfile::tempdir().unwrap();
        let log = dir.path().join("calls");
        let programs = Programs {
            // 100 for the first call, 101 for the second.
            sbatch: stand_in(
                dir.path(),
                "sbatch",
                &format!(
                    "echo \"$((100 + $(wc -l < '{}') - 2));local\"",
                    log.display()
                ),
            ),
            squeue: stand_in(
                dir.path(),
                "squeue",
                "printf '7_3|/s/big/array.sh\\n8|/s/big/merge.sh\\n'",
            ),
        };
        let paths = ScriptPaths::in_dir(Path::new("/s/big"));
        let submitted = submit(&paths, &programs, &["--array=1".into()]).unwrap();
        assert_eq!(
            submitted,
            Submitted {
                array: 100,
                merge: 101,
                earlier: vec!["7_3".into()]
            }
        );
        assert_eq!(
            std::fs::read_to_string(&log).unwrap(),
            "squeue --me --noheader --array --format=%i|%o\n\
             sbatch --parsable --array=1 /s/big/array.sh\n\
             sbatch --parsable --dependency=afterok:100:7_3 /s/big/merge.sh\n"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_refused_merge_job_names_the_array_already_submitted() {
        let dir = tempfile::tempdir().unwrap();
        let log = dir.path().join("calls");
        let programs = Programs {
            // The first sbatch succeeds, the second fails.
            sbatch: stand_in(
                dir.path(),
                "sbatch",
                &format!(
                    "if [ $(wc -l < '{}') -gt 2 ]; then echo 'sbatch: error: Invalid dependency' >&2; exit 1; fi; echo 55",
                    log.display()
                ),
            ),
            squeue: stand_in(dir.path(), "squeue", "true"),
        };
        let paths = ScriptPaths::in_dir(Path::new("/s/big"));
        let message = submit(&paths, &programs, &[]).unwrap_err().to_string();
        assert!(
            message.starts_with("array job 55 was submitted, but its merge job was not: `"),
            "{message}"
        );
        assert!(
            message.contains("sbatch: error: Invalid dependency"),
            "{message}"
        );
        assert!(
            message.ends_with("submit /s/big/merge.sh (or cancel the array: scancel 55)"),
            "{message}"
        );
    }

    #[test]
    fn a_missing_slurm_says_where_to_submit_from() {
        let paths = ScriptPaths::in_dir(Path::new("/s/big"));
        let programs = Programs {
            sbatch: "/nonexistent/sbatch".into(),
            squeue: "/nonexistent/squeue".into(),
        };
        let message = submit(&paths, &programs, &[]).unwrap_err().to_string();
        assert!(
            message.starts_with("cannot run `/nonexistent/squeue`: "),
            "{message}"
        );
        assert!(
            message.ends_with("or run `bash /s/big/submit.sh` there"),
            "{message}"
        );
    }
}
