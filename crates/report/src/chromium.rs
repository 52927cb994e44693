//! Headless Chromium for the tests that render HTML reports (run, campaign and study
//! reports): where the browser is, and one call with the flags every such test uses.
//! Not used by the reports themselves, which are plain files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The Chromium binary: `$CHROMIUM`, else `/usr/bin/chromium`; `None` when it does not exist
/// (the tests then skip with a message).
pub fn find() -> Option<PathBuf> {
    let p = std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    p.exists().then_some(p)
}

/// Runs `chrome` headless on `url` with the profile directory `profile` and the `extra`
/// arguments (e.g. `--dump-dom`, `--screenshot=FILE`), without sandbox, GPU, network
/// services or first-run pages, logging to stderr; returns its output.
pub fn headless(
    chrome: &Path,
    profile: &Path,
    extra: &[&str],
    url: &str,
) -> std::io::Result<Output> {
    Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--disable-dev-shm-usage",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
}

/// What in `html` would make a page load something from outside itself (a script, style,
/// image or link to a file or the network): the offending patterns found, empty for a
/// self-contained page. The SVG namespace declaration `xmlns="http://www.w3.org/2000/svg"`
/// is a name, not a reference, and is ignored.
pub fn outside_references(html: &str) -> Vec<&'static str> {
    let text = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    [
        "<script src",
        "<link ",
        "http://",
        "https://",
        "<img ",
        "url(",
        "src=\"http",
        "href=\"http",
        "src=\"file",
    ]
    .into_iter()
    .filter(|bad| text.contains(bad))
    .collect()
}
