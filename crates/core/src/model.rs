//! The compiled, validated, SI-only model: everything that does not change while stepping.

use crate::control::PlcParams;
use crate::error::{Error, Result};
use crate::hydraulics::{Circuit, Element};
use crate::mechanics::MechParams;
use crate::motion::Excitation;
use crate::solver::NewtonOptions;
use serde::{Deserialize, Serialize};

/// Indices of the fixed part of the state vector.
pub mod sx {
    /// Luffing angle θ [rad].
    pub const THETA: usize = 0;
    /// Luffing rate θ̇ [rad/s].
    pub const THETA_D: usize = 1;
    /// Telescoping stroke s [m].
    pub const S: usize = 2;
    /// Telescoping rate ṡ [m/s].
    pub const S_D: usize = 3;
    /// Winch drum payout u [m].
    pub const U: usize = 4;
    /// Slew angle ψ [rad].
    pub const PSI: usize = 5;
    /// Slew rate ψ̇ [rad/s].
    pub const PSI_D: usize = 6;
    /// Number of mechanical states.
    pub const N: usize = 7;
}

/// Whether the base really moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Pedestal fixed; the motion reaches the PLC only as MRU signals.
    Quayside,
    /// The vessel (and so the pedestal) moves with the excitation.
    Offshore,
}

/// Run options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Simulation step [s].
    pub dt: f64,
    /// Log every n steps.
    pub log_every: u32,
    /// Simulated duration [s].
    pub duration: f64,
    /// Settling time before t = 0 with AMC off and no motion [s] (not logged).
    pub settle_time: f64,
    /// Newton settings.
    pub newton: NewtonOptions,
}

/// An ideal velocity-source drive with a delay (the telescoping winch, thesis §8.4, and for now
/// the slewing gear): speed = set point × max speed, delayed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VelocityDrive {
    /// Speed at 100 % set point [m/s or rad/s].
    pub max_speed: f64,
    /// Delay between set point and drum speed, in steps.
    pub delay_steps: usize,
    /// Time constant of the speed response after the delay [s] (used by the slewing drive;
    /// the telescoping drum follows its delayed set point exactly).
    pub time_constant: f64,
}

/// Start configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Initial {
    /// Slew angle [rad].
    pub slew: f64,
    /// Luffing angle [rad].
    pub luff: f64,
    /// Telescoping stroke [m].
    pub stroke: f64,
}

/// Roles of circuit nodes and elements that the PLC log and the summary name (App. B).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Roles {
    /// Pump outlet / supply node.
    pub supply: usize,
    /// Valve inlet node (after the meter-in compensator).
    pub valve_p: usize,
    /// Cylinder cap-side node.
    pub cap: usize,
    /// Cylinder rod-side node.
    pub rod: usize,
    /// Pump element.
    pub pump: usize,
    /// Accumulator element.
    pub accumulator: usize,
    /// Proportional valve element.
    pub valve: usize,
    /// Cylinder element.
    pub cylinder: usize,
}

/// Ambient values copied to the log (App. B).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ambient {
    /// Oil temperature [K].
    pub oil_temperature: f64,
    /// Air temperature [K].
    pub air_temperature: f64,
    /// Wind speed [m/s].
    pub wind_speed: f64,
}

/// Everything a simulation needs, compiled and validated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Name of the run (scenario or test id).
    pub name: String,
    /// Run options.
    pub opt: Options,
    /// Quayside or offshore.
    pub mode: Mode,
    /// Gravity [m/s²].
    pub gravity: f64,
    /// Mechanics.
    pub mech: MechParams,
    /// Active joints (slew, luff, telescope); inactive ones are locked.
    pub active: [bool; 3],
    /// Luffing hydraulic circuit.
    pub luffing: Circuit,
    /// Roles in the luffing circuit.
    pub roles: Roles,
    /// Telescoping drive.
    pub tls_drive: VelocityDrive,
    /// Slewing drive.
    pub slew_drive: VelocityDrive,
    /// PLC.
    pub plc: PlcParams,
    /// Vessel motion (offshore) or MRU signal (quayside).
    pub excitation: Excitation,
    /// MRU model between the true motion and the PLC; `None` = ideal (the PLC sees the
    /// excitation exactly).
    pub mru: Option<crate::sensors::MruParams>,
    /// Start configuration.
    pub initial: Initial,
    /// Ambient values for the log.
    pub ambient: Ambient,
    /// Absolute Newton tolerance per state.
    pub atol: Vec<f64>,
    /// Number of continuous states.
    pub n_states: usize,
}

fn bad(key: &str, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        key: key.into(),
        reason: reason.into(),
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, format!("must be a positive number, got {v}")))
    }
}

