//! Fixed-step implicit integrator: BDF2 (second order, L-stable) started by backward Euler,
//! solved by a modified Newton iteration with a reused finite-difference Jacobian.
//!
//! Why this method (benchmark and convergence study in `docs/integration.md`): the plant is
//! stiff (small hydraulic volumes behind large orifices: eigenvalues of 10⁴-10⁵ s⁻¹ next to the
//! 0.1-5 Hz mechanics), the PLC needs a fixed step that divides its scan, and the later
//! real-time loop needs a bounded cost per step. BDF2 needs one nonlinear solve per step; its
//! L-stability damps the parasitic fast poles instead of ringing.
//!
//! Newton: `G(y) = y − Σ α_i x_{n−i} − γh·f(t_{n+1}, y) = 0` with iteration matrix
//! `I − γh·J`. The Jacobian is refreshed only when an iteration fails to contract, so most
//! steps cost 1-3 right-hand-side evaluations and back-substitutions. A step whose Newton
//! iteration fails even with a fresh Jacobian is redone as four backward-Euler sub-steps; if that
//! fails too the step reports which state did not converge. Everything (history, Jacobian and
//! its factors) lives in [`SolverState`], so a restored snapshot continues bit-identically.

use nalgebra::{DMatrix, DVector};

/// The right-hand side `f(t, x, dx)` the integrator calls.
pub type Rhs<'a> = dyn FnMut(f64, &[f64], &mut [f64]) + 'a;

/// Newton iteration settings.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NewtonOptions {
    /// Iterations per attempt.
    pub max_iter: u32,
    /// Relative tolerance on the Newton update [-].
    pub rtol: f64,
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveFailure {
    /// Index of the state with the largest weighted Newton update.
    pub state: usize,
    /// Weighted norm of the last update.
    pub residual: f64,
    /// Whether a state became non-finite.
    pub non_finite: bool,
}

/// Counters of the integrator's work.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolverStats {
    /// Steps taken.
    pub steps: u64,
    /// Right-hand-side evaluations (Jacobian columns included).
    pub rhs_evals: u64,
    /// Newton iterations.
    pub newton_iters: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// Steps redone with backward-Euler sub-steps.
    pub fallbacks: u64,
}

/// Integrator memory.
#[derive(Clone, Debug)]
pub struct SolverState {
    /// x_{n−1}, valid when `have_prev`.
    pub x_prev: Vec<f64>,

    /// Whether the BDF2 history is valid (else the next step is backward Euler).
    pub have_prev: bool,
    /// The held inputs changed since the last step: rebuild the history before stepping.
    pub inputs_changed: bool,
    jac: DMatrix<f64>,
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    lu_gamma_h: f64,
    jac_fresh: bool,
    /// Work counters.
    pub stats: SolverStats,
    f0: Vec<f64>,
    f1: Vec<f64>,
    y: Vec<f64>,
    ynew: Vec<f64>,
    y0: Vec<f64>,
    rhs: DVector<f64>,
}

impl SolverState {
    /// A state for `n` unknowns.
    pub fn new(n: usize) -> Self {
        Self {
            x_prev: vec![0.0; n],
            have_prev: false,
            inputs_changed: false,
            jac: DMatrix::zeros(n, n),
            lu: None,
            lu_gamma_h: 0.0,
            jac_fresh: false,
            stats: SolverStats::default(),
            f0: vec![0.0; n],
            f1: vec![0.0; n],
            y: vec![0.0; n],
            ynew: vec![0.0; n],
            y0: vec![0.0; n],
            rhs: DVector::zeros(n),
        }
    }

    /// Forgets the history and the Jacobian (after an external change of the state).
    pub fn reset(&mut self) {
        self.have_prev = false;
        self.lu = None;
    }
}

fn wrms(d: &[f64], y: &[f64], atol: &[f64], rtol: f64) -> (f64, usize) {
    let mut s = 0.0;
    let mut worst = (0.0, 0);
    for i in 0..d.len() {
        let w = d[i] / (atol[i] + rtol * y[i].abs());
        let w2 = w * w;
        s += w2;
        if w2 > worst.0 {
            worst = (w2, i);
        }
    }
    ((s / d.len() as f64).sqrt(), worst.1)
}

/// One implicit solve `y − c − γh·f(t1, y) = 0` starting from `y` (predictor in place).
///
/// First a modified Newton iteration with the stored factorisation; if it does not contract,
/// a full Newton iteration (Jacobian at every iterate) with a backtracking line search on the
/// residual, which handles the strongly nonlinear opening of check valves and compensators.
#[allow(clippy::too_many_arguments)]
fn newton(
    f: &mut Rhs,
    t1: f64,
    gh: f64,
    c: &[f64],
    st: &mut SolverState,
    y: &mut [f64],
    atol: &[f64],
    opt: &NewtonOptions,
) -> Result<(), SolveFailure> {
    let mut y0 = std::mem::take(&mut st.y0);
    y0.clear();
    y0.extend_from_slice(y);
    let r = newton_from(f, t1, gh, c, st, y, &y0, atol, opt);
    st.y0 = y0;
    r
}

