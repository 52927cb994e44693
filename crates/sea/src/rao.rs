//! Response amplitude operators (RAOs) in the one internal convention of the project.
//!
//! Internal convention (`docs/conventions.md`, `docs/sea.md`):
//!
//! * complex amplitudes with `x(t) = Re{H·a·e^{+iωt}}` for a wave `η(t) = a·cos(ωt)` at the
//!   reference point, so a positive phase is a **lead** on the wave crest at the reference point;
//! * heading β [rad] = direction the waves travel **toward**, from x_V counter-clockwise
//!   (0 = following seas, π/2 = waves travelling toward port, π = head seas);
//! * axes x forward, y to port, z up; roll positive port up, pitch positive bow down, yaw
//!   positive bow to port;
//! * units m/m for surge, sway, heave and rad/m for roll, pitch, yaw;
//! * frequencies ω [rad/s], sorted, > 0.

use std::f64::consts::PI;
use std::fmt;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SeaError};
use crate::wave::{wavenumber, wrap_2pi, wrap_pi};

/// One of the six rigid-body degrees of freedom of the vessel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Dof {
    /// Translation along x (forward) [m].
    Surge,
    /// Translation along y (port) [m].
    Sway,
    /// Translation along z (up) [m].
    Heave,
    /// Rotation about x, positive port up [rad].
    Roll,
    /// Rotation about y, positive bow down [rad].
    Pitch,
    /// Rotation about z, positive bow to port [rad].
    Yaw,
}

impl Dof {
    /// All six DOFs in storage order (surge … yaw).
    pub const ALL: [Dof; 6] = [
        Dof::Surge,
        Dof::Sway,
        Dof::Heave,
        Dof::Roll,
        Dof::Pitch,
        Dof::Yaw,
    ];

    /// Index 0…5 in storage order.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Lower-case name (`"surge"` … `"yaw"`), as used in the CSV column names.
    pub fn name(self) -> &'static str {
        match self {
            Dof::Surge => "surge",
            Dof::Sway => "sway",
            Dof::Heave => "heave",
            Dof::Roll => "roll",
            Dof::Pitch => "pitch",
            Dof::Yaw => "yaw",
        }
    }

    /// The DOF with this name, case-insensitive (`"Surge"`, `"surge"`, …).
    pub fn from_name(name: &str) -> Option<Dof> {
        Dof::ALL
            .into_iter()
            .find(|d| d.name().eq_ignore_ascii_case(name.trim()))
    }

    /// True for roll, pitch and yaw (unit rad/m inside).
    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Roll | Dof::Pitch | Dof::Yaw)
    }

    /// Internal unit of the RAO of this DOF: `"m/m"` or `"rad/m"`.
    pub fn unit(self) -> &'static str {
        if self.is_rotation() {
            "rad/m"
        } else {
            "m/m"
        }
    }

    /// Sign of this DOF under the port/starboard mirror (y → −y): +1 for surge, heave, pitch;
    /// −1 for sway, roll, yaw. For a symmetric hull H(2π − β) = sign·H(β).
    pub fn mirror_sign(self) -> f64 {
        match self {
            Dof::Surge | Dof::Heave | Dof::Pitch => 1.0,
            Dof::Sway | Dof::Roll | Dof::Yaw => -1.0,
        }
    }
}

impl fmt::Display for Dof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Meaning of a positive phase in a source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PhaseConvention {
    /// Positive phase = lead on the crest (e^{+iωt}, WAMIT, internal).
    Lead,
    /// Positive phase = lag behind the crest (e^{−iωt}, Capytaine, OrcaFlex default, AQWA).
    Lag,
}

/// What a source file's heading angle describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HeadingKind {
    /// The direction the waves travel toward.
    Propagation,
    /// The direction the waves come from.
    ComingFrom,
}

/// Which sea a heading of 0 means in a source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HeadingZero {
    /// 0 = following seas (waves travel toward +x, i.e. come from astern).
    Following,
    /// 0 = head seas (waves travel toward −x, i.e. come from ahead).
    Head,
}

/// Sense in which a source file's heading angle grows, seen from above.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HeadingSense {
    /// Counter-clockwise seen from above: from the bow toward port.
    CounterClockwise,
    /// Clockwise seen from above: from the bow toward starboard.
    Clockwise,
}

/// Unit of the rotational RAOs in a source file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum RotationUnit {
    /// rad per metre of wave amplitude (internal).
    RadPerM,
    /// degrees per metre of wave amplitude.
    DegPerM,
    /// Per unit wave slope k·a (rad/rad = deg/deg); multiplied by k [rad/m] on import.
    PerUnitSlope,
    /// WAMIT nondimensional rotation ξ·L/A with length scale `ulen` [m]; divided by ULEN.
    WamitNondimensional {
        /// WAMIT length scale ULEN [m].
        ulen: f64,
    },
}

/// Unit of the frequency column of a source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrequencyUnit {
    /// Angular frequency ω [rad/s].
    RadPerS,
    /// Frequency f [Hz], ω = 2πf.
    Hz,
    /// Period T [s], ω = 2π/T.
    Period,
}

/// Body axes of a source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axes {
    /// x forward, y port, z up (internal, Capytaine, WAMIT as normally set up).
    ForwardPortUp,
    /// x forward, y starboard, z down (NED-like, e.g. MSS): sway, heave, pitch, yaw flip sign.
    ForwardStarboardDown,
    /// x aft, y starboard, z up (e.g. VERES): surge, sway, roll, pitch flip sign.
    AftStarboardUp,
}

