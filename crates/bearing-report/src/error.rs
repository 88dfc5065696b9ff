//! The one error type of the report crate.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    // The cause is part of the message and not also a `source()`, so that
    // a caller printing the error chain does not print it twice.
    #[error("{path}: {cause}")]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    /// A table that could not be read.
    #[error(transparent)]
    Read(#[from] bearing_table::TableError),
    /// A Parquet file that could not be written.
    #[error("{path}: {cause}")]
    Parquet {
        path: PathBuf,
        cause: parquet::errors::ParquetError,
    },
    #[error("{path}: {message}")]
    Table { path: PathBuf, message: String },
    #[error("{0}")]
    Arrow(#[from] arrow_schema::ArrowError),
    #[error("{option}: {message}")]
    Option {
        option: &'static str,
        message: String,
    },
    #[error("figure {path}: {message}")]
    Figure { path: PathBuf, message: String },
    #[error("simulating `{case}` for its figures: {message}")]
    Simulation { case: String, message: String },
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        ReportError::Io {
            path: path.into(),
            cause,
        }
    }

    pub(crate) fn option(option: &'static str, message: impl Into<String>) -> Self {
        ReportError::Option {
            option,
            message: message.into(),
        }
    }
}
