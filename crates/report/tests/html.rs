//! The HTML report: rendered in headless Chromium, it must run its script without errors.
//! Skipped (with a message) when `/usr/bin/chromium` (or `$CHROMIUM`) is absent.

mod common;

use std::path::{Path, PathBuf};

use common::{write_run, Spec};

fn chromium() -> Option<PathBuf> {
    gw_report::chromium::find()
}

fn headless(chrome: &Path, profile: &Path, extra: &[&str], url: &str) -> std::process::Output {
    gw_report::chromium::headless(chrome, profile, extra, url).expect("chromium runs")
}

#[test]
fn report_is_self_contained_and_its_script_runs_without_errors() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let spec = Spec {
        chm: true,
        slew_amp: 3.0,
        stop_at: Some(15.0),
        ..Spec::default()
    };
    write_run(&run, &spec);
    let out = gw_report::render_run(&run, &[gw_report::Format::Png]).unwrap();
    let html = std::fs::read_to_string(&out.report).unwrap();
    // Self-contained: no external scripts, styles or images.
    let bad = gw_report::chromium::outside_references(&html);
    assert!(
        bad.is_empty(),
        "report refers to outside resources: {bad:?}"
    );
    for want in [
        "<svg",
        "anim-data",
        "Alarms and responses",
        "luffing alarm",
        "stop",
        "synthetic CHM",
    ] {
        assert!(html.contains(want), "report lacks {want:?}");
    }
    let Some(chrome) = chromium() else {
        eprintln!("SKIPPED: chromium not found (/usr/bin/chromium or $CHROMIUM); install it with `apt-get install -y chromium`");
        return;
    };
    let profile = dir.path().join("profile");
    let url = format!("file://{}", out.report.display());
    let dom = headless(
        &chrome,
        &profile,
        &["--virtual-time-budget=5000", "--dump-dom"],
        &url,
    );
    let dom_text = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    assert!(
        !dom_text.contains("data-js-error="),
        "JavaScript error in the report: {}",
        dom_text
            .split("data-js-error=")
            .nth(1)
            .map(|s| &s[..s.len().min(300)])
            .unwrap_or("")
    );
    assert!(
        dom_text.contains("data-anim-ready=\"1\""),
        "the animation did not start"
    );
    // A screenshot to look at: GW_REPORT_KEEP=/some/dir keeps it.
    if let Some(keep) = std::env::var_os("GW_REPORT_KEEP") {
        let shot = PathBuf::from(keep).join("report.png");
        let arg = format!("--screenshot={}", shot.display());
        headless(
            &chrome,
            &profile,
            &[&arg, "--window-size=1440,2400", "--hide-scrollbars"],
            &format!("{url}#animation"),
        );
        let _ = std::fs::copy(
            &out.report,
            PathBuf::from(std::env::var_os("GW_REPORT_KEEP").unwrap()).join("report.html"),
        );
    }
}
