//! Writing the linear studies: tables (CSV, JSON), figures (PNG, SVG) and the page
//! (`report.html`) of the modes and frequency-response studies.

use crate::eig::C64;
use crate::error::Result;
use crate::html::{Cell, Page};
use crate::linstudy::{BodeStudy, ModesStudy, AXES, DOFS};
use crate::modes::Mode;
use crate::output::{self, num, opt, text};
use crate::plot::{Figure, Kind, Panel, Series, GREY, PALETTE, RED};
use std::path::Path;

/// Unit of the tip error per unit of vessel motion on `dof` (SI).
pub fn gain_unit(dof: usize) -> &'static str {
    if dof < 3 {
        "m/m"
    } else {
        "m/rad"
    }
}

/// Continuous phase [deg] along a frequency response.
pub fn unwrap_deg(h: &[C64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(h.len());
    let mut prev: Option<f64> = None;
    for z in h {
        let mut p = z.arg().to_degrees();
        if let Some(q) = prev {
            while p - q > 180.0 {
                p -= 360.0;
            }
            while p - q < -180.0 {
                p += 360.0;
            }
        }
        prev = Some(p);
        out.push(p);
    }
    out
}

fn mode_rows(modes: &[Mode]) -> Vec<Vec<String>> {
    modes
        .iter()
        .map(|m| {
            vec![
                num(m.f_n_hz),
                num(m.f_d_hz),
                num(m.damping),
                num(m.re),
                num(m.im),
                num(m.time_constant_s),
                text(&m.label()),
            ]
        })
        .collect()
}

const MODE_HEADER: [&str; 7] = [
    "natural frequency [Hz]",
    "damped frequency [Hz]",
    "damping ratio [-]",
    "real part [1/s]",
    "imaginary part [rad/s]",
    "time constant [s]",
    "participating states (share)",
];

/// Oscillating modes and the slowest real ones shown in the page (all are in the CSV).
fn shown(modes: &[Mode]) -> impl Iterator<Item = &Mode> {
    modes
        .iter()
        .filter(|m| m.f_n_hz > 0.0 || m.re.abs() < 100.0)
}

fn mode_table(page: &mut Page, modes: &[Mode]) {
    let rows: Vec<Vec<Cell>> = shown(modes)
        .map(|m| {
            vec![
                Cell::N(format!("{:.4}", m.f_n_hz)),
                Cell::N(format!("{:.4}", m.f_d_hz)),
                Cell::N(format!("{:.4}", m.damping)),
                Cell::N(format!("{:.4e}", m.re)),
                Cell::T(m.label()),
            ]
        })
        .collect();
    page.table(
        &[
            "f_n [Hz]",
            "f_d [Hz]",
            "damping ζ [-]",
            "Re λ [1/s]",
            "participating states",
        ],
        &rows,
    );
}

fn mode_map(modes: &[(&str, &[Mode])]) -> Figure {
    let mut p = Panel {
        title: "Oscillating modes: damping ratio against natural frequency".into(),
        x_label: "natural frequency [Hz]".into(),
        y_label: "damping ratio ζ [-]".into(),
        x_log: true,
        ..Default::default()
    };
    for (k, (name, ms)) in modes.iter().enumerate() {
        p.series.push(Series {
            label: (*name).into(),
            color: PALETTE[k],
            kind: Kind::Markers,
            points: ms
                .iter()
                .filter(|m| m.f_n_hz > 0.0)
                .map(|m| (m.f_n_hz, m.damping))
                .collect(),
        });
    }
    Figure {
        stem: "modes_map".into(),
        title: "Modes".into(),
        panels: vec![p],
    }
}

/// Writes the modes study into `dir`: `modes_plant.csv`, `modes_closed_loop.csv`,
/// `checks.csv`, `modes.json`, `state_space.json`, figures, `report.html`.
pub fn write_modes(dir: &Path, s: &ModesStudy) -> Result<()> {
    output::write(
        dir,
        "modes_plant.csv",
        output::csv(&MODE_HEADER, &mode_rows(&s.plant)).as_bytes(),
    )?;
    output::write(
        dir,
        "modes_closed_loop.csv",
        output::csv(&MODE_HEADER, &mode_rows(&s.closed_loop)).as_bytes(),
    )?;
    let check_rows: Vec<Vec<String>> = s
        .checks
        .iter()
        .map(|c| {
            vec![
                text(&c.name),
                num(c.closed_form_hz),
                num(c.linear_hz),
                num(c.linear_damped_hz),
                num(c.linear_damping),
                num(100.0 * c.closed_form_error),
                opt(c.ringing_hz),
                opt(c.ringing_damping),
                opt(c.ringing_error.map(|e| 100.0 * e)),
                text(&c.closed_form),
            ]
        })
        .collect();
    output::write(
        dir,
        "checks.csv",
        output::csv(
            &[
                "mode",
                "closed form [Hz]",
                "linear natural frequency [Hz]",
                "linear damped frequency [Hz]",
                "linear damping ratio [-]",
                "linear vs closed form [%]",
                "ringing frequency [Hz]",
                "ringing damping ratio [-]",
                "ringing vs linear damped [%]",
                "closed form",
            ],
            &check_rows,
        )
        .as_bytes(),
    )?;
    output::write_json(dir, "modes.json", s)?;
    let mat = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
            .collect()
    };
    let pl = &s.plant_linear;
    let ss = serde_json::json!({
        "description": "plant linearised at the operating point: dx/dt = A x + B u + E0 eta + E1 deta + E2 ddeta, tip error (walkway x, y, z) = C_tip x + D_tip eta, encoders = C_enc x; SI, states as named; u = valve commands (luffing, telescoping, slewing) [-]; eta = vessel motion (surge, sway, heave [m], roll, pitch, yaw [rad])",
        "point": s.point,
        "brakes": s.brakes,
        "states": pl.names,
        "x0": pl.x0,
        "u0": pl.u0,
        "f0": pl.f0,
        "a": mat(&pl.a),
        "b": mat(&pl.b),
        "e0": mat(&pl.e[0]),
        "e1": mat(&pl.e[1]),
        "e2": mat(&pl.e[2]),
        "c_tip": mat(&pl.c_tip),
        "d_tip": mat(&pl.d_tip),
        "c_enc": mat(&pl.c_enc),
        "controller": {
            "description": "PLC scan map: xi' = a xi + b_y y + b_m m, v = c xi + d_y y + d_m m; xi = PID memories, y = encoders, m = MRU (eta, deta), v = computed set points",
            "memories": s.sampled.ctrl.names,
            "a": mat(&s.sampled.ctrl.a),
            "b_y": mat(&s.sampled.ctrl.b_y),
            "b_m": mat(&s.sampled.ctrl.b_m),
            "c": mat(&s.sampled.ctrl.c),
            "d_y": mat(&s.sampled.ctrl.d_y),
            "d_m": mat(&s.sampled.ctrl.d_m),
        },
        "closed_loop": {
            "description": "one-scan map of the sampled closed loop (describing-function plant, brakes released) in balanced plant coordinates x = D x~ (D = scale), then the controller memories and the output latency queue",
            "period_s": s.sampled.period,
            "states": s.sampled.names,
            "scale": s.sampled.scale.iter().copied().collect::<Vec<f64>>(),
            "map": mat(&s.sampled.closed_map()),
        }
    });
    output::write_json(dir, "state_space.json", &ss)?;

    let mut page = Page::new(&format!("Modes — {}", s.point));
    page.p(&format!(
        "Operating point: {}. Plant linearised by central differences of the right-hand side (brakes {}); closed loop: the plant's describing-function linearisation with the brakes released, sampled at the PLC's scan with its output latency and zero-order hold, with the linearised scan map (docs/studies.md).",
        s.point,
        match s.brakes {
            crate::linear::Brakes::AsIs => "as at the operating point",
            crate::linear::Brakes::Released => "released",
            crate::linear::Brakes::Applied => "applied",
        }
    ));
    page.h2("checks", "Characteristic modes: closed forms and ringing");
    let rows: Vec<Vec<Cell>> = s
        .checks
        .iter()
        .map(|c| {
            vec![
                Cell::T(c.name.clone()),
                Cell::N(format!("{:.4}", c.closed_form_hz)),
                Cell::N(format!("{:.4}", c.linear_hz)),
                Cell::N(format!("{:+.2}", 100.0 * c.closed_form_error)),
                Cell::N(format!("{:.4}", c.linear_damped_hz)),
                Cell::N(c.ringing_hz.map_or("–".into(), |f| format!("{f:.4}"))),
                Cell::N(
                    c.ringing_error
                        .map_or("–".into(), |e| format!("{:+.2}", 100.0 * e)),
                ),
                Cell::N(format!("{:.3}", c.linear_damping)),
                Cell::N(c.ringing_damping.map_or("–".into(), |z| format!("{z:.3}"))),
                Cell::T(c.closed_form.clone()),
            ]
        })
        .collect();
    page.table(
        &[
            "mode",
            "closed form [Hz]",
            "linear f_n [Hz]",
            "Δ [%]",
            "linear f_d [Hz]",
            "ringing [Hz]",
            "Δ [%]",
            "linear ζ",
            "ringing ζ",
            "closed form",
        ],
        &rows,
    );
    for n in &s.notes {
        page.p(n);
    }
    page.h2("plant", "Plant modes at the operating point");
    mode_table(&mut page, &s.plant);
    page.h2("loop", "Modes of the sampled closed loop");
    page.p(&format!(
        "Largest multiplier of the one-scan map |μ| = {:.6} ({}).",
        s.closed_loop_max_multiplier,
        if s.closed_loop_max_multiplier < 1.0 {
            "stable"
        } else {
            "not stable"
        }
    ));
    mode_table(&mut page, &s.closed_loop);
    page.h2("figures", "Figures");
    let fig = mode_map(&[
        ("plant (rest)", &s.plant),
        ("sampled closed loop", &s.closed_loop),
    ]);
    page.figure(&output::write_figure(dir, &fig)?);
    for r in &s.ringing {
        let mut p = Panel {
            title: format!(
                "{}: step of {} m/s² on {} at t = 0 (AMC off), {} minus its final value",
                r.test.name,
                r.test.acceleration,
                DOFS[r.test.dof],
                match r.test.probe {
                    crate::ringing::Probe::CapPressure => "cap pressure [bar]",
                    crate::ringing::Probe::Stroke => "stroke [mm]",
                    _ => "hook position [mm]",
                }
            ),
            x_label: "time after the step [s]".into(),
            y_label: match r.test.probe {
                crate::ringing::Probe::CapPressure => "Δp [bar]".into(),
                _ => "Δ [mm]".into(),
            },
            ..Default::default()
        };
        let scale = if r.test.probe == crate::ringing::Probe::CapPressure {
            1e-5
        } else {
            1e3
        };
        p.series.push(Series {
            label: "full model".into(),
            color: PALETTE[0],
            kind: Kind::Line,
            points: r.record.iter().map(|&(t, v)| (t, v * scale)).collect(),
        });
        p.notes = r
            .components
            .iter()
            .filter(|c| c.f_hz > 0.0)
            .take(4)
            .map(|c| format!("matrix pencil: {:.4} Hz, ζ {:.3}", c.f_hz, c.damping))
            .collect();
        let fig = Figure {
            stem: format!("ringing_{}", r.test.name.replace(' ', "_")),
            title: format!("Ringing of the full model: {}", r.test.name),
            panels: vec![p],
        };
        page.figure(&output::write_figure(dir, &fig)?);
    }
    page.h2("files", "Files");
    page.p("modes_plant.csv, modes_closed_loop.csv (every mode), checks.csv, modes.json, state_space.json (A, B, E, C, D, the scan map and the closed loop's one-scan map), modes_map.png/svg, ringing_*.png/svg.");
    output::write(dir, "report.html", page.finish().as_bytes())?;
    Ok(())
}

