//! Check valve and pressure relief valve: restrictions whose area opens with the pressure drop
//! across them (thesis §5.2.7, Simscape check valve: area rises from leakage at the cracking
//! pressure to its maximum at the fully-open pressure; here with a C¹ smooth step).

use super::orifice::smoothstep;
use serde::{Deserialize, Serialize};

/// A pressure-opened restriction from node `a` to node `b`: check valve (set = cracking
/// pressure) or relief valve (set = relief setting). It opens when `p_a − p_b` exceeds `p_set`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PressureValve {
    /// Element name.
    pub name: String,
    /// Inlet node index.
    pub a: usize,
    /// Outlet node index.
    pub b: usize,
    /// Fully open area [m²].
    pub area_max: f64,
    /// Leakage area when closed [m²].
    pub area_leak: f64,
    /// Opening (cracking / relief) pressure difference [Pa].
    pub p_set: f64,
    /// Additional pressure difference to open fully [Pa].
    pub p_reg: f64,
}

impl PressureValve {
    /// Open area [m²] for the pressure drop `dp = p_a − p_b` [Pa].
    #[inline]
    pub fn area(&self, dp: f64) -> f64 {
        self.area_leak
            + (self.area_max - self.area_leak) * smoothstep((dp - self.p_set) / self.p_reg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_below_cracking_open_above() {
        let v = PressureValve {
            name: "cv".into(),
            a: 0,
            b: 1,
            area_max: 1e-3,
            area_leak: 1e-10,
            p_set: 5e5,
            p_reg: 2e5,
        };
        assert_eq!(v.area(-1e5), 1e-10);
        assert_eq!(v.area(4.9e5), 1e-10);
        assert!((v.area(6e5) - (1e-10 + (1e-3 - 1e-10) * 0.5)).abs() < 1e-15);
        assert_eq!(v.area(8e5), 1e-3);
    }
}
