//! Scenarios from Python: the quayside catalogue, a file, a TOML string (a dict is turned
//! into TOML first), with parameter overrides by dotted key (the `[overrides]` mechanism of
//! `docs/scenario-format.md`: the key must exist in the gangway parameter file; its new value
//! carries its own unit as `{"value": 10, "unit": "t"}`).

use crate::errors;
use gw_scenario::doc::Doc;
use gw_scenario::scenario::Override;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};

/// File name that errors in overrides given from Python name.
pub const OVERRIDES_ORIGIN: &str = "<overrides>";

/// A validated scenario: which gangway, what moves it, how long (see
/// `docs/scenario-format.md`). Build one with `gangway.quayside`, `gangway.load` or the
/// `Scenario.from_*` constructors of the Python package.
#[pyclass(module = "gangway._gangway", frozen)]
#[derive(Clone)]
pub struct Scenario {
    /// The scenario.
    pub sc: gw_scenario::Scenario,
    /// Keys of the overrides given from Python (errors about them name `<overrides>`).
    pub py_overrides: Vec<String>,
}

impl Scenario {
    fn wrap(sc: gw_scenario::Scenario) -> Scenario {
        Scenario {
            sc,
            py_overrides: Vec::new(),
        }
    }

    /// Compiles the model, mapping errors in Python-given overrides to `<overrides>`.
    pub fn compile(&self) -> Result<gw_core::Model, gw_scenario::Error> {
        self.sc.compile().map_err(|e| self.locate(e))
    }

    /// Errors at line 0 of the scenario's own origin come from overrides given from Python.
    pub fn locate(&self, e: gw_scenario::Error) -> gw_scenario::Error {
        match e {
            gw_scenario::Error::File(mut f)
                if f.line == 0 && f.file == self.sc.origin && !self.py_overrides.is_empty() =>
            {
                f.file = OVERRIDES_ORIGIN.into();
                gw_scenario::Error::File(f)
            }
            e => e,
        }
    }
}

