//! Wave spectra (DNV-RP-C205), directional spreading and sea states.
//!
//! All spectral densities are one-sided, in m²·s/rad, as functions of ω [rad/s]:
//! ∫₀^∞ S(ω) dω = m₀ [m²]. The formulas and their sources are in `docs/sea.md`.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{Result, SeaError};
use crate::wave::{ln_gamma, G};

/// A one-dimensional (frequency) wave spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Spectrum {
    /// Pierson–Moskowitz (DNV-RP-C205 §3.5.5.1):
    /// S(ω) = 5/16·Hs²·ωp⁴·ω⁻⁵·exp(−5/4·(ω/ωp)⁻⁴), ωp = 2π/Tp.
    PiersonMoskowitz {
        /// Significant wave height Hs [m].
        hs: f64,
        /// Peak period Tp [s].
        tp: f64,
    },
    /// JONSWAP (DNV-RP-C205 §3.5.5.2): S = A_γ·S_PM·γ^exp(−½((ω−ωp)/(σωp))²),
    /// A_γ = 1 − 0.287·ln γ, σ = 0.07 (ω ≤ ωp) / 0.09 (ω > ωp).
    Jonswap {
        /// Significant wave height Hs [m].
        hs: f64,
        /// Peak period Tp [s].
        tp: f64,
        /// Peak-enhancement factor γ [-] (≥ 1); `None` = the DNV default from Tp/√Hs
        /// ([`dnv_jonswap_gamma`]).
        gamma: Option<f64>,
    },
    /// Torsethaugen two-peak spectrum, the simplified form given in DNV-RP-C205 §3.5
    /// (Torsethaugen & Haver 2004): a wind-sea and a swell peak, each a JONSWAP-like shape with
    /// an ω⁻⁴ tail, split by the rules of [`torsethaugen_parts`].
    Torsethaugen {
        /// Significant wave height Hs [m] of the total sea.
        hs: f64,
        /// Peak period Tp [s] of the total sea (the primary peak).
        tp: f64,
    },
}

/// DNV-RP-C205 default JONSWAP peak-enhancement factor γ [-] for Hs [m] and Tp [s]:
/// γ = 5 for Tp/√Hs ≤ 3.6; γ = exp(5.75 − 1.15·Tp/√Hs) for 3.6 < Tp/√Hs < 5; γ = 1 for
/// Tp/√Hs ≥ 5.
pub fn dnv_jonswap_gamma(hs: f64, tp: f64) -> f64 {
    let r = tp / hs.sqrt();
    if r <= 3.6 {
        5.0
    } else if r < 5.0 {
        (5.75 - 1.15 * r).exp()
    } else {
        1.0
    }
}

/// Pierson–Moskowitz density [m²·s/rad] at ω [rad/s] for Hs [m], Tp [s].
pub fn pierson_moskowitz_density(omega: f64, hs: f64, tp: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp;
    let r = wp / omega;
    let r4 = r * r * r * r;
    5.0 / 16.0 * hs * hs * r4 / omega * (-1.25 * r4).exp()
}

/// JONSWAP density [m²·s/rad] at ω [rad/s] for Hs [m], Tp [s], γ [-] (DNV form with
/// A_γ = 1 − 0.287 ln γ, used literally: m₀ differs from Hs²/16 by < 0.5 % for 1 ≤ γ ≤ 5).
pub fn jonswap_density(omega: f64, hs: f64, tp: f64, gamma: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp;
    let sigma = if omega <= wp { 0.07 } else { 0.09 };
    let x = (omega - wp) / (sigma * wp);
    let a_gamma = 1.0 - 0.287 * gamma.ln();
    a_gamma * pierson_moskowitz_density(omega, hs, tp) * gamma.powf((-0.5 * x * x).exp())
}

/// One peak of a Torsethaugen spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TorsethaugenPart {
    /// Significant wave height of the part [m].
    pub hs: f64,
    /// Peak period of the part [s].
    pub tp: f64,
    /// Peak-enhancement factor of the part [-].
    pub gamma: f64,
}

