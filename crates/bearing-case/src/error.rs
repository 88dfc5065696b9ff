//! Errors a user can act on: the file, the line when the field came from
//! text, the field as they spelled it, and what is wrong in their units.
//! Case files and sweep specs (`bearing-sweep`) report through this one
//! type.

use std::fmt;
use std::path::PathBuf;

/// What is wrong with a field of a case file or a sweep spec.
///
/// `field` is the user's spelling of the key, such as `defects[0].width_mm`
/// or `axes[1].range.step` (defect indices count every `[[defects]]`
/// entry, `kind = "none"` ones included), empty when the error is about the
/// whole text; `line` is 1-based; `file` is the file the text came from,
/// when it came from one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct FieldError {
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    pub field: String,
    pub message: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}: ", file.display())?;
        }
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

/// The most characters of a field or a message kept in an error: a value
/// quoted in a message may be a 100 MB string.
pub const MAX_MESSAGE_CHARS: usize = 1000;

/// `text`, cut to [`MAX_MESSAGE_CHARS`] characters and saying how many
/// more there were.
pub(crate) fn cut(text: &str) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(MAX_MESSAGE_CHARS) {
        None => text.into(),
        Some((end, _)) => format!(
            "{}... ({} more characters)",
            &text[..end],
            text[end..].chars().count()
        )
        .into(),
    }
}

impl FieldError {
    /// An error of `field`, without a line or a file yet; a long field or
    /// message is cut.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        let (field, message) = (field.into(), message.into());
        Self {
            file: None,
            line: None,
            field: cut(&field).into_owned(),
            message: cut(&message).into_owned(),
        }
    }

    /// The error at `line`.
    pub fn at_line(self, line: Option<usize>) -> Self {
        Self { line, ..self }
    }

    /// The error in `file`.
    pub fn in_file(self, file: impl Into<PathBuf>) -> Self {
        Self {
            file: Some(file.into()),
            ..self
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
    /// The error names the file.
    #[error(transparent)]
    Case(FieldError),
}
