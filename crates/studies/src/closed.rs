//! Closed-form estimates of the gangway's characteristic modes, from the model's parameters
//! and the operating point alone (no right-hand side, no eigen-solver of the full plant): the
//! checks of the linearisation (`docs/studies.md` §Closed forms).
//!
//! * **Oil column** (`docs/model.md` §Components): the boom on the two trapped cylinder
//!   chambers, `ω_h² = (β_A A_A²/V_A + β_B A_B²/V_B)/m` with the boom's inertia about the hinge
//!   reduced to the piston, `m = M_θθ/L_c²` (kinetic energy ½M_θθ θ̇² = ½m v_c², v_c = L_c θ̇),
//!   β and V of the cap and rod nodes at their present pressures (chambers and hoses). A hook
//!   load follows the tip vertically (its rope's axial mode, ≈ 11 Hz, is far above) but not
//!   horizontally (its pendulum, ≈ 0.2 Hz, is far below): it adds `m_h (∂z_t/∂θ)²`.
//! * **Rope mode, rigid drum** (`docs/model.md` §Telescoping ropes, thesis §6.4):
//!   `ω² = (k_f + k_r)/M₂`, k = EA/l of each rope at the present stroke, M₂ the telescoping
//!   section with what it carries (a hook load as above: `m_h (∂z_t/∂s)²`).
//! * **Rope mode, drum on its support** (derived in `docs/studies.md`): the telescope (M₂) on
//!   the ropes (k₁ = k_f + k_r, damping 2c between stroke and payout) against the drum (its
//!   reflected inertia m_u) held by the winch motor's trapped oil (valve closed)
//!   `k_m = (k·D)²(β_a/V_a + β_b/V_b)` (k the gear ratio per metre of payout, D the motor
//!   displacement per radian) and, when applied, the brake in parallel (k_b, c_b); the friction of the guides and the drum as
//!   their small-amplitude slopes `F_c/v_s + c_v`. The 2-DOF chain
//!   `M ẍ + C ẋ + K x = 0` has the characteristic quartic `det(Mλ² + Cλ + K) = 0`; its lower
//!   root pair is the rope mode (undamped: `ω² = (b − √(b² − 4ac))/2a`, a = M₂m_u,
//!   b = M₂(k₁ + k₂) + m_u k₁, c = k₁k₂).
//! * **Hook pendulum** (`docs/model.md` §Hook): `ω² = g/l`, l the statically stretched hoist
//!   rope `l₀(1 + m g/EA)`.

use crate::eig::{self, C64};
use gw_core::hydraulics::Element;
use gw_core::mechanics::{BaseMotion, MechWork};
use gw_core::model::{sx, Model};
use gw_core::Data;
use nalgebra::DMatrix;

/// The oil-column estimate and what went into it (SI).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OilColumn {
    /// Natural frequency [Hz].
    pub f_hz: f64,
    /// Hydraulic stiffness at the piston β_A A_A²/V_A + β_B A_B²/V_B [N/m].
    pub stiffness: f64,
    /// Cap side's share β_A A_A²/V_A [N/m].
    pub stiffness_cap: f64,
    /// Equivalent mass at the piston M_θθ/L_c² [kg].
    pub mass: f64,
    /// Cap-side and rod-side volumes (chambers and hoses) [m³].
    pub volumes: [f64; 2],
    /// Effective bulk moduli there [Pa].
    pub bulk_moduli: [f64; 2],
    /// Perpendicular arm L_c [m].
    pub arm: f64,
}

/// The oil column of the luffing cylinders at the state of `d` (evaluated fresh).
pub fn oil_column(m: &Model, d: &Data) -> Option<OilColumn> {
    let Element::Cylinder(cyl) = &m.luffing().elements[m.roles.cylinder] else {
        return None;
    };
    let mut d = d.clone();
    d.eval_aux(m, false);
    let h = d.hydraulics();
    let (va, vb) = (h.vol[cyl.a], h.vol[cyl.b]);
    let (ba, bb) = (h.beta[cyl.a], h.beta[cyl.b]);
    let k = ba * cyl.area_a.powi(2) / va + bb * cyl.area_b.powi(2) / vb;
    let x = &d.x;
    let mut work = MechWork::default();
    let (mm, _) = m.mech.mass_and_forces(
        [x[sx::PSI], x[sx::THETA], x[sx::S]],
        [0.0; 3],
        &BaseMotion::still(m.gravity),
        &mut work,
    );
    let arm = m.mech.geometry.at(x[sx::THETA]).arm;
    let mass = (mm[(1, 1)] + hook_vertical(m, x, 1)) / (arm * arm);
    Some(OilColumn {
        f_hz: (k / mass).sqrt() / std::f64::consts::TAU,
        stiffness: k,
        stiffness_cap: ba * cyl.area_a.powi(2) / va,
        mass,
        volumes: [va, vb],
        bulk_moduli: [ba, bb],
        arm,
    })
}

