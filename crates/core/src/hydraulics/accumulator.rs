//! Gas-charged bladder accumulator bank (thesis §5.2.5, eq. 6.27-6.28; Simscape gas-charged
//! accumulator). The gas follows the polytropic law in absolute pressure,
//! `p_g = p₀·(V_T/(V_T − V_F))ⁿ`, with precharge p₀ at empty fluid chamber. When the bank runs
//! empty (V_F → 0) the bladder closes the anti-extrusion poppet: the inlet area goes to zero over
//! a small fluid volume instead of a stiff pressure stop. The fluid in the bank is taken at the
//! constant density of the precharge pressure, so its mass is `ρ_acc·V_F` exactly.

use super::orifice::smoothstep;
use crate::fluid::P_ATM;
use serde::{Deserialize, Serialize};

/// A bank of identical accumulators connected to one node through one inlet restriction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Accumulator {
    /// Element name.
    pub name: String,
    /// Node index the bank connects to.
    pub node: usize,
    /// Total gas + fluid volume of the whole bank [m³].
    pub volume: f64,
    /// Gas precharge pressure (gauge, at the operating temperature) [Pa].
    pub precharge: f64,
    /// Polytropic index of the gas [-] (1.4 adiabatic, 1.0 isothermal).
    pub polytropic_index: f64,
    /// Inlet (port + piping) open area of the bank [m²].
    pub inlet_area: f64,
    /// Fluid density inside the bank [kg/m³] (the fluid's density at the precharge pressure).
    pub fluid_density: f64,
}

impl Accumulator {
    /// Gas (= fluid, when not empty) pressure, gauge [Pa], at fluid volume `vf` [m³].
    #[inline]
    pub fn pressure(&self, vf: f64) -> f64 {
        let vf = vf.max(0.0);
        let vg = (self.volume - vf).max(1e-6 * self.volume);
        (self.precharge + P_ATM) * (self.volume / vg).powf(self.polytropic_index) - P_ATM
    }

    /// Gas volume [m³] at fluid volume `vf` [m³].
    pub fn gas_volume(&self, vf: f64) -> f64 {
        self.volume - vf.max(0.0)
    }

    /// Fluid volume [m³] at which the gas pressure is `p` (gauge) [Pa] (inverse of `pressure`).
    pub fn fluid_volume_at(&self, p: f64) -> f64 {
        if p <= self.precharge {
            return 0.0;
        }
        let ratio = ((self.precharge + P_ATM) / (p + P_ATM)).powf(1.0 / self.polytropic_index);
        self.volume * (1.0 - ratio)
    }

    /// Effective inlet area [m²]: closes smoothly over the last 0.1 % of the bank volume as it
    /// empties (poppet).
    #[inline]
    pub fn effective_inlet_area(&self, vf: f64) -> f64 {
        let band = 1e-3 * self.volume;
        self.inlet_area * (1e-6 + (1.0 - 1e-6) * smoothstep(vf / band))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adiabatic_law_and_inverse() {
        let a = Accumulator {
            name: "acc".into(),
            node: 0,
            volume: 0.1,
            precharge: 150e5,
            polytropic_index: 1.4,
            inlet_area: 1e-3,
            fluid_density: 870.0,
        };
        // p1·V1^κ = p2·V2^κ (thesis eq. 6.27) in absolute pressure
        for &p in &[160e5, 200e5, 300e5] {
            let vf = a.fluid_volume_at(p);
            let vg = a.gas_volume(vf);
            let lhs = (p + P_ATM) * vg.powf(1.4);
            let rhs = (150e5 + P_ATM) * 0.1f64.powf(1.4);
            assert!((lhs - rhs).abs() / rhs < 1e-12);
            assert!((a.pressure(vf) - p).abs() < 1e-3);
        }
        assert_eq!(a.pressure(-0.01), 150e5);
    }
}