/// The two parts (primary, secondary) of the simplified Torsethaugen spectrum for the total
/// Hs [m] and Tp [s] (DNV-RP-C205 §3.5; marine.md §4.3):
///
/// * T_f = 6.6·Hs^{1/3} (fully developed wind-sea peak period), T_l = 2·√Hs, T_u = 25 s;
/// * wind-dominated (Tp ≤ T_f): ε_l = clip((T_f − Tp)/(T_f − T_l)),
///   r_w = 0.3·exp(−(ε_l/0.5)²) + 0.7; wind sea H = r_w·Hs, Tp, γ = 35(1 + 3.5e^{−Hs})·
///   (2π·r_w·Hs/(g·Tp²))^{0.857} (≥ 1); swell H = √(1 − r_w²)·Hs, T = T_f + 2 s, γ = 1;
/// * swell-dominated (Tp > T_f): ε_u = clip((Tp − T_f)/(T_u − T_f)),
///   r_s = 0.4·exp(−(ε_u/0.3)²) + 0.6; swell H = r_s·Hs, Tp, γ = 35(1 + 3.5e^{−Hs})·
///   (2π·Hs/(g·T_f²))^{0.857}·(1 + 6ε_u) (≥ 1); wind sea H = √(1 − r_s²)·Hs,
///   T = 6.6·H^{1/3}, γ = 1.
pub fn torsethaugen_parts(hs: f64, tp: f64) -> [TorsethaugenPart; 2] {
    let tf = 6.6 * hs.cbrt();
    let tl = 2.0 * hs.sqrt();
    let tu = 25.0;
    let gfac = 35.0 * (1.0 + 3.5 * (-hs).exp());
    if tp <= tf {
        let el = ((tf - tp) / (tf - tl).max(1e-9)).clamp(0.0, 1.0);
        let rw = (0.3 * (-(el / 0.5).powi(2)).exp() + 0.7).min(1.0);
        let hw = rw * hs;
        let gw = (gfac * (2.0 * PI * hw / (G * tp * tp)).powf(0.857)).max(1.0);
        let hsw = (1.0 - rw * rw).max(0.0).sqrt() * hs;
        [
            TorsethaugenPart {
                hs: hw,
                tp,
                gamma: gw,
            },
            TorsethaugenPart {
                hs: hsw,
                tp: tf + 2.0,
                gamma: 1.0,
            },
        ]
    } else {
        let eu = ((tp - tf) / (tu - tf).max(1e-9)).clamp(0.0, 1.0);
        let rs = (0.4 * (-(eu / 0.3).powi(2)).exp() + 0.6).min(1.0);
        let hsw = rs * hs;
        let gs = (gfac * (2.0 * PI * hs / (G * tf * tf)).powf(0.857) * (1.0 + 6.0 * eu)).max(1.0);
        let hw = (1.0 - rs * rs).max(0.0).sqrt() * hs;
        [
            TorsethaugenPart {
                hs: hsw,
                tp,
                gamma: gs,
            },
            TorsethaugenPart {
                hs: hw,
                tp: 6.6 * hw.cbrt(),
                gamma: 1.0,
            },
        ]
    }
}

/// Density [m²·s/rad] of one Torsethaugen part at ω [rad/s]:
/// S = E/(2π)·G₀·A_γ·f⁻⁴·exp(−f⁻⁴)·γ^exp(−(f−1)²/(2σ²)), f = ω·Tp/(2π), E = H²·Tp/16,
/// G₀ = 3.26, A_γ = (1 + 1.1·(ln γ)^{1.19})/γ, σ = 0.07 (f < 1) / 0.09 (f ≥ 1).
pub fn torsethaugen_part_density(omega: f64, part: &TorsethaugenPart) -> f64 {
    if omega <= 0.0 || part.hs <= 0.0 || part.tp <= 0.0 {
        return 0.0;
    }
    let f = omega * part.tp / (2.0 * PI);
    let e = part.hs * part.hs * part.tp / 16.0;
    let a_gamma = (1.0 + 1.1 * part.gamma.ln().powf(1.19)) / part.gamma;
    let sigma = if f < 1.0 { 0.07 } else { 0.09 };
    let fi4 = 1.0 / (f * f * f * f);
    let peak = part
        .gamma
        .powf((-(f - 1.0) * (f - 1.0) / (2.0 * sigma * sigma)).exp());
    e / (2.0 * PI) * 3.26 * a_gamma * fi4 * (-fi4).exp() * peak
}

