//! The sampled closed loop: the linearised plant between PLC scans (zero-order hold of the
//! applied set points over one scan period T), the linearised scan map, the PLC's output
//! latency (set points computed at scan k act from scan k + L), the MRU's latency and
//! sample-and-hold, and the vessel motion as a continuous input (`docs/studies.md` §Sampled
//! loop).
//!
//! Over one period, with `Φ = e^{AT}` and `Γ = ∫₀ᵀ e^{Aτ}dτ B` (one matrix exponential of
//! `[[A, B], [0, 0]]·T`, Van Loan 1978),
//!
//! ```text
//! x_{k+1} = Φ x_k + Γ u_k + ∫₀ᵀ e^{A(T−τ)} E(t_k + τ) dτ
//! ```
//!
//! and the controller runs on `y_k = C_y x_k` and the MRU output. For a vessel motion
//! `η_j(t) = e^{iωt}` the loop settles into a periodic steady state whose tip error holds the
//! input frequency and its aliases ω + 2πn/T; the **fundamental** (the Fourier coefficient at
//! ω, which a sine sweep measures) is exact:
//!
//! ```text
//! (zI − M) Z = G(ω),  z = e^{iωT}
//! ε̂ = C_tip X̄ + D_tip e_j,   X̄ = (1/T) ∫₀ᵀ x(t_k + τ) e^{−iω(t_k+τ)} dτ
//!   = (1/T) [ J₀ X + J_Γ U + J_w Ê ]
//! J₀ = (A − iω)⁻¹(Φ e^{−iωT} − I),  J_Γ = (A − iω)⁻¹[Γ e^{−iωT} + B(e^{−iωT} − 1)/(iω)],
//! J_w = (A − iω)⁻¹(J₀ − T·I),  Γ_w = (A − iω)⁻¹(Φ − e^{iωT} I)
//! ```
//!
//! with `Ê = E₀ + iω E₁ − ω² E₂` (the vessel's position, rate and acceleration) and the MRU's
//! effect on the fundamental, `mean_k e^{−iωδ_k}` over the PLC's sampling delays δ_k of the
//! MRU output (latency plus the age of its held sample, periodic in k).
//!
//! The loop transfer of an axis is the return ratio at its applied set point: cut there,
//! inject δ, read what the controller would apply; `L = −(return)/δ` at z = e^{iωT} gives
//! the gain, phase and delay margins of the sampled loop (Nyquist, discrete).

use crate::eig::C64;
use crate::linear::PlantLinear;
use crate::plc::{ControllerLinear, NC};
use nalgebra::{DMatrix, DVector};

/// The sampled loop, in the balanced coordinates of the plant (x = D x̃).
#[derive(Clone, Debug)]
pub struct SampledLoop {
    /// Scan period [s].
    pub period: f64,
    /// Output latency [scans].
    pub latency: usize,
    /// Plant states.
    pub n: usize,
    /// Balancing scales D [units of each state].
    pub scale: DVector<f64>,
    /// Balanced A.
    pub a: DMatrix<f64>,
    /// Balanced B.
    pub b: DMatrix<f64>,
    /// Balanced E₀, E₁, E₂.
    pub e: [DMatrix<f64>; 3],
    /// Balanced C_tip.
    pub c_tip: DMatrix<f64>,
    /// D_tip.
    pub d_tip: DMatrix<f64>,
    /// Balanced encoders.
    pub c_enc: DMatrix<f64>,
    /// Φ = e^{AT}.
    pub phi: DMatrix<f64>,
    /// Γ = ∫₀ᵀ e^{Aτ}dτ B.
    pub gamma: DMatrix<f64>,
    /// The controller.
    pub ctrl: ControllerLinear,
    /// Sampling delays of the MRU output at the scans, one cycle [s] (ideal MRU: [0]).
    pub mru_delays: Vec<f64>,
    /// Names of the loop states (plant, controller memories, latency queue).
    pub names: Vec<String>,
}

/// Sampling delays of the MRU output at the PLC's scans [s]: a scan at step n reads the
/// sample the MRU took at the last multiple of its output interval I (in steps) not after n,
/// delayed by its latency λ: δ = λ + (n mod I)·dt, over the cycle of n = k·S (S the scan in
/// steps) until n mod I repeats.
pub fn mru_delays(m: &gw_core::Model) -> Vec<f64> {
    let Some(p) = &m.mru else {
        return vec![0.0];
    };
    let dt = m.opt.dt;
    let (s, i) = (m.plc.scan_steps as u64, u64::from(p.output_interval.max(1)));
    let mut out = Vec::new();
    let mut k = 0;
    loop {
        let r = (k * s) % i;
        if k > 0 && r == 0 {
            break;
        }
        out.push((p.latency as f64 + r as f64) * dt);
        k += 1;
    }
    out
}

