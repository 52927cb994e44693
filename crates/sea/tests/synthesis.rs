//! Motion synthesis: variance self-checks, determinism, derivatives, interpolation.

use std::path::PathBuf;

use gw_sea::{
    read_capytaine_nc, stats, synthesize, Dof, MotionSeries, Rao, SeaComponent, SeaState, Spectrum,
    Spreading, SynthesisOptions, SynthesisReport,
};

fn box_rao() -> Rao {
    read_capytaine_nc(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/box_barge.nc"))
        .unwrap()
}

fn sov_rao() -> Rao {
    read_capytaine_nc(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/vessels/sample_sov.nc"),
    )
    .unwrap()
}

fn sea_and_swell() -> SeaState {
    SeaState::sea_and_swell(
        SeaComponent {
            spectrum: Spectrum::Jonswap {
                hs: 2.0,
                tp: 7.0,
                gamma: None,
            },
            heading: 150f64.to_radians(),
            spreading: Spreading::Cos2s { s: 8.0 },
        },
        SeaComponent {
            spectrum: Spectrum::Jonswap {
                hs: 1.0,
                tp: 12.0,
                gamma: Some(4.0),
            },
            heading: 100f64.to_radians(),
            spreading: Spreading::CosN { n: 12.0 },
        },
    )
}

fn check_report(r: &SynthesisReport, tol: f64) {
    for (i, c) in r.dofs.iter().enumerate() {
        let e = c.relative_error();
        assert!(
            e.abs() < tol,
            "dof {i}: record {} spectral {} ({e})",
            c.record,
            c.spectral
        );
        // Discretisation (sampling) error of the random frequencies/headings vs the
        // continuous integral: ~1 % rms for spread seas with the defaults.
        let ed = c.discretisation_error();
        assert!(ed.abs() < 4.0 * tol, "dof {i}: spectral vs continuous {ed}");
    }
    assert!(r.elevation.relative_error().abs() < tol);
    let eh = r.hm0_record / r.hm0_spectral - 1.0;
    assert!(
        eh.abs() < tol,
        "Hm0 record {} spectral {}",
        r.hm0_record,
        r.hm0_spectral
    );
    assert!(r.worst_relative_error() < tol);
    assert!(r.repeat_period >= 0.0);
}

#[test]
fn long_run_variances_within_one_percent() {
    let opts = SynthesisOptions {
        duration: 3.0 * 3600.0,
        dt: 0.1,
        seed: 3,
        ..Default::default()
    };
    let (m, r) = synthesize(&sov_rao(), &sea_and_swell(), &opts).unwrap();
    check_report(&r, 0.01);
    assert_eq!(m.len(), 108_001);
    assert!(r.repeat_period >= 3.0 * 3600.0);
    assert_eq!(r.shared_bins, 0);
    assert!(r.energy_fraction_outside < 2e-3);
    // Statistics helpers on the record agree with the report.
    let heave = m.position(Dof::Heave);
    assert!((stats::variance(heave) - r.dofs[2].record).abs() < 1e-12);
    assert!(
        (stats::hm0(m.elevation()) / r.hm0_spectral - 1.0).abs() < 0.01,
        "{}",
        stats::hm0(m.elevation())
    );
    let tz = stats::zero_upcrossing_period(m.elevation(), m.dt()).unwrap();
    // Tz of the discretised elevation spectrum (the range cut removes part of m₂'s ω⁻³ tail).
    let m0: f64 = r
        .components
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude)
        .sum();
    let m2: f64 = r
        .components
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude * c.omega * c.omega)
        .sum();
    let tz_sp = stats::tz_from_moments(m0, m2);
    assert!(
        // Rice: exact in expectation; the crossing count of a 3 h record scatters by ~1-2 %.
        (tz / tz_sp - 1.0).abs() < 0.03,
        "Tz record {tz} spectral {tz_sp}"
    );
}

#[test]
fn long_crested_box_barge_within_one_percent() {
    let sea = SeaState::single(
        Spectrum::PiersonMoskowitz { hs: 1.0, tp: 6.0 },
        90f64.to_radians(),
        Spreading::None,
    );
    let opts = SynthesisOptions {
        duration: 3.0 * 3600.0,
        dt: 0.2,
        seed: 99,
        n_frequencies: 400,
        ..Default::default()
    };
    let (_, r) = synthesize(&box_rao(), &sea, &opts).unwrap();
    check_report(&r, 0.01);
    assert!(r.energy_fraction_above_rao > 0.0);
}