fn bode_figure(s: &BodeStudy, dof: usize) -> Figure {
    let r = &s.tip[dof];
    let rot = dof >= 3;
    let (unit, scale) = if rot { ("m/deg", 1.0f64.to_radians()) } else { ("m/m", 1.0) };
    let mut gain = Panel {
        title: format!("Gain: tip error per unit {}", DOFS[dof]),
        x_label: "frequency [Hz]".into(),
        y_label: format!("|ε| [{unit}]"),
        x_log: true,
        y_log: true,
        ..Default::default()
    };
    let mut phase = Panel {
        title: "Phase (tip error against the motion)".into(),
        x_label: "frequency [Hz]".into(),
        y_label: "phase [deg]".into(),
        x_log: true,
        ..Default::default()
    };
    for k in 0..3 {
        let h: Vec<C64> = r.response[k].iter().map(|&(a, b)| C64::new(a, b)).collect();
        let peak = h.iter().map(|z| z.norm()).fold(0.0, f64::max);
        if peak == 0.0 {
            continue;
        }
        let ph = unwrap_deg(&h);
        gain.series.push(Series {
            label: format!("{} (linear)", AXES[k]),
            color: PALETTE[k],
            kind: Kind::Line,
            points: s.freqs.iter().zip(&h).map(|(&f, z)| (f, z.norm() * scale)).collect(),
        });
        phase.series.push(Series {
            label: format!("{} (linear)", AXES[k]),
            color: PALETTE[k],
            kind: Kind::Line,
            points: s.freqs.iter().copied().zip(ph).collect(),
        });
    }
    if let Some(sw) = s.sweep.as_ref().filter(|sw| sw.spec.dof == dof) {
        let k = sw.axis;
        gain.series.push(Series {
            label: format!("{} (sine sweep of the full model)", AXES[k]),
            color: PALETTE[k],
            kind: Kind::Markers,
            points: sw.points.iter().map(|p| (p.f_hz, p.h(k).norm() * scale)).collect(),
        });
        // the sweep's phase on the branch of the linear curve at its frequency
        let lin: Vec<C64> = s.tip[dof].response[k].iter().map(|&(a, b)| C64::new(a, b)).collect();
        let lin_ph = unwrap_deg(&lin);
        let pts = sw
            .points
            .iter()
            .map(|p| {
                let i = s
                    .freqs
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - p.f_hz).abs().total_cmp(&(b.1 - p.f_hz).abs()))
                    .map_or(0, |x| x.0);
                let mut ph = p.h(k).arg().to_degrees();
                while ph - lin_ph[i] > 180.0 {
                    ph -= 360.0;
                }
                while ph - lin_ph[i] < -180.0 {
                    ph += 360.0;
                }
                (p.f_hz, ph)
            })
            .collect();
        phase.series.push(Series {
            label: format!("{} (sine sweep)", AXES[k]),
            color: PALETTE[k],
            kind: Kind::Markers,
            points: pts,
        });
    }
    gain.notes.push(format!(
        "sampled closed loop, fundamental; Nyquist {:.2} Hz",
        s.nyquist_hz
    ));
    Figure {
        stem: format!("bode_{}", DOFS[dof]),
        title: format!("Tip error in walkway axes per unit vessel {}", DOFS[dof]),
        panels: vec![gain, phase],
    }
}