/// Smallest accepted significant wave height [m]: below 1 cm the vessel's wave motion is far
/// below the noise of any motion reference unit (5 cm heave for a Kongsberg MRU 5,
/// `docs/mru.md`); it also keeps Hs² (and the spectral moments) clear of floating-point
/// underflow.
pub const HS_MIN: f64 = 0.01;
/// Largest accepted significant wave height [m]: above the largest Hs measured at sea (about
/// 19 m, WMO 2016 record in the North Atlantic) with margin.
pub const HS_MAX: f64 = 30.0;
/// Shortest accepted peak period [s]: ripples of a second are not vessel motion.
pub const TP_MIN: f64 = 1.0;
/// Longest accepted peak period [s]: longer than any ocean swell (about 25 s, DNV-RP-C205
/// §3.5) with margin.
pub const TP_MAX: f64 = 40.0;
/// Largest accepted peak steepness 2π·Hs/(g·Tp²) [-]: the breaking limit H/L = 0.142 of
/// regular deep-water waves (Michell 1893), which no sea state's significant wave reaches.
pub const STEEPNESS_MAX: f64 = 0.142;

/// Largest accepted spreading exponent s (cos-2s) or n (cosⁿ) [-]: at 1000 the half-power
/// width is about 3°, long-crested for any vessel response (swell is s ≈ 15 … 75,
/// DNV-RP-C205 §3.5.8); beyond it use no spreading.
pub const SPREADING_MAX: f64 = 1000.0;

/// Checks Hs and Tp of a spectrum named `what` (`spectrum`, `swell`): within
/// [`HS_MIN`] … [`HS_MAX`], [`TP_MIN`] … [`TP_MAX`] and steepness ≤ [`STEEPNESS_MAX`].
pub fn check_hs_tp(what: &str, hs: f64, tp: f64) -> Result<()> {
    if !(hs.is_finite() && (HS_MIN..=HS_MAX).contains(&hs)) {
        return Err(SeaError::param(
            &format!("{what} hs"),
            crate::error::num(hs),
            &format!("a significant wave height Hs in [{HS_MIN}, {HS_MAX}] m"),
        ));
    }
    if !(tp.is_finite() && (TP_MIN..=TP_MAX).contains(&tp)) {
        return Err(SeaError::param(
            &format!("{what} tp"),
            crate::error::num(tp),
            &format!("a peak period Tp in [{TP_MIN}, {TP_MAX}] s"),
        ));
    }
    let steep = 2.0 * PI * hs / (G * tp * tp);
    if steep > STEEPNESS_MAX {
        return Err(SeaError::param(
            &format!("{what} hs"),
            crate::error::num(hs),
            &format!(
                "a sea that does not break: steepness 2π·Hs/(g·Tp²) = {steep:.3} exceeds the breaking limit {STEEPNESS_MAX} (at Tp = {tp} s, Hs ≤ {:.2} m)",
                STEEPNESS_MAX * G * tp * tp / (2.0 * PI)
            ),
        ));
    }
    Ok(())
}

impl Spectrum {
    /// Checks the parameters: Hs and Tp within their bounds ([`check_hs_tp`]), 1 ≤ γ ≤ 20 if
    /// given.
    pub fn validate(&self) -> Result<()> {
        let (hs, tp) = self.hs_tp();
        check_hs_tp("spectrum", hs, tp)?;
        if let Spectrum::Jonswap { gamma: Some(g), .. } = self {
            if !(g.is_finite() && (1.0..=20.0).contains(g)) {
                return Err(SeaError::param(
                    "jonswap gamma",
                    crate::error::num(*g),
                    "1 ≤ γ ≤ 20 (A_γ = 1 − 0.287 ln γ turns negative at γ ≈ 32.6)",
                ));
            }
        }
        Ok(())
    }

    /// (Hs [m], Tp [s]) parameters.
    pub fn hs_tp(&self) -> (f64, f64) {
        match *self {
            Spectrum::PiersonMoskowitz { hs, tp }
            | Spectrum::Jonswap { hs, tp, .. }
            | Spectrum::Torsethaugen { hs, tp } => (hs, tp),
        }
    }

    /// The γ used by a JONSWAP spectrum (given or DNV default); `None` for the others.
    pub fn gamma(&self) -> Option<f64> {
        match *self {
            Spectrum::Jonswap { hs, tp, gamma } => Some(gamma.unwrap_or(dnv_jonswap_gamma(hs, tp))),
            _ => None,
        }
    }

