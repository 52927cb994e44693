//! Tests of the MRU model (`gw_core::sensors`, `docs/mru.md`).

use gw_core::motion::Pose;
use gw_core::sensors::{HeaveNoise, MruParams, MruState, Noise};

fn truth(t: f64) -> Pose {
    let mut p = Pose::default();
    for k in 0..6 {
        let w = 0.5 + 0.1 * k as f64;
        let a = if k < 3 { 1.0 + 0.2 * k as f64 } else { 0.05 };
        p.eta[k] = a * (w * t + k as f64).sin();
        p.eta_d[k] = a * w * (w * t + k as f64).cos();
        p.eta_dd[k] = -a * w * w * (w * t + k as f64).sin();
    }
    p
}

fn noisy(seed: u64) -> MruParams {
    let mut p = MruParams::kongsberg_mru5(1, 0, seed);
    p.surge_sway = Noise {
        std: 0.03,
        tau: 2.0,
    };
    p.yaw = Noise {
        std: 1e-3,
        tau: 0.5,
    };
    p
}

#[test]
fn zero_noise_is_identity() {
    let p = MruParams::default();
    p.validate().unwrap();
    let mut s = MruState::new(&p);
    let dt = 0.001;
    for n in 0..5000u64 {
        let tr = truth(n as f64 * dt);
        let (out, ok) = s.sample(&p, n, dt, &tr);
        assert!(ok);
        assert_eq!(out, tr, "step {n}");
    }
}

