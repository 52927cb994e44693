//! Gain, phase and delay margins of a sampled loop from its loop transfer L(e^{iωT})
//! (`sampled::SampledLoop::loop_transfer`), on a logarithmic frequency grid up to the Nyquist
//! frequency 1/(2T) with every crossing refined by bisection.
//!
//! * gain margin: −20·log₁₀|L| at each phase crossover (L real and negative), the smallest;
//! * phase margin: 180° − |arg L| (arg in (−180°, 180°]) at each gain crossover (|L| = 1),
//!   the smallest: the angle L would have to turn to reach −1 (for the usual crossover with
//!   arg L in (−180°, 0°] this is 180° + arg L; a resonance lifting |L| to 1 at another
//!   phase counts with its own angle);
//! * delay margin: at each gain crossover the phase lag a pure delay must add to bring L to
//!   −1, ((arg L + 180°) mod 360°) [rad], over the crossover frequency [rad/s], the smallest:
//!   the extra delay that brings the loop to the stability limit (Åström & Murray, *Feedback
//!   Systems*, 2nd ed., §10.3; for a sampled loop the continuous delay at the plant input).

use crate::eig::C64;

/// Lowest frequency of the search grid [Hz].
pub const F_MIN: f64 = 1e-3;
/// Grid points per decade.
pub const PER_DECADE: usize = 200;
/// Bisection steps per crossing (frequency resolution 2^−40 of a grid cell).
const BISECT: usize = 40;

/// Margins of one loop.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Margins {
    /// Gain margin [dB] (`None`: no phase crossover below Nyquist).
    pub gain_db: Option<f64>,
    /// Frequency of that phase crossover [Hz].
    pub phase_crossover_hz: Option<f64>,
    /// Phase margin [deg] (`None`: no gain crossover).
    pub phase_deg: Option<f64>,
    /// Frequency of that gain crossover [Hz].
    pub gain_crossover_hz: Option<f64>,
    /// Delay margin [s].
    pub delay_s: Option<f64>,
    /// Every crossing found: (frequency [Hz], `gain` crossover with its phase margin [deg] or
    /// `phase` crossover with its gain margin [dB]).
    pub crossings: Vec<(f64, String, f64)>,
}

fn bisect(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..BISECT {
        let c = (a * b).sqrt();
        if (f(c) > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    (a * b).sqrt()
}

/// The frequency grid [Hz] from [`F_MIN`] to just below `f_max`.
pub fn grid(f_max: f64) -> Vec<f64> {
    let decades = (f_max / F_MIN).log10();
    let n = (decades * PER_DECADE as f64).ceil() as usize;
    (0..n)
        .map(|k| F_MIN * 10f64.powf(k as f64 / PER_DECADE as f64))
        .filter(|&f| f < f_max * (1.0 - 1e-6))
        .collect()
}

/// The margins of the loop with transfer `l(f)` below `f_max` [Hz].
pub fn margins(l: &dyn Fn(f64) -> C64, f_max: f64) -> Margins {
    let fs = grid(f_max);
    let vals: Vec<C64> = fs.iter().map(|&f| l(f)).collect();
    let mut gm: Option<(f64, f64)> = None;
    let mut pm: Option<(f64, f64, f64)> = None;
    let mut dm: Option<f64> = None;
    let mut crossings = Vec::new();
    for k in 1..fs.len() {
        let (a, b) = (vals[k - 1], vals[k]);
        if !(a.re.is_finite() && b.re.is_finite()) {
            continue;
        }
        // phase crossover: Im L changes sign where Re L < 0
        if (a.im > 0.0) != (b.im > 0.0) && (a.re < 0.0 || b.re < 0.0) {
            let f = bisect(&|f| l(f).im, fs[k - 1], fs[k]);
            let v = l(f);
            if v.re < 0.0 {
                let g = -20.0 * v.norm().log10();
                crossings.push((f, "phase".to_string(), g));
                if gm.is_none_or(|(g0, _)| g < g0) {
                    gm = Some((g, f));
                }
            }
        }
        // gain crossover: |L| − 1 changes sign
        if (a.norm() > 1.0) != (b.norm() > 1.0) {
            let f = bisect(&|f| l(f).norm().ln(), fs[k - 1], fs[k]);
            let v = l(f);
            let a = v.arg().to_degrees();
            let p = 180.0 - a.abs();
            let lag = (a + 180.0).rem_euclid(360.0);
            let delay = lag.to_radians() / (std::f64::consts::TAU * f);
            crossings.push((f, "gain".to_string(), p));
            if pm.is_none_or(|(p0, _, _)| p < p0) {
                pm = Some((p, f, delay));
            }
            dm = Some(dm.map_or(delay, |d: f64| d.min(delay)));
        }
    }
    Margins {
        gain_db: gm.map(|x| x.0),
        phase_crossover_hz: gm.map(|x| x.1),
        phase_deg: pm.map(|x| x.0),
        gain_crossover_hz: pm.map(|x| x.1),
        delay_s: dm,
        crossings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An integrator with a pure delay, L = K e^{−iωτ}/(iω): crossover at ω = K, phase margin
    /// 90° − Kτ (in degrees), delay margin π/(2K) − τ, phase crossover at ωτ = π/2 with gain
    /// margin −20 log₁₀(2Kτ/π).
    #[test]
    fn integrator_with_delay() {
        let (k, tau) = (2.0, 0.1);
        let l = |f: f64| {
            let w = std::f64::consts::TAU * f;
            C64::from_polar(k / w, -w * tau - std::f64::consts::FRAC_PI_2)
        };
        let m = margins(&l, 50.0);
        let pm = 90.0 - (k * tau).to_degrees();
        assert!((m.phase_deg.unwrap() - pm).abs() < 1e-6, "{m:?}");
        assert!((m.gain_crossover_hz.unwrap() - k / std::f64::consts::TAU).abs() < 1e-9);
        assert!((m.delay_s.unwrap() - (std::f64::consts::FRAC_PI_2 / k - tau)).abs() < 1e-9);
        let gm = -20.0 * (2.0 * k * tau / std::f64::consts::PI).log10();
        assert!((m.gain_db.unwrap() - gm).abs() < 1e-6);
    }
}
