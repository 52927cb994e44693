//! Timing of the 13100 simulation loop with the drives' models switched (diagnostic).
fn main() {
    let sc = gw_scenario::quayside::scenario(&std::env::args().nth(1).unwrap_or("13100".into()))
        .unwrap();
    let full = sc.compile().unwrap();
    let variant = |tls: bool, slew: bool| {
        let mut m = full.clone();
        if !tls {
            m.tls_hyd = None;
        }
        if !slew {
            m.slew_hyd = None;
            m.active[0] = false;
        }
        m.compile().unwrap()
    };
    for (name, m) in [
        ("simple", variant(false, false)),
        ("tls only", variant(true, false)),
        ("slew only", variant(false, true)),
        ("full", variant(true, true)),
    ] {
        let n = (m.opt.duration / m.opt.dt).round() as u64;
        let mut best = f64::MAX;
        let mut stats = Default::default();
        for _ in 0..7 {
            let mut d = gw_core::data::Data::new(&m).unwrap();
            let t0 = std::time::Instant::now();
            for _ in 0..n {
                gw_core::step(&m, &mut d).unwrap();
            }
            best = best.min(t0.elapsed().as_secs_f64());
            stats = d.solver.stats;
        }
        println!(
            "{name:10}: {:.3} s ({:.2} us/step), n {} {:?}",
            best,
            best / n as f64 * 1e6,
            m.n_states,
            stats
        );
    }
}
