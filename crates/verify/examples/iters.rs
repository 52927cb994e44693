fn main() {
    let rtol: f64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let ascale: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let mut m = gw_verify::quayside_model("13100", |_| {});
    m.opt.newton.rtol = rtol;
    for a in m.atol.iter_mut() {
        *a *= ascale;
    }
    let t = std::time::Instant::now();
    let d = gw_verify::run(&m, 20, |_, _| {});
    println!(
        "rtol {rtol} atol x{ascale}: {:?} wall {:?} theta {:.9}",
        d.solver.stats,
        t.elapsed(),
        d.x[0]
    );
}
