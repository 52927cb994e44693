//! Every number of `summary.json` that describes the logged signals is recomputed here from
//! `log.csv` (and the limits in `meta.json`) with straightforward two-pass formulas, and must
//! agree with what the tool wrote: the statistics (mean, standard deviation, extremes,
//! up-crossings, most probable maximum) of every tracked column, the tip error RMS and maximum
//! (norm and walkway axes), joint ranges, power peaks, energy per drive and shares, the
//! accumulator and supply minima, and the time saturated and at the working limits.

mod common;

use common::{columns, BIN};
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

struct Log {
    cols: HashMap<String, Vec<f64>>,
}

impl Log {
    fn read(path: &Path) -> Log {
        Log {
            cols: columns(path),
        }
    }

    fn col(&self, name: &str) -> &[f64] {
        self.cols
            .get(name)
            .unwrap_or_else(|| panic!("log has no column {name}"))
    }
}

fn run(args: &[&str], dir: &Path) -> (Log, Value, Value) {
    let out = Command::new(BIN)
        .args(args)
        .args(["--out", dir.to_str().unwrap(), "--no-plots", "-q"])
        .output()
        .expect("gangway runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = |f: &str| -> Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(f)).unwrap()).unwrap()
    };
    (
        Log::read(&dir.join("log.csv")),
        json("summary.json"),
        json("meta.json"),
    )
}

