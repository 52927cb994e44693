//! Accuracy guards of the speed work (issue 14): the tabulated fluid law (`FluidLaw::Tabulated`,
//! `docs/integration.md` §Speed) against the default exact law (the 1 ms BDF2 results of the
//! previous release) on quayside test 13100, the 6-DOF offshore run and 30 minutes of the sea
//! state: tip position within 1 mm, every pressure within 0.5 bar, tip-error rms and maximum
//! within 1 %, peak powers within 1 %, least accumulator volume within 0.1 l.

use gw_core::model::FluidLaw;
use gw_core::Model;

fn guard(name: &str, m: Model) {
    assert_eq!(m.opt.fluid_law, FluidLaw::Exact, "the default");
    let mut table = m.clone();
    table.opt.fluid_law = FluidLaw::Tabulated;
    let new = gw_verify::logged(&table);
    let old = gw_verify::logged(&m);
    let d = gw_verify::diff(&new, &old);
    eprintln!("{name}: {d:?}");
    assert!(d.tip < 1e-3, "{name}: tip {} m", d.tip);
    assert!(
        d.pressure.0 < 0.5e5,
        "{name}: {} {} Pa",
        d.pressure.1,
        d.pressure.0
    );
    assert!(
        d.tip_error_rel < 0.01,
        "{name}: tip error {}",
        d.tip_error_rel
    );
    assert!(d.power_rel < 0.01, "{name}: peak power {}", d.power_rel);
    assert!(
        d.acc_volume_l <= 0.1,
        "{name}: accumulator {} l",
        d.acc_volume_l
    );
    // the guard can fail: the two runs differ at all
    assert!(
        d.pressure.0 > 0.0,
        "{name}: the laws gave identical pressures"
    );
}

fn scenario(rel: &str) -> gw_scenario::Scenario {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    gw_scenario::scenario::read(&root.join(rel)).expect("scenario")
}

#[test]
fn quayside_13100_within_the_guards() {
    guard("13100", gw_verify::quayside_model("13100", |_| {}));
}

#[test]
fn offshore_6dof_within_the_guards() {
    guard(
        "offshore_6dof",
        scenario("scenarios/offshore_6dof.toml").compile().unwrap(),
    );
}

/// Fails today: the tabulated law's valve T-port pressure differs by 0.85 bar (guard 0.5 bar)
/// over these 30 minutes, everything else within the guards (docs/integration.md §"Issue 14"):
/// the reason the table stays opt-in. Run with `--ignored` after a change to the table.
#[test]
#[ignore = "known: the tabulated law exceeds the 0.5 bar pressure guard (valve_t 0.85 bar)"]
fn sea_state_30_min_within_the_guards() {
    let mut sc = scenario("scenarios/sea_state/hs2.5_tp8_3h.toml");
    sc.duration = 1800.0;
    guard("sea state 30 min", sc.compile().unwrap());
}

/// The comparison itself: a log against itself differs by nothing, against a copy with a known
/// shift of the tip and of a pressure by exactly that shift.
#[test]
fn log_diff_measures_what_it_says() {
    let mut sc = gw_scenario::quayside::scenario("13100").unwrap();
    sc.duration = 1.0;
    let m = sc.compile().unwrap();
    let a = gw_verify::logged(&m);
    let d0 = gw_verify::diff(&a, &a);
    assert_eq!((d0.tip, d0.pressure.0, d0.power_rel), (0.0, 0.0, 0.0));
    let mut b = gw_verify::logged(&m);
    let tz = b.keys.iter().position(|k| k == "tip_z").unwrap();
    let p = b.units.iter().position(|u| *u == "Pa").unwrap();
    for r in &mut b.rows {
        r[tz] += 2e-3;
        r[p] -= 0.7e5;
    }
    let d = gw_verify::diff(&a, &b);
    assert!((d.tip - 2e-3).abs() < 1e-9, "{}", d.tip);
    assert!((d.pressure.0 - 0.7e5).abs() < 1e-6);
    assert_eq!(d.pressure.1, b.keys[p]);
}
