//! Everything that changes while stepping: the state vector, the integrator's memory, the PLC's
//! memory and held outputs, the telescoping drive's delay line, and scratch space.
//! `Data` is `Clone`: a clone is a complete snapshot, and a run continued from it is
//! bit-identical to the uninterrupted run.

use crate::control::{PlcState, SetPoints};
use crate::mechanics::MechWork;
use crate::model::Model;
use crate::solver::SolverState;

/// Running energy and mass audit (trapezoidal integrals over recorded instants).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Audit {
    /// Time of the last update [s].
    pub t: f64,
    /// Whether `t` and the last powers are valid.
    pub primed: bool,
    /// Last (pump, accumulator, losses, work, tank outflow) rates.
    pub last: [f64; 5],
    /// Energy delivered by the pumps of every circuit [J].
    pub pump: f64,
    /// Energy delivered by the accumulators of every circuit [J].
    pub accumulator: f64,
    /// Energy dissipated in restrictions of every circuit [J].
    pub losses: f64,
    /// Work done on the actuators (pistons, motor shafts) [J].
    pub work: f64,
    /// Mass drawn from the tanks [kg].
    pub tank_mass: f64,
}

/// A fixed delay of a sampled signal by a whole number of steps (ring buffer).
#[derive(Clone, Debug, PartialEq)]
pub struct DelayLine {
    buf: Vec<f64>,
    pos: usize,
}

impl DelayLine {
    /// A delay of `steps` steps (0 = none), initially holding zeros.
    pub fn new(steps: usize) -> Self {
        Self {
            buf: vec![0.0; steps],
            pos: 0,
        }
    }

    /// Feeds this step's value; returns the value of `steps` steps ago.
    pub fn push(&mut self, v: f64) -> f64 {
        if self.buf.is_empty() {
            return v;
        }
        let out = std::mem::replace(&mut self.buf[self.pos], v);
        self.pos = (self.pos + 1) % self.buf.len();
        out
    }
}

/// The mutable simulation data.
#[derive(Clone, Debug)]
pub struct Data {
    /// Step counter n; `time = n·dt`.
    pub step: u64,
    /// Simulation time [s].
    pub time: f64,
    /// Continuous state.
    pub x: Vec<f64>,
    /// Integrator memory.
    pub solver: SolverState,
    /// PLC memory.
    pub plc: PlcState,
    /// Set points waiting for the output latency, oldest first.
    pub pending: Vec<SetPoints>,
    /// Set points applied to the plant now.
    pub applied: SetPoints,
    /// Delay line of the drum speed command [m/s].
    pub tls_delay: DelayLine,
    /// Drum payout speed now [m/s].
    pub drum_speed: f64,
    /// Delay line of the slewing speed command [rad/s].
    pub slew_delay: DelayLine,
    /// Slewing speed now [rad/s].
    pub slew_speed: f64,
    /// Winch brake anchor [m] (`None` = released); hydraulic telescoping drive only.
    pub tls_brake: Option<f64>,
    /// Slewing brake anchor [rad] (`None` = released); hydraulic slewing drive only.
    pub slew_brake: Option<f64>,
    /// Time the telescoping and slewing set points have been zero [s] (brake apply delay).
    pub zero_time: [f64; 2],
    /// Brake release sequence per drive (telescoping, slewing): the pre-torque valve command
    /// while the motor takes over the load from the applied brake, and the time spent so far.
    pub releasing: [Option<(f64, f64)>; 2],
    /// Plant inputs of the last step (to detect jumps for the integrator).
    pub last_inputs: crate::sim::PlantInputs,
    /// Drum encoder calibration: reading = payout + offset [m].
    pub tls_encoder_offset: f64,
    /// Whether AMC is suppressed (settling phase).
    pub settling: bool,
    /// Energy and mass audit.
    pub audit: Audit,
    /// MRU model state (when the model has one).
    pub mru: Option<crate::sensors::MruState>,
    /// The MRU's output now (what the PLC reads) and its validity.
    pub mru_out: (crate::motion::Pose, bool),
    /// Fluid mass in the circuit at t = 0 [kg].
    pub mass0: f64,
    /// Stored elastic fluid energy at t = 0 [J].
    pub stored0: f64,
    pub(crate) hyd: crate::sim::PlantScratch,
    pub(crate) mech: MechWork,
    pub(crate) dx: Vec<f64>,
}

impl Data {
    /// A complete copy of the state (snapshot).
    pub fn snapshot(&self) -> Data {
        self.clone()
    }

    /// Restores a snapshot taken from a run of the same model.
    pub fn restore(&mut self, m: &Model, snap: &Data) -> crate::Result<()> {
        if snap.x.len() != m.n_states {
            return Err(crate::Error::InvalidInput {
                signal: "snapshot".into(),
                reason: format!("has {} states, the model {}", snap.x.len(), m.n_states),
            });
        }
        *self = snap.clone();
        Ok(())
    }
}
