//! Linearisation of the PLC's scan map (`gw_core::control::scan`, thesis ch. 7,
//! `docs/model.md` §Control) about an operating point, by central differences:
//!
//! ```text
//! ξ_{k+1} = A_c ξ_k + B_y y_k + B_m m_k
//! v_k     = C_c ξ_k + D_y y_k + D_m m_k
//! ```
//!
//! with the PID memories ξ (per axis luffing, telescoping, slewing: filtered error, previous
//! filtered error, filtered derivative, integral; `control/pid.rs`), the encoders y (luffing
//! angle, drum stroke, slew angle), the MRU signals m (η and η̇ of the motion reference
//! point) and the computed set points v (luffing, telescoping, slewing). The map is the
//! scan itself: tip estimate, walkway rotation, feed-forward with its scaling, PID with its
//! input filter, inverse valve table, working envelope; the operating point has the reference
//! locked at the tip there (zero error), every PID primed, the supervisor normal and its
//! automatic responses set to `warn` (a linearisation is about compensating, not stopping).

use gw_core::control::{self, PlcInputs, PlcState};
use gw_core::model::{sx, Model};
use gw_core::motion::Pose;
use gw_core::Data;
use nalgebra::DMatrix;

/// Number of PID memories per axis (filtered, previous, derivative, integral).
pub const PID_STATES: usize = 4;
/// Number of controller memories.
pub const NC: usize = 3 * PID_STATES;
/// Difference step of the scan map's inputs and memories [m, rad, m/s, rad/s].
pub const STEP: f64 = 1e-7;

/// The linearised scan map (SI; set points in fractions of full scale).
#[derive(Clone, Debug)]
pub struct ControllerLinear {
    /// ∂ξ'/∂ξ (12 × 12).
    pub a: DMatrix<f64>,
    /// ∂ξ'/∂y (12 × 3).
    pub b_y: DMatrix<f64>,
    /// ∂ξ'/∂m (12 × 12): η (6) then η̇ (6).
    pub b_m: DMatrix<f64>,
    /// ∂v/∂ξ (3 × 12).
    pub c: DMatrix<f64>,
    /// ∂v/∂y (3 × 3).
    pub d_y: DMatrix<f64>,
    /// ∂v/∂m (3 × 12).
    pub d_m: DMatrix<f64>,
    /// Set points at the operating point.
    pub v0: [f64; 3],
    /// Whether the controller compensates (AMC enabled; otherwise every matrix is zero).
    pub active: bool,
    /// Names of the memories.
    pub names: Vec<String>,
}

/// Names of the controller memories.
pub fn memory_names() -> Vec<String> {
    let mut out = Vec::with_capacity(NC);
    for axis in ["luffing", "telescoping", "slewing"] {
        for what in [
            "filtered error",
            "previous filtered error",
            "error derivative",
            "error integral",
        ] {
            out.push(format!("PLC {axis} {what}"));
        }
    }
    out
}

/// The operating point of the scan: PLC parameters (responses `warn`), its memory with the
/// reference locked at the tip of `d` (vessel in its mean position) and primed PIDs, and its
/// inputs.
pub struct ScanPoint {
    /// PLC parameters used.
    pub params: control::PlcParams,
    /// Memory at the operating point.
    pub state: PlcState,
    /// Inputs at the operating point.
    pub inputs: PlcInputs,
}

/// The scan's operating point for the plant state of `d`.
pub fn scan_point(m: &Model, d: &Data) -> ScanPoint {
    let mut params = m.plc.clone();
    params.supervisor.responses = Default::default();
    let t = d.time.max(params.amc_on_time);
    let inputs = PlcInputs {
        t,
        mru: Pose::default(),
        luff: d.x[sx::THETA],
        tls: d.x[sx::U] + d.tls_encoder_offset,
        slew: d.x[sx::PSI],
        supply_pressure: f64::INFINITY,
        mru_valid: true,
        tip_acceleration: [0.0; 3],
    };
    let mut state = PlcState {
        last_out: d.applied,
        ..Default::default()
    };
    // one scan locks the reference at the present tip (error zero there)
    control::scan(
        &params,
        &m.mech,
        &m.installation,
        &inputs,
        &mut state,
        m.scan_time(),
    );
    for p in state.pid.iter_mut() {
        *p = control::PidState {
            primed: true,
            ..Default::default()
        };
    }
    state.last_out = d.applied;
    state.last_sat = [0.0; 3];
    ScanPoint {
        params,
        state,
        inputs,
    }
}

