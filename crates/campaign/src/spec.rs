//! Run specifications: [`expand`] turns a campaign into every run to do, each a [`RunSpec`]
//! holding everything the run needs — the ids of its cell, configuration, heading and seed,
//! the sea state in vessel axes, and the complete scenario text, runnable as it is with
//! `gangway run` — so that any worker (a thread here, a Dask task elsewhere) can run it with
//! [`crate::run_one`] alone.
//!
//! Order: cells (sorted) × configurations × headings × seeds; `run_id` counts in that order.
//!
//! Relative wave heading β (`docs/conventions.md` §Waves: the direction the waves travel
//! toward in vessel axes, counter-clockwise from x_V, 180° = head seas) from a vessel heading
//! ψ (bow direction, clockwise from north) and a wave direction θ (where the waves come from,
//! clockwise from north): the waves travel toward θ + 180°, which the vessel sees at
//! (θ + 180° − ψ) clockwise from its bow, i.e. β = ψ − θ − 180° counter-clockwise.
//! Check: θ = ψ (waves from ahead) gives β = −180° ≡ 180°, head seas; θ = ψ + 90° (from
//! starboard) gives β = −270° ≡ 90°, travelling toward port. A swell whose direction is
//! offset by Δθ = θ_swell − θ_wind from the wind sea has β_swell = β − Δθ.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use toml::Value;

use crate::input::{fnv1a, hex, Campaign, Cell, Configuration, Heading, Operation};

/// The swell of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSwell {
    /// Hs [m].
    pub hs_m: f64,
    /// Tp [s].
    pub tp_s: f64,
    /// Relative heading β of the swell [deg].
    pub heading_deg: f64,
    /// Spreading (`none`, `cos2s`, `cosn`).
    pub spreading: String,
    /// Spreading exponent [-].
    pub spreading_exponent: Option<f64>,
}

/// The sea state of a run, in vessel axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSea {
    /// Significant wave height of the (wind) sea [m].
    pub hs_m: f64,
    /// Peak period [s].
    pub tp_s: f64,
    /// Zero-up-crossing period of the class (Tz diagrams) [s].
    pub tz_s: Option<f64>,
    /// JONSWAP γ [-] (`None`: DNV default).
    pub gamma: Option<f64>,
    /// Spectrum (`jonswap`, `pierson-moskowitz`, `torsethaugen`).
    pub spectrum: String,
    /// Relative heading β: direction the waves travel toward in vessel axes, 180° head seas
    /// [deg].
    pub heading_deg: f64,
    /// Direction the waves come from, clockwise from north, when the run depends on it [deg].
    pub wave_direction_deg: Option<f64>,
    /// Vessel heading, clockwise from north (fixed-heading strategy) [deg].
    pub vessel_heading_deg: Option<f64>,
    /// Spreading (`none`, `cos2s`, `cosn`).
    pub spreading: String,
    /// Spreading exponent [-].
    pub spreading_exponent: Option<f64>,
    /// Swell partition.
    pub swell: Option<RunSwell>,
}

/// Everything one run needs. Serialisable (JSON through serde) for other workers; stable:
/// see `docs/campaigns.md` §Interface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Campaign name.
    pub campaign: String,
    /// Index in [`expand`] order.
    pub run_id: usize,
    /// Cell index (`Campaign::cells`).
    pub cell_id: usize,
    /// Configuration index.
    pub config_id: usize,
    /// Heading index (candidate of the heading strategy).
    pub heading_id: usize,
    /// Seed index (0 … seeds − 1).
    pub seed_id: usize,
    /// Content key of the run: FNV-1a 64 of the tool version, the RAO and gangway file
    /// digests and the scenario text (with the RAO path left out), hex. Equal keys are the
    /// same run; results are cached under it.
    pub key: String,
    /// The sea state.
    pub sea: RunSea,
    /// Configuration name.
    pub configuration: String,
    /// Slewing angle at connection [deg].
    pub slew_deg: f64,
    /// Luffing angle at connection [deg].
    pub luff_deg: f64,
    /// Telescope stroke at connection [m].
    pub stroke_m: f64,
    /// Crane hook mode (else personnel transfer mode).
    pub chm: bool,
    /// Simulated duration [s].
    pub duration_s: f64,
    /// Start of the evaluation window of the criteria [s].
    pub evaluate_from_s: f64,
    /// Seed of the wave phases ([`wave_seed`]).
    pub seed: u64,
    /// Allowable tip accelerations (App. A table 10) [m/s²].
    pub tip_acceleration_allowable: [f64; 3],
    /// The complete scenario (TOML), as `gangway run` would read it.
    pub scenario: String,
    /// Directory the scenario's relative paths resolve against.
    pub base_dir: PathBuf,
}

