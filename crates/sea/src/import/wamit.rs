//! WAMIT `.4` motion RAO files (numeric output, one line per period, heading and mode):
//!
//! ```text
//! PER  BETA  I  |ξ̄|  ∠ξ̄ [deg]  Re ξ̄  Im ξ̄
//! ```
//!
//! Source convention: x(t) = Re{ξ·e^{+iωt}} (phase lead, same as internal), BETA =
//! propagation direction [deg] from +x counter-clockwise, body axes x forward / y port / z up
//! (as the model is normally set up; other axes are not detected), PER = period [s] (WAMIT's
//! default `IPEROUT = 1`; PER ≤ 0 lines, the zero/infinite-frequency limits, are skipped).
//!
//! WAMIT writes nondimensional RAOs with its length scale ULEN [m]: translations
//! ξ̄ = ξ/A (already m/m), rotations ξ̄ = ξ·ULEN/A, so rad/m = ξ̄/ULEN. The caller gives ULEN;
//! use `ulen = 1` for a run made with ULEN = 1 (dimensional output). Modes 1…6 are the rigid
//! body DOFs about the body origin; generalised modes (I > 6) are ignored.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use num_complex::Complex64;

use crate::error::{Result, SeaError};
use crate::rao::{Dof, Rao, RaoConvention, RaoFormat, RaoSource, RaoTable, ValidationOptions};
use crate::wave::wavenumber;

/// Options of [`read_wamit_4_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct WamitOptions {
    /// WAMIT length scale ULEN [m] (> 0).
    pub ulen: f64,
    /// Vessel coordinates [m] of the WAMIT body origin (the RAO reference point).
    pub reference_point: [f64; 3],
    /// Port/starboard symmetric hull (mirror headings on import).
    pub symmetric: bool,
    /// Water depth [m]; `None` = deep water.
    pub water_depth: Option<f64>,
    /// Name of the data set; `None` = the file stem.
    pub name: Option<String>,
    /// Physical checks run after the import.
    pub validation: ValidationOptions,
}

impl WamitOptions {
    /// Defaults for a given ULEN [m]: origin at (0, 0, 0), not symmetric, deep water.
    pub fn new(ulen: f64) -> WamitOptions {
        WamitOptions {
            ulen,
            reference_point: [0.0; 3],
            symmetric: false,
            water_depth: None,
            name: None,
            validation: ValidationOptions::default(),
        }
    }
}

/// Reads a WAMIT `.4` file with length scale `ulen` [m] and default options.
pub fn read_wamit_4(path: impl AsRef<Path>, ulen: f64) -> Result<Rao> {
    read_wamit_4_with(path, &WamitOptions::new(ulen))
}

/// Reads a WAMIT `.4` file.
pub fn read_wamit_4_with(path: impl AsRef<Path>, opts: &WamitOptions) -> Result<Rao> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = crate::input::read_text(path, crate::input::MAX_RAO_BYTES, "an RAO file")
        .map_err(|e| crate::input::sea_error(&file, e))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut o = opts.clone();
    o.name = Some(opts.name.clone().unwrap_or(stem));
    parse_wamit_4(&text, &file, &o)
}

