//! Automatic responses of the PLC (docs/model.md §Envelope and automatic responses) on the
//! built-in gangway: an MRU dropout longer than the timeout stops AMC with a linear set-point
//! ramp; a telescoping alarm with the `retract` response stops, retracts to the storage stroke
//! through the low-speed zone, and holds.

use gw_core::control::safety::{Action, Level, Signal};
use gw_core::control::supervisor::Mode;
use gw_verify::{quayside_model, run};

#[test]
fn mru_dropout_longer_than_the_timeout_stops_amc_smoothly() {
    let (t_drop, t_back) = (10.0, 12.0);
    let m = quayside_model("13100", |sc| {
        sc.duration = 16.0;
        sc.mru = Some(gw_scenario::scenario::MruSpec {
            kongsberg_mru5: false,
            output_interval: sc.dt,
            latency: 0.0,
            seed: 1,
            dropouts: vec![(t_drop, t_back)],
            roll_pitch_noise: None,
            heave_noise: None,
        });
    });
    let sup = m.plc.supervisor;
    let timeout = m.plc.safety.mru_timeout;
    let scan = m.scan_time();
    let mut samples = Vec::new();
    let d = run(&m, 1, |d, o| {
        let u = d.plc.log.total;
        samples.push((
            o.time,
            [u.luff, u.tls],
            d.plc.log.supervisor_mode,
            d.plc.log.amc_active,
        ));
    });
    let ev: Vec<_> = d
        .plc
        .safety
        .events
        .iter()
        .filter(|e| e.signal == Signal::Mru)
        .collect();
    assert_eq!(ev.len(), 3, "{ev:?}");
    // warning at the first scan in the dropout, alarm at the first scan `timeout` later
    assert_eq!(ev[0].level, Level::Warning);
    assert!(ev[0].time >= t_drop && ev[0].time < t_drop + scan, "{ev:?}");
    assert_eq!(ev[1].level, Level::Alarm);
    let dt_alarm = ev[1].time - ev[0].time;
    assert!(
        dt_alarm >= timeout - 1e-9 && dt_alarm < timeout + scan,
        "alarm {dt_alarm} s after the warning"
    );
    assert_eq!(ev[2].level, Level::Normal);
    assert!(ev[2].time >= t_back && ev[2].time < t_back + scan);
    // one response: stop, caused by the MRU, at the alarm
    let r = &d.plc.safety.responses;
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(
        (r[0].action, r[0].cause, r[0].time),
        (Action::Stop, Signal::Mru, ev[1].time)
    );
    // the ramp: from the last set point before the stop, linearly to zero over stop_time
    let t0 = ev[1].time;
    // (a sample at t shows the scan of the step that ended at t, so at or before t − dt)
    let dt = m.opt.dt;
    let u0 = samples
        .iter()
        .rev()
        .find(|s| s.0 - dt < t0 - 1e-9)
        .map(|s| s.1)
        .unwrap();
    assert!(
        u0[0].abs() > 0.05,
        "the luffing set point was moving: {u0:?}"
    );
    for &(t, u, mode, amc) in samples.iter().filter(|s| s.0 - dt >= t0 - 1e-9) {
        let ts = t0 + ((t - dt - t0) / scan + 1e-9).floor() * scan;
        let f = (1.0 - (ts - t0) / sup.stop_time).max(0.0);
        for k in 0..2 {
            assert!(
                (u[k] - u0[k] * f).abs() < 1e-9,
                "t {t}: {u:?} vs {:?}·{f}",
                u0
            );
        }
        assert!(!amc);
        let want = if ts - t0 < sup.stop_time - 1e-9 {
            Mode::Stopping
        } else {
            Mode::Stopped
        };
        assert_eq!(mode, want.code(), "t {t}");
    }
    // latched: still stopped after the MRU recovered
    assert_eq!(d.plc.supervisor.mode, Mode::Stopped);
    assert!(d.plc.ref_point.is_some());
}

#[test]
fn telescoping_alarm_retracts_to_the_storage_stroke_and_holds() {
    // sway toward port makes the telescope retract: 5 m − 4.5 m·sin(2πt/30 s) runs through the
    // 1.15 m alarm limit at ≈4.9 s
    let mut m = quayside_model("11100", |sc| {
        sc.duration = 20.0;
        sc.excitation = gw_verify::sine(1, 4.5, 30.0);
    });
    m.plc.supervisor.responses.position = Action::Retract;
    let sup = m.plc.supervisor;
    let v_retract = -sup.retract_setpoint * m.tls_drive.max_speed;
    let mut strokes = Vec::new();
    let d = run(&m, 10, |d, o| {
        strokes.push((o.time, d.plc_inputs(&m).tls, d.plc.log.supervisor_mode));
    });
    let r = &d.plc.safety.responses;
    assert!(
        r.iter()
            .any(|e| e.action == Action::Retract && e.cause == Signal::Telescoping),
        "{r:?}"
    );
    let t_alarm = r[0].time;
    assert!((4.0..6.0).contains(&t_alarm), "alarm at {t_alarm} s");
    assert_eq!(d.plc.supervisor.mode, Mode::Retracted);
    let t_done = strokes
        .iter()
        .find(|s| s.2 == Mode::Retracted.code())
        .map(|s| s.0)
        .unwrap();
    // held afterwards: at (or just past, by the output latency and drive delay at ≤ the retract
    // speed) the storage stroke, and still
    let after: Vec<f64> = strokes
        .iter()
        .filter(|s| s.0 > t_done + 0.5)
        .map(|s| s.1)
        .collect();
    assert!(!after.is_empty());
    let lag = 0.2; // s: one scan of latency + the drive delay, generously
    for &s in &after {
        assert!(
            s <= sup.retract_stroke && s > sup.retract_stroke - v_retract * lag,
            "stroke {s} m"
        );
        assert!(
            (s - after[0]).abs() < 1e-3,
            "not holding: {s} vs {}",
            after[0]
        );
    }
    // never beyond the working limit, and the retraction is no faster than the retract speed
    assert!(strokes.iter().all(|s| s.1 > m.plc.tls_limits[0]));
    let retracting: Vec<_> = strokes
        .iter()
        .filter(|s| s.2 == Mode::Retracting.code())
        .collect();
    assert!(retracting.len() > 10);
    // on average at the retract speed (the hydraulic winch: its valve passes 1 % over the rated
    // flow, and the meter-out compensators let an overrunning load run up to 5 % faster); the
    // drum/rope mode rings briefly at the start
    let (a, b) = (retracting[0], retracting[retracting.len() - 1]);
    let v_mean = (b.1 - a.1) / (b.0 - a.0);
    assert!(
        v_mean > -v_retract * 1.07 && v_mean < -v_retract * 0.8,
        "retracting at {v_mean} m/s on average"
    );
    for w in retracting.windows(2) {
        let v = (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
        assert!(v > -v_retract * 1.5, "retracting at {v} m/s");
    }
}
