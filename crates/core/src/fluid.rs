//! Hydraulic fluid: density, effective bulk modulus and specific flow enthalpy as functions of
//! pressure, from one consistent liquid + entrained-air mixture model.
//!
//! The mixture (liquid with a gas fraction `α` at atmospheric pressure) occupies, per unit of
//! liquid volume at atmospheric pressure,
//!
//! ```text
//! v(p) = exp(−p/E) + α·(p_atm/(p_atm+p))^(1/n)
//! ```
//!
//! (liquid with constant bulk modulus E, gas compressed polytropically with index n; the form
//! used by Simscape's hydraulic fluid with entrained air). Density is `ρ(p) = ρ₀(1+α·ρ_g/ρ₀)/v(p)`
//! and the effective bulk modulus is `β = −v/(dv/dp)` (derivation in `docs/model.md` §Fluid).
//! Because ρ and β come from the same `v(p)`, node mass `ρ(p)·V` is an exact state function and
//! mass is conserved to round-off. The specific flow enthalpy `h(p) = ∫₀ᵖ dp/ρ` and internal
//! energy `e = h − p/ρ` close the hydraulic energy balance exactly.

use serde::{Deserialize, Serialize};

/// Atmospheric pressure [Pa] (ISO 2533 standard atmosphere).
pub const P_ATM: f64 = 101_325.0;
/// Density of air at atmospheric pressure and 15 °C [kg/m³] (ISO 2533).
pub const RHO_AIR: f64 = 1.225;
/// Lowest absolute pressure the fluid law is evaluated at [Pa]: below it the mixture is treated
/// as at this pressure (vapour/cavitation floor), which keeps every function finite.
pub const P_ABS_MIN: f64 = 1_000.0;

/// A hydraulic fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Name, for logs.
    pub name: String,
    /// Liquid density at atmospheric pressure [kg/m³].
    pub density: f64,
    /// Kinematic viscosity [m²/s].
    pub viscosity: f64,
    /// Bulk modulus of the pure liquid [Pa].
    pub bulk_modulus: f64,
    /// Entrained gas volume per liquid volume at atmospheric pressure [-].
    pub air_fraction: f64,
    /// Polytropic index of the entrained gas [-].
    pub air_polytropic_index: f64,
}

impl Fluid {
    fn p_abs(&self, p: f64) -> f64 {
        (p + P_ATM).max(P_ABS_MIN)
    }

    /// Mixture volume per unit liquid volume at atmospheric pressure, v(p) [-], and dv/dp [1/Pa].
    #[inline]
    pub fn specific_volume_ratio(&self, p: f64) -> (f64, f64) {
        let pa = self.p_abs(p);
        let inv_n = 1.0 / self.air_polytropic_index;
        let el = (-(pa - P_ATM) / self.bulk_modulus).exp();
        let g = self.air_fraction * (P_ATM / pa).powf(inv_n);
        let v = el + g;
        let dv = -el / self.bulk_modulus - g * inv_n / pa;
        (v, dv)
    }

    /// Mass per unit liquid volume at atmospheric pressure [kg/m³].
    #[inline]
    fn mass_ratio(&self) -> f64 {
        self.density + self.air_fraction * RHO_AIR
    }

    /// Density ρ(p) [kg/m³] and effective bulk modulus β(p) [Pa] at gauge pressure `p` [Pa].
    #[inline]
    pub fn state(&self, p: f64) -> (f64, f64) {
        let (v, dv) = self.specific_volume_ratio(p);
        (self.mass_ratio() / v, -v / dv)
    }

    /// Density [kg/m³] at gauge pressure `p` [Pa].
    pub fn rho(&self, p: f64) -> f64 {
        self.state(p).0
    }

    /// Specific flow enthalpy h(p) = ∫₀ᵖ dp'/ρ(p') [J/kg], closed form of the mixture law.
    pub fn enthalpy(&self, p: f64) -> f64 {
        let pa = self.p_abs(p);
        let pg = pa - P_ATM;
        let e = self.bulk_modulus;
        let n = self.air_polytropic_index;
        let liquid = e * (1.0 - (-pg / e).exp());
        let k = 1.0 - 1.0 / n;
        let gas = if k.abs() < 1e-12 {
            self.air_fraction * P_ATM * (pa / P_ATM).ln()
        } else {
            self.air_fraction * P_ATM.powf(1.0 / n) * (pa.powf(k) - P_ATM.powf(k)) / k
        };
        (liquid + gas) / self.mass_ratio()
    }

    /// Specific internal (elastic) energy e(p) = h − p/ρ [J/kg], zero at atmospheric pressure.
    pub fn internal_energy(&self, p: f64) -> f64 {
        let pg = self.p_abs(p) - P_ATM;
        self.enthalpy(p) - pg / self.rho(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aws32() -> Fluid {
        Fluid {
            name: "test".into(),
            density: 870.0,
            viscosity: 32e-6,
            bulk_modulus: 1.0e9,
            air_fraction: 0.005,
            air_polytropic_index: 1.4,
        }
    }

    #[test]
    fn pure_liquid_is_exponential() {
        let mut f = aws32();
        f.air_fraction = 0.0;
        let (rho, beta) = f.state(300e5);
        assert!((rho - 870.0 * (300e5f64 / 1e9).exp()).abs() < 1e-9);
        assert!((beta - 1e9).abs() < 1e-3);
    }

    #[test]
    fn air_softens_at_low_pressure_only() {
        let f = aws32();
        let (_, b5) = f.state(5e5);
        let (_, b100) = f.state(100e5);
        // Simscape mixture formula gives ≈0.38 GPa at 5 bar and ≈0.99 GPa at 100 bar (α=0.5 %).
        assert!(b5 > 0.3e9 && b5 < 0.45e9, "{b5}");
        assert!(b100 > 0.97e9 && b100 < 1.0e9, "{b100}");
    }

    #[test]
    fn enthalpy_is_integral_of_specific_volume() {
        let f = aws32();
        // trapezoid integration of 1/ρ
        let n = 20_000;
        let p1 = 250e5;
        let mut h = 0.0;
        for i in 0..n {
            let a = p1 * i as f64 / n as f64;
            let b = p1 * (i + 1) as f64 / n as f64;
            h += 0.5 * (1.0 / f.rho(a) + 1.0 / f.rho(b)) * (b - a);
        }
        assert!((h - f.enthalpy(p1)).abs() / h < 1e-7);
        // de = p dρ/ρ² : check by finite difference
        let p = 120e5;
        let dp = 1e3;
        let de = f.internal_energy(p + dp) - f.internal_energy(p - dp);
        let drho = f.rho(p + dp) - f.rho(p - dp);
        let rho = f.rho(p);
        assert!((de - p * drho / (rho * rho)).abs() / de.abs() < 1e-5);
    }

    #[test]
    fn bulk_modulus_matches_density_derivative() {
        let f = aws32();
        for &p in &[1e5, 10e5, 50e5, 300e5] {
            let dp = 10.0;
            let rho = f.rho(p);
            let drho = (f.rho(p + dp) - f.rho(p - dp)) / (2.0 * dp);
            let beta = f.state(p).1;
            assert!((rho / drho - beta).abs() / beta < 1e-6);
        }
    }
}
