//! The quayside tracking-error tests of thesis App. A, addressed by their PLC test ID
//! (App. A §2.5): mode digit (1 PTM, 2 CHM), actuator digit (1 telescoping, 2 slewing,
//! 3 luffing; 4 = the heave test the thesis recommends, §9.2) and speed (025, 050, 075, 100 %),
//! e.g. 13100 = luffing 100 % PTM, 21050 = telescoping 50 % CHM, 14100 = heave 100 %.
//!
//! Per test: amplitude and speed from tables 3-5, period T = 2πA/V (§2.3; the tables print it
//! rounded), duration from the tables, start configuration (§2.4: stroke 5 m, slew 90°, luff
//! 0°; 1.2 m stroke for luffing 100 %; luff 45° for CHM telescoping), vessel COG override
//! (§2.4.2-2.4.3, tables 7-8), CHM motion split into heave + sway in phase with amplitudes
//! divided by √2 (§2.4.1), tanh ramp with A = 50/t_max (0.41 for luffing 100 %) and B = π (§3.4).
//! The pedestal stands still; the motion reaches the PLC only as MRU signals; AMC is on and the
//! reference locked at the start.
//!
//! Loads (thesis §1.1): crane hook mode tests carry the 1000 kg hook load, swinging as a
//! pendulum on the hoist rope from the tip (`[mechanics.hoist]`, `mechanics/hook.rs`). The heave test
//! (our definition, after §9.2: "heave test with 500 kg hook load, luffing and telescoping
//! compensating") imposes a heave sine on the MRU with the gangway at 10° luffing, so the tip's
//! vertical motion needs luffing (walkway z = cos 10° of it) and telescoping (walkway x =
//! sin 10°, plus the second-order arc), amplitude 1.5 m at every speed, speed 0.25-1.0 m/s
//! (the telescoping test speeds), 500 kg at the tip.

use crate::scenario::{HookSpec, OutputSpec, ParamsSource, Scenario};
use crate::Error;
use gw_core::model::{Initial, Mode};
use gw_core::motion::{Excitation, Sine, TanhRamp};

/// One test of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TestSpec {
    /// Test id.
    pub id: u32,
    /// 1 PTM, 2 CHM.
    pub mode: u8,
    /// 1 telescoping, 2 slewing, 3 luffing.
    pub actuator: u8,
    /// Speed setting [%].
    pub percent: u32,
    /// Actuator speed [m/s or rad/s].
    pub speed: f64,
    /// Amplitude [m or rad] (before the CHM √2 split).
    pub amplitude: f64,
    /// Duration [s].
    pub duration: f64,
}

const SPEEDS: [u32; 4] = [25, 50, 75, 100];

/// Every luffing and telescoping test id (the ones the 2-D model runs).
pub fn all_2d_ids() -> Vec<u32> {
    let mut v = Vec::new();
    for m in [1u32, 2] {
        for s in SPEEDS {
            v.push(m * 10_000 + 1000 + s);
        }
    }
    for s in SPEEDS {
        v.push(13_000 + s);
    }
    v
}

/// The slewing test ids (App. A table 4).
pub fn slewing_ids() -> Vec<u32> {
    SPEEDS.iter().map(|s| 12_000 + s).collect()
}

/// The heave test ids (combined luffing and telescoping, 500 kg hook load).
pub fn heave_ids() -> Vec<u32> {
    SPEEDS.iter().map(|s| 14_000 + s).collect()
}

/// Every test id of the catalogue: luffing, telescoping, slewing and heave.
pub fn all_ids() -> Vec<u32> {
    let mut v = all_2d_ids();
    v.extend(slewing_ids());
    v.extend(heave_ids());
    v
}

/// Hook load of the crane hook mode [kg] (thesis §1.1: cargo up to 1000 kg).
pub const CHM_HOOK_LOAD: f64 = 1000.0;
/// Hook load of the heave test [kg] (thesis §9.2; = the PTM live load of §1.1).
pub const HEAVE_HOOK_LOAD: f64 = 500.0;
/// Luffing angle of the heave test [deg] (inside the ±18° PTM alarm limits for the 1.5 m heave).
const HEAVE_LUFF_DEG: f64 = 10.0;
/// Heave amplitude of the heave test [m].
const HEAVE_AMPLITUDE: f64 = 1.5;

/// What a valid test id is, appended to every id error.
pub const ID_HELP: &str = "a test id has 5 digits: mode (1 PTM, 2 CHM), actuator (1 telescoping, 2 slewing, 3 luffing, 4 heave = luffing + telescoping), speed (025, 050, 075, 100), e.g. 13100 = luffing 100 % PTM; CHM exists only for telescoping; `gangway tests` lists them";

