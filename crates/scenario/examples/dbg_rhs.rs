fn main() {
    let sc = gw_scenario::quayside::scenario("13100").unwrap();
    let mut m = sc.compile().unwrap();
    m.opt.settle_time = 0.0;
    let mut d = gw_core::data::Data::new(&m).unwrap();
    d.eval_aux(&m, false);
    for i in 0..m.n_states {
        println!("{i:3} {:45} x={:12.5e} dx={:12.5e}", m.state_name(i), d.x[i], d.derivative()[i]);
    }
}
