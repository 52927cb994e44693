//! Running a scenario: compile, step, record, summarise, plot — all outputs staged in a
//! temporary directory and moved into place only when everything succeeded.

use gw_core::signals::{self, SignalInfo};
use gw_core::stats::RunStats;
use gw_core::{Data, Model};
use gw_record::{ChannelInfo, CsvSink, MemorySink, MultiSink, ParquetSink, Sink};
use gw_scenario::Scenario;
use serde_json::{json, Value};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a command failed.
pub enum Failure {
    /// Bad input file, key or test id.
    Input(gw_scenario::Error),
    /// Numerical trouble while stepping.
    Simulation(gw_core::Error),
    /// Could not write outputs.
    Output(String),
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Input(e) => write!(f, "{e}"),
            Failure::Simulation(e) => write!(f, "{e}"),
            Failure::Output(e) => write!(f, "{e}"),
        }
    }
}

/// Command-line options of a run.
pub struct Options {
    /// Override the scenario's log format (true = Parquet).
    pub parquet: Option<bool>,
    /// Render plots.
    pub plots: bool,
    /// Quiet terminal.
    pub quiet: bool,
}

/// Writes `text` and a newline to stdout, ignoring a closed pipe (`gangway ... | head`).
pub fn say(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    let _ = o
        .write_all(text.as_bytes())
        .and_then(|()| o.write_all(b"\n"));
}

fn out_err(e: impl fmt::Display) -> Failure {
    Failure::Output(e.to_string())
}

/// `gangway scenario check`.
pub fn check(path: &Path) -> Result<(), Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Failure::Input(
            gw_scenario::FileError {
                file: path.display().to_string(),
                line: 0,
                key: "(file)".into(),
                message: format!("cannot read: {e}"),
            }
            .into(),
        )
    })?;
    let is_params = text
        .lines()
        .any(|l| l.trim_start().starts_with("[gangway]"));
    if is_params {
        let d = gw_scenario::doc::Doc::read(path).map_err(|e| Failure::Input(e.into()))?;
        let gw = gw_scenario::params::gangway(&d).map_err(|e| Failure::Input(e.into()))?;
        d.check_unused().map_err(|e| Failure::Input(e.into()))?;
        say(&format!(
            "{}: valid parameter file for {}",
            path.display(),
            gw.name
        ));
    } else {
        let sc = gw_scenario::scenario::read(path).map_err(Failure::Input)?;
        let m = sc.compile().map_err(Failure::Input)?;
        say(&format!(
            "{}: valid scenario `{}`: {} s, step {} ms, {} states, mode {:?}",
            path.display(),
            sc.name,
            sc.duration,
            sc.dt * 1e3,
            m.n_states,
            m.mode
        ));
    }
    Ok(())
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn channels(table: &[SignalInfo]) -> Vec<ChannelInfo> {
    table
        .iter()
        .map(|s| ChannelInfo::new(s.name.clone(), s.display_unit, s.description))
        .collect()
}

