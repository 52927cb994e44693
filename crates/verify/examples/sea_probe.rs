//! Runs the 3-hour sea state (or `GW_DURATION` s of it) with the fluid law given as the first
//! argument (`exact` or `table`) and reports where it stops.
use gw_core::model::FluidLaw;

fn main() {
    let law = std::env::args().nth(1).unwrap_or_else(|| "table".into());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut sc = gw_scenario::scenario::read(&root.join("scenarios/sea_state/hs2.5_tp8_3h.toml"))
        .expect("scenario");
    if let Ok(v) = std::env::var("GW_DURATION") {
        sc.duration = v.parse().expect("GW_DURATION");
    }
    let mut m = sc.compile().expect("model");
    m.opt.fluid_law = if law == "exact" {
        FluidLaw::Exact
    } else {
        FluidLaw::Tabulated
    };
    let t0 = std::time::Instant::now();
    let r = gw_run::Run::new(&m)
        .expect("initial state")
        .finish(&mut gw_run::NoRecorder);
    match r {
        Ok(r) => println!(
            "{law}: done in {:.1} s, steps {}, rhs {}, jacobians {}, fallbacks {}",
            t0.elapsed().as_secs_f64(),
            r.summary["solver_steps"],
            r.summary["solver_rhs_evaluations"],
            r.summary["solver_jacobians"],
            r.summary["solver_fallbacks"]
        ),
        Err(e) => println!("{law}: {e} after {:.1} s", t0.elapsed().as_secs_f64()),
    }
}
