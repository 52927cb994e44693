//! Time-domain ringing of the full nonlinear model: the response to a step of the vessel's
//! acceleration (a step of inertial load on the gangway), and the frequencies and damping
//! ratios of the damped sinusoids in it by the matrix pencil method (`docs/studies.md`
//! §Ringing).
//!
//! The model runs offshore with the vessel still and AMC off (valves closed, brakes as they
//! are); at t₀ the vessel's acceleration at the motion reference point steps to `a` on one
//! degree of freedom (an external motion input, `gw_core::motion::MotionInput`, rewritten
//! every step so its position and rate follow exactly). The gangway settles into the new
//! static deflection, ringing in its modes; the recorded signal is analysed from t₀ + t_skip.
//!
//! **Matrix pencil** (Hua & Sarkar, *IEEE Trans. ASSP* 38(5), 1990; Sarkar & Pereira, *IEEE
//! Antennas Propag. Mag.* 37(1), 1995): for samples y_k = Σ R_i z_i^k, the Hankel matrix
//! Y (N−L)×(L+1) has rank M; from its SVD the M dominant right singular vectors V give
//! V₁ (all rows but the last) and V₂ (all but the first), and the z_i are the eigenvalues of
//! V₁⁺V₂; s_i = ln z_i/Δt. The residues R_i follow by least squares. The pencil lists every
//! component; where one mode dominates the record (as in the standard tests) its damped
//! frequency is measured directly from the zero up-crossings, `f_d = (n − 1)/(t_n − t_1)`
//! (linear interpolation between samples), while the ringing is above [`CROSSING_FLOOR`] of
//! its first peak, and its damping from the logarithmic decrement of the positive peaks,
//! `ζ = δ/√(4π² + δ²)` (Thomson & Dahleh, *Theory of Vibration with Applications*, §2.7).

use crate::eig::{self, C64};
use gw_core::model::Mode;
use gw_core::motion::{Excitation, MotionInput, Pose};
use gw_core::{Data, Model};
use nalgebra::{DMatrix, DVector};

/// A damped complex exponential found in a signal.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Component {
    /// Damped frequency [Hz] (≥ 0).
    pub f_hz: f64,
    /// Damping ratio [-].
    pub damping: f64,
    /// Amplitude |R| at the first sample (twice |R| for a conjugate pair) [signal unit].
    pub amplitude: f64,
}

/// Crossings are counted while the ringing exceeds this fraction of its largest peak [-].
pub const CROSSING_FLOOR: f64 = 0.01;

/// Damped frequency [Hz] and damping ratio of the dominant ringing of `record` (time [s],
/// value about its final value) from its zero up-crossings and the decrement of its positive
/// peaks; `None` with fewer than three up-crossings.
pub fn crossings(record: &[(f64, f64)]) -> Option<Component> {
    let amax = record.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    if amax == 0.0 {
        return None;
    }
    let floor = CROSSING_FLOOR * amax;
    let mut ups = Vec::new();
    let mut peaks = Vec::new();
    let mut peak = 0.0f64;
    for w in record.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        peak = peak.max(b);
        if a < 0.0 && b >= 0.0 {
            ups.push(t0 + (t1 - t0) * (-a) / (b - a));
        }
        if a >= 0.0 && b < 0.0 {
            if peak < floor {
                break;
            }
            peaks.push(peak);
            peak = 0.0;
        }
    }
    // up-crossings after the first positive peak still above the floor
    if ups.len() < 3 {
        return None;
    }
    let n = ups.len().min(peaks.len() + 1).max(3).min(ups.len());
    let f = (n - 1) as f64 / (ups[n - 1] - ups[0]);
    let damping = if peaks.len() >= 2 {
        let k = peaks.len() - 1;
        let delta = (peaks[0] / peaks[k]).ln() / k as f64;
        delta / (4.0 * std::f64::consts::PI * std::f64::consts::PI + delta * delta).sqrt()
    } else {
        f64::NAN
    };
    Some(Component {
        f_hz: f,
        damping,
        amplitude: amax,
    })
}

/// The record less its running mean over one period `1/f_hz` (centred; the ends, where the
/// window does not fit, are dropped): a slower mode or a drift superposed on the ringing
/// shifts its zero crossings, while the mean over a whole period of the ringing itself is
/// nearly zero (a moving-average high-pass, e.g. Smith, *The Scientist and Engineer's Guide
/// to Digital Signal Processing*, ch. 15).
pub fn detrended(record: &[(f64, f64)], f_hz: f64) -> Vec<(f64, f64)> {
    if record.len() < 3 || f_hz <= 0.0 {
        return record.to_vec();
    }
    let dt = (record[record.len() - 1].0 - record[0].0) / (record.len() - 1) as f64;
    let w = ((1.0 / (f_hz * dt)).round() as usize).max(1);
    if w >= record.len() {
        return record.to_vec();
    }
    let mut sum: f64 = record[..w].iter().map(|r| r.1).sum();
    let mut out = Vec::with_capacity(record.len() - w);
    for i in 0..record.len() - w {
        // the window [i, i + w) has its centre at i + w/2
        let c = i + w / 2;
        out.push((record[c].0, record[c].1 - sum / w as f64));
        sum += record[i + w].1 - record[i].1;
    }
    out
}

