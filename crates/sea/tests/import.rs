//! Importers: the same RAOs in three formats/conventions give the same internal data and the
//! same synthesised motion; bad files are refused with messages that name what is wrong.

use std::path::PathBuf;

use gw_sea::{
    parse_rao_csv, read_capytaine_nc, read_rao_csv, read_wamit_4_with, synthesize, CsvOptions, Dof,
    Rao, RaoFormat, SeaError, SeaState, Spectrum, Spreading, SynthesisOptions, WamitOptions,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn vessels(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vessels")
        .join(name)
}

fn box_text() -> String {
    std::fs::read_to_string(data("box_barge_rao.csv")).unwrap()
}

fn parse(text: &str) -> Result<Rao, SeaError> {
    parse_rao_csv(text, "bad.csv", &CsvOptions::default())
}

fn max_diff(a: &Rao, b: &Rao) -> f64 {
    assert_eq!(a.omega().len(), b.omega().len());
    assert_eq!(a.headings().len(), b.headings().len());
    let mut worst: f64 = 0.0;
    for iw in 0..a.omega().len() {
        assert!((a.omega()[iw] - b.omega()[iw]).abs() < 1e-6 * a.omega()[iw]);
        for ib in 0..a.headings().len() {
            assert!((a.headings()[ib] - b.headings()[ib]).abs() < 1e-6);
            let (va, vb) = (a.value(iw, ib).unwrap(), b.value(iw, ib).unwrap());
            for d in 0..6 {
                worst = worst.max((va[d] - vb[d]).norm());
            }
        }
    }
    worst
}

fn box_wamit() -> Rao {
    let csv = read_rao_csv(data("box_barge_rao.csv")).unwrap();
    let mut o = WamitOptions::new(10.0);
    o.reference_point = csv.reference_point();
    o.symmetric = true;
    read_wamit_4_with(data("box_barge.4"), &o).unwrap()
}

#[test]
fn box_barge_three_formats_agree() {
    let nc = read_capytaine_nc(data("box_barge.nc")).unwrap();
    let csv = read_rao_csv(data("box_barge_rao.csv")).unwrap();
    let wam = box_wamit();
    assert_eq!(nc.source().format, RaoFormat::CapytaineNetcdf);
    assert_eq!(csv.source().format, RaoFormat::Csv);
    assert_eq!(wam.source().format, RaoFormat::Wamit4);
    assert!(nc.symmetric() && csv.symmetric());
    // 5 headings 0…180° mirrored to 8 over the full circle.
    assert_eq!(nc.headings().len(), 8);
    assert_eq!(nc.reference_point(), [10.0, 0.0, 2.5]);
    assert_eq!(csv.reference_point(), [10.0, 0.0, 2.5]);
    let d = max_diff(&nc, &csv);
    assert!(d < 1e-12, "nc vs csv: {d}");
    // WAMIT text has 8 significant digits.
    let d = max_diff(&nc, &wam);
    assert!(d < 1e-6, "nc vs wamit: {d}");
    // Long-wave heave ≈ 1 in phase; pitch in head seas lags by 90° (e^{+iωt}, bow down +).
    let h = nc.response(0.2, std::f64::consts::PI).unwrap();
    assert!((h[Dof::Heave.index()].norm() - 1.0).abs() < 0.01);
    assert!(h[Dof::Heave.index()].arg().abs() < 0.01);
    assert!((h[Dof::Pitch.index()].arg() + std::f64::consts::FRAC_PI_2).abs() < 0.05);
}

fn stats_for(rao: &Rao) -> ([f64; 6], Vec<f64>) {
    let sea = SeaState::single(
        Spectrum::Jonswap {
            hs: 1.5,
            tp: 6.0,
            gamma: None,
        },
        135f64.to_radians(),
        Spreading::Cos2s { s: 6.0 },
    );
    let opts = SynthesisOptions {
        duration: 1800.0,
        dt: 0.1,
        seed: 11,
        ..Default::default()
    };
    let (m, r) = synthesize(rao, &sea, &opts).unwrap();
    let var = std::array::from_fn(|i| r.dofs[i].record);
    (var, m.position(Dof::Roll).to_vec())
}

#[test]
fn box_barge_same_motion_from_both_formats() {
    let nc = read_capytaine_nc(data("box_barge.nc")).unwrap();
    let csv = read_rao_csv(data("box_barge_rao.csv")).unwrap();
    let (va, ra) = stats_for(&nc);
    let (vb, rb) = stats_for(&csv);
    for d in 0..6 {
        let rel = (va[d] - vb[d]).abs() / va[d].max(1e-300);
        assert!(rel < 1e-9, "dof {d}: {} vs {}", va[d], vb[d]);
    }
    let scale = ra.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = ra
        .iter()
        .zip(&rb)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst <= 1e-10 * scale, "roll series differ by {worst}");
    let (vw, _) = stats_for(&box_wamit());
    for d in 0..6 {
        let rel = (va[d] - vw[d]).abs() / va[d].max(1e-300);
        assert!(rel < 1e-5, "wamit dof {d}: {rel}");
    }
}

