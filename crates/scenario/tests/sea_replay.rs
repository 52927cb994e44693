//! Tests of the motion replay reader (`gw_scenario::replay`).

use gw_core::motion::{Excitation, MotionTable};
use gw_scenario::replay::{
    parse_replay, read_replay, ColumnSpec, Columns, Quantity, ReplayError, ReplayOptions,
};

fn motion(t: f64) -> ([f64; 6], [f64; 6]) {
    let mut p = [0.0; 6];
    let mut v = [0.0; 6];
    for k in 0..6 {
        let w = 2.0 * std::f64::consts::PI / (6.0 + k as f64);
        let a = if k < 3 { 0.5 + 0.3 * k as f64 } else { 0.03 };
        p[k] = a * (w * t + 0.4 * k as f64).sin();
        v[k] = a * w * (w * t + 0.4 * k as f64).cos();
    }
    (p, v)
}

/// A log.csv-like file: our header format, extra columns, App. B units (deg), 11 significant
/// figures, every 0.02 s.
fn log_csv(with_speeds: bool, rows: usize) -> String {
    let mut s = String::from(
        "time [s],Gangway mode [-],Tls length [m],Luff angle [deg],Surge [m],Sway [m],Heave [m],Roll [deg],Pitch [deg],Heading [deg],Heading offset [deg]",
    );
    if with_speeds {
        s.push_str(",Surge speed [m/s],Sway speed [m/s],Heave speed [m/s],Roll speed [deg/s],Pitch speed [deg/s],Heading speed [deg/s]");
    }
    s.push_str(",TLS err [m]\n");
    for i in 0..rows {
        let t = i as f64 * 0.02;
        let (p, v) = motion(t);
        let d = 180.0 / std::f64::consts::PI;
        s.push_str(&format!("{t:.11e},1,7.5,2.0"));
        for (k, x) in p.iter().enumerate() {
            let f = if k < 3 { 1.0 } else { d };
            s.push_str(&format!(",{:.11e}", x * f));
        }
        s.push_str(",0");
        if with_speeds {
            for (k, x) in v.iter().enumerate() {
                let f = if k < 3 { 1.0 } else { d };
                s.push_str(&format!(",{:.11e}", x * f));
            }
        }
        s.push_str(",0.001\n");
    }
    s
}

fn table(e: &Excitation) -> &MotionTable {
    match e {
        Excitation::Table(t) => t,
        _ => panic!("not a table"),
    }
}

