//! Scenarios: which gangway, where it stands, what moves it, how the PLC is set, how long, what
//! to write. Read from a TOML file (`docs/scenario-format.md`) or built by the quayside test
//! catalogue, then compiled together with the gangway's parameter file into a core `Model`.

mod bounds;
mod compile;
mod controller;
mod loads;
mod motion;
mod mru;
mod output;
mod sea_state;

pub use bounds::*;
pub use compile::compile;

use crate::doc::{Doc, FileError, Node};
use crate::params::gangway;
use crate::units::Dim;
use crate::Error;
use gw_core::model::{Initial, Mode, Model};
use gw_core::motion::Excitation;
use std::path::PathBuf;

/// The built-in gangway parameter file (Kenz EH 16-26/1800).
pub const BUILTIN_PARAMS: &str = include_str!("../../../../params/kenz_eh16_26.toml");
/// Name of the built-in parameter file in messages.
pub const BUILTIN_NAME: &str = "builtin:kenz_eh16_26.toml";

/// Where the gangway parameters come from.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamsSource {
    /// The built-in Kenz EH 16-26/1800 file.
    Builtin,
    /// A parameter file.
    File(PathBuf),
}

/// Output settings.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSpec {
    /// Log interval [s].
    pub log_interval: f64,
    /// Write Parquet instead of CSV.
    pub parquet: bool,
    /// Render plots.
    pub plots: bool,
}

/// A parameter override of a scenario: a dotted key of the parameter file and its new value.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Dotted key in the parameter file (`hydraulics.luffing.fluid`,
    /// `hydraulics.luffing.elements[2].precharge`).
    pub key: String,
    /// The new value (a number, string, `{ value, unit }` table, ...).
    pub value: Node,
    /// Line of the override in the scenario file (0 when not from a file).
    pub line: usize,
    /// Where it was given when not in the scenario file (e.g. `command line --set`).
    pub source: Option<String>,
}

impl Override {
    /// An override given on the command line as `key=value`: the value in TOML syntax (`10`,
    /// `"skydrol5"`, `{ value = 140, unit = "bar" }`), or a number followed by a unit
    /// (`140 bar`, `9.8kg`) for a `{ value, unit }` parameter.
    pub fn from_assignment(text: &str) -> Result<Override, FileError> {
        let source = format!("command line --set {text}");
        let bad = |message: String| FileError {
            file: source.clone(),
            line: 0,
            key: text.split('=').next().unwrap_or("").trim().to_string(),
            message,
        };
        let Some((key, value)) = text.split_once('=') else {
            return Err(bad("expected key=value".into()));
        };
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() || value.is_empty() {
            return Err(bad("expected key=value with a key and a value".into()));
        }
        let toml_value = |v: &str| -> Option<Node> {
            let d = Doc::parse(&format!("v = {v}\n"), &source, std::path::Path::new(".")).ok()?;
            d.find("v").cloned()
        };
        let node = toml_value(value).or_else(|| {
            // `140 bar`, `140bar`: a number and a unit
            let split = value
                .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
                .filter(|&i| i > 0)?;
            let (num, unit) = (value[..split].trim(), value[split..].trim());
            num.parse::<f64>().ok()?;
            toml_value(&format!("{{ value = {num}, unit = \"{unit}\" }}"))
        });
        let node = node.ok_or_else(|| {
            bad(format!(
                "cannot read the value `{value}`: expected a TOML value (10, \"name\", {{ value = 140, unit = \"bar\" }}) or a number with a unit (140 bar)"
            ))
        })?;
        Ok(Override {
            key: key.to_string(),
            value: node,
            line: 0,
            source: Some(source),
        })
    }
}

