//! Lumped-parameter hydraulic circuits: a small component library on a node/element netlist.
//!
//! * **Nodes** are lumped volumes with a pressure state (Hopsan "C-type"): every junction has a
//!   volume (hoses, manifolds, cylinder chambers), so oil-column resonances exist and no node is
//!   algebraic. A node's pressure obeys mass conservation,
//!   `ṗ = β/(ρV)·(Σṁ_in − ρ·dV/dt)` (`docs/model.md` §Hydraulic nodes), with ρ(p), β(p) from the
//!   circuit's [`Fluid`]. Nodes may instead be boundaries at fixed pressure (tank).
//! * **Elements** compute mass flows from node pressures (Hopsan "Q-type"): orifices, check and
//!   relief valves, pressure compensators, the 4/3 proportional valve, the pressure-compensated
//!   pump, accumulator banks and cylinders. Some own internal states (spool, swash plate,
//!   accumulator fluid volume) appended after the node pressures.
//!
//! The evaluation is allocation-free: [`Circuit::eval`] writes into a preallocated
//! [`HydScratch`].

pub mod accumulator;
pub mod check_valve;
pub mod compensator;
pub mod cylinder;
pub mod motor;
pub mod orifice;
pub mod pump;
pub mod valve43;

use crate::fluid::Fluid;
pub use accumulator::Accumulator;
pub use check_valve::PressureValve;
pub use compensator::Compensator;
pub use cylinder::Cylinder;
pub use motor::Motor;
pub use orifice::OrificeLaw;
pub use pump::Pump;
use serde::{Deserialize, Serialize};
pub use valve43::{Edge, EdgeKind, Valve43};

/// A node of the circuit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// Name (used in signal names: `Pressure <name>`).
    pub name: String,
    /// Fixed volume (hoses, manifold) [m³]; cylinder chambers add their own volume.
    pub volume: f64,
    /// Boundary pressure (gauge) [Pa] for a tank/reservoir node; `None` for a state node.
    pub fixed_pressure: Option<f64>,
    /// Initial pressure of a state node.
    pub init: NodeInit,
}

/// How a state node's initial pressure is set.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum NodeInit {
    /// A given gauge pressure [Pa].
    Pressure(f64),
    /// The cap-side pressure that holds the boom in static equilibrium.
    Load,
    /// That load pressure plus a difference [Pa] (e.g. a compensator setting).
    LoadPlus(f64),
}

/// A fixed orifice from `a` to `b`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Orifice {
    /// Element name.
    pub name: String,
    /// Node index a.
    pub a: usize,
    /// Node index b.
    pub b: usize,
    /// Open area [m²].
    pub area: f64,
}

/// A circuit element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Element {
    /// Fixed orifice.
    Orifice(Orifice),
    /// Check valve.
    Check(PressureValve),
    /// Pressure relief valve.
    Relief(PressureValve),
    /// 2-way pressure compensator.
    Compensator(Compensator),
    /// 4/3 proportional valve.
    Valve(Valve43),
    /// Pressure-compensated pump.
    Pump(Pump),
    /// Accumulator bank.
    Accumulator(Accumulator),
    /// Double-acting cylinder.
    Cylinder(Cylinder),
    /// Fixed-displacement motor.
    Motor(Motor),
}

impl Element {
    /// The element's name.
    pub fn name(&self) -> &str {
        match self {
            Element::Orifice(e) => &e.name,
            Element::Check(e) | Element::Relief(e) => &e.name,
            Element::Compensator(e) => &e.name,
            Element::Valve(e) => &e.name,
            Element::Pump(e) => &e.name,
            Element::Accumulator(e) => &e.name,
            Element::Cylinder(e) => &e.name,
            Element::Motor(e) => &e.name,
        }
    }

    /// Number of internal continuous states.
    pub fn n_states(&self) -> usize {
        match self {
            Element::Valve(_) => 2,
            Element::Pump(_) => 1,
            Element::Accumulator(_) => 1,
            _ => 0,
        }
    }
}

/// A hydraulic circuit with its state layout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Circuit {
    /// Circuit name (e.g. "luffing").
    pub name: String,
    /// The fluid filling the circuit.
    pub fluid: Fluid,
    /// Orifice law shared by the circuit's restrictions.
    pub law: OrificeLaw,
    /// Nodes.
    pub nodes: Vec<Node>,
    /// Elements.
    pub elements: Vec<Element>,
    /// Index into the global state vector of each node pressure (`None` for boundaries).
    pub node_state: Vec<Option<usize>>,
    /// Index into the global state vector of each element's first internal state.
    pub elem_state: Vec<usize>,
    /// Total states of this circuit.
    pub n_states: usize,
}