/// Degrees as written into scenarios: rounded to 10⁻⁹°, so that a value given as 165° in
/// the campaign (read as 165·π/180 rad) is written back as 165 and a scenario written by hand
/// with the same degrees gives the same bits.
pub fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

fn wrap360(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w >= 360.0 {
        0.0
    } else {
        w
    }
}

fn q(v: f64, unit: &str) -> Value {
    let mut t = toml::Table::new();
    t.insert("value".into(), Value::Float(v));
    t.insert("unit".into(), Value::String(unit.into()));
    Value::Table(t)
}

fn table<'a>(t: &'a mut toml::Table, k: &str) -> &'a mut toml::Table {
    let v = t
        .entry(k.to_string())
        .or_insert_with(|| Value::Table(toml::Table::new()));
    if !v.is_table() {
        *v = Value::Table(toml::Table::new());
    }
    v.as_table_mut().expect("made a table above")
}

/// The scenario text of a run: the base scenario with the campaign's name, duration, mode,
/// start configuration and `[sea_state]` set.
#[allow(clippy::too_many_arguments)]
fn scenario_text(
    op: &Operation,
    name: &str,
    duration: f64,
    sea: &RunSea,
    conf: (f64, f64, f64),
    seed: u64,
    rao: &str,
) -> String {
    let mut t: toml::Table = op
        .scenario_text
        .parse()
        .expect("the base scenario parsed when the campaign was loaded");
    {
        let s = table(&mut t, "scenario");
        s.insert("name".into(), Value::String(name.into()));
        s.insert("duration".into(), q(duration, "s"));
        s.insert(
            "gangway_mode".into(),
            Value::String(if op.chm { "chm" } else { "ptm" }.into()),
        );
    }
    {
        let s = table(&mut t, "start");
        s.insert("slew_angle".into(), q(conf.0, "deg"));
        s.insert("luffing_angle".into(), q(conf.1, "deg"));
        s.insert("stroke".into(), q(conf.2, "m"));
    }
    let mut ss = toml::Table::new();
    ss.insert("hs".into(), q(sea.hs_m, "m"));
    ss.insert("tp".into(), q(sea.tp_s, "s"));
    ss.insert("spectrum".into(), Value::String(sea.spectrum.clone()));
    if let Some(g) = sea.gamma {
        ss.insert("gamma".into(), Value::Float(g));
    }
    ss.insert("heading".into(), q(sea.heading_deg, "deg"));
    ss.insert("spreading".into(), Value::String(sea.spreading.clone()));
    if let Some(e) = sea.spreading_exponent {
        ss.insert("spreading_exponent".into(), Value::Float(e));
    }
    ss.insert("seed".into(), Value::Integer(seed as i64));
    ss.insert("rao".into(), Value::String(rao.into()));
    if let Some(sw) = &sea.swell {
        let mut st = toml::Table::new();
        st.insert("hs".into(), q(sw.hs_m, "m"));
        st.insert("tp".into(), q(sw.tp_s, "s"));
        st.insert("heading".into(), q(sw.heading_deg, "deg"));
        st.insert("spreading".into(), Value::String(sw.spreading.clone()));
        if let Some(e) = sw.spreading_exponent {
            st.insert("spreading_exponent".into(), Value::Float(e));
        }
        ss.insert("swell".into(), Value::Table(st));
    }
    t.insert("sea_state".into(), Value::Table(ss));
    toml::to_string(&t).expect("a TOML table serialises")
}

fn conf_deg(c: &Configuration) -> (f64, f64, f64) {
    (deg(c.slew), deg(c.luff), c.stroke)
}

/// The sea of cell `cell` at candidate heading `h` [deg].
fn run_sea(c: &Campaign, cell: &Cell, h: f64) -> RunSea {
    let (beta, dir, vessel) = match &c.operation.heading {
        Heading::Fixed(psi) => {
            let theta = cell
                .direction
                .expect("fixed headings need directions (checked on load)");
            (wrap360(psi - theta - 180.0), Some(theta), Some(*psi))
        }
        _ => (wrap360(h), cell.direction, None),
    };
    let sp = &c.sea.spreading;
    RunSea {
        hs_m: cell.hs,
        tp_s: cell.tp,
        tz_s: cell.tz,
        gamma: c.sea.gamma,
        spectrum: c.sea.family.name().into(),
        heading_deg: beta,
        wave_direction_deg: dir,
        vessel_heading_deg: vessel,
        spreading: sp.kind.clone(),
        spreading_exponent: sp.exponent,
        swell: cell.swell.map(|s| RunSwell {
            hs_m: s.hs,
            tp_s: s.tp,
            heading_deg: wrap360(beta - s.offset),
            spreading: c.sea.swell_spreading.kind.clone(),
            spreading_exponent: c.sea.swell_spreading.exponent,
        }),
    }
}

