use gw_studies::{closed, eig, linear, modes};
fn main() {
    let id = std::env::args().nth(1).unwrap_or("13100".into());
    let br = match std::env::args().nth(2).as_deref() { Some("r") => linear::Brakes::Released, Some("a") => linear::Brakes::Applied, _ => linear::Brakes::AsIs };
    let sc = gw_scenario::quayside::scenario(&id).unwrap();
    let m = sc.compile().unwrap();
    let d = gw_core::Data::new(&m).unwrap();
    let t0 = std::time::Instant::now();
    let lin = linear::linearise(&m, &d, br);
    let e = eig::eigen(&lin.a);
    let ms = modes::continuous(&e, &lin.names);
    eprintln!("n = {}, {:?}", m.n_states, t0.elapsed());
    for md in &ms {
        println!("{:10.4} Hz  fd {:9.4}  zeta {:8.4}  re {:12.4e}  {}", md.f_n_hz, md.f_d_hz, md.damping, md.re, md.label());
    }
    let fmax = lin.f0.iter().enumerate().map(|(i,v)| (v.abs()/m.atol[i], i)).fold((0.0,0), |a,b| if b.0>a.0 {b} else {a});
    println!("oil {:?}", closed::oil_column(&m, &d));
    println!("rope rigid {:.4} Hz", closed::rope_rigid_drum(&m, &d.x));
    println!("rope brake {:?}", closed::rope_chain(&m, &d, true));
    println!("rope motor {:?}", closed::rope_chain(&m, &d, false));
    println!("pendulum {:?}", closed::pendulum(&m));
    println!("max |f0|/atol = {:.3e} at {}", fmax.0, lin.names[fmax.1]);
}
#[allow(dead_code)]
fn _x() {}
