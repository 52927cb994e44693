//! Sea-state excitation: a sea state (spectrum, heading, spreading, optional swell) and a
//! vessel's RAOs → the 6-DOF motion of the RAO reference point as an
//! [`Excitation::Table`], synthesised by `gw-sea` (`docs/sea.md` §6).
//!
//! Frames (`docs/conventions.md`): gw-sea returns the motion of the RAO reference point in
//! the internal convention (x forward, y port, z up; roll port up, pitch bow down, yaw bow to
//! port; headings = direction of propagation in V from x_V counter-clockwise), and every gw-sea
//! importer converts the RAO *values* and the reference point to vessel coordinates (x from
//! the aft perpendicular, y from the centre line, z from the base line). The reference point
//! is therefore used as it comes, **no conversion**; only for a Capytaine file without the
//! mesh-origin attribute (reference point relative to the mesh origin, not to AP/CL/BL) must
//! the caller give it ([`SeaStateSpec::reference_point`]).
//!
//! The caller sets the model's motion reference point `r_C` to the returned point; the
//! equipment point stays as installed.

use std::path::{Path, PathBuf};

use gw_core::motion::{Excitation, MotionTable};
use gw_sea::{
    read_capytaine_nc_with, read_rao_csv_with, read_wamit_4_with, synthesize, CapytaineOptions,
    CsvOptions, Dof, Rao, SeaComponent, SeaError, SeaState, Spectrum, Spreading, SynthesisOptions,
    SynthesisReport, WamitOptions,
};

/// Where the RAOs come from.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum RaoSource {
    /// The committed sample vessel `data/vessels/sample_sov_rao.csv` (85 × 19 × 6 m SOV,
    /// reference point = its centre of gravity (42.5, 0, 7) m in V).
    #[default]
    SampleSov,
    /// A gw-sea CSV RAO table (`docs/sea.md` §3.1).
    Csv(PathBuf),
    /// A Capytaine NetCDF file (`docs/sea.md` §3.2).
    CapytaineNc(PathBuf),
    /// A WAMIT `.4` file with its length scale ULEN [m] (`docs/sea.md` §3.3).
    Wamit4 {
        /// Path of the `.4` file.
        path: PathBuf,
        /// WAMIT length scale ULEN [m].
        ulen: f64,
    },
}

impl RaoSource {
    /// Path of the committed sample vessel's RAO table (absolute, from this crate's manifest
    /// directory).
    pub fn sample_sov_path() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/vessels/sample_sov_rao.csv")
    }

    /// Reads the RAOs (every importer runs gw-sea's physical checks) with the file's own
    /// symmetry declaration.
    pub fn load(&self) -> Result<Rao, SeaSpecError> {
        self.load_with(None, false)
    }

    /// Reads the RAOs; `symmetric` overrides the file's port/starboard symmetry declaration,
    /// `reference_given` accepts a Capytaine file whose mesh origin is not placed in vessel
    /// coordinates (the caller sets the reference point itself).
    pub fn load_with(
        &self,
        symmetric: Option<bool>,
        reference_given: bool,
    ) -> Result<Rao, SeaSpecError> {
        let csv = CsvOptions {
            symmetric,
            ..Default::default()
        };
        let r = match self {
            RaoSource::SampleSov => read_rao_csv_with(Self::sample_sov_path(), &csv),
            RaoSource::Csv(p) => read_rao_csv_with(p, &csv),
            RaoSource::CapytaineNc(p) => read_capytaine_nc_with(
                p,
                &CapytaineOptions {
                    symmetric,
                    allow_mesh_coordinates: reference_given,
                    ..Default::default()
                },
            ),
            RaoSource::Wamit4 { path, ulen } => {
                let mut o = WamitOptions::new(*ulen);
                o.symmetric = symmetric.unwrap_or(o.symmetric);
                read_wamit_4_with(path, &o)
            }
        };
        Ok(r?)
    }
}

