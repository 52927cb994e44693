//! Modes of a linear system: each eigenvalue (one of each complex-conjugate pair) as natural
//! frequency, damped frequency and damping ratio, named by the states that participate in it
//! most (`eig` participation factors, `Model::state_name`).
//!
//! For λ = σ + iω_d: ω_n = |λ|, ζ = −σ/|λ|, f_n = ω_n/2π, f_d = ω_d/2π; a real λ is a
//! first-order mode with time constant −1/λ. A mode of a sampled system with multiplier μ
//! (x_{k+1} = μ x_k) has λ = ln(μ)/T (principal branch).

use crate::eig::{EigenSystem, C64};

/// Least participation share for a state to be named in a mode [-].
pub const NAME_SHARE: f64 = 0.10;
/// Largest number of states named per mode.
pub const NAME_COUNT: usize = 3;

/// One mode.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Eigenvalue, real part [1/s].
    pub re: f64,
    /// Eigenvalue, imaginary part (≥ 0) [rad/s].
    pub im: f64,
    /// Natural frequency |λ|/2π [Hz] (0 for a real eigenvalue).
    pub f_n_hz: f64,
    /// Damped frequency Im λ/2π [Hz].
    pub f_d_hz: f64,
    /// Damping ratio −Re λ/|λ| [-] (1 for a decaying real eigenvalue, −1 growing).
    pub damping: f64,
    /// Time constant −1/Re λ of the envelope [s] (infinite for Re λ = 0; negative if growing).
    pub time_constant_s: f64,
    /// The participating states with their shares, largest first (shares ≥ [`NAME_SHARE`],
    /// at most [`NAME_COUNT`]).
    pub states: Vec<(String, f64)>,
    /// Participation share of every state (model order).
    pub participation: Vec<f64>,
}

impl Mode {
    /// A mode from eigenvalue `l` with participation `p` over states named `names`.
    pub fn new(l: C64, p: &[f64], names: &[String]) -> Mode {
        let w = l.norm();
        let oscillating = l.im.abs() > 1e-9 * w.max(1e-300);
        let mut idx: Vec<usize> = (0..p.len()).collect();
        idx.sort_by(|&a, &b| p[b].total_cmp(&p[a]).then(a.cmp(&b)));
        let states = idx
            .iter()
            .take(NAME_COUNT)
            .filter(|&&k| p[k] >= NAME_SHARE)
            .map(|&k| (names[k].clone(), p[k]))
            .collect();
        Mode {
            re: l.re,
            im: l.im.abs(),
            f_n_hz: if oscillating {
                w / std::f64::consts::TAU
            } else {
                0.0
            },
            f_d_hz: l.im.abs() / std::f64::consts::TAU,
            damping: if w > 0.0 { -l.re / w } else { 0.0 },
            time_constant_s: if l.re != 0.0 {
                -1.0 / l.re
            } else {
                f64::INFINITY
            },
            states,
            participation: p.to_vec(),
        }
    }

    /// The names of the participating states joined (`luffing rate 41 %, …`).
    pub fn label(&self) -> String {
        self.states
            .iter()
            .map(|(n, s)| format!("{n} {:.0} %", 100.0 * s))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Share of the states whose indices are in `set` [-].
    pub fn share(&self, set: &[usize]) -> f64 {
        set.iter().map(|&k| self.participation[k]).sum()
    }
}

/// The modes of a continuous-time eigen-decomposition, one per conjugate pair, sorted by
/// natural frequency (real modes by |λ|), ties by the order of the decomposition.
pub fn continuous(e: &EigenSystem, names: &[String]) -> Vec<Mode> {
    let mut out: Vec<Mode> = e
        .values
        .iter()
        .zip(&e.participation)
        .filter(|(l, _)| l.im >= 0.0)
        .map(|(l, p)| Mode::new(*l, p, names))
        .collect();
    out.sort_by(|a, b| {
        let ka = (a.re * a.re + a.im * a.im).sqrt();
        let kb = (b.re * b.re + b.im * b.im).sqrt();
        ka.total_cmp(&kb)
    });
    out
}

/// Least |μ| of a sampled mode that is listed [-]: below it the mode dies within one period
/// to rounding level (λ < ln(1e-12)/T).
pub const MU_MIN: f64 = 1e-12;

/// The modes of a sampled system with period `t` [s] from the eigen-decomposition of its
/// one-period map: λ = ln(μ)/T; multipliers with |μ| < [`MU_MIN`] are left out (faster than
/// the sampling resolves). Conjugate pairs once (Im μ ≥ 0), sorted as [`continuous`].
pub fn sampled(e: &EigenSystem, names: &[String], t: f64) -> Vec<Mode> {
    let mut out: Vec<Mode> = e
        .values
        .iter()
        .zip(&e.participation)
        .filter(|(mu, _)| mu.im >= 0.0 && mu.norm() >= MU_MIN)
        .map(|(mu, p)| Mode::new(mu.ln() / t, p, names))
        .collect();
    out.sort_by(|a, b| {
        let ka = (a.re * a.re + a.im * a.im).sqrt();
        let kb = (b.re * b.re + b.im * b.im).sqrt();
        ka.total_cmp(&kb)
    });
    out
}
