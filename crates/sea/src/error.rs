//! The one error type of the crate.

use thiserror::Error;

use crate::rao::Dof;

/// Everything that can go wrong in `gw-sea`.
///
/// Every variant names the file (or `<memory>` for tables built in code), the place in it (line,
/// key, variable) where known, and what was expected, so that a user can fix the input without
/// reading the source.
#[derive(Debug, Error)]
pub enum SeaError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File name.
        file: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The file was refused before parsing: not a regular file, too large, not UTF-8 text.
    #[error("{file}: {source}")]
    Input {
        /// File name.
        file: String,
        /// Why.
        #[source]
        source: crate::input::InputError,
    },

    /// A required header key of a CSV RAO table is missing.
    #[error("{file}: missing header line `{key} = ...` (expected {expected})")]
    MissingKey {
        /// File name.
        file: String,
        /// The missing key.
        key: String,
        /// What the key must hold.
        expected: String,
    },

    /// A header key has a value that is not one of the accepted ones.
    #[error("{file}: line {line}: `{key} = {value}` is not accepted (expected {expected})")]
    BadKeyValue {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// The key.
        key: String,
        /// The value found.
        value: String,
        /// The accepted values.
        expected: String,
    },

    /// Something in the file's structure is wrong (unknown key, bad columns, short line, ...).
    #[error("{file}: line {line}: {message}")]
    Syntax {
        /// File name.
        file: String,
        /// 1-based line number (0 if not applicable).
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },

    /// A numeric field could not be parsed or is out of its range.
    #[error("{file}: line {line}: column `{column}`: `{value}` is not valid ({expected})")]
    BadNumber {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// Column (or field) name.
        column: String,
        /// The text found.
        value: String,
        /// What was expected.
        expected: String,
    },

    /// A NaN or infinite RAO value.
    #[error("{file}: {dof} at ω = {omega:.6} rad/s, β = {heading_deg:.3}°: value is not finite ({detail})")]
    NonFinite {
        /// File name.
        file: String,
        /// Degree of freedom.
        dof: Dof,
        /// Wave frequency [rad/s] (internal).
        omega: f64,
        /// Wave heading [deg] (internal convention, propagation direction).
        heading_deg: f64,
        /// Where it was found (line, variable).
        detail: String,
    },

    /// An RAO magnitude beyond what a floating vessel can have (a corrupt file).
    #[error("{file}: {dof} at ω = {omega:.6} rad/s, β = {heading_deg:.3}°: |H| = {magnitude:e} {unit} is not physical (at most {limit} {unit} for a floating vessel; is the file corrupt?)")]
    Implausible {
        /// File name.
        file: String,
        /// Degree of freedom.
        dof: Dof,
        /// Wave frequency [rad/s] (internal).
        omega: f64,
        /// Wave heading [deg] (internal convention, propagation direction).
        heading_deg: f64,
        /// |H| [m/m or rad/m].
        magnitude: f64,
        /// The limit [m/m or rad/m].
        limit: f64,
        /// `m/m` or `rad/m`.
        unit: &'static str,
    },

    /// The (frequency, heading) grid is not complete (ragged) or has duplicates.
    #[error("{file}: incomplete or inconsistent grid: {message}")]
    Grid {
        /// File name.
        file: String,
        /// Which frequency/heading/DOF is missing or duplicated.
        message: String,
    },

    /// A long-wave (ω → 0) limit is not met at the lowest tabulated frequency.
    #[error(
        "{file}: long-wave limit: {dof} at ω = {omega:.4} rad/s, β = {heading_deg:.1}°: |H| = {found:.5} {unit}, expected {expected:.5} {unit} ({hint})"
    )]
    LongWaveLimit {
        /// File name.
        file: String,
        /// Degree of freedom.
        dof: Dof,
        /// Frequency checked [rad/s].
        omega: f64,
        /// Heading checked [deg] (internal convention).
        heading_deg: f64,
        /// Amplitude found (internal units).
        found: f64,
        /// Amplitude expected (internal units).
        expected: f64,
        /// Unit of the two amplitudes.
        unit: &'static str,
        /// A hint on the likely cause.
        hint: String,
    },

    /// A phase at long waves contradicts the declared convention.
    #[error(
        "{file}: declared convention looks wrong: {dof} at ω = {omega:.4} rad/s, β = {heading_deg:.1}°: phase {found_deg:.1}° (internal, lead), expected {expected_deg:.1}° ± {tolerance_deg:.0}° ({hint})"
    )]
    Convention {
        /// File name.
        file: String,
        /// Degree of freedom.
        dof: Dof,
        /// Frequency checked [rad/s].
        omega: f64,
        /// Heading checked [deg] (internal convention).
        heading_deg: f64,
        /// Phase found after conversion [deg].
        found_deg: f64,
        /// Phase expected [deg].
        expected_deg: f64,
        /// Tolerance [deg].
        tolerance_deg: f64,
        /// Which declaration is suspicious.
        hint: String,
    },

    /// Port/starboard symmetry is declared but the data are not symmetric.
    #[error(
        "{file}: declared symmetric but {dof} at ω = {omega:.4} rad/s differs between β = {heading_deg:.1}° and its mirror {mirror_deg:.1}° by {difference:.3e} (tolerance {tolerance:.3e})"
    )]
    Symmetry {
        /// File name.
        file: String,
        /// Degree of freedom.
        dof: Dof,
        /// Frequency [rad/s].
        omega: f64,
        /// Heading [deg].
        heading_deg: f64,
        /// Mirror heading 360° − β [deg].
        mirror_deg: f64,
        /// |H(mirror) − s·H(β)| in internal units.
        difference: f64,
        /// Allowed difference.
        tolerance: f64,
    },

    /// A NetCDF file could not be read or lacks what a Capytaine dataset must have.
    #[error("{file}: NetCDF: {message}")]
    NetCdf {
        /// File name.
        file: String,
        /// What is wrong.
        message: String,
    },

    /// An RAO was asked for at a heading the table does not cover.
    #[error(
        "RAO `{name}`: heading {heading_deg:.2}° is not covered: nearest tabulated headings are {lower_deg:.2}° and {upper_deg:.2}°, more than 90° apart (declare the table symmetric or add headings)"
    )]
    HeadingNotCovered {
        /// RAO name.
        name: String,
        /// Heading asked for [deg].
        heading_deg: f64,
        /// Tabulated heading below [deg].
        lower_deg: f64,
        /// Tabulated heading above [deg].
        upper_deg: f64,
    },

    /// A parameter (spectrum, spreading, synthesis option, table) is out of range.
    #[error("invalid {name} = {value}: expected {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: String,
        /// The value given (as text).
        value: String,
        /// The accepted range.
        expected: String,
    },
}

/// A number as a user reads it in a message: plain for ordinary magnitudes, in exponent
/// notation (shortest round-trip digits) for very large or very small ones, so that `1e300`
/// is not printed with three hundred digits.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Crate result type.
pub type Result<T> = std::result::Result<T, SeaError>;

impl SeaError {
    /// Shorthand for [`SeaError::InvalidParameter`].
    pub(crate) fn param(name: &str, value: impl std::fmt::Display, expected: &str) -> Self {
        SeaError::InvalidParameter {
            name: name.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }
}
