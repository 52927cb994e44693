//! Luffing-cylinder geometry (thesis §6.1, eq. 7.1 corrected; App. E pin coordinates).
//!
//! All positions are in the slew frame S (see `docs/conventions.md`), in the x–z plane. The
//! boom rotates about the main hinge by the luffing angle θ (tip up positive). The cylinder
//! runs from its bottom pin on the main frame to its rod pin on the boom; its pin-to-pin length
//! is
//!
//! ```text
//! K(θ) = |P_r(θ) − P_b|,  P_r(θ) = h + R(θ)·r_boom
//! ```
//!
//! which is the cosine rule `K² = H² + J² − 2HJ·cos(β₀ + θ)` with H = |P_b − h|,
//! J = |r_boom| and β₀ the angle between them at θ = 0 (the erratum of eq. 7.1/8.12: `+θ`, not
//! `−θ`). The perpendicular arm is `L_c = dK/dθ` (virtual work), equal to `J·sin γ₁` with
//! `γ₁ = acos((K² + J² − H²)/(2KJ))` (eq. 8.10-8.11 without the typo). The cylinder axis angle
//! φ_c and its first two θ-derivatives give the cylinder bodies' rotation for the dynamics.

use serde::{Deserialize, Serialize};

/// Luffing geometry parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LuffGeometry {
    /// Main hinge position in S, (x, z) [m].
    pub hinge: [f64; 2],
    /// Cylinder bottom pin position in S, (x, z) [m].
    pub bottom_pin: [f64; 2],
    /// Cylinder rod pin in boom coordinates (along boom, normal to boom) [m].
    pub rod_pin: [f64; 2],
}

/// Geometry at one luffing angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LuffState {
    /// Rod pin position in S (x, z) [m].
    pub rod_pin: [f64; 2],
    /// dP_r/dθ [m/rad].
    pub rod_pin_d: [f64; 2],
    /// Pin-to-pin cylinder length K [m].
    pub k: f64,
    /// Perpendicular arm L_c = dK/dθ [m/rad].
    pub arm: f64,
    /// d²K/dθ² [m/rad²].
    pub arm_d: f64,
    /// Cylinder axis angle in the x–z plane (from x toward z) [rad].
    pub phi: f64,
    /// dφ/dθ [-].
    pub phi_d: f64,
    /// d²φ/dθ² [1/rad].
    pub phi_dd: f64,
}

