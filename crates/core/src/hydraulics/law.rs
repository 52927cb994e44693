//! The regularised orifice law shared by every restriction (orifices, valve edges, compensators, check
//! and relief valves, accumulator inlets).
//!
//! Mass flow through an orifice of area A (thesis eq. 6.16 written for mass flow, as the
//! Simscape isothermal-liquid orifice):
//!
//! ```text
//! ṁ = C_d·A·√(2ρ̄)·Δp / (Δp² + p_cr²)^¼
//! ```
//!
//! which is turbulent (`ṁ ∝ √Δp`) for `|Δp| ≫ p_cr` and laminar (`ṁ ∝ Δp`) below. The
//! transition pressure comes from the critical Reynolds number (thesis eq. 6.18, 6.22),
//! `p_cr,Re = ρ/2·(Re_cr·ν/(C_d·D_H))²` with `D_H = √(4A/π)`, and is floored by a
//! regularisation pressure `p_floor` so that the slope at Δp = 0 stays finite for large open
//! areas, where the physical p_cr is a fraction of a pascal and would make Newton iterations
//! fail (`docs/model.md` §Orifice law, which derives the stiffness the floor removes; the law is
//! that of the Simscape Variable Area Hydraulic Orifice block, MathWorks documentation):
//! `p_cr = √(p_cr,Re² + p_floor²)`.

use serde::{Deserialize, Serialize};

/// Parameters of the orifice law common to a circuit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrificeLaw {
    /// Discharge coefficient C_d [-] (thesis §5.2.3: 0.7).
    pub cd: f64,
    /// Critical Reynolds number of the laminar/turbulent transition [-] (Simscape default 12).
    pub re_crit: f64,
    /// Regularisation floor of the transition pressure [Pa].
    pub p_floor: f64,
}

impl OrificeLaw {
    /// Mass flow [kg/s] from side a to side b through area `area` [m²] for the pressure drop
    /// `dp = p_a − p_b` [Pa], mean density `rho` [kg/m³], kinematic viscosity `nu` [m²/s].
    #[inline]
    pub fn mass_flow(&self, area: f64, rho: f64, nu: f64, dp: f64) -> f64 {
        if area <= 0.0 {
            return 0.0;
        }
        let p_cr = self.p_crit(area, rho, nu);
        self.cd * area * (2.0 * rho).sqrt() * dp / (dp * dp + p_cr * p_cr).sqrt().sqrt()
    }

    /// Transition pressure p_cr [Pa] for area `area` [m²].
    #[inline]
    pub fn p_crit(&self, area: f64, rho: f64, nu: f64) -> f64 {
        // p_cr,Re = ρ/2·(Re_cr·ν/(C_d·D_H))² with D_H² = 4A/π, without the square roots:
        // ρ·Re_cr²·ν²·π/(8·C_d²·A)
        let k = self.re_crit * nu / self.cd;
        let p_re = rho * k * k * (std::f64::consts::PI / 8.0) / area;
        (p_re * p_re + self.p_floor * self.p_floor).sqrt()
    }

    /// Area [m²] that passes volume flow `q_nom` [m³/s] at the fully turbulent pressure drop
    /// `dp_nom` [Pa] with density `rho_ref` [kg/m³]: the data-sheet parameterisation
    /// (`q = C_d·A·√(2Δp/ρ)`, thesis eq. 6.23).
    pub fn area_for(&self, q_nom: f64, dp_nom: f64, rho_ref: f64) -> f64 {
        q_nom / (self.cd * (2.0 * dp_nom / rho_ref).sqrt())
    }
}

/// C¹ smooth step: 0 for u ≤ 0, 1 for u ≥ 1, 3u² − 2u³ between.
#[inline]
pub fn smoothstep(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u >= 1.0 {
        1.0
    } else {
        u * u * (3.0 - 2.0 * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> OrificeLaw {
        OrificeLaw {
            cd: 0.7,
            re_crit: 12.0,
            p_floor: 0.3e5,
        }
    }

    #[test]
    fn turbulent_limit_matches_bernoulli() {
        let l = law();
        let rho = 870.0;
        let a = 2.84e-4;
        let dp = 25e5;
        let q = l.mass_flow(a, rho, 32e-6, dp) / rho;
        let q_bern = 0.7 * a * (2.0 * dp / rho).sqrt();
        // (dp²+pcr²)^¼ differs from √dp by ≈ pcr²/(4dp²) = 3.6e-5 relative
        assert!((q - q_bern).abs() / q_bern < 1e-4, "{q} {q_bern}");
    }

    #[test]
    fn laminar_near_zero_is_linear_and_odd() {
        let l = law();
        let f = |dp| l.mass_flow(1e-4, 870.0, 32e-6, dp);
        assert!((f(10.0) + f(-10.0)).abs() < 1e-15);
        let r = f(20.0) / f(10.0);
        assert!((r - 2.0).abs() < 1e-4, "{r}");
    }

    #[test]
    fn thesis_valve_area_from_nominal_flow() {
        // Seed-notes erratum: 0.01507 m³/s with C_d 0.7, 25 bar and 961.4 kg/m³ gives 2.99e-4 m²
        let a = law().area_for(0.015072, 25e5, 961.446);
        assert!((a - 2.99e-4).abs() < 0.01e-4, "{a}");
    }

    #[test]
    fn transition_pressure_from_the_hydraulic_diameter() {
        // thesis eq. 6.18, 6.22 written out: D_H = √(4A/π), u = Re·ν/(C_d·D_H), ρu²/2
        let l = law();
        for &(a, rho, nu) in &[
            (1e-4, 870.0, 32e-6),
            (2.84e-4, 900.0, 46e-6),
            (1e-9, 860.0, 1e-5),
        ] {
            let d_h = (4.0f64 * a / std::f64::consts::PI).sqrt();
            let u = 12.0 * nu / (0.7 * d_h);
            let p_re: f64 = 0.5 * rho * u * u;
            let expect = (p_re * p_re + 0.3e5f64 * 0.3e5).sqrt();
            assert!((l.p_crit(a, rho, nu) / expect - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn smoothstep_is_c1() {
        assert_eq!(smoothstep(-1.0), 0.0);
        assert_eq!(smoothstep(2.0), 1.0);
        assert!((smoothstep(0.5) - 0.5).abs() < 1e-15);
        let h = 1e-7;
        assert!((smoothstep(h) - 0.0).abs() < 1e-12);
        assert!(((smoothstep(1.0) - smoothstep(1.0 - h)) / h).abs() < 1e-5);
    }
}
