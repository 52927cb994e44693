//! The linear studies against independent computations: the modes of quayside test 13100's
//! start configuration and the hook pendulum of 21050 against their closed forms and the
//! ringing of the full nonlinear model; the roll → luffing tip error response against sine
//! sweeps of the full model; the loop margins against the closed loop's stability limit.

use gw_studies::linear::Brakes;
use gw_studies::linstudy::{self, ModesStudy};
use gw_studies::point::{self, OperatingPoint, Source};
use gw_studies::sweep::SweepSpec;
use gw_studies::{eig, plc, sampled, tune};

/// Tolerance of the issue: modes within 3 % of their closed forms and of the ringing.
const MODE_TOL: f64 = 0.03;

fn point(id: &str) -> OperatingPoint {
    let src = Source::Quayside(id.into());
    let sc = src.scenario().unwrap();
    point::operating_point(&sc, &src.label(), None).unwrap()
}

fn check<'a>(s: &'a ModesStudy, name: &str) -> &'a linstudy::Check {
    s.checks
        .iter()
        .find(|c| c.name.starts_with(name))
        .unwrap_or_else(|| panic!("no `{name}` check in {:?}", s.checks))
}

/// Damped frequency [Hz] of a record from the spacing of its local maxima (an estimate
/// independent of the studies' zero-crossing and matrix-pencil code), over the maxima above
/// `floor` of the first.
fn peak_frequency(rec: &[(f64, f64)], floor: f64) -> f64 {
    let mut peaks = Vec::new();
    for w in rec.windows(3) {
        if w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].1 > 0.0 {
            peaks.push(w[1]);
        }
    }
    let first = peaks[0].1;
    let kept: Vec<f64> = peaks
        .iter()
        .take_while(|p| p.1 > floor * first)
        .map(|p| p.0)
        .collect();
    assert!(kept.len() >= 3, "too few peaks: {peaks:?}");
    (kept.len() - 1) as f64 / (kept[kept.len() - 1] - kept[0])
}

#[test]
fn modes_of_13100_start_against_closed_forms_and_ringing() {
    let op = point("13100");
    let s = linstudy::modes_study(&op, Brakes::AsIs, true).unwrap();
    // the modes are listed with frequency and damping, every one finite
    assert!(s.plant.iter().filter(|m| m.f_n_hz > 0.0).count() >= 2);
    for m in s.plant.iter().chain(&s.closed_loop) {
        assert!(m.f_n_hz.is_finite() && m.damping.is_finite(), "{m:?}");
        // f_d = f_n √(1 − ζ²) for the oscillating modes
        if m.f_d_hz > 0.0 {
            let fd = m.f_n_hz * (1.0 - m.damping * m.damping).sqrt();
            assert!((m.f_d_hz - fd).abs() < 1e-9 * m.f_n_hz, "{m:?}");
        }
    }
    assert!(
        s.closed_loop_max_multiplier < 1.0,
        "the closed loop of 13100 is stable"
    );
    for name in ["oil column", "rope mode"] {
        let c = check(&s, name);
        assert!(c.closed_form_error.abs() < MODE_TOL, "{c:?}");
        let e = c.ringing_error.expect("ringing measured");
        assert!(e.abs() < MODE_TOL, "{c:?}");
        // the ringing's own peak spacing, independently
        let r = s.ringing.iter().find(|r| r.test.name == name).unwrap();
        let f = peak_frequency(&r.record, 0.05);
        assert!(
            (f / c.linear_damped_hz - 1.0).abs() < MODE_TOL,
            "{name}: peaks {f} Hz vs linear {} Hz",
            c.linear_damped_hz
        );
    }
    // the oil column of 13100 is ≈ 2.36 Hz, its rope mode ≈ 5.4 Hz (docs/studies.md)
    assert!((check(&s, "oil column").linear_hz - 2.36).abs() < 0.05);
    assert!((check(&s, "rope mode").linear_hz - 5.42).abs() < 0.1);
}

