//! One run: [`run_one`] reads a [`RunSpec`]'s scenario exactly as `gangway run` would, runs it
//! through `gw_run` and returns its [`RunRow`]: every number of the run's `summary.json`
//! (flattened: `statistics.tip_error_m.max`, `alarm_time_s.luffing`, arrays as `.count`,
//! `sea_state.*` the synthesis self-check) plus the `window.*` metrics the criteria read.
//!
//! The evaluation window: the summary covers the whole run, including the AMC reference
//! lock and the switch-on transient after it; the criteria are evaluated over
//! [from, duration] with from = `RunSpec::evaluate_from_s` (`operation.evaluate_from`, by
//! default the lock + 10 s). `window.*` metrics are computed from the same log rows the
//! summary uses (one per log interval, SI values of the registry's columns), restricted to
//! t ≥ from (tip errors also to rows with the reference locked):
//!
//! | metric | definition |
//! | --- | --- |
//! | `tip_error_max_m`, `_rms_m` | max and RMS of the tip error norm |
//! | `tip_error_mpm_m` | most probable maximum mean + σ·√(2 ln N), N up-crossings of the running mean (`gw_run::Track::mpm`; DNV-RP-C205 §3.5.11) |
//! | `tip_error_walkway_{x,y,z}_max_m` | max of \|ε\| along the walkway axis |
//! | `tip_error_walkway_{x,y,z}_mpm_m` | \|mean\| + σ·√(2 ln N): the most probable largest excursion from zero on the side of the mean (Rayleigh maxima of a narrow-band Gaussian process, Longuet-Higgins 1952) |
//! | `tip_acceleration_walkway_{x,y,z}_max_m_per_s2` | max \|a\| along the walkway axis |
//! | `tip_acceleration_utilisation` | max over the axes of max \|a_i\| / allowable_i (App. A table 10) |
//! | `alarm_time_s`, `warning_time_s` | PLC scans at alarm / at warning level in the window × scan time, summed over the supervised signals (per signal: `alarm_time_s.<signal>`) |
//! | `responses` | automatic responses of the supervisor in the window |
//! | `working_limit_time_s` | time at or beyond a working limit, luffing plus telescoping |
//! | `saturated_time_s` | the longest of the three drives' set-point clipping times (per drive `saturated_s.<drive>`) |
//! | `supply_pressure_min_bar`, `accumulator_volume_min_l` | minima |
//! | `power_peak_{total,pump,accumulator,telescoping,slewing}_kw` | peaks (\|·\| for telescoping and slewing) |

use std::collections::BTreeMap;

use gw_core::control::safety::SIGNALS;
use gw_core::data::Data;
use gw_core::model::Model;
use gw_core::signals::Outputs;
use gw_record::RecordError;
use gw_run::{Column, Recorder, Track};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::spec::RunSpec;

/// The result of one run: its id and key, whether the simulation succeeded, and its numbers
/// (display units named in the keys; `None` where a statistic does not exist) and texts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// `RunSpec::run_id`.
    pub run_id: usize,
    /// `RunSpec::key`.
    pub key: String,
    /// The simulation ran to its end.
    pub ok: bool,
    /// Why the simulation failed (empty when ok).
    pub message: String,
    /// Flattened summary and `window.*` metrics.
    pub values: BTreeMap<String, Option<f64>>,
    /// Text values of the summary (`supervisor_mode`).
    pub text: BTreeMap<String, String>,
}

/// A run could not start: its scenario does not read or compile.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario of the spec is invalid.
    #[error("run {run}: {source}")]
    Scenario {
        /// Run id.
        run: usize,
        /// The scenario error.
        #[source]
        source: gw_scenario::Error,
    },
}

/// Flattens a summary JSON value into `out` (numbers) and `text` (strings) under `prefix`.
pub fn flatten(
    prefix: &str,
    v: &Value,
    out: &mut BTreeMap<String, Option<f64>>,
    text: &mut BTreeMap<String, String>,
) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if k == "column" {
                    continue; // the log column a statistic describes: a name, not a result
                }
                flatten(&key(k), x, out, text);
            }
        }
        Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_number) => {
            for (i, x) in a.iter().enumerate() {
                out.insert(format!("{prefix}[{i}]"), x.as_f64());
            }
        }
        Value::Array(a) => {
            out.insert(format!("{prefix}.count"), Some(a.len() as f64));
        }
        Value::Number(n) => {
            out.insert(prefix.to_string(), n.as_f64());
        }
        Value::Null => {
            out.insert(prefix.to_string(), None);
        }
        Value::Bool(b) => {
            out.insert(prefix.to_string(), Some(f64::from(u8::from(*b))));
        }
        Value::String(s) => {
            text.insert(prefix.to_string(), s.clone());
        }
    }
}

