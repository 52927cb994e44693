//! The bounds of the numbers of a scenario file (SI), checked when the file is read (so by
//! `gangway scenario check` too) and listed in `docs/scenario-format.md` §Bounds. Every number
//! also passes the per-dimension magnitude guard of [`crate::units::max_magnitude`].

use std::f64::consts::PI;

/// Longest `scenario.duration` [s]: one week of simulated time (6·10⁸ steps at 1 ms; the
/// output-size check of the command line bounds what is written).
pub const DURATION_MAX: f64 = 7.0 * 86_400.0;
/// Shortest `simulation.step` [s]: 10 µs, a tenth of the fastest hydraulic time constant of
/// the model's valves (`docs/integration.md`).
pub const STEP_MIN: f64 = 1e-5;
/// Longest `simulation.step` [s]: 10 ms (`docs/integration.md`: the stability limit of the
/// stiff hydraulics is far below it).
pub const STEP_MAX: f64 = 1e-2;
/// Longest `simulation.settle_time` [s]: ten minutes; the built-in gangway settles in under
/// 2 s.
pub const SETTLE_MAX: f64 = 600.0;
/// Longest `output.log_interval` [s].
pub const LOG_INTERVAL_MAX: f64 = 3600.0;
/// Largest magnitude of a point in vessel or boom coordinates [m] (reference points,
/// payload positions): a kilometre, ten times the longest service vessel.
pub const COORDINATE_MAX: f64 = 1000.0;
/// Largest `start.luffing_angle` magnitude [rad]: ±90°, the boom vertical.
pub const LUFF_MAX: f64 = PI / 2.0;
/// Largest `start.slew_angle` magnitude [rad]: one turn either way.
pub const SLEW_MAX: f64 = 2.0 * PI;
/// Largest translation amplitude of a `[[motion.sine]]` [m].
pub const SINE_TRANSLATION_MAX: f64 = 50.0;
/// Largest rotation amplitude of a `[[motion.sine]]` [rad]: 45°, beyond any vessel still
/// afloat in service.
pub const SINE_ROTATION_MAX: f64 = PI / 4.0;
/// Shortest `[[motion.sine]]` period [s].
pub const SINE_PERIOD_MIN: f64 = 0.1;
/// Longest `[[motion.sine]]` period [s].
pub const SINE_PERIOD_MAX: f64 = 3600.0;
/// Largest phase magnitude [rad]: one turn either way.
pub const PHASE_MAX: f64 = 2.0 * PI;
/// Largest ramp steepness `motion.ramp.a` [1/s].
pub const RAMP_A_MAX: f64 = 1e3;
/// Largest ramp shift `motion.ramp.b` magnitude [-].
pub const RAMP_B_MAX: f64 = 100.0;
/// Longest `motion.max_gap` [s].
pub const MAX_GAP_MAX: f64 = 60.0;
/// Longest MRU `output_interval` and `latency` [s]: one second (a Kongsberg MRU 5 outputs
/// at up to 200 Hz with under 1 ms latency, `docs/mru.md`).
pub const MRU_INTERVAL_MAX: f64 = 1.0;
/// Largest MRU `roll_pitch_noise` [rad]: 5°, 250 times the MRU 5's.
pub const MRU_ANGLE_NOISE_MAX: f64 = 5.0 * PI / 180.0;
/// Largest MRU `heave_noise` [m].
pub const MRU_HEAVE_NOISE_MAX: f64 = 1.0;
/// Largest seed (integers up to 2⁵³ are exact in a TOML float and in the reader).
pub const SEED_MAX: f64 = 9_007_199_254_740_992.0;
/// Largest `[[payload]]` or `[hook]` mass [kg]: 10 t, ten times the crane-hook rating of the
/// built-in gangway (thesis §1.1).
pub const LOAD_MASS_MAX: f64 = 1e4;
/// Longest `hook.rope_length` [m].
pub const ROPE_LENGTH_MAX: f64 = 100.0;
/// Largest wave heading magnitude [rad]: one turn either way.
pub const HEADING_MAX: f64 = 2.0 * PI;
/// Largest WAMIT length scale `sea_state.rao_ulen` [m].
pub const ULEN_MAX: f64 = 1000.0;
