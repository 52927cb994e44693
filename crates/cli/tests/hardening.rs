//! Issue 13 (hardening) at the command line: the output directory holds the complete previous
//! run, the complete new run or no run, never a mix (also after `kill -9`), stale staging
//! files of dead processes are removed, SIGINT/SIGTERM clean up, a used directory is replaced
//! only with `--force`, the log-size estimate and its limit, and an empty accumulator.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_gangway");

fn gangway(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("runs")
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Every file under `dir` (relative path → bytes); `None` if `dir` does not exist.
fn snapshot(dir: &Path) -> Option<BTreeMap<PathBuf, Vec<u8>>> {
    if !dir.exists() {
        return None;
    }
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                stack.push(e.path());
            } else {
                let rel = e.path().strip_prefix(dir).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(e.path()).unwrap());
            }
        }
    }
    Some(out)
}

/// Names in `parent` that belong to staging (`.NAME.staging-*`, `.NAME.old-*`, locks).
fn staging_entries(parent: &Path, name: &str) -> Vec<String> {
    std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!(".{name}.")))
        .collect()
}

/// A complete run of quayside test `id` with duration `duration` [s]: the three files, the
/// test named in meta.json, one log row per 20 ms and a summary of that duration.
fn is_complete_run(files: &BTreeMap<PathBuf, Vec<u8>>, id: &str, duration: f64) -> bool {
    let names: Vec<_> = files
        .keys()
        .map(|k| k.to_string_lossy().into_owned())
        .collect();
    if names != ["log.csv", "meta.json", "summary.json"] {
        return false;
    }
    let meta: serde_json::Value = serde_json::from_slice(&files[Path::new("meta.json")]).unwrap();
    let summary: serde_json::Value =
        serde_json::from_slice(&files[Path::new("summary.json")]).unwrap();
    let rows = files[Path::new("log.csv")]
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .count()
        - 1;
    meta["scenario"].as_str().unwrap_or("").starts_with(id)
        && summary["duration_s"].as_f64() == Some(duration)
        && rows == (duration / 0.02).round() as usize + 1
}

