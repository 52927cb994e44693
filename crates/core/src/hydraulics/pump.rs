//! Pressure-compensated variable-displacement pump (thesis §5.2.4, eq. 6.25; Simscape
//! "Variable-Displacement Pressure-Compensated Pump"): full displacement below the regulation
//! start pressure, displacement falling to zero over the regulation range, so the outlet
//! cannot exceed `p_set + p_reg`. The swash plate follows the static regulator through a
//! first-order lag (Hopsan's pressure-controlled pump has a full-stroke time of 0.12-0.15 s).

use super::orifice::smoothstep;
use serde::{Deserialize, Serialize};

/// A pressure-compensated pump from a suction (tank) node to an outlet node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pump {
    /// Element name.
    pub name: String,
    /// Suction node index.
    pub suction: usize,
    /// Outlet node index.
    pub out: usize,
    /// Maximum displacement [m³/rad].
    pub displacement: f64,
    /// Shaft speed [rad/s].
    pub speed: f64,
    /// Outlet pressure where the displacement starts to reduce [Pa].
    pub p_set: f64,
    /// Regulation range: zero displacement at `p_set + p_reg` [Pa].
    pub p_reg: f64,
    /// Swash-plate time constant [s].
    pub tau: f64,
    /// Volumetric efficiency at the regulation pressure [-] (internal leakage ∝ pressure).
    pub vol_efficiency: f64,
}

impl Pump {
    /// Steady-state displacement fraction [0, 1] at outlet pressure `p` [Pa].
    #[inline]
    pub fn regulator(&self, p: f64) -> f64 {
        1.0 - smoothstep((p - self.p_set) / self.p_reg)
    }

    /// Geometric volume flow [m³/s] at displacement fraction `z`.
    #[inline]
    pub fn geometric_flow(&self, z: f64) -> f64 {
        z.clamp(0.0, 1.0) * self.displacement * self.speed
    }

    /// Internal leakage [m³/s] at outlet pressure `p` [Pa].
    #[inline]
    pub fn leakage(&self, p: f64) -> f64 {
        (1.0 - self.vol_efficiency) * self.displacement * self.speed * p.max(0.0) / self.p_set
    }
}
