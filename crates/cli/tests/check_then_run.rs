//! Property: when `gangway scenario check` accepts a scenario, running it does not panic
//! (it succeeds or reports a simulation error). Scenarios are the example scenarios of
//! `tests/corpus/` mutated token by token and byte by byte (gw-sea's `tests/fuzz/mutate.rs`),
//! with the run shortened to at most 0.3 s (and the settling to at most 0.2 s) so that many
//! can be run. Cases: `GW_FUZZ_CASES` (default 64); the inputs tried and the accepted (and so
//! run) ones are printed.

#[path = "../../sea/tests/fuzz/mutate.rs"]
mod mutate;
use mutate::*;

use proptest::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

fn corpus_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// `text` with `scenario.duration` and `simulation.settle_time` set short (appended keys
/// would be duplicates, so the lines are replaced or inserted after `[scenario]`).
fn shorten(text: &str, duration: f64, settle: f64) -> String {
    let mut out = String::new();
    let mut in_sim = false;
    let mut has_sim = false;
    for l in text.lines() {
        let t = l.trim_start();
        if t.starts_with('[') {
            in_sim = t.starts_with("[simulation]");
            has_sim |= in_sim;
        }
        if t.starts_with("duration") {
            out += &format!("duration = {duration}\n");
        } else if in_sim && t.starts_with("settle_time") {
            out += &format!("settle_time = {settle}\n");
        } else {
            out += l;
            out.push('\n');
        }
    }
    if !has_sim {
        out += &format!("[simulation]\nsettle_time = {settle}\n");
    }
    out
}

fn scenarios() -> impl Strategy<Value = String> {
    let base = prop_oneof![
        mutated_text("quayside_13100.toml"),
        mutated_text("offshore_6dof.toml"),
        mutated_text("skydrol_large_accumulator.toml"),
        mutated_text("telescoping_chm_21050.toml"),
        mutated_text("sea_state_hs2.5_tp8_60s.toml"),
    ];
    (base, 0.02f64..0.3, 0.0f64..0.2).prop_map(|(t, d, s)| shorten(&t, d, s))
}

#[test]
fn accepted_by_scenario_check_implies_run_does_not_panic() {
    let accepted = AtomicU64::new(0);
    run("check then run", scenarios(), |text| {
        // what `gangway scenario check` does
        let Ok(d) = gw_scenario::doc::Doc::parse(&text, "fuzz.toml", &corpus_dir()) else {
            return;
        };
        let Ok(sc) = gw_scenario::scenario::from_doc(&d) else {
            return;
        };
        let Ok(model) = sc.compile() else {
            return;
        };
        accepted.fetch_add(1, Ordering::Relaxed);
        let r = std::panic::catch_unwind(|| {
            let _ = gw_run::run(&model, &mut gw_run::NoRecorder);
        });
        assert!(
            r.is_ok(),
            "accepted by check, then the run panicked:\n{text}"
        );
    });
    eprintln!(
        "check then run: {} accepted and run",
        accepted.load(Ordering::Relaxed)
    );
}