fn loop_figure(s: &BodeStudy, k: usize) -> Figure {
    let l = &s.loops[k];
    let f: Vec<f64> = s.freqs.iter().copied().filter(|&f| f < s.nyquist_hz).collect();
    let h: Vec<C64> = l.transfer.iter().map(|&(a, b)| C64::new(a, b)).collect();
    let mut gain = Panel {
        title: format!("{} loop: |L|", l.name),
        x_label: "frequency [Hz]".into(),
        y_label: "|L| [dB]".into(),
        x_log: true,
        ..Default::default()
    };
    gain.series.push(Series {
        label: "loop transfer".into(),
        color: PALETTE[0],
        kind: Kind::Line,
        points: f.iter().zip(&h).map(|(&f, z)| (f, 20.0 * z.norm().log10())).collect(),
    });
    gain.hlines.push((0.0, "0 dB".into(), GREY));
    let mut phase = Panel {
        title: format!("{} loop: arg L", l.name),
        x_label: "frequency [Hz]".into(),
        y_label: "phase [deg]".into(),
        x_log: true,
        ..Default::default()
    };
    phase.series.push(Series {
        label: "loop transfer".into(),
        color: PALETTE[0],
        kind: Kind::Line,
        points: f.iter().copied().zip(unwrap_deg(&h)).collect(),
    });
    phase.hlines.push((-180.0, "−180°".into(), GREY));
    let m = &l.margins;
    if let Some(fc) = m.gain_crossover_hz {
        gain.vlines.push((fc, format!("gain crossover {fc:.3} Hz"), RED));
        phase.vlines.push((fc, format!("phase margin {:.1}°", m.phase_deg.unwrap_or(f64::NAN)), RED));
    }
    if let Some(fp) = m.phase_crossover_hz {
        gain.vlines.push((fp, format!("gain margin {:.1} dB at {fp:.3} Hz", m.gain_db.unwrap_or(f64::NAN)), PALETTE[1]));
    }
    Figure {
        stem: format!("loop_{}", l.name),
        title: format!("Loop transfer of the {} axis (loop cut at its applied set point)", l.name),
        panels: vec![gain, phase],
    }
}

