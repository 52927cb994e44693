//! Shared helpers of the studies' tests: study files in a temporary directory, and the
//! headless-Chromium check of a report page.

#![allow(dead_code)] // each test binary uses a part

use std::path::{Path, PathBuf};

/// The repository's `scenarios/` directory.
pub fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Writes `text` as `name` into `dir` and returns its path.
pub fn file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Asserts that two directories hold the same files with the same bytes (naming the first
/// that differs).
pub fn same_files(a: &Path, b: &Path, what: &str) {
    let (x, y) = (files(a), files(b));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&x), names(&y), "{what}");
    for (p, q) in x.iter().zip(&y) {
        assert!(p.1 == q.1, "{what}: {} differs", p.0);
    }
}

/// Every file of `dir` (name, bytes), sorted.
pub fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn chromium() -> Option<PathBuf> {
    gw_report::chromium::find()
}

fn headless(chrome: &Path, profile: &Path, extra: &[String], url: &str) -> std::process::Output {
    let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
    gw_report::chromium::headless(chrome, profile, &extra, url).expect("chromium runs")
}

/// Renders `dir/report.html` in headless Chromium: the page loads nothing from outside (no
/// `src=`/`href=` to a file or the network), its script runs without errors, and its
/// screenshot is not blank. Skipped with a message when Chromium is absent (CI installs it).
/// `GW_STUDIES_KEEP=<dir>` keeps the screenshot as `<dir>/<name>.png`.
pub fn renders(dir: &Path, name: &str) {
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let bad = gw_report::chromium::outside_references(&html);
    assert!(
        bad.is_empty(),
        "{name}: the page is not self-contained ({bad:?})"
    );
    let Some(chrome) = chromium() else {
        eprintln!("SKIPPED: chromium not found (/usr/bin/chromium or $CHROMIUM); install it with `apt-get install -y chromium`");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let url = format!(
        "file://{}",
        dir.join("report.html").canonicalize().unwrap().display()
    );
    let dom = headless(
        &chrome,
        &tmp.path().join("p1"),
        &["--virtual-time-budget=3000".into(), "--dump-dom".into()],
        &url,
    );
    assert!(
        dom.status.success(),
        "{name}: chromium failed: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    let text = String::from_utf8_lossy(&dom.stdout);
    assert!(
        !text.contains("data-js-error="),
        "{name}: JavaScript error in the page"
    );
    assert!(
        text.contains("data-ready=\"1\""),
        "{name}: the page's script did not run"
    );
    assert!(text.contains("<svg"), "{name}: no figure in the page");
    let shot = tmp.path().join("shot.png");
    let out = headless(
        &chrome,
        &tmp.path().join("p2"),
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1400,2000".into(),
        ],
        &url,
    );
    assert!(out.status.success(), "{name}: screenshot failed");
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    let px = &buf[..info.buffer_size()];
    let ch = info.color_type.samples();
    let n = px.len() / ch;
    let dark = px
        .chunks(ch)
        .filter(|p| p.iter().take(3).any(|&c| c < 200))
        .count();
    let share = dark as f64 / n as f64;
    assert!(
        share > 0.01,
        "{name}: the screenshot is blank ({:.3} % drawn)",
        100.0 * share
    );
    if let Some(keep) = std::env::var_os("GW_STUDIES_KEEP") {
        let keep = PathBuf::from(keep);
        std::fs::create_dir_all(&keep).unwrap();
        std::fs::copy(&shot, keep.join(format!("{name}.png"))).unwrap();
    }
}