#[test]
fn hook_pendulum_of_21050_against_closed_form_and_ringing() {
    let op = point("21050");
    let s = linstudy::modes_study(&op, Brakes::AsIs, true).unwrap();
    let c = check(&s, "hook pendulum");
    // √(g/l)/2π with the hoist rope's length, computed here from the model's hook
    // (the rope stretched by the hook's weight: l = l₀ (1 + m g / EA), Hooke's law)
    let h = op.model.hook.as_ref().expect("21050 carries a hook load");
    let g = op.model.gravity;
    let l = h.rope_length * (1.0 + h.mass * g / h.ea);
    let f_p = (g / l).sqrt() / std::f64::consts::TAU;
    assert!(
        (c.closed_form_hz / f_p - 1.0).abs() < 1e-3,
        "{} vs {f_p}",
        c.closed_form_hz
    );
    assert!((c.linear_hz / f_p - 1.0).abs() < MODE_TOL, "{c:?}");
    let tested = s
        .checks
        .iter()
        .filter(|c| c.name.starts_with("hook pendulum"))
        .find(|c| c.ringing_hz.is_some())
        .expect("one swing direction rung");
    assert!(tested.ringing_error.unwrap().abs() < MODE_TOL, "{tested:?}");
    let r = s
        .ringing
        .iter()
        .find(|r| r.test.name == "hook pendulum")
        .unwrap();
    let f = peak_frequency(&r.record, 0.05);
    assert!((f / tested.linear_damped_hz - 1.0).abs() < MODE_TOL, "{f}");
    for name in ["oil column", "rope mode"] {
        let c = check(&s, name);
        assert!(c.closed_form_error.abs() < MODE_TOL, "{c:?}");
        assert!(c.ringing_error.unwrap().abs() < MODE_TOL, "{c:?}");
    }
}

#[test]
fn bode_roll_to_luffing_tip_error_against_sine_sweeps_to_1_hz() {
    let op = point("13100");
    let freqs = linstudy::log_grid(0.01, 5.0, 20);
    let spec = SweepSpec::new(3, 0.5f64.to_radians(), vec![0.05, 0.1, 0.2, 0.5, 1.0]);
    let s = linstudy::bode_study(&op, &freqs, Some((spec, 2))).unwrap();
    let sw = s.sweep.as_ref().unwrap();
    assert_eq!(sw.points.len(), 5);
    for (i, p) in sw.points.iter().enumerate() {
        // recomputed here from the sweep's fundamental and the linear response
        let h = p.h(2);
        let l = eig::C64::new(sw.linear[i].0, sw.linear[i].1);
        let g = 20.0 * (h.norm() / l.norm()).log10();
        let ph = (h / l).arg().to_degrees();
        assert!((g - sw.gain_error_db[i]).abs() < 1e-9);
        assert!(g.abs() < 1.0, "{} Hz: {g} dB", p.f_hz);
        assert!(ph.abs() < 5.0, "{} Hz: {ph}°", p.f_hz);
    }
    // margins for every compensated axis of 13100 (luffing, telescoping, slewing)
    let names: Vec<&str> = s.loops.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["luffing", "telescoping", "slewing"]);
    for l in &s.loops {
        let m = &l.margins;
        assert!(
            m.gain_db.unwrap() > 6.0 && m.phase_deg.unwrap() > 45.0,
            "{m:?}"
        );
        assert!(m.delay_s.unwrap() > 0.0);
    }
}

/// The gain margin is the factor on the loop gain that brings the sampled closed loop to its
/// stability limit: the luffing P gain scaled by 10^(GM/20) puts the largest multiplier of the
/// one-scan map on the unit circle (2 % either side: inside, outside).
#[test]
fn luffing_gain_margin_is_the_stability_limit_of_the_closed_loop() {
    let op = point("13100");
    let (plant, lp) = linstudy::compensating_loop(&op).unwrap();
    let m = gw_studies::margins::margins(&|f| lp.loop_transfer(0, f), 0.5 / lp.period);
    let gm = m.gain_db.unwrap();
    // |L| = 1 at the gain crossover, Im L = 0 and −20 log|L| = GM at the phase crossover
    let fc = m.gain_crossover_hz.unwrap();
    assert!((lp.loop_transfer(0, fc).norm() - 1.0).abs() < 1e-6);
    let fp = m.phase_crossover_hz.unwrap();
    let lpc = lp.loop_transfer(0, fp);
    assert!(lpc.im.abs() < 1e-6 * lpc.norm() && lpc.re < 0.0);
    assert!((-20.0 * lpc.norm().log10() - gm).abs() < 1e-6);
    let reg = gw_core::signals::Registry::new(&op.model);
    let mut d = op.data.clone();
    let kp0 = reg.get(&op.model, &mut d, reg.lookup("luff_kp").unwrap());
    let p = [tune::TuneParam {
        key: "luff_kp".into(),
        start: kp0,
        step: 1.0,
        bounds: [0.0, 1e3],
        log: true,
    }];
    let mu = |factor: f64| {
        let m = tune::with_values(&op.model, &op.data, &p, &[kp0 * factor]).unwrap();
        let ctrl = plc::linearise(&m, &op.data);
        let l = sampled::SampledLoop::new(&m, &plant, ctrl);
        eig::eigenvalues(&l.acting_map().1)
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    };
    let k = 10f64.powf(gm / 20.0);
    assert!(mu(1.0) < 1.0);
    assert!((mu(k) - 1.0).abs() < 2e-3, "at the margin: {}", mu(k));
    assert!(mu(0.98 * k) < 1.0 && mu(1.02 * k) > 1.0);
}
