//! Errors a user can act on: the field as they spelled it, the line when the
//! case came from text, and what is wrong in their units.

use std::fmt;
use std::path::PathBuf;

/// What is wrong with a case file.
///
/// `field` is the user's spelling of the key, such as `defects[0].width_mm`
/// or `operating.radial_load_n` (defect indices count every `[[defects]]`
/// entry, `kind = "none"` ones included); `line` is 1-based.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct CaseFileError {
    pub field: String,
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for CaseFileError {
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

impl CaseFileError {
    pub(crate) fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            line: None,
            message: message.into(),
        }
    }
}

/// A case file that could not be read or is not a valid case.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {error}", path.display())]
    Case { path: PathBuf, error: CaseFileError },
}