/// Per-element flow results of one evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElemFlow {
    /// Main mass flow [kg/s] (a→b; pump: into outlet; accumulator: into the bank; valve: sum
    /// over edges).
    pub mdot: f64,
    /// Volume flow at the upstream density [m³/s], same sign as `mdot`.
    pub q: f64,
    /// Valve edges only: volume flow through each edge [m³/s], indexed by `EdgeKind::index`.
    pub edge_q: [f64; 4],
    /// Dissipated power [W] (exact, from flow enthalpies; only filled when auditing).
    pub loss: f64,
    /// Power delivered to the circuit as a source [W] (pump, accumulator; when auditing).
    pub source: f64,
}

/// Preallocated work space of a circuit evaluation; also holds the results (node pressures,
/// densities, volumes, flows, actuator forces) of the last evaluation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HydScratch {
    /// Node pressures (gauge) [Pa].
    pub p: Vec<f64>,
    /// Node densities [kg/m³].
    pub rho: Vec<f64>,
    /// Node effective bulk moduli [Pa].
    pub beta: Vec<f64>,
    /// Node volumes [m³].
    pub vol: Vec<f64>,
    /// Node volume rates [m³/s].
    pub dvol: Vec<f64>,
    /// Net mass inflow per node [kg/s].
    pub mdot_net: Vec<f64>,
    /// Per-element results.
    pub elem: Vec<ElemFlow>,
    /// Net mass flow out of boundary (tank) nodes into the circuit [kg/s].
    pub tank_outflow: f64,
    /// Power the boundary nodes deliver to the circuit, `Σ ṁ_out·h(p)` [W] (an ideal pressure
    /// supply at a fixed pressure; a vented tank at 0 bar delivers none). Only when auditing.
    pub boundary_power: f64,
    /// Whether the boundary nodes' pressure, density and bulk modulus are filled in.
    pub boundaries_ready: bool,
    /// Whether the boundary nodes' enthalpy is filled in.
    pub boundary_h_ready: bool,
    /// Node specific flow enthalpies h(p) [J/kg] (filled when auditing).
    pub h: Vec<f64>,
    /// Mechanical power the fluid delivers to the actuators [W]: Σ p·dV/dt of moving chambers
    /// (= F·v of cylinders) plus T·ω of motors.
    pub work_power: f64,
}

/// Inputs of a circuit evaluation from outside the hydraulics.
#[derive(Clone, Copy, Debug)]
pub struct HydInputs<'a> {
    /// Actuator positions [m] (cylinder piston position per actuator index).
    pub actuator_pos: &'a [f64],
    /// Actuator velocities [m/s].
    pub actuator_vel: &'a [f64],
    /// Valve commands [-], indexed by `Valve43::command`.
    pub commands: &'a [f64],
}

impl Circuit {
    /// Assigns state indices starting at `offset`; returns the next free index.
    pub fn layout(&mut self, offset: usize) -> usize {
        let mut k = offset;
        self.node_state = self
            .nodes
            .iter()
            .map(|n| {
                if n.fixed_pressure.is_some() {
                    None
                } else {
                    k += 1;
                    Some(k - 1)
                }
            })
            .collect();
        self.elem_state = self
            .elements
            .iter()
            .map(|e| {
                let s = k;
                k += e.n_states();
                s
            })
            .collect();
        self.n_states = k - offset;
        k
    }

    /// A scratch sized for this circuit.
    pub fn scratch(&self) -> HydScratch {
        let n = self.nodes.len();
        HydScratch {
            p: vec![0.0; n],
            rho: vec![0.0; n],
            beta: vec![0.0; n],
            vol: vec![0.0; n],
            dvol: vec![0.0; n],
            mdot_net: vec![0.0; n],
            elem: vec![ElemFlow::default(); self.elements.len()],
            tank_outflow: 0.0,
            boundary_power: 0.0,
            work_power: 0.0,
            boundaries_ready: false,
            boundary_h_ready: false,
            h: vec![0.0; n],
        }
    }

    /// Index of the node called `name`.
    pub fn node_index(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// Index of the element called `name`.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name() == name)
    }

    #[inline]
    fn restriction(
        &self,
        s: &mut HydScratch,
        a: usize,
        b: usize,
        area: f64,
        audit: bool,
    ) -> ElemFlow {
        let rho = 0.5 * (s.rho[a] + s.rho[b]);
        let dp = s.p[a] - s.p[b];
        let mdot = self.law.mass_flow(area, rho, self.fluid.viscosity, dp);
        self.book(s, a, b, mdot, audit)
    }

