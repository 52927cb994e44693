// open-loop plant: nonlinear external sinusoidal luffing command vs linear sampled response
use gw_studies::{eig::C64, linear, plc, sampled};
fn main() {
    let amp: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(0.05);
    let sc = gw_scenario::quayside::scenario("13100").unwrap();
    let mut m = sc.compile().unwrap();
    m.plc.amc_enabled = false;
    let d0 = gw_core::Data::new(&m).unwrap();
    let d0 = linear::condition(&m, &d0).unwrap();
    let lin = if std::env::var("REST").is_ok() { linear::linearise(&m, &d0, linear::Brakes::AsIs) } else { linear::linearise_moving(&m, &d0, linear::Brakes::AsIs).unwrap() };
    let ctrl = plc::linearise(&m, &d0);
    let lp = sampled::SampledLoop::new(&m, &lin, ctrl);
    let cap = m.luffing().node_state[m.roles.cap].unwrap();
    for &f in &[0.05f64, 0.1, 0.2, 0.5, 1.0, 2.0] {
        let dt = m.opt.dt;
        let scan = m.plc.scan_steps as u64;
        // whole scans per... use a window of whole periods in steps
        let steps = (1.0 / (f * dt)).round() as u64;
        let fr = 1.0 / (steps as f64 * dt);
        let mut d = d0.clone();
        let t0 = d.time;
        let n_warm = ((3.0 / fr).max(4.0) / dt) as u64;
        let n_win = steps * ((4.0 * fr).ceil() as u64).max(2);
        let (mut th, mut pc, mut ts) = (Vec::new(), Vec::new(), Vec::new());
        let mut k = 0u64;
        while k < n_warm + n_win {
            if d.step % scan == 0 {
                let t = d.time - t0;
                d.ext.set_points = Some(gw_core::control::SetPoints { luff: amp * (std::f64::consts::TAU * fr * t).sin(), ..d.applied });
            }
            gw_core::step(&m, &mut d).unwrap();
            k += 1;
            if k > n_warm { th.push(d.x[0]); pc.push(d.x[cap]); ts.push(d.time - t0); }
        }
        let fund = |x: &[f64]| { let s: C64 = x.iter().zip(&ts).map(|(&v, &t)| C64::from_polar(v, -std::f64::consts::TAU * fr * t)).sum(); s * (2.0 / x.len() as f64) };
        // the command sin(wt) has fundamental -i (for A sin: complex amp -iA)
        let u = C64::new(0.0, -amp);
        let hn = fund(&th) / u;
        let hp = fund(&pc) / u;
        let r = lp.plant_response(0, fr);
        println!("f {fr:.3}: theta nl {:.5} lin {:.5} ratio {:6.2} dB {:6.2} deg | cap nl {:.3e} lin {:.3e} ratio {:6.2} dB {:6.2} deg", hn.norm(), r[0].norm(), 20.0*(hn.norm()/r[0].norm()).log10(), (hn/r[0]).arg().to_degrees(), hp.norm(), r[cap].norm(), 20.0*(hp.norm()/r[cap].norm()).log10(), (hp/r[cap]).arg().to_degrees());
    }
}