/// Log-column keys the window statistics read, in this order.
const KEYS: [&str; 19] = [
    "time",
    "tip_error_norm",
    "tip_error_wx",
    "tip_error_wy",
    "tip_error_wz",
    "tip_acc_wx",
    "tip_acc_wy",
    "tip_acc_wz",
    "power_total",
    "power_pump",
    "power_acc",
    "power_tls",
    "power_slew",
    "lf_pump_press",
    "acc_fluid_volume",
    "luff_sp_clipped",
    "tele_sp_clipped",
    "slew_sp_clipped",
    "luff_angle",
];
/// The stroke column (working limits of telescoping).
const STROKE: &str = "tls_stroke";

/// Statistics of the rows at t ≥ `from` (see the module table).
struct Window {
    from: f64,
    dt: f64,
    luff_limits: [f64; 2],
    tls_limits: [f64; 2],
    idx: Vec<usize>,
    stroke: usize,
    locked: bool,
    /// norm, wx, wy, wz, acc wx, wy, wz
    tracks: [Track; 7],
    err_sq: f64,
    n_err: u64,
    peaks: [f64; 5],
    supply_min: f64,
    acc_min: f64,
    saturated: [f64; 3],
    at_limit: f64,
}

impl Window {
    fn new(m: &Model, from: f64) -> Window {
        Window {
            from,
            dt: m.opt.dt * m.opt.log_every as f64,
            luff_limits: m.plc.luff_limits,
            tls_limits: m.plc.tls_limits,
            idx: Vec::new(),
            stroke: 0,
            locked: false,
            tracks: [Track::default(); 7],
            err_sq: 0.0,
            n_err: 0,
            peaks: [0.0; 5],
            supply_min: f64::INFINITY,
            acc_min: f64::INFINITY,
            saturated: [0.0; 3],
            at_limit: 0.0,
        }
    }
}

impl Recorder for Window {
    fn begin(&mut self, columns: &[Column]) -> Result<(), RecordError> {
        let pos = |k: &str| {
            columns
                .iter()
                .position(|c| c.key == k)
                .unwrap_or_else(|| panic!("log column `{k}` exists in every model"))
        };
        self.idx = KEYS.iter().map(|k| pos(k)).collect();
        self.stroke = pos(STROKE);
        Ok(())
    }

    fn observe(&mut self, _m: &Model, d: &Data, _o: &Outputs) {
        self.locked = d.tip_target.is_some();
    }

