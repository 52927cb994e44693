//! Motion reference unit (MRU) model: what the PLC sees instead of the true vessel motion.
//!
//! Per simulation step the model (`docs/mru.md`):
//!
//! 1. advances one coloured-noise process per degree of freedom (two cascaded first-order
//!    low-pass filters driven by white noise, discretised exactly, started in their stationary
//!    distribution). The position error is the second filter's output `e`, the rate error its
//!    exact time derivative `(y₁ − e)/τ` (discrete: the per-step difference over dt), so
//!    position and rate noise are consistent;
//! 2. adds the errors to the true pose (accelerations are passed through without noise);
//! 3. delays the measured pose by `latency` steps (keeping only the measurements that will be
//!    output: `latency / output_interval + 1` poses, not one per step of latency);
//! 4. emits a new output every `output_interval` steps and holds it in between;
//! 5. during a dropout window holds the last output and reports the status as invalid.
//!
//! Heave error: its standard deviation is `max(heave.abs_std, heave.rel_std · A)`, A the
//! heave amplitude estimated on line as `√2 ·` the exponentially weighted RMS of the true
//! heave (time constant `heave.amplitude_window`), exact for a sinusoid. This is the Kongsberg
//! "5 cm or 5 %, whichever is larger" specification (Kongsberg Seatex, 5th Generation MRU
//! Products brochure and MRU 5 data sheet; `docs/mru.md` §4).
//!
//! Random numbers: `ChaCha8Rng::seed_from_u64(seed)`, uniform values `(next_u64 >> 11)·2⁻⁵³`,
//! normals by the Box–Muller transform written here, six normals per step in the DOF order
//! surge … yaw, so the sequence depends only on the seed and the step count.

use crate::error::{Error, Result};
use crate::motion::Pose;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Largest MRU latency [steps] [`MruParams::validate`] accepts: a million steps (1000 s at a
/// 1 ms step, 10 s at the smallest step of 10 µs), far above any real unit's milliseconds,
/// so that the delay line (at most `latency / output_interval + 1` poses of 144 bytes) stays
/// below 150 MB whatever the input.
pub const MAX_LATENCY_STEPS: u32 = 1_000_000;

/// Coloured-noise specification of one group of degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Stationary standard deviation of the position error [m or rad] (≥ 0).
    pub std: f64,
    /// Correlation time τ of each of the two cascaded low-pass filters [s] (> 0). The rate
    /// error has standard deviation `std/τ` [m/s or rad/s] (for dt ≪ τ).
    pub tau: f64,
}

impl Noise {
    /// No noise (std 0, τ 1 s).
    pub const ZERO: Noise = Noise { std: 0.0, tau: 1.0 };
}

/// Heave error: slowly varying, standard deviation `max(abs_std, rel_std · A)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeaveNoise {
    /// Absolute floor of the error standard deviation [m] (Kongsberg MRU 5/E/H: 0.05 m).
    pub abs_std: f64,
    /// Error standard deviation relative to the heave amplitude A [-] (Kongsberg: 0.05).
    pub rel_std: f64,
    /// Correlation time τ of each of the two cascaded filters [s] (> 0); slow (seconds to
    /// tens of seconds) like the drift of a real-time heave filter.
    pub tau: f64,
    /// Time constant of the running mean square of the true heave from which A = √2·RMS is
    /// estimated [s] (> 0).
    pub amplitude_window: f64,
}

impl HeaveNoise {
    /// No heave noise.
    pub const ZERO: HeaveNoise = HeaveNoise {
        abs_std: 0.0,
        rel_std: 0.0,
        tau: 10.0,
        amplitude_window: 60.0,
    };
}