/// Writes the frequency-response study into `dir`: `bode.csv`, `loops.csv`, `margins.csv`,
/// `bode.json`, `sweep.csv` (with a sweep), figures, `report.html`.
pub fn write_bode(dir: &Path, s: &BodeStudy) -> Result<()> {
    let mut rows = Vec::new();
    for r in &s.tip {
        for k in 0..3 {
            let h: Vec<C64> = r.response[k].iter().map(|&(a, b)| C64::new(a, b)).collect();
            let ph = unwrap_deg(&h);
            for (i, &f) in s.freqs.iter().enumerate() {
                rows.push(vec![
                    num(f),
                    r.name.clone(),
                    ["x", "y", "z"][k].into(),
                    num(h[i].norm()),
                    gain_unit(r.dof).into(),
                    num(ph[i]),
                    num(h[i].re),
                    num(h[i].im),
                ]);
            }
        }
    }
    output::write(
        dir,
        "bode.csv",
        output::csv(
            &[
                "frequency [Hz]",
                "vessel motion",
                "walkway axis",
                "gain [SI]",
                "gain unit",
                "phase [deg]",
                "real [SI]",
                "imaginary [SI]",
            ],
            &rows,
        )
        .as_bytes(),
    )?;
    let mut lrows = Vec::new();
    for l in &s.loops {
        let h: Vec<C64> = l.transfer.iter().map(|&(a, b)| C64::new(a, b)).collect();
        let ph = unwrap_deg(&h);
        for (i, z) in h.iter().enumerate() {
            lrows.push(vec![
                l.name.clone(),
                num(s.freqs[i]),
                num(20.0 * z.norm().log10()),
                num(ph[i]),
            ]);
        }
    }
    output::write(
        dir,
        "loops.csv",
        output::csv(&["axis", "frequency [Hz]", "gain [dB]", "phase [deg]"], &lrows).as_bytes(),
    )?;
    let mrows: Vec<Vec<String>> = s
        .loops
        .iter()
        .map(|l| {
            let m = &l.margins;
            vec![
                l.name.clone(),
                opt(m.gain_db),
                opt(m.phase_crossover_hz),
                opt(m.phase_deg),
                opt(m.gain_crossover_hz),
                opt(m.delay_s),
            ]
        })
        .collect();
    output::write(
        dir,
        "margins.csv",
        output::csv(
            &[
                "axis",
                "gain margin [dB]",
                "phase crossover [Hz]",
                "phase margin [deg]",
                "gain crossover [Hz]",
                "delay margin [s]",
            ],
            &mrows,
        )
        .as_bytes(),
    )?;
    output::write_json(dir, "bode.json", s)?;
    if let Some(sw) = &s.sweep {
        let rows: Vec<Vec<String>> = sw
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let h = p.h(sw.axis);
                let l = C64::new(sw.linear[i].0, sw.linear[i].1);
                vec![
                    num(p.f_hz),
                    num(h.norm()),
                    num(h.arg().to_degrees()),
                    num(l.norm()),
                    num(l.arg().to_degrees()),
                    num(sw.gain_error_db[i]),
                    num(sw.phase_error_deg[i]),
                    num(p.duration_s),
                ]
            })
            .collect();
        output::write(
            dir,
            "sweep.csv",
            output::csv(
                &[
                    "frequency [Hz]",
                    "sweep gain [SI]",
                    "sweep phase [deg]",
                    "linear gain [SI]",
                    "linear phase [deg]",
                    "gain difference [dB]",
                    "phase difference [deg]",
                    "simulated [s]",
                ],
                &rows,
            )
            .as_bytes(),
        )?;
    }

    let mut page = Page::new(&format!("Frequency responses and margins — {}", s.point));
    page.p(&format!(
        "Operating point: {}. The tip error's fundamental in walkway axes per unit vessel motion, from the sampled closed loop (describing-function linearisation of the plant, brakes released, the linearised PLC scan map with its latency and hold; docs/studies.md). Closed loop one-scan multipliers up to |μ| = {:.6}.",
        s.point, s.closed_loop_max_multiplier
    ));
    page.h2("margins", "Loop margins per axis");
    let rows: Vec<Vec<Cell>> = s
        .loops
        .iter()
        .map(|l| {
            let m = &l.margins;
            let f = |v: Option<f64>, d: usize| v.map_or("–".into(), |x| format!("{x:.d$}"));
            vec![
                Cell::T(l.name.clone()),
                Cell::N(f(m.gain_db, 2)),
                Cell::N(f(m.phase_crossover_hz, 3)),
                Cell::N(f(m.phase_deg, 2)),
                Cell::N(f(m.gain_crossover_hz, 3)),
                Cell::N(f(m.delay_s, 3)),
            ]
        })
        .collect();
    page.table(
        &[
            "axis",
            "gain margin [dB]",
            "at [Hz]",
            "phase margin [deg]",
            "at [Hz]",
            "delay margin [s]",
        ],
        &rows,
    );
    if let Some(sw) = &s.sweep {
        page.h2("sweep", "Linear response against sine sweeps of the full model");
        page.p(&format!(
            "{} amplitude {} {} per frequency, {} compared.",
            DOFS[sw.spec.dof],
            if sw.spec.dof >= 3 {
                format!("{:.3}", sw.spec.amplitude.to_degrees())
            } else {
                format!("{:.3}", sw.spec.amplitude)
            },
            if sw.spec.dof >= 3 { "deg" } else { "m" },
            AXES[sw.axis]
        ));
        let rows: Vec<Vec<Cell>> = sw
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                vec![
                    Cell::N(format!("{:.4}", p.f_hz)),
                    Cell::N(format!("{:.5}", p.h(sw.axis).norm())),
                    Cell::N(format!(
                        "{:.5}",
                        C64::new(sw.linear[i].0, sw.linear[i].1).norm()
                    )),
                    Cell::N(format!("{:+.2}", sw.gain_error_db[i])),
                    Cell::N(format!("{:+.2}", sw.phase_error_deg[i])),
                ]
            })
            .collect();
        page.table(
            &[
                "frequency [Hz]",
                &format!("sweep [{}]", gain_unit(sw.spec.dof)),
                &format!("linear [{}]", gain_unit(sw.spec.dof)),
                "Δ gain [dB]",
                "Δ phase [deg]",
            ],
            &rows,
        );
    }
    page.h2("bode", "Tip error per vessel motion");
    for dof in 0..s.tip.len() {
        page.figure(&output::write_figure(dir, &bode_figure(s, dof))?);
    }
    page.h2("loops", "Loop transfers");
    for k in 0..s.loops.len() {
        page.figure(&output::write_figure(dir, &loop_figure(s, k))?);
    }
    page.h2("files", "Files");
    page.p("bode.csv (every motion, axis and frequency), loops.csv, margins.csv, bode.json, sweep.csv (with a sweep), bode_*.png/svg, loop_*.png/svg.");
    output::write(dir, "report.html", page.finish().as_bytes())?;
    Ok(())
}
