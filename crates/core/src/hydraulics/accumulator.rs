//! Gas-charged bladder accumulator bank (thesis §5.2.5, eq. 6.27-6.28; Simscape gas-charged
//! accumulator). The gas follows the polytropic law in absolute pressure,
//! `p_g = p₀·(V_T/(V_T − V_F))ⁿ`, with precharge p₀ at empty fluid chamber. When the bank runs
//! empty (V_F → 0) the bladder closes the anti-extrusion poppet: the area open to *outflow* goes
//! to zero over the last [`POPPET_BAND`] of the bank volume (at least [`POPPET_BAND_MIN`])
//! instead of a stiff pressure stop, and is exactly zero at V_F ≤ 0, so an empty bank delivers
//! nothing; *inflow* pushes the poppet open: the area opens smoothly (C¹) with the pressure
//! drop into the bank over [`POPPET_OPENING_DROP`] (HYDAC bladder accumulator data sheet: the
//! anti-extrusion valve closes when the bladder reaches the fluid port and opens with the
//! returning flow). The signal `empty` is 1 while the bank holds no
//! fluid, so a run can say when it emptied. The fluid in the bank is taken at the constant
//! density of the precharge pressure, so its mass is `ρ_acc·V_F` exactly.
//!
//! State: the fluid volume V_F [m³], `dV_F/dt = ṁ/ρ_acc` with ṁ the inflow through the inlet
//! (the orifice law between the node and the gas pressure, at the mean of the node's and the
//! bank's density). Energy: the bank delivers `−ṁ·h(p_g)` as a source (booked at the gas
//! pressure); the inlet dissipates `ṁ·(h_node − h(p_g))`.
//!
//! Parameters: `node`, `count`, `volume_each`, `precharge`, `polytropic_index`,
//! `inlet_nominal_flow` at `inlet_nominal_pressure_drop`.

use super::component::{Component, ComponentSignal, Eval, ParamReader};
use super::law::smoothstep;
use super::ElemFlow;
use crate::dim::Dim;
use crate::fluid::P_ATM;
use crate::signals::units;
use serde::{Deserialize, Serialize};

/// Fraction of the bank volume over which the poppet closes as the bank empties [-].
pub const POPPET_BAND: f64 = 1e-3;
/// Smallest closing band [m³]: 1 cm³, so that the poppet of a very small bank closes over a
/// volume that the implicit step resolves (the flow of one step of a full inlet is of this
/// order), and does not jump from open to shut within one step.
pub const POPPET_BAND_MIN: f64 = 1e-6;
/// Pressure drop into an empty bank over which the poppet opens fully [Pa]: 1 bar
/// (assumption: the poppet is held shut only by the bladder and a light spring; the value
/// keeps the opening smooth for the implicit step and is small against the 150 bar
/// precharge).
pub const POPPET_OPENING_DROP: f64 = 1e5;

/// Fraction of the poppet band below which the bank counts as empty (signal `empty`) [-]:
/// 1 %, where the poppet is shut to outflow but for 3·10⁻⁴ of the inlet (smoothstep(0.01)).
pub const EMPTY_FRACTION: f64 = 0.01;

/// Residual open fraction of the inlet area of the pre-existing closing law [-], which keeps
/// the node's Jacobian regular; it applies only while the bank holds fluid.
const RESIDUAL: f64 = 1e-6;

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

    /// Volume over which the poppet closes [m³]: [`POPPET_BAND`] of the bank, at least
    /// [`POPPET_BAND_MIN`].
    #[inline]
    pub fn poppet_band(&self) -> f64 {
        (POPPET_BAND * self.volume).max(POPPET_BAND_MIN)
    }

    /// Effective inlet area [m²] at fluid volume `vf` [m³] and pressure drop `dp` [Pa] from
    /// the node into the bank: open while the bank holds more than the poppet band; as it
    /// empties the poppet closes smoothly (C¹) and the area for outflow (`dp < 0`) is exactly
    /// zero at `vf ≤ 0`, while a drop into the bank opens it again (fully at
    /// [`POPPET_OPENING_DROP`]).
    #[inline]
    pub fn effective_inlet_area(&self, vf: f64, dp: f64) -> f64 {
        let u = vf / self.poppet_band();
        if u >= 1.0 {
            self.inlet_area * (RESIDUAL + (1.0 - RESIDUAL) * smoothstep(u))
        } else {
            let closing = smoothstep(u);
            let opening = smoothstep(dp / POPPET_OPENING_DROP);
            self.inlet_area * (closing + (1.0 - closing) * opening)
        }
    }

    /// Whether the bank is empty at fluid volume `vf` [m³]: less than [`EMPTY_FRACTION`] of
    /// the poppet band left, the poppet (all but) shut to outflow.
    #[inline]
    pub fn is_empty(&self, vf: f64) -> bool {
        vf < EMPTY_FRACTION * self.poppet_band()
    }
}

