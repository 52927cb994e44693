//! The committed golden spectrum table (`tests/data/spectra_golden.csv`, written by
//! `cargo run -p gw-sea --example spectrum -- --golden`) still matches the code. The Python
//! cross-check (`tests/python/test_sea_spectra.py`) compares the same file with independent
//! implementations.

use gw_sea::Spectrum;

#[test]
fn golden_table_matches() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/spectra_golden.csv"
    ))
    .unwrap();
    let mut n = 0;
    for line in text.lines().skip(1) {
        let moments = line.starts_with("# ");
        if line.starts_with("# moments") {
            continue;
        }
        let f: Vec<&str> = line.trim_start_matches("# ").split(',').collect();
        let hs: f64 = f[1].parse().unwrap();
        let tp: f64 = f[2].parse().unwrap();
        let g: f64 = f[3].parse().unwrap();
        let s = match f[0] {
            "pm" => Spectrum::PiersonMoskowitz { hs, tp },
            "jonswap" => Spectrum::Jonswap {
                hs,
                tp,
                gamma: Some(g),
            },
            _ => Spectrum::Torsethaugen { hs, tp },
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-300;
        if moments {
            let m0: f64 = f[4].parse().unwrap();
            let tz: f64 = f[6].parse().unwrap();
            assert!(close(s.moment(0), m0), "{line}");
            assert!(close(s.tz(), tz), "{line}");
        } else {
            let w: f64 = f[4].parse().unwrap();
            let d: f64 = f[5].parse().unwrap();
            assert!(close(s.density(w), d), "{line}: {}", s.density(w));
        }
        n += 1;
    }
    assert!(n > 700);
}
