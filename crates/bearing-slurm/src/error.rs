use std::path::PathBuf;

/// What can go wrong between options and submitted jobs.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// An option that cannot go into a script: the flag, its value, the fix.
    #[error("{flag} `{value}`: {reason}")]
    Option {
        flag: String,
        value: String,
        reason: String,
    },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// sbatch or squeue could not be started at all.
    #[error(
        "cannot run `{program}`: {source}; submit from a machine with Slurm (a login node), or run `bash {}` there",
        submit.display()
    )]
    NoSlurm {
        program: String,
        submit: PathBuf,
        source: std::io::Error,
    },
    /// sbatch or squeue ran and failed (sbatch refused the job).
    #[error("`{command}` failed ({status}): {stderr}")]
    Failed {
        command: String,
        status: String,
        stderr: String,
    },
    /// `sbatch --parsable` printed something other than `ID` or
    /// `ID;CLUSTER`.
    #[error("`{command}` printed `{stdout}`, not a job id")]
    JobId { command: String, stdout: String },
    /// The array went in, its merge job did not: the array runs anyway.
    #[error(
        "array job {array} was submitted, but its merge job was not: {source}. The array runs; once it is done, submit {} (or cancel the array: scancel {array})",
        merge.display()
    )]
    MergeNotSubmitted {
        array: u64,
        merge: PathBuf,
        source: Box<SlurmError>,
    },
}

impl SlurmError {
    pub(crate) fn option(flag: &str, value: &str, reason: &str) -> Self {
        SlurmError::Option {
            flag: flag.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| SlurmError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
