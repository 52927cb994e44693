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
use crate::model::{sx, HydraulicDrive, Mode, Model};
use crate::solver::{self, SolverState};
use nalgebra::Vector3;

/// Plant inputs held over a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInputs {
    /// Luffing valve command [-].
    pub luff_cmd: f64,
    /// Drum payout speed [m/s] (velocity telescoping drive).
    pub drum_speed: f64,
    /// Slewing speed [rad/s] (kinematic slewing drive).
    pub slew_speed: f64,
    /// Telescoping valve command [-] (hydraulic telescoping drive).
    pub tls_cmd: f64,
    /// Slewing valve command [-] (hydraulic slewing drive).
    pub slew_cmd: f64,
    /// Winch brake anchor (drum payout where it applied) [m]; `None` = released.
    pub tls_brake: Option<f64>,
    /// Slewing brake anchor [rad]; `None` = released.
    pub slew_brake: Option<f64>,
    /// The vessel held still (settling phase): its pose without velocities and accelerations.
    pub still_base: bool,
}

/// Work space of the plant's right-hand side: one hydraulic scratch per circuit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlantScratch {
    /// Luffing circuit.
    pub luffing: HydScratch,
    /// Telescoping drive circuit (empty with the velocity drive).
    pub tls: HydScratch,
    /// Slewing drive circuit (empty with the kinematic drive).
    pub slew: HydScratch,
}

impl Model {
    /// A plant scratch sized for this model's circuits.
    pub fn scratch(&self) -> PlantScratch {
        PlantScratch {
            luffing: self.luffing.scratch(),
            tls: self
                .tls_hyd
                .as_ref()
                .map(|d| d.circuit.scratch())
                .unwrap_or_default(),
            slew: self
                .slew_hyd
                .as_ref()
                .map(|d| d.circuit.scratch())
                .unwrap_or_default(),
        }
    }
}

/// Evaluates a hydraulic drive's circuit with its motor turning at `ratio·v` and returns the
/// generalized force on its output coordinate at position `x`, rate `v` [N or N·m]: motor
/// torque through the gear ratio, less the drive-train loss `(1 − η)·|F|` as a smoothed
/// Coulomb friction, the output friction, and the brake when applied.
#[allow(clippy::too_many_arguments)] // drive, plant state, output, commands, brake, scratch, dx
#[inline]
fn drive_force(
    dr: &HydraulicDrive,
    state: &[f64],
    x: f64,
    v: f64,
    commands: &[f64],
    brake: Option<f64>,
    h: &mut HydScratch,
    dx: &mut [f64],
    audit: bool,
) -> f64 {
    let inputs = HydInputs {
        actuator_pos: &[0.0],
        actuator_vel: &[dr.ratio * v],
        commands,
    };
    dr.circuit.eval(state, &inputs, h, dx, audit);
    let f_motor = dr.ratio * dr.circuit.motor_torque(h, dr.roles.motor);
    let mesh = -(1.0 - dr.efficiency) * f_motor.abs() * (v / dr.friction.v_smooth).tanh();
    let f_brake = brake.map_or(0.0, |a| dr.brake.force(x, v, a));
    f_motor + mesh + dr.friction.force(v) + f_brake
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
    /// Generalized force of the hydraulic telescoping drive on the drum payout [N].
    pub tls_force: f64,
    /// Torque of the hydraulic slewing drive on the slew joint [N·m].
    pub slew_torque: f64,
    /// Hoist rope tension [N] (0 without a hook).
    pub hook_tension: f64,
    /// Hoist rope angle from the vertical [rad].
    pub hook_swing: f64,
}

/// The base motion the gangway feels at time `t` [s]: still on the quayside, the excitation's
/// vessel motion at the equipment point offshore (vessel axes).
pub fn base_motion(m: &Model, t: f64) -> BaseMotion {
    pose_base_motion(m, &crate::tip::physical_pose(m, t))
}