impl Axes {
    /// Factor per DOF (surge … yaw) that turns a value in these axes into the internal axes.
    /// Both frames are right-handed, so translations and rotations transform alike.
    pub fn signs(self) -> [f64; 6] {
        match self {
            Axes::ForwardPortUp => [1.0; 6],
            Axes::ForwardStarboardDown => [1.0, -1.0, -1.0, 1.0, -1.0, -1.0],
            Axes::AftStarboardUp => [-1.0, -1.0, 1.0, -1.0, -1.0, 1.0],
        }
    }
}

/// The convention of a source of RAO data, recorded on import.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RaoConvention {
    /// Meaning of a positive phase.
    pub phase: PhaseConvention,
    /// What the heading angle describes (informative: with `heading_zero` and `heading_sense`
    /// declared, the conversion does not depend on it, see `docs/sea.md`).
    pub heading: HeadingKind,
    /// Which sea a heading of 0 is.
    pub heading_zero: HeadingZero,
    /// Sense of increasing heading.
    pub heading_sense: HeadingSense,
    /// Unit of the rotational RAOs.
    pub rotation_unit: RotationUnit,
    /// Unit of the frequency column.
    pub frequency: FrequencyUnit,
    /// Body axes.
    pub axes: Axes,
}

impl RaoConvention {
    /// The internal convention of `gw-sea`.
    pub const INTERNAL: RaoConvention = RaoConvention {
        phase: PhaseConvention::Lead,
        heading: HeadingKind::Propagation,
        heading_zero: HeadingZero::Following,
        heading_sense: HeadingSense::CounterClockwise,
        rotation_unit: RotationUnit::RadPerM,
        frequency: FrequencyUnit::RadPerS,
        axes: Axes::ForwardPortUp,
    };

    /// Capytaine's convention: e^{−iωt} (lag), `wave_direction` = propagation in rad from +x
    /// counter-clockwise, rad/m, ω in rad/s.
    pub const CAPYTAINE: RaoConvention = RaoConvention {
        phase: PhaseConvention::Lag,
        ..RaoConvention::INTERNAL
    };

    /// WAMIT `.4` convention: e^{+iωt} (lead), β = propagation from +x counter-clockwise,
    /// periods, nondimensional rotations with length scale `ulen` [m].
    pub fn wamit(ulen: f64) -> RaoConvention {
        RaoConvention {
            rotation_unit: RotationUnit::WamitNondimensional { ulen },
            frequency: FrequencyUnit::Period,
            ..RaoConvention::INTERNAL
        }
    }

    /// Internal heading β [rad, wrapped to [0, 2π)] of a source heading `h` [rad].
    ///
    /// β = β₀ + s·h with β₀ = 0 (zero = following) or π (zero = head) and s = +1 (ccw) or −1
    /// (cw). Rotating the coming-from direction rotates the propagation direction by the same
    /// angle, so `heading` (propagation / coming-from) does not enter once the zero is named.
    pub fn heading_to_internal(&self, h: f64) -> f64 {
        let b0 = match self.heading_zero {
            HeadingZero::Following => 0.0,
            HeadingZero::Head => PI,
        };
        let s = match self.heading_sense {
            HeadingSense::CounterClockwise => 1.0,
            HeadingSense::Clockwise => -1.0,
        };
        wrap_2pi(b0 + s * h)
    }

    /// Internal ω [rad/s] of a source frequency value (rad/s, Hz or s).
    pub fn frequency_to_omega(&self, f: f64) -> f64 {
        match self.frequency {
            FrequencyUnit::RadPerS => f,
            FrequencyUnit::Hz => 2.0 * PI * f,
            FrequencyUnit::Period => 2.0 * PI / f,
        }
    }

    /// Converts one source complex value of `dof` into the internal convention: phase sense,
    /// rotation unit (`k` [rad/m] is the wave number, needed for per-slope values) and axes.
    pub fn value_to_internal(&self, dof: Dof, value: Complex64, k: f64) -> Complex64 {
        let mut z = match self.phase {
            PhaseConvention::Lead => value,
            PhaseConvention::Lag => value.conj(),
        };
        if dof.is_rotation() {
            z *= match self.rotation_unit {
                RotationUnit::RadPerM => 1.0,
                RotationUnit::DegPerM => PI / 180.0,
                RotationUnit::PerUnitSlope => k,
                RotationUnit::WamitNondimensional { ulen } => 1.0 / ulen,
            };
        }
        z * self.axes.signs()[dof.index()]
    }
}

/// Kind of source an [`Rao`] was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RaoFormat {
    /// The gw-sea CSV table (`docs/sea.md`).
    Csv,
    /// A Capytaine dataset in NetCDF.
    CapytaineNetcdf,
    /// A WAMIT `.4` motion RAO file.
    Wamit4,
    /// Built in code from a [`RaoTable`].
    Table,
}

/// Where an [`Rao`] came from, and in which convention the source was.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RaoSource {
    /// File name (or `<memory>`).
    pub file: String,
    /// Source format.
    pub format: RaoFormat,
    /// Source convention (converted to the internal one on import).
    pub convention: RaoConvention,
    /// Notes from the import: assumptions made, checks skipped, duplicates dropped.
    pub notes: Vec<String>,
}