/// Frequency spectrum family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumKind {
    /// JONSWAP (DNV-RP-C205 §3.5.5; `gamma` or the DNV default γ).
    Jonswap,
    /// Pierson–Moskowitz (`gamma` must be `None`).
    PiersonMoskowitz,
    /// Torsethaugen two-peak (`gamma` must be `None`).
    Torsethaugen,
}

/// Directional spreading about the mean heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpreadingSpec {
    /// Long-crested.
    None,
    /// cos-2s with exponent s [-] (> 0).
    Cos2s {
        /// Exponent s [-].
        s: f64,
    },
    /// cosⁿ with exponent n [-] (> 0).
    CosN {
        /// Exponent n [-].
        n: f64,
    },
}

impl SpreadingSpec {
    fn to_sea(self) -> Spreading {
        match self {
            SpreadingSpec::None => Spreading::None,
            SpreadingSpec::Cos2s { s } => Spreading::Cos2s { s },
            SpreadingSpec::CosN { n } => Spreading::CosN { n },
        }
    }
}

/// A swell partition added to the wind sea (JONSWAP with the DNV default γ unless `gamma`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwellSpec {
    /// Significant wave height Hs [m].
    pub hs: f64,
    /// Peak period Tp [s].
    pub tp: f64,
    /// JONSWAP peak-enhancement factor γ [-]; `None` = DNV default from Tp/√Hs.
    pub gamma: Option<f64>,
    /// Mean direction of propagation in V, from x_V counter-clockwise [rad] (π = head seas).
    pub heading: f64,
    /// Directional spreading.
    pub spreading: SpreadingSpec,
}

/// A sea state and the synthesis settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaStateSpec {
    /// Significant wave height Hs of the wind sea [m] (> 0).
    pub hs: f64,
    /// Peak period Tp [s] (> 0).
    pub tp: f64,
    /// JONSWAP peak-enhancement factor γ [-]; `None` = the DNV default. Only for JONSWAP.
    pub gamma: Option<f64>,
    /// Spectrum family of the wind sea.
    pub spectrum: SpectrumKind,
    /// Mean direction of propagation in V, from x_V counter-clockwise [rad]
    /// (`docs/conventions.md` §Waves: π = head seas, π/2 = toward port).
    pub heading: f64,
    /// Directional spreading of the wind sea.
    pub spreading: SpreadingSpec,
    /// Optional swell partition.
    pub swell: Option<SwellSpec>,
    /// Seed of the random phases and frequencies [-].
    pub seed: u64,
    /// Record length [s] (> 0). The table covers t₀ … t₀ + duration.
    pub duration: f64,
    /// Sample interval of the table [s] (> 0), e.g. 0.05.
    pub sample_interval: f64,
    /// Time of the first sample [s].
    pub t0: f64,
    /// RAO data.
    pub rao: RaoSource,
    /// Reference point of the RAOs in V (AP/CL/BL, x forward, y port, z up) [m], overriding
    /// the file's; needed only for Capytaine files that lack `gw_sea_mesh_origin_in_vessel`.
    pub reference_point: Option<[f64; 3]>,
    /// Port/starboard symmetric hull: mirror the RAO headings (`None`: as the file declares).
    pub symmetric: Option<bool>,
    /// Equal-area frequency bands per partition [-] (gw-sea default 400).
    pub n_frequencies: usize,
    /// Discrete headings per spread partition [-] (gw-sea default 9).
    pub n_headings: usize,
}

impl Default for SeaStateSpec {
    /// JONSWAP Hs 2.5 m, Tp 8 s (DNV γ), head seas, long-crested, 20 min at 0.05 s, seed 0,
    /// the sample SOV.
    fn default() -> Self {
        let o = SynthesisOptions::default();
        SeaStateSpec {
            hs: 2.5,
            tp: 8.0,
            gamma: None,
            spectrum: SpectrumKind::Jonswap,
            heading: std::f64::consts::PI,
            spreading: SpreadingSpec::None,
            swell: None,
            seed: 0,
            duration: 1200.0,
            sample_interval: 0.05,
            t0: 0.0,
            rao: RaoSource::SampleSov,
            reference_point: None,
            symmetric: None,
            n_frequencies: o.n_frequencies,
            n_headings: o.n_headings,
        }
    }
}