fn pose_base_motion(m: &Model, pose: &crate::motion::Pose) -> BaseMotion {
    match m.mode {
        Mode::Quayside => BaseMotion::still(m.gravity),
        Mode::Offshore => pose.base_motion(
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
    hyd: &mut PlantScratch,
    mech: &mut MechWork,
    audit: bool,
) -> PlantAux {
    // the settling phase holds the vessel still at its t = 0 pose (rates zeroed below)
    let t = if inp.still_base { 0.0 } else { t };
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
    let cmds = [inp.luff_cmd, inp.tls_cmd, inp.slew_cmd];
    m.luffing.eval(
        x,
        &HydInputs {
            actuator_pos: &[xc],
            actuator_vel: &[vc],
            commands: &cmds,
        },
        &mut hyd.luffing,
        dx,
        audit,
    );
    let f_hyd = m.luffing.cylinder_force(&hyd.luffing, m.roles.cylinder);
    let f_other = mp.cyl_friction.force(vc) + mp.cyl_stop.force(xc, vc, 0.0, mp.cyl_stroke);
    // drum payout rate: a state with the hydraulic winch, the delayed set point otherwise
    let ud = if m.tls_hyd.is_some() {
        x[sx::U_D]
    } else {
        inp.drum_speed
    };
    let (tf, tr) = mp.ropes.tensions(s, sd, u, ud);
    let mut tls_force = 0.0;
    dx[sx::U] = ud;
    dx[sx::U_D] = 0.0;
    if let Some(dr) = &m.tls_hyd {
        tls_force = drive_force(dr, x, u, ud, &cmds, inp.tls_brake, &mut hyd.tls, dx, audit);
        // drum: reflected inertia × ü = drive force − net rope pull (ropes.rs)
        dx[sx::U_D] = (tls_force - (tr - tf)) / dr.inertia;
    }
    let mut slew_torque = 0.0;
    if let Some(dr) = &m.slew_hyd {
        slew_torque = drive_force(
            dr,
            x,
            psi,
            psid,
            &cmds,
            inp.slew_brake,
            &mut hyd.slew,
            dx,
            audit,
        );
    }
    let mut q_s =
        tr - tf + mp.tls_friction.force(sd) + mp.tls_stop.force(s, sd, 0.0, mp.stroke_max);
    let mut q_th = (f_hyd + f_other) * g.arm;
    // every Newton iteration and Jacobian column of a step evaluates the base at the same t
    let (base, pose) = match mech.base_cache {
        Some((tc, b, p)) if tc == t => (b, p),
        _ => {
            let mut p = crate::tip::physical_pose(m, t);
            if inp.still_base {
                p.eta_d = [0.0; 6];
                p.eta_dd = [0.0; 6];
            }
            let b = pose_base_motion(m, &p);
            mech.base_cache = Some((t, b, p));
            (b, p)
        }
    };
    // the hook's generalized force on the slew joint (kept apart from the drive's torque)
    let mut q_hook_slew = 0.0;
    let (mut hook_tension, mut hook_swing) = (0.0, 0.0);
    if let Some(hk) = &m.hook {
        // the hook pendulum (mechanics/hook.rs): rope force on the hook and on the tip
        let k = m.hook_state;
        let (tip_v, jac) = crate::tip::tip_jacobian(m, psi, th, s);
        let v_rel = jac[0] * psid + jac[1] * thd + jac[2] * sd;
        let r_c = Vector3::from(m.plc.mru_point);
        let r_gv = pose.rotation();
        let p_t = pose.point(&tip_v, &r_c, &Vector3::from(m.plc.equipment_point));
        let v_t = pose.point_velocity(&tip_v, &r_c) + r_gv * v_rel;
        let r_h = Vector3::new(x[k], x[k + 1], x[k + 2]);
        let v_h = Vector3::new(x[k + 3], x[k + 4], x[k + 5]);
        let dvec = p_t - r_h;
        let l = dvec.norm().max(1e-9);
        let e = dvec / l;
        let tension = hk.tension(l, e.dot(&(v_t - v_h)));
        (hook_tension, hook_swing) = (tension, e.z.clamp(-1.0, 1.0).acos());
        let a_h = e * (tension / hk.mass) - Vector3::z() * m.gravity;
        for j in 0..3 {
            dx[k + j] = v_h[j];
            dx[k + 3 + j] = a_h[j];
        }
        let f_v = r_gv.transpose() * (-e * tension);
        q_hook_slew = f_v.dot(&jac[0]);
        q_th += f_v.dot(&jac[1]);
        q_s += f_v.dot(&jac[2]);
    }
    let slew_dyn = m.slew_hyd.as_ref();
    let qdd = mp.accelerations(
        [psi, th, s],
        [psid, thd, sd],
        &base,
        [m.active[0] && slew_dyn.is_some(), m.active[1], m.active[2]],
        [slew_torque + q_hook_slew, q_th, q_s],
        [slew_dyn.map_or(0.0, |d| d.inertia), 0.0, 0.0],
        mech,
    );
    dx[sx::THETA] = thd;
    dx[sx::THETA_D] = qdd[1];
    dx[sx::S] = sd;
    dx[sx::S_D] = qdd[2];
    dx[sx::PSI] = psid;
    dx[sx::PSI_D] = if slew_dyn.is_some() {
        if m.active[0] {
            qdd[0]
        } else {
            0.0
        }
    } else {
        // kinematic slewing drive: a velocity source with a first-order lag; the torque it must
        // deliver follows from Kane's slew row (signals.rs)
        (inp.slew_speed - psid) / m.slew_drive.time_constant
    };
    PlantAux {
        cyl_pos: xc,
        cyl_vel: vc,
        cyl_force: f_hyd,
        cyl_other: f_other,
        ropes: (tf, tr),
        tls_force,
        slew_torque,
        hook_tension,
        hook_swing,
    }
}

/// Sets the initial node pressures and element states of a circuit; `p_load` [Pa] is the
/// pressure `NodeInit::Load` stands for.
fn init_circuit(circ: &crate::hydraulics::Circuit, x: &mut [f64], p_load: f64) {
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
        let (_, mut f) = mp.mass_and_forces([psi, th, s0], [0.0; 3], &still, &mut mech);
        if let Some(hk) = &m.hook {
            // the hook hangs at rest below the tip: its weight acts on the tip (Q = F·∂r_t/∂q)
            let (tip_v, jac) = crate::tip::tip_jacobian(m, psi, th, s0);
            let pose = crate::tip::physical_pose(m, 0.0);
            // the weight acts along −z of G; the Jacobian is in vessel axes
            let w = pose.rotation().transpose() * (-Vector3::z() * (hk.mass * m.gravity));
            for j in 0..3 {
                f[j] += w.dot(&jac[j]);
            }
            let p_t = pose.point(
                &tip_v,
                &Vector3::from(m.plc.mru_point),
                &Vector3::from(m.plc.equipment_point),
            );
            let k = m.hook_state;
            let r_h = p_t - Vector3::z() * hk.static_length(m.gravity);
            x[k..k + 3].copy_from_slice(r_h.as_slice());
        }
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
        init_circuit(circ, &mut x, p_load);
        // hydraulic drives: trapped port pressures that hold the static load (the brakes are
        // applied at the start and carry nothing)
        let (tf0, tr0) = mp.ropes.tensions(s0, 0.0, x[sx::U], 0.0);
        for (dr, load) in [(&m.tls_hyd, tr0 - tf0), (&m.slew_hyd, -f[0])] {
            if let Some(dr) = dr {
                init_circuit(&dr.circuit, &mut x, 0.0);
                let disp = match &dr.circuit.elements[dr.roles.motor] {
                    Element::Motor(mo) => mo.displacement,
                    _ => 0.0,
                };
                let dp = load / (dr.ratio * disp);
                if let (Some(ka), Some(kb)) = (
                    dr.circuit.node_state[dr.roles.port_a],
                    dr.circuit.node_state[dr.roles.port_b],
                ) {
                    x[ka] += dp.max(0.0);
                    x[kb] += (-dp).max(0.0);
                }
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
            tls_brake: m.tls_hyd.as_ref().map(|_| x[sx::U]),
            slew_brake: m.slew_hyd.as_ref().map(|_| psi),
            zero_time: [0.0; 2],
            releasing: [None; 2],
            last_inputs: PlantInputs::default(),
            tls_encoder_offset: s0 - x[sx::U],
            settling: true,
            audit: Audit::default(),
            mru: m.mru.as_ref().map(crate::sensors::MruState::new),
            mru_out: (m.excitation.eval(0.0), true),
            mass0: 0.0,
            stored0: 0.0,
            hyd: m.scratch(),
            mech,
            dx: vec![0.0; n],
            x,
        };
        let settle_steps = (m.opt.settle_time / m.opt.dt).round() as u64;
        for _ in 0..settle_steps {
            let inp = d.plant_inputs();
            d.integrate(m, inp)?;
        }
        // the cached base of the settling phase is the still one: forget it
        d.mech.base_cache = None;
        d.step = 0;
        d.time = 0.0;
        d.settling = false;
        d.solver.stats = Default::default();
        d.eval_aux(m, true);
        d.mass0 = d.fluid_mass(m);
        d.stored0 = d.stored_energy(m);
        Ok(d)
    }

    /// The plant inputs held now: applied valve set points, the velocity drives' delayed
    /// speeds and the brakes.
    pub fn plant_inputs(&self) -> PlantInputs {
        PlantInputs {
            luff_cmd: self.applied.luff,
            drum_speed: self.drum_speed,
            slew_speed: self.slew_speed,
            tls_cmd: self.releasing[0].map_or(self.applied.tls, |r| r.0),
            slew_cmd: self.releasing[1].map_or(self.applied.slew, |r| r.0),
            tls_brake: self.tls_brake,
            slew_brake: self.slew_brake,
            still_base: self.settling,
        }
    }

    /// Pairs of (circuit, its scratch from the last evaluation), luffing first.
    pub fn circuit_results<'a>(
        &'a self,
        m: &'a Model,
    ) -> impl Iterator<Item = (&'a crate::hydraulics::Circuit, &'a HydScratch)> {
        std::iter::once((&m.luffing, &self.hyd.luffing))
            .chain(m.tls_hyd.as_ref().map(|d| (&d.circuit, &self.hyd.tls)))
            .chain(m.slew_hyd.as_ref().map(|d| (&d.circuit, &self.hyd.slew)))
    }

    /// Fluid mass in all circuits [kg] (after an evaluation at the current state).
    pub fn fluid_mass(&self, m: &Model) -> f64 {
        self.circuit_results(m)
            .map(|(c, h)| c.fluid_mass(&self.x, h))
            .sum()
    }

    /// Elastic energy of the compressed fluid in all circuits [J].
    pub fn stored_energy(&self, m: &Model) -> f64 {
        self.circuit_results(m)
            .map(|(c, h)| c.stored_energy(h))
            .sum()
    }

    /// Evaluates the right-hand side at the current state into the scratch (for outputs).
    pub fn eval_aux(&mut self, m: &Model, audit: bool) -> PlantAux {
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

    /// Hydraulic results of the last evaluation (luffing circuit).
    pub fn hydraulics(&self) -> &HydScratch {
        &self.hyd.luffing
    }

    /// Hydraulic results of the last evaluation, every circuit.
    pub fn plant_scratch(&self) -> &PlantScratch {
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
        // the tip acceleration check of App. A table 10 (plant side: the PLC cannot measure
        // it), at the scan rate, from the exact tip kinematics; an alarm reaches the
        // supervisor at the next scan
        if d.plc.ref_point.is_some() {
            d.eval_aux(m, false);
            let a = crate::tip::tip_motion(m, d.time, &d.x, &d.dx).acc_walkway;
            m.plc
                .safety
                .check_tip_acceleration(&mut d.plc.safety, d.time, a);
        }
        d.pending.push(sp);
        if d.pending.len() > m.plc.latency_scans as usize {
            d.applied = d.pending.remove(0);
        }
    }
    d.drum_speed = d.tls_delay.push(d.applied.tls * m.tls_drive.max_speed);
    d.slew_speed = d.slew_delay.push(d.applied.slew * m.slew_drive.max_speed);
}

/// Second half of a step: the drives' brakes follow the applied set points (as the PLC or an
/// external caller left them), then the plant is integrated from t to t + dt.
pub fn step_end(m: &Model, d: &mut Data) -> Result<()> {
    update_brakes(m, d);
    let inp = d.plant_inputs();
    if inp != d.last_inputs {
        d.solver.inputs_changed = true;
        d.last_inputs = inp;
    }
    d.integrate(m, inp)
}

/// The holding brakes of the hydraulic drives follow the applied set points. A brake applies
/// (anchored where the output is) once the set point has been zero for its apply delay. On a
/// non-zero set point it is released in sequence: while it still carries more than
/// `release_fraction` of its holding force, the valve gets the small pre-torque command in the
/// direction the brake pushes, so the stalled motor's port pressurises and takes the load over;
/// then (or after `release_timeout`) the brake opens and the set point acts. Without this, the
/// port pressure that motor leakage let go while parked would let the load drop on release.
/// An applied brake slips above its holding force (the anchor follows). Part of [`step_end`];
/// public for callers that integrate the plant themselves (the reference-integrator test).
pub fn update_brakes(m: &Model, d: &mut Data) {
    let dt = m.opt.dt;
    for (k, (dr, sp, pos, vel, anchor)) in [
        (
            &m.tls_hyd,
            d.applied.tls,
            d.x[sx::U],
            d.x[sx::U_D],
            &mut d.tls_brake,
        ),
        (
            &m.slew_hyd,
            d.applied.slew,
            d.x[sx::PSI],
            d.x[sx::PSI_D],
            &mut d.slew_brake,
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let Some(dr) = dr else { continue };
        let b = &dr.brake;
        if sp != 0.0 {
            d.zero_time[k] = 0.0;
            if let Some(a) = *anchor {
                let carried = b.force(pos, vel, a);
                // the pre-torque keeps the sign of the load the brake carried at the start;
                // the brake opens when that load has gone (crossed zero or below the fraction)
                let (cmd, t_rel) = d.releasing[k].unwrap_or((b.pretorque * carried.signum(), 0.0));
                if carried.abs() <= b.release_fraction * b.holding
                    || carried * cmd <= 0.0
                    || t_rel >= b.release_timeout - 1e-12
                {
                    *anchor = None;
                    d.releasing[k] = None;
                } else {
                    d.releasing[k] = Some((cmd, t_rel + dt));
                }
            } else {
                d.releasing[k] = None;
            }
        } else {
            d.releasing[k] = None;
            d.zero_time[k] += dt;
            if anchor.is_none() && d.zero_time[k] >= b.apply_delay - 1e-12 {
                *anchor = Some(pos);
            }
        }
        // elasto-plastic: a load above the holding force slips the brake (the anchor follows
        // once the spring carries tanh(2) = 96 % of the holding force)
        if let Some(a) = anchor.as_mut() {
            let slip = 2.0 * b.holding / b.stiffness;
            if pos - *a > slip {
                *a = pos - slip;
            } else if *a - pos > slip {
                *a = pos + slip;
            }
        }
    }
}

/// One full step.
pub fn step(m: &Model, d: &mut Data) -> Result<()> {
    step_begin(m, d);
    step_end(m, d)
}
