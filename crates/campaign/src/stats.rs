//! Statistics of the answers: the Student-t quantile for confidence intervals over seed
//! replicates, and the interval itself.
//!
//! The t distribution function follows from the regularized incomplete beta function,
//! F(t; ν) = 1 − ½·I_x(ν/2, ½) with x = ν/(ν + t²) for t ≥ 0 (Abramowitz & Stegun 26.7.1 with
//! 26.5.27); I_x(a, b) is evaluated by its continued fraction (A&S 26.5.8) with the modified
//! Lentz method, ln Γ by the Lanczos approximation (g = 7, nine coefficients, Lanczos 1964 /
//! Numerical Recipes 3rd ed. §6.1). The quantile is found by bisection.

use serde::{Deserialize, Serialize};

/// Lanczos coefficients for g = 7, n = 9 (the widely published set; |ε| < 2·10⁻¹⁵ for
/// Re z > 0).
const LANCZOS: [f64; 9] = [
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

/// ln Γ(z) for z > 0.
pub fn ln_gamma(z: f64) -> f64 {
    if z < 0.5 {
        // reflection: Γ(z)Γ(1 − z) = π / sin(πz)
        let pi = std::f64::consts::PI;
        return (pi / (pi * z).sin()).ln() - ln_gamma(1.0 - z);
    }
    let z = z - 1.0;
    let g = 7.0;
    let mut x = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        x += c / (z + i as f64);
    }
    let t = z + g + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (z + 0.5) * t.ln() - t + x.ln()
}

/// Continued fraction of the incomplete beta function (A&S 26.5.8), modified Lentz.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-15;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// Regularized incomplete beta function I_x(a, b), 0 ≤ x ≤ 1, a, b > 0.
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// Distribution function of Student's t with `nu` degrees of freedom at `t`.
pub fn student_t_cdf(t: f64, nu: f64) -> f64 {
    let x = nu / (nu + t * t);
    let tail = 0.5 * inc_beta(0.5 * nu, 0.5, x);
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// The `p` quantile (0.5 ≤ p < 1) of Student's t with `nu` ≥ 1 degrees of freedom, by
/// bisection to 10⁻¹² relative.
pub fn student_t_quantile(p: f64, nu: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, nu) < p {
        hi *= 2.0;
        if hi > 1e12 {
            return f64::INFINITY;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, nu) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Confidence level of every interval of the answers (two-sided).
pub const CONFIDENCE: f64 = 0.95;

/// An estimate from seed replicates: their mean and the two-sided [`CONFIDENCE`] Student-t
/// interval of the mean, mean ± t(1 − α/2; n − 1)·s/√n with s the sample standard deviation
/// (n − 1 in the denominator). `lo`/`hi` are `None` with fewer than two replicates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Mean over the replicates.
    pub mean: f64,
    /// Lower end of the interval.
    pub lo: Option<f64>,
    /// Upper end of the interval.
    pub hi: Option<f64>,
    /// The replicate values (one per seed).
    pub replicates: Vec<f64>,
}

impl Estimate {
    /// The estimate of `reps`, all of a non-negative quantity (probabilities, counts,
    /// lengths): the interval is clipped below at 0, and with `clip` (probabilities) above at 1.
    pub fn of(reps: &[f64], clip: bool) -> Estimate {
        let n = reps.len();
        let mean = if n == 0 {
            f64::NAN
        } else {
            reps.iter().fold(0.0, |a, b| a + b) / n as f64
        };
        let (lo, hi) = if n >= 2 {
            let var = reps.iter().fold(0.0, |a, r| a + (r - mean).powi(2)) / (n - 1) as f64;
            let half = student_t_quantile(0.5 + CONFIDENCE / 2.0, (n - 1) as f64)
                * (var / n as f64).sqrt();
            let (lo, mut hi) = ((mean - half).max(0.0), mean + half);
            if clip {
                hi = hi.min(1.0);
            }
            (Some(lo), Some(hi))
        } else {
            (None, None)
        };
        Estimate {
            mean,
            lo,
            hi,
            replicates: reps.to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_closed_forms_and_tables() {
        // ν = 1 (Cauchy): t_p = tan(π(p − ½))
        let p: f64 = 0.975;
        let exact1 = (std::f64::consts::PI * (p - 0.5)).tan();
        assert!((student_t_quantile(p, 1.0) - exact1).abs() < 1e-9 * exact1);
        // ν = 2: t_p = (2p − 1)/√(2p(1 − p))
        let exact2 = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
        assert!((student_t_quantile(p, 2.0) - exact2).abs() < 1e-9 * exact2);
        // printed tables (e.g. Abramowitz & Stegun table 26.10), 0.975 quantile
        for (nu, t) in [
            (3.0, 3.182446),
            (4.0, 2.776445),
            (9.0, 2.262157),
            (29.0, 2.045230),
        ] {
            assert!(
                (student_t_quantile(p, nu) - t).abs() < 2e-6,
                "ν = {nu}: {}",
                student_t_quantile(p, nu)
            );
        }
        // large ν tends to the normal quantile 1.959964
        assert!((student_t_quantile(p, 1e7) - 1.959964).abs() < 1e-5);
        // ln Γ at integers is ln((n − 1)!)
        assert!((ln_gamma(6.0) - 120f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    }

    #[test]
    fn estimate_interval_by_hand() {
        // replicates 0.5, 0.6, 0.7: mean 0.6, s = 0.1, half width t(0.975; 2)·0.1/√3
        let e = Estimate::of(&[0.5, 0.6, 0.7], true);
        let half = 4.302652729911275 * 0.1 / 3f64.sqrt();
        assert!((e.mean - 0.6).abs() < 1e-15);
        assert!((e.lo.unwrap() - (0.6 - half)).abs() < 1e-9);
        assert!((e.hi.unwrap() - (0.6 + half).min(1.0)).abs() < 1e-9);
        assert_eq!(Estimate::of(&[0.3], true).lo, None);
        // a count or a length: never below 0, not clipped at 1 (mean 10, s = 10, half width
        // t(0.975; 2)·10/√3 = 24.84)
        let w = Estimate::of(&[0.0, 10.0, 20.0], false);
        assert_eq!(w.lo, Some(0.0));
        let half = 4.302_652_729_749_464 * 10.0 / 3f64.sqrt();
        assert!((w.hi.unwrap() - (10.0 + half)).abs() < 1e-8, "{:?}", w.hi);
        let same = Estimate::of(&[1.0, 1.0, 1.0], true);
        assert_eq!((same.lo, same.hi), (Some(1.0), Some(1.0)));
    }
}