impl RaoSource {
    /// Source record for a table built in code, already in the internal convention.
    pub fn memory() -> RaoSource {
        RaoSource {
            file: "<memory>".to_string(),
            format: RaoFormat::Table,
            convention: RaoConvention::INTERNAL,
            notes: Vec::new(),
        }
    }
}

/// RAO data in the internal convention, as given to [`Rao::from_table`].
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    /// Name of the vessel / data set.
    pub name: String,
    /// Wave frequencies ω [rad/s], > 0, any order (sorted on construction), at least 2.
    pub omega: Vec<f64>,
    /// Headings β [rad] (internal convention), any order, distinct modulo 2π.
    pub headings: Vec<f64>,
    /// Complex RAOs, index `iw * headings.len() + ib`, per DOF surge … yaw [m/m, rad/m].
    pub values: Vec<[Complex64; 6]>,
    /// Reference point: vessel coordinates (x from AP, y from CL, z from BL) [m] of the point
    /// whose motion the RAOs give; the phase reference is the wave crest above this point.
    pub reference_point: [f64; 3],
    /// Water depth [m]; `None` = deep water.
    pub water_depth: Option<f64>,
    /// Port/starboard symmetric hull: headings missing on one side are mirrored.
    pub symmetric: bool,
}

/// Tolerance [rad] under which two headings are the same.
const HEADING_EPS: f64 = 1e-7;
/// Largest heading gap [rad] across which the RAO is interpolated.
const MAX_HEADING_GAP: f64 = 0.5 * PI + 1e-9;

/// Complex RAOs on a (ω, β) grid in the internal convention, with interpolation.
///
/// Interpolation (documented in `docs/sea.md`):
///
/// * **complex-linear** (real and imaginary parts) in ω between tabulated frequencies and in β
///   between adjacent tabulated headings, heading periodic over 2π. Complex interpolation has
///   no phase-unwrapping ambiguity where an amplitude passes through zero (cancellation
///   frequencies, sway in head seas) and is what MSS does; its cost is a slight amplitude dip
///   between grid points where the phase turns fast (near a lightly damped resonance), so
///   tabulate resonances finely;
/// * headings farther than 90° apart are not interpolated across
///   ([`SeaError::HeadingNotCovered`]); a symmetric table is completed by mirroring first;
/// * **long waves**, ω below the lowest tabulated ω₀: translations keep their value at ω₀,
///   rotations scale with (ω/ω₀)² (they follow the wave slope k = ω²/g), which tends to the
///   long-wave limits heave → 1, surge/sway → −i·cos β / −i·sin β, rotations → 0;
/// * **short waves**, ω above the highest tabulated frequency: the RAO is **zero** (no data, no
///   invention; the synthesis report states how much wave energy lies there).
#[derive(Clone, Debug, PartialEq)]
pub struct Rao {
    name: String,
    omega: Vec<f64>,
    headings: Vec<f64>,
    values: Vec<[Complex64; 6]>,
    reference_point: [f64; 3],
    water_depth: Option<f64>,
    symmetric: bool,
    source: RaoSource,
}

/// Where a heading falls in the table: weights on two tabulated headings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HeadingStencil {
    i0: usize,
    i1: usize,
    t: f64,
}