/// A hook load's share in the inertia of joint `j` (1 luffing, 2 telescoping) at state `x`:
/// `m_h (∂z_t/∂q_j)²` [kg·m² or kg] (module docs; 0 without a hook).
pub fn hook_vertical(m: &Model, x: &[f64], j: usize) -> f64 {
    let Some(hk) = &m.hook else {
        return 0.0;
    };
    let (_, jac) = gw_core::tip::tip_jacobian(m, x[sx::PSI], x[sx::THETA], x[sx::S]);
    hk.mass * jac[j].z * jac[j].z
}

/// Telescoping section's mass with what rides on it [kg] (a hook load: its vertical share at
/// the state `x`).
pub fn telescope_mass_at(m: &Model, x: &[f64]) -> f64 {
    telescope_mass(m) + hook_vertical(m, x, 2)
}

/// Telescoping section's mass with the point masses it carries [kg].
pub fn telescope_mass(m: &Model) -> f64 {
    m.mech.telescope.mass
        + m.mech
            .payloads
            .iter()
            .filter(|p| p.carrier == gw_core::mechanics::Carrier::Telescope)
            .map(|p| p.mass)
            .sum::<f64>()
}

/// Rope mode with the drum held rigidly, `√((k_f + k_r)/M₂)/2π` at the state `x` [Hz].
pub fn rope_rigid_drum(m: &Model, x: &[f64]) -> f64 {
    let s = x[sx::S];
    let r = &m.mech.ropes;
    let (kf, kr) = (r.ea / (r.front_length0 + s), r.ea / (r.rear_length0 - s));
    ((kf + kr) / telescope_mass_at(m, x)).sqrt() / std::f64::consts::TAU
}

/// The rope mode of the telescope against the hydraulic winch's drum (module docs).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RopeChain {
    /// Undamped natural frequency of the lower mode [Hz].
    pub f_undamped_hz: f64,
    /// Natural frequency |λ|/2π of the damped lower mode [Hz].
    pub f_n_hz: f64,
    /// Its damping ratio [-].
    pub damping: f64,
    /// Stiffness of the drum's support: motor oil, plus the brake when applied [N/m].
    pub support_stiffness: f64,
    /// Reflected drum inertia [kg].
    pub drum_mass: f64,
}

/// The rope mode with the drum on the motor's trapped oil and, if `brake`, its brake, at
/// the state of `d`; `None` without a hydraulic winch.
pub fn rope_chain(m: &Model, d: &Data, brake: bool) -> Option<RopeChain> {
    let dr = m.tls_hyd.as_ref()?;
    let s = d.x[sx::S];
    let r = &m.mech.ropes;
    let k1 = r.ea / (r.front_length0 + s) + r.ea / (r.rear_length0 - s);
    let c1 = 2.0 * r.damping;
    let m2 = telescope_mass_at(m, &d.x);
    let mu = dr.inertia;
    let slope = |f: &gw_core::mechanics::Friction| f.coulomb / f.v_smooth + f.viscous;
    let c_s = slope(&m.mech.tls_friction);
    let mut c_u = slope(&dr.friction);
    let circuit = m.drive_circuit(dr);
    let Element::Motor(mo) = &circuit.elements[dr.roles.motor] else {
        return None;
    };
    let mut dd = d.clone();
    dd.eval_aux(m, false);
    let h = &dd.plant_scratch().circuits[dr.circuit];
    let (a, b) = (dr.roles.port_a, dr.roles.port_b);
    let q = dr.ratio * mo.displacement;
    // the motor's trapped oil (valve closed) holds the drum, with the applied brake in parallel
    let mut k2 = q * q * (h.beta[a] / h.vol[a] + h.beta[b] / h.vol[b]);
    if brake {
        k2 += dr.brake.stiffness;
        c_u += dr.brake.damping;
    }
    // undamped closed form
    let (qa, qb, qc) = (m2 * mu, m2 * (k1 + k2) + mu * k1, k1 * k2);
    let w2 = (qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    // damped: first-order form of M ẍ + C ẋ + K x = 0, x = (s, u)
    let mm = [m2, mu];
    let kk = [[k1, -k1], [-k1, k1 + k2]];
    let cc = [[c1 + c_s, -c1], [-c1, c1 + c_u]];
    let mut a = DMatrix::zeros(4, 4);
    for i in 0..2 {
        a[(i, 2 + i)] = 1.0;
        for j in 0..2 {
            a[(2 + i, j)] = -kk[i][j] / mm[i];
            a[(2 + i, 2 + j)] = -cc[i][j] / mm[i];
        }
    }
    let ev = eig::eigenvalues(&a);
    let low = ev
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|x, y| x.norm().total_cmp(&y.norm()))
        .copied()
        .unwrap_or(C64::new(f64::NAN, f64::NAN));
    Some(RopeChain {
        f_undamped_hz: w2.sqrt() / std::f64::consts::TAU,
        f_n_hz: low.norm() / std::f64::consts::TAU,
        damping: -low.re / low.norm(),
        support_stiffness: k2,
        drum_mass: mu,
    })
}

/// Hook pendulum frequency √(g/l)/2π [Hz] (`None` without a hook).
pub fn pendulum(m: &Model) -> Option<f64> {
    let hk = m.hook.as_ref()?;
    Some((m.gravity / hk.static_length(m.gravity)).sqrt() / std::f64::consts::TAU)
}
