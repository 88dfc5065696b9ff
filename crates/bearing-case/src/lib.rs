//! The user-facing case file of bearing-sweep.
//!
//! A case file is TOML (or JSON with the same schema) in user units, with
//! the unit in every key (`speed_rpm`, `radial_load_n`, `width_mm`,
//! `clearance_um`). This crate reads it, fills the gaps from the bearing
//! catalogue and the docs/model.md section 7 defaults, checks every value in the
//! user's units, and converts it into the SI [`bearing_dynamics::Case`] the
//! core integrates. Errors ([`FieldError`]) name the field as the user
//! spelled it and, for text, its line. Every field is declared once, in
//! [`fields`]: its unit and conversion ([`units`]), its rule, its default,
//! its results-table column and its row in `docs/case-format.md`.
//!
//! ```
//! let resolved = bearing_case::parse_case_toml(
//!     r#"
//!     [bearing]
//!     name = "6205"
//!     [operating]
//!     speed_rpm = 1797
//!     radial_load_n = 500
//!     [[defects]]
//!     kind = "outer"
//!     width_mm = 0.5
//!     depth_mm = 0.1
//!     "#,
//! )
//! .unwrap();
//! assert_eq!(resolved.case.geometry.ball_count, 9);
//! assert_eq!(resolved.labels.defect_kind, "outer");
//!
//! let text = "bearing.name = \"6205\"\n[operating]\nspeed_rpm = 1797\nradial_load_n = -500\n";
//! let error = bearing_case::parse_case_toml(text).unwrap_err();
//! assert_eq!(error.field, "operating.radial_load_n");
//! assert_eq!(
//!     error.to_string(),
//!     "line 4: operating.radial_load_n: a load must be zero or positive, got -500 N"
//! );
//! ```

mod catalogue;
mod error;
pub mod fields;
mod input;
mod resolve;
mod schema;
pub mod spans;
mod strict;
pub mod units;

pub use catalogue::catalogue_json;
pub use error::{FieldError, LoadError};
pub use fields::{ColumnValue, flatten_user_columns, user_columns_signature};
pub use input::{MAX_INPUT_BYTES, read_input_file};
pub use resolve::{CUSTOM_BEARING, CaseLabels, ResolvedCase};
pub use schema::{
    AcquisitionSpec, BearingSpec, CaseFile, DefectKind, DefectSpec, EnvelopeSpec, NoiseSpec,
    OperatingSpec, ProfileName, SimulationSpec, SolverSpec, SupportSpec,
};
pub use strict::{MAX_INTEGER, oversized_integer, oversized_message, parse_json_strict};

use serde::Deserialize;
use std::path::Path;
use toml::de::DeTable;

/// Parses, resolves and validates a TOML case file.
pub fn parse_case_toml(text: &str) -> Result<ResolvedCase, FieldError> {
    let (table, errors) = DeTable::parse_recoverable(text);
    if let Some(syntax) = errors.first() {
        let offset = syntax.span().map(|s| s.start);
        let field = offset
            .and_then(|o| spans::path_holding(table.get_ref(), &(o..o)))
            .unwrap_or_default();
        return Err(
            FieldError::new(field, format!("not valid TOML: {}", syntax.message()))
                .at_line(offset.map(|o| spans::line_of_offset(text, o))),
        );
    }
    if let Some(found) = strict::misplaced_array(table.get_ref()) {
        return Err(strict::array_error(text, found));
    }
    if let Some(found) = strict::oversized_integer(table.get_ref()) {
        return Err(strict::oversized_error(text, found));
    }
    let file = CaseFile::deserialize(toml::de::Deserializer::from(table.clone()))
        .map_err(|e| serde_error(text, table.get_ref(), &e))?;
    resolve::resolve(&file).map_err(|mut e| {
        e.line = spans::span_of_path(table.get_ref(), &e.field)
            .map(|span| spans::line_of_offset(text, span.start));
        e
    })
}

/// Resolves and validates a case file already deserialized. Errors have no
/// line.
pub fn resolve_case_file(file: &CaseFile) -> Result<ResolvedCase, FieldError> {
    resolve::resolve(file)
}

/// Resolves a case held as a parsed TOML table, as a sweep builds it by
/// setting fields by their dotted paths. Errors have no line.
pub fn resolve_case_value(value: &toml::Value) -> Result<ResolvedCase, FieldError> {
    if !value.is_table() {
        return Err(FieldError::new(
            "",
            format!("a case must be a table, got a {}", value.type_str()),
        ));
    }
    // A well-formed case (nearly every case of a sweep) is deserialized
    // as it is: the text round trip was most of the cost of planning one.
    // One that the direct path would read otherwise than a file (an array
    // where a section is expected) or that does not deserialize goes
    // through text, whose span machinery names the field by its path.
    if !strict::misplaced_array_in_value(value)
        && let Ok(file) = CaseFile::deserialize(value.clone())
    {
        return resolve::resolve(&file);
    }
    match toml::to_string(value) {
        Ok(text) => parse_case_toml(&text).map_err(|e| e.at_line(None)),
        Err(_) => {
            let file: CaseFile = value
                .clone()
                .try_into()
                .map_err(|e: toml::de::Error| FieldError::new("", e.message()))?;
            resolve::resolve(&file)
        }
    }
}