    /// Spectral density S(ω) [m²·s/rad] at ω [rad/s]; 0 for ω ≤ 0. Parameters are assumed
    /// valid ([`Spectrum::validate`]).
    pub fn density(&self, omega: f64) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { hs, tp } => pierson_moskowitz_density(omega, hs, tp),
            Spectrum::Jonswap { hs, tp, .. } => {
                jonswap_density(omega, hs, tp, self.gamma().unwrap_or(1.0))
            }
            Spectrum::Torsethaugen { hs, tp } => torsethaugen_parts(hs, tp)
                .iter()
                .map(|p| torsethaugen_part_density(omega, p))
                .sum(),
        }
    }

    /// Peak frequencies [rad/s] of the (one or two) peaks.
    fn peak_omegas(&self) -> (f64, f64) {
        match *self {
            Spectrum::Torsethaugen { hs, tp } => {
                let p = torsethaugen_parts(hs, tp);
                let w: Vec<f64> = p
                    .iter()
                    .filter(|q| q.hs > 0.0 && q.tp > 0.0)
                    .map(|q| 2.0 * PI / q.tp)
                    .collect();
                let lo = w.iter().cloned().fold(f64::INFINITY, f64::min);
                let hi = w.iter().cloned().fold(0.0, f64::max);
                (lo, hi)
            }
            _ => {
                let wp = 2.0 * PI / self.hs_tp().1;
                (wp, wp)
            }
        }
    }

    /// Exponent p of the high-frequency tail S ∝ ω⁻ᵖ.
    fn tail_exponent(&self) -> f64 {
        match self {
            Spectrum::Torsethaugen { .. } => 4.0,
            _ => 5.0,
        }
    }

    /// Integration range [rad/s] outside which the spectrum is negligible (below) or follows
    /// its power-law tail (above).
    pub(crate) fn support(&self) -> (f64, f64) {
        let (lo, hi) = self.peak_omegas();
        (0.15 * lo, 25.0 * hi)
    }

    /// Spectral moment m_n = ∫₀^∞ ωⁿ S(ω) dω [m²·(rad/s)ⁿ]: composite Simpson over the
    /// support (40 000 intervals) plus the analytic power-law tail. Returns +∞ where the
    /// moment diverges (n ≥ 4 for PM/JONSWAP, n ≥ 3 for Torsethaugen).
    pub fn moment(&self, n: i32) -> f64 {
        let p = self.tail_exponent();
        if f64::from(n) + 1.0 >= p {
            return f64::INFINITY;
        }
        let (a, b) = self.support();
        let body = simpson(|w| w.powi(n) * self.density(w), a, b, 40_000);
        let tail = self.density(b) * b.powi(n + 1) / (p - f64::from(n) - 1.0);
        body + tail
    }

    /// Significant wave height from the spectrum Hm0 = 4·√m₀ [m].
    pub fn hm0(&self) -> f64 {
        4.0 * self.moment(0).sqrt()
    }

    /// Mean zero-upcrossing period Tz = 2π·√(m₀/m₂) [s].
    pub fn tz(&self) -> f64 {
        2.0 * PI * (self.moment(0) / self.moment(2)).sqrt()
    }

    /// Mean period T₁ = 2π·m₀/m₁ [s].
    pub fn t1(&self) -> f64 {
        2.0 * PI * self.moment(0) / self.moment(1)
    }

    /// Peak period [s] found numerically (argmax of S on a fine grid, refined by golden-section
    /// search);
    /// equals the `tp` parameter for PM and JONSWAP, and the primary peak for Torsethaugen.
    pub fn peak_period(&self) -> f64 {
        let (a, b) = self.support();
        let n = 20_000;
        let h = (b - a) / n as f64;
        let mut best = (0usize, -1.0);
        for i in 0..=n {
            let s = self.density(a + h * i as f64);
            if s > best.1 {
                best = (i, s);
            }
        }
        let i = best.0.clamp(1, n - 1);
        // Golden-section search on the bracketing grid interval pair (S is unimodal there).
        let (mut lo, mut hi) = (a + h * (i - 1) as f64, a + h * (i + 1) as f64);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let mut x1 = hi - r * (hi - lo);
        let mut x2 = lo + r * (hi - lo);
        let (mut f1, mut f2) = (self.density(x1), self.density(x2));
        for _ in 0..80 {
            if f1 < f2 {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + r * (hi - lo);
                f2 = self.density(x2);
            } else {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - r * (hi - lo);
                f1 = self.density(x1);
            }
        }
        let w = 0.5 * (lo + hi);
        2.0 * PI / w
    }
}

