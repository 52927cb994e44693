//! The glue: initial state, the plant's right-hand side, and the split step
//! (`step_begin`: sensors and PLC scan; `step_end`: integrate the plant over one step).
//!
//! Order within one step n → n+1 (time t = n·dt):
//! 1. if a scan is due (n mod scan_steps = 0): the PLC samples the MRU (the excitation at t)
//!    and the encoders, computes set points, which enter the output latency queue; the set
//!    points leaving the queue are applied (zero-order hold until the next scan);
//! 2. the telescoping drive's delay line advances one step;
//! 3. the plant (mechanics + hydraulics) is integrated from t to t + dt with the applied
//!    inputs held, by the implicit BDF2 solver.
//!
//! External callers (FMU, Python, real time) may change `Data::applied` between the halves.

use crate::control::{self, PlcInputs, PlcState, SetPoints};
use crate::data::{Audit, Data};
use crate::error::{Error, Result};
use crate::hydraulics::{Element, HydInputs, HydScratch, NodeInit};
use crate::mechanics::{BaseMotion, MechWork};
use crate::model::{sx, Mode, Model};
use crate::solver::{self, SolverState};
use nalgebra::Vector3;

/// Plant inputs held over a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInputs {
    /// Luffing valve command [-].
    pub luff_cmd: f64,
    /// Drum payout speed [m/s].
    pub drum_speed: f64,
    /// Slewing speed [rad/s] (kinematic slewing drive).
    pub slew_speed: f64,
}

/// Intermediate results of a right-hand-side evaluation that outputs reuse.
#[derive(Clone, Copy, Debug, Default)]
pub struct PlantAux {
    /// Cylinder piston position [m].
    pub cyl_pos: f64,
    /// Cylinder piston velocity [m/s].
    pub cyl_vel: f64,
    /// Hydraulic cylinder force [N] (pressures only).
    pub cyl_force: f64,
    /// Seal friction + end-stop force on the piston [N].
    pub cyl_other: f64,
    /// Front and rear rope tensions [N].
    pub ropes: (f64, f64),
}

/// The base motion the gangway feels at time `t` [s]: still on the quayside, the excitation's
/// vessel motion at the equipment point offshore (vessel axes).
pub fn base_motion(m: &Model, t: f64) -> BaseMotion {
    match m.mode {
        Mode::Quayside => BaseMotion::still(m.gravity),
        Mode::Offshore => m.excitation.eval(t).base_motion(
            &Vector3::from(m.plc.mru_point),
            &Vector3::from(m.plc.equipment_point),
            m.gravity,
        ),
    }
}

/// Evaluates the plant derivative `dx = f(t, x)` for held inputs.
#[allow(clippy::too_many_arguments)] // the plant interface: model, inputs, t, x, dx, two scratches, audit flag
pub fn rhs(
    m: &Model,
    inp: &PlantInputs,
    t: f64,
    x: &[f64],
    dx: &mut [f64],
    hyd: &mut HydScratch,
    mech: &mut MechWork,
    audit: bool,
) -> PlantAux {
    let mp = &m.mech;
    let (th, thd, s, sd, u, psi, psid) = (
        x[sx::THETA],
        x[sx::THETA_D],
        x[sx::S],
        x[sx::S_D],
        x[sx::U],
        x[sx::PSI],
        x[sx::PSI_D],
    );
    let g = mp.geometry.at(th);
    let xc = g.k - mp.cyl_closed_length;
    let vc = g.arm * thd;
    let cmds = [inp.luff_cmd];
    m.luffing.eval(
        x,
        &HydInputs {
            actuator_pos: &[xc],
            actuator_vel: &[vc],
            commands: &cmds,
        },
        hyd,
        dx,
        audit,
    );
    let f_hyd = m.luffing.cylinder_force(hyd, m.roles.cylinder);
    let f_other = mp.cyl_friction.force(vc) + mp.cyl_stop.force(xc, vc, 0.0, mp.cyl_stroke);
    let (tf, tr) = mp.ropes.tensions(s, sd, u, inp.drum_speed);
    let q_s = tr - tf + mp.tls_friction.force(sd) + mp.tls_stop.force(s, sd, 0.0, mp.stroke_max);
    let q_th = (f_hyd + f_other) * g.arm;
    // every Newton iteration and Jacobian column of a step evaluates the base at the same t
    let base = match mech.base_cache {
        Some((tc, b)) if tc == t => b,
        _ => {
            let b = base_motion(m, t);
            mech.base_cache = Some((t, b));
            b
        }
    };
    let qdd = mp.accelerations(
        [psi, th, s],
        [psid, thd, sd],
        &base,
        [m.active[0], m.active[1], m.active[2]],
        [0.0, q_th, q_s],
        mech,
    );
    dx[sx::THETA] = thd;
    dx[sx::THETA_D] = qdd[1];
    dx[sx::S] = sd;
    dx[sx::S_D] = qdd[2];
    dx[sx::U] = inp.drum_speed;
    // the slewing drive is a velocity source with a first-order lag (its hydraulics come with
    // the 3-D issue); the torque it must deliver follows from Kane's slew row (signals.rs)
    dx[sx::PSI] = psid;
    dx[sx::PSI_D] = (inp.slew_speed - psid) / m.slew_drive.time_constant;
    PlantAux {
        cyl_pos: xc,
        cyl_vel: vc,
        cyl_force: f_hyd,
        cyl_other: f_other,
        ropes: (tf, tr),
    }
}

