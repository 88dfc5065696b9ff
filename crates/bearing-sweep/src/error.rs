//! Errors of a sweep. A spec error names the field as the user wrote it and
//! its line; everything else names the file it is about. Each of them stops
//! the sweep before or between cases (exit code 2); a case that fails is not
//! an error here but a `failed` row of the table.

use std::fmt;
use std::path::PathBuf;

/// What is wrong with a sweep spec.
///
/// `field` is a path into the spec as written, such as `axes[1].range.step`
/// or `base.operating.speed_rpm`; `line` is 1-based.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SpecError {
    pub field: String,
    pub line: Option<usize>,
    pub message: String,
}

impl SpecError {
    pub(crate) fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            line: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

/// Why a sweep, a resume or a merge stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{}: {error}", path.display())]
    Spec { path: PathBuf, error: SpecError },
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
    /// An output, a resume or a merge that does not fit: a different spec,
    /// an unreadable table, an output that already exists.
    #[error("{0}")]
    Refused(String),
    #[error("{0}")]
    Usage(String),
    /// A file that could not be written, with what was being written.
    #[error("{0}")]
    Write(String),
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