    /// Books a mass flow `mdot` [kg/s] from node a to node b: node balances, upstream volume
    /// flow and (auditing) the exact dissipated power `ṁ·(h_a − h_b)`.
    #[inline]
    fn book(&self, s: &mut HydScratch, a: usize, b: usize, mdot: f64, audit: bool) -> ElemFlow {
        s.mdot_net[a] -= mdot;
        s.mdot_net[b] += mdot;
        let up = if mdot >= 0.0 { a } else { b };
        let mut f = ElemFlow {
            mdot,
            q: mdot / s.rho[up],
            ..Default::default()
        };
        if audit {
            f.loss = mdot * (s.h[a] - s.h[b]);
        }
        f
    }

    /// Evaluates the circuit at state `x`: node pressures, flows, element state derivatives
    /// (written into `dx` at the circuit's state indices). With `audit`, also the exact loss and
    /// source powers per element.
    pub fn eval(
        &self,
        x: &[f64],
        inp: &HydInputs,
        s: &mut HydScratch,
        dx: &mut [f64],
        audit: bool,
    ) {
        for (i, n) in self.nodes.iter().enumerate() {
            let p = match (n.fixed_pressure, self.node_state[i]) {
                // boundary nodes never change: their fluid state is computed once per scratch
                (Some(_), _) if s.boundaries_ready => None,
                (Some(p), _) => Some(p),
                (None, Some(k)) => Some(x[k]),
                (None, None) => Some(0.0),
            };
            if let Some(p) = p {
                s.p[i] = p;
                let (rho, beta) = self.fluid.state(p);
                s.rho[i] = rho;
                s.beta[i] = beta;
                if audit {
                    s.h[i] = self.fluid.enthalpy(p);
                }
            } else if audit && !s.boundary_h_ready {
                s.h[i] = self.fluid.enthalpy(s.p[i]);
            }
            s.vol[i] = n.volume;
            s.dvol[i] = 0.0;
            s.mdot_net[i] = 0.0;
        }
        s.boundaries_ready = true;
        s.boundary_h_ready |= audit;
        s.work_power = 0.0;
        // chamber volumes first: they belong to the nodes
        for e in &self.elements {
            if let Element::Cylinder(c) = e {
                let (v, dv) =
                    c.chambers(inp.actuator_pos[c.actuator], inp.actuator_vel[c.actuator]);
                s.vol[c.a] += v[0];
                s.vol[c.b] += v[1];
                s.dvol[c.a] += dv[0];
                s.dvol[c.b] += dv[1];
            }
        }
        for (ei, e) in self.elements.iter().enumerate() {
            let k = self.elem_state[ei];
            let f = match e {
                Element::Orifice(o) => self.restriction(s, o.a, o.b, o.area, audit),
                Element::Check(v) | Element::Relief(v) => {
                    let area = v.area(s.p[v.a] - s.p[v.b]);
                    self.restriction(s, v.a, v.b, area, audit)
                }
                Element::Compensator(c) => {
                    let area = c.area(s.p[c.x] - c.control_pressure(&s.p));
                    self.restriction(s, c.a, c.b, area, audit)
                }
                Element::Valve(v) => {
                    let xs = x[k];
                    let vs = x[k + 1];
                    dx[k] = vs;
                    dx[k + 1] = v.spool_accel(xs, vs, inp.commands[v.command]);
                    let mut tot = ElemFlow::default();
                    for (kind, edge) in &v.edges {
                        let area = Valve43::edge_area(*kind, edge, xs);
                        let f = match edge.compensator {
                            None => self.restriction(s, edge.from, edge.to, area, audit),
                            Some(pc) => {
                                let (a, b) = (edge.from, edge.to);
                                let rho = 0.5 * (s.rho[a] + s.rho[b]);
                                let dp = valve43::compensated_dp(s.p[a] - s.p[b], pc);
                                let mdot = self.law.mass_flow(area, rho, self.fluid.viscosity, dp);
                                self.book(s, a, b, mdot, audit)
                            }
                        };
                        tot.mdot += f.mdot;
                        tot.q += f.q;
                        tot.edge_q[kind.index()] = f.q;
                        tot.loss += f.loss;
                    }
                    tot
                }
                Element::Pump(pu) => {
                    let z = x[k];
                    let p_out = s.p[pu.out];
                    dx[k] = (pu.regulator(p_out) - z) / pu.tau;
                    let q = pu.geometric_flow(z) - pu.leakage(p_out);
                    let mdot = s.rho[pu.suction] * q;
                    s.mdot_net[pu.suction] -= mdot;
                    s.mdot_net[pu.out] += mdot;
                    let mut f = ElemFlow {
                        mdot,
                        q,
                        ..Default::default()
                    };
                    if audit {
                        f.source = mdot * (s.h[pu.out] - s.h[pu.suction]);
                    }
                    f
                }
                Element::Accumulator(a) => {
                    let vf = x[k];
                    let pa = a.pressure(vf);
                    let area = a.effective_inlet_area(vf);
                    let n = a.node;
                    let rho_n = s.rho[n];
                    let rho = 0.5 * (rho_n + a.fluid_density);
                    let dp = s.p[n] - pa;
                    let mdot = self.law.mass_flow(area, rho, self.fluid.viscosity, dp);
                    s.mdot_net[n] -= mdot;
                    dx[k] = mdot / a.fluid_density;
                    let mut f = ElemFlow {
                        mdot,
                        q: mdot / if mdot >= 0.0 { rho_n } else { a.fluid_density },
                        ..Default::default()
                    };
                    if audit {
                        let hn = s.h[n];
                        let ha = self.fluid.enthalpy(pa);
                        f.loss = mdot * (hn - ha);
                        f.source = -mdot * ha;
                    }
                    f
                }
                Element::Cylinder(c) => {
                    let r = self.restriction_laminar(s, c.a, c.b, c.leakage, audit);
                    let v = inp.actuator_vel[c.actuator];
                    s.work_power += c.force(s.p[c.a], s.p[c.b]) * v;
                    r
                }
                Element::Motor(mo) => {
                    let w = inp.actuator_vel[mo.actuator];
                    let md = mo.mass_flow(w, s.rho[mo.a], s.rho[mo.b]);
                    let shaft = mo.torque(s.p[mo.a], s.p[mo.b]) * w;
                    s.work_power += shaft;
                    let disp = self.book(s, mo.a, mo.b, md, audit);
                    let leak = self.restriction_laminar(s, mo.a, mo.b, mo.leakage, audit);
                    ElemFlow {
                        mdot: disp.mdot + leak.mdot,
                        q: disp.q + leak.q,
                        // the displacement flow's enthalpy drop minus the shaft power (second
                        // order, motor.rs) plus the leakage's dissipation
                        loss: if audit {
                            disp.loss - shaft + leak.loss
                        } else {
                            0.0
                        },
                        ..Default::default()
                    }
                }
            };
            s.elem[ei] = f;
        }
        s.tank_outflow = 0.0;
        s.boundary_power = 0.0;
        for i in 0..self.nodes.len() {
            match self.node_state[i] {
                Some(k) => {
                    dx[k] =
                        s.beta[i] / (s.rho[i] * s.vol[i]) * (s.mdot_net[i] - s.rho[i] * s.dvol[i]);
                }
                None => {
                    s.tank_outflow -= s.mdot_net[i];
                    if audit {
                        s.boundary_power -= s.mdot_net[i] * s.h[i];
                    }
                }
            }
        }
    }