#[test]
fn sample_vessel_both_formats() {
    let nc = read_capytaine_nc(vessels("sample_sov.nc")).unwrap();
    let csv = read_rao_csv(vessels("sample_sov_rao.csv")).unwrap();
    assert!(nc.source().notes.is_empty(), "{:?}", nc.source().notes);
    let d = max_diff(&nc, &csv);
    let scale = (0..nc.omega().len())
        .flat_map(|iw| (0..nc.headings().len()).map(move |ib| (iw, ib)))
        .map(|(iw, ib)| nc.value(iw, ib).unwrap()[3].norm())
        .fold(0.0, f64::max);
    assert!(d < 1e-8 * scale.max(1.0), "{d}");
    assert!((nc.reference_point()[0] - 42.5).abs() < 1e-9);
    let (va, _) = stats_for(&nc);
    let (vb, _) = stats_for(&csv);
    for dof in 0..6 {
        let rel = (va[dof] - vb[dof]).abs() / va[dof];
        assert!(rel < 1e-6, "dof {dof}: {rel}");
    }
}

fn expect_err(text: &str, needles: &[&str]) -> SeaError {
    let e = parse(text).expect_err("should be refused");
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "`{msg}` lacks `{n}`");
    }
    e
}

/// Replaces field `col` (0-based) of the data line number `line` (1-based).
fn with_field(text: &str, line: usize, col: usize, value: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut f: Vec<String> = l.split(',').map(String::from).collect();
                f[col] = value.to_string();
                f.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn first_data_line(text: &str) -> usize {
    text.lines().position(|l| l.starts_with("freq,")).unwrap() + 2
}

#[test]
fn refuses_nan() {
    let t = box_text();
    let l = first_data_line(&t) + 3;
    let bad = with_field(&t, l, 6, "NaN");
    let e = expect_err(&bad, &["bad.csv", "heave", "NaN", &format!("line {l}")]);
    assert!(matches!(e, SeaError::NonFinite { .. }));
    let bad = with_field(&t, l, 9, "inf");
    expect_err(&bad, &["roll", "not finite"]);
}

#[test]
fn refuses_missing_heading_row() {
    let t = box_text();
    let l = first_data_line(&t) + 7;
    let bad: String = t
        .lines()
        .enumerate()
        .filter(|(i, _)| i + 1 != l)
        .map(|(_, s)| format!("{s}\n"))
        .collect();
    let e = expect_err(
        &bad,
        &[
            "bad.csv",
            "no row for frequency",
            "heading",
            "35 rows expected",
        ],
    );
    assert!(matches!(e, SeaError::Grid { .. }));
}

#[test]
fn refuses_missing_and_bad_declarations() {
    let t = box_text();
    let bad = t.replace("heading_sense = cw\n", "");
    let e = expect_err(&bad, &["missing header line", "heading_sense", "ccw | cw"]);
    assert!(matches!(e, SeaError::MissingKey { .. }));
    let bad = t.replace("phase = lag", "phase = sideways");
    expect_err(&bad, &["phase = sideways", "lead | lag", "line"]);
    let bad = t.replace("frequency = s", "frequency = rpm");
    expect_err(&bad, &["frequency = rpm", "rad/s | Hz | s"]);
    let bad = t.replace("format = gw-sea-rao-csv 1", "format = something 2");
    expect_err(&bad, &["format", "gw-sea-rao-csv 1"]);
    let bad = t.replace("water_depth = inf", "water_depht = inf");
    expect_err(&bad, &["unknown header key `water_depht`"]);
    let bad = t.replace("reference_point = 10, 0, 2.5", "reference_point = 10, 0");
    expect_err(&bad, &["reference_point", "three finite numbers"]);
    let bad = t.replace("heave_amp", "heave_ampl");
    expect_err(&bad, &["unknown column `heave_ampl`"]);
}

#[test]
fn refuses_wrong_long_wave_limit() {
    let t = box_text();
    // Heave at the lowest frequency (first rows, period 31.4 s) scaled to 0.3.
    let l = first_data_line(&t) + 2;
    let bad = with_field(&t, l, 6, "0.3");
    let e = expect_err(
        &bad,
        &["long-wave limit", "heave", "ω = 0.2000", "expected 1.00000"],
    );
    assert!(matches!(e, SeaError::LongWaveLimit { .. }));
    // Rotations declared rad/m while the numbers are deg/m.
    let bad = t.replace("rotation_unit = deg/m", "rotation_unit = rad/m");
    expect_err(&bad, &["long-wave limit", "deg/m declared as rad/m"]);
}

#[test]
fn detects_wrong_phase_convention() {
    let t = box_text();
    let bad = t.replace("phase = lag", "phase = lead");
    let e = expect_err(&bad, &["convention looks wrong", "lead/lag"]);
    assert!(matches!(e, SeaError::Convention { .. }));
    // Heading measured the other way round: sway/roll flip only.
    let bad = t.replace("heading_sense = cw", "heading_sense = ccw");
    expect_err(&bad, &["convention looks wrong", "heading_sense"]);
}

#[test]
fn refuses_asymmetric_data_declared_symmetric() {
    let t = box_text();
    // A heading-0 row (head seas) at the 4th frequency: give it a sway response.
    let start = first_data_line(&t);
    let lines: Vec<&str> = t.lines().collect();
    let l = (start..=lines.len())
        .filter(|&i| lines[i - 1].split(',').nth(1) == Some("0"))
        .nth(3)
        .unwrap();
    let bad = with_field(&t, l, 4, "0.3");
    let e = expect_err(&bad, &["declared symmetric", "sway"]);
    assert!(matches!(e, SeaError::Symmetry { .. }));
}

#[test]
fn refuses_bad_numbers_and_duplicates() {
    let t = box_text();
    let l = first_data_line(&t);
    expect_err(&with_field(&t, l, 0, "-3"), &["column `freq`", "> 0"]);
    expect_err(&with_field(&t, l, 2, "-0.1"), &["surge_amp", "≥ 0"]);
    expect_err(&with_field(&t, l, 3, "abc"), &["surge_phase_deg", "`abc`"]);
    // A repeated line with other values.
    let lines: Vec<&str> = t.lines().collect();
    let dup = with_field(lines[l - 1], 1, 6, "0.5");
    let bad = format!("{t}{dup}\n");
    expect_err(&bad, &["both give frequency"]);
    // The same line repeated exactly is accepted with a note.
    let ok = format!("{t}{}\n", lines[l - 1]);
    let r = parse(&ok).unwrap();
    assert!(r.source().notes.iter().any(|n| n.contains("repeats")));
    // Short row.
    let bad = format!("{t}0.5,0,1\n");
    expect_err(&bad, &["3 fields, expected 14"]);
}

#[test]
fn refuses_bad_binary_and_wamit_files() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let p = dir.join("not_netcdf.nc");
    std::fs::write(&p, "hello").unwrap();
    let e = read_capytaine_nc(&p).unwrap_err();
    assert!(matches!(e, SeaError::NetCdf { .. }), "{e}");
    assert!(e.to_string().contains("not_netcdf.nc"));
    let e = read_capytaine_nc(dir.join("missing.nc")).unwrap_err();
    assert!(matches!(e, SeaError::Io { .. }), "{e}");

    let text = std::fs::read_to_string(data("box_barge.4")).unwrap();
    // Drop one heave line.
    let bad: String = text
        .lines()
        .enumerate()
        .filter(|(i, _)| *i != 14)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let p = dir.join("missing_mode.4");
    std::fs::write(&p, bad).unwrap();
    let e = read_wamit_4_with(&p, &WamitOptions::new(10.0)).unwrap_err();
    assert!(e.to_string().contains("mode 3 (heave) missing"), "{e}");
    // Wrong ULEN shows up as a long-wave rotation error.
    let mut o = WamitOptions::new(1.0);
    o.symmetric = true;
    let e = read_wamit_4_with(data("box_barge.4"), &o).unwrap_err();
    assert!(matches!(e, SeaError::LongWaveLimit { .. }), "{e}");
    let e = read_wamit_4_with(data("box_barge.4"), &WamitOptions::new(-1.0)).unwrap_err();
    assert!(e.to_string().contains("ULEN"));
}

