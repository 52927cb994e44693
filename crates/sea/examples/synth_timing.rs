//! Times a 3-hour 6-DOF synthesis of the sample SOV (run with `--release`).
//!
//! ```text
//! cargo run --release -p gw-sea --example synth_timing -- [dt=0.02] [n_frequencies=200] [n_headings=9]
//! ```

use std::time::Instant;

use gw_sea::{
    read_capytaine_nc, synthesize, Dof, SeaComponent, SeaState, Spectrum, Spreading,
    SynthesisOptions,
};

fn main() -> Result<(), gw_sea::SeaError> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let dt = args.first().copied().unwrap_or(0.02);
    let nf = args.get(1).copied().unwrap_or(200.0) as usize;
    let nh = args.get(2).copied().unwrap_or(9.0) as usize;
    let root = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/vessels/sample_sov.nc"
    );
    let t = Instant::now();
    let rao = read_capytaine_nc(root)?;
    println!("import: {:.3} s", t.elapsed().as_secs_f64());
    let sea = SeaState::sea_and_swell(
        SeaComponent {
            spectrum: Spectrum::Jonswap {
                hs: 2.5,
                tp: 7.5,
                gamma: None,
            },
            heading: 150f64.to_radians(),
            spreading: Spreading::Cos2s { s: 10.0 },
        },
        SeaComponent {
            spectrum: Spectrum::Jonswap {
                hs: 1.2,
                tp: 13.0,
                gamma: Some(5.0),
            },
            heading: 100f64.to_radians(),
            spreading: Spreading::CosN { n: 16.0 },
        },
    );
    let opts = SynthesisOptions {
        duration: 3.0 * 3600.0,
        dt,
        seed: 42,
        n_frequencies: nf,
        n_headings: nh,
        ..Default::default()
    };
    let t = Instant::now();
    let (m, r) = synthesize(&rao, &sea, &opts)?;
    let el = t.elapsed().as_secs_f64();
    println!(
        "synthesis: {:.3} s for {} samples × 6 DOF (dt {dt} s, {} components, FFT {})",
        el,
        m.len(),
        r.n_components,
        r.fft_len
    );
    println!(
        "Hm0 spectral {:.4} m, record {:.4} m; moved {}, shared {}; worst variance error {:.3} %",
        r.hm0_spectral,
        r.hm0_record,
        r.moved_components,
        r.shared_bins,
        100.0 * r.worst_relative_error()
    );
    for d in Dof::ALL {
        let c = r.dofs[d.index()];
        println!(
            "{:>6}: σ continuous {:.5e}, spectral {:.5e}, record {:.5e} (record {:+.4} %, discretisation {:+.3} % in variance)",
            d.name(),
            c.continuous.sqrt(),
            c.spectral.sqrt(),
            c.record.sqrt(),
            100.0 * c.relative_error(),
            100.0 * c.discretisation_error()
        );
    }
    let t = Instant::now();
    let mut acc = 0.0;
    let n = 1_000_000;
    for i in 0..n {
        let (p, _, _) = m.sample(0.0137 * i as f64);
        acc += p[2];
    }
    println!(
        "sample(): {:.1} ns per call ({acc:.3})",
        t.elapsed().as_secs_f64() / n as f64 * 1e9
    );
    Ok(())
}