/// A Python value as a TOML value: dict → table, list/tuple → array, bool, int, float, str.
fn to_toml(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    let py = v.py();
    let bad = |what: String| errors::input(py, what, Some(OVERRIDES_ORIGIN), None, Some(key));
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(bad("integer out of range".into())),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        if !x.is_finite() {
            return Err(bad(format!("{key}: expected a finite number, got {x}")));
        }
        return Ok(toml::Value::Float(x));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, val) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| bad(format!("{key}: table keys must be strings")))?;
            let sub = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            t.insert(k, to_toml(&val, &sub)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, e) in v.try_iter()?.enumerate() {
            a.push(to_toml(&e?, &format!("{key}[{i}]"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    // numpy scalars and other numbers
    if let Ok(x) = v.extract::<f64>() {
        return to_toml(&PyFloat::new(py, x).into_any(), key);
    }
    Err(bad(format!(
        "{key}: cannot express a {} in TOML (expected a number, string, bool, list or dict)",
        v.get_type().name()?
    )))
}

fn read(
    py: Python<'_>,
    r: Result<gw_scenario::Scenario, gw_scenario::Error>,
) -> PyResult<Scenario> {
    r.map(Scenario::wrap).map_err(|e| errors::scenario(py, e))
}

/// The scenario of a quayside test of thesis App. A by its PLC test id (e.g. "13100").
#[pyfunction]
#[pyo3(signature = (test_id, amc = true))]
pub fn quayside(py: Python<'_>, test_id: &str, amc: bool) -> PyResult<Scenario> {
    let mut sc = read(py, gw_scenario::quayside::scenario(test_id))?;
    sc.sc.amc = amc;
    Ok(sc)
}

/// The quayside test ids of the catalogue.
#[pyfunction]
pub fn quayside_ids() -> Vec<u32> {
    gw_scenario::quayside::all_ids()
}

/// The built-in gangway parameter file (TOML text).
#[pyfunction]
pub fn builtin_params() -> &'static str {
    gw_scenario::BUILTIN_PARAMS
}

/// A scenario file (TOML, `docs/scenario-format.md`).
#[pyfunction]
pub fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
    read(py, gw_scenario::scenario::read(&path))
}

/// A scenario from TOML text (or a dict, turned into TOML); relative paths in it (a
/// parameter file, a motion record) are taken from `base_dir` (default: the current
/// directory). `name` is the file name errors report.
#[pyfunction]
#[pyo3(signature = (text, name = "<string>", base_dir = None))]
pub fn from_toml(
    py: Python<'_>,
    text: &Bound<'_, PyAny>,
    name: &str,
    base_dir: Option<PathBuf>,
) -> PyResult<Scenario> {
    let (text, name) = if let Ok(s) = text.cast::<PyString>() {
        (s.extract::<String>()?, name.to_string())
    } else if text.cast::<PyDict>().is_ok() {
        let v = to_toml(text, "")?;
        let s = toml::to_string(&v).map_err(|e| {
            errors::input(
                py,
                format!("cannot write the dict as TOML: {e}"),
                Some("<dict>"),
                None,
                None,
            )
        })?;
        (
            s,
            if name == "<string>" {
                "<dict>".into()
            } else {
                name.to_string()
            },
        )
    } else {
        return Err(PyTypeError::new_err(
            "expected TOML text (str) or a dict of scenario sections",
        ));
    };
    let dir = base_dir.unwrap_or_else(|| PathBuf::from("."));
    let doc =
        Doc::parse(&text, &name, Path::new(&dir)).map_err(|e| errors::scenario(py, e.into()))?;
    read(py, gw_scenario::scenario::from_doc(&doc))
}

#[pymethods]
impl Scenario {
    /// Name of the scenario.
    #[getter]
    fn name(&self) -> String {
        self.sc.name.clone()
    }

    /// Where it came from (file name, `quayside <id>`, `<string>`, `<dict>`).
    #[getter]
    fn origin(&self) -> String {
        self.sc.origin.clone()
    }

    /// Simulated duration [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.sc.duration
    }

    /// Simulation step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.sc.dt
    }

    /// Whether active motion compensation is on.
    #[getter]
    fn amc(&self) -> bool {
        self.sc.amc
    }

    /// `"quayside"` (pedestal fixed) or `"offshore"` (the vessel moves).
    #[getter]
    fn mode(&self) -> &'static str {
        match self.sc.mode {
            gw_core::model::Mode::Quayside => "quayside",
            gw_core::model::Mode::Offshore => "offshore",
        }
    }

    /// The parameter overrides (dotted keys) in the order they apply.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sc.overrides.iter().map(|o| o.key.clone()).collect()
    }

    /// A copy with AMC on or off.
    fn with_amc(&self, amc: bool) -> Scenario {
        let mut s = self.clone();
        s.sc.amc = amc;
        s
    }

    /// A copy with a different duration [s] (> 0).
    fn with_duration(&self, py: Python<'_>, duration: f64) -> PyResult<Scenario> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(errors::input(
                py,
                format!("duration: expected a positive number of seconds, got {duration}"),
                None,
                None,
                Some("scenario.duration"),
            ));
        }
        let mut s = self.clone();
        s.sc.duration = duration;
        Ok(s)
    }

    /// A copy with parameter overrides: `{"mechanics.boom.mass": {"value": 10, "unit": "t"},
    /// "controller.luffing_kp": 2.0}` (dotted keys of the gangway parameter file, applied
    /// after the scenario's own `[overrides]`). Checked at once: an unknown key or a bad value
    /// raises `InputError` naming the key.
    fn with_overrides(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<Scenario> {
        let mut s = self.clone();
        for (k, v) in overrides.iter() {
            let key: String = k.extract().map_err(|_| {
                PyTypeError::new_err(
                    "override keys must be dotted strings like \"mechanics.boom.mass\"",
                )
            })?;
            let mut t = toml::Table::new();
            t.insert("v".into(), to_toml(&v, &key)?);
            let text = toml::to_string(&t).map_err(|e| {
                errors::input(
                    py,
                    format!("{key}: {e}"),
                    Some(OVERRIDES_ORIGIN),
                    None,
                    Some(&key),
                )
            })?;
            let doc = Doc::parse(&text, OVERRIDES_ORIGIN, Path::new("."))
                .map_err(|e| errors::scenario(py, e.into()))?;
            let value = doc.find("v").cloned().ok_or_else(|| {
                errors::input(
                    py,
                    format!("{key}: no value"),
                    Some(OVERRIDES_ORIGIN),
                    None,
                    Some(&key),
                )
            })?;
            s.sc.overrides.push(Override {
                key: key.clone(),
                value,
                line: 0,
                source: Some(OVERRIDES_ORIGIN.into()),
            });
            s.py_overrides.push(key);
        }
        // check now, so the error points at the call that introduced it
        s.compile().map_err(|e| errors::scenario(py, e))?;
        Ok(s)
    }

    /// Compiles the scenario and reports problems (raises `InputError` with file, line, key).
    fn check(&self, py: Python<'_>) -> PyResult<()> {
        let s = self.clone();
        py.detach(move || s.compile())
            .map(|_| ())
            .map_err(|e| errors::scenario(py, e))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, origin={:?}, mode={}, duration={} s, amc={})",
            self.sc.name,
            self.sc.origin,
            self.mode(),
            self.sc.duration,
            self.sc.amc
        )
    }
}