/// Runs a scenario into `out`.
pub fn execute(mut sc: Scenario, out: &Path, opt: &Options) -> Result<(), Failure> {
    if let Some(p) = opt.parquet {
        sc.output.parquet = p;
    }
    if !opt.plots {
        sc.output.plots = false;
    }
    let model = sc.compile().map_err(Failure::Input)?;
    let model_json = serde_json::to_string(&model).map_err(out_err)?;
    let hash = format!("{:016x}", fnv1a(model_json.as_bytes()));
    let out_existed = out.exists();
    std::fs::create_dir_all(out).map_err(|e| {
        out_err(format!(
            "cannot create output directory {}: {e}",
            out.display()
        ))
    })?;
    let staging = out.join(format!(".staging-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging)
        .map_err(|e| out_err(format!("cannot create {}: {e}", staging.display())))?;
    let result = simulate(&sc, &model, &hash, &staging, opt);
    match result {
        Ok((summary_text, files)) => {
            for f in &files {
                let dst = out.join(f);
                if let Some(parent) = dst.parent() {
                    std::fs::create_dir_all(parent).map_err(out_err)?;
                }
                std::fs::rename(staging.join(f), &dst).map_err(|e| {
                    out_err(format!(
                        "cannot move {} into {}: {e}",
                        f.display(),
                        out.display()
                    ))
                })?;
            }
            let _ = std::fs::remove_dir_all(&staging);
            if !opt.quiet {
                say(&summary_text);
                say(&format!("outputs in {}", out.display()));
            }
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            if !out_existed {
                // the run created the directory: leave nothing behind (remove_dir only
                // removes it if it is still empty)
                let _ = std::fs::remove_dir(out);
            }
            Err(e)
        }
    }
}

fn simulate(
    sc: &Scenario,
    m: &Model,
    hash: &str,
    dir: &Path,
    opt: &Options,
) -> Result<(String, Vec<PathBuf>), Failure> {
    let wall = Instant::now();
    let mut d = Data::new(m).map_err(Failure::Simulation)?;
    let o = signals::outputs(m, &mut d);
    let table = signals::table(m, &d, &o);
    let chans = channels(&table);
    let meta = json!({
        "tool": "gangway",
        "version": env!("CARGO_PKG_VERSION"),
        "scenario": sc.name,
        "origin": sc.origin,
        "scenario_hash": hash,
        "seed": {
            "sea_state": sc.sea_check.as_ref().map(|c| c.seed),
            "mru": sc.mru.as_ref().map(|m| m.seed),
        },
        "mode": format!("{:?}", m.mode),
        "dt_s": m.opt.dt,
        "scan_time_s": m.scan_time(),
        "log_interval_s": m.opt.dt * m.opt.log_every as f64,
        "duration_s": m.opt.duration,
        "states": m.n_states,
        "channels": table.iter().map(|s| json!({"name": s.name, "key": s.key, "unit": s.display_unit, "si_unit": s.unit, "scale_from_si": s.scale, "description": s.description})).collect::<Vec<_>>(),
    });
    let log_name = if sc.output.parquet {
        "log.parquet"
    } else {
        "log.csv"
    };
    let mut memory = MemorySink::with_max_rows(20_000);
    let mut files: Vec<PathBuf> = vec![PathBuf::from(log_name)];
    {
        let file_sink: Box<dyn Sink> = if sc.output.parquet {
            Box::new(
                ParquetSink::create(dir.join(log_name))
                    .map_err(out_err)?
                    .with_run_metadata(meta.to_string()),
            )
        } else {
            Box::new(CsvSink::create(dir.join(log_name)).map_err(out_err)?)
        };
        let mut sinks = MultiSink::new();
        sinks.push(file_sink);
        if sc.output.plots {
            sinks.push(&mut memory);
        }
        sinks.begin(&chans).map_err(out_err)?;
        let n = (m.opt.duration / m.opt.dt).round() as u64;
        let mut stats = RunStats::new(m.opt.dt * m.opt.log_every as f64);
        let mut vals = Vec::with_capacity(chans.len());
        let mut record =
            |d: &mut Data, stats: &mut RunStats, sinks: &mut MultiSink| -> Result<(), Failure> {
                let o = signals::outputs(m, d);
                signals::audit(d, &o);
                stats.update(m, d, &o);
                signals::values(m, d, &o, &mut vals);
                if let Some((i, _)) = vals.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(Failure::Simulation(gw_core::Error::Diverged {
                        time: d.time,
                        signal: table[i].name.clone(),
                        reason: "output is NaN or infinite".into(),
                    }));
                }
                sinks.row(&vals).map_err(out_err)
            };
        gw_core::step_begin(m, &mut d);
        record(&mut d, &mut stats, &mut sinks)?;
        let mut bar: Option<indicatif::ProgressBar> = None;
        for k in 0..n {
            if k > 0 {
                gw_core::step_begin(m, &mut d);
            }
            gw_core::step_end(m, &mut d).map_err(Failure::Simulation)?;
            if (k + 1) % m.opt.log_every as u64 == 0 {
                record(&mut d, &mut stats, &mut sinks)?;
            }
            if !opt.quiet && k % 2000 == 0 {
                match &bar {
                    Some(b) => b.set_position(k),
                    None if wall.elapsed().as_secs_f64() > 1.0 => {
                        let b = indicatif::ProgressBar::new(n);
                        b.set_style(
                            indicatif::ProgressStyle::with_template(
                                "{spinner} simulating [{bar:40}] {percent:>3}% {msg} eta {eta}",
                            )
                            .expect("static template")
                            .progress_chars("=> "),
                        );
                        b.set_position(k);
                        bar = Some(b);
                    }
                    None => {}
                }
                if let Some(b) = &bar {
                    b.set_message(format!("t = {:.1} s", d.time));
                }
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        sinks.finish().map_err(out_err)?;
        drop(sinks);
        let wall_s = wall.elapsed().as_secs_f64();
        let mut summary = summary_json(m, &d, &stats, wall_s);
        add_statistics(&mut summary, sc, &stats);
        gw_record::write_json_atomic(dir.join("summary.json"), &summary).map_err(out_err)?;
        gw_record::write_json_atomic(dir.join("meta.json"), &meta).map_err(out_err)?;
        files.push("summary.json".into());
        files.push("meta.json".into());
        let text = summary_text(sc, m, &stats, wall_s);
        if sc.output.plots {
            let plots = dir.join("plots");
            std::fs::create_dir_all(&plots).map_err(out_err)?;
            let written = gw_report::render(
                memory.table(),
                &gw_report::standard_views(),
                &plots,
                &[gw_report::Format::Png, gw_report::Format::Svg],
            )
            .map_err(out_err)?;
            for p in written {
                if let Ok(rel) = p.strip_prefix(dir) {
                    files.push(rel.to_path_buf());
                }
            }
        }
        Ok((text, files))
    }
}

fn r(v: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    (v * f).round() / f
}

/// Adds per-signal statistics (mean, std, min, max, most probable maximum, display units) and
/// the sea-state self-check to the summary.
fn add_statistics(summary: &mut Value, sc: &Scenario, s: &RunStats) {
    let deg = 180.0 / std::f64::consts::PI;
    let mut stats = serde_json::Map::new();
    for (t, (name, unit)) in s.tracks.iter().zip(RunStats::TRACKED) {
        let (scale, du) = match unit {
            "rad" => (deg, "deg"),
            "rad/s" => (deg, "deg_per_s"),
            "rad/s2" => (deg, "deg_per_s2"),
            "m/s2" => (1.0, "m_per_s2"),
            "W" => (1e-3, "kw"),
            "Pa" => (1e-5, "bar"),
            "m/s" => (1.0, "m_per_s"),
            _ => (1.0, unit),
        };
        stats.insert(
            format!("{name}_{du}"),
            json!({
                "mean": r(t.mean * scale, 6),
                "std": r(t.std() * scale, 6),
                "min": r(t.min * scale, 6),
                "max": r(t.max * scale, 6),
                "most_probable_max": t.mpm().map(|v| r(v * scale, 6)),
                "upcrossings": t.upcrossings,
            }),
        );
    }
    summary["statistics"] = Value::Object(stats);
    if let Some(c) = &sc.sea_check {
        let std_of = |which: usize| -> serde_json::Map<String, Value> {
            [
                "surge_m",
                "sway_m",
                "heave_m",
                "roll_deg",
                "pitch_deg",
                "yaw_deg",
            ]
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let v = if which == 0 {
                    c.dof_std[k].0
                } else {
                    c.dof_std[k].1
                };
                (
                    n.to_string(),
                    json!(r(v * if k < 3 { 1.0 } else { deg }, 6)),
                )
            })
            .collect()
        };
        summary["sea_state"] = json!({
            "hm0_spectral_m": r(c.hm0_spectral, 5),
            "hm0_record_m": r(c.hm0_record, 5),
            "hm0_relative_error": r((c.hm0_record - c.hm0_spectral) / c.hm0_spectral, 6),
            "worst_variance_relative_error": r(c.worst_variance_error, 6),
            "wave_components": c.components,
            "heave_hm0_record_m": r(4.0 * c.dof_std[2].0, 5),
            "heave_hm0_spectral_m": r(4.0 * c.dof_std[2].1, 5),
            "motion_std_record": std_of(0),
            "motion_std_spectral": std_of(1),
            "rao_reference_point_m": c.reference_point,
        });
    }
}

/// Share of drive `k` in the energy of all three drives (thesis literature split 56/36/8 %).
fn share(s: &RunStats, k: usize) -> f64 {
    let total: f64 = s.drive_energy.iter().sum();
    if total > 0.0 {
        s.drive_energy[k] / total
    } else {
        0.0
    }
}

/// An event value in display units: degrees for angles, bar for pressure, m for the stroke,
/// m/s² for accelerations, s for the MRU (time invalid).
fn event_value(sig: gw_core::control::safety::Signal, v: f64) -> f64 {
    use gw_core::control::safety::Signal;
    match sig {
        Signal::Luffing | Signal::Slewing => v.to_degrees(),
        Signal::SupplyPressure => v / 1e5,
        _ => v,
    }
}

/// Time [s] spent at warning (`level` 0) or alarm (1) per supervised signal, by name.
fn signal_times(d: &Data, m: &Model, level: usize) -> Value {
    let sigs = gw_core::control::safety::SIGNALS;
    Value::Object(
        sigs.iter()
            .zip(d.plc.safety.scans.iter())
            .map(|(s, n)| {
                (
                    s.name().to_string(),
                    json!(r(n[level] as f64 * m.scan_time(), 3)),
                )
            })
            .collect(),
    )
}

fn summary_json(m: &Model, d: &Data, s: &RunStats, wall: f64) -> Value {
    let alarm_events: Vec<Value> = d
        .plc
        .safety
        .events
        .iter()
        .map(|e| {
            json!({
                "time_s": r(e.time, 3),
                "signal": e.signal.name(),
                "level": e.level.name(),
                "value": r(event_value(e.signal, e.value), 4),
            })
        })
        .collect();
    let responses: Vec<Value> = d
        .plc
        .safety
        .responses
        .iter()
        .map(|e| json!({ "time_s": r(e.time, 3), "action": e.action.name(), "cause": e.cause.name() }))
        .collect();
    let deg = 180.0 / std::f64::consts::PI;
    let a = &d.audit;
    let w = s.err_w_rms();
    let mut v = json!({
        "duration_s": m.opt.duration,
        "tip_error_rms_m": r(s.err_rms(), 6),
        "tip_error_max_m": r(s.err_max(), 6),
        "tip_error_rms_walkway_z_m": r(w[0], 6),
        "tip_error_rms_walkway_x_m": r(w[1], 6),
        "luffing_angle_min_deg": r(s.luff[0] * deg, 4),
        "luffing_angle_max_deg": r(s.luff[1] * deg, 4),
        "telescoping_stroke_min_m": r(s.stroke[0], 5),
        "telescoping_stroke_max_m": r(s.stroke[1], 5),
        "power_peak_total_kw": r(s.p_peak[0] / 1e3, 3),
        "power_peak_pump_kw": r(s.p_peak[1] / 1e3, 3),
        "power_peak_accumulator_kw": r(s.p_peak[2] / 1e3, 3),
        "power_peak_telescoping_kw": r(s.p_peak[3] / 1e3, 3),
        "power_peak_slewing_kw": r(s.p_peak[4] / 1e3, 3),
        "energy_luffing_kj": r(s.drive_energy[0] / 1e3, 3),
        "energy_telescoping_kj": r(s.drive_energy[1] / 1e3, 3),
        "energy_slewing_kj": r(s.drive_energy[2] / 1e3, 3),
        "energy_share_luffing": r(share(s, 0), 4),
        "energy_share_telescoping": r(share(s, 1), 4),
        "energy_share_slewing": r(share(s, 2), 4),
        "accumulator_volume_min_l": r(s.acc_min[0] * 1e3, 3),
        "accumulator_pressure_min_bar": r(s.acc_min[1] / 1e5, 3),
        "supply_pressure_min_bar": r(s.supply_min / 1e5, 3),
        "luffing_setpoint_saturated_s": r(s.saturated[0], 3),
        "telescoping_setpoint_saturated_s": r(s.saturated[1], 3),
        "slewing_setpoint_saturated_s": r(s.saturated[2], 3),
        "luffing_at_limit_s": r(s.at_limit[0], 3),
        "telescoping_at_limit_s": r(s.at_limit[1], 3),
        "energy_pump_kj": r(a.pump / 1e3, 3),
        "energy_accumulator_kj": r(a.accumulator / 1e3, 3),
        "energy_losses_kj": r(a.losses / 1e3, 3),
        "energy_actuator_work_kj": r(a.work / 1e3, 3),
        "alarm_events": alarm_events,
        "warning_time_s": signal_times(d, m, 0),
        "alarm_time_s": signal_times(d, m, 1),
        "solver_steps": d.solver.stats.steps,
        "solver_rhs_evaluations": d.solver.stats.rhs_evals,
        "solver_jacobians": d.solver.stats.jacobians,
        "solver_fallbacks": d.solver.stats.fallbacks,
        "wall_time_s": r(wall, 4),
        "realtime_factor": r(m.opt.duration / wall.max(1e-9), 2),
    });
    // (added after the macro: one more key would exceed its recursion limit)
    v["responses"] = Value::Array(responses);
    v["supervisor_mode"] = json!(d.plc.supervisor.mode.name());
    v
}

fn summary_text(sc: &Scenario, m: &Model, s: &RunStats, wall: f64) -> String {
    let deg = 180.0 / std::f64::consts::PI;
    let w = s.err_w_rms();
    let mut t = String::new();
    t += &format!(
        "{}  ({:?}, AMC {}, {} s simulated)\n",
        sc.name,
        m.mode,
        if sc.amc { "on" } else { "off" },
        m.opt.duration
    );
    t += &format!(
        "  tip error        rms {:.4} m   max {:.4} m   (walkway z rms {:.4} m, x rms {:.4} m)\n",
        s.err_rms(),
        s.err_max(),
        w[0],
        w[1]
    );
    t += &format!(
        "  luffing angle    {:+.2} .. {:+.2} deg\n",
        s.luff[0] * deg,
        s.luff[1] * deg
    );
    t += &format!(
        "  stroke           {:.3} .. {:.3} m\n",
        s.stroke[0], s.stroke[1]
    );
    t += &format!("  peak power       total {:.1} kW; luffing pump {:.1} kW + accumulators {:.1} kW; telescoping {:.1} kW; slewing {:.1} kW\n", s.p_peak[0] / 1e3, s.p_peak[1] / 1e3, s.p_peak[2] / 1e3, s.p_peak[3] / 1e3, s.p_peak[4] / 1e3);
    let e = s.drive_energy;
    let e_tot = (e[0] + e[1] + e[2]).max(1e-9);
    t += &format!(
        "  energy           {:.0} kJ: luffing {:.0} %, telescoping {:.0} %, slewing {:.0} %\n",
        e_tot / 1e3,
        100.0 * e[0] / e_tot,
        100.0 * e[1] / e_tot,
        100.0 * e[2] / e_tot
    );
    t += &format!(
        "  accumulators     min fluid {:.1} l, min pressure {:.1} bar; supply min {:.1} bar\n",
        s.acc_min[0] * 1e3,
        s.acc_min[1] / 1e5,
        s.supply_min / 1e5
    );
    t += &format!(
        "  saturation       luffing {:.2} s, telescoping {:.2} s, slewing {:.2} s\n",
        s.saturated[0], s.saturated[1], s.saturated[2]
    );
    t += &format!(
        "  wall time        {:.2} s ({:.0}x real time)",
        wall,
        m.opt.duration / wall.max(1e-9)
    );
    t
}