/// A validated scenario (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Gangway parameters.
    pub params: ParamsSource,
    /// Parameter overrides, applied to the parameter file before it is read.
    pub overrides: Vec<Override>,
    /// Quayside or offshore.
    pub mode: Mode,
    /// Duration [s].
    pub duration: f64,
    /// Step [s].
    pub dt: f64,
    /// Settling time [s].
    pub settle_time: f64,
    /// Start configuration.
    pub start: Initial,
    /// Motion reference point ("vessel COG") in vessel coordinates [m]; `None` = the
    /// installation's vessel COG.
    pub motion_point: Option<[f64; 3]>,
    /// The motion.
    pub excitation: Excitation,
    /// AMC enabled.
    pub amc: bool,
    /// AMC switch-on (reference lock) time [s]; `None` = the parameter file's.
    pub amc_on_time: Option<f64>,
    /// Gangway mode for the log (1 PTM, 2 CHM).
    pub gangway_mode: u8,
    /// Outputs.
    pub output: OutputSpec,
    /// MRU model (`None` = ideal).
    pub mru: Option<MruSpec>,
    /// Point masses on the gangway (live load on the walkway), `[[payload]]`.
    pub payloads: Vec<PayloadSpec>,
    /// Crane-hook load swinging on the hoist rope from the tip, `[hook]`.
    pub hook: Option<HookSpec>,
    /// Self-check of the sea-state synthesis, when the motion is a sea state.
    pub sea_check: Option<SeaCheck>,
    /// Source of the scenario (file name or `quayside <id>`), for messages and metadata.
    pub origin: String,
    /// Lines of the scenario's own keys in its file (for errors found when compiling).
    pub lines: Vec<(String, usize)>,
}

impl Scenario {
    /// The parameter document with the overrides applied.
    pub fn params_doc(&self) -> Result<Doc, Error> {
        let mut d = match &self.params {
            ParamsSource::Builtin => {
                Doc::parse(BUILTIN_PARAMS, BUILTIN_NAME, std::path::Path::new("."))?
            }
            ParamsSource::File(p) => Doc::read(p)?,
        };
        for o in &self.overrides {
            let file = o.source.as_deref().unwrap_or(&self.origin);
            d.set_from(&o.key, o.value.clone(), file, o.line)
                .map_err(|m| FileError {
                    file: file.to_string(),
                    line: o.line,
                    key: o.key.clone(),
                    message: format!("{m} (an override must name an existing parameter)"),
                })?;
        }
        Ok(d)
    }

    /// Reads the gangway and compiles the model.
    pub fn compile(&self) -> Result<Model, Error> {
        let d = self.params_doc()?;
        let gw = gangway(&d)?;
        d.check_unused()?;
        // the PLC scan must be a whole number of steps (docs/conventions.md §Time)
        let scan = gw.controller.scan_time;
        let n = (scan / self.dt).round();
        if n < 1.0 || (n * self.dt - scan).abs() > 1e-9 * scan.max(1.0) {
            let scan_overridden = self
                .overrides
                .iter()
                .any(|o| o.key == "controller.scan_time");
            let step_line = self.lines.iter().find(|(k, _)| k == "simulation.step");
            if let (Some((_, line)), false) = (step_line, scan_overridden) {
                // the user chose the step: blame it, at its line in the scenario
                return Err(FileError {
                    file: self.origin.clone(),
                    line: *line,
                    key: "simulation.step".into(),
                    message: format!(
                        "{} s does not divide the PLC scan time {} s of the parameter file (controller.scan_time): the scan must be a whole number of steps",
                        crate::doc::num(self.dt),
                        crate::doc::num(scan)
                    ),
                }
                .into());
            }
            return Err(d
                .err(
                    "controller.scan_time",
                    format!(
                        "{} s is not an integer multiple of the simulation step {} s",
                        crate::doc::num(scan),
                        crate::doc::num(self.dt)
                    ),
                )
                .into());
        }
        compile(self, &gw).map_err(|e| self.locate(e))
    }

    /// Names the scenario file and line in a core error about one of the scenario's own keys.
    fn locate(&self, e: Error) -> Error {
        if let Error::Core(gw_core::Error::InvalidParameter { key, reason }) = &e {
            if let Some((_, line)) = self.lines.iter().find(|(k, _)| k == key) {
                return Error::File(FileError {
                    file: self.origin.clone(),
                    line: *line,
                    key: key.clone(),
                    message: reason.clone(),
                });
            }
        }
        e
    }
}

/// Checks that the file `path` named at `key` is a regular file (not a named pipe, device,
/// directory, dangling or looping link): the error names the key, the file and the reason.
pub(crate) fn input_file(
    d: &Doc,
    key: &str,
    path: &std::path::Path,
    what: &str,
) -> Result<(), Error> {
    gw_sea::input::check_regular(path).map(|_| ()).map_err(|e| {
        let why = match &e {
            gw_sea::input::InputError::Io(io) if io.kind() == std::io::ErrorKind::NotFound => {
                "does not exist".to_string()
            }
            other => other.to_string(),
        };
        d.err(key, format!("{what} `{}` {why}", path.display()))
            .into()
    })
}

