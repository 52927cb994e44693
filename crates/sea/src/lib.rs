//! `gw-sea`: sea states, wave spectra, RAO import and 6-DOF vessel-motion synthesis for the
//! AMC walk-to-work gangway simulator.
//!
//! Pure math and data: no gangway knowledge, no threads, no clocks, no I/O except reading RAO
//! files. SI units and radians everywhere inside. The conventions (frames, headings, the
//! e^{+iωt} time convention) are those of `docs/conventions.md`; the formulas, file formats
//! and methods are documented in `docs/sea.md`.
//!
//! ```no_run
//! use gw_sea::{read_rao_csv, synthesize, SeaState, Spectrum, Spreading, SynthesisOptions};
//!
//! let rao = read_rao_csv("data/vessels/sample_sov_rao.csv")?;
//! let sea = SeaState::single(
//!     Spectrum::Jonswap { hs: 2.5, tp: 8.0, gamma: None },
//!     150f64.to_radians(), // travelling toward 150°: bow-quartering head seas from starboard
//!     Spreading::Cos2s { s: 10.0 },
//! );
//! let opts = SynthesisOptions { duration: 3.0 * 3600.0, dt: 0.05, seed: 7, ..Default::default() };
//! let (motion, report) = synthesize(&rao, &sea, &opts)?;
//! assert!(report.worst_relative_error() < 0.01);
//! let (pos, vel, acc) = motion.sample(1234.567);
//! # let _ = (pos, vel, acc);
//! # Ok::<(), gw_sea::SeaError>(())
//! ```

#![deny(missing_docs)]
// Units are written in brackets ("[m]", "[rad/s]"), which rustdoc would take for links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod error;
pub mod import;
pub mod input;
pub mod rao;
pub mod spectrum;
pub mod stats;
pub mod synth;
pub mod wave;

pub use error::{Result, SeaError};
pub use import::capytaine::{
    parse_capytaine_nc, read_capytaine_nc, read_capytaine_nc_with, CapytaineOptions,
};
pub use import::table::{parse_rao_csv, read_rao_csv, read_rao_csv_with, CsvOptions};
pub use import::wamit::{parse_wamit_4, read_wamit_4, read_wamit_4_with, WamitOptions};
pub use num_complex::Complex64;
pub use rao::{
    Axes, Dof, FrequencyUnit, HeadingKind, HeadingSense, HeadingZero, PhaseConvention, Rao,
    RaoConvention, RaoFormat, RaoSource, RaoTable, RotationUnit, ValidationOptions,
};
pub use spectrum::{SeaComponent, SeaState, Spectrum, Spreading};
pub use synth::{
    synthesize, MotionSample, MotionSeries, SynthesisOptions, SynthesisReport, VarianceCheck,
    WaveComponent,
};
pub use wave::G;
