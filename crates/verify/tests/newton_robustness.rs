//! Newton robustness at a cavitation event (issue 14, docs/integration.md §"Newton
//! robustness"): in the 3-hour sea state `scenarios/sea_state/hs2.5_tp8_3h.toml` with the
//! tabulated fluid law, the luffing cylinder's rod side and the meter-out compensator's outlet
//! node `comp_out` (0.5 l behind a closed check valve) are drawn down to 20-70 kPa absolute at
//! t ≈ 8406.36 s while the compensator, regulating, feeds `comp_out` from 89 bar. There the
//! mixture's bulk modulus rises steeply with the pressure (entrained air), and with the
//! backward-Euler fallback's four sub-steps the step failed ("state became NaN or infinite"):
//! the collapsing gas fraction folds the implicit equation (docs/integration.md). The second
//! fallback level, 32 sub-steps, passes it.
//!
//! The fixture `data/sea_state_3h_table_t8406.3.state` is the state at t = 8406.3 s
//! (`gw_core::snapshot` bytes, 30 kB) written by
//! `cargo run --release -p gw-verify --example sea_snap -- table 8406.3 <file>`. Its model
//! fingerprint is replaced by the current model's (a change of the model elsewhere need not
//! invalidate it); what keeps the fixture meaningful is the test's check that the step at
//! 8406.359 s still needs the 32 sub-steps (regenerate the fixture if it does not).

use gw_core::model::{FluidLaw, Model};
use gw_core::Data;

/// The fixture's time [s].
const T_SNAPSHOT: f64 = 8406.3;
/// Where the run is taken to, past the former failure at 8406.359 s [s].
const T_END: f64 = 8406.6;

fn model() -> Model {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = gw_scenario::scenario::read(&root.join("scenarios/sea_state/hs2.5_tp8_3h.toml"))
        .expect("scenario");
    let mut m = sc.compile().expect("model");
    m.opt.fluid_law = FluidLaw::Tabulated;
    m
}

fn state(m: &Model) -> Data {
    let mut bytes = include_bytes!("data/sea_state_3h_table_t8406.3.state").to_vec();
    // layout (gw_core::snapshot): 8 bytes magic, 8 bytes fingerprint, the data
    bytes[8..16].copy_from_slice(&gw_core::snapshot::fingerprint(m).to_le_bytes());
    let d = gw_core::snapshot::from_bytes(m, &bytes).expect("fixture decodes");
    assert!(
        (d.time - T_SNAPSHOT).abs() < 0.5 * m.opt.dt,
        "fixture at {} s",
        d.time
    );
    d
}

/// Steps `d` to `t_end` as `gw_run::Run::advance` does after a restore.
fn step_to(m: &Model, d: &mut Data, t_end: f64) -> gw_core::Result<()> {
    while d.time < t_end - 0.5 * m.opt.dt {
        gw_core::step_begin(m, d);
        gw_core::step_end(m, d)?;
    }
    Ok(())
}

#[test]
fn the_32_sub_steps_carry_the_run_across_the_cavitation_event() {
    let m = model();
    let mut d = state(&m);
    let before = d.solver.stats;
    // the four backward-Euler sub-steps of the former fallback fail at t = 8406.359 s: only
    // the 32 sub-steps of the second level get the run across
    step_to(&m, &mut d, T_END).expect("steps across t = 8406.36 s");
    assert!(d.solver.stats.fallbacks > before.fallbacks);
    assert!(d.solver.stats.deep_fallbacks > before.deep_fallbacks);
    // the node's pressure stays physical: finite and above absolute vacuum
    let k = (0..m.n_states)
        .find(|i| m.state_name(*i).contains("node comp_out"))
        .expect("comp_out state");
    let p = d.x[k];
    assert!(
        p.is_finite() && p > -gw_core::fluid::P_ATM,
        "comp_out at {p} Pa"
    );
}

/// A bang-bang external controller (luffing set point ±100 % by the sign of the angle error,
/// switching at every crossing of the target) slams the luffing valve open and shut; the
/// meter-out side cavitates at the reversals. Before the 32 sub-steps this failed at
/// t = 1.142 s (`comp_out` NaN); now the run goes on to its end, and the angle ends in a limit
/// cycle about the target: it crosses the target again and again in the second half of the
/// run and stays within the 3° it started from.
#[test]
fn a_bang_bang_external_controller_does_not_break_the_iteration() {
    let m = gw_verify::quayside_model("13100", |sc| sc.duration = 12.0);
    let mut d = Data::new(&m).expect("settled");
    let target = 3f64.to_radians();
    let scans = (m.opt.duration / m.scan_time()).floor() as usize;
    let (mut crossings, mut worst, mut above) = (0, 0.0f64, false);
    for k in 0..scans {
        let s = gw_core::step::sensors(&m, &mut d);
        let sp = if target > s.luff { 1.0 } else { -1.0 };
        if s.t > 0.5 * m.opt.duration {
            worst = worst.max((s.luff - target).abs());
            if (s.luff > target) != above {
                crossings += 1;
            }
        }
        above = s.luff > target;
        if let Err(e) = gw_core::step_scan(
            &m,
            &mut d,
            Some(gw_core::control::SetPoints {
                luff: sp,
                tls: 0.0,
                slew: 0.0,
            }),
        ) {
            panic!("scan {k}: {e}");
        }
    }
    eprintln!(
        "bang-bang: {crossings} crossings of the target in the second half, worst error {:.3}°, {} fallbacks",
        worst.to_degrees(),
        d.solver.stats.fallbacks
    );
    assert!(
        crossings >= 4,
        "{crossings} crossings: no limit cycle about the target"
    );
    assert!(
        worst < target,
        "error {:.3}° in the second half, not below the 3° it started from",
        worst.to_degrees()
    );
    assert!(
        d.solver.stats.fallbacks > 0,
        "the reversals need the fallback"
    );
}