/// Composite Simpson rule of `f` on [a, b] with `n` (made even) intervals.
pub(crate) fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = (n.max(2) + 1) & !1;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + h * i as f64);
    }
    s * h / 3.0
}

/// Directional spreading function D(θ) [1/rad] about the mean heading, ∫D dθ = 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Spreading {
    /// Long-crested: all energy at the mean heading.
    None,
    /// cos-2s (Longuet-Higgins / Mitsuyasu): D(θ) = Γ(s+1)/(2√π·Γ(s+½))·cos^{2s}(θ/2),
    /// |θ| ≤ π.
    Cos2s {
        /// Spreading exponent s > 0 [-].
        s: f64,
    },
    /// cos^n (DNV-RP-C205 §3.5, directional distribution): D(θ) = Γ(n/2+1)/(√π·Γ(n/2+½))·cosⁿ(θ), |θ| ≤ π/2.
    CosN {
        /// Spreading exponent n > 0 [-] (DNV: 2–4 wind sea, ≥ 6 swell).
        n: f64,
    },
}

impl Spreading {
    /// Checks the exponent: s > 0 / n > 0, finite.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Spreading::None => Ok(()),
            Spreading::Cos2s { s } if s.is_finite() && s > 0.0 && s <= SPREADING_MAX => Ok(()),
            Spreading::CosN { n } if n.is_finite() && n > 0.0 && n <= SPREADING_MAX => Ok(()),
            Spreading::Cos2s { s } => Err(SeaError::param(
                "cos-2s s",
                crate::error::num(s),
                "0 < s ≤ 1000",
            )),
            Spreading::CosN { n } => Err(SeaError::param(
                "cos^n n",
                crate::error::num(n),
                "0 < n ≤ 1000",
            )),
        }
    }

    /// Half-width [rad] of the support: 0 (none), π (cos-2s), π/2 (cosⁿ).
    pub fn half_width(&self) -> f64 {
        match self {
            Spreading::None => 0.0,
            Spreading::Cos2s { .. } => PI,
            Spreading::CosN { .. } => 0.5 * PI,
        }
    }

    /// D(θ) [1/rad] at the offset θ [rad] from the mean heading (wrapped to (−π, π]).
    /// `Spreading::None` is a Dirac and returns 0 here; use [`Spreading::discretize`].
    pub fn density(&self, theta: f64) -> f64 {
        let t = crate::wave::wrap_pi(theta);
        match *self {
            Spreading::None => 0.0,
            Spreading::Cos2s { s } => {
                let c = (ln_gamma(s + 1.0) - ln_gamma(s + 0.5)).exp() / (2.0 * PI.sqrt());
                c * (0.5 * t).cos().abs().powf(2.0 * s)
            }
            Spreading::CosN { n } => {
                if t.abs() > 0.5 * PI {
                    return 0.0;
                }
                let c = (ln_gamma(0.5 * n + 1.0) - ln_gamma(0.5 * n + 0.5)).exp() / PI.sqrt();
                c * t.cos().max(0.0).powf(n)
            }
        }
    }

    /// Discrete headings: `n` equal sectors tiling the support, returned as (offset of the
    /// sector centre from the mean heading [rad], weight = ∫D over the sector) with the weights
    /// renormalised to sum to exactly 1. `Spreading::None` gives `[(0, 1)]` whatever `n`. Odd
    /// `n` puts a sector on the mean heading.
    pub fn discretize(&self, n: usize) -> Vec<(f64, f64)> {
        if matches!(self, Spreading::None) || n <= 1 {
            return vec![(0.0, 1.0)];
        }
        let hw = self.half_width();
        let width = 2.0 * hw / n as f64;
        let mut out: Vec<(f64, f64)> = (0..n)
            .map(|j| {
                let lo = -hw + width * j as f64;
                let w = simpson(|t| self.density(t), lo, lo + width, 64);
                (lo + 0.5 * width, w)
            })
            .collect();
        let total: f64 = out.iter().map(|x| x.1).sum();
        if !(total.is_finite() && total > 0.0) {
            // Spreading far narrower than the quadrature resolves: all energy in the sector(s)
            // nearest the mean heading.
            let best = out.iter().map(|x| x.0.abs()).fold(f64::INFINITY, f64::min);
            let near: Vec<usize> = (0..n).filter(|&j| out[j].0.abs() <= best + 1e-12).collect();
            for (j, x) in out.iter_mut().enumerate() {
                x.1 = if near.contains(&j) {
                    1.0 / near.len() as f64
                } else {
                    0.0
                };
            }
            return out;
        }
        for x in &mut out {
            x.1 /= total;
        }
        out
    }
}