/// Errors of the sea-state excitation.
#[derive(Debug, thiserror::Error)]
pub enum SeaSpecError {
    /// A value of the specification is impossible.
    #[error("sea state: `{key}` = {value}: expected {expected}")]
    Param {
        /// Key, e.g. `hs`, `swell.tp`.
        key: String,
        /// The value given.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// RAO import or synthesis failed (the message names file, line or DOF).
    #[error(transparent)]
    Sea(#[from] SeaError),
}

fn param(key: &str, value: impl std::fmt::Display, expected: &str) -> SeaSpecError {
    SeaSpecError::Param {
        key: key.into(),
        value: value.to_string(),
        expected: expected.into(),
    }
}

fn check_pos(key: &str, v: f64, what: &str) -> Result<(), SeaSpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(param(key, gw_sea::error::num(v), what))
    }
}

/// Hs and Tp of a partition (`prefix` "" or "swell."): gw-sea's bounds, under the scenario
/// key (`hs`, `swell.tp`, ...).
fn check_hs_tp(prefix: &str, hs: f64, tp: f64) -> Result<(), SeaSpecError> {
    gw_sea::spectrum::check_hs_tp("", hs, tp).map_err(|e| match e {
        SeaError::InvalidParameter {
            name,
            value,
            expected,
        } => SeaSpecError::Param {
            key: format!("{prefix}{}", name.trim()),
            value,
            expected,
        },
        other => SeaSpecError::Sea(other),
    })
}

fn check_spreading(key: &str, s: SpreadingSpec) -> Result<(), SeaSpecError> {
    match s {
        SpreadingSpec::None => Ok(()),
        SpreadingSpec::Cos2s { s: e } | SpreadingSpec::CosN { n: e } => {
            let k = format!("{}_exponent", key);
            if e.is_finite() && e > 0.0 && e <= gw_sea::spectrum::SPREADING_MAX {
                Ok(())
            } else {
                Err(param(
                    &k,
                    gw_sea::error::num(e),
                    "an exponent in (0, 1000] (1000 is practically long-crested)",
                ))
            }
        }
    }
}

fn check_gamma(key: &str, g: Option<f64>) -> Result<(), SeaSpecError> {
    match g {
        Some(g) if !(g.is_finite() && (1.0..=20.0).contains(&g)) => {
            Err(param(key, gw_sea::error::num(g), "1 ≤ γ ≤ 20"))
        }
        _ => Ok(()),
    }
}

impl SeaStateSpec {
    /// Checks the values; the error names the key and what was expected.
    pub fn validate(&self) -> Result<(), SeaSpecError> {
        check_hs_tp("", self.hs, self.tp)?;
        check_gamma("gamma", self.gamma)?;
        if self.gamma.is_some() && self.spectrum != SpectrumKind::Jonswap {
            return Err(param(
                "gamma",
                format!("{:?}", self.gamma),
                "no γ for Pierson-Moskowitz or Torsethaugen (only JONSWAP has one)",
            ));
        }
        if !self.heading.is_finite() {
            return Err(param("heading", self.heading, "finite heading [rad]"));
        }
        check_spreading("spreading", self.spreading)?;
        if let Some(sw) = &self.swell {
            check_hs_tp("swell.", sw.hs, sw.tp)?;
            check_gamma("swell.gamma", sw.gamma)?;
            if !sw.heading.is_finite() {
                return Err(param("swell.heading", sw.heading, "finite heading [rad]"));
            }
            check_spreading("swell.spreading", sw.spreading)?;
        }
        check_pos("duration", self.duration, "finite duration > 0 s")?;
        check_pos(
            "sample_interval",
            self.sample_interval,
            "finite interval > 0 s",
        )?;
        if self.duration < self.sample_interval {
            return Err(param(
                "duration",
                self.duration,
                "duration ≥ sample_interval",
            ));
        }
        if !self.t0.is_finite() {
            return Err(param("t0", self.t0, "finite start time [s]"));
        }
        if let Some(r) = self.reference_point {
            if r.iter().any(|v| !v.is_finite()) {
                return Err(param(
                    "reference_point",
                    format!("{r:?}"),
                    "three finite vessel coordinates [m]",
                ));
            }
        }
        Ok(())
    }

