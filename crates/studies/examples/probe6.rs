use gw_studies::{eig, linear, modes, ringing};
fn main() {
    let id = std::env::args().nth(1).unwrap_or("13100".into());
    let sc = gw_scenario::quayside::scenario(&id).unwrap();
    let m = sc.compile().unwrap();
    let d = gw_core::Data::new(&m).unwrap();
    let lin = linear::linearise(&m, &d, linear::Brakes::AsIs);
    let ms = modes::continuous(&eig::eigen(&lin.a), &lin.names);
    for t in ringing::standard_tests(&m, &d) {
        let t0 = std::time::Instant::now();
        let r = ringing::run(&m, &d, &t).unwrap();
        println!("{}: {:?}", t.name, t0.elapsed());
        for c in r.components.iter().take(8) { println!("   {:8.4} Hz zeta {:7.4} amp {:.3e}", c.f_hz, c.damping, c.amplitude); }
    }
    for md in ms.iter().filter(|m| m.f_n_hz > 0.0) { println!("lin {:8.4} Hz fd {:8.4} zeta {:.4} {}", md.f_n_hz, md.f_d_hz, md.damping, md.label()); }
}
