//! # gw-scenario: parameter files, scenarios and the quayside test catalogue
//!
//! The front layer between files and the pure core: TOML documents with spans (every error
//! names file, line and key), units converted to SI on read, unknown keys refused, and
//! compilation of a scenario plus a gangway parameter file into a validated `gw_core::Model`.
#![deny(missing_docs)]

pub mod doc;
pub mod params;
pub mod quayside;
pub mod replay;
pub mod scenario;
pub mod sea;
pub mod units;

pub use doc::FileError;
pub use scenario::{Scenario, BUILTIN_PARAMS};

/// Errors of this crate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// A file is malformed.
    #[error(transparent)]
    File(#[from] FileError),
    /// The compiled model is invalid.
    #[error(transparent)]
    Core(#[from] gw_core::Error),
    /// A quayside test id is invalid.
    #[error("{0}")]
    Test(String),
}