/// Parses and looks up a test id.
pub fn spec(id_text: &str) -> Result<TestSpec, Error> {
    let bad = |m: String| Error::Test(format!("{m}; {ID_HELP}"));
    let t = id_text.trim();
    if t.len() != 5 || !t.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad(format!("test id `{id_text}` is not 5 digits")));
    }
    let id: u32 = t.parse().expect("5 ascii digits");
    let mode = (id / 10_000) as u8;
    let actuator = ((id / 1000) % 10) as u8;
    let percent = id % 1000;
    if !(1..=2).contains(&mode) {
        return Err(bad(format!(
            "test id {id}: mode digit {mode} must be 1 (PTM) or 2 (CHM)"
        )));
    }
    let k = SPEEDS.iter().position(|&s| s == percent).ok_or_else(|| {
        bad(format!(
            "test id {id}: speed {percent:03} is not one of 025, 050, 075, 100"
        ))
    })?;
    let deg = std::f64::consts::PI / 180.0;
    let (speed, amplitude, duration) = match actuator {
        1 => ([0.25, 0.5, 0.75, 1.0][k], [2.0, 2.0, 2.0, 3.0][k], [640.0, 320.0, 210.0, 240.0][k]),
        2 => {
            if mode == 2 {
                return Err(bad(format!("test id {id}: crane hook mode (2) applies only to telescoping tests (App. A §2.1)")));
            }
            ([0.75, 1.5, 2.25, 3.0][k] * deg, 6.0 * deg, [640.0, 320.0, 210.0, 160.0][k])
        }
        3 => {
            if mode == 2 {
                return Err(bad(format!("test id {id}: crane hook mode (2) applies only to telescoping tests (App. A §2.1)")));
            }
            ([1.5, 3.0, 4.5, 6.0][k] * deg, [6.0, 6.0, 9.0, 9.0][k] * deg, [320.0, 160.0, 160.0, 41.0][k])
        }
        4 => {
            if mode == 2 {
                return Err(bad(format!("test id {id}: the heave test is a personnel transfer mode (1) test")));
            }
            ([0.25, 0.5, 0.75, 1.0][k], HEAVE_AMPLITUDE, [640.0, 320.0, 210.0, 160.0][k])
        }
        _ => return Err(bad(format!("test id {id}: actuator digit {actuator} must be 1 (telescoping), 2 (slewing), 3 (luffing) or 4 (heave)"))),
    };
    Ok(TestSpec {
        id,
        mode,
        actuator,
        percent,
        speed,
        amplitude,
        duration,
    })
}

fn hook(mass: f64) -> HookSpec {
    HookSpec {
        mass,
        rope_length: None,
    }
}

/// The scenario of a test.
pub fn scenario(id_text: &str) -> Result<Scenario, Error> {
    let t = spec(id_text)?;
    let period = 2.0 * std::f64::consts::PI * t.amplitude / t.speed;
    let a = if t.actuator == 3 && t.percent == 100 {
        0.41
    } else {
        50.0 / t.duration
    };
    let ramp = TanhRamp {
        a,
        b: std::f64::consts::PI,
        t_max: t.duration,
    };
    let deg = std::f64::consts::PI / 180.0;
    let (sines, start, point, what) = match t.actuator {
        // slewing (App. A §2.4.2, table 7): yaw about a COG on the slewing axis, so only the
        // slewing joint compensates; table 7's Z is lost in the thesis text and does not matter
        // for a rotation about a vertical axis (the equipment point's height is used)
        2 => (
            vec![Sine {
                dof: 5,
                amplitude: t.amplitude,
                period,
                phase: 0.0,
            }],
            Initial {
                slew: 90.0 * deg,
                luff: 0.0,
                stroke: 5.0,
            },
            Some([43.3, 0.0, 16.345]),
            "slewing",
        ),
        1 => {
            if t.mode == 1 {
                (
                    vec![Sine {
                        dof: 1,
                        amplitude: t.amplitude,
                        period,
                        phase: 0.0,
                    }],
                    Initial {
                        slew: 90.0 * deg,
                        luff: 0.0,
                        stroke: 5.0,
                    },
                    None,
                    "telescoping",
                )
            } else {
                let a = t.amplitude / 2f64.sqrt();
                (
                    vec![
                        Sine {
                            dof: 1,
                            amplitude: a,
                            period,
                            phase: 0.0,
                        },
                        Sine {
                            dof: 2,
                            amplitude: a,
                            period,
                            phase: 0.0,
                        },
                    ],
                    Initial {
                        slew: 90.0 * deg,
                        luff: 45.0 * deg,
                        stroke: 5.0,
                    },
                    None,
                    "telescoping",
                )
            }
        }
        4 => (
            vec![Sine {
                dof: 2,
                amplitude: t.amplitude,
                period,
                phase: 0.0,
            }],
            Initial {
                slew: 90.0 * deg,
                luff: HEAVE_LUFF_DEG * deg,
                stroke: 5.0,
            },
            None,
            "heave",
        ),
        _ => {
            let stroke = if t.percent == 100 { 1.2 } else { 5.0 };
            (
                vec![Sine {
                    dof: 3,
                    amplitude: t.amplitude,
                    period,
                    phase: 0.0,
                }],
                Initial {
                    slew: 90.0 * deg,
                    luff: 0.0,
                    stroke,
                },
                Some([43.3, -0.58, 19.277]),
                "luffing",
            )
        }
    };
    Ok(Scenario {
        name: format!(
            "{} {what} {} % {}",
            t.id,
            t.percent,
            if t.mode == 1 { "PTM" } else { "CHM" }
        ),
        params: ParamsSource::Builtin,
        overrides: Vec::new(),
        mode: Mode::Quayside,
        duration: t.duration,
        dt: 1e-3,
        settle_time: 2.0,
        start,
        motion_point: point,
        excitation: Excitation::Sines {
            sines,
            ramp: Some(ramp),
        },
        amc: true,
        amc_on_time: Some(0.0),
        gangway_mode: t.mode,
        output: OutputSpec {
            log_interval: 0.02,
            parquet: false,
            plots: true,
        },
        mru: None,
        payloads: Vec::new(),
        hook: match (t.actuator, t.mode) {
            (4, _) => Some(hook(HEAVE_HOOK_LOAD)),
            (_, 2) => Some(hook(CHM_HOOK_LOAD)),
            _ => None,
        },
        sea_check: None,
        origin: format!("quayside {}", t.id),
        lines: Vec::new(),
    })
}