    fn row(&mut self, r: &[f64]) -> Result<(), RecordError> {
        let v = |k: usize| r[self.idx[k]];
        if v(0) < self.from - 1e-9 {
            return Ok(());
        }
        if self.locked {
            for k in 0..4 {
                self.tracks[k].add(v(1 + k));
            }
            self.err_sq += v(1) * v(1);
            self.n_err += 1;
        }
        for k in 0..3 {
            self.tracks[4 + k].add(v(5 + k));
        }
        let p = [v(8), v(9), v(10), v(11).abs(), v(12).abs()];
        for (a, b) in self.peaks.iter_mut().zip(p) {
            *a = a.max(b);
        }
        self.supply_min = self.supply_min.min(v(13));
        self.acc_min = self.acc_min.min(v(14));
        for k in 0..3 {
            if v(15 + k) != 0.0 {
                self.saturated[k] += self.dt;
            }
        }
        let (th, s) = (v(18), r[self.stroke]);
        if th <= self.luff_limits[0] || th >= self.luff_limits[1] {
            self.at_limit += self.dt;
        }
        if s <= self.tls_limits[0] || s >= self.tls_limits[1] {
            self.at_limit += self.dt;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        Ok(())
    }
}

fn max_abs(t: &Track) -> Option<f64> {
    (t.n > 0).then(|| t.max.abs().max(t.min.abs()))
}

fn excursion_mpm(t: &Track) -> Option<f64> {
    let n = t.upcrossings as f64;
    (n >= 2.0).then(|| t.mean.abs() + t.std() * (2.0 * n.ln()).sqrt())
}

/// Runs `spec` and returns its row. Deterministic: the same spec gives the same row, bit for
/// bit, in any process and thread. A simulation that fails (numerical trouble) gives a row
/// with `ok = false` and the error; a spec whose scenario does not read or compile is an
/// error.
pub fn run_one(spec: &RunSpec) -> Result<RunRow, RunError> {
    let bad = |source: gw_scenario::Error| RunError::Scenario {
        run: spec.run_id,
        source,
    };
    let name = format!("{} run {}", spec.campaign, spec.run_id);
    let doc = gw_scenario::doc::Doc::parse(&spec.scenario, &name, &spec.base_dir)
        .map_err(|e| bad(e.into()))?;
    let sc = gw_scenario::scenario::from_doc(&doc).map_err(bad)?;
    let model = sc.compile().map_err(bad)?;
    let mut row = RunRow {
        run_id: spec.run_id,
        key: spec.key.clone(),
        ok: false,
        message: String::new(),
        values: BTreeMap::new(),
        text: BTreeMap::new(),
    };
    let mut win = Window::new(&model, spec.evaluate_from_s);
    let outcome = (|| -> Result<_, gw_run::RunError> {
        let mut run = gw_run::Run::new(&model)?;
        run.advance_to(spec.evaluate_from_s, &mut win)?;
        let scans0 = run.data().plc.safety.scans;
        let responses0 = run.data().plc.safety.responses.len();
        let result = run.finish(&mut win)?;
        Ok((scans0, responses0, result))
    })();
    match outcome {
        Ok((scans0, responses0, result)) => {
            row.ok = true;
            flatten("", &result.summary, &mut row.values, &mut row.text);
            if let Some(check) = &sc.sea_check {
                flatten(
                    "sea_state",
                    &gw_run::summary::sea_state(check),
                    &mut row.values,
                    &mut row.text,
                );
            }
            let d = &result.data;
            let scan = model.scan_time();
            let w = &mut row.values;
            let mut put = |k: &str, v: Option<f64>| {
                w.insert(format!("window.{k}"), v);
            };
            put("from_s", Some(spec.evaluate_from_s));
            put(
                "duration_s",
                Some(model.opt.duration - spec.evaluate_from_s),
            );
            let t = &win.tracks;
            put("tip_error_max_m", (t[0].n > 0).then_some(t[0].max));
            put("tip_error_mpm_m", t[0].mpm());
            put(
                "tip_error_rms_m",
                (win.n_err > 0).then(|| (win.err_sq / win.n_err as f64).sqrt()),
            );
            let mut util: Option<f64> = None;
            for (k, ax) in ["x", "y", "z"].iter().enumerate() {
                put(&format!("tip_error_walkway_{ax}_max_m"), max_abs(&t[1 + k]));
                put(
                    &format!("tip_error_walkway_{ax}_mpm_m"),
                    excursion_mpm(&t[1 + k]),
                );
                let a = max_abs(&t[4 + k]);
                put(&format!("tip_acceleration_walkway_{ax}_max_m_per_s2"), a);
                if let Some(a) = a {
                    let u = a / spec.tip_acceleration_allowable[k];
                    util = Some(util.map_or(u, |x: f64| x.max(u)));
                }
            }
            put("tip_acceleration_utilisation", util);
            let (mut alarm, mut warning) = (0.0, 0.0);
            for (k, s) in SIGNALS.iter().enumerate() {
                let a = (d.plc.safety.scans[k][1] - scans0[k][1]) as f64 * scan;
                let wn = (d.plc.safety.scans[k][0] - scans0[k][0]) as f64 * scan;
                put(&format!("alarm_time_s.{}", s.name()), Some(a));
                alarm += a;
                warning += wn;
            }
            put("alarm_time_s", Some(alarm));
            put("warning_time_s", Some(warning));
            put(
                "responses",
                Some(d.plc.safety.responses.len().saturating_sub(responses0) as f64),
            );
            put("working_limit_time_s", Some(win.at_limit));
            for (k, n) in ["luffing", "telescoping", "slewing"].iter().enumerate() {
                put(&format!("saturated_s.{n}"), Some(win.saturated[k]));
            }
            put(
                "saturated_time_s",
                Some(win.saturated.iter().copied().fold(0.0, f64::max)),
            );
            put(
                "supply_pressure_min_bar",
                win.supply_min.is_finite().then_some(win.supply_min / 1e5),
            );
            put(
                "accumulator_volume_min_l",
                win.acc_min.is_finite().then_some(win.acc_min * 1e3),
            );
            for (k, n) in ["total", "pump", "accumulator", "telescoping", "slewing"]
                .iter()
                .enumerate()
            {
                put(&format!("power_peak_{n}_kw"), Some(win.peaks[k] / 1e3));
            }
        }
        Err(e) => {
            row.message = e.to_string();
        }
    }
    Ok(row)
}