    /// The gw-sea sea state (partitions in the internal convention).
    pub fn sea_state(&self) -> SeaState {
        let spectrum = match self.spectrum {
            SpectrumKind::Jonswap => Spectrum::Jonswap {
                hs: self.hs,
                tp: self.tp,
                gamma: self.gamma,
            },
            SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz {
                hs: self.hs,
                tp: self.tp,
            },
            SpectrumKind::Torsethaugen => Spectrum::Torsethaugen {
                hs: self.hs,
                tp: self.tp,
            },
        };
        let sea = SeaComponent {
            spectrum,
            heading: self.heading,
            spreading: self.spreading.to_sea(),
        };
        match &self.swell {
            None => SeaState {
                components: vec![sea],
            },
            Some(sw) => SeaState::sea_and_swell(
                sea,
                SeaComponent {
                    spectrum: Spectrum::Jonswap {
                        hs: sw.hs,
                        tp: sw.tp,
                        gamma: sw.gamma,
                    },
                    heading: sw.heading,
                    spreading: sw.spreading.to_sea(),
                },
            ),
        }
    }

    /// The gw-sea synthesis options.
    pub fn synthesis_options(&self) -> SynthesisOptions {
        SynthesisOptions {
            duration: self.duration,
            dt: self.sample_interval,
            seed: self.seed,
            n_frequencies: self.n_frequencies,
            n_headings: self.n_headings,
            t0: self.t0,
            ..Default::default()
        }
    }
}

/// The result of [`sea_excitation`].
#[derive(Clone, Debug)]
pub struct SeaExcitation {
    /// The motion of the reference point: `Excitation::Table` (positions [m, rad] and rates
    /// [m/s, rad/s] per sample; accelerations from the Hermite interpolation).
    pub excitation: Excitation,
    /// gw-sea's self-checks (record vs spectral variance per DOF, Hm0, energy cut).
    pub report: SynthesisReport,
    /// Motion reference point r_C in V (AP/CL/BL, x forward, y port, z up) [m]: set the
    /// model's motion reference point to it.
    pub reference_point: [f64; 3],
}

/// Synthesises the 6-DOF motion of the RAO reference point for `spec` and returns it as an
/// [`Excitation::Table`] with the gw-sea report and the reference point (vessel coordinates,
/// used without conversion: gw-sea importers already give it in V; `spec.reference_point`
/// overrides it). Deterministic: the same spec gives the same table.
pub fn sea_excitation(spec: &SeaStateSpec) -> Result<SeaExcitation, SeaSpecError> {
    spec.validate()?;
    let mut rao = spec
        .rao
        .load_with(spec.symmetric, spec.reference_point.is_some())?;
    if let Some(r) = spec.reference_point {
        rao.set_reference_point(r);
    }
    let (series, report) = synthesize(&rao, &spec.sea_state(), &spec.synthesis_options())?;
    let n = series.len();
    let mut eta = vec![[0.0; 6]; n];
    let mut eta_d = vec![[0.0; 6]; n];
    for (k, &d) in Dof::ALL.iter().enumerate() {
        for (i, (p, v)) in series
            .position(d)
            .iter()
            .zip(series.velocity(d))
            .enumerate()
        {
            eta[i][k] = *p;
            eta_d[i][k] = *v;
        }
    }
    Ok(SeaExcitation {
        excitation: Excitation::Table(MotionTable {
            t0: series.t0(),
            dt: series.dt(),
            eta,
            eta_d,
        }),
        report,
        reference_point: series.reference_point(),
    })
}
