//! Lines of fields in a spec's text, so that every error can say where.
//!
//! A TOML text is parsed into toml's `DeTable`, whose keys and values carry
//! byte spans: a field path gives a line, and a serde error's span gives a
//! field. A section's span is its `[header]` only, so the walks visit every
//! entry instead of descending by containment. JSON has no spanned parser
//! here; a field's line is that of its last key, when the key occurs once.

use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// `a.b[2].c` as `(key, index)` steps.
fn steps(path: &str) -> Vec<(&str, Option<usize>)> {
    path.split('.')
        .map(|part| match part.split_once('[') {
            Some((key, rest)) => (key, rest.trim_end_matches(']').parse().ok()),
            None => (part, None),
        })
        .collect()
}

/// The span of the field at `path`, or of the deepest part of it that the
/// document has (a section header when the section lacks the key).
pub(crate) fn span_of_path(root: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut table = root;
    let mut found = None;
    for (key, index) in steps(path) {
        let Some((k, value)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == key) else {
            return found;
        };
        found = Some(k.span());
        let mut value = value;
        if let Some(index) = index {
            match value.get_ref().as_array().and_then(|a| a.get(index)) {
                Some(element) => {
                    found = Some(element.span());
                    value = element;
                }
                None => return found,
            }
        }
        match value.get_ref().as_table() {
            Some(inner) => table = inner,
            None => break,
        }
    }
    found
}

/// The path of the deepest field whose key or value span holds all of
/// `span` (a "missing field" error spans the table that lacks it).
pub(crate) fn path_holding(root: &DeTable<'_>, span: &Range<usize>) -> Option<String> {
    let mut best: Option<(usize, String)> = None;
    visit_table(root, "", 0, span, &mut best);
    best.map(|(_, path)| path)
}

fn holds(outer: &Range<usize>, inner: &Range<usize>) -> bool {
    if outer.is_empty() {
        return outer.start == inner.start;
    }
    outer.start <= inner.start && inner.end.max(inner.start + 1) <= outer.end
}

fn consider(best: &mut Option<(usize, String)>, depth: usize, path: &str) {
    if best.as_ref().is_none_or(|(d, _)| depth > *d) {
        *best = Some((depth, path.to_string()));
    }
}

fn visit_table(
    table: &DeTable<'_>,
    prefix: &str,
    depth: usize,
    offset: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        if holds(&key.span(), offset) || holds(&value.span(), offset) {
            consider(best, depth + 1, &path);
        }
        visit_value(value, &path, depth + 1, offset, best);
    }
}

fn visit_value(
    value: &Spanned<DeValue<'_>>,
    path: &str,
    depth: usize,
    offset: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    match value.get_ref() {
        DeValue::Table(table) => visit_table(table, path, depth, offset, best),
        DeValue::Array(array) => {
            for (index, element) in array.iter().enumerate() {
                let element_path = format!("{path}[{index}]");
                if holds(&element.span(), offset) {
                    consider(best, depth + 1, &element_path);
                }
                visit_value(element, &element_path, depth + 1, offset, best);
            }
        }
        _ => {}
    }
}

/// The line of the last key of `field` in a JSON text, when that key occurs
/// exactly once as a key.
pub(crate) fn json_line_of(text: &str, field: &str) -> Option<usize> {
    // The last named step: `axes[1].range.step` -> `step`, `axes[1]` -> `axes`.
    let key = field
        .rsplit('.')
        .map(|part| part.split('[').next().unwrap_or(part))
        .find(|key| !key.is_empty())?;
    let quoted = format!("\"{key}\"");
    let mut hits = text
        .match_indices(&quoted)
        .filter(|(at, _)| text[at + quoted.len()..].trim_start().starts_with(':'));
    let (at, _) = hits.next()?;
    if hits.next().is_some() {
        return None;
    }
    Some(line_of_offset(text, at))
}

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
    pub fn locate(&self, mut error: crate::SpecError) -> crate::SpecError {
        if error.line.is_none() {
            error.line = self.line_of(&error.field);
        }
        error
    }
}
