//! Why a table could not be read.

use std::path::PathBuf;

// The cause is part of the message and not also a `source()`, so that a
// caller printing the error chain does not print it twice.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{}: {cause}", path.display())]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{}: not a readable Parquet table: {cause}", path.display())]
    Parquet {
        path: PathBuf,
        cause: parquet::errors::ParquetError,
    },
    #[error("{}: {cause}", path.display())]
    Arrow {
        path: PathBuf,
        cause: arrow_schema::ArrowError,
    },
    /// A Parquet file that is not a results table of `bearing sweep`.
    #[error("{}: not a bearing sweep table ({message})", path.display())]
    NotATable { path: PathBuf, message: String },
}

impl TableError {
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> TableError {
        let path = path.to_path_buf();
        move |cause| TableError::Io { path, cause }
    }

    pub(crate) fn parquet(
        path: &std::path::Path,
    ) -> impl FnOnce(parquet::errors::ParquetError) -> TableError {
        let path = path.to_path_buf();
        move |cause| TableError::Parquet { path, cause }
    }

    pub(crate) fn arrow(
        path: &std::path::Path,
    ) -> impl FnOnce(arrow_schema::ArrowError) -> TableError {
        let path = path.to_path_buf();
        move |cause| TableError::Arrow { path, cause }
    }
}