    #[inline]
    fn restriction_laminar(
        &self,
        s: &mut HydScratch,
        a: usize,
        b: usize,
        g: f64,
        audit: bool,
    ) -> ElemFlow {
        let rho = 0.5 * (s.rho[a] + s.rho[b]);
        let mdot = rho * g * (s.p[a] - s.p[b]);
        self.book(s, a, b, mdot, audit)
    }

    /// Shaft torque [N·m] of motor element `ei` from the last evaluation.
    pub fn motor_torque(&self, s: &HydScratch, ei: usize) -> f64 {
        match &self.elements[ei] {
            Element::Motor(mo) => mo.torque(s.p[mo.a], s.p[mo.b]),
            _ => 0.0,
        }
    }

    /// Force [N] of cylinder element `ei` from the last evaluation.
    pub fn cylinder_force(&self, s: &HydScratch, ei: usize) -> f64 {
        match &self.elements[ei] {
            Element::Cylinder(c) => c.force(s.p[c.a], s.p[c.b]),
            _ => 0.0,
        }
    }

    /// Total fluid mass [kg] in the state nodes and accumulators (after an evaluation at `x`).
    pub fn fluid_mass(&self, x: &[f64], s: &HydScratch) -> f64 {
        let mut m = 0.0;
        for i in 0..self.nodes.len() {
            if self.node_state[i].is_some() {
                m += s.rho[i] * s.vol[i];
            }
        }
        for (ei, e) in self.elements.iter().enumerate() {
            if let Element::Accumulator(a) = e {
                m += a.fluid_density * x[self.elem_state[ei]].max(0.0);
            }
        }
        m
    }

    /// Elastic energy stored in the compressed fluid of the state nodes [J].
    pub fn stored_energy(&self, s: &HydScratch) -> f64 {
        let mut e = 0.0;
        for i in 0..self.nodes.len() {
            if self.node_state[i].is_some() {
                e += s.rho[i] * s.vol[i] * self.fluid.internal_energy(s.p[i]);
            }
        }
        e
    }
}
