use gw_studies::{eig, linear, margins, modes, plc, sampled, sweep};
fn main() {
    let id = std::env::args().nth(1).unwrap_or("13100".into());
    let amp: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(0.5);
    let sc = gw_scenario::quayside::scenario(&id).unwrap();
    let m = sc.compile().unwrap();
    let d = gw_core::Data::new(&m).unwrap();
    let d = if std::env::var("NOCOND").is_ok() { d } else { linear::condition(&m, &d).unwrap() };
    let t0 = std::time::Instant::now();
    let lin = if std::env::var("REST").is_ok() { linear::linearise(&m, &d, linear::Brakes::Released) } else { linear::linearise_moving(&m, &d, linear::Brakes::Released).unwrap() };
    let ctrl = plc::linearise(&m, &d);
    println!("ctrl d_y {:.4e}\nctrl d_m {:.4e}\n c {:.4e}", ctrl.d_y, ctrl.d_m.columns(0,6), ctrl.c);
    let lp = sampled::SampledLoop::new(&m, &lin, ctrl);
    let e = eig::eigen(&lp.closed_map());
    let ms = modes::sampled(&e, &lp.names, lp.period);
    for md in &ms { if md.f_n_hz > 0.0 || md.re > -50.0 { println!("{:9.4} Hz zeta {:8.4} re {:10.3e} {}", md.f_n_hz, md.damping, md.re, md.label()); } }
    for ax in 0..3 {
        let mg = margins::margins(&|f| lp.loop_transfer(ax, f), 0.5 / lp.period);
        println!("axis {ax}: {mg:?}");
    }
    let freqs = vec![0.05, 0.1, 0.2, 0.5, 1.0];
    for &f in &freqs { let h = lp.tip_response(3, f); println!("lin {f:5} Hz: z {:.5e} |{:.5}| {:7.2} deg ; x {:.3e}", h[2], h[2].norm(), h[2].arg().to_degrees(), h[0].norm()); }
    eprintln!("linear: {:?}", t0.elapsed());
    let spec = sweep::SweepSpec::new(3, amp.to_radians(), freqs.clone());
    let t1 = std::time::Instant::now();
    let pts = sweep::sweep(&m, &spec).unwrap();
    for p in &pts { let h = p.h(2); let hl = lp.tip_response(3, p.f_hz)[2]; println!("nl  {:7.4} Hz: |{:.5}| {:7.2} deg   ratio {:6.2} dB {:6.2} deg  ({} s)", p.f_hz, h.norm(), h.arg().to_degrees(), 20.0*(h.norm()/hl.norm()).log10(), (h/hl).arg().to_degrees(), p.duration_s); }
    eprintln!("sweep: {:?}", t1.elapsed());
}
