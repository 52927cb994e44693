//! Whole runs: `gw_run::run` into a recorder that keeps the SI columns, handed to numpy
//! without copying; the summary as `summary.json` has it (plus the wall time and the
//! real-time factor the CLI adds, and the sea-state self-check).

use crate::errors;
use crate::scenario::Scenario;
use gw_core::signals::{Causality, Registry, Variability};
use gw_record::RecordError;
use gw_run::{Column, Recorder};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use serde_json::{json, Value};
use std::time::Instant;

/// Keeps every log column in SI, column by column.
#[derive(Default)]
struct Columns {
    cols: Vec<Vec<f64>>,
}

impl Recorder for Columns {
    fn begin(&mut self, columns: &[Column]) -> Result<(), RecordError> {
        self.cols = vec![Vec::new(); columns.len()];
        Ok(())
    }
    fn row(&mut self, si: &[f64]) -> Result<(), RecordError> {
        for (c, v) in self.cols.iter_mut().zip(si) {
            c.push(*v);
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        Ok(())
    }
}

/// The signal table of a registry: one object per signal (log columns first).
pub fn signal_table(reg: &Registry) -> Value {
    Value::Array(
        reg.signals()
            .iter()
            .enumerate()
            .map(|(id, s)| {
                json!({
                    "id": id,
                    "key": s.key,
                    "name": s.name,
                    "si_unit": s.unit.si,
                    "unit": s.unit.display,
                    "scale_from_si": s.unit.scale,
                    "offset_from_si": s.unit.offset,
                    "causality": s.causality,
                    "variability": s.variability,
                    "group": s.group,
                    "start": s.start,
                    "logged": s.logged,
                    "writable": s.is_writable()
                        && (s.causality == Causality::Input || s.variability == Variability::Tunable),
                    "description": s.description,
                })
            })
            .collect(),
    )
}

/// Runs a scenario to its end (GIL released): `(columns, arrays, summary, wall_time_s)` with
/// `columns` the JSON signal table of the log columns, `arrays` one float64 array per column
/// (SI), `summary` the JSON text of `summary.json`.
#[pyfunction]
#[pyo3(signature = (scenario, record_every = None))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    record_every: Option<u64>,
) -> PyResult<(String, Bound<'py, PyList>, String, f64)> {
    if record_every == Some(0) {
        return Err(errors::input(
            py,
            "record_every: expected a positive number of steps".into(),
            None,
            None,
            Some("record_every"),
        ));
    }
    let sc = scenario.clone();
    let out = py.detach(move || -> Result<_, PyErrLater> {
        let model = sc.compile().map_err(PyErrLater::Scenario)?;
        let wall = Instant::now();
        let mut run = gw_run::Run::new(&model).map_err(PyErrLater::Run)?;
        if let Some(n) = record_every {
            run = run.record_every(Some(n));
        }
        let columns = signal_table(run.registry());
        let logged: Vec<Value> = columns
            .as_array()
            .map(|a| {
                a.iter()
                    .filter(|s| s["logged"].as_bool() == Some(true))
                    .cloned()
                    .collect()
            })
            .unwrap_or_default();
        let mut rec = Columns::default();
        let result = run.finish(&mut rec).map_err(PyErrLater::Run)?;
        let wall_s = wall.elapsed().as_secs_f64();
        let mut summary = result.summary;
        summary["wall_time_s"] = json!(gw_run::summary::round(wall_s, 4));
        summary["realtime_factor"] = json!(gw_run::summary::round(
            model.opt.duration / wall_s.max(1e-9),
            2
        ));
        if let Some(sea) = &sc.sc.sea_check {
            summary["sea_state"] = gw_run::summary::sea_state(sea);
        }
        Ok((
            Value::Array(logged).to_string(),
            rec.cols,
            summary.to_string(),
            wall_s,
        ))
    });
    let (columns, cols, summary, wall) = out.map_err(|e| e.into_py(py))?;
    let arrays = PyList::empty(py);
    for c in cols {
        let a = PyArray1::from_vec(py, c);
        a.readwrite().make_nonwriteable();
        arrays.append(a)?;
    }
    Ok((columns, arrays, summary, wall))
}

/// The full signal table of a scenario's model (log columns, inputs, parameters, component
/// signals) as JSON text.
#[pyfunction]
pub fn signals(py: Python<'_>, scenario: &Scenario) -> PyResult<String> {
    let m = scenario.compile().map_err(|e| errors::scenario(py, e))?;
    Ok(signal_table(&Registry::new(&m)).to_string())
}

/// An error made without the GIL, turned into a Python exception once it is held again.
pub enum PyErrLater {
    /// From the scenario layer.
    Scenario(gw_scenario::Error),
    /// From the runner.
    Run(gw_run::RunError),
    /// From a saved run.
    Snapshot(gw_run::SnapshotError),
}

impl PyErrLater {
    /// The Python exception.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            PyErrLater::Scenario(e) => errors::scenario(py, e),
            PyErrLater::Run(e) => errors::run(py, e),
            PyErrLater::Snapshot(e) => errors::snapshot(py, e),
        }
    }
}
