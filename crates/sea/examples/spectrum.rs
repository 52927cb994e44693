//! Prints wave-spectrum values as CSV (used by `tests/python/test_sea_spectra.py`).
//!
//! ```text
//! cargo run -p gw-sea --example spectrum -- --kind jonswap --hs 2.5 --tp 7 [--gamma 3.3]
//!     [--omega-min 0.1] [--omega-max 3.0] [--n 60]
//! cargo run -p gw-sea --example spectrum -- --golden
//! ```
//!
//! Output columns: `kind,hs_m,tp_s,gamma,omega_rad_s,s_m2s_rad`, then a `# moments` block with
//! m0, Hm0, Tz, T1 per case.

use gw_sea::spectrum::dnv_jonswap_gamma;
use gw_sea::Spectrum;

fn cases_golden() -> Vec<Spectrum> {
    let mut v = vec![
        Spectrum::PiersonMoskowitz { hs: 2.5, tp: 7.0 },
        Spectrum::PiersonMoskowitz { hs: 4.0, tp: 11.0 },
    ];
    for (hs, tp, g) in [
        (2.5, 7.0, None),
        (3.0, 8.0, None),
        (2.0, 6.0, None),
        (1.5, 5.0, None),
        (3.0, 10.0, None),
        (2.0, 8.0, Some(3.3)),
        (1.0, 4.0, Some(5.0)),
    ] {
        v.push(Spectrum::Jonswap { hs, tp, gamma: g });
    }
    for (hs, tp) in [(3.0, 8.0), (2.0, 12.0), (4.0, 15.0)] {
        v.push(Spectrum::Torsethaugen { hs, tp });
    }
    v
}

fn kind(s: &Spectrum) -> &'static str {
    match s {
        Spectrum::PiersonMoskowitz { .. } => "pm",
        Spectrum::Jonswap { .. } => "jonswap",
        Spectrum::Torsethaugen { .. } => "torsethaugen",
    }
}

fn print(cases: &[Spectrum], wmin: f64, wmax: f64, n: usize) {
    println!("kind,hs_m,tp_s,gamma,omega_rad_s,s_m2s_rad");
    for s in cases {
        let (hs, tp) = s.hs_tp();
        let g = s.gamma().unwrap_or(f64::NAN);
        for i in 0..n {
            let w = wmin + (wmax - wmin) * i as f64 / (n - 1) as f64;
            println!(
                "{},{hs},{tp},{g:.17e},{w:.17e},{:.17e}",
                kind(s),
                s.density(w)
            );
        }
    }
    println!("# moments: kind,hs_m,tp_s,gamma,m0_m2,hm0_m,tz_s,t1_s");
    for s in cases {
        let (hs, tp) = s.hs_tp();
        println!(
            "# {},{hs},{tp},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}",
            kind(s),
            s.gamma().unwrap_or(f64::NAN),
            s.moment(0),
            s.hm0(),
            s.tz(),
            s.t1()
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |name: &str| -> Option<f64> {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .and_then(|v| v.parse().ok())
    };
    if args.iter().any(|a| a == "--golden") {
        print(&cases_golden(), 0.1, 3.0, 59);
        return;
    }
    let hs = get("--hs").unwrap_or(2.5);
    let tp = get("--tp").unwrap_or(7.0);
    let kind = args
        .iter()
        .position(|a| a == "--kind")
        .and_then(|i| args.get(i + 1))
        .map(String::as_str)
        .unwrap_or("jonswap");
    let s = match kind {
        "pm" => Spectrum::PiersonMoskowitz { hs, tp },
        "torsethaugen" => Spectrum::Torsethaugen { hs, tp },
        _ => Spectrum::Jonswap {
            hs,
            tp,
            gamma: get("--gamma").or(Some(dnv_jonswap_gamma(hs, tp))),
        },
    };
    if let Err(e) = s.validate() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
    print(
        &[s],
        get("--omega-min").unwrap_or(0.1),
        get("--omega-max").unwrap_or(3.0),
        get("--n").map(|n| n as usize).unwrap_or(60).max(2),
    );
}
