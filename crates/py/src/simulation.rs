//! Stepping from Python through the controller boundary of the core (`docs/run-api.md`
//! §The controller boundary): `step_scan` advances one PLC scan with the built-in PLC or
//! with set points from outside, `sensors` is what the PLC reads, `get`/`set` go through the
//! signal registry (SI; causality checked), and `snapshot`/`restore` are `gw_run::SavedRun`
//! bytes (model with its tuned parameters, and the complete state), so a pickled simulation
//! continues bit-identically in another process.

use crate::errors;
use crate::run::{signal_table, PyErrLater};
use crate::scenario::Scenario;
use gw_core::control::SetPoints;
use gw_core::signals::{self, Registry};
use gw_core::{Data, Model};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyString};

/// Text kept with the saved run, naming the front end (the CLI's `gangway resume` refuses
/// it: it is not a CLI run).
const EXTRA: &str = "{\"front_end\":\"python Simulation\"}";

/// One simulation stepped from Python. Created settled (the scenario's settling time run
/// with AMC off), at t = 0, at a PLC scan instant.
#[pyclass(module = "gangway._gangway")]
pub struct Simulation {
    m: Model,
    d: Data,
    reg: Registry,
    /// The model as compiled and its settled state (for `reset`).
    start: Option<(Model, Data)>,
}

