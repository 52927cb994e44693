//! `gangway testbench`: the real-time test bench (`docs/testbench.md`) — the App. A MRU
//! driver, the virtual plant, their reference clients, MRU telegrams over UDP.

use crate::run::{say, Failure};
use clap::{Args, Subcommand, ValueEnum};
use gw_testbench::appendix_a::{self, DriverConfig, MotionPlan};
use gw_testbench::plant::{self, Pacing, PlantConfig, TelegramOut};
use gw_testbench::telegram::Format;
use gw_testbench::wire::{ByteOrder, Encoding, Real};
use std::net::{SocketAddr, TcpListener, TcpStream, UdpSocket};
use std::path::{Path, PathBuf};

/// Byte order on the wire.
#[derive(Clone, Copy, ValueEnum)]
pub enum Order {
    Big,
    Little,
}

/// Real width on the wire.
#[derive(Clone, Copy, ValueEnum)]
pub enum Width {
    F32,
    F64,
}

/// MRU telegram format.
#[derive(Clone, Copy, ValueEnum)]
pub enum Telegram {
    Tss1,
    KmBinary,
    Em3000,
}

/// Pacing of the virtual plant.
#[derive(Clone, Copy, ValueEnum)]
pub enum Pace {
    Realtime,
    Lockstep,
}

/// What runs: a quayside test or a scenario, optionally shortened.
#[derive(Args, Clone)]
pub struct Source {
    /// A quayside test id (thesis App. A), e.g. 13100.
    #[arg(long, conflicts_with = "scenario")]
    test: Option<String>,
    /// A scenario file.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Run only this long [s] (default: the test's or scenario's duration).
    #[arg(long)]
    duration: Option<f64>,
}

/// Byte order and real width of the frames.
#[derive(Args, Clone)]
pub struct Wire {
    /// Byte order of the frames.
    #[arg(long, value_enum, default_value = "big")]
    byte_order: Order,
    /// Width of the reals in the frames (f32 = IEC 61131 REAL, f64 = LREAL).
    #[arg(long, value_enum, default_value = "f64")]
    real: Width,
}

/// MRU telegrams over UDP.
#[derive(Args, Clone)]
pub struct Telegrams {
    /// Send MRU telegrams to this UDP address (e.g. 127.0.0.1:5602).
    #[arg(long, value_name = "ADDR")]
    telegrams: Option<SocketAddr>,
    /// Telegram format.
    #[arg(long, value_enum, default_value = "tss1", requires = "telegrams")]
    format: Telegram,
    /// The vessel's mean heading for the telegrams' heading field [deg, true].
    #[arg(long, default_value_t = 0.0, requires = "telegrams")]
    mean_heading: f64,
}

/// The test bench's commands.
#[derive(Subcommand, Clone)]
pub enum Cmd {
    /// Serve a test's vessel motion to a PLC with the App. A MATLAB ↔ PLC exchange.
    Mru {
        /// Address to listen on (e.g. 0.0.0.0:4000).
        #[arg(long)]
        listen: SocketAddr,
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        wire: Wire,
        /// Columns per motion array (22 in the thesis).
        #[arg(long, default_value_t = 22)]
        depth: usize,
        /// Ramp-down time [s].
        #[arg(long, default_value_t = 5.0)]
        ramp_down: f64,
        /// Seconds without a request before the driver gives up on a PLC.
        #[arg(long, default_value_t = 5.0)]
        timeout: f64,
        /// Serve one PLC connection, then exit (default: serve one after another).
        #[arg(long)]
        once: bool,
        /// Write the exchange log (CSV) here.
        #[arg(long)]
        log: Option<PathBuf>,
        /// Also stream the motion as MRU telegrams at this rate [Hz].
        #[arg(long, default_value_t = 100.0, requires = "telegrams")]
        rate: f64,
        #[command(flatten)]
        telegrams: Telegrams,
    },
    /// Run the simulated gangway paced by the wall clock for a PLC over TCP (one connection).
    Plant {
        /// Address to listen on.
        #[arg(long)]
        listen: SocketAddr,
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        wire: Wire,
        /// Pacing: real time (deadlines) or lockstep (wait for every frame).
        #[arg(long, value_enum, default_value = "realtime")]
        pace: Pace,
        /// Deadline of the set-point frame after the sensor frame [ms].
        #[arg(long, default_value_t = 15.0)]
        deadline_ms: f64,
        /// Seconds without valid set points before the watchdog stop.
        #[arg(long, default_value_t = 0.5)]
        watchdog: f64,
        /// Ramp time of the watchdog stop [s].
        #[arg(long, default_value_t = 1.0)]
        stop_time: f64,
        /// Output directory (log.csv, summary.json, testbench.json).
        #[arg(long, default_value = "out/testbench")]
        out: PathBuf,
        #[command(flatten)]
        telegrams: Telegrams,
    },
    /// The reference PLC (the built-in law) on a virtual plant.
    ClientPlant {
        /// The plant's address.
        #[arg(long)]
        connect: SocketAddr,
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        wire: Wire,
    },
    /// The reference PLC (the built-in PLC on a simulated gangway) fed by an MRU driver.
    ClientMru {
        /// The driver's address.
        #[arg(long)]
        connect: SocketAddr,
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        wire: Wire,
        /// Columns per motion array.
        #[arg(long, default_value_t = 22)]
        depth: usize,
        /// Pace to the wall clock.
        #[arg(long)]
        realtime: bool,
        /// Output directory (log.csv, summary.json).
        #[arg(long, default_value = "out/testbench_client")]
        out: PathBuf,
    },
}