#[test]
fn after_kill_9_the_directory_holds_the_previous_run_or_none_and_the_next_run_cleans_up() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let o = gangway(&["quayside", "13100", "--out", p(&out), "--no-plots", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let mut previous = snapshot(&out).unwrap();
    assert!(is_complete_run(&previous, "13100", 41.0));
    let mut interrupted = 0;
    // the last kill surely hits a run in progress (21050 runs for seconds)
    for delay_ms in [2500u64, 30, 1500, 150, 800, 400] {
        let mut child = Command::new(BIN)
            .args([
                "quayside",
                "21050",
                "--out",
                p(&out),
                "--no-plots",
                "-q",
                "--force",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        child.kill().unwrap(); // SIGKILL: no handler runs
        let status = child.wait().unwrap();
        if !staging_entries(t.path(), "out").is_empty() {
            interrupted += 1;
        }
        match snapshot(&out) {
            // killed between the two renames of the swap
            None => previous = BTreeMap::new(),
            Some(now) if now == previous => {}
            Some(now) => {
                assert!(
                    is_complete_run(&now, "21050", 320.0),
                    "after kill at {delay_ms} ms ({status:?}) the directory holds a mix: {:?}",
                    now.keys().collect::<Vec<_>>()
                );
                previous = now;
            }
        }
    }
    assert!(interrupted > 0, "no kill hit a running run");
    assert!(
        !staging_entries(t.path(), "out").is_empty(),
        "the last kill left staging files"
    );
    // the next run removes the stale staging directories and lock files
    let o = gangway(&[
        "quayside",
        "13100",
        "--out",
        p(&out),
        "--no-plots",
        "--force",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("staging file(s) of interrupted runs"),
        "{}",
        text(&o)
    );
    assert_eq!(staging_entries(t.path(), "out"), Vec::<String>::new());
    assert!(is_complete_run(&snapshot(&out).unwrap(), "13100", 41.0));
}

#[cfg(unix)]
#[test]
fn sigterm_and_sigint_remove_the_staging_directory_and_keep_the_previous_run() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("run");
    let o = gangway(&["quayside", "13100", "--out", p(&out), "--no-plots", "-q"]);
    assert!(o.status.success(), "{}", text(&o));
    let before = snapshot(&out).unwrap();
    for (sig, code) in [("TERM", 143), ("INT", 130)] {
        let child = Command::new(BIN)
            .args([
                "quayside",
                "21050",
                "--out",
                p(&out),
                "--no-plots",
                "-q",
                "--force",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // wait until it is running (its staging directory exists), then signal it
        let mut waited = 0;
        while staging_entries(t.path(), "run").is_empty() && waited < 200 {
            std::thread::sleep(Duration::from_millis(20));
            waited += 1;
        }
        std::thread::sleep(Duration::from_millis(300));
        let st = Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(st.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "SIG{sig}: {}", text(&o));
        assert_eq!(
            staging_entries(t.path(), "run"),
            Vec::<String>::new(),
            "SIG{sig}"
        );
        assert!(
            snapshot(&out).unwrap() == before,
            "SIG{sig}: the previous run changed"
        );
    }
}

#[test]
fn a_used_output_directory_is_refused_without_force_and_replaced_whole_with_it() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("o");
    let run = |extra: &[&str]| {
        let mut a = vec!["quayside", "13100", "--out", p(&out), "--no-plots", "-q"];
        a.extend_from_slice(extra);
        gangway(&a)
    };
    assert!(run(&[]).status.success());
    let csv_run = snapshot(&out).unwrap();
    let o = run(&["--format", "parquet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("already holds a run; pass --force"),
        "{}",
        text(&o)
    );
    assert!(
        snapshot(&out).unwrap() == csv_run,
        "a refused run changed the directory"
    );
    // --force: the parquet run replaces the csv run as a whole (no log.csv is left)
    let o = run(&["--format", "parquet", "--force"]);
    assert!(o.status.success(), "{}", text(&o));
    let names: Vec<_> = snapshot(&out).unwrap().into_keys().collect();
    assert_eq!(
        names,
        [
            PathBuf::from("log.parquet"),
            "meta.json".into(),
            "summary.json".into()
        ]
    );
    // a directory with files no run writes is never touched, not even with --force
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&["--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("notes.txt"), "{}", text(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(out.join("log.parquet").exists());
    assert_eq!(staging_entries(t.path(), "o"), Vec::<String>::new());
}

#[test]
fn the_default_output_folder_is_replaced_whole_by_a_rerun_without_force() {
    let t = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec!["quayside", "13100", "--no-plots", "-q"];
        a.extend_from_slice(extra);
        Command::new(BIN)
            .args(&a)
            .current_dir(t.path())
            .output()
            .expect("runs")
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", text(&o));
    let out = t.path().join("out").join("13100");
    assert!(out.join("log.csv").exists());
    // the rerun in another format needs no --force and leaves no log.csv behind
    let o = run(&["--format", "parquet"]);
    assert!(o.status.success(), "{}", text(&o));
    let names: Vec<_> = snapshot(&out).unwrap().into_keys().collect();
    assert_eq!(
        names,
        [
            PathBuf::from("log.parquet"),
            "meta.json".into(),
            "summary.json".into()
        ]
    );
    // a foreign file still protects the folder
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("notes.txt"), "{}", text(&o));
    assert_eq!(
        staging_entries(&t.path().join("out"), "13100"),
        Vec::<String>::new()
    );
}

#[test]
fn a_log_estimated_above_the_limit_is_refused_unless_allowed() {
    let t = tempfile::tempdir().unwrap();
    let sc = t.path().join("long.toml");
    // one week at a 10 µs step, logged every step
    std::fs::write(
        &sc,
        "[scenario]\nname = \"long\"\nduration = 604800\n[simulation]\nstep = 1e-5\n[output]\nlog_interval = 1e-5\n[controller]\nscan_time = 1e-3\n",
    )
    .unwrap();
    let out = t.path().join("o");
    let o = gangway(&["run", p(&sc), "--out", p(&out), "-q"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    // independent estimate: rows = duration / interval + 1, columns from a real log's header,
    // 18 bytes per value
    let rows = 604_800u64 * 100_000 + 1;
    let q = t.path().join("q");
    assert!(
        gangway(&["quayside", "13100", "--out", p(&q), "--no-plots", "-q"])
            .status
            .success()
    );
    let log = std::fs::read_to_string(q.join("log.csv")).unwrap();
    let cols = log.lines().next().unwrap().split(',').count() as u64;
    let gb = (rows * cols * 18) as f64 / 1e9;
    let msg = text(&o);
    assert!(
        msg.contains(&format!("{rows} rows of {cols} values, about {gb:.3} GB")),
        "{msg}"
    );
    assert!(msg.contains("--allow-large-output"), "{msg}");
    assert!(!out.exists(), "nothing is written");
    // the estimate of 18 bytes per value bounds the real log from above, within 25 %
    let rows_q = log.lines().count() as u64 - 1;
    let real = log.len() as f64 - log.lines().next().unwrap().len() as f64;
    let est = (rows_q * cols * 18) as f64;
    assert!(
        est >= real && est <= 1.25 * real,
        "estimate {est} vs {real} bytes"
    );
}

#[test]
fn an_empty_accumulator_stops_delivering_and_says_when_it_emptied() {
    // 13100 with a 1 cm³ accumulator bank: it empties within seconds
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/quayside_13100.toml"),
    )
    .unwrap()
        + "\n[overrides]\n\"hydraulics.luffing.elements[accumulator].volume_each\" = { value = 1, unit = \"cm3\" }\n";
    let d = gw_scenario::doc::Doc::parse(&text, "small.toml", Path::new(".")).unwrap();
    let model = gw_scenario::scenario::from_doc(&d)
        .unwrap()
        .compile()
        .unwrap();
    let reg = gw_core::signals::Registry::new(&model);
    let id = |k: &str| reg.lookup(k).unwrap_or_else(|e| panic!("{k}: {e}"));
    let (empty, volume, discharge) = (
        id("hyd.luffing.accumulator.empty"),
        id("hyd.luffing.accumulator.fluid_volume"),
        id("hyd.luffing.accumulator.discharge"),
    );
    // the poppet band of a 2 cm³ bank is its minimum, 1 cm³; empty below 1 % of it
    let band = gw_core::hydraulics::accumulator::POPPET_BAND_MIN;
    let mut first_empty: Option<f64> = None;
    let mut first_zero: Option<f64> = None;
    let mut min_volume = f64::INFINITY;
    let mut max_discharge_empty = f64::NEG_INFINITY;
    let mut obs = gw_run::Observer(|d: &gw_core::Data, o: &gw_core::signals::Outputs| {
        let t = d.time;
        let v = reg.read(&model, d, o, volume);
        let q = reg.read(&model, d, o, discharge);
        min_volume = min_volume.min(v);
        if v < gw_core::hydraulics::accumulator::EMPTY_FRACTION * band {
            first_zero.get_or_insert(t);
            // 0.2 s after it emptied, an empty bank delivers (practically) nothing
            if t >= first_zero.unwrap() + 0.2 {
                max_discharge_empty = max_discharge_empty.max(q);
            }
        }
        if reg.read(&model, d, o, empty) == 1.0 {
            first_empty.get_or_insert(t);
        }
    });
    gw_run::run(&model, &mut obs).unwrap();
    // it never holds less than nothing, it empties, and while empty it delivers nothing
    assert!(min_volume >= 0.0, "fluid volume went to {min_volume} m³");
    let te = first_empty.expect("the bank empties");
    assert_eq!(
        Some(te),
        first_zero,
        "the signal says when the fluid ran out"
    );
    assert!(te > 0.0 && te < 41.0);
    assert!(
        max_discharge_empty <= 1e-9,
        "an empty bank delivered {max_discharge_empty} m³/s"
    );
}