/// MRU parameters (SI; intervals as integer numbers of simulation steps).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MruParams {
    /// Output interval [steps] (≥ 1), e.g. 10 for a 100 Hz MRU at a 1 ms step.
    pub output_interval: u32,
    /// Latency (transport delay) of the output [steps].
    pub latency: u32,
    /// Surge and sway error [m].
    pub surge_sway: Noise,
    /// Heave error.
    pub heave: HeaveNoise,
    /// Roll and pitch error [rad] (Kongsberg MRU 5: 0.02° = 3.49e-4 rad; MRU E/H: 0.05°).
    pub roll_pitch: Noise,
    /// Yaw (heading) error [rad].
    pub yaw: Noise,
    /// Dropout windows `(start, end)` [s] of simulation time `step·dt`: for
    /// `start ≤ t < end` the status is invalid and the output holds the last value.
    pub dropouts: Vec<(f64, f64)>,
    /// Seed of the random stream [-].
    pub seed: u64,
}

impl Default for MruParams {
    /// An ideal MRU: every step, no latency, no noise, no dropouts.
    fn default() -> Self {
        MruParams {
            output_interval: 1,
            latency: 0,
            surge_sway: Noise::ZERO,
            heave: HeaveNoise::ZERO,
            roll_pitch: Noise::ZERO,
            yaw: Noise::ZERO,
            dropouts: Vec::new(),
            seed: 0,
        }
    }
}

impl MruParams {
    /// A Kongsberg MRU 5-like unit (`docs/mru.md`): roll/pitch 0.02° (τ 1 s), heave
    /// max(5 cm, 5 %) (τ 10 s, amplitude window 60 s), surge/sway 5 cm (τ 10 s), yaw 0.05°
    /// (τ 10 s), output every `output_interval` steps after `latency` steps.
    pub fn kongsberg_mru5(output_interval: u32, latency: u32, seed: u64) -> MruParams {
        MruParams {
            output_interval,
            latency,
            surge_sway: Noise {
                std: 0.05,
                tau: 10.0,
            },
            heave: HeaveNoise {
                abs_std: 0.05,
                rel_std: 0.05,
                tau: 10.0,
                amplitude_window: 60.0,
            },
            roll_pitch: Noise {
                std: 0.02f64.to_radians(),
                tau: 1.0,
            },
            yaw: Noise {
                std: 0.05f64.to_radians(),
                tau: 10.0,
            },
            dropouts: Vec::new(),
            seed,
        }
    }

    /// Checks every value; the error names the parameter (`mru.<name>`) and what was expected.
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, reason: String| {
            Err(Error::InvalidParameter {
                key: format!("mru.{key}"),
                reason,
            })
        };
        if self.output_interval == 0 {
            return bad("output_interval", "must be ≥ 1 step, got 0".into());
        }
        if self.latency > MAX_LATENCY_STEPS {
            return bad(
                "latency",
                format!(
                    "must be at most {MAX_LATENCY_STEPS} steps, got {}",
                    self.latency
                ),
            );
        }
        let noises = [
            ("surge_sway", self.surge_sway),
            ("roll_pitch", self.roll_pitch),
            ("yaw", self.yaw),
            (
                "heave",
                Noise {
                    std: self.heave.abs_std,
                    tau: self.heave.tau,
                },
            ),
        ];
        for (name, n) in noises {
            if !(n.std.is_finite() && n.std >= 0.0) {
                return bad(
                    &format!("{name}.std"),
                    format!("expected a finite value ≥ 0, got {}", n.std),
                );
            }
            if !(n.tau.is_finite() && n.tau > 0.0) {
                return bad(
                    &format!("{name}.tau"),
                    format!("expected a finite time > 0 s, got {}", n.tau),
                );
            }
        }
        if !(self.heave.rel_std.is_finite() && self.heave.rel_std >= 0.0) {
            return bad(
                "heave.rel_std",
                format!("expected a finite fraction ≥ 0, got {}", self.heave.rel_std),
            );
        }
        if !(self.heave.amplitude_window.is_finite() && self.heave.amplitude_window > 0.0) {
            return bad(
                "heave.amplitude_window",
                format!(
                    "expected a finite time > 0 s, got {}",
                    self.heave.amplitude_window
                ),
            );
        }
        for (i, &(a, b)) in self.dropouts.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && a < b) {
                return bad(
                    &format!("dropouts[{i}]"),
                    format!("expected finite start < end [s], got ({a}, {b})"),
                );
            }
        }
        Ok(())
    }

    fn noise(&self, k: usize) -> Noise {
        match k {
            0 | 1 => self.surge_sway,
            2 => Noise {
                std: 1.0,
                tau: self.heave.tau,
            },
            3 | 4 => self.roll_pitch,
            _ => self.yaw,
        }
    }

    fn in_dropout(&self, t: f64) -> bool {
        self.dropouts.iter().any(|&(a, b)| t >= a && t < b)
    }
}