/// Asserts `got` (rounded to `digits` decimals by the tool) equals `want`.
#[track_caller]
fn close(what: &str, got: &Value, want: f64, digits: i32) {
    let g = got
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: not a number: {got}"));
    let tol = 0.5 * 10f64.powi(-digits) + 1e-9 * want.abs() + 1e-12;
    assert!(
        (g - want).abs() <= tol,
        "{what}: summary {g}, from the log {want}"
    );
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn max(x: &[f64]) -> f64 {
    x.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
}

fn min(x: &[f64]) -> f64 {
    x.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// Up-crossings of the running mean (the definition the summary documents).
fn upcrossings(x: &[f64]) -> u64 {
    let (mut n, mut mean, mut above) = (0u64, 0.0, false);
    for (i, v) in x.iter().enumerate() {
        mean += (v - mean) / (i + 1) as f64;
        let a = *v > mean;
        if a && !above && i > 0 {
            n += 1;
        }
        above = a;
    }
    n
}

fn check(args: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let (log, s, meta) = run(args, tmp.path());
    let dt = meta["log_interval_s"].as_f64().unwrap();
    let locked: Vec<bool> = log.col("FixAmcRef").iter().map(|v| *v == 1.0).collect();
    let after = |name: &str| -> Vec<f64> {
        log.col(name)
            .iter()
            .zip(&locked)
            .filter(|(_, l)| **l)
            .map(|(v, _)| *v)
            .collect()
    };
    // the statistics section: every entry names its column
    let stats = s["statistics"].as_object().expect("statistics");
    assert!(stats.len() >= 16, "{} statistics", stats.len());
    for (key, st) in stats {
        let column = st["column"].as_str().unwrap();
        let x: Vec<f64> = if key.starts_with("tip_error") {
            after(column)
        } else {
            log.col(column).to_vec()
        };
        assert_eq!(st["samples"].as_u64().unwrap(), x.len() as u64, "{key}");
        close(&format!("{key}.mean"), &st["mean"], mean(&x), 6);
        close(&format!("{key}.std"), &st["std"], std(&x), 6);
        close(&format!("{key}.min"), &st["min"], min(&x), 6);
        close(&format!("{key}.max"), &st["max"], max(&x), 6);
        let n = upcrossings(&x);
        assert_eq!(st["upcrossings"].as_u64().unwrap(), n, "{key}.upcrossings");
        if n >= 2 {
            let mpm = mean(&x) + std(&x) * (2.0 * (n as f64).ln()).sqrt();
            close(
                &format!("{key}.most_probable_max"),
                &st["most_probable_max"],
                mpm,
                6,
            );
        } else {
            assert!(st["most_probable_max"].is_null(), "{key}");
        }
    }
    // figures of merit
    let err = after("Tip error norm");
    close("tip_error_rms_m", &s["tip_error_rms_m"], rms(&err), 6);
    close("tip_error_max_m", &s["tip_error_max_m"], max(&err), 6);
    for ax in ["x", "y", "z"] {
        let k = format!("tip_error_rms_walkway_{ax}_m");
        close(
            &k,
            &s[&k],
            rms(&after(&format!("Tip error walkway {ax}"))),
            6,
        );
    }
    close(
        "luffing_angle_min_deg",
        &s["luffing_angle_min_deg"],
        min(log.col("Luff angle")),
        4,
    );
    close(
        "luffing_angle_max_deg",
        &s["luffing_angle_max_deg"],
        max(log.col("Luff angle")),
        4,
    );
    close(
        "telescoping_stroke_min_m",
        &s["telescoping_stroke_min_m"],
        min(log.col("Tls stroke")),
        5,
    );
    close(
        "telescoping_stroke_max_m",
        &s["telescoping_stroke_max_m"],
        max(log.col("Tls stroke")),
        5,
    );
    let abs = |c: &str| log.col(c).iter().map(|v| v.abs()).collect::<Vec<_>>();
    for (k, c) in [
        ("power_peak_total_kw", log.col("Power total").to_vec()),
        ("power_peak_pump_kw", log.col("Power pump").to_vec()),
        (
            "power_peak_accumulator_kw",
            log.col("Power accumulator").to_vec(),
        ),
        ("power_peak_telescoping_kw", abs("Power telescoping")),
        ("power_peak_slewing_kw", abs("Power slewing")),
    ] {
        close(k, &s[k], max(&c).max(0.0), 3);
    }
    // energy per drive: rectangle rule of the positive power drawn, kW·s = kJ
    let pos_sum = |x: &mut dyn Iterator<Item = f64>| x.map(|v| v.max(0.0)).sum::<f64>() * dt;
    let e = [
        pos_sum(
            &mut log
                .col("Power pump")
                .iter()
                .zip(log.col("Power accumulator"))
                .map(|(a, b)| a + b),
        ),
        pos_sum(&mut log.col("Power telescoping").iter().copied()),
        pos_sum(&mut log.col("Power slewing").iter().copied()),
    ];
    let total: f64 = e.iter().sum();
    for (k, (name, v)) in ["luffing", "telescoping", "slewing"]
        .iter()
        .zip(e)
        .enumerate()
    {
        close(
            &format!("energy_{name}_kj"),
            &s[&format!("energy_{name}_kj")],
            v,
            3,
        );
        let share = if total > 0.0 { e[k] / total } else { 0.0 };
        close(
            &format!("energy_share_{name}"),
            &s[&format!("energy_share_{name}")],
            share,
            4,
        );
    }
    close(
        "accumulator_volume_min_l",
        &s["accumulator_volume_min_l"],
        min(log.col("Accumulator fluid volume")),
        3,
    );
    close(
        "accumulator_pressure_min_bar",
        &s["accumulator_pressure_min_bar"],
        min(log.col("Accumulator pressure")),
        3,
    );
    close(
        "supply_pressure_min_bar",
        &s["supply_pressure_min_bar"],
        min(log.col("LF pump press")),
        3,
    );
    let rows_where =
        |c: &str, f: &dyn Fn(f64) -> bool| log.col(c).iter().filter(|v| f(**v)).count() as f64 * dt;
    for (k, c) in [
        ("luffing_setpoint_saturated_s", "Luff sp clipped"),
        ("telescoping_setpoint_saturated_s", "Tele sp clipped"),
        ("slewing_setpoint_saturated_s", "Slew sp clipped"),
    ] {
        close(k, &s[k], rows_where(c, &|v| v != 0.0), 3);
    }
    let lim = |k: &str| {
        let a = meta["limits"][k].as_array().unwrap();
        (a[0].as_f64().unwrap(), a[1].as_f64().unwrap())
    };
    let (lo, hi) = lim("luffing_working_deg");
    // the working limits are stored in degrees; compare the logged degrees with a hair of
    // tolerance for the unit conversion
    let eps = 1e-9;
    close(
        "luffing_at_limit_s",
        &s["luffing_at_limit_s"],
        rows_where("Luff angle", &|v| v <= lo + eps || v >= hi - eps),
        3,
    );
    let (lo, hi) = lim("telescoping_working_m");
    close(
        "telescoping_at_limit_s",
        &s["telescoping_at_limit_s"],
        rows_where("Tls stroke", &|v| v <= lo + eps || v >= hi - eps),
        3,
    );
    let t = log.col("time");
    close("duration_s", &s["duration_s"], t[t.len() - 1], 9);
}

#[test]
fn quayside_13100_summary_follows_from_its_log() {
    check(&["quayside", "13100"]);
}

#[test]
fn sea_state_summary_follows_from_its_log() {
    let sc =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sea_state_hs2.5_tp8_60s.toml");
    check(&["run", sc.to_str().unwrap()]);
}

#[test]
fn telescoping_chm_summary_follows_from_its_log() {
    // 21050 (crane hook mode, 1000 kg on the hoist rope, telescoping at 50 %) moves the
    // telescoping drive: its energy and peak power are not zero
    check(&["quayside", "21050"]);
}

/// The one-screen summary on the terminal shows the numbers of `summary.json` (rounded as
/// printed), the alarm lines count the events, and energy shares appear only with energy.
#[test]
fn terminal_summary_shows_the_summary_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    for amc in ["on", "off"] {
        let dir = tmp.path().join(amc);
        let out = Command::new(BIN)
            .args(["quayside", "13100", "--amc", amc, "--no-plots", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        let s: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        let line = |head: &str| -> Vec<f64> {
            let l = text
                .lines()
                .find(|l| l.trim_start().starts_with(head))
                .unwrap_or_else(|| panic!("no `{head}` line in\n{text}"));
            l.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')' || c == ';')
                .filter_map(|w| w.parse::<f64>().ok())
                .collect()
        };
        let fmt = |v: f64, d: usize| format!("{v:.d$}").parse::<f64>().unwrap();
        let tip = line("tip error");
        let want: Vec<f64> = [
            "tip_error_rms_m",
            "tip_error_max_m",
            "tip_error_rms_walkway_x_m",
            "tip_error_rms_walkway_y_m",
            "tip_error_rms_walkway_z_m",
        ]
        .iter()
        .map(|k| fmt(s[k].as_f64().unwrap(), 4))
        .collect();
        assert_eq!(tip, want, "{text}");
        let luff = line("luffing angle");
        assert_eq!(
            luff[0],
            fmt(s["luffing_angle_min_deg"].as_f64().unwrap(), 2)
        );
        assert_eq!(
            luff[1],
            fmt(s["luffing_angle_max_deg"].as_f64().unwrap(), 2)
        );
        let power = line("peak power");
        assert_eq!(power[0], fmt(s["power_peak_total_kw"].as_f64().unwrap(), 1));
        let e: f64 = ["luffing", "telescoping", "slewing"]
            .iter()
            .map(|d| s[format!("energy_{d}_kj")].as_f64().unwrap())
            .sum();
        let energy = text.lines().find(|l| l.contains("energy")).unwrap();
        if amc == "on" {
            assert!(e > 1000.0);
            assert!(energy.contains('%'), "{energy}");
            assert_eq!(line("energy")[0], fmt(e, 0));
        } else {
            assert!(e < 0.5, "AMC off draws no energy: {e} kJ");
            assert!(!energy.contains('%'), "no shares without energy: {energy}");
        }
        // alarm lines: one per signal and level, with the count of events entering the level
        let events = s["alarm_events"].as_array().unwrap();
        for l in text.lines().filter(|l| l.contains("× from")) {
            let words: Vec<&str> = l.split_whitespace().collect();
            let at = words
                .iter()
                .position(|w| *w == "alarm" || *w == "warning")
                .unwrap();
            let (level, sig) = (words[at], words[at + 1].trim_end_matches(':'));
            let n = events
                .iter()
                .filter(|e| e["level"] == level && e["signal"] == sig)
                .count();
            assert!(l.contains(&format!("{n}× from")), "{l}: {n} events");
        }
    }
}