impl Rao {
    /// Builds an RAO from a table already in the internal convention.
    ///
    /// Checks: at least 2 frequencies, all finite and > 0 and distinct; headings finite and
    /// distinct modulo 2π; `values.len() == omega.len() * headings.len()`; every value finite;
    /// reference point finite; depth > 0 if given. Sorts frequencies and headings (headings
    /// wrapped to [0, 2π)) and, if `symmetric`, adds the mirror heading 2π − β of every heading
    /// that lacks it, with values `Dof::mirror_sign()·H(β)`.
    pub fn from_table(table: RaoTable, source: RaoSource) -> Result<Rao> {
        let file = source.file.clone();
        let nw = table.omega.len();
        let nb = table.headings.len();
        if nw < 2 {
            return Err(SeaError::Grid {
                file,
                message: format!("{nw} frequencies; at least 2 are needed"),
            });
        }
        if nb == 0 {
            return Err(SeaError::Grid {
                file,
                message: "no headings".into(),
            });
        }
        if table.values.len() != nw * nb {
            return Err(SeaError::Grid {
                file,
                message: format!(
                    "{} values for {nw} frequencies × {nb} headings",
                    table.values.len()
                ),
            });
        }
        for &w in &table.omega {
            if !(w.is_finite() && w > 0.0) {
                return Err(SeaError::Grid {
                    file,
                    message: format!("frequency {w} rad/s: expected finite and > 0"),
                });
            }
        }
        for &b in &table.headings {
            if !b.is_finite() {
                return Err(SeaError::Grid {
                    file,
                    message: format!("heading {b} rad is not finite"),
                });
            }
        }
        if table.reference_point.iter().any(|c| !c.is_finite()) {
            return Err(SeaError::param(
                "reference_point",
                format!("{:?}", table.reference_point),
                "finite vessel coordinates [m]",
            ));
        }
        if let Some(h) = table.water_depth {
            if h.is_nan() || h <= 0.0 {
                return Err(SeaError::param(
                    "water_depth",
                    h,
                    "> 0 m (or deep water / inf)",
                ));
            }
        }
        let water_depth = table.water_depth.filter(|h| h.is_finite());
        for iw in 0..nw {
            for ib in 0..nb {
                let v = &table.values[iw * nb + ib];
                for d in Dof::ALL {
                    let z = v[d.index()];
                    if !(z.re.is_finite() && z.im.is_finite()) {
                        return Err(SeaError::NonFinite {
                            file,
                            dof: d,
                            omega: table.omega[iw],
                            heading_deg: wrap_2pi(table.headings[ib]).to_degrees(),
                            detail: format!("value {z}"),
                        });
                    }
                    let (limit, unit) = if d.index() < 3 {
                        (RAO_TRANSLATION_MAX, "m/m")
                    } else {
                        (RAO_ROTATION_MAX, "rad/m")
                    };
                    if z.norm() > limit {
                        return Err(SeaError::Implausible {
                            file,
                            dof: d,
                            omega: table.omega[iw],
                            heading_deg: wrap_2pi(table.headings[ib]).to_degrees(),
                            magnitude: z.norm(),
                            limit,
                            unit,
                        });
                    }
                }
            }
        }

        // Sort frequencies.
        let mut w_order: Vec<usize> = (0..nw).collect();
        w_order.sort_by(|&a, &b| table.omega[a].total_cmp(&table.omega[b]));
        for pair in w_order.windows(2) {
            if table.omega[pair[0]] == table.omega[pair[1]] {
                return Err(SeaError::Grid {
                    file,
                    message: format!("frequency {} rad/s appears twice", table.omega[pair[0]]),
                });
            }
        }
        // Headings: wrap, optionally mirror, sort.
        let mut heads: Vec<(f64, usize, f64)> = table
            .headings
            .iter()
            .enumerate()
            .map(|(i, &b)| (wrap_2pi(b), i, 1.0))
            .collect();
        if table.symmetric {
            let originals = heads.clone();
            for &(b, i, _) in &originals {
                let m = wrap_2pi(2.0 * PI - b);
                let present = heads
                    .iter()
                    .any(|&(h, _, _)| wrap_pi(h - m).abs() < HEADING_EPS);
                if !present {
                    heads.push((m, i, -1.0));
                }
            }
        }
        heads.sort_by(|a, b| a.0.total_cmp(&b.0));
        for pair in heads.windows(2) {
            if wrap_pi(pair[1].0 - pair[0].0).abs() < HEADING_EPS {
                return Err(SeaError::Grid {
                    file,
                    message: format!(
                        "heading {:.4}° appears twice (after wrapping to [0°, 360°))",
                        pair[0].0.to_degrees()
                    ),
                });
            }
        }
        if heads.len() > 1 && wrap_pi(heads[0].0 - heads[heads.len() - 1].0).abs() < HEADING_EPS {
            return Err(SeaError::Grid {
                file,
                message: format!(
                    "headings {:.4}° and {:.4}° are the same direction",
                    heads[0].0.to_degrees(),
                    heads[heads.len() - 1].0.to_degrees()
                ),
            });
        }
        let nb2 = heads.len();
        let mut values = Vec::with_capacity(nw * nb2);
        for &iw in &w_order {
            for &(_, ib, mirror) in &heads {
                let v = table.values[iw * nb + ib];
                if mirror < 0.0 {
                    let mut m = v;
                    for d in Dof::ALL {
                        m[d.index()] *= d.mirror_sign();
                    }
                    values.push(m);
                } else {
                    values.push(v);
                }
            }
        }
        Ok(Rao {
            name: table.name,
            omega: w_order.iter().map(|&i| table.omega[i]).collect(),
            headings: heads.iter().map(|h| h.0).collect(),
            values,
            reference_point: table.reference_point,
            water_depth,
            symmetric: table.symmetric,
            source,
        })
    }

    /// Name of the vessel / data set.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Tabulated frequencies ω [rad/s], ascending.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Tabulated headings β [rad] in [0, 2π), ascending (including mirrored ones).
    pub fn headings(&self) -> &[f64] {
        &self.headings
    }

    /// Tabulated value at frequency index `iw` and heading index `ib` [m/m, rad/m], or `None`
    /// if out of range.
    pub fn value(&self, iw: usize, ib: usize) -> Option<[Complex64; 6]> {
        if iw < self.omega.len() && ib < self.headings.len() {
            Some(self.values[iw * self.headings.len() + ib])
        } else {
            None
        }
    }

    /// Reference point in vessel coordinates [m].
    pub fn reference_point(&self) -> [f64; 3] {
        self.reference_point
    }

    /// Re-labels the reference point (vessel coordinates [m]) without changing the data, e.g.
    /// when a file gives it in mesh coordinates. Transferring RAOs to another point is not
    /// done here.
    pub fn set_reference_point(&mut self, point: [f64; 3]) {
        self.reference_point = point;
    }

    /// Water depth [m]; `None` = deep water.
    pub fn water_depth(&self) -> Option<f64> {
        self.water_depth
    }

    /// True if the table was declared port/starboard symmetric (and has been mirrored).
    pub fn symmetric(&self) -> bool {
        self.symmetric
    }

    /// Where the data came from and in which convention.
    pub fn source(&self) -> &RaoSource {
        &self.source
    }

    /// Appends import notes to the source record.
    pub(crate) fn push_notes(&mut self, notes: Vec<String>) {
        self.source.notes.extend(notes);
    }

