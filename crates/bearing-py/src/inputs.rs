//! What a user hands the package: a case or a spec as a file path, as TOML
//! text, or as a dict (which the Python layer sends as JSON text). Each is
//! read by the function the CLI reads files with, so a dict is checked and
//! its errors are named exactly as the same fields in a file would be.

use crate::errors::{case_error, guarded, load_error, sweep_error};
use bearing_case::{ResolvedCase, json_to_toml, load_case, parse_case_toml, resolve_case_value};
use bearing_sweep::{CaseId, Format, SpecSource, SweepError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// How a case or a spec was given.
pub enum Given {
    Path(PathBuf),
    Toml(String),
    /// A dict, as JSON text.
    Dict(String),
}

impl Given {
    /// `kind` is `path`, `toml` or `dict`, as the Python layer tells.
    pub fn new(kind: &str, text: String) -> PyResult<Self> {
        match kind {
            "path" => Ok(Given::Path(PathBuf::from(text))),
            "toml" => Ok(Given::Toml(text)),
            "dict" => Ok(Given::Dict(text)),
            _ => Err(PyValueError::new_err(format!(
                "unknown input kind `{kind}` (path, toml or dict)"
            ))),
        }
    }

    fn is_dict(&self) -> bool {
        matches!(self, Given::Dict(_))
    }
}

/// A case, resolved and validated as `bearing simulate` does.
pub fn resolve_case(py: Python<'_>, given: &Given) -> PyResult<ResolvedCase> {
    match given {
        Given::Path(path) => load_case(path).map_err(|e| load_error(py, &e)),
        Given::Toml(text) => parse_case_toml(text).map_err(|e| case_error(py, &e)),
        Given::Dict(json) => {
            let value: serde_json::Value = bearing_case::parse_json_strict(json).map_err(|e| {
                PyValueError::new_err(format!("a case dict must be JSON data: {e}"))
            })?;
            let table = json_to_toml(&value, "").map_err(|e| case_error(py, &e))?;
            resolve_case_value(&table).map_err(|e| case_error(py, &e))
        }
    }
}

/// A spec as `bearing sweep` reads it; a base case named by a spec given
/// as text or a dict is read relative to the current folder.
pub fn spec_source(py: Python<'_>, given: &Given) -> PyResult<SpecSource> {
    let here = Path::new("");
    let source = match given {
        Given::Path(path) => SpecSource::load(path),
        Given::Toml(text) => {
            SpecSource::from_text("<string>".into(), text.clone(), Format::Toml, here)
        }
        Given::Dict(json) => {
            SpecSource::from_text("<dict>".into(), json.clone(), Format::Json, here)
        }
    };
    source.map_err(|e| spec_failure(py, given, e))
}

/// A sweep error as an exception; the lines of a dict's JSON text mean
/// nothing to its user, so they are left out.
pub fn spec_failure(py: Python<'_>, given: &Given, mut error: SweepError) -> PyErr {
    if let (true, SweepError::Spec(error)) = (given.is_dict(), &mut error) {
        error.line = None;
    }
    sweep_error(py, &error)
}

/// The `case_id` a sweep would give the case.
#[pyfunction]
pub fn case_id(py: Python<'_>, kind: &str, text: String) -> PyResult<String> {
    let given = Given::new(kind, text)?;
    guarded("case_id", || {
        let resolved = resolve_case(py, &given)?;
        Ok(CaseId::of_resolved(&resolved.user).to_string())
    })
}

/// The catalogue rows of `bearing catalogue --json`, as JSON text.
#[pyfunction]
pub fn catalogue() -> PyResult<String> {
    guarded("catalogue", || {
        Ok(serde_json::Value::Array(bearing_case::catalogue_json()).to_string())
    })
}