fn std_of(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn noise_std_matches_parameters() {
    // Position error std = parameter, rate error std = std/τ (dt ≪ τ). Long runs
    // (~2000 correlation times) for a few % of sampling error; averaged over seeds.
    let dt = 0.01;
    let n = 400_000u64;
    let p0 = MruParams {
        surge_sway: Noise {
            std: 0.05,
            tau: 2.0,
        },
        heave: HeaveNoise {
            abs_std: 0.05,
            rel_std: 0.05,
            tau: 2.0,
            amplitude_window: 60.0,
        },
        roll_pitch: Noise {
            std: 0.02f64.to_radians(),
            tau: 0.5,
        },
        yaw: Noise {
            std: 0.05f64.to_radians(),
            tau: 1.0,
        },
        ..MruParams::default()
    };
    let mut pos_err = vec![Vec::new(); 6];
    let mut rate_err = vec![Vec::new(); 6];
    for seed in 0..3 {
        let p = MruParams { seed, ..p0.clone() };
        let mut s = MruState::new(&p);
        let tr = Pose::default(); // heave 0: the absolute floor applies
        for i in 0..n {
            let (o, _) = s.sample(&p, i, dt, &tr);
            for k in 0..6 {
                pos_err[k].push(o.eta[k]);
                rate_err[k].push(o.eta_d[k]);
            }
        }
    }
    let expect = [
        (0.05, 2.0),
        (0.05, 2.0),
        (0.05, 2.0),
        (0.02f64.to_radians(), 0.5),
        (0.02f64.to_radians(), 0.5),
        (0.05f64.to_radians(), 1.0),
    ];
    for k in 0..6 {
        let (sd, tau) = expect[k];
        let got = std_of(&pos_err[k]);
        assert!((got / sd - 1.0).abs() < 0.05, "dof {k}: std {got} vs {sd}");
        let gr = std_of(&rate_err[k]);
        let er = sd / tau;
        assert!(
            (gr / er - 1.0).abs() < 0.05,
            "dof {k}: rate std {gr} vs {er}"
        );
    }
}

#[test]
fn heave_noise_scales_with_amplitude() {
    // Heave amplitude 3 m: 5 % = 0.15 m > 0.05 m floor.
    let p = MruParams {
        heave: HeaveNoise {
            abs_std: 0.05,
            rel_std: 0.05,
            tau: 2.0,
            amplitude_window: 20.0,
        },
        ..MruParams::default()
    };
    let dt = 0.01;
    let mut s = MruState::new(&p);
    let mut e = Vec::new();
    for i in 0..600_000u64 {
        let t = i as f64 * dt;
        let mut tr = Pose::default();
        tr.eta[2] = 3.0 * (0.7 * t).sin();
        let (o, _) = s.sample(&p, i, dt, &tr);
        if t > 200.0 {
            e.push(o.eta[2] - tr.eta[2]);
        }
    }
    let sd = std_of(&e);
    assert!((sd / 0.15 - 1.0).abs() < 0.06, "heave error std {sd}");
}

#[test]
fn latency_shifts_a_ramp_exactly() {
    let lat = 7u32;
    let p = MruParams {
        latency: lat,
        ..MruParams::default()
    };
    let mut s = MruState::new(&p);
    let dt = 0.002;
    let ramp = |t: f64| {
        let mut q = Pose::default();
        for k in 0..6 {
            q.eta[k] = (k as f64 + 1.0) * t;
            q.eta_d[k] = k as f64 + 1.0;
        }
        q
    };
    for n in 0..1000u64 {
        let t = n as f64 * dt;
        let (o, ok) = s.sample(&p, n, dt, &ramp(t));
        assert!(ok);
        let td = if n >= lat as u64 {
            (n - lat as u64) as f64 * dt
        } else {
            0.0
        };
        for k in 0..6 {
            assert_eq!(o.eta[k], ramp(td).eta[k], "step {n} dof {k}");
        }
    }
}

#[test]
fn output_holds_between_updates() {
    let p = MruParams {
        output_interval: 10,
        latency: 3,
        ..MruParams::default()
    };
    let mut s = MruState::new(&p);
    let dt = 0.001;
    for n in 0..2000u64 {
        let (o, _) = s.sample(&p, n, dt, &truth(n as f64 * dt));
        let last_update = n - n % 10;
        let src = last_update.saturating_sub(3);
        assert_eq!(o, truth(src as f64 * dt), "step {n}");
    }
}

#[test]
fn dropout_holds_and_flags_invalid() {
    let p = MruParams {
        output_interval: 5,
        dropouts: vec![(0.5, 0.8), (1.2, 1.25)],
        ..MruParams::default()
    };
    p.validate().unwrap();
    let mut s = MruState::new(&p);
    let dt = 0.01;
    let mut held = None;
    for n in 0..200u64 {
        let t = n as f64 * dt;
        let (o, ok) = s.sample(&p, n, dt, &truth(t));
        let in_drop = (0.5..0.8).contains(&t) || (1.2..1.25).contains(&t);
        assert_eq!(ok, !in_drop, "status at t = {t}");
        assert_eq!(s.valid(), ok);
        if in_drop {
            let h = *held.get_or_insert(o);
            assert_eq!(o, h, "held during dropout at t = {t}");
        } else {
            held = None;
            let src = n - n % 5;
            assert_eq!(o, truth(src as f64 * dt), "after dropout at t = {t}");
        }
    }
}

fn run(p: &MruParams, n: u64) -> Vec<Pose> {
    let mut s = MruState::new(p);
    (0..n)
        .map(|i| s.sample(p, i, 0.001, &truth(i as f64 * 0.001)).0)
        .collect()
}

#[test]
fn deterministic_per_seed_and_clone_continues_identically() {
    let a = run(&noisy(42), 3000);
    let b = run(&noisy(42), 3000);
    let c = run(&noisy(43), 3000);
    assert_eq!(a, b);
    assert_ne!(a, c);
    // Snapshot: a clone continues exactly like the original.
    let p = noisy(5);
    let mut s = MruState::new(&p);
    for i in 0..1000 {
        s.sample(&p, i, 0.001, &truth(i as f64 * 0.001));
    }
    let mut s2 = s.clone();
    for i in 1000..2000 {
        let tr = truth(i as f64 * 0.001);
        assert_eq!(s.sample(&p, i, 0.001, &tr), s2.sample(&p, i, 0.001, &tr));
    }
}

#[test]
fn pinned_first_values() {
    // Pins the draw order (ChaCha8, raw next_u64, Box–Muller): changing it changes every
    // recorded run, so it must be deliberate.
    let p = noisy(1);
    let out = run(&p, 3);
    let roll = out[0].eta[3] - truth(0.0).eta[3];
    let heave = out[2].eta[2] - truth(0.002).eta[2];
    assert!((roll - -6.10694410917937e-5).abs() < 1e-15, "{roll:e}");
    assert!((heave - -5.5334971119617604e-2).abs() < 1e-13, "{heave:e}");
    let again = run(&p, 3);
    assert_eq!(out, again);
}

#[test]
fn invalid_parameters_are_refused_with_their_name() {
    let cases: Vec<(MruParams, &str)> = vec![
        (
            MruParams {
                output_interval: 0,
                ..MruParams::default()
            },
            "mru.output_interval",
        ),
        (
            MruParams {
                roll_pitch: Noise {
                    std: -1.0,
                    tau: 1.0,
                },
                ..MruParams::default()
            },
            "mru.roll_pitch.std",
        ),
        (
            MruParams {
                yaw: Noise { std: 0.1, tau: 0.0 },
                ..MruParams::default()
            },
            "mru.yaw.tau",
        ),
        (
            MruParams {
                dropouts: vec![(2.0, 1.0)],
                ..MruParams::default()
            },
            "mru.dropouts[0]",
        ),
        (
            MruParams {
                heave: HeaveNoise {
                    rel_std: f64::NAN,
                    ..HeaveNoise::ZERO
                },
                ..MruParams::default()
            },
            "mru.heave.rel_std",
        ),
    ];
    for (p, key) in cases {
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
        // And sampling with them does not panic.
        let mut s = MruState::new(&p);
        let (o, _) = s.sample(&p, 0, 0.001, &truth(0.0));
        let _ = o;
    }
}