fn encoding(w: &Wire) -> Encoding {
    Encoding {
        order: match w.byte_order {
            Order::Big => ByteOrder::Big,
            Order::Little => ByteOrder::Little,
        },
        real: match w.real {
            Width::F32 => Real::F32,
            Width::F64 => Real::F64,
        },
    }
}

fn format(t: Telegram) -> Format {
    match t {
        Telegram::Tss1 => Format::Tss1,
        Telegram::KmBinary => Format::KmBinary,
        Telegram::Em3000 => Format::EmAttitude3000,
    }
}

fn io(what: &str, e: impl std::fmt::Display) -> Failure {
    Failure::Output(format!("{what}: {e}"))
}

/// The model and test id of a source.
fn model(src: &Source) -> Result<(gw_core::Model, u32), Failure> {
    let (mut sc, id) = match (&src.test, &src.scenario) {
        (Some(t), _) => (
            gw_scenario::quayside::scenario(t).map_err(Failure::Input)?,
            t.trim().parse().unwrap_or(0),
        ),
        (None, Some(p)) => (gw_scenario::scenario::read(p).map_err(Failure::Input)?, 0),
        (None, None) => {
            return Err(Failure::Usage(
                "give the motion: --test ID or --scenario FILE".into(),
            ))
        }
    };
    if let Some(d) = src.duration {
        if d.is_nan() || d <= 0.0 || d > sc.duration {
            return Err(Failure::Usage(format!(
                "--duration {d} s: expected more than 0 and at most the run's {} s",
                sc.duration
            )));
        }
        sc.duration = d;
    }
    Ok((sc.compile().map_err(Failure::Input)?, id))
}

fn write_outputs(
    dir: &Path,
    columns_rows: (Vec<gw_run::Column>, Vec<Vec<f64>>),
    summary: &serde_json::Value,
    extra: Option<(&str, serde_json::Value)>,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io(&dir.display().to_string(), e))?;
    let mut sink = gw_run::DisplaySink::new(
        gw_record::CsvSink::create(dir.join("log.csv")).map_err(|e| io("log.csv", e))?,
    );
    use gw_run::Recorder;
    let (cols, rows) = columns_rows;
    sink.begin(&cols).map_err(|e| io("log.csv", e))?;
    for r in &rows {
        sink.row(r).map_err(|e| io("log.csv", e))?;
    }
    sink.finish().map_err(|e| io("log.csv", e))?;
    gw_record::write_json_atomic(dir.join("summary.json"), summary)
        .map_err(|e| io("summary.json", e))?;
    if let Some((name, v)) = extra {
        gw_record::write_json_atomic(dir.join(name), &v).map_err(|e| io(name, e))?;
    }
    Ok(())
}

/// Keeps the rows in memory (the session writes them at the end).
#[derive(Default)]
struct Rows {
    columns: Vec<gw_run::Column>,
    rows: Vec<Vec<f64>>,
}

