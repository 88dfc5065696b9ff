//! Where a field sits in the source text, for case files here and for sweep
//! specs in `bearing-sweep`.
//!
//! toml 1.x parses a document into a `DeTable` whose keys and values carry
//! byte spans. Two questions are answered from it: which field does a serde
//! error's span fall in (serde errors carry a span but no usable path), and
//! on which line is a field that validation rejected. A section's span is
//! its `[header]` only, not its body, so both walks visit every entry rather
//! than descending by containment. JSON has no spanned parser here; a
//! field's line there is that of its last key, when the key occurs once.

use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// 1-based line of byte `offset` in `text`.
pub fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// One step of a field path: a key, and an index when the key holds an
/// array (`defects[0]`).
struct Segment<'a> {
    key: &'a str,
    index: Option<usize>,
}

fn segments(path: &str) -> Vec<Segment<'_>> {
    path.split('.')
        .map(|part| match part.split_once('[') {
            Some((key, rest)) => Segment {
                key,
                index: rest.trim_end_matches(']').parse().ok(),
            },
            None => Segment {
                key: part,
                index: None,
            },
        })
        .collect()
}

fn entry<'t, 'i>(
    table: &'t DeTable<'i>,
    key: &str,
) -> Option<(
    &'t Spanned<toml::de::DeString<'i>>,
    &'t Spanned<DeValue<'i>>,
)> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key)
}

/// The span of the field at `path` (`defects[0].width_mm`), or of the
/// deepest part of the path that the document has: a defect's `[[defects]]`
/// header when the defect lacks the key, a section's header when the
/// section lacks it. `None` when not even the first key is present.
pub fn span_of_path(root: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut table = root;
    let mut found = None;
    for segment in segments(path) {
        let Some((key, value)) = entry(table, segment.key) else {
            return found;
        };
        // The key's own span is on the line a reader looks at; a section
        // header's key span sits inside its `[header]`.
        found = Some(key.span());
        let value = match segment.index {
            Some(index) => {
                let Some(array) = value.get_ref().as_array() else {
                    return found;
                };
                match array.get(index) {
                    Some(element) => {
                        found = Some(element.span());
                        element
                    }
                    None => return found,
                }
            }
            None => value,
        };
        match value.get_ref().as_table() {
            Some(inner) => table = inner,
            None => break,
        }
    }
    found
}

/// The user path of the deepest field whose key or value span holds all of
/// `span` (an array-of-tables element's span is its `[[header]]`, which also
/// holds the array's key; a "missing field" error spans the table that
/// lacks it). A serde error at one offset `o` is the span `o..o`.
pub fn path_holding(root: &DeTable<'_>, span: &Range<usize>) -> Option<String> {
    let mut best: Option<(usize, String)> = None;
    visit_table(root, "", 0, span, &mut best);
    best.map(|(_, path)| path)
}

/// Whether `outer` holds all of `inner` (an empty `inner`, a point, when
/// `outer` holds the character there; an empty `outer` only its own point).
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
    span: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        if holds(&key.span(), span) || holds(&value.span(), span) {
            consider(best, depth + 1, &path);
        }
        visit_value(value, &path, depth + 1, span, best);
    }
}

fn visit_value(
    value: &Spanned<DeValue<'_>>,
    path: &str,
    depth: usize,
    span: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    match value.get_ref() {
        DeValue::Table(table) => visit_table(table, path, depth, span, best),
        DeValue::Array(array) => {
            for (index, element) in array.iter().enumerate() {
                let element_path = format!("{path}[{index}]");
                if holds(&element.span(), span) {
                    consider(best, depth + 1, &element_path);
                }
                visit_value(element, &element_path, depth + 1, span, best);
            }
        }
        _ => {}
    }
}

/// The line of the last key of `field` in a JSON text, when that key occurs
/// exactly once as a key (a JSON parser with spans is not worth its weight
/// here).
pub fn json_line_of(text: &str, field: &str) -> Option<usize> {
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