/// One partition of a sea state: a spectrum travelling toward a mean heading with a spreading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeaComponent {
    /// Frequency spectrum.
    pub spectrum: Spectrum,
    /// Mean wave heading β [rad], internal convention (direction of propagation in the vessel
    /// frame, from x_V counter-clockwise; π = head seas).
    pub heading: f64,
    /// Directional spreading about the mean heading.
    pub spreading: Spreading,
}

/// A sea state: the sum of independent partitions (e.g. wind sea + swell).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeaState {
    /// The partitions; their spectra add.
    pub components: Vec<SeaComponent>,
}

impl SeaState {
    /// A single-partition sea state.
    pub fn single(spectrum: Spectrum, heading: f64, spreading: Spreading) -> SeaState {
        SeaState {
            components: vec![SeaComponent {
                spectrum,
                heading,
                spreading,
            }],
        }
    }

    /// Wind sea plus swell, each with its own heading and spreading.
    pub fn sea_and_swell(sea: SeaComponent, swell: SeaComponent) -> SeaState {
        SeaState {
            components: vec![sea, swell],
        }
    }

    /// Checks every partition (spectrum, spreading, finite heading) and that there is one.
    pub fn validate(&self) -> Result<()> {
        if self.components.is_empty() {
            return Err(SeaError::param(
                "sea state",
                "no components",
                "at least one (spectrum, heading, spreading)",
            ));
        }
        for c in &self.components {
            c.spectrum.validate()?;
            c.spreading.validate()?;
            if !c.heading.is_finite() {
                return Err(SeaError::param(
                    "heading",
                    c.heading,
                    "finite heading [rad]",
                ));
            }
        }
        Ok(())
    }