#[test]
fn round_trip_of_a_log_csv_file() {
    let dir = std::env::temp_dir().join(format!("gw-replay-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("log.csv");
    std::fs::write(&path, log_csv(true, 2001)).unwrap();
    let e = read_replay(&path, &ReplayOptions::default()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let tab = table(&e);
    assert_eq!(tab.eta.len(), 2001);
    assert!((tab.dt - 0.02).abs() < 1e-12);
    assert_eq!(tab.t0, 0.0);
    for i in (0..2001).step_by(13) {
        let (p, v) = motion(i as f64 * 0.02);
        for k in 0..6 {
            let tol = 1e-9 * (1.0 + p[k].abs());
            assert!((tab.eta[i][k] - p[k]).abs() < tol, "pos {i} {k}");
            let tol = 1e-9 * (1.0 + v[k].abs());
            assert!((tab.eta_d[i][k] - v[k]).abs() < tol, "vel {i} {k}");
        }
    }
    // Between samples (Hermite of the table) the motion is that of the record.
    let t = 13.337;
    let q = e.eval(t);
    let (p, v) = motion(t);
    for k in 0..6 {
        assert!(
            (q.eta[k] - p[k]).abs() < 1e-6 * (1.0 + p[k].abs()),
            "pos {k}"
        );
        assert!(
            (q.eta_d[k] - v[k]).abs() < 1e-5 * (1.0 + v[k].abs()),
            "vel {k}"
        );
    }
}

#[test]
fn missing_speeds_are_derived_and_resampling_works() {
    let text = log_csv(false, 1501);
    let opts = ReplayOptions {
        dt: Some(0.01),
        ..ReplayOptions::default()
    };
    let e = parse_replay(&text, "mem.csv", &opts).unwrap();
    let tab = table(&e);
    assert_eq!(tab.dt, 0.01);
    assert_eq!(tab.eta.len(), 3001);
    // Interior: spline derivative within 1e-4 relative of the analytic rate.
    for i in (100..2900).step_by(7) {
        let t = i as f64 * 0.01;
        let (p, v) = motion(t);
        for k in 0..6 {
            let amp = if k < 3 { 0.5 + 0.3 * k as f64 } else { 0.03 };
            let w = 2.0 * std::f64::consts::PI / (6.0 + k as f64);
            assert!((tab.eta[i][k] - p[k]).abs() < 1e-6 * amp, "pos {i} {k}");
            assert!(
                (tab.eta_d[i][k] - v[k]).abs() < 1e-4 * amp * w,
                "vel {i} {k}"
            );
        }
    }
}

#[test]
fn plain_table_with_a_column_map() {
    let mut text = String::from("# recorded on a test rig\nT_ms, z_mm ,phi_rad,unused\n");
    for i in 0..101 {
        let t = i as f64 * 0.1;
        text.push_str(&format!(
            "{},{},{},x\n",
            t * 1000.0,
            1000.0 * (0.5 * t).sin(),
            0.01 * t
        ));
    }
    let map = vec![
        ColumnSpec {
            header: "t_ms".into(),
            quantity: Quantity::Time,
            unit: "ms".into(),
        },
        ColumnSpec {
            header: "z_mm".into(),
            quantity: Quantity::Position(2),
            unit: "mm".into(),
        },
        ColumnSpec {
            header: "phi_rad".into(),
            quantity: Quantity::Position(3),
            unit: "rad".into(),
        },
    ];
    let opts = ReplayOptions {
        columns: Columns::Map(map),
        ..ReplayOptions::default()
    };
    let e = parse_replay(&text, "rig.csv", &opts).unwrap();
    let tab = table(&e);
    assert_eq!(tab.eta.len(), 101);
    assert!((tab.eta[50][2] - (2.5f64).sin()).abs() < 1e-9);
    assert!(
        (tab.eta_d[50][3] - 0.01).abs() < 1e-9,
        "linear roll: exact rate"
    );
    assert_eq!(tab.eta[50][0], 0.0, "unmapped DOFs are zero");
}

#[test]
fn relative_time_in_ms_is_accepted() {
    let text = log_csv(false, 11)
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                l.replacen("time [s]", "Relative time [ms]", 1)
            } else {
                let (t, rest) = l.split_once(',').unwrap();
                format!("{},{rest}", t.parse::<f64>().unwrap() * 1000.0)
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let e = parse_replay(&text, "ms.csv", &ReplayOptions::default()).unwrap();
    assert!((table(&e).dt - 0.02).abs() < 1e-12);
}

fn refuse(text: &str) -> ReplayError {
    parse_replay(text, "bad.csv", &ReplayOptions::default()).unwrap_err()
}

fn with_row(line: usize, f: impl Fn(&str) -> String) -> String {
    log_csv(false, 10)
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { f(l) } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

fn set_cell(l: &str, col: usize, v: &str) -> String {
    let mut c: Vec<String> = l.split(',').map(String::from).collect();
    c[col] = v.into();
    c.join(",")
}

#[test]
fn refuses_repeated_and_decreasing_time() {
    let t_prev = log_csv(false, 10)
        .lines()
        .nth(4)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string();
    let e = refuse(&with_row(6, |l| set_cell(l, 0, &t_prev)));
    let s = e.to_string();
    assert!(matches!(e, ReplayError::Time { line: 6, .. }), "{s}");
    assert!(
        s.contains("bad.csv") && s.contains("repeated") && s.contains("time [s]"),
        "{s}"
    );
    let e = refuse(&with_row(6, |l| set_cell(l, 0, "0.01")));
    let s = e.to_string();
    assert!(matches!(e, ReplayError::Time { line: 6, .. }), "{s}");
    assert!(s.contains("before the previous row"), "{s}");
}

#[test]
fn refuses_gaps() {
    let opts = ReplayOptions {
        max_gap: 0.05,
        ..ReplayOptions::default()
    };
    let text = with_row(8, |l| set_cell(l, 0, "0.3"));
    let e = parse_replay(&text, "gap.csv", &opts).unwrap_err();
    let s = e.to_string();
    assert!(matches!(e, ReplayError::Time { line: 8, .. }), "{s}");
    assert!(s.contains("gap.csv") && s.contains("max_gap"), "{s}");
}

#[test]
fn refuses_nan_missing_and_unparseable_values() {
    for (v, what) in [
        ("NaN", "NaN"),
        ("", "empty"),
        ("1.2.3", "garbage"),
        ("inf", "inf"),
    ] {
        let e = refuse(&with_row(5, |l| set_cell(l, 6, v)));
        let s = e.to_string();
        assert!(
            matches!(&e, ReplayError::Value { line: 5, column, .. } if column == "Heave [m]"),
            "{what}: {s}"
        );
        assert!(s.contains("bad.csv") && s.contains("line 5"), "{s}");
    }
    // A short row: the missing cells are reported.
    let e = refuse(&with_row(3, |l| {
        l.split(',').take(5).collect::<Vec<_>>().join(",")
    }));
    assert!(
        matches!(&e, ReplayError::Value { line: 3, column, .. } if column == "Sway [m]"),
        "{e}"
    );
}

#[test]
fn refuses_unknown_units_and_missing_columns() {
    let e = refuse(&with_row(1, |l| l.replacen("Roll [deg]", "Roll [grad]", 1)));
    let s = e.to_string();
    assert!(
        matches!(&e, ReplayError::Column { line: 1, column, .. } if column == "Roll [grad]"),
        "{s}"
    );
    assert!(
        s.contains("unknown unit `grad`") && s.contains("rad or deg"),
        "{s}"
    );
    // A translation in degrees is the wrong kind.
    let e = refuse(&with_row(1, |l| l.replacen("Heave [m]", "Heave [deg]", 1)));
    assert!(e.to_string().contains("m, cm or mm"), "{e}");
    let e = refuse(&with_row(1, |l| l.replacen("Pitch [deg]", "Trim [deg]", 1)));
    assert!(e.to_string().contains("Pitch [deg]"), "{e}");
    let e = refuse(&with_row(1, |l| l.replacen("time [s]", "clock [s]", 1)));
    assert!(e.to_string().contains("time [s]"), "{e}");
    let e = refuse(&with_row(1, |l| l.replacen("Sway [m]", "Sway", 1)));
    assert!(e.to_string().contains("no unit"), "{e}");
    // Column map: unknown unit and a header that is not in the file.
    let opts = |unit: &str, header: &str| ReplayOptions {
        columns: Columns::Map(vec![
            ColumnSpec {
                header: "time [s]".into(),
                quantity: Quantity::Time,
                unit: "s".into(),
            },
            ColumnSpec {
                header: header.into(),
                quantity: Quantity::Rate(4),
                unit: unit.into(),
            },
        ]),
        ..ReplayOptions::default()
    };
    let text = log_csv(false, 5);
    let e = parse_replay(&text, "m.csv", &opts("knots", "Pitch [deg]")).unwrap_err();
    assert!(e.to_string().contains("unknown unit `knots`"), "{e}");
    let e = parse_replay(&text, "m.csv", &opts("deg/s", "Pitch rate")).unwrap_err();
    assert!(e.to_string().contains("missing from the header"), "{e}");
}

#[test]
fn refuses_too_few_rows_and_bad_options() {
    let e = refuse(&log_csv(false, 1));
    assert!(e.to_string().contains("at least two"), "{e}");
    let e = refuse("");
    assert!(e.to_string().contains("empty file"), "{e}");
    let e = parse_replay(
        &log_csv(false, 5),
        "o.csv",
        &ReplayOptions {
            dt: Some(-1.0),
            ..ReplayOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
    let e = read_replay("/nonexistent/log.csv", &ReplayOptions::default()).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/log.csv"), "{e}");
}