/// The wave seed of seed id `k` in `cell`: FNV-1a 64 of the campaign seed, `k` and the cell's
/// sea state (its values' bits), the top 53 bits (seeds travel through scenario files as
/// numbers, exact below 2⁵³). Different cells get independent wave realisations, so the seed
/// replicates of a campaign are independent samples (with one seed number for every cell the
/// equal-area phase draws of similar spectra coincide, and a whole replicate is lucky or not);
/// the headings and configurations of a cell share its seeds (common random numbers: comparing
/// them is not blurred by different waves).
pub fn wave_seed(campaign_seed: u64, k: usize, cell: &Cell) -> u64 {
    let s = format!(
        "{campaign_seed}/{k}/{:x}/{:x}/{:?}/{:?}/{:?}",
        cell.hs.to_bits(),
        cell.tp.to_bits(),
        cell.tz.map(f64::to_bits),
        cell.sector,
        cell.swell
            .map(|w| (w.hs.to_bits(), w.tp.to_bits(), w.offset.to_bits()))
    );
    fnv1a(s.as_bytes()) >> 11
}

/// The content key of a run with scenario text `placeholder_text` (RAO path left out).
fn key_of(op: &Operation, placeholder_text: &str) -> String {
    let s = format!(
        "gw-campaign {}\n{}\n{placeholder_text}",
        env!("CARGO_PKG_VERSION"),
        op.digest
    );
    hex(fnv1a(s.as_bytes()))
}

/// Placeholder for the RAO path in the text a run key is computed from.
const RAO_PLACEHOLDER: &str = "<rao: see the digest>";

/// Every run of the campaign, in order (cells × configurations × headings × seeds), cells
/// above `sea.hs_max` left out.
pub fn expand(c: &Campaign) -> Vec<RunSpec> {
    let op = &c.operation;
    let cands = op.heading.candidates();
    let mut out = Vec::with_capacity(c.n_runs());
    for cell in c.cells.iter().filter(|x| x.simulated) {
        for (ci, conf) in op.configurations.iter().enumerate() {
            for (hi, &h) in cands.iter().enumerate() {
                let sea = run_sea(c, cell, h);
                for si in 0..op.seeds {
                    let seed = wave_seed(op.seed, si, cell);
                    let run_id = out.len();
                    let name = format!(
                        "{} cell {} {} heading {} seed {}",
                        c.name, cell.id, conf.name, hi, seed
                    );
                    let cd = conf_deg(conf);
                    let placeholder =
                        scenario_text(op, &name, op.duration, &sea, cd, seed, RAO_PLACEHOLDER);
                    let key = key_of(op, &placeholder);
                    out.push(RunSpec {
                        campaign: c.name.clone(),
                        run_id,
                        cell_id: cell.id,
                        config_id: ci,
                        heading_id: hi,
                        seed_id: si,
                        key,
                        sea: sea.clone(),
                        configuration: conf.name.clone(),
                        slew_deg: cd.0,
                        luff_deg: cd.1,
                        stroke_m: cd.2,
                        chm: op.chm,
                        duration_s: op.duration,
                        evaluate_from_s: op.evaluate_from,
                        seed,
                        tip_acceleration_allowable: op.tip_acceleration_allowable,
                        scenario: scenario_text(op, &name, op.duration, &sea, cd, seed, &op.rao),
                        base_dir: op.base_dir.clone(),
                    });
                }
            }
        }
    }
    out
}

impl RunSpec {
    /// The same run with a different duration [s] (the dry run's calibration); the key is
    /// left as it is (the result is never cached).
    pub fn with_duration(&self, duration: f64) -> RunSpec {
        let mut t: toml::Table = self.scenario.parse().expect("a run's scenario is TOML");
        table(&mut t, "scenario").insert("duration".into(), q(duration, "s"));
        RunSpec {
            duration_s: duration,
            evaluate_from_s: self.evaluate_from_s.min(duration / 2.0),
            scenario: toml::to_string(&t).expect("a TOML table serialises"),
            ..self.clone()
        }
    }
}

/// A short scenario of configuration `conf` (2 s, Hs 1 m, Tp 8 s, head seas) that checks the
/// operation compiles: RAO file, start configuration, gangway.
pub fn probe_scenario(op: &Operation, conf: usize) -> String {
    let sea = RunSea {
        hs_m: 1.0,
        tp_s: 8.0,
        tz_s: None,
        gamma: None,
        spectrum: "jonswap".into(),
        heading_deg: 180.0,
        wave_direction_deg: None,
        vessel_heading_deg: None,
        spreading: "none".into(),
        spreading_exponent: None,
        swell: None,
    };
    scenario_text(
        op,
        "probe",
        2.0,
        &sea,
        conf_deg(&op.configurations[conf]),
        0,
        &op.rao,
    )
}