/// The dominant ringing of `record`: [`crossings`] of the record, then of the record
/// [`detrended`] over the period found (one refinement).
pub fn dominant(record: &[(f64, f64)]) -> Option<Component> {
    let first = crossings(record)?;
    let refined = crossings(&detrended(record, first.f_hz))?;
    // the damping from the decrement of the record itself (the running mean lowers the peaks
    // unevenly as they decay)
    Some(Component {
        f_hz: refined.f_hz,
        ..first
    })
}

/// Relative singular value below which a component is taken as noise [-].
pub const SV_THRESHOLD: f64 = 1e-6;

/// The damped sinusoids of `y` (sampled every `dt` [s]), at most `max_components`, largest
/// amplitude first; conjugate pairs reported once.
pub fn matrix_pencil(y: &[f64], dt: f64, max_components: usize) -> Vec<Component> {
    let n = y.len();
    if n < 8 {
        return Vec::new();
    }
    let l = n / 3;
    let rows = n - l;
    let hk = DMatrix::from_fn(rows, l + 1, |i, j| y[i + j]);
    let svd = hk.svd(false, true);
    let Some(vt) = svd.v_t else {
        return Vec::new();
    };
    let s = &svd.singular_values;
    // singular values come sorted in decreasing order from nalgebra's SVD only after sorting
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let s0 = s[order[0]];
    let m = order
        .iter()
        .take(max_components)
        .filter(|&&k| s[k] > SV_THRESHOLD * s0)
        .count();
    if m == 0 {
        return Vec::new();
    }
    // V (L+1) × M of the dominant right singular vectors
    let v = DMatrix::from_fn(l + 1, m, |i, j| vt[(order[j], i)]);
    let v1 = v.rows(0, l).into_owned();
    let v2 = v.rows(1, l).into_owned();
    let Ok(p) = v1.clone().pseudo_inverse(1e-14) else {
        return Vec::new();
    };
    let zs = eig::eigenvalues(&(p * v2));
    // residues by least squares: y_k = Σ R_i z_i^k
    let zc: Vec<C64> = zs.clone();
    let a = DMatrix::from_fn(n, m, |k, i| zc[i].powu(k as u32));
    let b = DVector::from_fn(n, |k, _| C64::new(y[k], 0.0));
    let ah = a.adjoint();
    let r = (&ah * &a)
        .lu()
        .solve(&(&ah * &b))
        .unwrap_or_else(|| DVector::from_element(m, C64::new(0.0, 0.0)));
    let mut out: Vec<Component> = zc
        .iter()
        .zip(r.iter())
        .filter(|(z, _)| z.im >= 0.0 && z.norm() > 0.0)
        .map(|(z, r)| {
            let s = z.ln() / dt;
            let w = s.norm();
            let pair = if z.im > 1e-12 { 2.0 } else { 1.0 };
            Component {
                f_hz: s.im.abs() / std::f64::consts::TAU,
                damping: if w > 0.0 { -s.re / w } else { 0.0 },
                amplitude: pair * r.norm(),
            }
        })
        .collect();
    out.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    out
}

/// What a ringing test records.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Probe {
    /// Pressure of the luffing cylinders' cap node [Pa] (oil column).
    CapPressure,
    /// Telescoping stroke [m] (rope mode).
    Stroke,
    /// Hook position in G along x [m] (pendulum across the boom at 90° slew).
    HookX,
    /// Hook position in G along y [m].
    HookY,
}

/// A step-response test: which acceleration, what to record, how long.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepTest {
    /// Name.
    pub name: String,
    /// Degree of freedom of the acceleration step (0 surge … 5 yaw).
    pub dof: usize,
    /// Acceleration [m/s² or rad/s²].
    pub acceleration: f64,
    /// Recorded quantity.
    pub probe: Probe,
    /// Time skipped after the step before the analysis [s].
    pub skip: f64,
    /// Length of the analysed record [s].
    pub window: f64,
    /// Sampling interval of the analysed record [s] (a multiple of the step).
    pub sample: f64,
}

