use gw_studies::linear;
fn main() {
    let sc = gw_scenario::quayside::scenario("13100").unwrap();
    let mut m = sc.compile().unwrap();
    m.plc.amc_enabled = false;
    let d0 = gw_core::Data::new(&m).unwrap();
    for cond in [false, true] {
    let mut d = if cond { linear::condition(&m, &d0).unwrap() } else { d0.clone() };
    d.eval_aux(&m, false);
    let c = m.luffing();
    let ns = |name: &str| c.node_state[c.node_index(name).unwrap()].unwrap();
    let (vp, cap, vt) = (ns("valve_p"), ns("cap"), ns("valve_t"));
    let sp = c.elem_state[m.roles.valve];
    println!("cond {cond}: valve_p-cap {:.3} bar, cap-valve_t {:.3} bar, cap {:.2} bar spool {:.3e}", (d.x[vp]-d.x[cap])/1e5, (d.x[cap]-d.x[vt])/1e5, d.x[cap]/1e5, d.x[sp]);
    let h = d.hydraulics();
    let ci = c.node_index("cap").unwrap();
    let (vol, beta) = (h.vol[ci], h.beta[ci]);
    let inp = linear::plant_inputs(&m, &d, linear::Brakes::AsIs);
    let f = |x: &[f64]| { let mut o = vec![0.0; x.len()]; let mut hy = m.scratch(); let mut me = gw_core::mechanics::MechWork::default(); gw_core::plant::rhs(&m, &inp, d.time, x, &mut o, &mut hy, &mut me, false); o[cap] };
    for hh in [1e-5, 1e-3, 1e-2] {
        let mut xp = d.x.clone(); xp[sp] += hh; let mut xm = d.x.clone(); xm[sp] -= hh;
        let f0 = f(&d.x);
        let gp = (f(&xp) - f0)/hh*vol/beta; let gm = (f0 - f(&xm))/hh*vol/beta;
        println!("  h {hh:e}: forward {:.5e} backward {:.5e} m3/s per unit; ideal PA {:.5e} AT {:.5e}", gp, gm, 0.01508*0.0719/0.2295*(26.9f64/25.0).sqrt(), 0.01508*0.0989/0.3037*(26.9f64/25.0).sqrt());
    }
    }
}