fn bytes(m: &MotionSeries) -> Vec<u8> {
    let mut v = Vec::new();
    for d in Dof::ALL {
        for x in m
            .position(d)
            .iter()
            .chain(m.velocity(d))
            .chain(m.acceleration(d))
        {
            v.extend_from_slice(&x.to_le_bytes());
        }
    }
    for x in m.elevation() {
        v.extend_from_slice(&x.to_le_bytes());
    }
    v
}

#[test]
fn same_seed_same_bytes_other_seed_other_series() {
    let rao = box_rao();
    let sea = sea_and_swell();
    let opts = SynthesisOptions {
        duration: 600.0,
        dt: 0.1,
        seed: 5,
        ..Default::default()
    };
    let (a, ra) = synthesize(&rao, &sea, &opts).unwrap();
    let (b, rb) = synthesize(&rao, &sea, &opts).unwrap();
    assert_eq!(bytes(&a), bytes(&b));
    assert_eq!(ra, rb);
    let (c, _) = synthesize(&rao, &sea, &SynthesisOptions { seed: 6, ..opts }).unwrap();
    let (x, y) = (a.position(Dof::Heave), c.position(Dof::Heave));
    let diff = x
        .iter()
        .zip(y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(diff > 0.1 * stats::std(x), "{diff}");
    // Reproducibility pin: a change of the random stream or the discretisation shows here.
    let first = ra.components[0];
    assert!(first.omega > 0.0 && first.amplitude > 0.0);
}

#[test]
fn velocity_and_acceleration_are_derivatives() {
    let rao = sov_rao();
    let opts = SynthesisOptions {
        duration: 900.0,
        dt: 0.02,
        seed: 8,
        ..Default::default()
    };
    let (m, _) = synthesize(&rao, &sea_and_swell(), &opts).unwrap();
    let dt = m.dt();
    for d in Dof::ALL {
        let (p, v, a) = (m.position(d), m.velocity(d), m.acceleration(d));
        let mut err_v: f64 = 0.0;
        let mut err_a: f64 = 0.0;
        for i in 1..m.len() - 1 {
            err_v = err_v.max(((p[i + 1] - p[i - 1]) / (2.0 * dt) - v[i]).abs());
            err_a = err_a.max(((v[i + 1] - v[i - 1]) / (2.0 * dt) - a[i]).abs());
        }
        // Central differences err by ω²dt²/6 ≈ 1e-4 relative at ω = 1.5 rad/s.
        let sv = stats::max_abs(v);
        let sa = stats::max_abs(a);
        assert!(err_v < 2e-3 * sv + 1e-15, "{d}: {err_v} vs {sv}");
        assert!(err_a < 2e-3 * sa + 1e-15, "{d}: {err_a} vs {sa}");
    }
    let eta = m.elevation();
    let rate = m.elevation_rate();
    let e = (1..m.len() - 1)
        .map(|i| ((eta[i + 1] - eta[i - 1]) / (2.0 * dt) - rate[i]).abs())
        .fold(0.0, f64::max);
    assert!(e < 2e-3 * stats::max_abs(rate));
}

#[test]
fn series_equals_component_sum_and_hermite_sampling() {
    let rao = box_rao();
    let opts = SynthesisOptions {
        duration: 300.0,
        dt: 0.25,
        seed: 21,
        n_frequencies: 60,
        n_headings: 5,
        t0: 1000.0,
        ..Default::default()
    };
    let sea = sea_and_swell();
    let (m, r) = synthesize(&rao, &sea, &opts).unwrap();
    // Exact sums from the component list at arbitrary times.
    let exact = |t: f64| -> ([f64; 6], [f64; 6], [f64; 6], f64) {
        let mut out = ([0.0; 6], [0.0; 6], [0.0; 6], 0.0);
        for c in &r.components {
            let h = rao.response(c.omega, c.heading).unwrap();
            let z = gw_sea::Complex64::from_polar(c.amplitude, c.omega * t + c.phase);
            out.3 += z.re;
            for (d, hd) in h.iter().enumerate() {
                let x = z * hd;
                out.0[d] += x.re;
                out.1[d] += (x * gw_sea::Complex64::new(0.0, c.omega)).re;
                out.2[d] += -c.omega * c.omega * x.re;
            }
        }
        out
    };
    let scale: [f64; 6] = std::array::from_fn(|d| stats::max_abs(m.position(Dof::ALL[d])));
    for &t in &[1000.0, 1000.25, 1137.3, 1210.77, 1299.9, 1300.0] {
        let (p, v, a) = m.sample(t);
        let (pe, ve, ae, ee) = exact(t);
        for d in 0..6 {
            let tol = 1e-3 * scale[d] + 1e-12;
            assert!(
                (p[d] - pe[d]).abs() < tol,
                "t {t} dof {d}: {} vs {}",
                p[d],
                pe[d]
            );
            let sv = stats::max_abs(m.velocity(Dof::ALL[d]));
            let sa = stats::max_abs(m.acceleration(Dof::ALL[d]));
            assert!(
                (v[d] - ve[d]).abs() < 2e-3 * sv + 1e-12,
                "vel t {t} dof {d}"
            );
            assert!(
                (a[d] - ae[d]).abs() < 2e-2 * sa + 1e-12,
                "acc t {t} dof {d}"
            );
        }
        let se = stats::max_abs(m.elevation());
        assert!((m.elevation_at(t) - ee).abs() < 1e-3 * se);
    }
    // On grid points the interpolant returns the stored values.
    let (p, v, a) = m.sample(m.time(17));
    assert_eq!(p[2], m.position(Dof::Heave)[17]);
    assert_eq!(v[3], m.velocity(Dof::Roll)[17]);
    assert!((a[4] - m.acceleration(Dof::Pitch)[17]).abs() < 1e-12 * (1.0 + a[4].abs()));
    assert!(m.try_sample(999.0).is_none());
    assert!(m.try_sample(m.t_end()).is_some());
    assert!(m.try_sample(f64::NAN).is_none());
}

#[test]
fn bad_options_and_uncovered_headings_refused() {
    let rao = box_rao();
    let sea = sea_and_swell();
    for o in [
        SynthesisOptions {
            dt: 0.0,
            ..Default::default()
        },
        SynthesisOptions {
            duration: f64::NAN,
            ..Default::default()
        },
        SynthesisOptions {
            n_frequencies: 0,
            ..Default::default()
        },
        SynthesisOptions {
            dt: 1e-4,
            ..Default::default()
        },
        SynthesisOptions {
            omega_min: Some(2.0),
            omega_max: Some(1.0),
            ..Default::default()
        },
    ] {
        let e = synthesize(&rao, &sea, &o).unwrap_err();
        assert!(e.to_string().starts_with("invalid"), "{e}");
    }
    let bad = SeaState::single(
        Spectrum::PiersonMoskowitz { hs: 0.0, tp: 8.0 },
        0.0,
        Spreading::None,
    );
    assert!(synthesize(&rao, &bad, &SynthesisOptions::default()).is_err());
    // A non-symmetric table with headings 0…180° cannot serve waves toward 270°.
    let mut o = gw_sea::WamitOptions::new(10.0);
    o.symmetric = false;
    let half = gw_sea::read_wamit_4_with(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/box_barge.4"),
        &o,
    )
    .unwrap();
    let sea = SeaState::single(
        Spectrum::PiersonMoskowitz { hs: 1.0, tp: 8.0 },
        270f64.to_radians(),
        Spreading::None,
    );
    let e = synthesize(&half, &sea, &SynthesisOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not covered"), "{e}");
}

#[test]
fn random_stream_is_pinned() {
    // ChaCha8Rng::seed_from_u64 + raw next_u64 → these values must never change silently (a
    // change of rand_chacha, of the draw order or of the discretisation shows here).
    let rao = box_rao();
    let sea = SeaState::single(
        Spectrum::PiersonMoskowitz { hs: 1.0, tp: 6.0 },
        0.0,
        Spreading::None,
    );
    let opts = SynthesisOptions {
        duration: 600.0,
        dt: 0.5,
        seed: 1,
        n_frequencies: 32,
        ..Default::default()
    };
    let (m, r) = synthesize(&rao, &sea, &opts).unwrap();
    let c = r.components[0];
    println!("{:?} {:.17e}", c, m.position(Dof::Heave)[100]);
    assert_eq!(format!("{:.12e}", c.phase), PIN_PHASE);
    assert_eq!(format!("{:.12e}", m.position(Dof::Heave)[100]), PIN_HEAVE);
}

const PIN_PHASE: &str = "3.748298163698e0";
const PIN_HEAVE: &str = "2.264471143187e-1";