#[allow(clippy::too_many_arguments)]
fn newton_from(
    f: &mut Rhs,
    t1: f64,
    gh: f64,
    c: &[f64],
    st: &mut SolverState,
    y: &mut [f64],
    y0: &[f64],
    atol: &[f64],
    opt: &NewtonOptions,
) -> Result<(), SolveFailure> {
    let n = y.len();
    // 1: modified Newton with the stored iteration matrix
    if st.lu.is_none() || st.lu_gamma_h != gh {
        if !st.jac_fresh || st.lu.is_none() {
            jacobian(f, t1, y, st, atol);
        }
        factor(st, gh);
    }
    let mut prev = f64::INFINITY;
    let mut last = SolveFailure {
        state: 0,
        residual: f64::INFINITY,
        non_finite: false,
    };
    for _ in 0..opt.max_iter {
        residual(f, t1, gh, c, y, st);
        let lu = st.lu.as_ref().expect("factorised above");
        if !lu.solve_mut(&mut st.rhs) {
            break;
        }
        let mut finite = true;
        for (yi, di) in y.iter_mut().zip(st.rhs.iter()) {
            *yi += di;
            finite &= yi.is_finite();
        }
        let (norm, worst) = wrms(st.rhs.as_slice(), y, atol, opt.rtol);
        last = SolveFailure {
            state: worst,
            residual: norm,
            non_finite: !finite,
        };
        if !finite {
            break;
        }
        if norm <= 1.0 {
            st.jac_fresh = false;
            return Ok(());
        }
        if norm > 0.9 * prev {
            break;
        }
        prev = norm;
    }
    // 2: full Newton with line search from the predictor
    y.copy_from_slice(y0);
    for _ in 0..3 * opt.max_iter {
        jacobian(f, t1, y, st, atol);
        factor(st, gh);
        residual(f, t1, gh, c, y, st);
        let g0 = wrms(st.rhs.as_slice(), y, atol, opt.rtol).0;
        let g_start: Vec<f64> = st.rhs.iter().copied().collect();
        let lu = st.lu.as_ref().expect("factorised above");
        let mut delta = st.rhs.clone();
        if !lu.solve_mut(&mut delta) {
            break;
        }
        let (dnorm, worst) = wrms(delta.as_slice(), y, atol, opt.rtol);
        let base: Vec<f64> = y.to_vec();
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..8 {
            for i in 0..n {
                y[i] = base[i] + lambda * delta[i];
            }
            if y.iter().all(|v| v.is_finite()) {
                residual(f, t1, gh, c, y, st);
                let g1 = wrms(st.rhs.as_slice(), y, atol, opt.rtol).0;
                if g1 < g0 || g1 <= 1e-3 {
                    accepted = true;
                    break;
                }
            }
            lambda *= 0.5;
        }
        let _ = g_start;
        last = SolveFailure {
            state: worst,
            residual: dnorm,
            non_finite: !accepted,
        };
        if !accepted {
            y.copy_from_slice(&base);
            break;
        }
        if dnorm * lambda <= 1.0 {
            st.jac_fresh = false;
            return Ok(());
        }
    }
    Err(last)
}

/// Fills `st.rhs` with −G(y) = −(y − c − γh·f(t1, y)).
fn residual(f: &mut Rhs, t1: f64, gh: f64, c: &[f64], y: &[f64], st: &mut SolverState) {
    f(t1, y, &mut st.f1);
    st.stats.rhs_evals += 1;
    st.stats.newton_iters += 1;
    for i in 0..y.len() {
        st.rhs[i] = -(y[i] - c[i] - gh * st.f1[i]);
    }
}

fn factor(st: &mut SolverState, gh: f64) {
    let n = st.jac.nrows();
    let mut a = -st.jac.clone() * gh;
    for i in 0..n {
        a[(i, i)] += 1.0;
    }
    st.lu = Some(a.lu());
    st.lu_gamma_h = gh;
}

fn jacobian(f: &mut Rhs, t: f64, y: &mut [f64], st: &mut SolverState, atol: &[f64]) {
    let n = y.len();
    f(t, y, &mut st.f0);
    for j in 0..n {
        let yj = y[j];
        let h = 1.5e-8 * yj.abs().max(1e3 * atol[j]);
        y[j] = yj + h;
        let h = y[j] - yj;
        f(t, y, &mut st.f1);
        y[j] = yj;
        for i in 0..n {
            st.jac[(i, j)] = (st.f1[i] - st.f0[i]) / h;
        }
    }
    st.stats.rhs_evals += n as u64 + 1;
    st.stats.jacobians += 1;
    st.jac_fresh = true;
}