impl Model {
    /// Lays out the state vector and checks the model; fills `n_states` and `atol`.
    pub fn compile(mut self) -> Result<Self> {
        if let Some(p) = &self.mru {
            p.validate()?;
        }
        positive(
            "drives.slewing.time_constant",
            self.slew_drive.time_constant,
        )?;
        positive("simulation.dt", self.opt.dt)?;
        positive("simulation.duration", self.opt.duration)?;
        if self.opt.log_every == 0 {
            return Err(bad("output.log_interval", "must be at least one step"));
        }
        if self.plc.scan_steps == 0 {
            return Err(bad("controller.scan_time", "must be at least one step"));
        }
        positive("gravity", self.gravity)?;
        let m = &self.mech;
        positive("mechanics.boom.mass", m.boom.mass)?;
        positive("mechanics.telescope.mass", m.telescope.mass)?;
        positive("mechanics.luffing_cylinder.stroke", m.cyl_stroke)?;
        positive("mechanics.telescope.stroke", m.stroke_max)?;
        positive("mechanics.ropes.ea", m.ropes.ea)?;
        if !(0.0..=m.stroke_max).contains(&self.initial.stroke) {
            return Err(bad(
                "start.stroke",
                format!("must lie within 0..{} m", m.stroke_max),
            ));
        }
        let g0 = m.geometry.at(self.initial.luff);
        let x0 = g0.k - m.cyl_closed_length;
        if !(0.0..=m.cyl_stroke).contains(&x0) {
            return Err(bad(
                "start.luffing_angle",
                "puts the luffing cylinder beyond its stroke",
            ));
        }
        let n_nodes = self.luffing.nodes.len();
        for (i, e) in self.luffing.elements.iter().enumerate() {
            let ok = match e {
                Element::Orifice(o) => o.a < n_nodes && o.b < n_nodes,
                Element::Check(v) | Element::Relief(v) => v.a < n_nodes && v.b < n_nodes,
                Element::Compensator(c) => [c.a, c.b, c.x, c.y].iter().all(|&k| k < n_nodes),
                Element::Valve(v) => v
                    .edges
                    .iter()
                    .all(|(_, e)| e.from < n_nodes && e.to < n_nodes),
                Element::Pump(p) => p.out < n_nodes && p.suction < n_nodes,
                Element::Accumulator(a) => a.node < n_nodes,
                Element::Cylinder(c) => c.a < n_nodes && c.b < n_nodes,
            };
            if !ok {
                return Err(bad(
                    &format!("hydraulics.elements[{i}]"),
                    "refers to a node that does not exist",
                ));
            }
        }
        for (i, n) in self.luffing.nodes.iter().enumerate() {
            if n.fixed_pressure.is_none() && (n.volume.is_nan() || n.volume <= 0.0) {
                return Err(bad(
                    &format!("hydraulics.nodes[{i}].volume"),
                    "every state node needs a positive volume",
                ));
            }
        }
        let n = self.luffing.layout(crate::model::sx::N);
        self.n_states = n;
        let mut atol = vec![0.0; n];
        // Newton tolerances: ~1e-8 rad (0.2 µm at the tip), 100 Pa; see docs/integration.md
        atol[sx::THETA] = 1e-8;
        atol[sx::THETA_D] = 1e-7;
        atol[sx::S] = 1e-8;
        atol[sx::S_D] = 1e-7;
        atol[sx::U] = 1e-8;
        atol[sx::PSI] = 1e-8;
        atol[sx::PSI_D] = 1e-7;
        for k in self.luffing.node_state.iter().flatten() {
            atol[*k] = 100.0;
        }
        for (ei, e) in self.luffing.elements.iter().enumerate() {
            let k = self.luffing.elem_state[ei];
            match e {
                Element::Valve(_) => {
                    atol[k] = 1e-6;
                    atol[k + 1] = 1e-4;
                }
                Element::Pump(_) => atol[k] = 1e-6,
                Element::Accumulator(a) => atol[k] = 1e-8 * a.volume.max(1e-3),
                _ => {}
            }
        }
        self.atol = atol;
        Ok(self)
    }

    /// Name of state `i` (for error messages).
    pub fn state_name(&self, i: usize) -> String {
        const MECH: [&str; sx::N] = [
            "luffing angle",
            "luffing rate",
            "telescoping stroke",
            "telescoping rate",
            "drum payout",
            "slew angle",
            "slew rate",
        ];
        if i < sx::N {
            return MECH[i].into();
        }
        for (ni, k) in self.luffing.node_state.iter().enumerate() {
            if *k == Some(i) {
                return format!("pressure of node {}", self.luffing.nodes[ni].name);
            }
        }
        for (ei, e) in self.luffing.elements.iter().enumerate() {
            let k = self.luffing.elem_state[ei];
            if i >= k && i < k + e.n_states() {
                return format!("state {} of {}", i - k, e.name());
            }
        }
        format!("state {i}")
    }

    /// PLC scan period [s].
    pub fn scan_time(&self) -> f64 {
        self.plc.scan_steps as f64 * self.opt.dt
    }
}