fn pack(st: &PlcState) -> [f64; NC] {
    let mut v = [0.0; NC];
    for (a, p) in st.pid.iter().enumerate() {
        v[a * PID_STATES] = p.filtered;
        v[a * PID_STATES + 1] = p.prev;
        v[a * PID_STATES + 2] = p.deriv;
        v[a * PID_STATES + 3] = p.integral;
    }
    v
}

fn unpack(st: &mut PlcState, v: &[f64; NC]) {
    for (a, p) in st.pid.iter_mut().enumerate() {
        p.filtered = v[a * PID_STATES];
        p.prev = v[a * PID_STATES + 1];
        p.deriv = v[a * PID_STATES + 2];
        p.integral = v[a * PID_STATES + 3];
    }
}

/// One scan from memory `xi`, encoders `y` and MRU signals `mru` (η, η̇) about `sp`: the new
/// memory and the set points.
pub fn scan_map(
    m: &Model,
    sp: &ScanPoint,
    xi: &[f64; NC],
    y: [f64; 3],
    mru: &[f64; 12],
) -> ([f64; NC], [f64; 3]) {
    let mut st = sp.state.clone();
    unpack(&mut st, xi);
    let mut inp = sp.inputs;
    inp.luff += y[0];
    inp.tls += y[1];
    inp.slew += y[2];
    inp.mru.eta.copy_from_slice(&mru[..6]);
    inp.mru.eta_d.copy_from_slice(&mru[6..]);
    let out = control::scan(
        &sp.params,
        &m.mech,
        &m.installation,
        &inp,
        &mut st,
        m.scan_time(),
    );
    (pack(&st), [out.luff, out.tls, out.slew])
}

/// Linearises the scan map at the plant state of `d`.
pub fn linearise(m: &Model, d: &Data) -> ControllerLinear {
    let sp = scan_point(m, d);
    let xi0 = pack(&sp.state);
    let (_, v0) = scan_map(m, &sp, &xi0, [0.0; 3], &[0.0; 12]);
    let mut a = DMatrix::zeros(NC, NC);
    let mut c = DMatrix::zeros(3, NC);
    let mut b_y = DMatrix::zeros(NC, 3);
    let mut d_y = DMatrix::zeros(3, 3);
    let mut b_m = DMatrix::zeros(NC, 12);
    let mut d_m = DMatrix::zeros(3, 12);
    let h = STEP;
    let diff = |p: ([f64; NC], [f64; 3]), q: ([f64; NC], [f64; 3])| {
        let dx: Vec<f64> = (0..NC).map(|i| (p.0[i] - q.0[i]) / (2.0 * h)).collect();
        let dv: Vec<f64> = (0..3).map(|i| (p.1[i] - q.1[i]) / (2.0 * h)).collect();
        (dx, dv)
    };
    for j in 0..NC {
        let (mut xp, mut xm) = (xi0, xi0);
        xp[j] += h;
        xm[j] -= h;
        let (dx, dv) = diff(
            scan_map(m, &sp, &xp, [0.0; 3], &[0.0; 12]),
            scan_map(m, &sp, &xm, [0.0; 3], &[0.0; 12]),
        );
        for i in 0..NC {
            a[(i, j)] = dx[i];
        }
        for i in 0..3 {
            c[(i, j)] = dv[i];
        }
    }
    for j in 0..3 {
        let (mut yp, mut ym) = ([0.0; 3], [0.0; 3]);
        yp[j] = h;
        ym[j] = -h;
        let (dx, dv) = diff(
            scan_map(m, &sp, &xi0, yp, &[0.0; 12]),
            scan_map(m, &sp, &xi0, ym, &[0.0; 12]),
        );
        for i in 0..NC {
            b_y[(i, j)] = dx[i];
        }
        for i in 0..3 {
            d_y[(i, j)] = dv[i];
        }
    }
    for j in 0..12 {
        let (mut mp, mut mm) = ([0.0; 12], [0.0; 12]);
        mp[j] = h;
        mm[j] = -h;
        let (dx, dv) = diff(
            scan_map(m, &sp, &xi0, [0.0; 3], &mp),
            scan_map(m, &sp, &xi0, [0.0; 3], &mm),
        );
        for i in 0..NC {
            b_m[(i, j)] = dx[i];
        }
        for i in 0..3 {
            d_m[(i, j)] = dv[i];
        }
    }
    ControllerLinear {
        a,
        b_y,
        b_m,
        c,
        d_y,
        d_m,
        v0,
        active: sp.params.amc_enabled,
        names: memory_names(),
    }
}
