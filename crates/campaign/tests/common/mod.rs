//! Shared helpers of the gw-campaign tests: campaign files in a temporary directory, hand-made
//! rows.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gw_campaign::{Campaign, RunRow, RunSpec};

/// Writes `files` (name, text) into `dir` and returns the path of the first.
pub fn write_files(dir: &Path, files: &[(&str, &str)]) -> PathBuf {
    for (n, t) in files {
        std::fs::write(dir.join(n), t).unwrap();
    }
    dir.join(files[0].0)
}

/// Loads a campaign from text (with its data files) in a fresh temporary directory.
pub fn campaign(
    files: &[(&str, &str)],
) -> (
    tempfile::TempDir,
    Result<Campaign, gw_campaign::CampaignError>,
) {
    let dir = tempfile::tempdir().unwrap();
    let p = write_files(dir.path(), files);
    let c = Campaign::load(&p);
    (dir, c)
}

/// A hand-made row of `spec` with the given window metrics.
pub fn row(spec: &RunSpec, metrics: &[(&str, f64)]) -> RunRow {
    let mut values = BTreeMap::new();
    for (k, v) in metrics {
        values.insert(k.to_string(), Some(*v));
    }
    RunRow {
        run_id: spec.run_id,
        key: spec.key.clone(),
        ok: true,
        message: String::new(),
        values,
        text: BTreeMap::new(),
    }
}

/// A tiny scatter diagram (Hs 1, 2, 3 m; Tp 7, 8, 9 s; 50/30/20 occurrences).
pub const TINY_SCATTER: &str =
    "# three classes\nhs [m],tp [s],occurrences\n1.0,7,50\n2.0,8,30\n3.0,9,20\n";
