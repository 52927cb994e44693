//! Statistics of records (time series sampled at a constant interval).
//!
//! Formulas and sources (`docs/sea.md` §Statistics):
//!
//! * mean, population variance σ² = Σ(x − x̄)²/N, standard deviation σ;
//! * Hm0 from a record = 4σ of the surface elevation (DNV-RP-C205 §3.5.5: Hs ≈ Hm0 = 4√m₀);
//! * crossings of a level: an up-crossing is a sample pair with x[i] < level ≤ x[i+1];
//! * mean zero-up-crossing period Tz: the time between the first and last up-crossing of the
//!   mean (linearly interpolated crossing instants) divided by the number of intervals;
//! * most probable largest maximum in a duration (Rayleigh-distributed maxima of a narrow-band
//!   Gaussian process, Longuet-Higgins 1952; see also DNV-RP-C205, short-term statistics):
//!   x_mpm = σ·√(2 ln N) with N = duration/Tz; expected largest maximum
//!   σ·(√(2 ln N) + γ_E/√(2 ln N)), γ_E = 0.5772 (Euler's constant).

use serde::{Deserialize, Serialize};

/// Arithmetic mean [unit of x]; NaN for an empty record.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    // Pairwise-friendly compensated sum (Neumaier) for long records.
    let mut s = 0.0;
    let mut c = 0.0;
    for &v in x {
        let t = s + v;
        if s.abs() >= v.abs() {
            c += (s - t) + v;
        } else {
            c += (v - t) + s;
        }
        s = t;
    }
    (s + c) / x.len() as f64
}

/// Population variance Σ(x − x̄)²/N [unit²]; NaN for an empty record.
pub fn variance(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    let m = mean(x);
    let mut s = 0.0;
    let mut c = 0.0;
    for &v in x {
        let d = (v - m) * (v - m);
        let t = s + d;
        if s >= d {
            c += (s - t) + d;
        } else {
            c += (d - t) + s;
        }
        s = t;
    }
    (s + c) / x.len() as f64
}

/// Standard deviation σ = √variance [unit].
pub fn std(x: &[f64]) -> f64 {
    variance(x).sqrt()
}

/// Largest value; NaN for an empty record (NaN samples are ignored).
pub fn max(x: &[f64]) -> f64 {
    x.iter().cloned().fold(f64::NAN, f64::max)
}

/// Smallest value; NaN for an empty record (NaN samples are ignored).
pub fn min(x: &[f64]) -> f64 {
    x.iter().cloned().fold(f64::NAN, f64::min)
}

/// Largest |value|; NaN for an empty record.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().map(|v| v.abs()).fold(f64::NAN, f64::max)
}

/// Significant wave height from an elevation record Hm0 = 4σ [m].
pub fn hm0(elevation: &[f64]) -> f64 {
    4.0 * std(elevation)
}

/// Numbers of crossings of a level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Crossings {
    /// Up-crossings: x[i] < level ≤ x[i+1].
    pub up: usize,
    /// Down-crossings: x[i] ≥ level > x[i+1].
    pub down: usize,
}

/// Counts the up- and down-crossings of `level`.
pub fn crossings(x: &[f64], level: f64) -> Crossings {
    let mut c = Crossings { up: 0, down: 0 };
    for w in x.windows(2) {
        if w[0] < level && w[1] >= level {
            c.up += 1;
        } else if w[0] >= level && w[1] < level {
            c.down += 1;
        }
    }
    c
}

/// Mean zero-up-crossing period Tz [s] of a record sampled every `dt` [s], counting
/// up-crossings of the record mean; `None` with fewer than two up-crossings.
pub fn zero_upcrossing_period(x: &[f64], dt: f64) -> Option<f64> {
    let m = mean(x);
    let mut first = None;
    let mut last = 0.0;
    let mut n = 0usize;
    for (i, w) in x.windows(2).enumerate() {
        let (a, b) = (w[0] - m, w[1] - m);
        if a < 0.0 && b >= 0.0 {
            let t = (i as f64 + a / (a - b)) * dt;
            if first.is_none() {
                first = Some(t);
            }
            last = t;
            n += 1;
        }
    }
    match first {
        Some(t0) if n >= 2 => Some((last - t0) / (n - 1) as f64),
        _ => None,
    }
}

/// Mean zero-up-crossing period from spectral moments, Tz = 2π√(m₀/m₂) [s].
pub fn tz_from_moments(m0: f64, m2: f64) -> f64 {
    2.0 * std::f64::consts::PI * (m0 / m2).sqrt()
}

/// Number of response cycles N = duration/Tz in `duration` [s] for a zero-up-crossing period
/// `tz` [s].
pub fn cycles(duration: f64, tz: f64) -> f64 {
    duration / tz
}

/// Most probable largest maximum σ·√(2 ln N), N = duration/Tz, of a narrow-band Gaussian
/// process with standard deviation `sigma` [unit] (Rayleigh maxima); `None` if N ≤ 1 or an
/// argument is not positive and finite.
pub fn most_probable_maximum(sigma: f64, duration: f64, tz: f64) -> Option<f64> {
    let n = cycles(duration, tz);
    if !(sigma.is_finite() && sigma >= 0.0 && n.is_finite() && n > 1.0) {
        return None;
    }
    Some(sigma * (2.0 * n.ln()).sqrt())
}

/// Expected largest maximum σ·(√(2 ln N) + 0.5772/√(2 ln N)), N = duration/Tz [unit]; `None`
/// as for [`most_probable_maximum`].
pub fn expected_maximum(sigma: f64, duration: f64, tz: f64) -> Option<f64> {
    let n = cycles(duration, tz);
    if !(sigma.is_finite() && sigma >= 0.0 && n.is_finite() && n > 1.0) {
        return None;
    }
    let r = (2.0 * n.ln()).sqrt();
    Some(sigma * (r + 0.577_215_664_901_532_9 / r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sinusoid() {
        let dt = 0.01;
        let period = 7.3;
        let x: Vec<f64> = (0..73_000)
            .map(|i| 2.0 * (2.0 * PI * i as f64 * dt / period + 0.3).sin() + 1.0)
            .collect();
        assert!((mean(&x) - 1.0).abs() < 1e-3);
        assert!((std(&x) - 2.0 / 2f64.sqrt()).abs() < 1e-3);
        assert!((max(&x) - 3.0).abs() < 1e-3 && (min(&x) + 1.0).abs() < 1e-3);
        assert!((zero_upcrossing_period(&x, dt).unwrap() - period).abs() < 1e-6);
        let c = crossings(&x, 1.0);
        assert_eq!(c.up, 100);
        assert!(c.down.abs_diff(100) <= 1);
        assert_eq!(max_abs(&[-3.0, 2.0]), 3.0);
        assert!(mean(&[]).is_nan());
    }

    #[test]
    fn rayleigh_maximum() {
        // 3 h, Tz 8 s → N = 1350, √(2 ln N) = 3.79680.
        let m = most_probable_maximum(1.0, 10_800.0, 8.0).unwrap();
        assert!((m - (2.0 * 1350f64.ln()).sqrt()).abs() < 1e-12);
        assert!((m - 3.796_804).abs() < 1e-5);
        assert!(expected_maximum(1.0, 10_800.0, 8.0).unwrap() > m);
        assert!(most_probable_maximum(1.0, 5.0, 8.0).is_none());
        assert!((tz_from_moments(1.0, 1.0) - 2.0 * PI).abs() < 1e-12);
    }
}
