//! Lines of fields in a spec's text, so that every error can say where: a
//! spec given as TOML or as JSON, located by `bearing_case::spans` (the case
//! files' own, one implementation for both).

use bearing_case::FieldError;
use bearing_case::spans::{json_line_of, span_of_path};
pub(crate) use bearing_case::spans::{line_of_offset, path_holding};
use std::ops::Range;
use toml::de::DeTable;

/// A text that fields can be located in: TOML directly, or JSON through the
/// TOML text it was converted to.
#[derive(Debug, Clone)]
pub(crate) struct Located {
    /// The TOML text the document was parsed from.
    pub toml: String,
    /// The original JSON text, when the document was JSON.
    pub json: Option<String>,
}

impl Located {
    /// The line of `field` in the original text.
    pub fn line_of(&self, field: &str) -> Option<usize> {
        if let Some(json) = &self.json {
            return json_line_of(json, field);
        }
        let root = DeTable::parse(&self.toml).ok()?;
        span_of_path(root.get_ref(), field).map(|span| line_of_offset(&self.toml, span.start))
    }

    /// The field and line at a byte offset of the TOML text (a serde error's
    /// span).
    pub fn at_span(&self, span: &Range<usize>) -> (String, Option<usize>) {
        let field = DeTable::parse(&self.toml)
            .ok()
            .and_then(|root| path_holding(root.get_ref(), span))
            .unwrap_or_default();
        let line = match &self.json {
            Some(json) => json_line_of(json, &field),
            None => Some(line_of_offset(&self.toml, span.start)),
        };
        (field, line)
    }

    /// `error` with its line filled in from its field, if it has none.
    pub fn locate(&self, mut error: FieldError) -> FieldError {
        if error.line.is_none() {
            error.line = self.line_of(&error.field);
        }
        error
    }
}
