//! Channels (log columns) and the [`Sink`] trait.

use std::collections::HashSet;
use std::fmt::Write as _;

use crate::RecordError;

/// One column of a run log: a named signal in a display unit.
///
/// In files the column header is `"{name} [{unit}]"`, e.g. `Luff angle [deg]` or `time [s]`.
/// `unit` is a display unit as in `docs/conventions.md` (`deg`, `bar`, `l/min`, `kW`, `%`, `mm`,
/// `m`, `s`, …) or `-` for dimensionless signals.
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct ChannelInfo {
    /// Signal name without unit, e.g. `Luff angle`. Unique within a log.
    pub name: String,
    /// Display unit, e.g. `deg`; `-` when dimensionless.
    pub unit: String,
    /// Free-text description (goes into Parquet metadata; not into CSV).
    pub description: String,
}

impl ChannelInfo {
    /// A channel with the given name, unit and description.
    pub fn new(
        name: impl Into<String>,
        unit: impl Into<String>,
        description: impl Into<String>,
    ) -> Self {
        ChannelInfo {
            name: name.into(),
            unit: unit.into(),
            description: description.into(),
        }
    }

    /// The column header used in files: `"{name} [{unit}]"`, or just the name when the unit is
    /// empty.
    pub fn header(&self) -> String {
        if self.unit.is_empty() {
            self.name.clone()
        } else {
            format!("{} [{}]", self.name, self.unit)
        }
    }
}

/// Splits a column header `"name [unit]"` into `(name, unit)`. A header without a trailing
/// `[unit]` is all name, with an empty unit.
pub fn parse_header(header: &str) -> (String, String) {
    let h = header.trim();
    if let Some(stripped) = h.strip_suffix(']') {
        if let Some(open) = stripped.rfind('[') {
            let name = stripped[..open].trim_end();
            if !name.is_empty() {
                return (name.to_string(), stripped[open + 1..].to_string());
            }
        }
    }
    (h.to_string(), String::new())
}

/// Appends the text form of `v` used in CSV logs to `out`.
///
/// This is Rust's shortest round-trip formatting (`str::parse::<f64>` gives back the identical
/// bits, including `-0`): `Display` (`0.1`, `-3`, `12.5`) for `1e-5 <= |v| < 1e16` and zero,
/// and the equally shortest exponent form (`1e-7`, `2.5e300`) outside that range, so that
/// tiny or huge values do not turn into hundreds of digits. NaN is written as `NaN`,
/// infinities as `inf` and `-inf`. Deterministic and platform independent.
pub fn format_value(v: f64, out: &mut String) {
    let a = v.abs();
    // `write!` into a String cannot fail.
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

/// Checks a channel list handed to [`Sink::begin`]: not empty, no empty or duplicate names.
pub(crate) fn validate_channels(sink: &str, channels: &[ChannelInfo]) -> Result<(), RecordError> {
    let bad = |what: String| RecordError::Channels {
        sink: sink.to_string(),
        what,
    };
    if channels.is_empty() {
        return Err(bad("no channels".into()));
    }
    let mut seen = HashSet::new();
    for (i, c) in channels.iter().enumerate() {
        if c.name.trim().is_empty() {
            return Err(bad(format!("channel {i} has an empty name")));
        }
        if !seen.insert(c.name.as_str()) {
            return Err(bad(format!("duplicate channel name {:?}", c.name)));
        }
    }
    Ok(())
}

/// Where the rows of a run log go, streamed row by row.
///
/// Call [`begin`](Sink::begin) once with the channel list, then [`row`](Sink::row) once per
/// log interval, then [`finish`](Sink::finish) once. Calls out of order are an error
/// ([`RecordError::State`]).
pub trait Sink {
    /// Starts the log with its columns (validated: not empty, unique non-empty names).
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError>;
    /// Appends one row: `values[i]` belongs to channel `i`, in that channel's display unit.
    /// `values.len()` must equal the number of channels, else [`RecordError::RowLength`].
    fn row(&mut self, values: &[f64]) -> Result<(), RecordError>;
    /// Completes the log (for files: flush, sync and rename the temporary file into place).
    fn finish(&mut self) -> Result<(), RecordError>;
}

impl<S: Sink + ?Sized> Sink for &mut S {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        (**self).begin(channels)
    }
    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        (**self).row(values)
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        (**self).finish()
    }
}

impl<S: Sink + ?Sized> Sink for Box<S> {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        (**self).begin(channels)
    }
    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        (**self).row(values)
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        (**self).finish()
    }
}

/// The life cycle of a sink, shared by the implementations in this crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Phase {
    Created,
    Begun,
    Finished,
}

impl Phase {
    pub(crate) fn check_begin(self, sink: &str) -> Result<(), RecordError> {
        match self {
            Phase::Created => Ok(()),
            _ => Err(RecordError::State {
                sink: sink.to_string(),
                what: "begin() called twice or after finish()",
            }),
        }
    }
    pub(crate) fn check_row(self, sink: &str) -> Result<(), RecordError> {
        match self {
            Phase::Begun => Ok(()),
            Phase::Created => Err(RecordError::State {
                sink: sink.to_string(),
                what: "row() called before begin()",
            }),
            Phase::Finished => Err(RecordError::State {
                sink: sink.to_string(),
                what: "row() called after finish()",
            }),
        }
    }
    pub(crate) fn check_finish(self, sink: &str) -> Result<(), RecordError> {
        match self {
            Phase::Begun => Ok(()),
            Phase::Created => Err(RecordError::State {
                sink: sink.to_string(),
                what: "finish() called before begin()",
            }),
            Phase::Finished => Err(RecordError::State {
                sink: sink.to_string(),
                what: "finish() called twice",
            }),
        }
    }
}

pub(crate) fn check_len(
    sink: &str,
    row: u64,
    expected: usize,
    got: usize,
) -> Result<(), RecordError> {
    if expected == got {
        Ok(())
    } else {
        Err(RecordError::RowLength {
            sink: sink.to_string(),
            row,
            expected,
            got,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(v: f64) -> String {
        let mut s = String::new();
        format_value(v, &mut s);
        s
    }

    #[test]
    fn value_format() {
        assert_eq!(fmt(0.0), "0");
        assert_eq!(fmt(-0.0), "-0");
        assert_eq!(fmt(3.0), "3");
        assert_eq!(fmt(0.1), "0.1");
        assert_eq!(fmt(-12.5), "-12.5");
        assert_eq!(fmt(1e-7), "1e-7");
        assert_eq!(fmt(2.5e300), "2.5e300");
        assert_eq!(fmt(f64::NAN), "NaN");
        assert_eq!(fmt(f64::INFINITY), "inf");
        assert_eq!(fmt(f64::NEG_INFINITY), "-inf");
        for v in [
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            1e16,
            9.999e15,
            1e-5,
            9.99e-6,
        ] {
            assert_eq!(fmt(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
    }

    #[test]
    fn header_parsing() {
        let c = ChannelInfo::new("Luff angle", "deg", "");
        assert_eq!(c.header(), "Luff angle [deg]");
        assert_eq!(
            parse_header("Luff angle [deg]"),
            ("Luff angle".into(), "deg".into())
        );
        assert_eq!(
            parse_header("Flow [l/min]"),
            ("Flow".into(), "l/min".into())
        );
        assert_eq!(parse_header("x [-]"), ("x".into(), "-".into()));
        assert_eq!(parse_header("time"), ("time".into(), String::new()));
        assert_eq!(parse_header("[deg]"), ("[deg]".into(), String::new()));
    }
}
