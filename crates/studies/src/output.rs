//! Tables and files of the studies: CSV with the unit in every header, JSON, written
//! atomically (`gw_record::write_atomic`: a reader never sees half a file).

use crate::error::Result;
use std::path::Path;

/// Significant digits of the numbers in the tables (far beyond every tolerance the tests
/// check, and stable across platforms).
pub const DIGITS: usize = 9;

/// A number for a table: `DIGITS` significant digits, shortest form; empty for NaN/∞.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".into();
    }
    let s = format!("{:.*e}", DIGITS - 1, v);
    // back through f64 to the shortest representation of the rounded value
    s.parse::<f64>().map_or(s, |r| format!("{r}"))
}

/// An optional number.
pub fn opt(v: Option<f64>) -> String {
    v.map_or_else(String::new, num)
}

/// Quotes a CSV text field when needed.
pub fn text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A CSV document from a header and rows.
pub fn csv(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for r in rows {
        out.push_str(&r.join(","));
        out.push('\n');
    }
    out
}

/// Writes `text` to `dir/name`, creating `dir`.
pub fn write(dir: &Path, name: &str, text: &[u8]) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| gw_record::RecordError::Io {
        path: dir.to_path_buf(),
        action: "create",
        source: e,
    })?;
    gw_record::write_atomic(dir.join(name), text)?;
    Ok(())
}

/// Writes a value as pretty JSON.
pub fn write_json<T: serde::Serialize>(dir: &Path, name: &str, v: &T) -> Result<()> {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("\"{e}\""));
    s.push('\n');
    write(dir, name, s.as_bytes())
}

/// Writes a figure as `<stem>.png` and `<stem>.svg` into `dir`; returns the SVG.
pub fn write_figure(dir: &Path, fig: &crate::plot::Figure) -> Result<String> {
    let svg = fig.svg();
    write(dir, &format!("{}.svg", fig.stem), svg.as_bytes())?;
    write(dir, &format!("{}.png", fig.stem), &fig.png())?;
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_to_nine_digits() {
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(2.355369812345), "2.35536981");
        assert_eq!(num(-1.5e-7), "-0.00000015");
        assert_eq!(num(f64::NAN), "");
        assert_eq!(text("a, b"), "\"a, b\"");
    }
}