/// Relative size below which an entry of the one-scan map counts as zero in
/// [`SampledLoop::acting_map`] [-] (the central differences of the scan map give exact zeros
/// where it does not depend on a memory; round-off stays far below this).
pub const INERT_TOL: f64 = 1e-13;

fn cplx(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|x| C64::new(x, 0.0))
}

impl SampledLoop {
    /// Builds the loop from the linearised plant and controller of model `m`.
    pub fn new(m: &gw_core::Model, plant: &PlantLinear, ctrl: ControllerLinear) -> SampledLoop {
        let n = plant.a.nrows();
        let (a, d) = crate::eig::balance(&plant.a);
        let dinv = d.map(|v| 1.0 / v);
        let scale_rows = |mat: &DMatrix<f64>| {
            let mut o = mat.clone();
            for i in 0..o.nrows() {
                o.row_mut(i).scale_mut(dinv[i]);
            }
            o
        };
        let scale_cols = |mat: &DMatrix<f64>| {
            let mut o = mat.clone();
            for j in 0..o.ncols() {
                o.column_mut(j).scale_mut(d[j]);
            }
            o
        };
        let b = scale_rows(&plant.b);
        let e = [
            scale_rows(&plant.e[0]),
            scale_rows(&plant.e[1]),
            scale_rows(&plant.e[2]),
        ];
        let c_tip = scale_cols(&plant.c_tip);
        let c_enc = scale_cols(&plant.c_enc);
        let t = m.scan_time();
        let mut aug = DMatrix::zeros(n + 3, n + 3);
        aug.view_mut((0, 0), (n, n)).copy_from(&(&a * t));
        aug.view_mut((0, n), (n, 3)).copy_from(&(&b * t));
        let ex = aug.exp();
        let phi = ex.view((0, 0), (n, n)).into_owned();
        let gamma = ex.view((0, n), (n, 3)).into_owned();
        let latency = m.plc.latency_scans as usize;
        let mut names = plant.names.clone();
        names.extend(ctrl.names.iter().cloned());
        for l in 0..latency {
            for ax in ["luffing", "telescoping", "slewing"] {
                names.push(format!("PLC {ax} set point queued {} scan(s)", l + 1));
            }
        }
        SampledLoop {
            period: t,
            latency,
            n,
            scale: d,
            a,
            b,
            e,
            c_tip,
            d_tip: plant.d_tip.clone(),
            c_enc,
            phi,
            gamma,
            ctrl,
            mru_delays: mru_delays(m),
            names,
        }
    }

    /// Size of the loop state (plant, memories, queue).
    pub fn size(&self) -> usize {
        self.n + NC + 3 * self.latency
    }

    /// The applied set points as a function of the loop state and the MRU input: `u = U Z +
    /// U_m m` (3 × size, 3 × 12).
    fn applied(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let nz = self.size();
        let mut u = DMatrix::zeros(3, nz);
        let mut um = DMatrix::zeros(3, 12);
        if self.latency == 0 {
            let dy = &self.ctrl.d_y * &self.c_enc;
            u.view_mut((0, 0), (3, self.n)).copy_from(&dy);
            u.view_mut((0, self.n), (3, NC)).copy_from(&self.ctrl.c);
            um.copy_from(&self.ctrl.d_m);
        } else {
            let off = self.n + NC + 3 * (self.latency - 1);
            for i in 0..3 {
                u[(i, off + i)] = 1.0;
            }
        }
        (u, um)
    }

