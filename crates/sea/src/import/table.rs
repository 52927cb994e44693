//! The gw-sea CSV RAO table (format spec in `docs/sea.md`).
//!
//! ```text
//! # comment lines start with '#'
//! format = gw-sea-rao-csv 1
//! name = box barge
//! frequency = rad/s            # rad/s | Hz | s (period)
//! heading = propagation        # propagation | coming_from
//! heading_zero = following     # following | head
//! heading_sense = ccw          # ccw | cw (seen from above; ccw = bow toward port)
//! phase = lead                 # lead | lag (relative to the crest at the reference point)
//! rotation_unit = deg/m        # deg/m | rad/m | rad/rad | deg/deg (per unit wave slope)
//! reference_point = 42.5, 0, 7 # vessel coordinates [m]: x from AP, y from CL, z from BL
//! symmetric = true             # optional, default false
//! water_depth = inf            # optional, default inf (deep water) [m]
//! axes = x_forward_y_port_z_up # optional (default); or x_forward_y_starboard_z_down,
//!                              #   x_aft_y_starboard_z_up
//! freq,heading_deg,surge_amp,surge_phase_deg,sway_amp,sway_phase_deg,heave_amp,...
//! 0.2,0,0.99,-90,0,0,1.0,0,...
//! ```

use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;
use std::path::Path;

use num_complex::Complex64;

use crate::error::{Result, SeaError};
use crate::rao::{
    Axes, Dof, FrequencyUnit, HeadingKind, HeadingSense, HeadingZero, PhaseConvention, Rao,
    RaoConvention, RaoFormat, RaoSource, RaoTable, RotationUnit, ValidationOptions,
};
use crate::wave::{wavenumber, wrap_2pi};

/// The value of the `format` key this reader accepts.
pub const CSV_FORMAT: &str = "gw-sea-rao-csv 1";

/// Options of [`read_rao_csv_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CsvOptions {
    /// Physical checks run after the import.
    pub validation: ValidationOptions,
    /// Port/starboard symmetric hull, overriding the file's `symmetric` header line
    /// (`None`: the file's, default false).
    pub symmetric: Option<bool>,
}

/// Reads a gw-sea CSV RAO table with the default checks.
pub fn read_rao_csv(path: impl AsRef<Path>) -> Result<Rao> {
    read_rao_csv_with(path, &CsvOptions::default())
}

/// Reads a gw-sea CSV RAO table.
pub fn read_rao_csv_with(path: impl AsRef<Path>, opts: &CsvOptions) -> Result<Rao> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = crate::input::read_text(path, crate::input::MAX_RAO_BYTES, "an RAO file")
        .map_err(|e| crate::input::sea_error(&file, e))?;
    parse_rao_csv(&text, &file, opts)
}

const KEYS: &[(&str, &str)] = &[
    ("format", CSV_FORMAT),
    ("name", "any text"),
    ("description", "any text"),
    ("frequency", "rad/s | Hz | s"),
    ("heading", "propagation | coming_from"),
    ("heading_zero", "following | head"),
    ("heading_sense", "ccw | cw"),
    ("phase", "lead | lag"),
    ("rotation_unit", "deg/m | rad/m | rad/rad | deg/deg"),
    ("reference_point", "x, y, z in vessel coordinates [m]"),
    ("symmetric", "true | false"),
    ("water_depth", "inf or a depth > 0 [m]"),
    (
        "axes",
        "x_forward_y_port_z_up | x_forward_y_starboard_z_down | x_aft_y_starboard_z_up",
    ),
];

const REQUIRED: &[&str] = &[
    "format",
    "frequency",
    "heading",
    "heading_zero",
    "heading_sense",
    "phase",
    "rotation_unit",
    "reference_point",
];

fn expected_of(key: &str) -> &'static str {
    KEYS.iter()
        .find(|(k, _)| *k == key)
        .map(|(_, e)| *e)
        .unwrap_or("")
}

struct Header {
    values: HashMap<String, (String, usize)>,
}

impl Header {
    fn required<T: Copy>(&self, file: &str, key: &str, options: &[(&str, T)]) -> Result<T> {
        self.choice(file, key, options)?
            .ok_or_else(|| SeaError::MissingKey {
                file: file.into(),
                key: key.into(),
                expected: expected_of(key).into(),
            })
    }

    fn get(&self, key: &str) -> Option<(&str, usize)> {
        self.values.get(key).map(|(v, l)| (v.as_str(), *l))
    }

    fn choice<T: Copy>(&self, file: &str, key: &str, options: &[(&str, T)]) -> Result<Option<T>> {
        let Some((v, line)) = self.get(key) else {
            return Ok(None);
        };
        for (name, t) in options {
            if v.eq_ignore_ascii_case(name) {
                return Ok(Some(*t));
            }
        }
        Err(SeaError::BadKeyValue {
            file: file.into(),
            line,
            key: key.into(),
            value: v.into(),
            expected: expected_of(key).into(),
        })
    }
}

