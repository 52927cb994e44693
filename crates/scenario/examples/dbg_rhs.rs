//! Timing of the 13100 simulation loop with the drives' models switched (diagnostic):
//! `dbg_rhs [test id] [variant: all|simple|full] [duration s]`.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let id = args.get(1).cloned().unwrap_or("13100".into());
    let which = args.get(2).cloned().unwrap_or("all".into());
    let mut sc = gw_scenario::quayside::scenario(&id).unwrap();
    if let Some(t) = args.get(3) {
        sc.duration = t.parse().unwrap();
    }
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
    let all = [
        ("simple", variant(false, false)),
        ("tls only", variant(true, false)),
        ("slew only", variant(false, true)),
        ("full", variant(true, true)),
    ];
    for (name, m) in all.iter().filter(|(n, _)| which == "all" || *n == which) {
        let n = (m.opt.duration / m.opt.dt).round() as u64;
        let mut best = f64::MAX;
        let mut stats = Default::default();
        let reps = if which == "all" { 7 } else { 1 };
        for _ in 0..reps {
            let mut d = gw_core::data::Data::new(m).unwrap();
            let t0 = std::time::Instant::now();
            for _ in 0..n {
                gw_core::step(m, &mut d).unwrap();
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
