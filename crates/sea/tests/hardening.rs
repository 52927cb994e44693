//! Regression tests of issue 13 (hardening) for gw-sea, each named after the failure it fixes.

use gw_sea::{
    parse_capytaine_nc, synthesize, CapytaineOptions, SeaComponent, SeaError, SeaState, Spectrum,
    Spreading, SynthesisOptions,
};
use std::path::Path;

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn sea(tp: f64, hs: f64) -> SeaState {
    SeaState::single(
        Spectrum::Jonswap {
            hs,
            tp,
            gamma: None,
        },
        std::f64::consts::PI,
        Spreading::None,
    )
}

fn rao() -> gw_sea::Rao {
    gw_sea::read_rao_csv(data("box_barge_rao.csv")).expect("box barge RAO")
}

fn param_name(e: &SeaError) -> String {
    match e {
        SeaError::InvalidParameter { name, .. } => name.clone(),
        other => panic!("expected a parameter error, got {other}"),
    }
}

#[test]
fn peak_period_below_1e_308_is_refused_not_a_panic() {
    for tp in [1e-320, 1e-309, 0.5] {
        let e = synthesize(&rao(), &sea(tp, 2.0), &SynthesisOptions::default()).unwrap_err();
        assert_eq!(param_name(&e), "spectrum tp", "{e}");
        assert!(e.to_string().contains("[1, 40] s"), "{e}");
    }
    // a swell with such a period, too
    let wind = SeaComponent {
        spectrum: Spectrum::Jonswap {
            hs: 2.0,
            tp: 8.0,
            gamma: None,
        },
        heading: std::f64::consts::PI,
        spreading: Spreading::None,
    };
    let swell = SeaComponent {
        spectrum: Spectrum::Jonswap {
            hs: 1.0,
            tp: 1e-320,
            gamma: None,
        },
        ..wind
    };
    let e = synthesize(
        &rao(),
        &SeaState::sea_and_swell(wind, swell),
        &SynthesisOptions::default(),
    )
    .unwrap_err();
    assert_eq!(param_name(&e), "spectrum tp", "{e}");
}

#[test]
fn tp_1e5_and_hs_1e_300_name_tp_and_hs_not_the_sample_interval() {
    let e = synthesize(&rao(), &sea(1e5, 2.0), &SynthesisOptions::default()).unwrap_err();
    assert_eq!(param_name(&e), "spectrum tp", "{e}");
    // printed in exponent notation, not with a hundred digits
    assert!(e.to_string().contains("= 100000:"), "{e}");
    let e = synthesize(&rao(), &sea(8.0, 1e-300), &SynthesisOptions::default()).unwrap_err();
    assert_eq!(param_name(&e), "spectrum hs", "{e}");
    assert!(e.to_string().contains("1e-300"), "{e}");
}

#[test]
fn a_breaking_sea_is_refused() {
    // steepness 2π·Hs/(g·Tp²) = 2π·10/(9.81·9) = 0.71 > 0.142 (Michell 1893)
    let e = synthesize(&rao(), &sea(3.0, 10.0), &SynthesisOptions::default()).unwrap_err();
    assert!(e.to_string().contains("breaking limit"), "{e}");
    // the limit itself, Hs = 0.142·g·Tp²/(2π), is accepted by the check
    let hs = 0.142 * 9.81 * 64.0 / (2.0 * std::f64::consts::PI) * 0.999;
    gw_sea::spectrum::check_hs_tp("spectrum", hs, 8.0).unwrap();
}

#[test]
fn a_byte_flipped_in_the_data_of_a_netcdf_rao_file_is_refused() {
    let bytes = std::fs::read(data("box_barge.nc")).unwrap();
    let opts = CapytaineOptions {
        allow_mesh_coordinates: true,
        ..Default::default()
    };
    let good = parse_capytaine_nc(&bytes, "box_barge.nc", &opts).expect("the file reads");
    // every stored double of an RAO-like magnitude whose exponent byte is flipped (to a value
    // 2^512 larger, what a flipped high exponent bit does): the file is refused, or the data
    // read are unchanged (the double was not an RAO value)
    let (mut flipped, mut refused) = (0, 0);
    for i in 0..bytes.len().saturating_sub(8) {
        let v = f64::from_le_bytes(bytes[i..i + 8].try_into().unwrap());
        if !(v.is_finite() && (1e-3..=10.0).contains(&v.abs())) || bytes[i + 7] & 0x20 != 0 {
            continue;
        }
        let mut b = bytes.clone();
        b[i + 7] |= 0x20; // exponent + 512
        flipped += 1;
        match parse_capytaine_nc(&b, "flipped.nc", &opts) {
            Err(_) => refused += 1,
            Ok(r) => {
                // accepted: then the data must be those of the file up to a perturbation of
                // the last digits (the flipped byte was the low mantissa byte of a double
                // not aligned with the scan), which no format without checksums can detect
                assert_eq!(r.omega(), good.omega(), "byte {}", i + 7);
                assert_eq!(r.headings(), good.headings(), "byte {}", i + 7);
                assert_eq!(r.reference_point(), good.reference_point());
                for d in 0..6 {
                    let scale = (0..r.omega().len())
                        .flat_map(|iw| (0..r.headings().len()).map(move |ib| (iw, ib)))
                        .map(|(iw, ib)| good.value(iw, ib).unwrap()[d].norm())
                        .fold(0.0, f64::max);
                    for iw in 0..r.omega().len() {
                        for ib in 0..r.headings().len() {
                            let dv = (r.value(iw, ib).unwrap()[d] - good.value(iw, ib).unwrap()[d])
                                .norm();
                            assert!(
                                dv <= 1e-9 * scale,
                                "flipped byte {} accepted silently: DOF {d} at ω index {iw}, β index {ib} changed by {dv:e} (scale {scale:e})",
                                i + 7
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(
        flipped > 100 && refused > 0,
        "{flipped} flips, {refused} refused"
    );
}

#[test]
fn special_files_are_refused_and_reads_capped() {
    use gw_sea::input::{read_capped, InputError};
    for dev in ["/dev/zero", "/dev/urandom"] {
        if Path::new(dev).exists() {
            let e = read_capped(Path::new(dev), 1 << 20, "an RAO file").unwrap_err();
            assert!(matches!(e, InputError::NotRegular(_)), "{dev}: {e}");
            let e = gw_sea::read_rao_csv(dev).unwrap_err();
            assert!(e.to_string().contains("character device"), "{e}");
        }
    }
    let t = tempfile::tempdir().unwrap();
    let f = t.path().join("big.csv");
    std::fs::write(&f, vec![b'x'; 1000]).unwrap();
    let e = read_capped(&f, 999, "an RAO file").unwrap_err();
    assert!(
        e.to_string().contains("1000 bytes, more than the 999"),
        "{e}"
    );
    assert_eq!(read_capped(&f, 1000, "an RAO file").unwrap().len(), 1000);
    let e = read_capped(t.path(), 1000, "an RAO file").unwrap_err();
    assert!(e.to_string().contains("directory"), "{e}");
}