    /// Total (omnidirectional) density S(ω) [m²·s/rad].
    pub fn density(&self, omega: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.spectrum.density(omega))
            .sum()
    }

    /// Total m₀ [m²] (sum over the partitions).
    pub fn m0(&self) -> f64 {
        self.components.iter().map(|c| c.spectrum.moment(0)).sum()
    }

    /// Total Hm0 = 4·√m₀ [m].
    pub fn hm0(&self) -> f64 {
        4.0 * self.m0().sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dnv_gamma_table() {
        // marine.md §4.2 test vectors.
        for (hs, tp, g) in [
            (2.5, 7.0, 1.9323),
            (3.0, 8.0, 1.5502),
            (2.0, 6.0, 2.3892),
            (1.5, 5.0, 2.8724),
            (3.0, 10.0, 1.0),
        ] {
            assert!((dnv_jonswap_gamma(hs, tp) - g).abs() < 5e-5, "{hs} {tp}");
        }
        assert_eq!(dnv_jonswap_gamma(4.0, 7.0), 5.0);
    }

    #[test]
    fn jonswap_m0_test_value() {
        let s = Spectrum::Jonswap {
            hs: 2.5,
            tp: 7.0,
            gamma: None,
        };
        let m0 = s.moment(0);
        assert!((m0 - 0.3897).abs() < 0.0003, "m0 = {m0}");
    }

    #[test]
    fn m0_is_hs2_over_16() {
        let hs = 3.0;
        let mut cases = vec![Spectrum::PiersonMoskowitz { hs, tp: 9.0 }];
        for g in [1.0, 1.5, 2.0, 3.3, 5.0] {
            cases.push(Spectrum::Jonswap {
                hs,
                tp: 9.0,
                gamma: Some(g),
            });
        }
        for s in cases {
            let r = s.moment(0) / (hs * hs / 16.0);
            assert!((r - 1.0).abs() < 0.005, "{s:?}: {r}");
        }
    }

    #[test]
    fn pm_periods() {
        let s = Spectrum::PiersonMoskowitz { hs: 2.0, tp: 10.0 };
        // Exact PM: Tz/Tp = (π/5)^{1/4}·... = 0.7104, T1/Tp = 0.7718.
        assert!((s.tz() / 10.0 - 0.7104).abs() < 1e-3, "{}", s.tz());
        assert!((s.t1() / 10.0 - 0.7718).abs() < 1e-3, "{}", s.t1());
        assert!((s.peak_period() - 10.0).abs() < 1e-3);
    }

    #[test]
    fn jonswap_period_fit() {
        for g in [1.0, 2.0, 3.3, 5.0] {
            let s = Spectrum::Jonswap {
                hs: 2.0,
                tp: 8.0,
                gamma: Some(g),
            };
            let fit = 0.6673 + 0.05037 * g - 0.006230 * g * g + 0.0003341 * g * g * g;
            assert!(
                (s.tz() / 8.0 / fit - 1.0).abs() < 0.01,
                "γ {g}: {}",
                s.tz() / 8.0
            );
            assert!(
                (s.peak_period() - 8.0).abs() < 1e-3,
                "γ {g}: Tp {}",
                s.peak_period()
            );
        }
    }

    #[test]
    fn torsethaugen_integrates_and_has_two_peaks() {
        for (hs, tp) in [
            (2.0, 5.0),
            (3.0, 8.0),
            (2.0, 12.0),
            (4.0, 15.0),
            (1.0, 20.0),
        ] {
            let s = Spectrum::Torsethaugen { hs, tp };
            let r = s.moment(0) / (hs * hs / 16.0);
            // The simplified model's A_γ fit over-normalises by up to 3.4 % (γ ≈ 2–3.3).
            assert!(r > 0.99 && r < 1.04, "Hs {hs} Tp {tp}: m0 ratio {r}");
            let parts = torsethaugen_parts(hs, tp);
            let h2: f64 = parts.iter().map(|p| p.hs * p.hs).sum();
            assert!((h2 / (hs * hs) - 1.0).abs() < 1e-12);
        }
        // Swell-dominated Hs 2 m, Tp 12 s: primary at Tp, secondary wind sea near 6.6·H^{1/3}.
        let p = torsethaugen_parts(2.0, 12.0);
        assert_eq!(p[0].tp, 12.0);
        assert!(p[1].tp < 8.0 && p[1].hs > 0.5);
        let s = Spectrum::Torsethaugen { hs: 2.0, tp: 12.0 };
        assert!((s.peak_period() - 12.0).abs() < 0.2);
    }

    #[test]
    fn spreading_integrates_to_one() {
        for sp in [
            Spreading::Cos2s { s: 1.0 },
            Spreading::Cos2s { s: 5.0 },
            Spreading::Cos2s { s: 15.0 },
            Spreading::Cos2s { s: 75.0 },
            Spreading::CosN { n: 2.0 },
            Spreading::CosN { n: 4.0 },
            Spreading::CosN { n: 10.0 },
        ] {
            let hw = sp.half_width();
            let i = simpson(|t| sp.density(t), -hw, hw, 20_000);
            assert!((i - 1.0).abs() < 1e-9, "{sp:?}: {i}");
            for n in [1usize, 5, 11, 36] {
                let d = sp.discretize(n);
                assert_eq!(d.len(), n);
                let sum: f64 = d.iter().map(|x| x.1).sum();
                assert!((sum - 1.0).abs() < 1e-12);
                // Symmetric about the mean heading.
                for j in 0..n {
                    assert!((d[j].0 + d[n - 1 - j].0).abs() < 1e-12);
                    assert!((d[j].1 - d[n - 1 - j].1).abs() < 1e-12);
                }
            }
        }
        assert_eq!(Spreading::None.discretize(9), vec![(0.0, 1.0)]);
        // Extremely narrow spreading with an even number of sectors: no NaN.
        let d = Spreading::Cos2s { s: 1e7 }.discretize(4);
        let sum: f64 = d.iter().map(|x| x.1).sum();
        assert!((sum - 1.0).abs() < 1e-12 && d.iter().all(|x| x.1.is_finite()));
    }

    #[test]
    fn invalid_parameters_refused() {
        assert!(Spectrum::PiersonMoskowitz { hs: -1.0, tp: 8.0 }
            .validate()
            .is_err());
        assert!(Spectrum::Jonswap {
            hs: 1.0,
            tp: 8.0,
            gamma: Some(0.5)
        }
        .validate()
        .is_err());
        assert!(Spreading::Cos2s { s: f64::NAN }.validate().is_err());
        assert!(Spectrum::Jonswap {
            hs: 1.0,
            tp: 8.0,
            gamma: Some(40.0)
        }
        .validate()
        .is_err());
        assert!(SeaState { components: vec![] }.validate().is_err());
    }
}