/// Parses a WAMIT `.4` file held in memory; `file` names it in errors (and is the RAO name
/// unless `opts.name`).
pub fn parse_wamit_4(text: &str, file: &str, opts: &WamitOptions) -> Result<Rao> {
    if !(opts.ulen.is_finite() && opts.ulen > 0.0) {
        return Err(SeaError::param(
            "ulen",
            opts.ulen,
            "WAMIT length scale ULEN > 0 m",
        ));
    }
    let f = file;
    let conv = RaoConvention::wamit(opts.ulen);
    let mut notes = Vec::new();
    let mut skipped_limits = 0usize;
    let mut skipped_modes = 0usize;
    // (period bits, heading key) -> (period, beta deg, [value, line] per mode)
    type Entry = (f64, f64, [Option<(Complex64, usize)>; 6]);
    let mut grid: BTreeMap<(u64, i64), Entry> = BTreeMap::new();
    let mut periods: Vec<u64> = Vec::new();
    let mut heads: Vec<i64> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with('!') {
            continue;
        }
        let tok: Vec<&str> = l.split_whitespace().collect();
        if tok.len() < 7 {
            return Err(SeaError::Syntax {
                file: f.into(),
                line,
                message: format!(
                    "{} fields, expected 7: PER BETA I MOD PHASE RE IM",
                    tok.len()
                ),
            });
        }
        let names = ["PER", "BETA", "I", "MOD", "PHASE", "RE", "IM"];
        let mut v = [0.0f64; 7];
        for j in 0..7 {
            v[j] = tok[j]
                .replace(['D', 'd'], "E")
                .parse::<f64>()
                .map_err(|_| SeaError::BadNumber {
                    file: f.into(),
                    line,
                    column: names[j].into(),
                    value: tok[j].into(),
                    expected: "a number".into(),
                })?;
        }
        let (per, beta, mode) = (v[0], v[1], v[2]);
        if !per.is_finite() || !beta.is_finite() {
            return Err(SeaError::BadNumber {
                file: f.into(),
                line,
                column: if per.is_finite() { "BETA" } else { "PER" }.into(),
                value: if per.is_finite() { tok[1] } else { tok[0] }.into(),
                expected: "a finite number".into(),
            });
        }
        if per <= 0.0 {
            skipped_limits += 1;
            continue;
        }
        if mode.fract() != 0.0 || mode < 1.0 {
            return Err(SeaError::BadNumber {
                file: f.into(),
                line,
                column: "I".into(),
                value: tok[2].into(),
                expected: "a mode number 1, 2, …".into(),
            });
        }
        if mode > 6.0 {
            skipped_modes += 1;
            continue;
        }
        let d = Dof::ALL[mode as usize - 1];
        let omega = 2.0 * PI / per;
        let z = Complex64::new(v[5], v[6]);
        if !(z.re.is_finite() && z.im.is_finite() && v[3].is_finite()) {
            return Err(SeaError::NonFinite {
                file: f.into(),
                dof: d,
                omega,
                heading_deg: crate::wave::wrap_2pi(beta.to_radians()).to_degrees(),
                detail: format!("line {line} (period {per} s)"),
            });
        }
        let m = z.norm();
        if (m - v[3]).abs() > 2e-3 * m.max(v[3]) + 1e-9 {
            return Err(SeaError::BadNumber {
                file: f.into(),
                line,
                column: "MOD".into(),
                value: tok[3].into(),
                expected: format!("|RE + i·IM| = {m:.6e} (columns out of order?)"),
            });
        }
        let hk = (crate::wave::wrap_2pi(beta.to_radians()) * 1e7).round() as i64
            % (2.0 * PI * 1e7).round() as i64;
        let key = (per.to_bits(), hk);
        if !periods.contains(&key.0) {
            periods.push(key.0);
        }
        if !heads.contains(&hk) {
            heads.push(hk);
        }
        let e = grid.entry(key).or_insert((per, beta, [None; 6]));
        if let Some((_, first)) = e.2[d.index()] {
            return Err(SeaError::Grid {
                file: f.into(),
                message: format!(
                    "lines {first} and {line} both give mode {} at period {per} s, heading {beta}°",
                    d.index() + 1
                ),
            });
        }
        e.2[d.index()] = Some((z, line));
    }
    if skipped_limits > 0 {
        notes.push(format!(
            "{skipped_limits} lines with PER ≤ 0 (zero/infinite-frequency limits) skipped"
        ));
    }
    if skipped_modes > 0 {
        notes.push(format!(
            "{skipped_modes} lines of generalised modes (I > 6) ignored"
        ));
    }
    if grid.is_empty() {
        return Err(SeaError::Syntax {
            file: f.into(),
            line: 0,
            message: "no RAO lines with PER > 0".into(),
        });
    }
    let mut values = Vec::with_capacity(periods.len() * heads.len());
    let mut heading_rad = Vec::new();
    for &hk in &heads {
        let beta = grid
            .iter()
            .find(|((_, k), _)| *k == hk)
            .map(|(_, e)| e.1)
            .unwrap_or(0.0);
        heading_rad.push(conv.heading_to_internal(beta.to_radians()));
    }
    let mut omega = Vec::new();
    for &pb in &periods {
        let per = f64::from_bits(pb);
        let w = 2.0 * PI / per;
        omega.push(w);
        let k = wavenumber(w, opts.water_depth);
        for (ih, &hk) in heads.iter().enumerate() {
            let Some(e) = grid.get(&(pb, hk)) else {
                return Err(SeaError::Grid {
                    file: f.into(),
                    message: format!(
                        "no lines for period {per} s at heading {:.4}° (every period needs every heading: {} periods × {} headings)",
                        heading_rad[ih].to_degrees(),
                        periods.len(),
                        heads.len()
                    ),
                });
            };
            let mut v = [Complex64::new(0.0, 0.0); 6];
            for d in Dof::ALL {
                let Some((z, _)) = e.2[d.index()] else {
                    return Err(SeaError::Grid {
                        file: f.into(),
                        message: format!(
                            "mode {} ({}) missing at period {per} s, heading {}°",
                            d.index() + 1,
                            d.name(),
                            e.1
                        ),
                    });
                };
                v[d.index()] = conv.value_to_internal(d, z, k);
            }
            values.push(v);
        }
    }
    let name = opts.name.clone().unwrap_or_else(|| file.to_string());
    let source = RaoSource {
        file: f.into(),
        format: RaoFormat::Wamit4,
        convention: conv,
        notes,
    };
    let rao = Rao::from_table(
        RaoTable {
            name,
            omega,
            headings: heading_rad,
            values,
            reference_point: opts.reference_point,
            water_depth: opts.water_depth,
            symmetric: opts.symmetric,
        },
        source,
    )?;
    crate::import::finish(rao, &opts.validation)
}
