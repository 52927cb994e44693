//! Run statistics for `summary.json`: tip error, joint ranges, power peaks, accumulator use,
//! saturation time. Updated once per recorded instant from the [`Outputs`] there.

use crate::data::Data;
use crate::model::{sx, Model};
use crate::signals::Outputs;

/// Accumulated statistics of a run (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct RunStats {
    /// Samples counted for the tip error (after the reference lock).
    pub n_err: u64,
    /// Σ|ε|² [m²].
    pub err_sq: f64,
    /// max |ε| [m].
    pub err_max: f64,
    /// Σ ε_w,z² and Σ ε_w,x² [m²].
    pub err_w_sq: [f64; 2],
    /// Luffing angle range [rad].
    pub luff: [f64; 2],
    /// Stroke range [m].
    pub stroke: [f64; 2],
    /// Peak total, pump, accumulator, |telescoping| power [W].
    pub p_peak: [f64; 4],
    /// Minimum accumulator fluid volume [m³] and gas pressure [Pa].
    pub acc_min: [f64; 2],
    /// Minimum supply pressure [Pa].
    pub supply_min: f64,
    /// Time with the luffing / telescoping set point saturated [s].
    pub saturated: [f64; 2],
    /// Time at a working limit (luffing, telescoping) [s].
    pub at_limit: [f64; 2],
    /// Sample interval [s].
    pub dt_sample: f64,
    /// Last time [s].
    pub t_end: f64,
}

impl RunStats {
    /// Empty statistics for samples every `dt_sample` seconds.
    pub fn new(dt_sample: f64) -> Self {
        Self {
            n_err: 0,
            err_sq: 0.0,
            err_max: 0.0,
            err_w_sq: [0.0; 2],
            luff: [f64::INFINITY, f64::NEG_INFINITY],
            stroke: [f64::INFINITY, f64::NEG_INFINITY],
            p_peak: [0.0; 4],
            acc_min: [f64::INFINITY; 2],
            supply_min: f64::INFINITY,
            saturated: [0.0; 2],
            at_limit: [0.0; 2],
            dt_sample,
            t_end: 0.0,
        }
    }

    /// Adds one sample.
    pub fn update(&mut self, m: &Model, d: &Data, o: &Outputs) {
        if d.plc.ref_point.is_some() {
            let e = o.tip_error_norm();
            self.n_err += 1;
            self.err_sq += e * e;
            self.err_max = self.err_max.max(e);
            self.err_w_sq[0] += o.tip_error_w[2] * o.tip_error_w[2];
            self.err_w_sq[1] += o.tip_error_w[0] * o.tip_error_w[0];
        }
        let th = d.x[sx::THETA];
        let s = d.x[sx::S];
        self.luff = [self.luff[0].min(th), self.luff[1].max(th)];
        self.stroke = [self.stroke[0].min(s), self.stroke[1].max(s)];
        let p = [o.p_total(), o.p_pump, o.p_accu, o.p_tls.abs()];
        for (peak, now) in self.p_peak.iter_mut().zip(p) {
            *peak = peak.max(now);
        }
        self.acc_min = [self.acc_min[0].min(o.v_fluid), self.acc_min[1].min(o.p_acc)];
        self.supply_min = self.supply_min.min(d.hydraulics().p[m.roles.supply]);
        if d.plc.last_sat[0] != 0.0 {
            self.saturated[0] += self.dt_sample;
        }
        if d.plc.last_sat[1] != 0.0 {
            self.saturated[1] += self.dt_sample;
        }
        let lim = &m.plc;
        if th <= lim.luff_limits[0] || th >= lim.luff_limits[1] {
            self.at_limit[0] += self.dt_sample;
        }
        if s <= lim.tls_limits[0] || s >= lim.tls_limits[1] {
            self.at_limit[1] += self.dt_sample;
        }
        self.t_end = o.time;
    }

    /// RMS of the tip error norm [m].
    pub fn err_rms(&self) -> f64 {
        if self.n_err == 0 {
            0.0
        } else {
            (self.err_sq / self.n_err as f64).sqrt()
        }
    }

    /// RMS of the walkway-z and walkway-x tip errors [m].
    pub fn err_w_rms(&self) -> [f64; 2] {
        let n = self.n_err.max(1) as f64;
        [(self.err_w_sq[0] / n).sqrt(), (self.err_w_sq[1] / n).sqrt()]
    }
}
