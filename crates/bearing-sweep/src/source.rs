//! The texts a sweep is built from: the spec and, when the spec names one,
//! its base case file. Both are kept verbatim: their hash identifies the
//! sweep (a resume or a merge against another spec is refused), and both go
//! into the table's metadata, so a table can be re-planned from itself.

use crate::error::SweepError;
use crate::spans::{Located, line_of_offset};
use bearing_case::FieldError;
use bearing_table::{Metadata, TableError, keys};
use sha2::{Digest, Sha256};
use std::path::Path;

/// How a text is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Toml,
    Json,
}

impl Format {
    /// `.json` is JSON, anything else TOML.
    pub fn of_path(path: &Path) -> Format {
        match path.extension() {
            Some(ext) if ext.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Toml,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Toml => "toml",
            Format::Json => "json",
        }
    }

    pub fn from_name(name: &str) -> Option<Format> {
        match name {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

/// A base case file named by the spec (`base = "cases/x.toml"`).
#[derive(Debug, Clone, PartialEq)]
pub struct BaseSource {
    /// The path as the spec writes it, relative to the spec's folder.
    pub path: String,
    pub text: String,
    pub format: Format,
}

/// A sweep spec as text, with its base case file if it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecSource {
    /// A name for messages: the file's path, or `<inline>`.
    pub name: String,
    pub text: String,
    pub format: Format,
    pub base: Option<BaseSource>,
}

impl SpecSource {
    /// A TOML spec given as text; its base case must be inline.
    pub fn toml(text: impl Into<String>) -> Self {
        Self {
            name: "<inline>".into(),
            text: text.into(),
            format: Format::Toml,
            base: None,
        }
    }

    /// Reads a spec file (`.json` as JSON, anything else as TOML) and the
    /// base case file it names, relative to the spec's folder.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let text = bearing_case::read_input_file(path).map_err(SweepError::io(path))?;
        let dir = path.parent().unwrap_or(Path::new(""));
        Self::from_text(path.display().to_string(), text, Format::of_path(path), dir)
    }

    /// A spec given as text, named `name` in messages, and the base case
    /// file it names read relative to `dir`.
    pub fn from_text(
        name: String,
        text: String,
        format: Format,
        dir: &Path,
    ) -> Result<Self, SweepError> {
        let spec_error = |error: FieldError| SweepError::Spec(error.in_file(&name));
        let located = document(&text, format).map_err(spec_error)?;
        let root: toml::Table = toml::from_str(&located.toml).map_err(|e| {
            spec_error(FieldError::new(
                "",
                format!("not a valid spec: {}", e.message()),
            ))
        })?;
        let base = match root.get("base") {
            Some(toml::Value::String(base_path)) => {
                let file = dir.join(base_path);
                let base_text = bearing_case::read_input_file(&file).map_err(|e| {
                    spec_error(located.locate(FieldError::new(
                        "base",
                        format!(
                            "cannot read the base case `{base_path}` ({}): {e}",
                            file.display()
                        ),
                    )))
                })?;
                Some(BaseSource {
                    path: base_path.clone(),
                    text: base_text,
                    format: Format::of_path(Path::new(base_path)),
                })
            }
            _ => None,
        };
        Ok(Self {
            name,
            text,
            format,
            base,
        })
    }

    /// The source of the sweep that wrote a table, from the table's
    /// metadata (`path` names the table in errors).
    pub fn of_table(path: &Path, metadata: &Metadata) -> Result<Self, TableError> {
        let get = |key: &str| metadata.get(key).map(String::as_str);
        let text = get(keys::SPEC).ok_or_else(|| TableError::NotATable {
            path: path.to_path_buf(),
            message: format!("no `{}` metadata", keys::SPEC),
        })?;
        let format = get(keys::SPEC_FORMAT)
            .and_then(Format::from_name)
            .unwrap_or(Format::Toml);
        let base = match (get(keys::BASE_PATH), get(keys::BASE)) {
            (Some(base_path), Some(text)) => Some(BaseSource {
                path: base_path.to_string(),
                text: text.to_string(),
                format: Format::of_path(Path::new(base_path)),
            }),
            _ => None,
        };
        Ok(Self {
            name: get(keys::SPEC_NAME).unwrap_or("<table>").to_string(),
            text: text.to_string(),
            format,
            base,
        })
    }

    /// The sweep's identity: sha256 over the spec text and the base case
    /// text, hex. Any edit, even to a comment, makes another sweep.
    pub fn sha256(&self) -> String {
        let mut hash = Sha256::new();
        hash.update(b"bearing-sweep spec\n");
        hash.update((self.text.len() as u64).to_le_bytes());
        hash.update(self.text.as_bytes());
        if let Some(base) = &self.base {
            hash.update(b"base\n");
            hash.update((base.path.len() as u64).to_le_bytes());
            hash.update(base.path.as_bytes());
            hash.update((base.text.len() as u64).to_le_bytes());
            hash.update(base.text.as_bytes());
        }
        hex(&hash.finalize())
    }
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A text as TOML that fields can be located in: TOML is checked for syntax;
/// JSON is converted (members that are `null` are dropped).
pub(crate) fn document(text: &str, format: Format) -> Result<Located, FieldError> {
    match format {
        Format::Toml => {
            let (table, errors) = toml::de::DeTable::parse_recoverable(text);
            if let Some(syntax) = errors.first() {
                return Err(
                    FieldError::new("", format!("not valid TOML: {}", syntax.message()))
                        .at_line(syntax.span().map(|s| line_of_offset(text, s.start))),
                );
            }
            if let Some((field, offset, number)) = bearing_case::oversized_integer(table.get_ref())
            {
                return Err(
                    FieldError::new(field, bearing_case::oversized_message(&number))
                        .at_line(Some(line_of_offset(text, offset))),
                );
            }
            Ok(Located {
                toml: text.to_string(),
                json: None,
            })
        }
        Format::Json => {
            let json: serde_json::Value = bearing_case::parse_json_strict(text).map_err(|e| {
                FieldError::new("", format!("not valid JSON: {e}")).at_line(Some(e.line()))
            })?;
            let value = bearing_case::json_to_toml(&json, "").map_err(|mut e| {
                e.line = bearing_case::spans::json_line_of(text, &e.field);
                e
            })?;
            let toml = match &value {
                toml::Value::Table(table) => toml::to_string(table)
                    .map_err(|e| FieldError::new("", format!("cannot be read as a table: {e}")))?,
                _ => return Err(FieldError::new("", "a JSON spec must be an object")),
            };
            Ok(Located {
                toml,
                json: Some(text.to_string()),
            })
        }
    }
}
