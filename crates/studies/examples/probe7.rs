use gw_studies::*;
fn main() {
    let id = std::env::args().nth(1).unwrap_or("13100".into());
    let src = point::Source::Quayside(id);
    let sc = src.scenario().unwrap();
    let op = point::operating_point(&sc, &src.label(), None).unwrap();
    let t0 = std::time::Instant::now();
    let ms = linstudy::modes_study(&op, linear::Brakes::AsIs, true).unwrap();
    eprintln!("modes {:?}", t0.elapsed());
    for c in &ms.checks { println!("{c:?}"); }
    report::write_modes(std::path::Path::new("/tmp/gw_studies_out/modes"), &ms).unwrap();
    let freqs = linstudy::log_grid(0.01, 5.0, 40);
    let spec = sweep::SweepSpec::new(3, 0.5f64.to_radians(), vec![0.05, 0.1, 0.2, 0.5, 1.0]);
    let t0 = std::time::Instant::now();
    let bs = linstudy::bode_study(&op, &freqs, Some((spec, 2))).unwrap();
    eprintln!("bode {:?}", t0.elapsed());
    let sw = bs.sweep.as_ref().unwrap();
    println!("gain err {:?}\nphase err {:?}", sw.gain_error_db, sw.phase_error_deg);
    for l in &bs.loops { println!("{} {:?}", l.name, l.margins); }
    report::write_bode(std::path::Path::new("/tmp/gw_studies_out/bode"), &bs).unwrap();
}