/// [`resolve_case_value`] of a table the caller gives up, deserialized as
/// it is rather than from a copy: what a sweep plan does with each of its
/// cases. `None` when the table is not a well-formed case file (an array
/// where a section is expected, a value of the wrong type): then
/// [`resolve_case_value`] of the same table gives the error, with its
/// field.
pub fn resolve_case_table(value: toml::Value) -> Option<Result<ResolvedCase, FieldError>> {
    if !value.is_table() || strict::misplaced_array_in_value(&value) {
        return None;
    }
    let file = CaseFile::deserialize(value).ok()?;
    Some(resolve::resolve(&file))
}

/// Parses, resolves and validates a JSON case file (the TOML schema, as
/// JSON). A `null` member counts as absent. The line of an error is known
/// for JSON syntax errors, and for a field whose key occurs once in the
/// text.
pub fn parse_case_json(text: &str) -> Result<ResolvedCase, FieldError> {
    let json: serde_json::Value = parse_json_strict(text).map_err(|e| {
        FieldError::new("", format!("not valid JSON: {}", strip_json_position(&e)))
            .at_line(Some(e.line()))
    })?;
    let value = json_to_toml(&json, "").map_err(|mut e| {
        e.line = spans::json_line_of(text, &e.field);
        e
    })?;
    resolve_case_value(&value).map_err(|mut e| {
        e.line = spans::json_line_of(text, &e.field);
        e
    })
}

/// Reads a case file: `.json` as JSON, anything else as TOML.
pub fn load_case(path: &Path) -> Result<ResolvedCase, LoadError> {
    let text = read_input_file(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let is_json = path
        .extension()
        .is_some_and(|ext| ext.eq_ignore_ascii_case("json"));
    let parsed = if is_json {
        parse_case_json(&text)
    } else {
        parse_case_toml(&text)
    };
    parsed.map_err(|error| LoadError::Case(error.in_file(path)))
}

/// A serde error from the TOML deserializer, with the field found from its
/// span (the error's own key list is not public in toml 1.x).
fn serde_error(text: &str, table: &DeTable<'_>, e: &toml::de::Error) -> FieldError {
    let offset = e.span().map(|s| s.start);
    let mut field = offset
        .and_then(|o| spans::path_holding(table, &(o..o)))
        .unwrap_or_default();
    // "missing field `kind`" points at the table that lacks it.
    if let Some(name) = e
        .message()
        .strip_prefix("missing field `")
        .and_then(|rest| rest.strip_suffix('`'))
    {
        field = if field.is_empty() {
            name.to_string()
        } else {
            format!("{field}.{name}")
        };
    }
    FieldError::new(field, plain_types(e.message()))
        .at_line(offset.map(|o| spans::line_of_offset(text, o)))
}

/// serde's Rust type names in a message, in words a user knows.
fn plain_types(message: &str) -> String {
    let mut out = message
        .replace("expected f64", "expected a number")
        .replace("expected usize", "expected a whole number, zero or more")
        .replace("expected u64", "expected a whole number, zero or more")
        .replace("expected a string", "expected a string (in quotes)");
    if let Some(start) = out.find("expected struct ") {
        let rest = &out[start + "expected struct ".len()..];
        let end = rest
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .unwrap_or(rest.len());
        let tail = rest[end..].to_string();
        out.truncate(start);
        out.push_str("expected a table");
        out.push_str(&tail);
    }
    out
}

fn strip_json_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}

/// A JSON document as a TOML value; `null` object members are dropped.
/// `path` names the document's place in error messages (`""` for a whole
/// file). The sweep crate reads JSON specs through it too.
pub fn json_to_toml(json: &serde_json::Value, path: &str) -> Result<toml::Value, FieldError> {
    use serde_json::Value as J;
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    Ok(match json {
        J::Null => {
            return Err(FieldError::new(
                path,
                "null is only allowed as an object member (meaning absent)",
            ));
        }
        J::Bool(b) => toml::Value::Boolean(*b),
        J::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => toml::Value::Integer(i),
            (None, Some(_)) if n.is_u64() => {
                return Err(FieldError::new(
                    path,
                    strict::oversized_message(&n.to_string()),
                ));
            }
            (None, Some(f)) => toml::Value::Float(f),
            (None, None) => return Err(FieldError::new(path, format!("{n} is not a number"))),
        },
        J::String(s) => toml::Value::String(s.clone()),
        J::Array(items) => toml::Value::Array(
            items
                .iter()
                .enumerate()
                .map(|(i, item)| json_to_toml(item, &format!("{path}[{i}]")))
                .collect::<Result<_, _>>()?,
        ),
        J::Object(members) => {
            let mut table = toml::Table::new();
            for (key, member) in members {
                if !member.is_null() {
                    table.insert(key.clone(), json_to_toml(member, &join(key))?);
                }
            }
            toml::Value::Table(table)
        }
    })
}
