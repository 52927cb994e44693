//! Fuzzing the scenario, parameter-file and motion-record readers with proptest: the corpus
//! files in `tests/corpus/` (the example scenarios, the built-in parameter file, an MRU
//! record) mutated byte by byte and token by token (gw-sea's `tests/fuzz/mutate.rs`). The
//! property: reading (and compiling, as `gangway scenario check` does) never panics; it
//! returns a model or an error. Cases per target: `GW_FUZZ_CASES` (default 64); the number of
//! inputs tried is printed.

#[path = "../../sea/tests/fuzz/mutate.rs"]
mod mutate;
use mutate::*;

use gw_scenario::doc::Doc;
use gw_scenario::replay::{parse_replay, ColumnSpec, Columns, Quantity, ReplayOptions};
use proptest::prelude::*;
use std::path::Path;

fn corpus_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// What `gangway scenario check` does with a scenario text.
fn check_scenario(text: &str) {
    if let Ok(d) = Doc::parse(text, "fuzz.toml", &corpus_dir()) {
        if let Ok(sc) = gw_scenario::scenario::from_doc(&d) {
            let _ = sc.compile();
        }
    }
}

fn scenarios() -> impl Strategy<Value = String> {
    prop_oneof![
        mutated_text("quayside_13100.toml"),
        mutated_text("offshore_6dof.toml"),
        mutated_text("skydrol_large_accumulator.toml"),
        mutated_text("telescoping_chm_21050.toml"),
        mutated_text("sea_state_hs2.5_tp8_60s.toml"),
    ]
}

#[test]
fn fuzz_scenario_reader() {
    run("scenario", scenarios(), |t| check_scenario(&t));
}

#[test]
fn fuzz_parameter_reader() {
    run("parameter file", mutated_text("kenz_eh16_26.toml"), |t| {
        if let Ok(d) = Doc::parse(&t, "fuzz.toml", &corpus_dir()) {
            if gw_scenario::params::gangway(&d).is_ok() {
                let _ = d.check_unused();
            }
        }
    });
}

#[test]
fn fuzz_motion_record_reader() {
    let map = ReplayOptions {
        columns: Columns::Map(vec![
            ColumnSpec {
                header: "time [s]".into(),
                quantity: Quantity::Time,
                unit: "s".into(),
            },
            ColumnSpec {
                header: "Heave [m]".into(),
                quantity: Quantity::Position(2),
                unit: "m".into(),
            },
            ColumnSpec {
                header: "Heave speed [m/s]".into(),
                quantity: Quantity::Rate(2),
                unit: "m/s".into(),
            },
        ]),
        dt: Some(0.05),
        max_gap: 1.0,
    };
    run("motion record", mutated_text("motion.csv"), |t| {
        let _ = parse_replay(&t, "fuzz.csv", &ReplayOptions::default());
        let _ = parse_replay(&t, "fuzz.csv", &map);
    });
}