/// The standard step tests for the oil column (heave 0.1 m/s², cap pressure), the rope mode
/// (0.05 m/s² along the boom at slew ψ: surge cos ψ + sway sin ψ, here the dominant one, the
/// stroke) and the hook pendulum (0.05 m/s² across the boom, the hook position).
pub fn standard_tests(m: &Model, d: &Data) -> Vec<StepTest> {
    let psi = d.x[gw_core::model::sx::PSI];
    // along the boom in vessel axes: (cos ψ, sin ψ); across: (−sin ψ, cos ψ)
    let (along, across) = if psi.sin().abs() > psi.cos().abs() {
        (1, 0)
    } else {
        (0, 1)
    };
    let mut out = vec![
        StepTest {
            name: "oil column".into(),
            dof: 2,
            acceleration: 0.1,
            probe: Probe::CapPressure,
            skip: 0.1,
            window: 4.0,
            sample: 0.005,
        },
        StepTest {
            name: "rope mode".into(),
            dof: along,
            acceleration: 0.05,
            probe: Probe::Stroke,
            skip: 0.05,
            window: 1.5,
            sample: 0.002,
        },
    ];
    if m.hook.is_some() {
        out.push(StepTest {
            name: "hook pendulum".into(),
            dof: across,
            acceleration: 0.05,
            probe: if across == 0 {
                Probe::HookX
            } else {
                Probe::HookY
            },
            skip: 1.0,
            window: 30.0,
            sample: 0.05,
        });
    }
    out
}

/// The result of a step test.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepResult {
    /// The test.
    pub test: StepTest,
    /// Components found by the matrix pencil, largest first.
    pub components: Vec<Component>,
    /// The dominant ringing from the zero crossings ([`crossings`]).
    pub dominant: Option<Component>,
    /// The analysed record (time from the step [s], value − its last value).
    pub record: Vec<(f64, f64)>,
}

/// Relative band about the expected frequency in which a measured ringing counts [-].
pub const MATCH_BAND: f64 = 0.1;

impl StepResult {
    /// The ringing measured near the expected damped frequency `f_d` [Hz]: the zero-crossing
    /// estimate when the record's dominant ringing lies within [`MATCH_BAND`] of it (robust
    /// when the friction makes the decay amplitude-dependent, which the pencil then spreads
    /// over several nearby components), else the pencil's component nearest to it with at
    /// least 10 % of the largest oscillating amplitude (when a slower mode superposed on the
    /// ringing keeps the record from crossing zero), if within the band.
    pub fn measured(&self, f_d: f64) -> Option<&Component> {
        let within = |c: &&Component| (c.f_hz / f_d - 1.0).abs() <= MATCH_BAND;
        self.dominant
            .as_ref()
            .filter(within)
            .or_else(|| self.nearest(f_d, 0.1).filter(within))
    }

    /// The component closest in frequency to `f_hz` with at least `min_share` of the largest
    /// amplitude (oscillating components only).
    pub fn nearest(&self, f_hz: f64, min_share: f64) -> Option<&Component> {
        let amax = self
            .components
            .iter()
            .filter(|c| c.f_hz > 0.0)
            .map(|c| c.amplitude)
            .fold(0.0, f64::max);
        self.components
            .iter()
            .filter(|c| c.f_hz > 0.0 && c.amplitude >= min_share * amax)
            .min_by(|a, b| (a.f_hz - f_hz).abs().total_cmp(&(b.f_hz - f_hz).abs()))
    }
}

/// Largest number of components fitted to a record.
pub const MAX_COMPONENTS: usize = 12;

