//! # gangway-py: the `gangway` Python package's native module (`gangway._gangway`)
//!
//! A thin layer over the run API (`docs/run-api.md`): scenarios are read and compiled by
//! `gw-scenario`, whole runs go through `gw_run::run` (the one loop: step/record order,
//! statistics, summary), stepping goes through the controller boundary of `gw-core`
//! (`step_scan`, `step::sensors`), signals are read and written by key through the signal
//! registry (SI), and snapshots are `gw_run::SavedRun` bytes. The GIL is released while the
//! core computes. The Python side (`python/gangway/`) wraps the results in friendly objects
//! (numpy arrays, an optional pandas DataFrame) and defines the exceptions raised here.
//!
//! Nothing here converts units except at the edge: every value crossing into Python is SI,
//! the signal table carries the display unit and its conversion.

mod errors;
mod run;
mod scenario;
mod simulation;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _gangway(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(scenario::quayside, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::from_file, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::quayside_ids, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::builtin_params, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::signals, m)?)?;
    Ok(())
}
