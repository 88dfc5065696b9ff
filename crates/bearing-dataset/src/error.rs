use std::path::{Path, PathBuf};

/// What can go wrong reading a sweep or writing a data set; every variant
/// names the file.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    #[error("{0}: {1}")]
    Io(PathBuf, #[source] std::io::Error),
    #[error("{0}: {1}")]
    Parquet(PathBuf, #[source] parquet::errors::ParquetError),
    #[error("{0}: {1}")]
    Arrow(PathBuf, #[source] arrow_schema::ArrowError),
    #[error(transparent)]
    Table(#[from] bearing_table::TableError),
    #[error(transparent)]
    Sweep(#[from] bearing_sweep::SweepError),
    /// A file that is readable but not what it should be.
    #[error("{0}: {1}")]
    Invalid(PathBuf, String),
    /// A bad option (`--split-by`, `--fractions`, `--window`).
    #[error("{0}")]
    Option(String),
}

impl DatasetError {
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |e| DatasetError::Io(path.to_path_buf(), e)
    }

    pub fn parquet(path: &Path) -> impl FnOnce(parquet::errors::ParquetError) -> Self + '_ {
        move |e| DatasetError::Parquet(path.to_path_buf(), e)
    }

    pub fn arrow(path: &Path) -> impl FnOnce(arrow_schema::ArrowError) -> Self + '_ {
        move |e| DatasetError::Arrow(path.to_path_buf(), e)
    }

    pub fn invalid(path: &Path, message: impl Into<String>) -> Self {
        DatasetError::Invalid(path.to_path_buf(), message.into())
    }
}
