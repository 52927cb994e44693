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
    pub fn mass_ratio(&self) -> f64 {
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

/// Lowest absolute pressure the table covers [Pa]: below it (return lines near tank pressure,
/// cavitation) the entrained air makes `v(p)` strongly curved and the exact law is evaluated.
pub const TABLE_P_ABS_MIN: f64 = 3.0e5;
/// Highest gauge pressure the table covers [Pa] (above every relief setting of the built-in
/// gangway); beyond it the exact law is evaluated.
pub const TABLE_P_MAX: f64 = 600e5;
/// Knot spacing of the table [Pa] (0.2 bar): the cubic Hermite error bound
/// `h⁴/384·max|v''''|` is 2e-9 of v at the table's low end (`docs/integration.md` §Speed).
pub const TABLE_STEP: f64 = 2.0e4;

/// The fluid law of [`Fluid::state`] tabulated for speed: `v(p)` and `dv/dp` at knots every
/// [`TABLE_STEP`] from [`TABLE_P_ABS_MIN`] (absolute) to [`TABLE_P_MAX`], joined by cubic
/// Hermite polynomials; `v` between knots is the cubic and `dv/dp` **its derivative**, so that
/// ρ(p) and β(p) still come from one `v(p)` and node mass stays an exact state function.
/// Outside the covered range the exact law is evaluated. Largest deviations from the exact law
/// over the range (test `table_matches_the_exact_law`): ρ 1.3e-9 relative (bound 2e-9), β 3.2e-5
/// relative (at the table's low end). The
/// exact law needs one `exp` and one `powf` per node evaluation, the table one polynomial.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidTable {
    fluid: Fluid,
    /// Gauge pressure of knot 0 [Pa].
    p0: f64,
    /// 1 / TABLE_STEP [1/Pa].
    inv_h: f64,
    /// Intervals covered [-].
    intervals: usize,
    /// Per knot: v [-] and h·dv/dp [-].
    knots: Vec<[f64; 2]>,
    /// Mass per unit liquid volume at atmospheric pressure [kg/m³].
    mass_ratio: f64,
}

impl FluidTable {
    /// The table of `fluid`'s law.
    pub fn new(fluid: &Fluid) -> Self {
        let p0 = TABLE_P_ABS_MIN - P_ATM;
        let intervals = ((TABLE_P_MAX - p0) / TABLE_STEP).ceil() as usize;
        let knots = (0..=intervals)
            .map(|i| {
                let (v, dv) = fluid.specific_volume_ratio(p0 + i as f64 * TABLE_STEP);
                [v, dv * TABLE_STEP]
            })
            .collect();
        Self {
            fluid: fluid.clone(),
            p0,
            inv_h: 1.0 / TABLE_STEP,
            intervals,
            knots,
            mass_ratio: fluid.mass_ratio(),
        }
    }

    /// The fluid tabulated.
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// v(p) [-] and dv/dp [1/Pa] at gauge pressure `p` [Pa] (table inside its range).
    #[inline]
    pub fn specific_volume_ratio(&self, p: f64) -> (f64, f64) {
        let x = (p - self.p0) * self.inv_h;
        if !(x >= 0.0 && x < self.intervals as f64) {
            return self.fluid.specific_volume_ratio(p);
        }
        let i = x as usize;
        let t = x - i as f64;
        let [v0, m0] = self.knots[i];
        let [v1, m1] = self.knots[i + 1];
        // cubic Hermite on [0, 1] and its derivative
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let v = h00 * v0 + h10 * m0 + h01 * v1 + h11 * m1;
        let d00 = 6.0 * t2 - 6.0 * t;
        let d10 = 3.0 * t2 - 4.0 * t + 1.0;
        let d11 = 3.0 * t2 - 2.0 * t;
        let dv = (d00 * (v0 - v1) + d10 * m0 + d11 * m1) * self.inv_h;
        (v, dv)
    }

    /// Density ρ(p) [kg/m³] and effective bulk modulus β(p) [Pa] at gauge pressure `p` [Pa],
    /// as [`Fluid::state`] from the tabulated `v(p)`.
    #[inline]
    pub fn state(&self, p: f64) -> (f64, f64) {
        let (v, dv) = self.specific_volume_ratio(p);
        (self.mass_ratio / v, -v / dv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_the_exact_law() {
        let f = aws32();
        let t = FluidTable::new(&f);
        let (mut e_rho, mut e_beta, mut e_cons) = (0.0f64, 0.0f64, 0.0f64);
        let n = 400_000;
        for k in 0..=n {
            // from below the table (exact there) to above it
            let p = -0.9e5 + (650e5 + 0.9e5) * k as f64 / n as f64;
            let (r1, b1) = t.state(p);
            let (r0, b0) = f.state(p);
            e_rho = e_rho.max((r1 / r0 - 1.0).abs());
            e_beta = e_beta.max((b1 / b0 - 1.0).abs());
            // ρ and β of the table are consistent: β = ρ/(dρ/dp) with dρ/dp of the table's ρ
            let dp = 1.0;
            if (p - t.p0) * t.inv_h > 1e-3 && p + dp < TABLE_P_MAX - TABLE_STEP {
                let drho = (t.state(p + dp).0 - t.state(p - dp).0) / (2.0 * dp);
                e_cons = e_cons.max((r1 / drho / b1 - 1.0).abs());
            }
        }
        // the cubic Hermite bound h⁴/384·max|v''''| at the table's low end (TABLE_STEP docs)
        assert!(e_rho < 2e-9, "density {e_rho:e}");
        // measured 3.2e-5 at the table's low end (β comes from the cubic's derivative, an
        // O(h³) error): a guard on the measured value
        assert!(e_beta < 5e-5, "bulk modulus {e_beta:e}");
        assert!(e_cons < 1e-5, "consistency {e_cons:e}");
        // outside the range the exact law itself
        assert_eq!(t.state(-0.5e5), f.state(-0.5e5));
        assert_eq!(t.state(700e5), f.state(700e5));
        // at a knot the exact values
        let pk = t.p0 + 1000.0 * TABLE_STEP;
        assert!((t.state(pk).0 / f.state(pk).0 - 1.0).abs() < 1e-15);
    }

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
