//! 6-DOF vessel-motion synthesis from RAOs and a directional sea state.
//!
//! Method (`docs/sea.md` §Synthesis):
//!
//! 1. Each partition's spectrum is cut to [ω_lo, ω_hi] (cumulative-energy fractions, or the
//!    user's limits) and split into `n_frequencies` **equal-area bands** (fewer if the record
//!    is too short to resolve them: the narrowest band must span two FFT bins); bands wider
//!    than `max_band_width` are split further (so narrow RAO peaks far from the spectral peak
//!    are still sampled). Every component has **a random frequency inside its band** and a
//!    random phase (both from `ChaCha8Rng` raw `next_u64` values). Directions: a band wide
//!    enough for one FFT bin pair per spreading heading carries one component per heading
//!    (each in its own sub-band, amplitude² = 2·area·w_j: exact directional weights); a
//!    narrower band (near the spectral peak) carries one component whose heading comes from a
//!    golden-ratio (Kronecker) sequence over the cumulative heading weights, amplitude² =
//!    2·area ("one direction per frequency", so no two components share a frequency and the
//!    amplitudes stay deterministic).
//! 2. The frequencies are placed on the grid of an inverse real FFT whose period N·dt is the
//!    record length rounded up to a fast FFT size, so the record **cannot repeat** within the
//!    run; a component whose bin is taken moves to the nearest free bin (at most a few bins,
//!    i.e. a few 10⁻⁴ rad/s for a 3 h record), so every component keeps its own frequency.
//! 3. Complex amplitudes per bin are summed for the wave elevation and the 6 DOFs
//!    (C = a·e^{iε}·H(ω, β)); velocities and accelerations are the **analytic** derivatives
//!    (iω·C, −ω²·C) of the same sum, each evaluated with one inverse FFT (20 FFTs in all).
//! 4. Self-checks: record variance of every DOF and of the elevation against the spectral
//!    value of the discretised sea Σ a²|H|²/2 (they agree to ~10⁻⁴ for a full-length record:
//!    distinct FFT bins are orthogonal over the period); Hm0 of the elevation record against
//!    4√m₀ of the sea state; and, as a diagnostic of the discretisation, the spectral value
//!    against a fine quadrature of ∫∫|H|²·S·D dω dβ.

use std::f64::consts::PI;

use num_complex::Complex64;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SeaError};
use crate::rao::{Dof, Rao};
use crate::spectrum::{simpson, SeaState, Spectrum};

/// Largest number of output samples (2²³ ≈ 8.4 M, e.g. 3 h at 700 Hz).
pub const MAX_SAMPLES: usize = 1 << 23;

/// Fewest equal-area bands per partition, whatever the record length.
pub const MIN_BANDS: usize = 16;

/// Options of [`synthesize`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SynthesisOptions {
    /// Record length [s] (the series covers t₀ … t₀ + duration, both ends included).
    pub duration: f64,
    /// Sample interval [s].
    pub dt: f64,
    /// Seed of the `ChaCha8Rng` random stream.
    pub seed: u64,
    /// Equal-area bands per partition (before splitting wide bands; reduced automatically for
    /// records too short to resolve them, see [`SynthesisReport::n_bands`]) [-].
    pub n_frequencies: usize,
    /// Discrete spreading headings per spread partition (equal sectors of the spreading
    /// support; odd puts one on the mean heading) [-].
    pub n_headings: usize,
    /// Lower discretisation limit [rad/s]; `None` = where the cumulative energy reaches 10⁻⁵.
    pub omega_min: Option<f64>,
    /// Upper discretisation limit [rad/s]; `None` = where 1 − `tail_fraction` of the energy is
    /// reached. Always limited to 0.95 × the Nyquist frequency π/dt.
    pub omega_max: Option<f64>,
    /// Fraction of each partition's m₀ left out above the automatic ω_max [-].
    pub tail_fraction: f64,
    /// Largest band width [rad/s]; wider equal-area bands are split (but never below two FFT
    /// bins, 4π/(N·dt)), so narrow RAO peaks in the spectral tails are sampled densely.
    pub max_band_width: f64,
    /// Time of the first sample [s].
    pub t0: f64,
}

impl Default for SynthesisOptions {
    fn default() -> Self {
        SynthesisOptions {
            duration: 10_800.0,
            dt: 0.05,
            seed: 0,
            n_frequencies: 400,
            n_headings: 9,
            omega_min: None,
            omega_max: None,
            tail_fraction: 1e-3,
            max_band_width: 0.0025,
            t0: 0.0,
        }
    }
}