/// Uniform in [0, 1) from a raw 64-bit draw.
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// One standard normal by Box–Muller (both uniforms from raw draws; the sine branch is unused
/// so that the draw count per normal is fixed at two).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - uniform(rng); // (0, 1]
    let u2 = uniform(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// State of the MRU model: random stream (with its position), filter states, latency buffer,
/// held output, status. Serializable: a restored state continues the same random sequence.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MruState {
    rng: ChaCha8Rng,
    /// Filter states (y₁, y₂) per DOF, unit-less for heave (scaled on output), else [m or rad].
    filt: [[f64; 2]; 6],
    /// Filter coefficients `a = exp(−dt/τ)` per DOF and the dt they were made for.
    coef: Option<(f64, [f64; 6])>,
    /// Running mean square of the true heave [m²].
    heave_ms: f64,
    /// The first measurement and its step: the output until `latency` steps of history exist.
    first: Option<(u64, Pose)>,
    /// Measurements that will be output, with the step at which they are due: those of the
    /// steps `j` with `j + latency` a multiple of the output interval, oldest first.
    delay: VecDeque<(u64, Pose)>,
    /// Held output.
    out: Option<Pose>,
    /// Status of the last sample (true = valid).
    valid: bool,
}

impl MruState {
    /// A fresh state: the random stream seeded from `p.seed`, an empty delay line for
    /// `p.latency`, nothing emitted yet. The noise filters start in their stationary
    /// distribution at the first [`MruState::sample`] call (which knows dt).
    pub fn new(p: &MruParams) -> MruState {
        MruState {
            rng: ChaCha8Rng::seed_from_u64(p.seed),
            filt: [[0.0; 2]; 6],
            coef: None,
            heave_ms: 0.0,
            first: None,
            // the most it holds: one sample per output interval of the latency, and one more
            // (allocated here, so that stepping allocates nothing)
            delay: VecDeque::with_capacity((p.latency / p.output_interval.max(1)) as usize + 2),
            out: None,
            valid: true,
        }
    }

    /// Status of the last output: true = valid, false = dropout.
    pub fn valid(&self) -> bool {
        self.valid
    }

    /// The output held now (`None` before the first [`MruState::sample`]).
    pub fn output(&self) -> Option<Pose> {
        self.out
    }

    /// Standard deviation of y₁ per unit stationary standard deviation of y₂ [-].
    fn scale(a: f64) -> f64 {
        // Stationary var(y₂) = σ₁²·(1 + a²)/(1 + a)² for y₁ exact OU with var σ₁² and
        // y₂ ← a·y₂ + (1 − a)·y₁ (docs/mru.md); σ₁ per unit std of y₂:
        (1.0 + a) / (1.0 + a * a).sqrt()
    }

    fn init(&mut self, p: &MruParams, dt: f64) -> [f64; 6] {
        let mut a = [0.0; 6];
        for (k, ak) in a.iter_mut().enumerate() {
            let n = p.noise(k);
            let tau = if n.tau.is_finite() && n.tau > 0.0 {
                n.tau
            } else {
                dt
            };
            *ak = (-dt / tau).exp();
        }
        // Stationary joint distribution of (y₁, y₂): var y₁ = σ₁², var y₂ = σ²,
        // cov = σ₁²·a/(1 + a).
        for (k, &ak) in a.iter().enumerate() {
            let std = p.noise(k).std.max(0.0);
            let s1 = std * Self::scale(ak);
            let v1 = s1 * s1;
            let v2 = std * std;
            let c = v1 * ak / (1.0 + ak);
            let z1 = normal(&mut self.rng);
            let z2 = normal(&mut self.rng);
            let y1 = s1 * z1;
            let (m, v) = if v1 > 0.0 {
                (c / v1 * y1, (v2 - c * c / v1).max(0.0))
            } else {
                (0.0, 0.0)
            };
            self.filt[k] = [y1, m + v.sqrt() * z2];
        }
        self.coef = Some((dt, a));
        a
    }

