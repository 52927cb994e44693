//! Rust errors → the Python exceptions of `gangway.errors`: `InputError` (bad scenario,
//! parameter file, override, signal key or value; carries `file`, `line`, `key`) and
//! `SimulationError` (numerical trouble; carries `time` and `signal`).

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Builds an instance of `gangway.errors.<class>` with `message` and keyword attributes; if
/// the Python module cannot be imported the import error itself is raised.
fn make(py: Python<'_>, class: &str, message: String, kw: &[(&str, Py<PyAny>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("gangway.errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in kw {
            kwargs.set_item(k, v)?;
        }
        Ok(PyErr::from_value(cls.call((message,), Some(&kwargs))?))
    };
    build().unwrap_or_else(|e| e)
}

/// An `InputError` with its location.
pub fn input(
    py: Python<'_>,
    message: String,
    file: Option<&str>,
    line: Option<usize>,
    key: Option<&str>,
) -> PyErr {
    let kw = [
        (
            "file",
            file.into_pyobject(py).map(|v| v.into_any().unbind()),
        ),
        (
            "line",
            line.into_pyobject(py).map(|v| v.into_any().unbind()),
        ),
        ("key", key.into_pyobject(py).map(|v| v.into_any().unbind())),
    ];
    let kw: Vec<(&str, Py<PyAny>)> = kw
        .into_iter()
        .filter_map(|(k, v)| v.ok().map(|v| (k, v)))
        .collect();
    make(py, "InputError", message, &kw)
}

/// A `SimulationError` at simulated `time` in `signal`.
pub fn simulation(py: Python<'_>, message: String, time: f64, signal: &str) -> PyErr {
    let kw: Vec<(&str, Py<PyAny>)> = [
        (
            "time",
            time.into_pyobject(py).map(|v| v.into_any().unbind()),
        ),
        (
            "signal",
            signal.into_pyobject(py).map(|v| v.into_any().unbind()),
        ),
    ]
    .into_iter()
    .filter_map(|(k, v)| v.ok().map(|v| (k, v)))
    .collect();
    make(py, "SimulationError", message, &kw)
}

/// A scenario-layer error.
pub fn scenario(py: Python<'_>, e: gw_scenario::Error) -> PyErr {
    match e {
        gw_scenario::Error::File(f) => {
            let msg = f.to_string();
            // the TOML text made from a dict has no lines the user wrote
            let line = (f.line > 0 && f.file != "<dict>").then_some(f.line);
            input(py, msg, Some(&f.file), line, Some(&f.key))
        }
        gw_scenario::Error::Core(c) => core(py, c),
        gw_scenario::Error::Test(t) => input(py, t, None, None, Some("test_id")),
    }
}

/// A core error: numerical trouble → `SimulationError`, bad values → `InputError`.
pub fn core(py: Python<'_>, e: gw_core::Error) -> PyErr {
    let msg = e.to_string();
    match e {
        gw_core::Error::Diverged { time, signal, .. } => simulation(py, msg, time, &signal),
        gw_core::Error::InvalidInput { signal, .. } => input(py, msg, None, None, Some(&signal)),
        gw_core::Error::InvalidParameter { key, .. } => input(py, msg, None, None, Some(&key)),
        _ => input(py, msg, None, None, None),
    }
}

/// A runner error.
pub fn run(py: Python<'_>, e: gw_run::RunError) -> PyErr {
    match e {
        gw_run::RunError::Simulation(c) => core(py, c),
        gw_run::RunError::Record(r) => input(py, r.to_string(), None, None, None),
    }
}

/// A saved-run (snapshot) error.
pub fn snapshot(py: Python<'_>, e: gw_run::SnapshotError) -> PyErr {
    input(py, e.to_string(), None, None, Some("snapshot"))
}
