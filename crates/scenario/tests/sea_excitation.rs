//! Tests of the sea-state excitation (`gw_scenario::sea`).

use gw_core::motion::Excitation;
use gw_scenario::sea::{
    sea_excitation, RaoSource, SeaSpecError, SeaStateSpec, SpectrumKind, SpreadingSpec, SwellSpec,
};
use gw_sea::stats;

fn spec(seed: u64) -> SeaStateSpec {
    SeaStateSpec {
        hs: 2.5,
        tp: 8.0,
        heading: 150f64.to_radians(),
        spreading: SpreadingSpec::Cos2s { s: 10.0 },
        seed,
        duration: 1200.0,
        sample_interval: 0.05,
        ..SeaStateSpec::default()
    }
}

fn table(e: &Excitation) -> &gw_core::motion::MotionTable {
    match e {
        Excitation::Table(t) => t,
        _ => panic!("not a table"),
    }
}

#[test]
fn twenty_minutes_match_the_spectral_values() {
    let s = sea_excitation(&spec(11)).unwrap();
    // The sample SOV's RAOs are given at its centre of gravity, in V.
    assert_eq!(s.reference_point, [42.5, 0.0, 7.0]);
    let tab = table(&s.excitation);
    assert_eq!(tab.eta.len(), 24_001);
    assert_eq!(tab.dt, 0.05);
    for k in 0..6 {
        let x: Vec<f64> = tab.eta.iter().map(|e| e[k]).collect();
        let sd = stats::std(&x);
        let spectral = s.report.dofs[k].spectral.sqrt();
        assert!(
            (sd / spectral - 1.0).abs() < 0.01,
            "dof {k}: record std {sd} vs spectral {spectral}"
        );
    }
    let heave: Vec<f64> = tab.eta.iter().map(|e| e[2]).collect();
    let hm0 = stats::hm0(&heave);
    let hm0_spec = 4.0 * s.report.dofs[2].spectral.sqrt();
    assert!((hm0 / hm0_spec - 1.0).abs() < 0.01, "{hm0} vs {hm0_spec}");
    // The wave elevation itself: Hs 2.5 m (within the DNV normalisation and range cut).
    assert!((s.report.hm0_spectral / 2.5 - 1.0).abs() < 0.01);
    assert!((s.report.hm0_record / s.report.hm0_spectral - 1.0).abs() < 0.01);
}

#[test]
fn same_seed_same_table_other_seed_other_table() {
    let mut sp = spec(3);
    sp.duration = 300.0;
    let a = sea_excitation(&sp).unwrap().excitation;
    let b = sea_excitation(&sp).unwrap().excitation;
    assert_eq!(a, b);
    sp.seed = 4;
    let c = sea_excitation(&sp).unwrap().excitation;
    assert_ne!(a, c);
}

#[test]
fn hermite_table_reproduces_the_samples() {
    let mut sp = spec(5);
    sp.duration = 200.0;
    sp.t0 = 10.0;
    let s = sea_excitation(&sp).unwrap();
    let tab = table(&s.excitation).clone();
    assert_eq!(tab.t0, 10.0);
    for i in (0..tab.eta.len()).step_by(37) {
        let t = tab.t0 + i as f64 * tab.dt;
        let p = s.excitation.eval(t);
        for k in 0..6 {
            let scale = 1e-12 * (1.0 + tab.eta[i][k].abs());
            assert!((p.eta[k] - tab.eta[i][k]).abs() < scale, "pos {i} {k}");
            let scale = 1e-10 * (1.0 + tab.eta_d[i][k].abs());
            assert!((p.eta_d[k] - tab.eta_d[i][k]).abs() < scale, "vel {i} {k}");
        }
    }
    // Between samples the interpolation stays close to a linear interpolation of the
    // samples (smoothness, 20 samples per second of a ≥ 4 s wave).
    let t = tab.t0 + 1000.5 * tab.dt;
    let p = s.excitation.eval(t);
    let lin = 0.5 * (tab.eta[1000][2] + tab.eta[1001][2]);
    assert!((p.eta[2] - lin).abs() < 0.01);
}

#[test]
fn swell_and_other_spectra_run() {
    for kind in [SpectrumKind::PiersonMoskowitz, SpectrumKind::Torsethaugen] {
        let sp = SeaStateSpec {
            spectrum: kind,
            duration: 120.0,
            swell: Some(SwellSpec {
                hs: 1.0,
                tp: 14.0,
                gamma: None,
                heading: 100f64.to_radians(),
                spreading: SpreadingSpec::CosN { n: 8.0 },
            }),
            ..SeaStateSpec::default()
        };
        let s = sea_excitation(&sp).unwrap();
        assert_eq!(table(&s.excitation).eta.len(), 2401);
        assert_eq!(s.report.omega_ranges.len(), 2);
    }
}

#[test]
fn explicit_csv_path_and_reference_override() {
    let sp = SeaStateSpec {
        duration: 60.0,
        rao: RaoSource::Csv(RaoSource::sample_sov_path()),
        reference_point: Some([40.0, 0.0, 6.0]),
        ..SeaStateSpec::default()
    };
    let s = sea_excitation(&sp).unwrap();
    assert_eq!(s.reference_point, [40.0, 0.0, 6.0]);
}

#[test]
fn impossible_values_and_missing_files_are_refused() {
    let bad = [
        (
            SeaStateSpec {
                hs: -1.0,
                ..SeaStateSpec::default()
            },
            "`hs`",
        ),
        (
            SeaStateSpec {
                spectrum: SpectrumKind::PiersonMoskowitz,
                gamma: Some(3.3),
                ..SeaStateSpec::default()
            },
            "`gamma`",
        ),
        (
            SeaStateSpec {
                spreading: SpreadingSpec::Cos2s { s: 0.0 },
                ..SeaStateSpec::default()
            },
            "`spreading_exponent`",
        ),
        (
            SeaStateSpec {
                sample_interval: 0.0,
                ..SeaStateSpec::default()
            },
            "`sample_interval`",
        ),
        (
            SeaStateSpec {
                swell: Some(SwellSpec {
                    hs: 1.0,
                    tp: f64::NAN,
                    gamma: None,
                    heading: 0.0,
                    spreading: SpreadingSpec::None,
                }),
                ..SeaStateSpec::default()
            },
            "`swell.tp`",
        ),
    ];
    for (sp, key) in bad {
        let e = sea_excitation(&sp).unwrap_err();
        assert!(matches!(e, SeaSpecError::Param { .. }));
        assert!(e.to_string().contains(key), "{e}");
    }
    let sp = SeaStateSpec {
        rao: RaoSource::Csv("/nonexistent/vessel_rao.csv".into()),
        ..SeaStateSpec::default()
    };
    let e = sea_excitation(&sp).unwrap_err().to_string();
    assert!(e.contains("/nonexistent/vessel_rao.csv"), "{e}");
}