    /// Advances the model by one simulation step and returns the MRU output and its status
    /// (true = valid). Call once per step with the step counter `step`, the step size `dt` [s]
    /// and the true motion of the MRU point `truth`. The output changes every
    /// `p.output_interval` steps (and at the first call), is delayed by `p.latency` steps and
    /// holds during dropouts (status false). The first call (and any call with a different
    /// `dt`) starts the noise filters in their stationary distribution. Never panics; a zero output interval is treated
    /// as 1 (use [`MruParams::validate`] to refuse it).
    pub fn sample(&mut self, p: &MruParams, step: u64, dt: f64, truth: &Pose) -> (Pose, bool) {
        let a = match self.coef {
            Some((d, a)) if d == dt => a,
            _ => self.init(p, dt),
        };
        // 1. noise filters
        let mut err = [0.0; 6];
        let mut rate = [0.0; 6];
        for k in 0..6 {
            let std = p.noise(k).std.max(0.0);
            let s1 = std * Self::scale(a[k]);
            let w = normal(&mut self.rng);
            let [y1, y2] = self.filt[k];
            let y2n = a[k] * y2 + (1.0 - a[k]) * y1;
            let y1n = a[k] * y1 + (1.0 - a[k] * a[k]).sqrt() * s1 * w;
            self.filt[k] = [y1n, y2n];
            err[k] = y2n;
            rate[k] = (1.0 - a[k]) * (y1n - y2n) / dt;
        }
        // Heave: unit process scaled by max(abs, rel·A).
        let h = &p.heave;
        let win = if h.amplitude_window > 0.0 {
            h.amplitude_window
        } else {
            dt
        };
        let b = (-dt / win).exp();
        self.heave_ms = b * self.heave_ms + (1.0 - b) * truth.eta[2] * truth.eta[2];
        let amp = (2.0 * self.heave_ms).sqrt();
        let sh = h.abs_std.max(h.rel_std * amp).max(0.0);
        err[2] *= sh;
        rate[2] *= sh;
        // 2. measurement
        let mut meas = *truth;
        for k in 0..6 {
            meas.eta[k] += err[k];
            meas.eta_d[k] += rate[k];
        }
        // 3. latency: the output at step s is the measurement of step max(s − latency, first
        // step); only the measurements of steps that will be output are kept
        let every = u64::from(p.output_interval.max(1));
        let lat = u64::from(p.latency);
        let (first_step, first) = *self.first.get_or_insert((step, meas));
        let due = step.is_multiple_of(every);
        let delayed = if lat == 0 {
            meas
        } else {
            if (step + lat).is_multiple_of(every) {
                self.delay.push_back((step + lat, meas));
            }
            while self.delay.front().is_some_and(|&(s, _)| s < step) {
                self.delay.pop_front();
            }
            if step < first_step + lat {
                first // not yet `latency` steps of history: the first measurement
            } else {
                match self.delay.front() {
                    Some(&(s, m)) if s == step => m,
                    _ => first, // not due (the value is not used) or steps were skipped
                }
            }
        };
        // 4./5. sample and hold, dropouts
        let t = step as f64 * dt;
        let dropout = p.in_dropout(t);
        match self.out {
            None => self.out = Some(delayed),
            Some(_) if due && !dropout => self.out = Some(delayed),
            _ => {}
        }
        self.valid = !dropout;
        (self.out.unwrap_or(delayed), self.valid)
    }
}