/// Parses the text of a gw-sea CSV RAO table; `file` names it in errors.
pub fn parse_rao_csv(text: &str, file: &str, opts: &CsvOptions) -> Result<Rao> {
    let lines: Vec<&str> = text.lines().collect();
    let mut header = Header {
        values: HashMap::new(),
    };
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            i += 1;
            continue;
        }
        let Some((k, v)) = l.split_once('=') else {
            break;
        };
        let key = k.trim().to_ascii_lowercase();
        if !KEYS.iter().any(|(name, _)| *name == key) {
            let known: Vec<&str> = KEYS.iter().map(|(k, _)| *k).collect();
            return Err(SeaError::Syntax {
                file: file.into(),
                line: i + 1,
                message: format!(
                    "unknown header key `{key}` (known keys: {})",
                    known.join(", ")
                ),
            });
        }
        if let Some((_, first)) = header.get(&key) {
            return Err(SeaError::Syntax {
                file: file.into(),
                line: i + 1,
                message: format!("header key `{key}` given twice (first on line {first})"),
            });
        }
        header.values.insert(key, (v.trim().to_string(), i + 1));
        i += 1;
    }
    for key in REQUIRED {
        if header.get(key).is_none() {
            return Err(SeaError::MissingKey {
                file: file.into(),
                key: (*key).into(),
                expected: expected_of(key).into(),
            });
        }
    }
    let (fmt, fline) = header.get("format").unwrap_or(("", 0));
    if fmt.split_whitespace().collect::<Vec<_>>().join(" ") != CSV_FORMAT {
        return Err(SeaError::BadKeyValue {
            file: file.into(),
            line: fline,
            key: "format".into(),
            value: fmt.into(),
            expected: CSV_FORMAT.into(),
        });
    }
    let frequency = header.required(
        file,
        "frequency",
        &[
            ("rad/s", FrequencyUnit::RadPerS),
            ("hz", FrequencyUnit::Hz),
            ("s", FrequencyUnit::Period),
        ],
    )?;
    let heading = header.required(
        file,
        "heading",
        &[
            ("propagation", HeadingKind::Propagation),
            ("coming_from", HeadingKind::ComingFrom),
        ],
    )?;
    let heading_zero = header.required(
        file,
        "heading_zero",
        &[
            ("following", HeadingZero::Following),
            ("head", HeadingZero::Head),
        ],
    )?;
    let heading_sense = header.required(
        file,
        "heading_sense",
        &[
            ("ccw", HeadingSense::CounterClockwise),
            ("cw", HeadingSense::Clockwise),
        ],
    )?;
    let phase = header.required(
        file,
        "phase",
        &[
            ("lead", PhaseConvention::Lead),
            ("lag", PhaseConvention::Lag),
        ],
    )?;
    let rotation_unit = header.required(
        file,
        "rotation_unit",
        &[
            ("deg/m", RotationUnit::DegPerM),
            ("rad/m", RotationUnit::RadPerM),
            ("rad/rad", RotationUnit::PerUnitSlope),
            ("deg/deg", RotationUnit::PerUnitSlope),
        ],
    )?;
    let axes = header
        .choice(
            file,
            "axes",
            &[
                ("x_forward_y_port_z_up", Axes::ForwardPortUp),
                ("x_forward_y_starboard_z_down", Axes::ForwardStarboardDown),
                ("x_aft_y_starboard_z_up", Axes::AftStarboardUp),
            ],
        )?
        .unwrap_or(Axes::ForwardPortUp);
    let declared = header.choice(file, "symmetric", &[("true", true), ("false", false)])?;
    let symmetric = opts.symmetric.or(declared).unwrap_or(false);
    let water_depth = match header.get("water_depth") {
        None => None,
        Some((v, line)) => {
            if v.eq_ignore_ascii_case("inf") || v.eq_ignore_ascii_case("deep") {
                None
            } else {
                match v.parse::<f64>() {
                    Ok(h) if h.is_finite() && h > 0.0 => Some(h),
                    Ok(h) if h == f64::INFINITY => None,
                    _ => {
                        return Err(SeaError::BadKeyValue {
                            file: file.into(),
                            line,
                            key: "water_depth".into(),
                            value: v.into(),
                            expected: expected_of("water_depth").into(),
                        })
                    }
                }
            }
        }
    };
    let (rp_text, rp_line) = header.get("reference_point").unwrap_or(("", 0));
    let rp: Vec<Option<f64>> = rp_text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    if rp.len() != 3 || rp.iter().any(|v| v.is_none()) {
        return Err(SeaError::BadKeyValue {
            file: file.into(),
            line: rp_line,
            key: "reference_point".into(),
            value: rp_text.into(),
            expected: "three finite numbers `x, y, z` in vessel coordinates [m]".into(),
        });
    }
    let reference_point = [
        rp[0].unwrap_or(0.0),
        rp[1].unwrap_or(0.0),
        rp[2].unwrap_or(0.0),
    ];
    let convention = RaoConvention {
        phase,
        heading,
        heading_zero,
        heading_sense,
        rotation_unit,
        frequency,
        axes,
    };
    let name = header
        .get("name")
        .map(|(v, _)| v.to_string())
        .unwrap_or_else(|| file.to_string());

    // Column header.
    if i >= lines.len() {
        return Err(SeaError::Syntax {
            file: file.into(),
            line: lines.len(),
            message: "no column header line after the header block".into(),
        });
    }
    let header_line = i + 1;
    let body = lines[i..].join("\n");
    let mut rdr = ::csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(::csv::Trim::All)
        .from_reader(body.as_bytes());
    let cols: Vec<String> = rdr
        .headers()
        .map_err(|e| SeaError::Syntax {
            file: file.into(),
            line: header_line,
            message: format!("cannot read the column header: {e}"),
        })?
        .iter()
        .map(|s| s.to_ascii_lowercase())
        .collect();
    let mut wanted: Vec<String> = vec!["freq".into(), "heading_deg".into()];
    for d in Dof::ALL {
        wanted.push(format!("{}_amp", d.name()));
        wanted.push(format!("{}_phase_deg", d.name()));
    }
    let mut col_of: HashMap<&str, usize> = HashMap::new();
    for (j, c) in cols.iter().enumerate() {
        let Some(w) = wanted.iter().find(|w| *w == c) else {
            return Err(SeaError::Syntax {
                file: file.into(),
                line: header_line,
                message: format!(
                    "unknown column `{c}` (expected exactly: {})",
                    wanted.join(",")
                ),
            });
        };
        if col_of.insert(w.as_str(), j).is_some() {
            return Err(SeaError::Syntax {
                file: file.into(),
                line: header_line,
                message: format!("column `{c}` appears twice"),
            });
        }
    }
    for w in &wanted {
        if !col_of.contains_key(w.as_str()) {
            return Err(SeaError::Syntax {
                file: file.into(),
                line: header_line,
                message: format!("missing column `{w}` (expected: {})", wanted.join(",")),
            });
        }
    }

    struct Row {
        line: usize,
        freq: f64,
        heading_deg: f64,
        values: [Complex64; 6],
    }
    // (omega bits, heading key) -> row
    let mut rows: BTreeMap<(u64, i64), Row> = BTreeMap::new();
    let mut notes = Vec::new();
    let key_scale = 1e7;
    let key_full = (2.0 * PI * key_scale).round() as i64;
    let unit_name = match frequency {
        FrequencyUnit::RadPerS => "rad/s",
        FrequencyUnit::Hz => "Hz",
        FrequencyUnit::Period => "s",
    };
    for rec in rdr.records() {
        let rec = rec.map_err(|e| SeaError::Syntax {
            file: file.into(),
            line: e
                .position()
                .map(|p| i + p.line() as usize)
                .unwrap_or(header_line),
            message: format!("CSV error: {e}"),
        })?;
        let line = rec.position().map(|p| i + p.line() as usize).unwrap_or(0);
        if rec.iter().all(|f| f.is_empty()) {
            continue;
        }
        if rec.len() != cols.len() {
            return Err(SeaError::Syntax {
                file: file.into(),
                line,
                message: format!(
                    "{} fields, expected {} (one per column)",
                    rec.len(),
                    cols.len()
                ),
            });
        }
        let field = |name: &str| rec.get(col_of[name]).unwrap_or("");
        let number = |name: &str, what: &str| -> Result<f64> {
            field(name).parse::<f64>().map_err(|_| SeaError::BadNumber {
                file: file.into(),
                line,
                column: name.into(),
                value: field(name).into(),
                expected: what.into(),
            })
        };
        let freq = number("freq", "a number")?;
        if !(freq.is_finite() && freq > 0.0) {
            return Err(SeaError::BadNumber {
                file: file.into(),
                line,
                column: "freq".into(),
                value: field("freq").into(),
                expected: format!("a finite frequency > 0 [{unit_name}]"),
            });
        }
        let hdeg = number("heading_deg", "a number [deg]")?;
        if !hdeg.is_finite() {
            return Err(SeaError::BadNumber {
                file: file.into(),
                line,
                column: "heading_deg".into(),
                value: field("heading_deg").into(),
                expected: "a finite heading [deg]".into(),
            });
        }
        let omega = convention.frequency_to_omega(freq);
        let beta = convention.heading_to_internal(hdeg.to_radians());
        let k = wavenumber(omega, water_depth);
        let mut values = [Complex64::new(0.0, 0.0); 6];
        for d in Dof::ALL {
            let ca = format!("{}_amp", d.name());
            let cp = format!("{}_phase_deg", d.name());
            let amp = number(&ca, "a number")?;
            let ph = number(&cp, "a number [deg]")?;
            for (c, v) in [(&ca, amp), (&cp, ph)] {
                if !v.is_finite() {
                    return Err(SeaError::NonFinite {
                        file: file.into(),
                        dof: d,
                        omega,
                        heading_deg: beta.to_degrees(),
                        detail: format!(
                            "line {line}, column `{c}` = `{}` (file frequency {freq} {unit_name}, heading {hdeg}°)",
                            field(c)
                        ),
                    });
                }
            }
            if amp < 0.0 {
                return Err(SeaError::BadNumber {
                    file: file.into(),
                    line,
                    column: ca.clone(),
                    value: field(&ca).into(),
                    expected: "an amplitude ≥ 0".into(),
                });
            }
            let z = Complex64::from_polar(amp, ph.to_radians());
            values[d.index()] = convention.value_to_internal(d, z, k);
        }
        let mut hk = (wrap_2pi(beta) * key_scale).round() as i64;
        if hk == key_full {
            hk = 0;
        }
        let key = (omega.to_bits(), hk);
        if let Some(prev) = rows.get(&key) {
            let same = prev
                .values
                .iter()
                .zip(values.iter())
                .all(|(a, b)| (a - b).norm() <= 1e-9 * (1.0 + a.norm()));
            if same {
                notes.push(format!(
                    "line {line} repeats line {} (same frequency and heading, same values): ignored",
                    prev.line
                ));
                continue;
            }
            return Err(SeaError::Grid {
                file: file.into(),
                message: format!(
                    "lines {} and {line} both give frequency {freq} {unit_name} at heading {hdeg}° (β = {:.3}°) with different values",
                    prev.line,
                    beta.to_degrees()
                ),
            });
        }
        rows.insert(
            key,
            Row {
                line,
                freq,
                heading_deg: hdeg,
                values,
            },
        );
    }
    if rows.is_empty() {
        return Err(SeaError::Syntax {
            file: file.into(),
            line: header_line,
            message: "no data rows after the column header".into(),
        });
    }
    // Grid.
    let mut omegas: Vec<(u64, f64)> = Vec::new();
    let mut heads: Vec<(i64, f64)> = Vec::new();
    for ((wb, hk), r) in &rows {
        if !omegas.iter().any(|(b, _)| b == wb) {
            omegas.push((*wb, r.freq));
        }
        if !heads.iter().any(|(k, _)| k == hk) {
            heads.push((*hk, r.heading_deg));
        }
    }
    let expected_rows = omegas.len() * heads.len();
    if rows.len() != expected_rows {
        for (wb, freq) in &omegas {
            for (hk, hdeg) in &heads {
                if !rows.contains_key(&(*wb, *hk)) {
                    return Err(SeaError::Grid {
                        file: file.into(),
                        message: format!(
                            "no row for frequency {freq} {unit_name} (ω = {:.6} rad/s) at heading {hdeg}° (β = {:.3}°); every frequency needs every heading ({} frequencies × {} headings = {expected_rows} rows expected, {} found)",
                            f64::from_bits(*wb),
                            (*hk as f64 / key_scale).to_degrees(),
                            omegas.len(),
                            heads.len(),
                            rows.len()
                        ),
                    });
                }
            }
        }
    }
    let omega: Vec<f64> = omegas.iter().map(|(b, _)| f64::from_bits(*b)).collect();
    let mut values = Vec::with_capacity(expected_rows);
    for (wb, _) in &omegas {
        for (hk, _) in &heads {
            values.push(rows[&(*wb, *hk)].values);
        }
    }
    // Use the exact converted headings (not the rounded keys) where available.
    let exact_headings: Vec<f64> = heads
        .iter()
        .map(|(hk, _)| {
            rows.iter()
                .find(|((_, k), _)| k == hk)
                .map(|(_, r)| convention.heading_to_internal(r.heading_deg.to_radians()))
                .unwrap_or(0.0)
        })
        .collect();
    let source = RaoSource {
        file: file.into(),
        format: RaoFormat::Csv,
        convention,
        notes,
    };
    let rao = Rao::from_table(
        RaoTable {
            name,
            omega,
            headings: exact_headings,
            values,
            reference_point,
            water_depth,
            symmetric,
        },
        source,
    )?;
    crate::import::finish(rao, &opts.validation)
}