fn arr3(py: Python<'_>, v: [f64; 3]) -> Bound<'_, PyArray1<f64>> {
    PyArray1::from_slice(py, &v)
}

impl Simulation {
    fn from_parts(m: Model, d: Data) -> Simulation {
        let reg = Registry::new(&m);
        Simulation {
            m,
            d,
            reg,
            start: None,
        }
    }

    fn id(&self, py: Python<'_>, key: &str) -> PyResult<signals::SignalId> {
        self.reg.lookup(key).map_err(|e| errors::core(py, e))
    }

    /// The set points of `sp`: `None`, a dict with `luff`, `tls`, `slew` (missing ones 0)
    /// or a sequence of three numbers, each within −1…1.
    fn set_points(py: Python<'_>, sp: &Bound<'_, PyAny>) -> PyResult<SetPoints> {
        let names = ["luff", "tls", "slew"];
        let mut v = [0.0; 3];
        if let Ok(d) = sp.cast::<PyDict>() {
            for (k, x) in d.iter() {
                let k: String = k.extract()?;
                let i = names.iter().position(|n| *n == k).ok_or_else(|| {
                    errors::input(
                        py,
                        format!("set_points: unknown axis `{k}` (expected luff, tls, slew)"),
                        None,
                        None,
                        Some(&format!("set_points.{k}")),
                    )
                })?;
                v[i] = x.extract()?;
            }
        } else if let Ok(s) = sp.extract::<Vec<f64>>() {
            if s.len() != 3 {
                return Err(errors::input(
                    py,
                    format!(
                        "set_points: expected 3 values (luff, tls, slew), got {}",
                        s.len()
                    ),
                    None,
                    None,
                    Some("set_points"),
                ));
            }
            v.copy_from_slice(&s);
        } else {
            return Err(PyTypeError::new_err(
                "set_points: expected None, a dict {luff, tls, slew} or three numbers",
            ));
        }
        for (x, n) in v.iter().zip(names) {
            if !(x.is_finite() && (-1.0..=1.0).contains(x)) {
                return Err(errors::input(
                    py,
                    format!("set_points.{n}: expected a set point within −1…1, got {x}"),
                    None,
                    None,
                    Some(&format!("set_points.{n}")),
                ));
            }
        }
        Ok(SetPoints {
            luff: v[0],
            tls: v[1],
            slew: v[2],
        })
    }
}

#[pymethods]
impl Simulation {
    /// Compiles `scenario` and settles it (GIL released).
    #[new]
    fn new(py: Python<'_>, scenario: &Scenario) -> PyResult<Simulation> {
        let sc = scenario.clone();
        let (m, d) = py
            .detach(move || -> Result<(Model, Data), PyErrLater> {
                let m = sc.compile().map_err(PyErrLater::Scenario)?;
                let p = gw_run::Prepared::new(m).map_err(PyErrLater::Run)?;
                Ok((p.model().clone(), p.settled().clone()))
            })
            .map_err(|e| e.into_py(py))?;
        let mut s = Simulation::from_parts(m.clone(), d.clone());
        s.start = Some((m, d));
        Ok(s)
    }

    /// A simulation restored from `snapshot()` bytes.
    #[staticmethod]
    fn from_snapshot(py: Python<'_>, state: &[u8]) -> PyResult<Simulation> {
        let bytes = state.to_vec();
        let (m, d) = py
            .detach(move || -> Result<(Model, Data), PyErrLater> {
                let saved = gw_run::SavedRun::from_bytes(&bytes).map_err(PyErrLater::Snapshot)?;
                let d = saved.resume().map_err(PyErrLater::Snapshot)?.data().clone();
                Ok((saved.model, d))
            })
            .map_err(|e| e.into_py(py))?;
        Ok(Simulation::from_parts(m, d))
    }

    /// Simulation time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.d.time
    }

    /// Steps done since t = 0.
    #[getter]
    fn steps(&self) -> u64 {
        self.d.step
    }

    /// Simulation step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.m.opt.dt
    }

    /// PLC scan period [s] (a whole number of steps).
    #[getter]
    fn scan_time(&self) -> f64 {
        self.m.scan_time()
    }

    /// Steps per PLC scan.
    #[getter]
    fn scan_steps(&self) -> u32 {
        self.m.plc.scan_steps
    }

    /// The scenario's duration [s] (stepping beyond it is allowed).
    #[getter]
    fn duration(&self) -> f64 {
        self.m.opt.duration
    }

    /// Whether set points come from outside (`step_scan` with set points, or written with
    /// `set`), so the built-in PLC does not run.
    #[getter]
    fn external_control(&self) -> bool {
        self.d.ext.set_points.is_some()
    }

    /// Advances one PLC scan period from a scan instant (GIL released). `set_points`:
    /// `None` keeps the current mode (the built-in PLC unless set points were written with
    /// `set`); a dict `{"luff": .., "tls": .., "slew": ..}` or three numbers (−1…1) are an
    /// external controller's outputs, applied from this scan instant to the next (the
    /// built-in PLC does not run).
    #[pyo3(signature = (set_points = None))]
    fn step_scan(&mut self, py: Python<'_>, set_points: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let sp = match set_points {
            None => self.d.ext.set_points,
            Some(v) if v.is_none() => self.d.ext.set_points,
            Some(v) => Some(Self::set_points(py, v)?),
        };
        let (m, d) = (&self.m, &mut self.d);
        py.detach(move || gw_core::step_scan(m, d, sp))
            .map_err(|e| errors::core(py, e))
    }

    /// Advances `n` steps of `dt` (GIL released); the PLC scans when its instants come.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let (m, d) = (&self.m, &mut self.d);
        py.detach(move || -> gw_core::Result<()> {
            for _ in 0..n {
                gw_core::step(m, d)?;
            }
            Ok(())
        })
        .map_err(|e| errors::core(py, e))
    }

    /// Advances to simulation time `t` [s] (rounded to a step; GIL released).
    fn advance_to(&mut self, py: Python<'_>, t: f64) -> PyResult<()> {
        if !t.is_finite() {
            return Err(errors::input(
                py,
                format!("t: expected a finite time, got {t}"),
                None,
                None,
                Some("t"),
            ));
        }
        let target = (t / self.m.opt.dt).round().max(0.0) as u64;
        let n = target.saturating_sub(self.d.step);
        self.step(py, n)
    }

    /// What the PLC reads now (SI): `t`, `mru` (dict of `eta`, `eta_d`, `eta_dd`: surge,
    /// sway, heave [m], roll, pitch, yaw [rad] and their rates), `luff` [rad], `tls` [m],
    /// `slew` [rad] (encoders), `supply_pressure` [Pa, gauge], `mru_valid`,
    /// `tip_acceleration` [m/s², walkway axes].
    fn sensors<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = gw_core::step::sensors(&self.m, &mut self.d);
        let mru = PyDict::new(py);
        mru.set_item("eta", PyArray1::from_slice(py, &s.mru.eta))?;
        mru.set_item("eta_d", PyArray1::from_slice(py, &s.mru.eta_d))?;
        mru.set_item("eta_dd", PyArray1::from_slice(py, &s.mru.eta_dd))?;
        let out = PyDict::new(py);
        out.set_item("t", s.t)?;
        out.set_item("mru", mru)?;
        out.set_item("luff", s.luff)?;
        out.set_item("tls", s.tls)?;
        out.set_item("slew", s.slew)?;
        out.set_item("supply_pressure", s.supply_pressure)?;
        out.set_item("mru_valid", s.mru_valid)?;
        out.set_item("tip_acceleration", arr3(py, s.tip_acceleration))?;
        Ok(out)
    }

    /// The value (SI) of the signal `key`, or an array of the values of a list of keys.
    fn get<'py>(
        &mut self,
        py: Python<'py>,
        key: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(k) = key.cast::<PyString>() {
            let id = self.id(py, &k.extract::<String>()?)?;
            let v = self.reg.get(&self.m, &mut self.d, id);
            return Ok(v.into_pyobject(py)?.into_any());
        }
        let keys: Vec<String> = key
            .extract()
            .map_err(|_| PyTypeError::new_err("get: expected a signal key or a list of keys"))?;
        let ids = keys
            .iter()
            .map(|k| self.id(py, k))
            .collect::<PyResult<Vec<_>>>()?;
        let o = signals::outputs(&self.m, &mut self.d);
        let v: Vec<f64> = ids
            .iter()
            .map(|id| self.reg.read(&self.m, &self.d, &o, *id))
            .collect();
        Ok(PyArray1::from_vec(py, v).into_any())
    }

    /// Writes inputs and tunable parameters (SI): `set("luff_kp", 2.0)` or
    /// `set({"setpoint_luff": 0.5, "mru_fault": 1})`. Outputs, locals, fixed parameters,
    /// time and values a signal cannot take are refused (`InputError` naming the key); a
    /// dict is applied in order and stops at the first refusal.
    #[pyo3(signature = (key, value = None))]
    fn set(&mut self, py: Python<'_>, key: &Bound<'_, PyAny>, value: Option<f64>) -> PyResult<()> {
        let pairs: Vec<(String, f64)> = if let Ok(d) = key.cast::<PyDict>() {
            if value.is_some() {
                return Err(PyTypeError::new_err(
                    "set: give a dict or a key and a value, not both",
                ));
            }
            d.iter()
                .map(|(k, v)| Ok((k.extract::<String>()?, v.extract::<f64>()?)))
                .collect::<PyResult<_>>()?
        } else {
            let k: String = key
                .extract()
                .map_err(|_| PyTypeError::new_err("set: expected a signal key or a dict"))?;
            let v = value.ok_or_else(|| PyTypeError::new_err("set: missing the value"))?;
            vec![(k, v)]
        };
        for (k, v) in pairs {
            let id = self.id(py, &k)?;
            self.reg
                .set(&mut self.m, &mut self.d, id, v)
                .map_err(|e| errors::core(py, e))?;
        }
        Ok(())
    }

    /// The log columns now (SI, in log order; `columns()` names them).
    fn row<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let o = signals::outputs(&self.m, &mut self.d);
        let mut row = Vec::with_capacity(self.reg.n_logged());
        self.reg.read_logged(&self.m, &self.d, &o, &mut row);
        PyArray1::from_vec(py, row)
    }

    /// The keys of the log columns, in the order of `row()`.
    fn columns(&self) -> Vec<String> {
        self.reg.logged().map(|s| s.key.clone()).collect()
    }

    /// The full signal table (JSON text).
    fn signals_json(&self) -> String {
        signal_table(&self.reg).to_string()
    }

    /// The complete state as bytes (the model with its tuned parameters, and the evolving
    /// state; `gw_run::SavedRun`): `Simulation.from_snapshot(b)` or `restore(b)` continue
    /// bit-identically, in this process or another.
    fn snapshot<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let (m, d) = (&self.m, &self.d);
        let bytes = py.detach(move || gw_run::Run::from_data(m, d.clone()).save(EXTRA));
        PyBytes::new(py, &bytes)
    }

    /// Returns to a state saved by `snapshot()` (its model and parameters included).
    fn restore(&mut self, py: Python<'_>, state: &[u8]) -> PyResult<()> {
        let s = Simulation::from_snapshot(py, state)?;
        self.m = s.m;
        self.d = s.d;
        self.reg = s.reg;
        Ok(())
    }

    /// Back to t = 0: the scenario's model (parameters as compiled) and its settled state.
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        match &self.start {
            Some((m, d)) => {
                self.m = m.clone();
                self.d = d.clone();
                self.reg = Registry::new(&self.m);
                Ok(())
            }
            None => Err(errors::input(
                py,
                "reset: a simulation restored from a snapshot has no start state; keep the snapshot of t = 0 instead".into(),
                None,
                None,
                Some("reset"),
            )),
        }
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let py = slf.py();
        let ctor = py
            .import("gangway._gangway")?
            .getattr("Simulation")?
            .getattr("from_snapshot")?;
        Ok((ctor, (slf.borrow().snapshot(py),)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation(t={} s, duration={} s, dt={} s, scan={} s, {})",
            self.d.time,
            self.m.opt.duration,
            self.m.opt.dt,
            self.m.scan_time(),
            if self.d.ext.set_points.is_some() {
                "external set points"
            } else {
                "built-in PLC"
            }
        )
    }
}