    /// Highest tabulated frequency [rad/s]; above it the RAO is zero.
    pub fn omega_max(&self) -> f64 {
        self.omega[self.omega.len() - 1]
    }

    /// Lowest tabulated frequency [rad/s]; below it the long-wave extrapolation applies.
    pub fn omega_min(&self) -> f64 {
        self.omega[0]
    }

    /// Interpolated RAO at frequency `omega` [rad/s] and heading `heading` [rad, internal],
    /// per DOF surge … yaw [m/m, rad/m]. See the type docs for the rules.
    pub fn response(&self, omega: f64, heading: f64) -> Result<[Complex64; 6]> {
        let st = self.heading_stencil(heading)?;
        Ok(self.response_with(omega, &st))
    }

    /// Locates a heading in the table.
    pub(crate) fn heading_stencil(&self, heading: f64) -> Result<HeadingStencil> {
        let nb = self.headings.len();
        let b = wrap_2pi(heading);
        for (i, &h) in self.headings.iter().enumerate() {
            if wrap_pi(b - h).abs() < HEADING_EPS {
                return Ok(HeadingStencil {
                    i0: i,
                    i1: i,
                    t: 0.0,
                });
            }
        }
        let not_covered = |lo: usize, hi: usize| SeaError::HeadingNotCovered {
            name: self.name.clone(),
            heading_deg: b.to_degrees(),
            lower_deg: self.headings[lo].to_degrees(),
            upper_deg: self.headings[hi].to_degrees(),
        };
        if nb == 1 {
            return Err(not_covered(0, 0));
        }
        let idx = self.headings.partition_point(|&h| h < b);
        let (lo, hi) = if idx == 0 || idx == nb {
            (nb - 1, 0)
        } else {
            (idx - 1, idx)
        };
        let gap = wrap_2pi(self.headings[hi] - self.headings[lo]);
        if gap > MAX_HEADING_GAP {
            return Err(not_covered(lo, hi));
        }
        let t = wrap_2pi(b - self.headings[lo]) / gap;
        Ok(HeadingStencil { i0: lo, i1: hi, t })
    }

    fn at_heading(&self, iw: usize, st: &HeadingStencil) -> [Complex64; 6] {
        let nb = self.headings.len();
        let a = &self.values[iw * nb + st.i0];
        if st.t == 0.0 {
            return *a;
        }
        let b = &self.values[iw * nb + st.i1];
        let mut out = [Complex64::new(0.0, 0.0); 6];
        for j in 0..6 {
            out[j] = a[j] * (1.0 - st.t) + b[j] * st.t;
        }
        out
    }

    /// RAO at `omega` [rad/s] for a located heading.
    pub(crate) fn response_with(&self, omega: f64, st: &HeadingStencil) -> [Complex64; 6] {
        let nw = self.omega.len();
        let zero = [Complex64::new(0.0, 0.0); 6];
        if !omega.is_finite() || omega > self.omega[nw - 1] {
            return zero;
        }
        if omega < self.omega[0] {
            let mut v = self.at_heading(0, st);
            let r = if omega > 0.0 {
                omega / self.omega[0]
            } else {
                0.0
            };
            for d in [Dof::Roll, Dof::Pitch, Dof::Yaw] {
                v[d.index()] *= r * r;
            }
            return v;
        }
        let j = (self.omega.partition_point(|&w| w <= omega).max(1) - 1).min(nw - 2);
        let (w0, w1) = (self.omega[j], self.omega[j + 1]);
        let s = ((omega - w0) / (w1 - w0)).clamp(0.0, 1.0);
        let a = self.at_heading(j, st);
        if s == 0.0 {
            return a;
        }
        let b = self.at_heading(j + 1, st);
        let mut out = zero;
        for k in 0..6 {
            out[k] = a[k] * (1.0 - s) + b[k] * s;
        }
        out
    }

    /// Physical plausibility checks (long-wave limits, declared convention, symmetry); see
    /// [`ValidationOptions`] and `docs/sea.md`. Returns notes on checks that were skipped, or
    /// the first failure as an error naming the file, DOF, ω and β.
    pub fn validate(&self, opts: &ValidationOptions) -> Result<Vec<String>> {
        let mut notes = Vec::new();
        if opts.symmetry && self.symmetric {
            self.check_symmetry(opts)?;
        }
        if opts.long_wave {
            self.check_long_waves(opts, &mut notes)?;
        }
        Ok(notes)
    }

