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
    if v == 0.0 || !v.is_finite() {
        // `write!` into a String cannot fail.
        let _ = write!(out, "{v}");
        return;
    }
    // The shortest round-trip digits from Ryu (U. Adams, *Ryū: fast float-to-string
    // conversion*, PLDI 2018), laid out as Rust's `Display`/`LowerExp` lay out theirs: both
    // algorithms give the shortest digit string that parses back to `v`, the one closest to
    // `v` when several are shortest, so the text is the same (checked against `Display` and
    // `LowerExp` in the tests) at a fraction of the cost.
    let mut buf = ryu::Buffer::new();
    let s = buf.format_finite(v).as_bytes();
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    let (mant, exp) = match s.iter().position(|&c| c == b'e' || c == b'E') {
        Some(i) => (&s[..i], parse_exp(&s[i + 1..])),
        None => (s, 0),
    };
    // digits without the point; `point` = digits before the point in `mant`
    let mut digits = [0u8; 24];
    let mut nd = 0;
    let mut point = mant.len() as i32;
    for (i, &c) in mant.iter().enumerate() {
        if c == b'.' {
            point = i as i32;
        } else {
            digits[nd] = c;
            nd += 1;
        }
    }
    // strip leading zeros (each moves the point left) and trailing zeros
    let mut lead = 0;
    while lead < nd && digits[lead] == b'0' {
        lead += 1;
    }
    let mut end = nd;
    while end > lead && digits[end - 1] == b'0' {
        end -= 1;
    }
    let d = &digits[lead..end];
    // v = 0.d × 10^p
    let p = point - lead as i32 + exp;
    // Ties: when v lies exactly halfway between two shortest candidates, Ryu rounds the last
    // digit to even and Rust's formatter up. A tie needs the exact decimal expansion of v to
    // have one digit more than the shortest form: v = m·2^e2 has exactly −(e2 + tz) fractional
    // digits (tz trailing zero bits of m), so p − (e2 + tz) significant digits. Those values
    // (and integers beyond 2^53) take Rust's formatter.
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e2) = if biased == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), biased - 1075)
    };
    let e_frac = -(e2 + m.trailing_zeros() as i32);
    if v.abs() >= 9_007_199_254_740_992.0 || (e_frac > 0 && p + e_frac == d.len() as i32 + 1) {
        let a = v.abs();
        if (1e-5..1e16).contains(&a) {
            let _ = write!(out, "{v}");
        } else {
            let _ = write!(out, "{v:e}");
        }
        return;
    }
    // laid out as ASCII bytes, then appended at once
    let mut o = [0u8; 32];
    let mut k = 0;
    let mut put = |b: u8| {
        o[k] = b;
        k += 1;
    };
    if neg {
        put(b'-');
    }
    if (1e-5..1e16).contains(&v.abs()) {
        let n = d.len() as i32;
        if p <= 0 {
            put(b'0');
            put(b'.');
            for _ in 0..-p {
                put(b'0');
            }
            d.iter().for_each(|&c| put(c));
        } else if p < n {
            d[..p as usize].iter().for_each(|&c| put(c));
            put(b'.');
            d[p as usize..].iter().for_each(|&c| put(c));
        } else {
            d.iter().for_each(|&c| put(c));
            for _ in 0..p - n {
                put(b'0');
            }
        }
    } else {
        put(d[0]);
        if d.len() > 1 {
            put(b'.');
            d[1..].iter().for_each(|&c| put(c));
        }
        put(b'e');
        let mut e = p - 1;
        if e < 0 {
            put(b'-');
            e = -e;
        }
        let mut ds = [0u8; 4];
        let mut m = 0;
        loop {
            ds[m] = b'0' + (e % 10) as u8;
            m += 1;
            e /= 10;
            if e == 0 {
                break;
            }
        }
        ds[..m].iter().rev().for_each(|&c| put(c));
    }
    // only ASCII digits, '-', '.' and 'e' were written
    out.push_str(std::str::from_utf8(&o[..k]).unwrap_or_default());
}

/// The exponent after Ryu's `e` (optional sign, decimal digits).
fn parse_exp(s: &[u8]) -> i32 {
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, s),
    };
    let mut e = 0i32;
    for &c in s {
        e = e * 10 + i32::from(c - b'0');
    }
    if neg {
        -e
    } else {
        e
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

    /// The text of the formatter before Ryu (Rust's own shortest round-trip formatting).
    fn reference(v: f64) -> String {
        let a = v.abs();
        if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    #[test]
    // the tie literals below are exact binary values written in full on purpose
    #[allow(clippy::excessive_precision)]
    fn ryu_layout_equals_rust_formatting() {
        // a deterministic stream of bit patterns (SplitMix64) over the whole f64 range, plus
        // values of the log's typical sizes and the range edges
        let mut z: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            x ^ (x >> 31)
        };
        let mut vals: Vec<f64> = vec![
            1e-5,
            9.999999999999999e-6,
            1e16,
            9999999999999998.0,
            0.1,
            0.3,
            1.0,
            -1.0,
            123.0,
            1e15,
            1.5e-5,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            2.5e300,
            -1.234e-6,
            100.0,
            0.020000000000000018,
            41.0,
            1e-7,
            12.5,
            // exact ties between two shortest candidates (Ryu rounds them to even)
            f64::from_bits(0x4312_9879_088f_f039),
            24727794678795.5625,
            1234.00006103515625,
            -1618162129551699.25,
        ];
        for _ in 0..300_000 {
            let b = next();
            vals.push(f64::from_bits(b));
            // typical magnitudes: 1e-8 .. 1e8 with random digits
            let m = (b >> 11) as f64 / (1u64 << 53) as f64;
            let e = (b % 17) as i32 - 8;
            vals.push((m - 0.5) * 10f64.powi(e));
            vals.push(((b % 100_000) as f64) * 0.02);
        }
        // values whose exact expansion has 17 or 18 significant digits (the tie candidates):
        // j/2^E, j odd, with I integer digits and I + E = S
        for e in 1..=17i32 {
            for s_digits in [17, 18] {
                let i_digits = s_digits - e;
                if i_digits < 1 {
                    continue;
                }
                for _ in 0..2_000 {
                    let lo = 10f64.powi(i_digits - 1);
                    let x = lo + (next() >> 11) as f64 / (1u64 << 53) as f64 * 9.0 * lo;
                    let j = ((x * 2f64.powi(e)).floor() as u64) | 1;
                    let v = j as f64 / 2f64.powi(e);
                    vals.push(v);
                    vals.push(-v);
                }
            }
        }
        for v in vals {
            if v.is_finite() {
                let mut s = String::new();
                format_value(v, &mut s);
                assert_eq!(s, reference(v), "bits {:#x}", v.to_bits());
            }
        }
    }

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