impl Data {
    /// The initial state: the start configuration in static equilibrium (boom held by the
    /// cylinder, telescope by its ropes), circuit at its initial pressures, followed by the
    /// settling phase of `opt.settle_time` with AMC off. Time starts at 0 afterwards.
    pub fn new(m: &Model) -> Result<Data> {
        let n = m.n_states;
        let mut x = vec![0.0; n];
        let mp = &m.mech;
        let (th, s0, psi) = (m.initial.luff, m.initial.stroke, m.initial.slew);
        x[sx::THETA] = th;
        x[sx::S] = s0;
        x[sx::PSI] = psi;
        let mut mech = MechWork::default();
        let still = BaseMotion::still(m.gravity);
        let (_, f) = mp.mass_and_forces([psi, th, s0], [0.0; 3], &still, &mut mech);
        // drum payout holding the telescope at s0 (bisection: T_r − T_f rises with u)
        let net = |u: f64| {
            let (tf, tr) = mp.ropes.tensions(s0, 0.0, u, 0.0);
            tr - tf + f[2]
        };
        let (mut lo, mut hi) = (s0 - 0.5, s0 + 0.5);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if net(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        x[sx::U] = 0.5 * (lo + hi);
        // cap pressure holding the boom
        let g = mp.geometry.at(th);
        let cyl = match &m.luffing.elements[m.roles.cylinder] {
            Element::Cylinder(c) => c.clone(),
            _ => {
                return Err(Error::InvalidParameter {
                    key: "hydraulics.roles.cylinder".into(),
                    reason: "is not a cylinder".into(),
                })
            }
        };
        let p_rod = match m.luffing.nodes[cyl.b].init {
            NodeInit::Pressure(p) => p,
            _ => 0.0,
        };
        let p_load = (-f[1] / g.arm + p_rod * cyl.area_b) / cyl.area_a;
        let circ = &m.luffing;
        for (i, node) in circ.nodes.iter().enumerate() {
            if let Some(k) = circ.node_state[i] {
                x[k] = match node.init {
                    NodeInit::Pressure(p) => p,
                    NodeInit::Load => p_load,
                    NodeInit::LoadPlus(dp) => p_load + dp,
                };
            }
        }
        for (ei, e) in circ.elements.iter().enumerate() {
            let k = circ.elem_state[ei];
            match e {
                Element::Accumulator(a) => {
                    let p = circ.node_state[a.node].map(|j| x[j]).unwrap_or(0.0);
                    x[k] = a.fluid_volume_at(p);
                }
                Element::Pump(pu) => {
                    let p = circ.node_state[pu.out].map(|j| x[j]).unwrap_or(0.0);
                    x[k] = pu.regulator(p);
                }
                _ => {}
            }
        }
        let mut d = Data {
            step: 0,
            time: 0.0,
            solver: SolverState::new(n),
            plc: PlcState::default(),
            pending: Vec::new(),
            applied: SetPoints::default(),
            tls_delay: crate::data::DelayLine::new(m.tls_drive.delay_steps),
            drum_speed: 0.0,
            slew_delay: crate::data::DelayLine::new(m.slew_drive.delay_steps),
            slew_speed: 0.0,
            last_inputs: PlantInputs::default(),
            tls_encoder_offset: s0 - x[sx::U],
            settling: true,
            audit: Audit::default(),
            mru: m.mru.as_ref().map(crate::sensors::MruState::new),
            mru_out: (m.excitation.eval(0.0), true),
            mass0: 0.0,
            stored0: 0.0,
            hyd: circ.scratch(),
            mech,
            dx: vec![0.0; n],
            x,
        };
        let settle_steps = (m.opt.settle_time / m.opt.dt).round() as u64;
        for _ in 0..settle_steps {
            d.integrate(m, PlantInputs::default())?;
        }
        d.step = 0;
        d.time = 0.0;
        d.settling = false;
        d.solver.stats = Default::default();
        d.eval_aux(m, true);
        d.mass0 = circ.fluid_mass(&d.x, &d.hyd);
        d.stored0 = circ.stored_energy(&d.hyd);
        Ok(d)
    }

    /// The plant inputs held now: applied valve set point and the drives' delayed speeds.
    pub fn plant_inputs(&self) -> PlantInputs {
        PlantInputs {
            luff_cmd: self.applied.luff,
            drum_speed: self.drum_speed,
            slew_speed: self.slew_speed,
        }
    }

    /// Evaluates the right-hand side at the current state into the scratch (for outputs).
    pub(crate) fn eval_aux(&mut self, m: &Model, audit: bool) -> PlantAux {
        let inp = self.plant_inputs();
        let mut dx = std::mem::take(&mut self.dx);
        let aux = rhs(
            m,
            &inp,
            self.time,
            &self.x,
            &mut dx,
            &mut self.hyd,
            &mut self.mech,
            audit,
        );
        self.dx = dx;
        aux
    }

    /// Derivative of the state from the last [`Data::eval_aux`].
    pub fn derivative(&self) -> &[f64] {
        &self.dx
    }

    /// Hydraulic results of the last evaluation.
    pub fn hydraulics(&self) -> &HydScratch {
        &self.hyd
    }

    fn integrate(&mut self, m: &Model, inp: PlantInputs) -> Result<()> {
        let t = self.time;
        let dt = m.opt.dt;
        let hyd = &mut self.hyd;
        let mech = &mut self.mech;
        let mut f = |tt: f64, x: &[f64], dx: &mut [f64]| {
            rhs(m, &inp, tt, x, dx, hyd, mech, false);
        };
        solver::step(
            &mut f,
            t,
            dt,
            &mut self.x,
            &mut self.solver,
            &m.atol,
            &m.opt.newton,
        )
        .map_err(|e| Error::Diverged {
            time: t + dt,
            signal: m.state_name(e.state),
            reason: if e.non_finite {
                "state became NaN or infinite".into()
            } else {
                format!(
                    "Newton iteration did not converge (weighted update {:.3e})",
                    e.residual
                )
            },
        })?;
        self.step += 1;
        self.time = self.step as f64 * dt;
        Ok(())
    }

    /// PLC inputs at the current instant (MRU output, or the excitation itself for an ideal
    /// MRU; encoders = true joints).
    pub fn plc_inputs(&self, m: &Model) -> PlcInputs {
        PlcInputs {
            t: self.time,
            mru: if self.mru.is_some() {
                self.mru_out.0
            } else {
                m.excitation.eval(self.time)
            },
            luff: self.x[sx::THETA],
            tls: self.x[sx::U] + self.tls_encoder_offset,
            slew: self.x[sx::PSI],
            supply_pressure: match &m.luffing.elements[m.roles.accumulator] {
                Element::Accumulator(a) => {
                    a.pressure(self.x[m.luffing.elem_state[m.roles.accumulator]])
                }
                // no accumulator role: nothing to supervise
                _ => f64::INFINITY,
            },
            mru_valid: self.mru.is_none() || self.mru_out.1,
        }
    }
}

/// First half of a step: MRU sample, PLC scan if due, output latency, drive delay line.
pub fn step_begin(m: &Model, d: &mut Data) {
    if let (Some(p), Some(st)) = (&m.mru, d.mru.as_mut()) {
        let truth = m.excitation.eval(d.time);
        d.mru_out = st.sample(p, d.step, m.opt.dt, &truth);
    }
    if d.step.is_multiple_of(m.plc.scan_steps as u64) {
        let inp = d.plc_inputs(m);
        let sp = control::scan(&m.plc, &m.mech, &inp, &mut d.plc, m.scan_time());
        d.pending.push(sp);
        if d.pending.len() > m.plc.latency_scans as usize {
            d.applied = d.pending.remove(0);
        }
    }
    d.drum_speed = d.tls_delay.push(d.applied.tls * m.tls_drive.max_speed);
    d.slew_speed = d.slew_delay.push(d.applied.slew * m.slew_drive.max_speed);
}

/// Second half of a step: integrate the plant from t to t + dt.
pub fn step_end(m: &Model, d: &mut Data) -> Result<()> {
    let inp = d.plant_inputs();
    if inp != d.last_inputs {
        d.solver.inputs_changed = true;
        d.last_inputs = inp;
    }
    d.integrate(m, inp)
}

/// One full step.
pub fn step(m: &Model, d: &mut Data) -> Result<()> {
    step_begin(m, d);
    step_end(m, d)
}
