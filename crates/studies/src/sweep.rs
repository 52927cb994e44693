//! Stepped-sine sweeps of the full nonlinear model: one run per frequency with a sine on one
//! vessel degree of freedom (ramped in smoothly), the tip error's fundamental measured over a
//! whole number of periods once the loop has settled (`docs/studies.md` §Sine sweeps).
//!
//! Per frequency f (rounded so that a period is a whole number of steps): the sine
//! `a·R(t)·sin(2πft)` with the up-ramp `R = (1 + tanh(A t − π))/2`, A = 2π/t_r (the tanh ramp
//! of the quayside tests, thesis App. A §3.4, rising only); the reference locks at t = 0;
//! after the ramp t_r and a settling time t_s the fundamental `X = (2/N)Σ x_k e^{−i2πf t_k}`
//! over N samples spanning whole periods is taken of the motion and of the walkway tip
//! error; the response is their ratio.

use crate::eig::C64;
use gw_core::motion::{Excitation, Sine, TanhRamp};
use gw_core::Model;
use rayon::prelude::*;

/// Settings of a sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepSpec {
    /// Degree of freedom (0 surge … 5 yaw).
    pub dof: usize,
    /// Amplitude [m or rad].
    pub amplitude: f64,
    /// Frequencies [Hz].
    pub freqs: Vec<f64>,
    /// Ramp duration: at least this many periods [-]...
    pub ramp_periods: f64,
    /// ...and at least this long [s].
    pub ramp_min: f64,
    /// Settling time after the ramp: at least this many periods [-]...
    pub settle_periods: f64,
    /// ...and at least this long [s].
    pub settle_min: f64,
    /// Measurement window: at least this many periods [-]...
    pub window_periods: usize,
    /// ...and at least this long [s].
    pub window_min: f64,
}

impl SweepSpec {
    /// Default timing (ramp ≥ 2 periods and 4 s, settle ≥ 2 periods and 8 s, window ≥ 2
    /// periods and 8 s): the closed loop's slowest built-in pole (≈ 1/(K_p + 1/T_in) ≈ 0.2 s)
    /// has decayed by e⁻⁴⁰ before the window.
    pub fn new(dof: usize, amplitude: f64, freqs: Vec<f64>) -> SweepSpec {
        SweepSpec {
            dof,
            amplitude,
            freqs,
            ramp_periods: 2.0,
            ramp_min: 4.0,
            settle_periods: 2.0,
            settle_min: 8.0,
            window_periods: 2,
            window_min: 8.0,
        }
    }
}

/// One measured frequency.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// Frequency used (a whole number of steps per period) [Hz].
    pub f_hz: f64,
    /// Tip error fundamental per unit motion, walkway x, y, z: (re, im) [m/m or m/rad].
    pub response: [(f64, f64); 3],
    /// Simulated duration [s].
    pub duration_s: f64,
}

impl SweepPoint {
    /// Response of walkway axis `k` as a complex number.
    pub fn h(&self, k: usize) -> C64 {
        C64::new(self.response[k].0, self.response[k].1)
    }
}

fn fundamental(x: &[f64], t: &[f64], f: f64) -> C64 {
    let n = x.len() as f64;
    let s: C64 = x
        .iter()
        .zip(t)
        .map(|(&v, &tt)| C64::from_polar(v, -std::f64::consts::TAU * f * tt))
        .sum();
    s * (2.0 / n)
}

/// Runs one frequency of the sweep on model `base` (its excitation replaced).
pub fn run_one(base: &Model, spec: &SweepSpec, f_req: f64) -> Result<SweepPoint, gw_run::RunError> {
    let dt = base.opt.dt;
    let steps = (1.0 / (f_req * dt)).round().max(2.0) as u64;
    let period = steps as f64 * dt;
    let f = 1.0 / period;
    let t_r = (spec.ramp_periods * period).max(spec.ramp_min);
    let t_s = (spec.settle_periods * period).max(spec.settle_min);
    let n_per = (spec.window_periods as f64).max((spec.window_min / period).ceil()) as u64;
    let win_steps = n_per * steps;
    let start_step = ((t_r + t_s) / dt).ceil() as u64;
    let total = start_step + win_steps;
    let mut m = base.clone();
    m.opt.duration = total as f64 * dt;
    m.plc.amc_on_time = 0.0;
    m.excitation = Excitation::Sines {
        sines: vec![Sine {
            dof: spec.dof,
            amplitude: spec.amplitude,
            period,
            phase: 0.0,
        }],
        ramp: Some(TanhRamp {
            a: std::f64::consts::TAU / t_r,
            b: std::f64::consts::PI,
            // rising only: the falling half starts after the run
            t_max: 4.0 * m.opt.duration,
        }),
    };
    let cap = win_steps as usize + 1;
    let (mut ts, mut xs) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
    let mut es: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(cap));
    let dof = spec.dof;
    let mut k: u64 = 0;
    gw_run::Run::new(&m)?
        .record_every(Some(1))
        .finish(&mut gw_run::Observer(
            |_: &gw_core::Data, o: &gw_core::signals::Outputs| {
                // rows at t_k, k = 0..=total; the window is k in [start, start + win)
                if k >= start_step && k < start_step + win_steps {
                    ts.push(o.time);
                    xs.push(o.pose.eta[dof]);
                    for (i, e) in es.iter_mut().enumerate() {
                        e.push(o.tip_error_w[i]);
                    }
                }
                k += 1;
            },
        ))?;
    let xin = fundamental(&xs, &ts, f);
    let resp: [(f64, f64); 3] = std::array::from_fn(|i| {
        let h = fundamental(&es[i], &ts, f) / xin;
        (h.re, h.im)
    });
    Ok(SweepPoint {
        f_hz: f,
        response: resp,
        duration_s: m.opt.duration,
    })
}

/// Runs the sweep, frequencies in parallel; results in the order of `spec.freqs` (the same
/// whatever the thread count: each run is independent and deterministic).
pub fn sweep(base: &Model, spec: &SweepSpec) -> Result<Vec<SweepPoint>, gw_run::RunError> {
    spec.freqs
        .par_iter()
        .map(|&f| run_one(base, spec, f))
        .collect()
}