impl Component for Accumulator {
    const TYPE: &'static str = "accumulator";
    const STATES: &'static [&'static str] = &["fluid volume"];

    fn name(&self) -> &str {
        &self.name
    }

    fn nodes(&self) -> Vec<usize> {
        vec![self.node]
    }

    fn init(&self, p: &[f64], x: &mut [f64]) {
        x[0] = self.fluid_volume_at(p[self.node]);
    }

    fn atol(&self, atol: &mut [f64]) {
        // 1e-8 of the bank volume (at least of a litre): far below any delivered volume
        atol[0] = 1e-8 * self.volume.max(1e-3);
    }

    #[inline]
    fn eval(&self, e: &mut Eval, x: &[f64], dx: &mut [f64]) -> ElemFlow {
        let vf = x[0];
        let pa = self.pressure(vf);
        let n = self.node;
        let rho_n = e.s.rho[n];
        let rho = 0.5 * (rho_n + self.fluid_density);
        let dp = e.s.p[n] - pa;
        let area = self.effective_inlet_area(vf, dp);
        let mdot = e.law.mass_flow(area, rho, e.fluid.viscosity, dp);
        e.s.mdot_net[n] -= mdot;
        dx[0] = mdot / self.fluid_density;
        let mut f = ElemFlow {
            mdot,
            q: mdot
                / if mdot >= 0.0 {
                    rho_n
                } else {
                    self.fluid_density
                },
            ..Default::default()
        };
        if e.audit {
            let hn = e.s.h[n];
            let ha = e.fluid.enthalpy(pa);
            f.loss = mdot * (hn - ha);
            f.source = -mdot * ha;
        }
        f
    }

    fn parse<R: ParamReader>(name: String, r: &R) -> Result<Self, R::Error> {
        let node = r.node("node")?;
        let count = r.pos("count", Dim::Dimensionless)?;
        let pre = r.pos("precharge", Dim::Pressure)?;
        Ok(Accumulator {
            name,
            node,
            volume: count * r.pos("volume_each", Dim::Volume)?,
            precharge: pre,
            polytropic_index: r.pos("polytropic_index", Dim::Dimensionless)?,
            inlet_area: r.area("inlet_nominal_flow", "inlet_nominal_pressure_drop")?,
            fluid_density: r.fluid().rho(pre),
        })
    }

    fn signals() -> Vec<ComponentSignal<Self>> {
        vec![
            ComponentSignal {
                name: "gas_pressure",
                unit: units::PA,
                description: "gas pressure (gauge)",
                read: |c, _, x, _| c.pressure(x[0]),
            },
            ComponentSignal {
                name: "fluid_volume",
                unit: units::M3,
                description: "fluid stored in the bank",
                read: |_, _, x, _| x[0],
            },
            ComponentSignal {
                name: "gas_volume",
                unit: units::M3,
                description: "gas volume of the bank",
                read: |c, _, x, _| c.gas_volume(x[0]),
            },
            ComponentSignal {
                name: "discharge",
                unit: units::M3_S,
                description: "volume flow out of the bank (positive discharging)",
                read: |_, f, _, _| -f.q,
            },
            ComponentSignal {
                name: "empty",
                unit: units::ONE,
                description: "1 while the bank is empty (under 1 % of the poppet band left, the poppet shut to outflow), else 0",
                read: |c, _, x, _| if c.is_empty(x[0]) { 1.0 } else { 0.0 },
            },
            ComponentSignal {
                name: "power",
                unit: units::W,
                description: "power delivered to the circuit (audited evaluations only)",
                read: |_, f, _, _| f.source,
            },
        ]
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