    fn check_symmetry(&self, opts: &ValidationOptions) -> Result<()> {
        let nb = self.headings.len();
        for d in Dof::ALL {
            let j = d.index();
            let scale = self
                .values
                .iter()
                .map(|v| v[j].norm())
                .fold(0.0_f64, f64::max);
            let tol = opts.symmetry_tolerance * scale + 1e-12;
            for (ib, &b) in self.headings.iter().enumerate() {
                let m = wrap_2pi(2.0 * PI - b);
                let Some(im) = (0..nb).find(|&i| wrap_pi(self.headings[i] - m).abs() < HEADING_EPS)
                else {
                    continue;
                };
                if im < ib {
                    continue;
                }
                for (iw, &w) in self.omega.iter().enumerate() {
                    let a = self.values[iw * nb + ib][j];
                    let c = self.values[iw * nb + im][j];
                    let diff = (c - a * d.mirror_sign()).norm();
                    let diff = if im == ib { diff * 0.5 } else { diff };
                    if diff > tol {
                        return Err(SeaError::Symmetry {
                            file: self.source.file.clone(),
                            dof: d,
                            omega: w,
                            heading_deg: b.to_degrees(),
                            mirror_deg: m.to_degrees(),
                            difference: diff,
                            tolerance: tol,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Frequency of the largest |H_dof|/k at heading index ib, if it is an interior maximum.
    fn resonance_omega(&self, dof: Dof, ib: usize) -> Option<f64> {
        let nb = self.headings.len();
        let mut best = (0usize, 0.0f64);
        for (iw, &w) in self.omega.iter().enumerate() {
            let k = wavenumber(w, self.water_depth);
            let r = self.values[iw * nb + ib][dof.index()].norm() / k;
            if r > best.1 {
                best = (iw, r);
            }
        }
        if best.0 > 0 && best.0 + 1 < self.omega.len() {
            Some(self.omega[best.0])
        } else {
            None
        }
    }

    fn check_long_waves(&self, opts: &ValidationOptions, notes: &mut Vec<String>) -> Result<()> {
        let w0 = self.omega[0];
        if w0 > opts.long_wave_omega_max {
            notes.push(format!(
                "long-wave checks skipped: lowest frequency {w0:.3} rad/s is above {:.3} rad/s, where the ω → 0 limits cannot be expected",
                opts.long_wave_omega_max
            ));
            return Ok(());
        }
        let nb = self.headings.len();
        let k = wavenumber(w0, self.water_depth);
        let coth = match self.water_depth {
            Some(h) => 1.0 / (k * h).tanh(),
            None => 1.0,
        };
        let file = &self.source.file;
        // Roll check only where the roll resonance is resolved well above ω₀.
        let beam = (0..nb)
            .max_by(|&a, &b| {
                self.headings[a]
                    .sin()
                    .abs()
                    .total_cmp(&self.headings[b].sin().abs())
            })
            .unwrap_or(0);
        let roll_ok = match self.resonance_omega(Dof::Roll, beam) {
            Some(wr) if w0 <= opts.resonance_margin * wr => true,
            _ => {
                if self.headings[beam].sin().abs() >= 0.5 {
                    notes.push(format!(
                        "roll long-wave check skipped: the roll resonance is not resolved above the lowest frequency {w0:.3} rad/s (by a factor {:.2})",
                        1.0 / opts.resonance_margin
                    ));
                }
                false
            }
        };
        let tol_deg = opts.phase_tolerance.to_degrees();
        // Expected long-wave values (docs/sea.md): H1 = −i·cosβ·coth(kh), H2 = −i·sinβ·coth,
        // H3 = 1, H4 = −i·k·sinβ, H5 = +i·k·cosβ, H6 = 0.
        let expected_at = |b: f64| -> [Complex64; 6] {
            let (c, s) = (b.cos(), b.sin());
            [
                Complex64::new(0.0, -c * coth),
                Complex64::new(0.0, -s * coth),
                Complex64::new(1.0, 0.0),
                Complex64::new(0.0, -k * s),
                Complex64::new(0.0, k * c),
                Complex64::new(0.0, 0.0),
            ]
        };
        let applies = |d: Dof, b: f64| -> bool {
            let (c, s) = (b.cos().abs(), b.sin().abs());
            match d {
                Dof::Yaw => false,
                Dof::Heave => true,
                Dof::Surge | Dof::Pitch => c >= 0.5,
                Dof::Sway => s >= 0.5,
                Dof::Roll => roll_ok && s >= 0.5,
            }
        };
        // Phase pattern over all headings, for the hint: which kinds of DOF are flipped.
        let (mut cos_flip, mut sin_flip, mut cos_seen, mut sin_seen) = (false, false, false, false);
        for (ib, &b) in self.headings.iter().enumerate() {
            let e = expected_at(b);
            let v = self.values[ib];
            for d in [Dof::Surge, Dof::Sway, Dof::Roll, Dof::Pitch] {
                if !applies(d, b) || v[d.index()].norm() == 0.0 {
                    continue;
                }
                let flip = wrap_pi(v[d.index()].arg() - e[d.index()].arg()).abs()
                    > PI - opts.phase_tolerance;
                let is_cos = matches!(d, Dof::Surge | Dof::Pitch);
                if is_cos {
                    cos_seen = true;
                    cos_flip |= flip;
                } else {
                    sin_seen = true;
                    sin_flip |= flip;
                }
            }
        }
        let hint = if cos_flip && sin_flip {
            "either `phase` (lead/lag) or `heading_zero` (following/head) is wrong: both flip the long-wave phases of surge, sway, roll and pitch"
        } else if sin_flip && cos_seen {
            "`heading_sense` (ccw/cw) looks wrong, or the y axis points to starboard (`axes`)"
        } else if cos_flip && sin_seen {
            "headings look measured from the other end in the other sense (`heading_zero` and `heading_sense`), or the x axis points aft (`axes`)"
        } else if cos_flip || sin_flip {
            "`phase` (lead/lag), `heading_zero` or `heading_sense` is wrong (add beam and head/following headings to tell which)"
        } else {
            "check the sign of this DOF (axes) and the DOF order"
        };
        for (ib, &b) in self.headings.iter().enumerate() {
            let v = self.values[ib];
            let bdeg = b.to_degrees();
            let expected = expected_at(b);
            for d in Dof::ALL {
                if !applies(d, b) {
                    continue;
                }
                let e = expected[d.index()];
                let f = v[d.index()];
                let (emag, fmag) = (e.norm(), f.norm());
                let ratio = fmag / emag;
                let mag_ok = match d {
                    Dof::Heave => (ratio - 1.0).abs() <= opts.heave_tolerance,
                    Dof::Surge | Dof::Sway => (ratio - 1.0).abs() <= opts.translation_tolerance,
                    _ => ratio <= opts.rotation_factor && ratio >= 1.0 / opts.rotation_factor,
                };
                if !mag_ok {
                    return Err(SeaError::LongWaveLimit {
                        file: file.clone(),
                        dof: d,
                        omega: w0,
                        heading_deg: bdeg,
                        found: fmag,
                        expected: emag,
                        unit: d.unit(),
                        hint: magnitude_hint(d, ratio, k),
                    });
                }
                let dphi = wrap_pi(f.arg() - e.arg());
                if dphi.abs() > opts.phase_tolerance {
                    let hint = if d == Dof::Heave {
                        "heave must be in phase with the crest at the reference point in long waves; 180° means a sign error (z axis) or a trough reference"
                    } else {
                        hint
                    };
                    return Err(SeaError::Convention {
                        file: file.clone(),
                        dof: d,
                        omega: w0,
                        heading_deg: bdeg,
                        found_deg: f.arg().to_degrees(),
                        expected_deg: e.arg().to_degrees(),
                        tolerance_deg: tol_deg,
                        hint: hint.into(),
                    });
                }
            }
            // Yaw: only a loose upper bound (it vanishes like the wave slope or faster).
            let yaw = v[Dof::Yaw.index()].norm();
            if yaw > opts.rotation_factor * k {
                return Err(SeaError::LongWaveLimit {
                    file: file.clone(),
                    dof: Dof::Yaw,
                    omega: w0,
                    heading_deg: bdeg,
                    found: yaw,
                    expected: 0.0,
                    unit: "rad/m",
                    hint: format!(
                        "yaw must vanish in long waves (at most {:.1}·k = {:.5} rad/m here)",
                        opts.rotation_factor,
                        opts.rotation_factor * k
                    ),
                });
            }
        }
        Ok(())
    }
}

fn near(ratio: f64, target: f64) -> bool {
    (ratio / target - 1.0).abs() < 0.15
}

fn magnitude_hint(d: Dof, ratio: f64, k: f64) -> String {
    let deg = 180.0 / PI;
    let tp2 = 4.0 * PI * PI;
    if d.is_rotation() && near(ratio, deg) {
        "values look like deg/m declared as rad/m (`rotation_unit`)".into()
    } else if d.is_rotation() && near(ratio, 1.0 / deg) {
        "values look like rad/m declared as deg/m (`rotation_unit`)".into()
    } else if d.is_rotation() && near(ratio, 1.0 / k) {
        "values look per unit wave slope (declare `rotation_unit = rad/rad`)".into()
    } else if d.is_rotation() && (near(ratio, tp2) || near(ratio, 1.0 / tp2)) {
        "wave slope off by (2π)²: frequencies in Hz declared as rad/s or the reverse (`frequency`)"
            .into()
    } else if ratio < 0.3 {
        "far too small: is the frequency column periods (`frequency = s`), or the DOF order wrong?"
            .into()
    } else {
        "check `frequency`, `rotation_unit` and the DOF order".into()
    }
}

/// Largest |RAO| of surge, sway or heave accepted [m/m]: 1000, hundreds of times the resonant
/// heave amplification of a lightly damped hull (Faltinsen 1990, *Sea Loads on Ships and
/// Offshore Structures*, ch. 3), so that unit and convention mistakes (factors of 57, 100)
/// still reach the long-wave checks with their hints; a larger value is a corrupt file (a
/// flipped high exponent bit multiplies a value by 2¹⁶ … 2⁵¹²).
pub const RAO_TRANSLATION_MAX: f64 = 1000.0;
/// Largest |RAO| of roll, pitch or yaw accepted [rad/m]: 1000, beyond a resonant 10°/m read
/// as rad/m (57 ×) by mistake; a larger value is a corrupt file.
pub const RAO_ROTATION_MAX: f64 = 1000.0;

/// Options of [`Rao::validate`]. Defaults are loose on purpose: they catch convention and
/// unit mistakes (factors of 57, 2π, k, sign flips), not modelling differences.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidationOptions {
    /// Run the long-wave checks at the lowest tabulated frequency.
    pub long_wave: bool,
    /// Long-wave checks run only if the lowest tabulated ω ≤ this [rad/s] (0.4 rad/s: λ ≥ 385 m,
    /// several ship lengths; above it real hulls are legitimately far from the ω → 0 limits).
    pub long_wave_omega_max: f64,
    /// Allowed relative deviation of |heave| from 1 (0.35: heave resonance amplification and
    /// hull filtering at the lowest computed ω of a real file).
    pub heave_tolerance: f64,
    /// Allowed relative deviation of |surge|, |sway| from |cos β|, |sin β| (checked where that
    /// factor ≥ 0.5).
    pub translation_tolerance: f64,
    /// Roll/pitch magnitude must lie within [1/f, f] × wave slope k·|sin β| / k·|cos β|
    /// (checked where the factor ≥ 0.5); yaw must be ≤ f·k.
    pub rotation_factor: f64,
    /// Allowed phase deviation [rad] from the long-wave phases (0 for heave, ±90° for the
    /// others).
    pub phase_tolerance: f64,
    /// Roll is checked only if ω₀ ≤ margin × (frequency of the largest |roll|/k), i.e. the roll
    /// resonance is tabulated well above the lowest frequency.
    pub resonance_margin: f64,
    /// Check port/starboard symmetry of tables declared symmetric.
    pub symmetry: bool,
    /// Allowed symmetry defect, relative to the largest |H| of that DOF in the table.
    pub symmetry_tolerance: f64,
}

impl Default for ValidationOptions {
    fn default() -> Self {
        ValidationOptions {
            long_wave: true,
            long_wave_omega_max: 0.4,
            heave_tolerance: 0.35,
            translation_tolerance: 0.35,
            rotation_factor: 3.0,
            phase_tolerance: 50f64.to_radians(),
            resonance_margin: 0.7,
            symmetry: true,
            symmetry_tolerance: 0.02,
        }
    }
}

impl ValidationOptions {
    /// No physical checks (grid and finiteness are always checked).
    pub fn none() -> Self {
        ValidationOptions {
            long_wave: false,
            symmetry: false,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// Long-wave-like analytic table over the given headings (deg).
    pub(crate) fn analytic(heads_deg: &[f64], symmetric: bool) -> Rao {
        let omega = vec![0.2, 0.5, 1.0];
        let headings: Vec<f64> = heads_deg.iter().map(|h| h.to_radians()).collect();
        let mut values = Vec::new();
        for &w in &omega {
            let k = w * w / crate::wave::G;
            for &b in &headings {
                let (cb, sb) = (f64::cos(b), f64::sin(b));
                values.push([
                    c(0.0, -cb),
                    c(0.0, -sb),
                    c(1.0, 0.0),
                    c(0.0, -k * sb),
                    c(0.0, k * cb),
                    c(0.0, 0.0),
                ]);
            }
        }
        Rao::from_table(
            RaoTable {
                name: "analytic".into(),
                omega,
                headings,
                values,
                reference_point: [0.0; 3],
                water_depth: None,
                symmetric,
            },
            RaoSource::memory(),
        )
        .unwrap()
    }

    #[test]
    fn mirror_and_interpolate() {
        let r = analytic(&[0.0, 45.0, 90.0, 135.0, 180.0], true);
        assert_eq!(r.headings().len(), 8);
        // Mirrored heading 270°: sway = −i·sin(270°) = +i.
        let v = r.response(0.5, 270f64.to_radians()).unwrap();
        assert!((v[1] - c(0.0, 1.0)).norm() < 1e-12);
        // Periodic wrap between 315° and 0°.
        let v = r.response(0.5, (-10f64).to_radians()).unwrap();
        let t = 35.0 / 45.0;
        let want = c(0.0, -(1.0 - t) * 315f64.to_radians().cos() - t);
        assert!((v[0] - want).norm() < 1e-12);
        // Linear in ω.
        let a = r.response(0.2, 0.0).unwrap()[4];
        let b = r.response(0.5, 0.0).unwrap()[4];
        let m = r.response(0.35, 0.0).unwrap()[4];
        assert!((m - (a + b) * 0.5).norm() < 1e-12);
        // Extrapolation.
        let lo = r.response(0.1, 0.0).unwrap();
        assert!((lo[2] - c(1.0, 0.0)).norm() < 1e-12);
        assert!((lo[4] - a * 0.25).norm() < 1e-12);
        assert_eq!(r.response(1.01, 0.0).unwrap()[2], c(0.0, 0.0));
        assert!(r.validate(&ValidationOptions::default()).is_ok());
    }

    #[test]
    fn heading_gap_refused() {
        let r = analytic(&[0.0, 45.0, 90.0, 135.0, 180.0], false);
        let e = r.response(0.5, 250f64.to_radians()).unwrap_err();
        assert!(e.to_string().contains("not covered"), "{e}");
    }

    #[test]
    fn convention_flip_detected() {
        let r = analytic(&[0.0, 45.0, 90.0, 135.0, 180.0], true);
        let mut t = RaoTable {
            name: "x".into(),
            omega: r.omega().to_vec(),
            headings: r.headings().to_vec(),
            values: Vec::new(),
            reference_point: [0.0; 3],
            water_depth: None,
            symmetric: false,
        };
        for iw in 0..r.omega().len() {
            for ib in 0..r.headings().len() {
                let v = r.value(iw, ib).unwrap();
                t.values.push(v.map(|z| z.conj()));
            }
        }
        let bad = Rao::from_table(t, RaoSource::memory()).unwrap();
        let e = bad.validate(&ValidationOptions::default()).unwrap_err();
        assert!(matches!(e, SeaError::Convention { .. }), "{e}");
        assert!(e.to_string().contains("lead/lag"), "{e}");
    }

    #[test]
    fn heading_conversion() {
        let mut cv = RaoConvention::INTERNAL;
        cv.heading_zero = HeadingZero::Head;
        cv.heading_sense = HeadingSense::Clockwise;
        cv.heading = HeadingKind::ComingFrom;
        // 90° coming from starboard, clockwise from head → travels toward port: β = 90°.
        assert!((cv.heading_to_internal(90f64.to_radians()) - 0.5 * PI).abs() < 1e-12);
        assert!((cv.heading_to_internal(0.0) - PI).abs() < 1e-12);
    }
}