/// Advances `x` from `t` to `t + h` (one BDF2 step, or backward Euler without history).
pub fn step(
    f: &mut Rhs,
    t: f64,
    h: f64,
    x: &mut [f64],
    st: &mut SolverState,
    atol: &[f64],
    opt: &NewtonOptions,
) -> Result<(), SolveFailure> {
    let n = x.len();
    let t1 = t + h;
    let mut c = std::mem::take(&mut st.y);
    c.resize(n, 0.0);
    let mut y = std::mem::take(&mut st.ynew);
    y.clear();
    y.extend_from_slice(x);
    if st.have_prev && st.inputs_changed {
        // The right-hand side jumped at t (a new PLC output). The old history would make the
        // step first-order accurate; replace x_{n−1} by the backward extrapolation with the new
        // slope, x_{n−1} = x_n − h·f(t, x_n), which turns this one step into the θ-method with
        // θ = 2/3 (second-order local error, same iteration matrix, A-stable): the global error
        // stays second order (docs/integration.md).
        f(t, x, &mut st.f0);
        st.stats.rhs_evals += 1;
        for ((p, xi), fi) in st.x_prev.iter_mut().zip(x.iter()).zip(&st.f0) {
            *p = xi - h * fi;
        }
    }
    st.inputs_changed = false;
    let (gh, res) = if st.have_prev {
        for i in 0..n {
            c[i] = (4.0 * x[i] - st.x_prev[i]) / 3.0;
            // predictor: linear extrapolation (a quadratic one overshoots at valve openings)
            y[i] = 2.0 * x[i] - st.x_prev[i];
        }
        let gh = 2.0 / 3.0 * h;
        (gh, newton(f, t1, gh, &c, st, &mut y, atol, opt))
    } else {
        c.copy_from_slice(x);
        (h, newton(f, t1, h, &c, st, &mut y, atol, opt))
    };
    let _ = gh;
    let result = match res {
        Ok(()) => {
            st.x_prev.copy_from_slice(x);
            x.copy_from_slice(&y);
            st.have_prev = true;
            Ok(())
        }
        Err(_) => {
            // fallback: four backward-Euler sub-steps
            st.stats.fallbacks += 1;
            let hs = h / 4.0;
            let mut ys = x.to_vec();
            let mut out = Ok(());
            for k in 0..4 {
                c.copy_from_slice(&ys);
                st.lu = None;
                let ts = t + hs * (k + 1) as f64;
                if let Err(e) = newton(f, ts, hs, &c, st, &mut ys, atol, opt) {
                    out = Err(e);
                    break;
                }
            }
            if out.is_ok() {
                st.x_prev.copy_from_slice(x);
                x.copy_from_slice(&ys);
                st.have_prev = false;
                st.lu = None;
            }
            out
        }
    };
    st.y = c;
    st.ynew = y;
    st.stats.steps += 1;
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> NewtonOptions {
        NewtonOptions {
            max_iter: 5,
            rtol: 1e-9,
        }
    }

    #[test]
    fn second_order_convergence_on_oscillator() {
        // ẍ = −x, x(0)=1: error at t=2 should drop ≈4× when h halves
        let run = |h: f64| {
            let mut x = vec![1.0, 0.0];
            let mut st = SolverState::new(2);
            let mut f = |_t: f64, y: &[f64], d: &mut [f64]| {
                d[0] = y[1];
                d[1] = -y[0];
            };
            let n = (2.0 / h).round() as usize;
            for i in 0..n {
                step(
                    &mut f,
                    i as f64 * h,
                    h,
                    &mut x,
                    &mut st,
                    &[1e-12, 1e-12],
                    &opts(),
                )
                .unwrap();
            }
            (x[0] - 2.0f64.cos()).abs()
        };
        let e1 = run(0.01);
        let e2 = run(0.005);
        let order = (e1 / e2).log2();
        assert!(order > 1.8 && order < 2.3, "order {order}");
    }

    #[test]
    fn stiff_decay_is_damped_not_ringing() {
        // ẏ = −1e6·(y − cos t): L-stable methods follow cos t without oscillation at h = 1 ms
        let mut x = vec![0.0];
        let mut st = SolverState::new(1);
        let mut f = |t: f64, y: &[f64], d: &mut [f64]| d[0] = -1e6 * (y[0] - t.cos());
        let h = 1e-3;
        for i in 0..1000 {
            step(&mut f, i as f64 * h, h, &mut x, &mut st, &[1e-9], &opts()).unwrap();
        }
        assert!((x[0] - 1.0f64.cos()).abs() < 1e-5);
    }
}
