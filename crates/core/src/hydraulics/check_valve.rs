//! Check valve: a poppet restriction whose area opens with the pressure drop across it
//! (thesis §5.2.7; Simscape check valve: the area rises from its leakage at the cracking
//! pressure to its maximum at the fully-open pressure; here with the C¹ smooth step of
//! `law.rs`). Flow from `a` (inlet) to `b` (outlet) when `p_a − p_b` exceeds the cracking
//! pressure. The poppet law [`PressureValve`] is shared with the relief valve.
//!
//! Parameters: `from`, `to` (nodes), `cracking_pressure`, `opening_range`, `nominal_flow` at
//! `nominal_pressure_drop`, optional `leak_area` (default 0: a seated poppet is leak-free,
//! and a closed valve then costs no orifice evaluation).

use super::component::{ComponentSignal, Eval, ParamReader};
use super::law::smoothstep;
use super::ElemFlow;
use crate::dim::Dim;
use crate::signals::units;
use serde::{Deserialize, Serialize};

/// A pressure-opened restriction from node `a` to node `b`: it opens when `p_a − p_b` exceeds
/// `p_set`, fully at `p_set + p_reg`.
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
    /// Opening pressure drop (cracking pressure, relief setting) [Pa].
    pub p_set: f64,
    /// Pressure rise from opening to fully open [Pa].
    pub p_reg: f64,
}

impl PressureValve {
    /// Open area [m²] at pressure drop `dp` = p_a − p_b [Pa]:
    /// `A_leak + (A_max − A_leak)·smoothstep((dp − p_set)/p_reg)`.
    #[inline]
    pub fn area(&self, dp: f64) -> f64 {
        self.area_leak
            + (self.area_max - self.area_leak) * smoothstep((dp - self.p_set) / self.p_reg)
    }

    /// The poppet's flow, booked.
    #[inline]
    pub fn eval(&self, e: &mut Eval) -> ElemFlow {
        let area = self.area(e.s.p[self.a] - e.s.p[self.b]);
        e.restriction(self.a, self.b, area)
    }

    /// Reads a poppet valve whose opening pressure is at `set` and its range at `range`.
    pub fn parse<R: ParamReader>(
        name: String,
        r: &R,
        set: &str,
        range: &str,
    ) -> Result<Self, R::Error> {
        Ok(PressureValve {
            name,
            a: r.node("from")?,
            b: r.node("to")?,
            area_max: r.area("nominal_flow", "nominal_pressure_drop")?,
            area_leak: r.num_or("leak_area", Dim::Area, 0.0)?,
            p_set: r.nonneg(set, Dim::Pressure)?,
            p_reg: r.pos(range, Dim::Pressure)?,
        })
    }

    /// Its signals (flow and dissipated power), for either valve type.
    pub fn signals<C>() -> Vec<ComponentSignal<C>> {
        vec![
            ComponentSignal {
                name: "flow",
                unit: units::M3_S,
                description: "volume flow inlet → outlet (upstream density)",
                read: |_, f, _, _| f.q,
            },
            ComponentSignal {
                name: "loss",
                unit: units::W,
                description: "power dissipated (audited evaluations only)",
                read: |_, f, _, _| f.loss,
            },
        ]
    }
}

/// Declares a poppet-valve component: a newtype over [`PressureValve`] with its type name and
/// the keys of its opening pressure and range (the check valve here, the relief valve in
/// `relief_valve.rs`).
macro_rules! poppet_component {
    ($(#[$doc:meta])* $ty:ident, $type_name:literal, $set:literal, $range:literal) => {
        $(#[$doc])*
        #[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $ty(pub $crate::hydraulics::check_valve::PressureValve);

        impl $crate::hydraulics::component::Component for $ty {
            const TYPE: &'static str = $type_name;

            fn name(&self) -> &str {
                &self.0.name
            }

            fn nodes(&self) -> Vec<usize> {
                vec![self.0.a, self.0.b]
            }

            #[inline]
            fn eval(
                &self,
                e: &mut $crate::hydraulics::component::Eval,
                _x: &[f64],
                _dx: &mut [f64],
            ) -> $crate::hydraulics::ElemFlow {
                self.0.eval(e)
            }

            fn parse<R: $crate::hydraulics::component::ParamReader>(
                name: String,
                r: &R,
            ) -> Result<Self, R::Error> {
                $crate::hydraulics::check_valve::PressureValve::parse(name, r, $set, $range).map($ty)
            }

            fn signals() -> Vec<$crate::hydraulics::component::ComponentSignal<Self>> {
                $crate::hydraulics::check_valve::PressureValve::signals()
            }
        }
    };
}
pub(crate) use poppet_component;

poppet_component!(
    /// A check valve.
    CheckValve,
    "check",
    "cracking_pressure",
    "opening_range"
);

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
