//! Errors of a sweep. A spec error is a `bearing_case::FieldError`, as a
//! case file's is: the spec file, the line, the field as the user wrote it
//! (`axes[1].range.step`, `base.operating.speed_rpm`); everything else
//! names the file it is about. Each of them stops the sweep before or
//! between cases (exit code 2); a case that fails is not an error here but
//! a `failed` row of the table.

use bearing_case::FieldError;
use bearing_table::TableError;
use std::path::PathBuf;

/// Why a sweep, a resume or a merge stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The error names the spec file.
    #[error(transparent)]
    Spec(FieldError),
    /// A table that could not be read back.
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Parquet {
        path: PathBuf,
        #[source]
        source: parquet::errors::ParquetError,
    },
    #[error("{}: {source}", path.display())]
    Arrow {
        path: PathBuf,
        #[source]
        source: arrow_schema::ArrowError,
    },
    /// A table or part file whose rows changed after it was written, or
    /// that does not match its plan.
    #[error("{}: corrupt: {message}", path.display())]
    Corrupt { path: PathBuf, message: String },
    /// An output, a resume or a merge that does not fit: a different spec,
    /// an unreadable table, an output that already exists.
    #[error("{0}")]
    Refused(String),
    #[error("{0}")]
    Usage(String),
    /// A file that could not be written, with what was being written.
    #[error("{0}")]
    Write(String),
    /// The run was cancelled: `done` of the `total` cases of its shard are
    /// on disk, the ones of this run in the part files of `parts`.
    #[error(
        "cancelled: {done} of {total} cases are on disk in {}; --resume continues the sweep",
        parts.display()
    )]
    Cancelled {
        parts: PathBuf,
        done: u64,
        total: u64,
    },
}

impl SweepError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> SweepError {
        let path = path.into();
        move |source| SweepError::Io { path, source }
    }

    pub(crate) fn parquet(
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(parquet::errors::ParquetError) -> SweepError {
        let path = path.into();
        move |source| SweepError::Parquet { path, source }
    }

    pub(crate) fn arrow(
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(arrow_schema::ArrowError) -> SweepError {
        let path = path.into();
        move |source| SweepError::Arrow { path, source }
    }
}
