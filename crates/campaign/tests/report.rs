//! The campaign report: figures as PNG and SVG beside a self-contained `report.html` that
//! renders in headless Chromium without script errors (skipped with a message when
//! `/usr/bin/chromium` or `$CHROMIUM` is absent).

mod common;

use std::path::{Path, PathBuf};

use common::{campaign, row};
use gw_campaign::{assemble, engine, expand, RunRow};

fn chromium() -> Option<PathBuf> {
    gw_report::chromium::find()
}

fn headless(chrome: &Path, profile: &Path, extra: &[&str], url: &str) -> std::process::Output {
    gw_report::chromium::headless(chrome, profile, extra, url).expect("chromium runs")
}

/// Two weeks of 3-hourly records, Hs rising and falling, directions turning.
fn series() -> String {
    let mut s = String::from("time,hs [m],tp [s],direction [deg]\n");
    for i in 0..112 {
        let t = 788_918_400.0 + i as f64 * 10_800.0 + 28.0 * 86_400.0; // from 1995-01-29
        let hs = 1.0 + 1.5 * (1.0 + (i as f64 / 9.0).sin());
        let tp = 6.0 + 2.0 * hs;
        s += &format!(
            "{},{hs:.2},{tp:.1},{}\n",
            gw_campaign::time::format_iso(t),
            (200 + 7 * i) % 360
        );
    }
    s
}

const CAMPAIGN: &str = "[campaign]\nname = \"report\"\ndescription = \"hand-made results for the report test\"\n\
[sea]\nkind = \"forecast\"\nfile = \"s.csv\"\ndirection_sectors = 8\n[sea.bins]\nhs = { value = 0.5, unit = \"m\" }\ntp = { value = 1, unit = \"s\" }\n\
[operation]\nduration = { value = 30, unit = \"s\" }\nseeds = 3\n\
[operation.heading]\nstrategy = \"best\"\ncandidates = { value = [150, 165, 180], unit = \"deg\" }\n\
[criteria]\ntip_error_max = { value = 0.3, unit = \"m\" }\ntip_acceleration = \"table10\"\n\
[answers]\nhs_threshold = { value = 2.5, unit = \"m\" }\n";

#[test]
fn report_renders_offline_without_script_errors() {
    let s = series();
    let (dir, c) = campaign(&[("c.toml", CAMPAIGN), ("s.csv", &s)]);
    let c = c.unwrap();
    // hand-made results: the tip error grows with Hs and with the seed, less at 180°
    let rows: Vec<RunRow> = expand(&c)
        .iter()
        .map(|sp| {
            let e = 0.07
                * sp.sea.hs_m
                * (1.0 + 0.1 * sp.seed_id as f64)
                * if sp.heading_id == 2 { 0.9 } else { 1.0 };
            row(
                sp,
                &[
                    ("window.tip_error_max_m", e),
                    ("window.tip_acceleration_utilisation", 0.3 * sp.sea.hs_m),
                ],
            )
        })
        .collect();
    let a = assemble(&c, &rows).unwrap();
    let out = dir.path().join("out");
    let files = engine::write_outputs(&c, &out, &a).unwrap();
    for stem in [
        "operability_map",
        "limiting_map",
        "months",
        "windows",
        "persistence",
        "heading_rose",
    ] {
        for ext in ["png", "svg"] {
            let p = out.join("figures").join(format!("{stem}.{ext}"));
            assert!(
                files.contains(&p) && std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }
    assert!(out.join("go_no_go.csv").exists() && out.join("results.parquet").exists());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let bad = gw_report::chromium::outside_references(&html);
    assert!(
        bad.is_empty(),
        "the report refers to outside resources: {bad:?}"
    );
    for want in [
        "Answers",
        "Operability over Hs",
        "Go / no-go",
        "run-table",
        "Per month",
        "Persistence",
        "tip_error_max",
        "Inputs and versions",
    ] {
        assert!(html.contains(want), "the report lacks {want:?}");
    }
    // GW_CAMPAIGN_KEEP=/some/dir keeps the figures and the page to look at
    if let Some(keep) = std::env::var_os("GW_CAMPAIGN_KEEP") {
        for f in &files {
            let _ = std::fs::copy(f, PathBuf::from(&keep).join(f.file_name().unwrap()));
        }
    }
    let Some(chrome) = chromium() else {
        eprintln!("SKIPPED: chromium not found (/usr/bin/chromium or $CHROMIUM)");
        return;
    };
    let profile = dir.path().join("profile");
    let url = format!("file://{}", out.join("report.html").display());
    let dom = headless(
        &chrome,
        &profile,
        &["--virtual-time-budget=3000", "--dump-dom"],
        &url,
    );
    assert!(
        dom.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    let text = String::from_utf8_lossy(&dom.stdout);
    assert!(
        !text.contains("data-js-error="),
        "JavaScript error in the report"
    );
    assert!(
        text.contains("data-report-ready=\"1\""),
        "the report's script did not run"
    );
    let log = String::from_utf8_lossy(&dom.stderr);
    for line in log.lines().filter(|l| l.contains("CONSOLE")) {
        assert!(
            !line.contains("Uncaught") && !line.to_lowercase().contains("error"),
            "console: {line}"
        );
    }
    let shot = std::env::var_os("GW_CAMPAIGN_KEEP")
        .map(PathBuf::from)
        .unwrap_or_else(|| dir.path().to_path_buf())
        .join("campaign_report.png");
    let arg = format!("--screenshot={}", shot.display());
    let s = headless(
        &chrome,
        &profile,
        &[&arg, "--window-size=1440,2400", "--hide-scrollbars"],
        &url,
    );
    assert!(s.status.success());
    assert!(
        std::fs::metadata(&shot)
            .map(|m| m.len() > 10_000)
            .unwrap_or(false),
        "no screenshot"
    );
}