impl SynthesisOptions {
    fn validate(&self) -> Result<usize> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(SeaError::param("dt", self.dt, "finite dt > 0 s"));
        }
        if !(self.duration.is_finite() && self.duration >= self.dt) {
            return Err(SeaError::param(
                "duration",
                self.duration,
                "finite duration ≥ dt [s]",
            ));
        }
        let n = (self.duration / self.dt + 1e-9).floor() as usize + 1;
        if n > MAX_SAMPLES {
            return Err(SeaError::param(
                "duration/dt",
                n,
                "at most 2^23 samples (use a larger dt or a shorter duration)",
            ));
        }
        if self.n_frequencies == 0 || self.n_frequencies > 100_000 {
            return Err(SeaError::param(
                "n_frequencies",
                self.n_frequencies,
                "1 … 100000",
            ));
        }
        if self.n_headings == 0 || self.n_headings > 361 {
            return Err(SeaError::param("n_headings", self.n_headings, "1 … 361"));
        }
        if !(self.tail_fraction >= 0.0 && self.tail_fraction < 0.1) {
            return Err(SeaError::param(
                "tail_fraction",
                self.tail_fraction,
                "0 ≤ fraction < 0.1",
            ));
        }
        if !(self.max_band_width.is_finite() && self.max_band_width > 0.0) {
            return Err(SeaError::param(
                "max_band_width",
                self.max_band_width,
                "finite width > 0 rad/s",
            ));
        }
        if !self.t0.is_finite() {
            return Err(SeaError::param("t0", self.t0, "finite start time [s]"));
        }
        for (name, w) in [("omega_min", self.omega_min), ("omega_max", self.omega_max)] {
            if let Some(w) = w {
                if !(w.is_finite() && w > 0.0) {
                    return Err(SeaError::param(name, w, "finite ω > 0 rad/s"));
                }
            }
        }
        if let (Some(a), Some(b)) = (self.omega_min, self.omega_max) {
            if a >= b {
                return Err(SeaError::param("omega_min", a, "omega_min < omega_max"));
            }
        }
        Ok(n)
    }
}

/// One synthesised wave component (for reproduction or analytic evaluation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveComponent {
    /// Frequency ω [rad/s] (on the FFT grid).
    pub omega: f64,
    /// Elevation amplitude a [m].
    pub amplitude: f64,
    /// Phase ε [rad]: η contribution a·cos(ω·t + ε) at the reference point.
    pub phase: f64,
    /// Heading β [rad] (internal convention).
    pub heading: f64,
    /// Index of the sea-state partition it belongs to.
    pub partition: usize,
}

/// Record vs spectral variance of one signal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VarianceCheck {
    /// Spectral variance of the discretised sea: Σ over the components of a²·|H|²/2
    /// (= Σ |H|²·S·Δω·w) [m², rad²]. The record must match it.
    pub spectral: f64,
    /// Continuous reference ∫∫|H|²·S·D dω dβ over the discretised range and spreading
    /// headings (Simpson, 4000 intervals per partition and heading) [m², rad²]; the difference
    /// to `spectral` is the discretisation (sampling) error of the random frequencies and
    /// headings.
    pub continuous: f64,
    /// Variance of the synthesised record [m², rad²].
    pub record: f64,
    /// Mean of the synthesised record [m, rad].
    pub mean: f64,
}

impl VarianceCheck {
    /// (record − spectral)/spectral; 0 when the spectral variance is negligible (< 10⁻¹⁶).
    pub fn relative_error(&self) -> f64 {
        if self.spectral < 1e-16 {
            0.0
        } else {
            (self.record - self.spectral) / self.spectral
        }
    }

    /// (spectral − continuous)/continuous: sampling error of the discretisation; 0 when the
    /// continuous variance is negligible (< 10⁻¹⁶).
    pub fn discretisation_error(&self) -> f64 {
        if self.continuous < 1e-16 {
            0.0
        } else {
            (self.spectral - self.continuous) / self.continuous
        }
    }
}