/// A point of 3 lengths at `key`, each within ±[`COORDINATE_MAX`].
pub(crate) fn point(d: &Doc, key: &str) -> Result<[f64; 3], Error> {
    let v = d.vec(key, Dim::Length, 3)?;
    if v.iter().any(|x| x.abs() > COORDINATE_MAX) {
        return Err(d
            .err(
                key,
                format!("coordinates must lie within ±{COORDINATE_MAX} m, got {v:?}"),
            )
            .into());
    }
    Ok([v[0], v[1], v[2]])
}

/// A seed at `key` (default 0): an integer in 0 … [`SEED_MAX`].
pub(crate) fn seed(d: &Doc, key: &str) -> Result<u64, Error> {
    let s = d.num_or(key, Dim::Dimensionless, 0.0)?;
    if !(0.0..=SEED_MAX).contains(&s) || s.fract() != 0.0 {
        return Err(d
            .err(
                key,
                format!(
                    "expected an integer in 0 … 2^53, got {}",
                    crate::doc::num(s)
                ),
            )
            .into());
    }
    Ok(s as u64)
}

/// A required number at `key` in (0, `max`] SI.
pub(crate) fn positive_upto(d: &Doc, key: &str, dim: Dim, max: f64) -> Result<f64, Error> {
    let v = d.pos(key, dim)?;
    if v > max {
        return Err(d
            .err(
                key,
                format!(
                    "{} {} is out of range: expected (0, {}] {}",
                    crate::doc::num(v),
                    dim.si(),
                    crate::doc::num(max),
                    dim.si()
                ),
            )
            .into());
    }
    Ok(v)
}

const DOFS: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// A point mass of a scenario (`[[payload]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadSpec {
    /// Name.
    pub name: String,
    /// Mass [kg].
    pub mass: f64,
    /// Body it rides on.
    pub carrier: gw_core::mechanics::Carrier,
    /// Position in boom coordinates [m] (telescope: at zero stroke); `None` = at the tip.
    pub position: Option<[f64; 3]>,
}

/// The hook load of a scenario (`[hook]`).
#[derive(Clone, Debug, PartialEq)]
pub struct HookSpec {
    /// Hook and load mass [kg].
    pub mass: f64,
    /// Rope length tip sheave → hook [m]; `None` = the parameter file's `mechanics.hoist`.
    pub rope_length: Option<f64>,
}

/// MRU settings of a scenario (times in seconds; converted to steps at compile).
#[derive(Clone, Debug, PartialEq)]
pub struct MruSpec {
    /// Start from a Kongsberg MRU 5-like unit (else ideal sensors).
    pub kongsberg_mru5: bool,
    /// Output interval [s].
    pub output_interval: f64,
    /// Latency [s].
    pub latency: f64,
    /// Noise seed.
    pub seed: u64,
    /// Dropout windows [s].
    pub dropouts: Vec<(f64, f64)>,
    /// Roll/pitch noise std override [rad].
    pub roll_pitch_noise: Option<f64>,
    /// Heave noise std override [m].
    pub heave_noise: Option<f64>,
}

/// The sea-state synthesis self-check carried into the summary (gw-sea's report).
#[derive(Clone, Debug, PartialEq)]
pub struct SeaCheck {
    /// Hm0 from the spectrum [m].
    pub hm0_spectral: f64,
    /// Hm0 from the synthesised wave record [m].
    pub hm0_record: f64,
    /// Largest relative variance error of a DOF, record vs spectral [-].
    pub worst_variance_error: f64,
    /// Number of wave components.
    pub components: usize,
    /// Per DOF (surge, sway, heave, roll, pitch, yaw): standard deviation of the synthesised
    /// record and its spectral value [m or rad].
    pub dof_std: [(f64, f64); 6],
    /// RAO reference point (vessel coordinates) [m].
    pub reference_point: [f64; 3],
    /// Seed of the random phases.
    pub seed: u64,
}