/// Runs a step test from the state `d` of model `m` (AMC off, vessel still; the model is run
/// offshore so that the vessel's acceleration loads the gangway).
pub fn run(m: &Model, d: &Data, test: &StepTest) -> gw_core::Result<StepResult> {
    let mut m = m.clone();
    m.mode = Mode::Offshore;
    m.excitation = Excitation::Still;
    m.plc.amc_enabled = false;
    let mut d = d.clone();
    d.ext.set_points = Some(gw_core::control::SetPoints::default());
    let dt = m.opt.dt;
    let t0 = d.time;
    let every = ((test.sample / dt).round() as u64).max(1);
    let n_skip = (test.skip / dt).round() as u64;
    let n_win = (test.window / dt).round() as u64;
    let cap = m.luffing().node_state[m.roles.cap];
    let k_hook = m.hook_state;
    let mut rec = Vec::new();
    for k in 0..(n_skip + n_win) {
        // the acceleration step from t0: position and rate follow exactly (constant a)
        let tau = d.time - t0;
        let mut pose = Pose::default();
        pose.eta_dd[test.dof] = test.acceleration;
        pose.eta_d[test.dof] = test.acceleration * tau;
        pose.eta[test.dof] = 0.5 * test.acceleration * tau * tau;
        d.ext.motion = Some(MotionInput { t0: d.time, pose });
        gw_core::step(&m, &mut d)?;
        if k + 1 >= n_skip && (k + 1 - n_skip).is_multiple_of(every) {
            let v = match test.probe {
                Probe::CapPressure => cap.map_or(0.0, |i| d.x[i]),
                Probe::Stroke => d.x[gw_core::model::sx::S],
                Probe::HookX => d.x[k_hook],
                Probe::HookY => d.x[k_hook + 1],
            };
            rec.push((d.time - t0, v));
        }
    }
    // the hook moves with the vessel: record it relative to the vessel's displacement
    if matches!(test.probe, Probe::HookX | Probe::HookY) {
        let axis = if test.probe == Probe::HookX { 0 } else { 1 };
        if axis == test.dof {
            for (t, v) in rec.iter_mut() {
                *v -= 0.5 * test.acceleration * *t * *t;
            }
        }
    }
    let last = rec.last().map_or(0.0, |r| r.1);
    for r in rec.iter_mut() {
        r.1 -= last;
    }
    let y: Vec<f64> = rec.iter().map(|r| r.1).collect();
    let components = matrix_pencil(&y, every as f64 * dt, MAX_COMPONENTS);
    Ok(StepResult {
        test: test.clone(),
        components,
        dominant: dominant(&rec),
        record: rec,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two damped sinusoids and a constant are recovered to 1e-6.
    #[test]
    fn pencil_recovers_damped_sines() {
        let dt = 0.01;
        let y: Vec<f64> = (0..600)
            .map(|k| {
                let t = k as f64 * dt;
                let w1 = std::f64::consts::TAU * 2.4;
                let w2 = std::f64::consts::TAU * 5.3;
                3.0 * (-0.1 * w1 * t).exp() * (w1 * (1.0f64 - 0.01).sqrt() * t).cos()
                    + 1.0 * (-0.2 * w2 * t).exp() * (w2 * (1.0f64 - 0.04).sqrt() * t + 0.3).sin()
                    + 0.5
            })
            .collect();
        let c = matrix_pencil(&y, dt, 8);
        let f1 = 2.4 * (1.0f64 - 0.01).sqrt();
        let a = c
            .iter()
            .find(|c| (c.f_hz - f1).abs() < 1e-3)
            .expect("2.4 Hz");
        assert!(
            (a.damping - 0.1).abs() < 1e-6 && (a.amplitude - 3.0).abs() < 1e-6,
            "{a:?}"
        );
        let f2 = 5.3 * (1.0f64 - 0.04).sqrt();
        let b = c
            .iter()
            .find(|c| (c.f_hz - f2).abs() < 1e-3)
            .expect("5.3 Hz");
        assert!((b.damping - 0.2).abs() < 1e-6, "{b:?}");
    }

    /// The crossings of a damped sinusoid give its damped frequency and damping ratio.
    #[test]
    fn crossings_of_a_damped_sine() {
        let (f, z) = (2.35, 0.09);
        let w = std::f64::consts::TAU * f;
        let wd = w * (1.0f64 - z * z).sqrt();
        let rec: Vec<(f64, f64)> = (0..4000)
            .map(|k| {
                let t = k as f64 * 0.001;
                (t, (-z * w * t).exp() * (wd * t).sin())
            })
            .collect();
        let c = crossings(&rec).unwrap();
        assert!((c.f_hz - wd / std::f64::consts::TAU).abs() < 1e-4, "{c:?}");
        assert!((c.damping - z).abs() < 2e-3, "{c:?}");
    }

    /// A slow drift on a damped sinusoid biases the zero crossings; the detrended estimate
    /// recovers the damped frequency.
    #[test]
    fn dominant_removes_a_slow_drift() {
        let (f, z) = (1.35, 0.09);
        let w = std::f64::consts::TAU * f;
        let wd = w * (1.0f64 - z * z).sqrt();
        let rec: Vec<(f64, f64)> = (0..4000)
            .map(|k| {
                let t = k as f64 * 0.001;
                let drift = 0.3 * ((std::f64::consts::TAU * 0.06 * t).cos() - 1.0);
                (t, (-z * w * t).exp() * (wd * t).sin() + drift)
            })
            .collect();
        let fd = wd / std::f64::consts::TAU;
        let plain = crossings(&rec).unwrap();
        let c = dominant(&rec).unwrap();
        assert!(
            (plain.f_hz / fd - 1.0).abs() > 0.03,
            "the drift biases: {plain:?}"
        );
        assert!((c.f_hz / fd - 1.0).abs() < 0.01, "{c:?} vs {fd}");
    }
}