/// Self-checks of one synthesis run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SynthesisReport {
    /// Per DOF surge … yaw.
    pub dofs: [VarianceCheck; 6],
    /// Wave elevation at the reference point.
    pub elevation: VarianceCheck,
    /// 4·√m₀ of the whole sea state (no range cut) [m].
    pub hm0_spectral: f64,
    /// 4·σ of the elevation record [m].
    pub hm0_record: f64,
    /// Fraction of the sea state's m₀ outside the discretised ranges [-].
    pub energy_fraction_outside: f64,
    /// Fraction of the discretised m₀ at frequencies above the RAO table (where H = 0) [-].
    pub energy_fraction_above_rao: f64,
    /// Discretisation range per partition (ω_lo, ω_hi) [rad/s].
    pub omega_ranges: Vec<(f64, f64)>,
    /// Number of wave components.
    pub n_components: usize,
    /// Equal-area bands used per partition (`n_frequencies`, or fewer where the record's
    /// frequency resolution 2π/(N·dt) cannot separate more), before splitting wide bands.
    pub n_bands: Vec<usize>,
    /// FFT length N; the signal period is N·dt.
    pub fft_len: usize,
    /// Period after which the synthesised signal would repeat, N·dt [s] (≥ the duration).
    pub repeat_period: f64,
    /// Components moved off their drawn bin because it was taken.
    pub moved_components: usize,
    /// Components that had to share a bin (record shorter than the frequency resolution the
    /// discretisation needs); 0 in normal use.
    pub shared_bins: usize,
    /// The components used.
    pub components: Vec<WaveComponent>,
}

impl SynthesisReport {
    /// Largest |relative error| of record vs spectral variance over the elevation and the DOFs
    /// with a non-negligible response.
    pub fn worst_relative_error(&self) -> f64 {
        self.dofs
            .iter()
            .chain(std::iter::once(&self.elevation))
            .map(|c| c.relative_error().abs())
            .fold(0.0, f64::max)
    }
}

/// Synthesised motion on a uniform time grid at the RAO reference point.
///
/// Positions are η₁…η₆ of `docs/conventions.md` (surge, sway, heave [m]; roll, pitch, yaw
/// [rad]); velocities [m/s, rad/s] and accelerations [m/s², rad/s²] are their exact time
/// derivatives (rates of the small-angle rotations, i.e. Euler-angle rates to first order).
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSeries {
    t0: f64,
    dt: f64,
    reference_point: [f64; 3],
    pos: [Vec<f64>; 6],
    vel: [Vec<f64>; 6],
    acc: [Vec<f64>; 6],
    elevation: Vec<f64>,
    elevation_rate: Vec<f64>,
}

/// (positions, velocities, accelerations) per DOF surge … yaw.
pub type MotionSample = ([f64; 6], [f64; 6], [f64; 6]);