/// Reads a scenario file.
pub fn read(path: &std::path::Path) -> Result<Scenario, Error> {
    let d = Doc::read(path)?;
    from_doc(&d)
}

/// Reads a scenario from a parsed document.
pub fn from_doc(d: &Doc) -> Result<Scenario, Error> {
    let name = d
        .str_opt("scenario.name")?
        .unwrap_or_else(|| "scenario".into());
    let params = match d.str_opt("scenario.gangway")?.as_deref() {
        None | Some("builtin") => ParamsSource::Builtin,
        Some(p) => {
            let path = d.dir.join(p);
            input_file(d, "scenario.gangway", &path, "parameter file")?;
            ParamsSource::File(path)
        }
    };
    let mode = match d.str_opt("scenario.mode")?.as_deref() {
        None | Some("quayside") => Mode::Quayside,
        Some("offshore") => Mode::Offshore,
        Some(other) => {
            return Err(d
                .err(
                    "scenario.mode",
                    format!(
                        "expected \"quayside\" or \"offshore\", got \"{}\"",
                        crate::doc::shown(other)
                    ),
                )
                .into())
        }
    };
    let duration = d.pos("scenario.duration", Dim::Time)?;
    if duration > DURATION_MAX {
        return Err(d
            .err(
                "scenario.duration",
                format!(
                    "{} s is longer than the longest accepted run, {DURATION_MAX} s (one week)",
                    crate::doc::num(duration)
                ),
            )
            .into());
    }
    let dt = d.num_in_or("simulation.step", Dim::Time, 1e-3, STEP_MIN, STEP_MAX)?;
    let settle_time = d.num_in_or("simulation.settle_time", Dim::Time, 2.0, 0.0, SETTLE_MAX)?;
    let start = Initial {
        slew: d.num_in_or(
            "start.slew_angle",
            Dim::Angle,
            std::f64::consts::FRAC_PI_2,
            -SLEW_MAX,
            SLEW_MAX,
        )?,
        luff: d.num_in_or("start.luffing_angle", Dim::Angle, 0.0, -LUFF_MAX, LUFF_MAX)?,
        stroke: d.num_in_or("start.stroke", Dim::Length, 5.0, 0.0, COORDINATE_MAX)?,
    };
    let (mut excitation, mut motion_point) = motion::motion(d, duration)?;
    let mut mode = mode;
    let sea = sea_state::sea_state(d, duration)?;
    let sea_check = match sea {
        Some((ex, check)) => {
            if !matches!(excitation, Excitation::Still) {
                return Err(d
                    .err(
                        "sea_state",
                        "a sea state replaces [motion]: give one or the other",
                    )
                    .into());
            }
            excitation = ex;
            if motion_point.is_none() {
                motion_point = Some(check.reference_point);
            }
            if d.str_opt("scenario.mode")?.is_none() {
                mode = Mode::Offshore;
            }
            Some(check)
        }
        None => None,
    };
    let mru = mru::mru_spec(d)?;
    let (payloads, hook) = loads::loads(d)?;
    let (amc, amc_on_time, overrides) = controller::controller(d)?;
    let output = output::output(d, dt)?;
    let gangway_mode = match d.str_opt("scenario.gangway_mode")?.as_deref() {
        None | Some("ptm") => 1,
        Some("chm") => 2,
        Some(o) => {
            return Err(d
                .err(
                    "scenario.gangway_mode",
                    format!(
                        "expected \"ptm\" or \"chm\", got \"{}\"",
                        crate::doc::shown(o)
                    ),
                )
                .into())
        }
    };
    d.check_unused()?;
    let lines = [
        "scenario.duration",
        "simulation.step",
        "simulation.settle_time",
        "start.slew_angle",
        "start.luffing_angle",
        "start.stroke",
        "motion.reference_point",
        "output.log_interval",
    ]
    .iter()
    .filter(|k| d.has(k))
    .map(|k| (k.to_string(), d.line(k)))
    .collect();
    Ok(Scenario {
        name,
        params,
        overrides,
        mode,
        duration,
        dt,
        settle_time,
        start,
        motion_point,
        excitation,
        amc,
        amc_on_time,
        gangway_mode,
        output,
        mru,
        payloads,
        hook,
        sea_check,
        origin: d.file.clone(),
        lines,
    })
}