/// Rotates (x, z) by θ in the x–z plane (x toward z).
#[inline]
pub fn rot(theta: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

impl LuffGeometry {
    /// Distance hinge → bottom pin, H [m].
    pub fn h(&self) -> f64 {
        ((self.bottom_pin[0] - self.hinge[0]).powi(2)
            + (self.bottom_pin[1] - self.hinge[1]).powi(2))
        .sqrt()
    }

    /// Distance hinge → rod pin, J [m].
    pub fn j(&self) -> f64 {
        (self.rod_pin[0].powi(2) + self.rod_pin[1].powi(2)).sqrt()
    }

    /// Angle between H and J at θ = 0, β₀ [rad].
    pub fn beta0(&self) -> f64 {
        let hx = self.bottom_pin[0] - self.hinge[0];
        let hz = self.bottom_pin[1] - self.hinge[1];
        let a_h = hz.atan2(hx);
        let a_j = self.rod_pin[1].atan2(self.rod_pin[0]);
        a_j - a_h
    }

    /// Geometry at luffing angle θ [rad].
    pub fn at(&self, theta: f64) -> LuffState {
        let r = rot(theta, self.rod_pin);
        // d/dθ of a vector rotated about the hinge: (−z, x); second derivative: −r
        let rd = [-r[1], r[0]];
        let rdd = [-r[0], -r[1]];
        let p = [self.hinge[0] + r[0], self.hinge[1] + r[1]];
        let d = [p[0] - self.bottom_pin[0], p[1] - self.bottom_pin[1]];
        let k2 = d[0] * d[0] + d[1] * d[1];
        let k = k2.sqrt();
        let dd = d[0] * rd[0] + d[1] * rd[1];
        let arm = dd / k;
        // d²K/dθ² = (d'·d' + d·d'')/K − (d·d')²/K³
        let arm_d = (rd[0] * rd[0] + rd[1] * rd[1] + d[0] * rdd[0] + d[1] * rdd[1]) / k
            - dd * dd / (k2 * k);
        let phi = d[1].atan2(d[0]);
        let num = d[0] * rd[1] - d[1] * rd[0];
        let phi_d = num / k2;
        let num_d = d[0] * rdd[1] - d[1] * rdd[0];
        let phi_dd = (num_d * k2 - num * 2.0 * dd) / (k2 * k2);
        LuffState {
            rod_pin: p,
            rod_pin_d: rd,
            k,
            arm,
            arm_d,
            phi,
            phi_d,
            phi_dd,
        }
    }

    /// Luffing angle θ [rad] at which the pin-to-pin length is `k` [m] (inverse cosine rule).
    pub fn theta_for_length(&self, k: f64) -> f64 {
        let (h, j) = (self.h(), self.j());
        let c = ((h * h + j * j - k * k) / (2.0 * h * j)).clamp(-1.0, 1.0);
        c.acos() - self.beta0()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thesis App. E pins: hinge at (−dim_A, dim_C + dim_D), bottom pin dim_B ahead of and
    /// dim_C below the hinge, rod pin (dim_F, −dim_G) in boom coordinates.
    pub fn kenz() -> LuffGeometry {
        LuffGeometry {
            hinge: [-0.58, 2.932],
            bottom_pin: [-0.58 + 1.5, 2.932 - 1.9],
            rod_pin: [5.895, -0.306],
        }
    }

    #[test]
    fn thesis_cylinder_lengths() {
        let g = kenz();
        let d = std::f64::consts::PI / 180.0;
        // seed notes: K ≈ 3.955-3.96 m at −20°, 6.715-6.72 m at +50° (stroke 2.76 m)
        let k_lo = g.at(-20.0 * d).k;
        let k_hi = g.at(50.0 * d).k;
        assert!((k_lo - 3.955).abs() < 0.006, "{k_lo}");
        assert!((k_hi - 6.715).abs() < 0.006, "{k_hi}");
        assert!((k_hi - k_lo - 2.76).abs() < 0.01);
        // fig. 7.7: θ = −18.328° gives dim_K = 4.007 m
        assert!((g.at(-18.328 * d).k - 4.007).abs() < 0.001);
        // H, J, β₀ of eq. 7.1
        assert!((g.h() - 2.421).abs() < 0.001);
        assert!((g.j() - 5.903).abs() < 0.001);
        assert!((g.beta0() / d - 49.0).abs() < 0.3);
    }

    #[test]
    fn arm_is_dk_dtheta_and_cosine_rule() {
        let g = kenz();
        let d = std::f64::consts::PI / 180.0;
        let s0 = g.at(0.0);
        // seed notes: L_c ≈ 2.30 m at θ = 0, γ₁ ≈ 23°
        assert!((s0.arm - 2.30).abs() < 0.01, "{}", s0.arm);
        let (h, j, k) = (g.h(), g.j(), s0.k);
        let gamma1 = ((k * k + j * j - h * h) / (2.0 * k * j)).acos();
        assert!((gamma1 / d - 23.0).abs() < 0.3);
        assert!((j * gamma1.sin() - s0.arm).abs() < 1e-9);
        // 0.24 m/s cylinder speed ≈ 6.0 deg/s at θ = 0 (App. A §2.3.3)
        assert!((0.24 / s0.arm / d - 6.0).abs() < 0.03);
        for &t in &[-0.3, 0.0, 0.4, 0.8] {
            let e = 1e-6;
            let a = g.at(t);
            let fd = (g.at(t + e).k - g.at(t - e).k) / (2.0 * e);
            assert!((fd - a.arm).abs() < 1e-7);
            let fdd = (g.at(t + e).arm - g.at(t - e).arm) / (2.0 * e);
            assert!((fdd - a.arm_d).abs() < 1e-6);
            let fphi = (g.at(t + e).phi - g.at(t - e).phi) / (2.0 * e);
            assert!((fphi - a.phi_d).abs() < 1e-7);
            let fphid = (g.at(t + e).phi_d - g.at(t - e).phi_d) / (2.0 * e);
            assert!((fphid - a.phi_dd).abs() < 1e-6);
            // cosine rule with the corrected sign
            let kc = (h * h + j * j - 2.0 * h * j * (g.beta0() + t).cos()).sqrt();
            assert!((kc - a.k).abs() < 1e-9);
            assert!((g.theta_for_length(a.k) - t).abs() < 1e-9);
        }
    }
}
