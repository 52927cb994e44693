//! A run's state saved at t = 20 s of quayside test 13100 (`--snapshot-at 20 --snapshot-file`),
//! restored by `gangway resume` in a new process and run on, gives the log rows and the summary
//! of the uninterrupted run, byte for byte; a damaged or foreign state file is refused.

mod common;

use common::{gangway, ok, p};
use std::path::Path;

#[test]
fn snapshot_at_20_s_resumed_in_a_new_process_is_bit_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let (full, first, resumed) = (
        tmp.path().join("full"),
        tmp.path().join("first"),
        tmp.path().join("resumed"),
    );
    let state = tmp.path().join("state.bin");
    ok(&["quayside", "13100", "--out", p(&full), "--no-plots", "-q"]);
    ok(&[
        "quayside",
        "13100",
        "--out",
        p(&first),
        "--no-plots",
        "-q",
        "--snapshot-at",
        "20",
        "--snapshot-file",
        p(&state),
    ]);
    // saving does not disturb the run that saved
    let full_log = std::fs::read_to_string(full.join("log.csv")).unwrap();
    assert_eq!(
        full_log,
        std::fs::read_to_string(first.join("log.csv")).unwrap()
    );
    // a new process continues from the file
    ok(&[
        "resume",
        p(&state),
        "--out",
        p(&resumed),
        "--no-plots",
        "-q",
    ]);
    let res_log = std::fs::read_to_string(resumed.join("log.csv")).unwrap();
    let mut full_lines = full_log.lines();
    let mut res_lines = res_log.lines();
    assert_eq!(full_lines.next(), res_lines.next(), "same header");
    let tail: Vec<&str> = full_lines
        .filter(|l| l.split(',').next().unwrap().parse::<f64>().unwrap() > 20.0)
        .collect();
    let res: Vec<&str> = res_lines.collect();
    assert_eq!(res.len(), tail.len(), "rows after 20 s");
    assert!(res.len() > 1000);
    for (k, (a, b)) in tail.iter().zip(&res).enumerate() {
        assert_eq!(a, b, "row {k} after the snapshot differs");
    }
    // the summary of the resumed run is that of the whole run (wall time aside)
    let json = |d: &Path| -> serde_json::Map<String, serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (json(&full), json(&resumed));
    for (k, v) in &a {
        if k != "wall_time_s" && k != "realtime_factor" {
            assert_eq!(Some(v), b.get(k), "summary key {k}");
        }
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(resumed.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["resumed_from"]["time_s"].as_f64(), Some(20.0));
    // refusals: a truncated file and a file that is not a state
    let bytes = std::fs::read(&state).unwrap();
    let cut = tmp.path().join("cut.bin");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    for bad in [cut.as_path(), full.join("summary.json").as_path()] {
        let o = gangway(&["resume", p(bad), "--out", p(&tmp.path().join("x")), "-q"]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(p(bad)), "error names the file: {e}");
        assert!(!tmp.path().join("x").exists(), "nothing written");
    }
}