impl MotionSeries {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.elevation.len()
    }

    /// True if there are no samples (never for a synthesised series).
    pub fn is_empty(&self) -> bool {
        self.elevation.is_empty()
    }

    /// Time of the first sample [s].
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Sample interval [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of the last sample [s].
    pub fn t_end(&self) -> f64 {
        self.t0 + self.dt * (self.len() - 1) as f64
    }

    /// Time of sample `i` [s].
    pub fn time(&self, i: usize) -> f64 {
        self.t0 + self.dt * i as f64
    }

    /// Reference point (vessel coordinates [m]) of the motion.
    pub fn reference_point(&self) -> [f64; 3] {
        self.reference_point
    }

    /// Position record of one DOF [m or rad].
    pub fn position(&self, dof: Dof) -> &[f64] {
        &self.pos[dof.index()]
    }

    /// Velocity record of one DOF [m/s or rad/s].
    pub fn velocity(&self, dof: Dof) -> &[f64] {
        &self.vel[dof.index()]
    }

    /// Acceleration record of one DOF [m/s² or rad/s²].
    pub fn acceleration(&self, dof: Dof) -> &[f64] {
        &self.acc[dof.index()]
    }

    /// Wave elevation at the reference point [m].
    pub fn elevation(&self) -> &[f64] {
        &self.elevation
    }

    /// Rate of the wave elevation at the reference point [m/s].
    pub fn elevation_rate(&self) -> &[f64] {
        &self.elevation_rate
    }

    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.len();
        let x = ((t - self.t0) / self.dt).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n - 2);
        (i, x - i as f64)
    }

    /// Motion at time `t` [s] by cubic Hermite interpolation between grid points: positions
    /// from (position, velocity), velocities from (velocity, acceleration), accelerations as
    /// the derivative of that velocity cubic. Exact at grid points; O(dt⁴) errors in between.
    /// Times outside [t₀, t_end] are clamped to the ends ([`MotionSeries::try_sample`] refuses
    /// them instead).
    pub fn sample(&self, t: f64) -> MotionSample {
        let (i, s) = self.locate(t);
        let h = self.dt;
        let s2 = s * s;
        let s3 = s2 * s;
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        );
        let mut out = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for d in 0..6 {
            let (p0, p1) = (self.pos[d][i], self.pos[d][i + 1]);
            let (v0, v1) = (self.vel[d][i], self.vel[d][i + 1]);
            let (a0, a1) = (self.acc[d][i], self.acc[d][i + 1]);
            out.0[d] = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
            out.1[d] = h00 * v0 + h10 * h * a0 + h01 * v1 + h11 * h * a1;
            out.2[d] = (d00 * v0 + d01 * v1) / h + d10 * a0 + d11 * a1;
        }
        out
    }

    /// Like [`MotionSeries::sample`] but `None` outside [t₀, t_end] (or for a non-finite t).
    pub fn try_sample(&self, t: f64) -> Option<MotionSample> {
        let eps = 1e-9 * self.dt;
        if t.is_finite() && t >= self.t0 - eps && t <= self.t_end() + eps {
            Some(self.sample(t))
        } else {
            None
        }
    }

    /// Wave elevation at the reference point at time `t` [s] (cubic Hermite, clamped) [m].
    pub fn elevation_at(&self, t: f64) -> f64 {
        let (i, s) = self.locate(t);
        let h = self.dt;
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * self.elevation[i]
            + (s3 - 2.0 * s2 + s) * h * self.elevation_rate[i]
            + (-2.0 * s3 + 3.0 * s2) * self.elevation[i + 1]
            + (s3 - s2) * h * self.elevation_rate[i + 1]
    }
}

/// Cumulative energy of one spectrum on a fine grid (trapezoid), for equal-area bands.
struct Cumulative {
    w: Vec<f64>,
    f: Vec<f64>,
    s: Vec<f64>,
}

impl Cumulative {
    fn new(s: &Spectrum) -> Cumulative {
        let (a, b) = s.support();
        let n = 20_000;
        let h = (b - a) / n as f64;
        let w: Vec<f64> = (0..=n).map(|i| a + h * i as f64).collect();
        let dens: Vec<f64> = w.iter().map(|&x| s.density(x)).collect();
        let mut f = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        f.push(0.0);
        for i in 1..=n {
            acc += 0.5 * h * (dens[i - 1] + dens[i]);
            f.push(acc);
        }
        Cumulative { w, f, s: dens }
    }

    /// Largest tabulated density [m²·s/rad] in [lo, hi].
    fn max_density(&self, lo: f64, hi: f64) -> f64 {
        self.w
            .iter()
            .zip(&self.s)
            .filter(|(w, _)| **w >= lo && **w <= hi)
            .map(|(_, s)| *s)
            .fold(0.0, f64::max)
    }

    fn total(&self) -> f64 {
        self.f[self.f.len() - 1]
    }

    /// F(ω) by linear interpolation (0 below, total above the grid).
    fn at(&self, x: f64) -> f64 {
        let n = self.w.len();
        if x <= self.w[0] {
            return 0.0;
        }
        if x >= self.w[n - 1] {
            return self.total();
        }
        // x lies strictly inside the grid here, so j ∈ [0, n − 2]; the clamp keeps a NaN
        // grid (impossible after `Spectrum::validate`) from indexing out of bounds
        let j = self
            .w
            .partition_point(|&v| v <= x)
            .saturating_sub(1)
            .min(n - 2);
        let t = (x - self.w[j]) / (self.w[j + 1] - self.w[j]);
        self.f[j] + t * (self.f[j + 1] - self.f[j])
    }

    /// ω with F(ω) = y (inverse of `at` on the grid).
    fn inverse(&self, y: f64) -> f64 {
        let n = self.w.len();
        if y <= 0.0 {
            return self.w[0];
        }
        if y >= self.total() {
            return self.w[n - 1];
        }
        let j = self.f.partition_point(|&v| v <= y).clamp(1, n - 1) - 1;
        let df = self.f[j + 1] - self.f[j];
        if df <= 0.0 {
            return self.w[j];
        }
        self.w[j] + (y - self.f[j]) / df * (self.w[j + 1] - self.w[j])
    }
}