impl gw_run::Recorder for Rows {
    fn begin(&mut self, c: &[gw_run::Column]) -> Result<(), gw_record::RecordError> {
        self.columns = c.to_vec();
        Ok(())
    }
    fn row(&mut self, si: &[f64]) -> Result<(), gw_record::RecordError> {
        self.rows.push(si.to_vec());
        Ok(())
    }
    fn finish(&mut self) -> Result<(), gw_record::RecordError> {
        Ok(())
    }
}

fn telegram_out(t: &Telegrams) -> Result<Option<TelegramOut>, Failure> {
    let Some(to) = t.telegrams else {
        return Ok(None);
    };
    Ok(Some(TelegramOut {
        socket: UdpSocket::bind("0.0.0.0:0").map_err(|e| io("UDP socket", e))?,
        to,
        format: format(t.format),
        mean_heading: t.mean_heading.to_radians(),
        sent: 0,
    }))
}

/// Runs a test-bench command.
pub fn execute(cmd: Cmd, quiet: bool) -> Result<(), Failure> {
    match cmd {
        Cmd::Mru {
            listen,
            source,
            wire,
            depth,
            ramp_down,
            timeout,
            once,
            log,
            rate,
            telegrams,
        } => {
            let positive = |v: f64| v.is_finite() && v > 0.0;
            if !(2..=10_000).contains(&depth) || !positive(ramp_down) || !positive(timeout) {
                return Err(Failure::Usage(
                    "--depth must lie in 2…10000, --ramp-down and --timeout must be positive"
                        .into(),
                ));
            }
            let (m, id) = model(&source)?;
            let plan = MotionPlan::of(&m, id);
            let cfg = DriverConfig {
                encoding: encoding(&wire),
                depth,
                ramp_down,
                timeout,
            };
            if let Some(to) = telegrams.telegrams {
                let (ex, fmt, hd, dur) = (
                    plan.excitation.clone(),
                    format(telegrams.format),
                    telegrams.mean_heading.to_radians(),
                    plan.duration,
                );
                if !(rate.is_finite() && rate > 0.0 && rate <= 1000.0) {
                    return Err(Failure::Usage("--rate must lie in (0, 1000] Hz".into()));
                }
                std::thread::spawn(move || {
                    let s = UdpSocket::bind("0.0.0.0:0")?;
                    gw_testbench::telegram::stream(&s, to, fmt, &ex, hd, 1.0 / rate, dur)
                });
            }
            let l = TcpListener::bind(listen).map_err(|e| io(&format!("listen on {listen}"), e))?;
            if !quiet {
                say(&format!(
                    "MRU driver for test {id} on {listen}: {depth} columns of 10 ms, {:?}",
                    cfg.encoding
                ));
            }
            loop {
                let (mut s, peer) = l.accept().map_err(|e| io("accept", e))?;
                let mut entries = Vec::new();
                let r = appendix_a::serve(&mut s, &plan, &cfg, &mut entries, 1_000_000);
                if let Some(path) = &log {
                    let mut text = String::from(
                        "wall_s,event,plc_time_ms,array_start_ms,turnaround_s,detail\n",
                    );
                    for e in &entries {
                        text += &format!(
                            "{},{},{},{},{},\"{}\"\n",
                            e.wall_s,
                            e.event,
                            e.plc_time_ms,
                            e.array_start_ms,
                            e.turnaround_s,
                            e.detail.replace('"', "'")
                        );
                    }
                    gw_record::write_atomic(path, text.as_bytes()).map_err(|e| io("log", e))?;
                }
                if !quiet {
                    say(&format!(
                        "{peer}: {} requests{}",
                        entries.len(),
                        r.err().map(|e| format!(", ended: {e}")).unwrap_or_default()
                    ));
                }
                if once {
                    return Ok(());
                }
            }
        }
        Cmd::Plant {
            listen,
            source,
            wire,
            pace,
            deadline_ms,
            watchdog,
            stop_time,
            out,
            telegrams,
        } => {
            let (m, _) = model(&source)?;
            let cfg = PlantConfig {
                encoding: encoding(&wire),
                pacing: match pace {
                    Pace::Realtime => Pacing::RealTime,
                    Pace::Lockstep => Pacing::Lockstep,
                },
                deadline: deadline_ms * 1e-3,
                watchdog,
                stop_time,
            };
            let positive = |v: f64| v.is_finite() && v > 0.0;
            let deadline_ok = positive(cfg.deadline) && cfg.deadline < m.scan_time();
            if !deadline_ok || !positive(watchdog) || !positive(stop_time) {
                return Err(Failure::Usage(format!(
                    "--deadline-ms must lie inside the {} ms scan; --watchdog and --stop-time must be positive",
                    m.scan_time() * 1e3
                )));
            }
            let mut tel = telegram_out(&telegrams)?;
            let l = TcpListener::bind(listen).map_err(|e| io(&format!("listen on {listen}"), e))?;
            if !quiet {
                say(&format!(
                    "virtual plant `{}` on {listen}: waiting for the PLC",
                    m.name
                ));
            }
            let (mut s, peer) = l.accept().map_err(|e| io("accept", e))?;
            let mut run = gw_run::Run::new(&m).map_err(|e| Failure::Output(e.to_string()))?;
            let mut rows = Rows::default();
            let rep = plant::serve(&mut s, &mut run, &cfg, &mut rows, tel.as_mut())
                .map_err(|e| Failure::Output(e.to_string()))?;
            let result = run
                .finish(&mut rows)
                .map_err(|e| Failure::Output(e.to_string()))?;
            let mut report = serde_json::to_value(&rep).map_err(|e| io("report", e))?;
            report["compute_p999_s"] = serde_json::json!(rep.compute_quantile(0.999));
            report["telegrams_sent"] = serde_json::json!(tel.as_ref().map_or(0, |t| t.sent));
            report
                .as_object_mut()
                .map(|o| o.remove("compute_histogram"));
            report["compute_histogram_us"] = serde_json::json!(rep.compute_histogram);
            write_outputs(
                &out,
                (rows.columns, rows.rows),
                &result.summary,
                Some(("testbench.json", report)),
            )?;
            if !quiet {
                say(&format!(
                    "{peer}: {} scans, {} applied, {} missed, {} discarded, {} malformed, {} overruns; compute p99.9 {:.1} µs, max {:.1} µs{}; tip error rms {:.4} m; outputs in {}",
                    rep.scans,
                    rep.applied,
                    rep.missed,
                    rep.discarded,
                    rep.malformed,
                    rep.overruns,
                    rep.compute_quantile(0.999) * 1e6,
                    rep.compute_max * 1e6,
                    rep.watchdog_stop.map(|t| format!("; watchdog stop at {t:.2} s")).unwrap_or_default(),
                    result.stats.err_rms(),
                    out.display()
                ));
            }
            Ok(())
        }
        Cmd::ClientPlant {
            connect,
            source,
            wire,
        } => {
            let (m, _) = model(&source)?;
            let mut s =
                TcpStream::connect(connect).map_err(|e| io(&format!("connect to {connect}"), e))?;
            let n = plant::run_client(&mut s, &m, &encoding(&wire), 10.0)
                .map_err(|e| Failure::Output(e.to_string()))?;
            if !quiet {
                say(&format!("answered {n} sensor frames"));
            }
            Ok(())
        }
        Cmd::ClientMru {
            connect,
            source,
            wire,
            depth,
            realtime,
            out,
        } => {
            let (m, id) = model(&source)?;
            let cfg = DriverConfig {
                encoding: encoding(&wire),
                depth,
                ..Default::default()
            };
            let mut s =
                TcpStream::connect(connect).map_err(|e| io(&format!("connect to {connect}"), e))?;
            let mut rows = Rows::default();
            let r = appendix_a::run_client(&mut s, &m, id, &cfg, &mut rows, realtime)
                .map_err(|e| Failure::Output(e.to_string()))?;
            write_outputs(&out, (rows.columns, rows.rows), &r.summary, None)?;
            if !quiet {
                say(&format!(
                    "tip error rms {:.4} m, max {:.4} m; outputs in {}",
                    r.stats.err_rms(),
                    r.stats.err_max(),
                    out.display()
                ));
            }
            Ok(())
        }
    }
}
