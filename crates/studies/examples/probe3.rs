use gw_studies::{eig::C64, linear, plc};
use nalgebra::{DMatrix, DVector};
fn main() {
    let sc = gw_scenario::quayside::scenario("13100").unwrap();
    let m = sc.compile().unwrap();
    let d = gw_core::Data::new(&m).unwrap();
    let d = if std::env::var("NOCOND").is_ok() { d } else { linear::condition(&m, &d).unwrap() };
    let lin = linear::linearise(&m, &d, linear::Brakes::Released);
    let n = lin.a.nrows();
    for &f in &[0.001, 0.01, 0.1, 1.0] {
        let w = std::f64::consts::TAU * f;
        let mut a: DMatrix<C64> = lin.a.map(|x| C64::new(-x, 0.0));
        for i in 0..n { a[(i,i)] += C64::new(0.0, w); }
        let b: DVector<C64> = DVector::from_fn(n, |i, _| C64::new(lin.b[(i, 0)], 0.0));
        let x = a.lu().solve(&b).unwrap();
        println!("f {f}: theta/u * jw = {:.5}, |.| {:.5}", x[0] * C64::new(0.0, w), (x[0] * C64::new(0.0, w)).norm());
    }
    let ctrl = plc::linearise(&m, &d);
    println!("d_m rates {:.4e}", ctrl.d_m.columns(6, 6));
    println!("c_tip {:.4e}", lin.c_tip.columns(0, 8));
    println!("d_tip {:.4e}", lin.d_tip);
    println!("B col0 nonzero: {:?}", (0..n).filter(|&i| lin.b[(i,0)] != 0.0).map(|i| (lin.names[i].clone(), lin.b[(i,0)])).collect::<Vec<_>>());
}
