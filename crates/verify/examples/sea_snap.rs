//! Writes the state of the 3-hour sea state `scenarios/sea_state/hs2.5_tp8_3h.toml` at a given
//! time, with a given fluid law, as `gw_core::snapshot` bytes: the fixture of
//! `tests/newton_robustness.rs`. Usage: `sea_snap <exact|table> <t_save in s> <file>`; prints
//! the solver's fallback counts so far.
use gw_core::model::FluidLaw;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() != 4 {
        eprintln!("usage: sea_snap <exact|table> <t_save in s> <file>");
        std::process::exit(2);
    }
    let t_save: f64 = a[2].parse().expect("t_save: a number of seconds");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = gw_scenario::scenario::read(&root.join("scenarios/sea_state/hs2.5_tp8_3h.toml"))
        .expect("scenario");
    let mut m = sc.compile().expect("model");
    m.opt.fluid_law = if a[1] == "exact" {
        FluidLaw::Exact
    } else {
        FluidLaw::Tabulated
    };
    let mut run = gw_run::Run::new(&m).expect("initial state");
    run.advance_to(t_save, &mut gw_run::NoRecorder)
        .expect("advance");
    std::fs::write(&a[3], gw_core::snapshot::to_bytes(&m, run.data())).expect("write");
    let s = run.data().solver.stats;
    println!(
        "saved at {t_save} s; fallbacks {}, of which to 32 sub-steps {}",
        s.fallbacks, s.deep_fallbacks
    );
}
