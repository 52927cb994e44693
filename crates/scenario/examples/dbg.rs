fn main() {
    let mut sc = gw_scenario::quayside::scenario("13100").unwrap();
    sc.settle_time = 0.0;
    let m = sc.compile().unwrap();
    let d = gw_core::Data::new(&m).unwrap();
    let mut hyd = m.luffing.scratch();
    let mut mech = Default::default();
    let mut dx = vec![0.0; m.n_states];
    let aux = gw_core::sim::rhs(
        &m,
        &Default::default(),
        0.0,
        &d.x,
        &mut dx,
        &mut hyd,
        &mut mech,
        true,
    );
    println!("{aux:?}");
    for i in 0..m.n_states {
        println!(
            "{:3} {:40} x={:+.6e} dx={:+.6e}",
            i,
            m.state_name(i),
            d.x[i],
            dx[i]
        );
    }
    for (i, n) in m.luffing.nodes.iter().enumerate() {
        println!(
            "node {} p={:.3} bar vol={:.4} l mdot={:.4e}",
            n.name,
            hyd.p[i] / 1e5,
            hyd.vol[i] * 1e3,
            hyd.mdot_net[i]
        );
    }
    for (i, e) in m.luffing.elements.iter().enumerate() {
        println!("elem {} q={:.4e} l/min", e.name(), hyd.elem[i].q * 6e4);
    }
}
