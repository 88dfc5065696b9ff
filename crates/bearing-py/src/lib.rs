//! `bearing_sweep._native`: the library crates as Python functions, and
//! nothing of their own.
//!
//! Each function here parses its input with the crate the CLI uses, calls
//! the same library function the CLI calls, and hands back JSON text or an
//! Arrow stream; the pure-Python layer (`python/bearing_sweep/`) turns
//! those into dicts and `pyarrow.Table`s, adds the progress bar and holds
//! the docstrings. Work that takes time runs with the GIL released, and a
//! panic anywhere becomes a Python exception, never an abort.

mod arrow;
mod dataset;
mod errors;
mod inputs;
mod plan;
mod run;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<arrow::ArrowStream>()?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::case_id, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::catalogue, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::read_results, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::export_dataset, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::series_manifest, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::fit, m)?)?;
    Ok(())
}
