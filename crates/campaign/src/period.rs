//! The peak period of a sea state given by its zero-up-crossing period, for scatter diagrams
//! in Hs × Tz (the DNV-RP-C205 / IACS North Atlantic diagram is one).
//!
//! The campaign runs a spectrum parametrised by Hs and Tp, so a Tz class needs the Tp whose
//! spectrum has that Tz = 2π·√(m₀/m₂). For JONSWAP with the DNV default γ(Tp/√Hs)
//! (`docs/sea.md` §5) the ratio Tz/Tp depends on γ, which depends on Tp, so Tp is found as the
//! root of Tz(spectrum(Hs, Tp)) − Tz = 0, Tz(·) from gw-sea's numerical spectral moments, by
//! bisection (Tz increases with Tp at fixed Hs and γ; over a γ transition the root stays
//! unique because Tz/Tp falls with γ more slowly than Tp rises). The DNV-RP-C205 §3.5.5 fit
//! Tz/Tp = 0.6673 + 0.05037γ − 0.006230γ² + 0.0003341γ³ is the independent check in the tests
//! (it is a fit, good to about 0.5 %). Torsethaugen spectra need Tp classes.

use gw_sea::Spectrum;

/// A spectrum family that can be parametrised by (Hs, Tp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Family {
    /// JONSWAP with a given γ or the DNV default.
    Jonswap,
    /// Pierson–Moskowitz.
    PiersonMoskowitz,
    /// Torsethaugen (two peaks).
    Torsethaugen,
}

impl Family {
    /// The gw-sea spectrum of this family [Hs m, Tp s, γ −].
    pub fn spectrum(self, hs: f64, tp: f64, gamma: Option<f64>) -> Spectrum {
        match self {
            Family::Jonswap => Spectrum::Jonswap { hs, tp, gamma },
            Family::PiersonMoskowitz => Spectrum::PiersonMoskowitz { hs, tp },
            Family::Torsethaugen => Spectrum::Torsethaugen { hs, tp },
        }
    }

    /// The name used in scenario files (`[sea_state] spectrum`).
    pub fn name(self) -> &'static str {
        match self {
            Family::Jonswap => "jonswap",
            Family::PiersonMoskowitz => "pierson-moskowitz",
            Family::Torsethaugen => "torsethaugen",
        }
    }
}

/// Tz/Tp of a spectrum of `family` with peak factor `gamma`: JONSWAP (and PM, γ = 1) scale
/// exactly, S(ω; Hs, Tp) = Hs²·Tp·F(ω·Tp), so Tz/Tp depends on γ alone; it is evaluated with
/// gw-sea's moments at Hs = 1 m, Tp = 10 s.
fn ratio(family: Family, gamma: Option<f64>) -> f64 {
    family.spectrum(1.0, 10.0, gamma).tz() / 10.0
}

/// Root of the increasing function `f` in [a, b] (f(a) < 0 < f(b)) by the Illinois variant of
/// regula falsi (Dowell & Jarratt 1971), to 10⁻¹² relative in x.
fn illinois(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> Option<f64> {
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa < 0.0 && fb > 0.0) {
        return None;
    }
    let mut side = 0;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a).abs() <= 1e-12 * c.abs() {
            return Some(c);
        }
        if fc < 0.0 {
            a = c;
            fa = fc;
            if side == -1 {
                fb /= 2.0;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa /= 2.0;
            }
            side = 1;
        }
        if (b - a).abs() <= 1e-12 * b.abs() {
            return Some(0.5 * (a + b));
        }
    }
    Some(0.5 * (a + b))
}

/// The peak period Tp [s] whose spectrum of `family` with significant height `hs` [m] (and γ,
/// if given) has the zero-up-crossing period `tz` [s]; `None` if none in 0.5·Tz … 3·Tz has it.
///
/// JONSWAP with a given γ and PM: Tp = Tz / (Tz/Tp)(γ). JONSWAP with the DNV default γ: γ = 5
/// for Tp/√Hs ≤ 3.6 and 1 for Tp/√Hs ≥ 5 (constant ratios there); in between the root of
/// Tp·(Tz/Tp)(γ(Tp/√Hs)) = Tz, by [`illinois`]. Torsethaugen: `None` (Tz classes do not name
/// one two-peak sea state; give Tp classes).
pub fn tp_from_tz(family: Family, hs: f64, tz: f64, gamma: Option<f64>) -> Option<f64> {
    if !(hs > 0.0 && tz > 0.0) {
        return None;
    }
    match (family, gamma) {
        (Family::Jonswap, Some(_)) | (Family::PiersonMoskowitz, _) => {
            Some(tz / ratio(family, gamma))
        }
        (Family::Jonswap, None) => {
            let s = hs.sqrt();
            let tp5 = tz / ratio(family, Some(5.0));
            if tp5 / s <= 3.6 {
                return Some(tp5);
            }
            let tp1 = tz / ratio(family, Some(1.0));
            if tp1 / s >= 5.0 {
                return Some(tp1);
            }
            let g = |tp: f64| gw_sea::spectrum::dnv_jonswap_gamma(hs, tp);
            illinois(|tp| tp * ratio(family, Some(g(tp))) - tz, 3.6 * s, 5.0 * s)
        }
        // the two-peak spectrum's Tz(Tp) folds (the swell peak sits at a period set by Hs):
        // a Tz class does not name one sea state; such diagrams need Tp classes
        (Family::Torsethaugen, _) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dnv_ratio(g: f64) -> f64 {
        0.6673 + 0.05037 * g - 0.006230 * g * g + 0.0003341 * g * g * g
    }

    #[test]
    fn tz_to_tp_agrees_with_the_dnv_fit() {
        // Pierson-Moskowitz: Tp = 1.4049·Tz (DNV-RP-C205 §3.5.5.1), γ = 1 in the fit
        let tp = tp_from_tz(Family::PiersonMoskowitz, 2.0, 7.0, None).unwrap();
        assert!((tp / 7.0 - 1.0 / dnv_ratio(1.0)).abs() < 0.005, "{tp}");
        // JONSWAP with the DNV default γ: the solved Tp reproduces Tz and the fit's ratio
        // γ = 5 (Tp/√Hs ≤ 3.6), the transition (two), γ = 1 (Tp/√Hs ≥ 5)
        for (hs, tz) in [(1.5, 5.5), (0.5, 3.5), (4.0, 6.5), (6.0, 8.5), (2.5, 12.5)] {
            let tp = tp_from_tz(Family::Jonswap, hs, tz, None).unwrap();
            let s = Family::Jonswap.spectrum(hs, tp, None);
            assert!(
                (s.tz() - tz).abs() < 1e-9 * tz,
                "Hs {hs} Tz {tz}: {}",
                s.tz()
            );
            let g = gw_sea::spectrum::dnv_jonswap_gamma(hs, tp);
            assert!(
                (tz / tp - dnv_ratio(g)).abs() < 0.006,
                "Hs {hs} Tz {tz}: Tp {tp}, γ {g}, ratio {} vs fit {}",
                tz / tp,
                dnv_ratio(g)
            );
        }
        assert_eq!(tp_from_tz(Family::Torsethaugen, 2.5, 9.5, None), None);
    }
}
