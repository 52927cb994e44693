use gw_core::signals;
fn main() {
    let id = std::env::args().nth(1).unwrap_or("13100".into());
    let amc = std::env::args().nth(2).map(|s| s != "off").unwrap_or(true);
    let mut sc = gw_scenario::quayside::scenario(&id).unwrap();
    sc.amc = amc;
    for a in std::env::args().skip(3) {
        let (k, v) = a.split_once('=').unwrap();
        sc.overrides.push((
            k.to_string(),
            gw_scenario::doc::Node {
                val: gw_scenario::doc::Val::Num(v.parse().unwrap()),
                span: 0..0,
            },
        ));
    }
    let m = sc.compile().unwrap();
    let t0 = std::time::Instant::now();
    let mut d = gw_core::Data::new(&m).unwrap();
    println!("init {:?} states {}", t0.elapsed(), m.n_states);
    let n = (m.opt.duration / m.opt.dt).round() as u64;
    let mut vals = Vec::new();
    let o = signals::outputs(&m, &mut d);
    let tab = signals::table(&m, &d, &o);
    let idx = |name: &str| tab.iter().position(|s| s.name == name).unwrap();
    let cols = [
        "time",
        "Luff angle",
        "Roll",
        "LF err",
        "TLS err",
        "Tip error norm",
        "Luff tot sp",
        "LF pump press",
        "LF L cyl up press",
        "LF L cyl dwn press",
        "Accumulator fluid volume",
        "Power pump",
        "Power accumulator",
        "Tls stroke",
        "Flow pump",
    ];
    let t1 = std::time::Instant::now();
    let mut rms = 0.0;
    let mut cnt = 0.0;
    let mut pmax: f64 = 0.0;
    let mut ppump: f64 = 0.0;
    let mut pacc: f64 = 0.0;
    for k in 0..n {
        if let Err(e) = gw_core::step(&m, &mut d) {
            println!("ERR {e}");
            break;
        }
        if (k + 1) % 20 == 0 {
            let o = signals::outputs(&m, &mut d);
            signals::values(&m, &d, &o, &mut vals);
            rms += o.tip_error_norm().powi(2);
            cnt += 1.0;
            pmax = pmax.max(o.p_total());
            ppump = ppump.max(o.p_pump);
            pacc = pacc.max(o.p_accu);
            if (k + 1) % 1000 == 0
                || (k >= 38000 && k < 38400 && (k + 1) % 20 == 0 && std::env::var("FINE").is_ok())
            {
                let line: Vec<String> = cols
                    .iter()
                    .map(|c| format!("{}={:.3}", c, vals[idx(c)]))
                    .collect();
                println!("{}", line.join(" "));
            }
        }
    }
    println!("wall {:?} stats {:?}", t1.elapsed(), d.solver.stats);
    println!(
        "rms tip err {:.4} m, peak power total {:.1} kW pump {:.1} acc {:.1}",
        (rms / cnt).sqrt(),
        pmax / 1e3,
        ppump / 1e3,
        pacc / 1e3
    );
}
