//! Scatter diagrams: a CSV table, one row per class, `#` comment lines anywhere. Columns
//! (header `name [unit]`, names ignoring case): `hs` (m or cm), `tp` or `tz` (s), either
//! `occurrences` (counts, any total) or `probability` (summing to 1), and optionally
//! `direction` (deg or rad: the centre of the direction sector the waves come from,
//! clockwise from north; needs `sea.direction_sectors`). Example:
//! `data/metocean/north_atlantic_dnv_rp_c205.csv`.

use gw_scenario::doc::FileError;

/// Tolerance on the sum of a `probability` column [-].
pub const PROBABILITY_SUM_TOLERANCE: f64 = 1e-4;

/// One class of the diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Hs [m].
    pub hs: f64,
    /// Tp or Tz [s].
    pub period: f64,
    /// Sector centre, from, clockwise from north [deg].
    pub direction: Option<f64>,
    /// Occurrences or probability [-].
    pub weight: f64,
    /// Line in the file.
    pub line: usize,
}

/// A read diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagram {
    /// File name.
    pub file: String,
    /// Periods are Tz (else Tp).
    pub tz: bool,
    /// The classes in file order.
    pub rows: Vec<Row>,
}

/// Reads a scatter diagram from `text` (named `file` in messages); `sectors` is the number of
/// direction sectors of the campaign.
pub fn read(text: &str, file: &str, sectors: Option<usize>) -> Result<Diagram, FileError> {
    let mut records = super::lines(text);
    let (hline, header) = records.next().ok_or_else(|| {
        FileError::new(
            file,
            0,
            "(file)",
            "the scatter diagram is empty (no header, no classes)",
        )
    })?;
    let mut col: [Option<(usize, String)>; 4] = Default::default(); // hs, period, weight, direction
    let mut tz = false;
    let mut probability = false;
    for (i, cell) in header.iter().enumerate() {
        let (name, unit) = gw_record::parse_header(cell);
        let slot = match name.to_ascii_lowercase().as_str() {
            "hs" => 0,
            "tp" | "tz" => {
                tz = name.eq_ignore_ascii_case("tz");
                1
            }
            "occurrences" | "probability" => {
                probability = name.eq_ignore_ascii_case("probability");
                2
            }
            "direction" => 3,
            _ => {
                return Err(FileError::new(
                    file,
                    hline,
                    *cell,
                    "unknown column; expected hs [m], tp [s] or tz [s], occurrences or probability, and optionally direction [deg]",
                ))
            }
        };
        if col[slot].is_some() {
            return Err(FileError::new(
                file,
                hline,
                *cell,
                "a second column of the same quantity",
            ));
        }
        col[slot] = Some((i, unit));
    }
    let need = |slot: usize, what: &str| {
        col[slot]
            .clone()
            .ok_or_else(|| FileError::new(file, hline, what, format!("missing column `{what}`")))
    };
    let (hs_i, hs_u) = need(0, "hs")?;
    let (p_i, p_u) = need(1, "tp or tz")?;
    let (w_i, w_u) = need(2, "occurrences or probability")?;
    let hs_f = match hs_u.as_str() {
        "" | "m" => 1.0,
        "cm" => 0.01,
        o => {
            return Err(FileError::new(
                file,
                hline,
                "hs",
                format!("unit `{o}`: expected m or cm"),
            ))
        }
    };
    if !matches!(p_u.as_str(), "" | "s") {
        return Err(FileError::new(
            file,
            hline,
            if tz { "tz" } else { "tp" },
            format!("unit `{p_u}`: expected s"),
        ));
    }
    if !matches!(w_u.as_str(), "" | "-") {
        return Err(FileError::new(
            file,
            hline,
            "occurrences",
            format!("unit `{w_u}`: expected none or -"),
        ));
    }
    let dir = match &col[3] {
        None => None,
        Some((i, u)) => {
            let f = match u.as_str() {
                "" | "deg" => 1.0,
                "rad" => 180.0 / std::f64::consts::PI,
                o => {
                    return Err(FileError::new(
                        file,
                        hline,
                        "direction",
                        format!("unit `{o}`: expected deg or rad"),
                    ))
                }
            };
            if sectors.is_none() {
                return Err(FileError::new(
                    file,
                    hline,
                    "direction",
                    "a diagram with directions needs sea.direction_sectors in the campaign",
                ));
            }
            Some((*i, f))
        }
    };
    let wname = if probability {
        "probability"
    } else {
        "occurrences"
    };
    let pname = if tz { "tz" } else { "tp" };
    let mut rows: Vec<Row> = Vec::new();
    for (line, rec) in records {
        let num = |i: usize, key: &str, what: &str| -> Result<f64, FileError> {
            let t = rec.get(i).copied().unwrap_or("");
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    FileError::new(
                        file,
                        line,
                        key,
                        format!("`{t}` is not accepted (expected {what})"),
                    )
                })
        };
        let hs = num(hs_i, "hs", "a number in m")? * hs_f;
        let period = num(p_i, pname, "a number in s")?;
        let weight = num(w_i, wname, "a number ≥ 0")?;
        if hs <= 0.0 {
            return Err(FileError::new(
                file,
                line,
                "hs",
                format!("{hs} m: expected Hs > 0"),
            ));
        }
        if period <= 0.0 {
            return Err(FileError::new(
                file,
                line,
                pname,
                format!("{period} s: expected a period > 0"),
            ));
        }
        if weight < 0.0 || (probability && weight > 1.0) {
            return Err(FileError::new(
                file,
                line,
                wname,
                format!(
                    "{weight}: expected {}",
                    if probability {
                        "a probability in [0, 1]"
                    } else {
                        "a count ≥ 0"
                    }
                ),
            ));
        }
        let direction = match dir {
            None => None,
            Some((i, f)) => {
                let v = (num(i, "direction", "a direction in deg")? * f).rem_euclid(360.0);
                let n = sectors.unwrap_or(1);
                let w = 360.0 / n as f64;
                let k = (v / w).round();
                if (v - k * w).abs() > 1e-6 && (v - k * w - 360.0).abs() > 1e-6 {
                    return Err(FileError::new(
                        file,
                        line,
                        "direction",
                        format!("{v}°: expected the centre of one of the {n} sectors (a multiple of {w}°)"),
                    ));
                }
                Some((k * w).rem_euclid(360.0) % 360.0)
            }
        };
        if let Some(first) = rows
            .iter()
            .find(|r| r.hs == hs && r.period == period && r.direction == direction)
        {
            return Err(FileError::new(
                file,
                line,
                "hs",
                format!(
                    "the class Hs {hs} m, {} {period} s{} is given twice (first on line {})",
                    pname.to_uppercase(),
                    direction.map(|d| format!(", {d}°")).unwrap_or_default(),
                    first.line
                ),
            ));
        }
        rows.push(Row {
            hs,
            period,
            direction,
            weight,
            line,
        });
    }
    let total: f64 = rows.iter().map(|r| r.weight).sum();
    if rows.is_empty() || total <= 0.0 {
        return Err(FileError::new(
            file,
            hline,
            wname,
            "the scatter diagram is empty: no class has a positive occurrence or probability",
        ));
    }
    if probability && (total - 1.0).abs() > PROBABILITY_SUM_TOLERANCE {
        return Err(FileError::new(
            file,
            hline,
            "probability",
            format!("the probabilities sum to {total}, expected 1 (within {PROBABILITY_SUM_TOLERANCE}); give `occurrences` for a table that is not normalised"),
        ));
    }
    Ok(Diagram {
        file: file.into(),
        tz,
        rows,
    })
}