/// Smallest even number ≥ n whose prime factors are all ≤ 13 (fast sizes for rustfft).
fn fast_len(n: usize) -> usize {
    let mut m = n.max(2);
    if m % 2 == 1 {
        m += 1;
    }
    loop {
        let mut r = m;
        for p in [2usize, 3, 5, 7, 11, 13] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 2;
    }
}

/// Uniform [0, 1) from the raw 64-bit output (53 high bits), stable across rand versions.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Synthesises the 6-DOF motion at the RAO reference point and the wave elevation there.
///
/// Deterministic for a given (RAO, sea state, options): the same seed gives the same bytes.
/// Errors: invalid sea state or options, or a (partition heading + spreading sector) heading
/// that the RAO table does not cover.
pub fn synthesize(
    rao: &Rao,
    sea: &SeaState,
    opts: &SynthesisOptions,
) -> Result<(MotionSeries, SynthesisReport)> {
    sea.validate()?;
    let n_samples = opts.validate()?;
    let dt = opts.dt;
    let nyquist = PI / dt;
    let nfft = fast_len(n_samples);
    let dw = 2.0 * PI / (nfft as f64 * dt);
    let nbins = nfft / 2 + 1;

    // 1. Bands and components.
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut comps: Vec<WaveComponent> = Vec::new();
    let mut ranges = Vec::new();
    let mut outside = 0.0;
    let mut m0_total = 0.0;
    let mut sectors_all = Vec::new();
    let mut n_used = Vec::new();
    for (ip, part) in sea.components.iter().enumerate() {
        let cum = Cumulative::new(&part.spectrum);
        let m0 = part.spectrum.moment(0);
        m0_total += m0;
        let mut lo = opts
            .omega_min
            .unwrap_or_else(|| cum.inverse(1e-5 * cum.total()));
        let mut hi = opts
            .omega_max
            .unwrap_or_else(|| cum.inverse((1.0 - opts.tail_fraction) * cum.total()));
        if hi <= dw {
            // the whole spectrum lies below the frequency resolution 2π/duration of the record
            let (_, tp) = part.spectrum.hs_tp();
            return Err(SeaError::param(
                "duration",
                crate::error::num(opts.duration),
                &format!(
                    "a record long enough to resolve the spectrum (Tp = {} s): its energy lies below the resolution 2π/duration = {:.3e} rad/s",
                    crate::error::num(tp),
                    dw
                ),
            ));
        }
        if lo >= 0.95 * nyquist {
            let (_, tp) = part.spectrum.hs_tp();
            return Err(SeaError::param(
                "dt",
                crate::error::num(dt),
                &format!(
                    "a sample interval whose Nyquist frequency π/dt lies above the wave spectrum (Tp = {} s)",
                    crate::error::num(tp)
                ),
            ));
        }
        hi = hi.min(0.95 * nyquist);
        lo = lo.max(dw);
        if hi <= lo {
            return Err(SeaError::param(
                "dt",
                crate::error::num(dt),
                "a sample interval whose Nyquist frequency π/dt lies above the wave spectrum",
            ));
        }
        ranges.push((lo, hi));
        let (flo, fhi) = (cum.at(lo), cum.at(hi));
        outside += (m0 - (fhi - flo)).max(0.0);
        // Frequency resolution of the record: the narrowest equal-area band (at the spectral
        // peak, width ≈ area/S_max) must span at least two FFT bins, else components would
        // share bins and lose their deterministic amplitudes.
        let smax = cum.max_density(lo, hi);
        let cap = ((fhi - flo) / (2.0 * dw * smax)).floor();
        let nband = if cap.is_finite() {
            (cap as usize).clamp(MIN_BANDS.min(opts.n_frequencies), opts.n_frequencies)
        } else {
            opts.n_frequencies
        };
        let area = (fhi - flo) / nband as f64;
        let max_width = opts.max_band_width.max(2.0 * dw);
        let mut bands: Vec<(f64, f64, f64)> = Vec::new();
        let mut prev = lo;
        for i in 1..=nband {
            let e = if i == nband {
                hi
            } else {
                cum.inverse(flo + area * i as f64)
            };
            let width = e - prev;
            if width > 0.0 {
                let nsub = (width / max_width).ceil().max(1.0) as usize;
                for j in 0..nsub {
                    let a = prev + width * j as f64 / nsub as f64;
                    let b = prev + width * (j + 1) as f64 / nsub as f64;
                    let ar = cum.at(b) - cum.at(a);
                    if ar > 0.0 {
                        bands.push((a, b, ar));
                    }
                }
            }
            prev = e;
        }
        let sectors = part.spreading.discretize(opts.n_headings);
        for &(off, _) in &sectors {
            rao.heading_stencil(part.heading + off)?;
        }
        // One heading per band: sector j(i) from a Kronecker (golden-ratio) sequence with a
        // random start over the cumulative sector weights, so every sector gets its share of
        // the bands evenly along the frequency axis.
        let mut cw = Vec::with_capacity(sectors.len());
        let mut accw = 0.0;
        for &(_, w) in &sectors {
            accw += w;
            cw.push(accw);
        }
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let u0 = unit(&mut rng);
        let nsec = sectors.len();
        let mut kron = 0usize;
        for &(a, b, ar) in &bands {
            if nsec > 1 && b - a >= 2.0 * nsec as f64 * dw {
                // Wide band (tails, split bands): one component per sector, each in its own
                // sub-band (rotated by a random offset), amplitude² = 2·area·w_j, so the
                // directional weights are exact here.
                let rot = ((unit(&mut rng) * nsec as f64) as usize).min(nsec - 1);
                let sub = (b - a) / nsec as f64;
                for (j, &(off, wj)) in sectors.iter().enumerate() {
                    let p = (j + rot) % nsec;
                    let w = a + sub * (p as f64 + unit(&mut rng));
                    let phase = 2.0 * PI * unit(&mut rng);
                    comps.push(WaveComponent {
                        omega: w,
                        amplitude: (2.0 * ar * wj).sqrt(),
                        phase,
                        heading: part.heading + off,
                        partition: ip,
                    });
                }
            } else {
                // Narrow band (near the spectral peak, where the record's frequency resolution
                // allows one component): one sector from a golden-ratio (Kronecker) sequence
                // over the cumulative sector weights.
                let u = (u0 + golden * kron as f64).fract() * accw;
                kron += 1;
                let j = cw.partition_point(|&c| c <= u).min(nsec - 1);
                let w = a + unit(&mut rng) * (b - a);
                let phase = 2.0 * PI * unit(&mut rng);
                comps.push(WaveComponent {
                    omega: w,
                    amplitude: (2.0 * ar).sqrt(),
                    phase,
                    heading: part.heading + sectors[j].0,
                    partition: ip,
                });
            }
        }
        n_used.push(nband);
        sectors_all.push(sectors);
    }

    // 2. Bins: nearest free bin within a few bins, else share.
    let mut taken = vec![false; nbins];
    let mut moved = 0usize;
    let mut shared = 0usize;
    let kmax = nbins - 2; // keep the Nyquist bin empty
    let search = 64usize;
    for c in comps.iter_mut() {
        let k0 = ((c.omega / dw).round() as usize).clamp(1, kmax);
        let mut chosen = None;
        'outer: for r in 0..=search {
            for k in [k0 as i64 - r as i64, k0 as i64 + r as i64] {
                if k >= 1 && (k as usize) <= kmax && !taken[k as usize] {
                    chosen = Some(k as usize);
                    break 'outer;
                }
            }
        }
        let k = match chosen {
            Some(k) => {
                if k != k0 {
                    moved += 1;
                }
                k
            }
            None => {
                shared += 1;
                k0
            }
        };
        taken[k] = true;
        c.omega = k as f64 * dw;
    }

    // 3. Complex amplitudes per bin.
    let mut spec: Vec<Vec<Complex64>> = vec![vec![Complex64::new(0.0, 0.0); nbins]; 7];
    let mut comp_var = [0.0f64; 7];
    let mut above = 0.0;
    let mut discretised = 0.0;
    let wmax = rao.omega_max();
    let mut stencils: Vec<(f64, crate::rao::HeadingStencil)> = Vec::new();
    for c in &comps {
        let st = match stencils.iter().find(|(h, _)| *h == c.heading) {
            Some((_, s)) => *s,
            None => {
                let s = rao.heading_stencil(c.heading)?;
                stencils.push((c.heading, s));
                s
            }
        };
        let k = (c.omega / dw).round() as usize;
        let h = rao.response_with(c.omega, &st);
        let base = Complex64::from_polar(c.amplitude, c.phase + c.omega * opts.t0);
        spec[6][k] += base;
        let e = 0.5 * c.amplitude * c.amplitude;
        comp_var[6] += e;
        discretised += e;
        if c.omega > wmax {
            above += e;
        }
        for d in 0..6 {
            spec[d][k] += base * h[d];
            comp_var[d] += e * h[d].norm_sqr();
        }
    }

    // 4. Inverse FFTs.
    let mut planner = RealFftPlanner::<f64>::new();
    let c2r = planner.plan_fft_inverse(nfft);
    let mut input = c2r.make_input_vec();
    let mut output = c2r.make_output_vec();
    let mut scratch = c2r.make_scratch_vec();
    let mut run = |src: &[Complex64], order: u32| -> Result<Vec<f64>> {
        for (k, x) in input.iter_mut().enumerate() {
            let w = k as f64 * dw;
            let f = match order {
                0 => Complex64::new(0.5, 0.0),
                1 => Complex64::new(0.0, 0.5 * w),
                _ => Complex64::new(-0.5 * w * w, 0.0),
            };
            *x = src[k] * f;
        }
        input[0] = Complex64::new(0.0, 0.0);
        input[nbins - 1] = Complex64::new(0.0, 0.0);
        c2r.process_with_scratch(&mut input, &mut output, &mut scratch)
            .map_err(|e| SeaError::param("FFT", e, "a consistent FFT buffer (internal error)"))?;
        Ok(output[..n_samples].to_vec())
    };
    let elevation = run(&spec[6], 0)?;
    let elevation_rate = run(&spec[6], 1)?;
    let mut pos: [Vec<f64>; 6] = Default::default();
    let mut vel: [Vec<f64>; 6] = Default::default();
    let mut acc: [Vec<f64>; 6] = Default::default();
    for d in 0..6 {
        pos[d] = run(&spec[d], 0)?;
        vel[d] = run(&spec[d], 1)?;
        acc[d] = run(&spec[d], 2)?;
    }

    // 5. Checks.
    let record = |x: &[f64]| -> (f64, f64) {
        let m = crate::stats::mean(x);
        (m, crate::stats::variance(x))
    };
    let mut spectral = [0.0f64; 7];
    for (ip, part) in sea.components.iter().enumerate() {
        let (lo, hi) = ranges[ip];
        for &(off, weight) in &sectors_all[ip] {
            let st = rao.heading_stencil(part.heading + off)?;
            for (d, sv) in spectral.iter_mut().enumerate().take(6) {
                *sv += weight
                    * simpson(
                        |w| rao.response_with(w, &st)[d].norm_sqr() * part.spectrum.density(w),
                        lo,
                        hi,
                        4000,
                    );
            }
        }
        spectral[6] += simpson(|w| part.spectrum.density(w), lo, hi, 4000);
    }
    let check = |i: usize, x: &[f64]| -> VarianceCheck {
        let (mean, var) = record(x);
        VarianceCheck {
            spectral: comp_var[i],
            continuous: spectral[i],
            record: var,
            mean,
        }
    };
    let dofs = [
        check(0, &pos[0]),
        check(1, &pos[1]),
        check(2, &pos[2]),
        check(3, &pos[3]),
        check(4, &pos[4]),
        check(5, &pos[5]),
    ];
    let elev = check(6, &elevation);
    let report = SynthesisReport {
        dofs,
        elevation: elev,
        hm0_spectral: 4.0 * m0_total.sqrt(),
        hm0_record: 4.0 * elev.record.sqrt(),
        energy_fraction_outside: outside / m0_total,
        energy_fraction_above_rao: if discretised > 0.0 {
            above / discretised
        } else {
            0.0
        },
        omega_ranges: ranges,
        n_components: comps.len(),
        n_bands: n_used,
        fft_len: nfft,
        repeat_period: nfft as f64 * dt,
        moved_components: moved,
        shared_bins: shared,
        components: comps,
    };
    let series = MotionSeries {
        t0: opts.t0,
        dt,
        reference_point: rao.reference_point(),
        pos,
        vel,
        acc,
        elevation,
        elevation_rate,
    };
    Ok((series, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_lengths() {
        assert_eq!(fast_len(1), 2);
        assert_eq!(fast_len(17), 18);
        let n = fast_len(216_001);
        assert!(
            (216_001..216_201).contains(&n) && n.is_multiple_of(2),
            "{n}"
        );
    }
}