#[test]
fn heading_not_covered_without_symmetry() {
    let mut o = WamitOptions::new(10.0);
    o.symmetric = false;
    let r = read_wamit_4_with(data("box_barge.4"), &o).unwrap();
    let e = r.response(0.5, 270f64.to_radians()).unwrap_err();
    assert!(matches!(e, SeaError::HeadingNotCovered { .. }), "{e}");
}

#[test]
fn truncated_and_garbled_files_never_panic() {
    let t = box_text();
    let lines: Vec<&str> = t.lines().collect();
    for n in 0..lines.len() {
        let cut = lines[..n].join("\n");
        let _ = parse(&cut);
        // Cut in the middle of a line, too.
        if let Some(l) = lines.get(n) {
            let half = format!("{cut}\n{}", &l[..l.len() / 2]);
            let _ = parse(&half);
        }
    }
    for junk in [
        "",
        "\n\n",
        "=",
        "format =",
        "a,b,c\n1,2,3",
        "\u{0}\u{1}\u{2}",
        "#\n#\n",
    ] {
        assert!(parse(junk).is_err());
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let p = dir.join("garbage.4");
    std::fs::write(&p, "1 2 3\nx y z a b c d\n").unwrap();
    assert!(read_wamit_4_with(&p, &WamitOptions::new(1.0)).is_err());
    // A truncated NetCDF file.
    let bytes = std::fs::read(data("box_barge.nc")).unwrap();
    for frac in [0.1, 0.5, 0.9] {
        let p = dir.join(format!("cut_{frac}.nc"));
        std::fs::write(&p, &bytes[..(bytes.len() as f64 * frac) as usize]).unwrap();
        assert!(read_capytaine_nc(&p).is_err());
    }
}
