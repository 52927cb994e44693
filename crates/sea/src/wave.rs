//! Linear wave kinematics helpers: dispersion relation, angle wrapping, Γ function.

use std::f64::consts::PI;

/// Acceleration of gravity [m/s²] (`docs/conventions.md`).
pub const G: f64 = 9.81;

/// Wave number k [rad/m] of a linear wave of frequency `omega` [rad/s].
///
/// Deep water (`depth = None` or infinite): k = ω²/g. Finite depth h [m]: the root of
/// ω² = g·k·tanh(k·h), found by Newton iteration from the deep-water value (converges in a few
/// steps for every kh). Returns 0 for ω ≤ 0.
pub fn wavenumber(omega: f64, depth: Option<f64>) -> f64 {
    if omega <= 0.0 || !omega.is_finite() {
        return 0.0;
    }
    let k_deep = omega * omega / G;
    let h = match depth {
        Some(h) if h.is_finite() && h > 0.0 => h,
        _ => return k_deep,
    };
    // Start from the shallow/deep blend, which is within a few % everywhere.
    let mut k = if k_deep * h < 1.0 {
        omega / (G * h).sqrt()
    } else {
        k_deep
    };
    for _ in 0..50 {
        let th = (k * h).tanh();
        let f = G * k * th - omega * omega;
        let df = G * th + G * k * h * (1.0 - th * th);
        let dk = f / df;
        k -= dk;
        if k <= 0.0 {
            k = 1e-12;
        }
        if dk.abs() <= 1e-14 * k {
            break;
        }
    }
    k
}

/// Wave frequency ω [rad/s] of a wave number `k` [rad/m] (inverse of [`wavenumber`]).
pub fn omega_from_wavenumber(k: f64, depth: Option<f64>) -> f64 {
    match depth {
        Some(h) if h.is_finite() && h > 0.0 => (G * k * (k * h).tanh()).sqrt(),
        _ => (G * k).sqrt(),
    }
}

/// Wraps an angle [rad] into [0, 2π).
pub fn wrap_2pi(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r >= 2.0 * PI {
        0.0
    } else {
        r
    }
}

/// Wraps an angle [rad] into (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let r = wrap_2pi(a);
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

/// Natural logarithm of the Γ function for x > 0 (Lanczos approximation, g = 7, 9 terms;
/// relative error below 1e-13 over the range used here).
pub fn ln_gamma(x: f64) -> f64 {
    const COEF: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1−x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = COEF[0];
    let t = x + 7.5;
    for (i, c) in COEF.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_values() {
        assert!((ln_gamma(1.0)).abs() < 1e-13);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-12);
        assert!((ln_gamma(10.5) - 1_133_278.388_948_785_4_f64.ln()).abs() < 1e-9);
    }

    #[test]
    fn dispersion() {
        let w: f64 = 0.8;
        assert!((wavenumber(w, None) - w * w / G).abs() < 1e-15);
        for h in [5.0, 20.0, 100.0, 1000.0] {
            let k = wavenumber(w, Some(h));
            assert!((G * k * (k * h).tanh() - w * w).abs() < 1e-12);
            assert!((omega_from_wavenumber(k, Some(h)) - w).abs() < 1e-12);
        }
    }

    #[test]
    fn wrapping() {
        assert!((wrap_2pi(-0.5 * PI) - 1.5 * PI).abs() < 1e-15);
        assert_eq!(wrap_2pi(2.0 * PI), 0.0);
        assert!((wrap_pi(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
        assert!((wrap_pi(PI) - PI).abs() < 1e-15);
    }
}
