//! The library's errors as the package's exceptions.
//!
//! The exception classes are Python's (`bearing_sweep/_errors.py`, with
//! their docstrings); this module builds them with the text the CLI would
//! print and the file, line and field as attributes.

use bearing_case::{FieldError, LoadError};
use bearing_dataset::DatasetError;
use bearing_sweep::{SweepError, panic_message};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::any::Any;
use std::path::Path;

/// An instance of `bearing_sweep._errors.<class>(text, **attributes)`,
/// `attributes` filled in by `set`.
fn raise(
    py: Python<'_>,
    class: &str,
    text: String,
    set: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> PyErr {
    let made = (|| {
        let attributes = PyDict::new(py);
        set(&attributes)?;
        let class = py.import("bearing_sweep._errors")?.getattr(class)?;
        class.call((text.clone(),), Some(&attributes))
    })();
    match made {
        Ok(exception) => PyErr::from_value(exception),
        // Only a broken install lacks the module: say what was meant.
        Err(_) => PyRuntimeError::new_err(text),
    }
}

fn set_location(
    attributes: &Bound<'_, PyDict>,
    file: Option<&Path>,
    line: Option<usize>,
    field: &str,
    message: &str,
) -> PyResult<()> {
    attributes.set_item("file", file.map(|p| p.display().to_string()))?;
    attributes.set_item("line", line)?;
    attributes.set_item("field", field)?;
    attributes.set_item("message", message)
}

/// `CaseError` for a case from a file (the error names it), or from text
/// or a dict (it names none).
pub fn case_error(py: Python<'_>, error: &FieldError) -> PyErr {
    raise(py, "CaseError", error.to_string(), |a| {
        set_location(
            a,
            error.file.as_deref(),
            error.line,
            &error.field,
            &error.message,
        )
    })
}

/// A case file that cannot be read (`OSError`) or is not a valid case.
pub fn load_error(py: Python<'_>, error: &LoadError) -> PyErr {
    match error {
        LoadError::Io { .. } => PyOSError::new_err(error.to_string()),
        LoadError::Case(error) => case_error(py, error),
    }
}

/// `SpecError` for a spec error, `OSError` for I/O, `SweepInterrupted` for
/// a cancelled run, `SweepError` for every other refusal.
pub fn sweep_error(py: Python<'_>, error: &SweepError) -> PyErr {
    match error {
        SweepError::Spec(spec) => spec_error(py, spec),
        SweepError::Io { .. } => PyOSError::new_err(error.to_string()),
        SweepError::Cancelled { parts, done, total } => {
            raise(py, "SweepInterrupted", error.to_string(), |a| {
                a.set_item("parts", parts.display().to_string())?;
                a.set_item("done", done)?;
                a.set_item("total", total)
            })
        }
        _ => raise(py, "SweepError", error.to_string(), |_| Ok(())),
    }
}

/// `OSError` for I/O, `ValueError` for a bad option, the sweep's own
/// exceptions for what reading the table raised, `SweepError` for every
/// other refusal (a table or series file that is not what it should be,
/// a folder in the way that is not an export of ours).
pub fn dataset_error(py: Python<'_>, error: &DatasetError) -> PyErr {
    match error {
        DatasetError::Io(..) => PyOSError::new_err(error.to_string()),
        DatasetError::Option(_) => PyValueError::new_err(error.to_string()),
        DatasetError::Sweep(e) => sweep_error(py, e),
        _ => raise(py, "SweepError", error.to_string(), |_| Ok(())),
    }
}

fn spec_error(py: Python<'_>, error: &FieldError) -> PyErr {
    // A spec given as text or a dict is named `<...>`, not a file.
    let file = error
        .file
        .as_deref()
        .filter(|path| !path.to_string_lossy().starts_with('<'));
    raise(py, "SpecError", error.to_string(), |a| {
        set_location(a, file, error.line, &error.field, &error.message)
    })
}

/// `SimulationError` for a case that resolved but did not simulate.
pub fn simulation_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "SimulationError", message, |_| Ok(()))
}

/// A panic caught at the boundary: a bug, reported as one.
pub fn panicked(what: &str, panic: &Box<dyn Any + Send>) -> PyErr {
    PyRuntimeError::new_err(format!(
        "bearing_sweep: {what} panicked (a bug; please report it): {}",
        panic_message(panic)
    ))
}

/// `f`, with a panic in it raised as a `RuntimeError` rather than crossing
/// into Python.
pub fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(panicked(what, &p)))
}