    /// The one-scan map Z_{k+1} = M Z_k + G_m m_k + (plant disturbance) with the plant input
    /// of the axes in `cut` replaced by an external input; returns (M, G_m, U, U_m).
    fn map(&self, cut: [bool; 3]) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let (n, nz) = (self.n, self.size());
        let (u, um) = self.applied();
        let mut mask = DMatrix::identity(3, 3);
        for (k, &c) in cut.iter().enumerate() {
            if c {
                mask[(k, k)] = 0.0;
            }
        }
        let gm = &self.gamma * &mask;
        let mut m = DMatrix::zeros(nz, nz);
        let mut g = DMatrix::zeros(nz, 12);
        // plant
        m.view_mut((0, 0), (n, n)).copy_from(&self.phi);
        let pu = &gm * &u;
        let mut top = m.view_mut((0, 0), (n, nz));
        top += &pu;
        g.view_mut((0, 0), (n, 12)).copy_from(&(&gm * &um));
        // controller memories
        let cy = &self.ctrl.b_y * &self.c_enc;
        m.view_mut((n, 0), (NC, n)).copy_from(&cy);
        m.view_mut((n, n), (NC, NC)).copy_from(&self.ctrl.a);
        g.view_mut((n, 0), (NC, 12)).copy_from(&self.ctrl.b_m);
        // latency queue: q1 ← v, q_{l+1} ← q_l
        if self.latency > 0 {
            let q0 = n + NC;
            let dy = &self.ctrl.d_y * &self.c_enc;
            m.view_mut((q0, 0), (3, n)).copy_from(&dy);
            m.view_mut((q0, n), (3, NC)).copy_from(&self.ctrl.c);
            g.view_mut((q0, 0), (3, 12)).copy_from(&self.ctrl.d_m);
            for l in 1..self.latency {
                for i in 0..3 {
                    m[(q0 + 3 * l + i, q0 + 3 * (l - 1) + i)] = 1.0;
                }
            }
        }
        (m, g, u, um)
    }

    /// The closed loop's one-scan map (for its modes).
    pub fn closed_map(&self) -> DMatrix<f64> {
        self.map([false; 3]).0
    }

    /// The states of the one-scan map that act on the loop, and the map restricted to them.
    ///
    /// A state whose column of the map is zero off its diagonal feeds no other state (e.g.
    /// the error integral of an axis with K_i = 0: it accumulates but nothing reads it). Such
    /// a state is removed, and the test repeated on the rest; the map is then block
    /// triangular, so the eigenvalues of the rest are those of the whole map without the
    /// removed diagonal entries (each removed state is its own mode, μ = its diagonal, never
    /// excited in the loop and never seen in its outputs).
    pub fn acting_map(&self) -> (Vec<usize>, DMatrix<f64>) {
        let m = self.closed_map();
        let scale = m.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let tiny = INERT_TOL * scale;
        let mut keep: Vec<usize> = (0..m.nrows()).collect();
        loop {
            let before = keep.len();
            keep = keep
                .iter()
                .copied()
                .filter(|&j| keep.iter().any(|&i| i != j && m[(i, j)].abs() > tiny))
                .collect();
            if keep.len() == before {
                break;
            }
        }
        let sub = DMatrix::from_fn(keep.len(), keep.len(), |a, b| m[(keep[a], keep[b])]);
        (keep, sub)
    }

    /// The MRU's factor on the fundamental at ω [rad/s]: mean_k e^{−iωδ_k}.
    pub fn mru_factor(&self, w: f64) -> C64 {
        let s: C64 = self
            .mru_delays
            .iter()
            .map(|d| C64::from_polar(1.0, -w * d))
            .sum();
        s / self.mru_delays.len() as f64
    }

    /// The interval integrals at ω > 0: (Γ_w, J₀, J_Γ, J_w) (module docs), balanced.
    fn integrals(&self, w: f64) -> (DMatrix<C64>, DMatrix<C64>, DMatrix<C64>, DMatrix<C64>) {
        let n = self.n;
        let t = self.period;
        let jw = C64::new(0.0, w);
        let mut aj = cplx(&self.a);
        for i in 0..n {
            aj[(i, i)] -= jw;
        }
        let lu = aj.lu();
        let phi = cplx(&self.phi);
        let eye = DMatrix::<C64>::identity(n, n);
        let em = C64::from_polar(1.0, -w * t);
        let ep = C64::from_polar(1.0, w * t);
        let solve = |rhs: DMatrix<C64>| {
            lu.solve(&rhs)
                .unwrap_or_else(|| rhs.map(|_| C64::new(f64::NAN, 0.0)))
        };
        let gw = solve(&phi - &eye * ep);
        let j0 = solve(&phi * em - &eye);
        let jg = solve(cplx(&self.gamma) * em + cplx(&self.b) * ((em - 1.0) / jw));
        let jwm = solve(&j0 - &eye * C64::new(t, 0.0));
        (gw, j0, jg, jwm)
    }

    /// Fundamental of the tip error in walkway axes (x, y, z) [m per m or rad of motion] for a
    /// unit vessel motion `e^{iωt}` on degree of freedom `dof` (0 surge … 5 yaw) at frequency
    /// `f` [Hz] > 0.
    pub fn tip_response(&self, dof: usize, f: f64) -> [C64; 3] {
        let w = std::f64::consts::TAU * f;
        let t = self.period;
        let (n, nz) = (self.n, self.size());
        let (m, g, u, um) = self.map([false; 3]);
        let (gw, j0, jg, jw) = self.integrals(w);
        let jwc = C64::new(0.0, w);
        // vessel motion into the plant over the interval, and into the MRU
        let ehat: DVector<C64> = DVector::from_fn(n, |i, _| {
            C64::new(self.e[0][(i, dof)], 0.0) + jwc * self.e[1][(i, dof)]
                - C64::new(w * w * self.e[2][(i, dof)], 0.0)
        });
        let mut mv = DVector::<C64>::zeros(12);
        let mf = self.mru_factor(w);
        mv[dof] = mf;
        mv[6 + dof] = mf * jwc;
        let z = C64::from_polar(1.0, w * t);
        let mut lhs = -cplx(&m);
        for i in 0..nz {
            lhs[(i, i)] += z;
        }
        let mut rhs = cplx(&g) * &mv;
        let base = &gw * &ehat;
        for i in 0..n {
            rhs[i] += base[i];
        }
        let zs = lhs
            .lu()
            .solve(&rhs)
            .unwrap_or_else(|| DVector::from_element(nz, C64::new(f64::NAN, 0.0)));
        let x = zs.rows(0, n).into_owned();
        let uu = cplx(&u) * &zs + cplx(&um) * &mv;
        let xbar = (&j0 * &x + &jg * &uu + &jw * &ehat) / C64::new(t, 0.0);
        let e = cplx(&self.c_tip) * &xbar;
        let mut out = [C64::new(0.0, 0.0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = e[i] + self.d_tip[(i, dof)];
        }
        out
    }

    /// Fundamental of the plant states (original coordinates) for a sampled command
    /// `u_axis,k = e^{iω t_k}` held over each scan, the loop open (no controller): the
    /// actuator's own frequency response.
    pub fn plant_response(&self, axis: usize, f: f64) -> DVector<C64> {
        let w = std::f64::consts::TAU * f;
        let n = self.n;
        let z = C64::from_polar(1.0, w * self.period);
        let mut lhs = -cplx(&self.phi);
        for i in 0..n {
            lhs[(i, i)] += z;
        }
        let g: DVector<C64> = DVector::from_fn(n, |i, _| C64::new(self.gamma[(i, axis)], 0.0));
        let x = lhs
            .lu()
            .solve(&g)
            .unwrap_or_else(|| DVector::from_element(n, C64::new(f64::NAN, 0.0)));
        let (_, j0, jg, _) = self.integrals(w);
        let mut uu = DVector::<C64>::zeros(3);
        uu[axis] = C64::new(1.0, 0.0);
        let xbar = (&j0 * &x + &jg * &uu) / C64::new(self.period, 0.0);
        DVector::from_fn(n, |i, _| xbar[i] * self.scale[i])
    }

    /// Loop transfer L(e^{iωT}) of axis `axis` (0 luffing, 1 telescoping, 2 slewing) at
    /// frequency `f` [Hz], the other axes' loops closed.
    pub fn loop_transfer(&self, axis: usize, f: f64) -> C64 {
        let w = std::f64::consts::TAU * f;
        let nz = self.size();
        let mut cut = [false; 3];
        cut[axis] = true;
        let (m, _, u, _) = self.map(cut);
        let z = C64::from_polar(1.0, w * self.period);
        let mut lhs = -cplx(&m);
        for i in 0..nz {
            lhs[(i, i)] += z;
        }
        let mut rhs = DVector::<C64>::zeros(nz);
        for i in 0..self.n {
            rhs[i] = C64::new(self.gamma[(i, axis)], 0.0);
        }
        let zs = match lhs.lu().solve(&rhs) {
            Some(v) => v,
            None => return C64::new(f64::NAN, f64::NAN),
        };
        let r: C64 = (0..nz).map(|j| zs[j] * u[(axis, j)]).sum();
        -r
    }
}
