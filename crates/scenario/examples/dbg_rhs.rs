fn main() {
    let sc = gw_scenario::quayside::scenario(&std::env::args().nth(1).unwrap_or("13100".into()))
        .unwrap();
    let full = sc.compile().unwrap();
    let mut simple = full.clone();
    simple.tls_hyd = None;
    simple.slew_hyd = None;
    simple.active[0] = false;
    let simple = simple.compile().unwrap();
    for (name, m) in [("simple", &simple), ("full", &full)] {
        let n = (m.opt.duration / m.opt.dt).round() as u64;
        let mut best = f64::MAX;
        for _ in 0..3 {
            let mut d = gw_core::data::Data::new(m).unwrap();
            let t0 = std::time::Instant::now();
            for _ in 0..n {
                gw_core::step(m, &mut d).unwrap();
            }
            best = best.min(t0.elapsed().as_secs_f64());
            if best == t0.elapsed().as_secs_f64() {}
            println!(
                "{name}: n_states {} rhs {} jac {} iters {}",
                m.n_states,
                d.solver.stats.rhs_evals,
                d.solver.stats.jacobians,
                d.solver.stats.newton_iters
            );
        }
        println!(
            "{name}: {:.3} s for {} steps ({:.2} us/step)",
            best,
            n,
            best / n as f64 * 1e6
        );
    }
}
