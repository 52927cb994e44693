//! The thesis's MATLAB ↔ PLC exchange (App. A §2.5), as a TCP protocol: the MRU driver serves a
//! test's vessel motion to a PLC "as if it were the MRU".
//!
//! The thesis gives the content, not the bytes; the framing here is ours (`docs/testbench.md`),
//! with byte order, real width and array depth configurable ([`DriverConfig`]):
//!
//! * **PLC → driver, request** (16 bytes): magic `GWRQ`, test id (i32), control (i32: 1 =
//!   initialise, 2 = run, 0 = stop), the PLC's relative time [ms] (i32, ignored with 1);
//! * **driver → PLC, reply**: magic `GWMR`, kind (i32: 1 initialisation array, 2 motion array,
//!   3 end of test), control (i32: 1 normal, 0 ramping down), columns n (i32), then 8 × n
//!   (kind 1) or 13 × n (kind 2) reals, column after column.
//!
//! The initialisation array [8×1]: test id, stroke [m], slew [deg], luff [deg], vessel COG x, y,
//! z [m], duration [s] (App. A §2.5). A motion array [13×n], n = `depth` (22 in the thesis),
//! one column per 10 ms step from `⌊t_PLC/10 ms⌋·10 ms`: relative time [ms], surge, sway, heave
//! [m], roll, pitch, heading [deg], their rates [m/s, deg/s] (App. A §2.5; angles and signs as
//! `docs/conventions.md`). When the PLC asks for a time outside the last array it was sent, or
//! sends control 0, the driver ramps every signal down to zero over `ramp_down` seconds
//! (`r = 1 − S(τ/T)`, S the C¹ smooth step of `hydraulics::law`, rates with the ramp's
//! derivative), replies with control 0 meanwhile, and ends the test (kind 3) once the ramp is
//! done; a time beyond the test's duration ends it too.

use crate::wire::{read_exact, write_frame, Encoding, FrameError};
use gw_core::hydraulics::law::smoothstep;
use gw_core::motion::{Excitation, Pose};
use serde::Serialize;
use std::io::Read;
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// Spacing of the motion array's columns [s] (App. A §2.5: 10 ms).
pub const STEP_S: f64 = 0.01;
/// Rows of a motion column: time, six positions, six rates (App. A §2.5).
pub const ROWS: usize = 13;
/// Rows of the initialisation array (App. A §2.5).
pub const INIT_ROWS: usize = 8;
const REQ_MAGIC: &[u8; 4] = b"GWRQ";
const REP_MAGIC: &[u8; 4] = b"GWMR";
/// Bytes of a request.
pub const REQUEST_LEN: usize = 16;

/// Settings of the driver (and of a client speaking to it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DriverConfig {
    /// Byte order and real width.
    pub encoding: Encoding,
    /// Columns per motion array (22 in the thesis).
    pub depth: usize,
    /// Ramp-down time [s].
    pub ramp_down: f64,
    /// Time the driver waits for a request before it gives up on the PLC [s].
    pub timeout: f64,
}

impl Default for DriverConfig {
    fn default() -> Self {
        DriverConfig {
            encoding: Encoding::default(),
            depth: 22,
            ramp_down: 5.0,
            timeout: 5.0,
        }
    }
}

/// What the driver serves: a test's start configuration and its vessel motion.
#[derive(Clone, Debug)]
pub struct MotionPlan {
    /// Five-digit test id.
    pub test_id: u32,
    /// Start configuration: stroke [m], slew [rad], luff [rad].
    pub start: gw_core::model::Initial,
    /// Vessel COG (the motion's reference point), vessel coordinates [m].
    pub cog: [f64; 3],
    /// Test duration [s].
    pub duration: f64,
    /// The motion.
    pub excitation: Excitation,
}

impl MotionPlan {
    /// The plan of a compiled model (its excitation, start, MRU point and duration).
    pub fn of(m: &gw_core::Model, test_id: u32) -> MotionPlan {
        MotionPlan {
            test_id,
            start: m.initial.clone(),
            cog: m.installation.mru_point,
            duration: m.opt.duration,
            excitation: m.excitation.clone(),
        }
    }
}

/// A PLC's request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Request {
    /// Test id.
    pub test_id: u32,
    /// Control integer (1 initialise, 2 run, 0 stop).
    pub control: i32,
    /// The PLC's relative time [ms].
    pub time_ms: i32,
}

impl Request {
    /// The request's bytes.
    pub fn encode(&self, enc: &Encoding) -> Vec<u8> {
        let mut b = REQ_MAGIC.to_vec();
        enc.put_u32(&mut b, self.test_id);
        enc.put_i32(&mut b, self.control);
        enc.put_i32(&mut b, self.time_ms);
        b
    }

    /// A request from its bytes.
    pub fn decode(b: &[u8; REQUEST_LEN], enc: &Encoding) -> Result<Request, FrameError> {
        if &b[..4] != REQ_MAGIC {
            return Err(FrameError::Malformed(format!(
                "expected the magic GWRQ, got {:02x?}",
                &b[..4]
            )));
        }
        let r = Request {
            test_id: enc.get_u32(b, 4),
            control: enc.get_i32(b, 8),
            time_ms: enc.get_i32(b, 12),
        };
        if !(0..=2).contains(&r.control) {
            return Err(FrameError::Malformed(format!(
                "control integer {} (expected 0 stop, 1 initialise or 2 run)",
                r.control
            )));
        }
        Ok(r)
    }
}

/// A driver's reply.
#[derive(Clone, Debug, PartialEq)]
pub enum Reply {
    /// The initialisation array [8×1].
    Init([f64; INIT_ROWS]),
    /// A motion array: control integer and the columns [13] (time in ms, positions in m and
    /// deg, rates in m/s and deg/s).
    Motion {
        /// 1 normal, 0 ramping down.
        control: i32,
        /// Columns, 10 ms apart.
        columns: Vec<[f64; ROWS]>,
    },
    /// The test is over.
    End,
}

impl Reply {
    /// The reply's bytes.
    pub fn encode(&self, enc: &Encoding) -> Vec<u8> {
        let mut b = REP_MAGIC.to_vec();
        match self {
            Reply::Init(v) => {
                enc.put_i32(&mut b, 1);
                enc.put_i32(&mut b, 1);
                enc.put_i32(&mut b, 1);
                for x in v {
                    enc.put_real(&mut b, *x);
                }
            }
            Reply::Motion { control, columns } => {
                enc.put_i32(&mut b, 2);
                enc.put_i32(&mut b, *control);
                enc.put_i32(&mut b, columns.len() as i32);
                for c in columns {
                    for x in c {
                        enc.put_real(&mut b, *x);
                    }
                }
            }
            Reply::End => {
                enc.put_i32(&mut b, 3);
                enc.put_i32(&mut b, 0);
                enc.put_i32(&mut b, 0);
            }
        }
        b
    }

    /// Reads a reply from a stream (`max_columns` bounds what is accepted).
    pub fn read(
        r: &mut impl Read,
        enc: &Encoding,
        max_columns: usize,
        timeout_s: f64,
    ) -> Result<Reply, FrameError> {
        let mut h = [0u8; 16];
        read_exact(r, &mut h, timeout_s)?;
        if &h[..4] != REP_MAGIC {
            return Err(FrameError::Malformed(format!(
                "expected the magic GWMR, got {:02x?}",
                &h[..4]
            )));
        }
        let (kind, control, n) = (enc.get_i32(&h, 4), enc.get_i32(&h, 8), enc.get_i32(&h, 12));
        let rows = match kind {
            1 => INIT_ROWS,
            2 => ROWS,
            3 => return Ok(Reply::End),
            k => return Err(FrameError::Malformed(format!("reply kind {k}"))),
        };
        if n < 1 || n as usize > max_columns || (kind == 1 && n != 1) {
            return Err(FrameError::Malformed(format!("{n} columns")));
        }
        let mut p = vec![0u8; rows * n as usize * enc.real_size()];
        read_exact(r, &mut p, timeout_s)?;
        let val = |i: usize| enc.get_real(&p, i * enc.real_size());
        if kind == 1 {
            let mut v = [0.0; INIT_ROWS];
            for (i, x) in v.iter_mut().enumerate() {
                *x = val(i);
            }
            return Ok(Reply::Init(v));
        }
        let columns = (0..n as usize)
            .map(|j| {
                let mut c = [0.0; ROWS];
                for (i, x) in c.iter_mut().enumerate() {
                    *x = val(j * ROWS + i);
                }
                c
            })
            .collect();
        Ok(Reply::Motion { control, columns })
    }
}

/// One entry of the driver's log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogEntry {
    /// Wall time since the session started [s].
    pub wall_s: f64,
    /// What happened (`init`, `array`, `duplicate`, `reordered`, `ramp_down`, `end`,
    /// `malformed`, `timeout`, `disconnect`).
    pub event: &'static str,
    /// The PLC's relative time of the request [ms] (−1 when none).
    pub plc_time_ms: i32,
    /// Start of the array sent [ms] (−1 when none).
    pub array_start_ms: i64,
    /// Time between the request's arrival and the reply's dispatch [s].
    pub turnaround_s: f64,
    /// Details.
    pub detail: String,
}

/// The driver's state in one session: what it sent last, whether it ramps down.
#[derive(Clone, Debug)]
pub struct Driver {
    plan: MotionPlan,
    cfg: DriverConfig,
    /// Start of the last motion array [ms] and the last request time.
    last: Option<(i64, i32)>,
    /// Relative time where the ramp-down began [s].
    ramp_from: Option<f64>,
    ended: bool,
}

impl Driver {
    /// A driver for `plan`.
    pub fn new(plan: MotionPlan, cfg: DriverConfig) -> Driver {
        Driver {
            plan,
            cfg,
            last: None,
            ramp_from: None,
            ended: false,
        }
    }

    /// Whether the test has ended.
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// Whether the driver ramps down.
    pub fn ramping(&self) -> bool {
        self.ramp_from.is_some()
    }

    /// The motion column at relative time `t` [s] (ramped when ramping down).
    pub fn column(&self, t: f64) -> [f64; ROWS] {
        let p = self.plan.excitation.eval(t);
        let (r, rd) = match self.ramp_from {
            None => (1.0, 0.0),
            Some(t0) => {
                let u = (t - t0) / self.cfg.ramp_down;
                let s = smoothstep(u);
                // d/dt of 1 − S(u), S = 3u² − 2u³ on (0, 1)
                let ds = if (0.0..1.0).contains(&u) {
                    (6.0 * u - 6.0 * u * u) / self.cfg.ramp_down
                } else {
                    0.0
                };
                (1.0 - s, -ds)
            }
        };
        let deg = 180.0 / std::f64::consts::PI;
        let mut c = [0.0; ROWS];
        c[0] = (t * 1000.0).round();
        for k in 0..6 {
            let scale = if k < 3 { 1.0 } else { deg };
            c[1 + k] = r * p.eta[k] * scale;
            c[7 + k] = (r * p.eta_d[k] + rd * p.eta[k]) * scale;
        }
        c
    }

    /// Answers a request; the event name for the log.
    pub fn handle(&mut self, req: &Request) -> (Reply, &'static str, i64) {
        let deg = 180.0 / std::f64::consts::PI;
        if req.control == 1 {
            let s = &self.plan.start;
            let c = self.plan.cog;
            return (
                Reply::Init([
                    self.plan.test_id as f64,
                    s.stroke,
                    s.slew * deg,
                    s.luff * deg,
                    c[0],
                    c[1],
                    c[2],
                    self.plan.duration,
                ]),
                "init",
                -1,
            );
        }
        let t = req.time_ms.max(0) as f64 * 1e-3;
        let mut event = "array";
        if req.control == 0 && self.ramp_from.is_none() {
            self.ramp_from = Some(t);
            event = "ramp_down";
        }
        if let Some((start, last_req)) = self.last {
            let end = start + (self.cfg.depth as i64 - 1) * 10;
            let inside = (start..=end).contains(&(req.time_ms as i64));
            if !inside && self.ramp_from.is_none() {
                self.ramp_from = Some(t);
                event = "ramp_down";
            } else if req.time_ms == last_req {
                event = "duplicate";
            } else if req.time_ms < last_req {
                event = "reordered";
            }
        }
        let done_ramp = self
            .ramp_from
            .is_some_and(|t0| t >= t0 + self.cfg.ramp_down);
        if t > self.plan.duration || done_ramp {
            self.ended = true;
            return (Reply::End, "end", -1);
        }
        let start = (req.time_ms.max(0) as i64 / 10) * 10;
        self.last = Some((start, req.time_ms));
        let columns = (0..self.cfg.depth)
            .map(|j| self.column(start as f64 * 1e-3 + j as f64 * STEP_S))
            .collect();
        let control = if self.ramp_from.is_some() { 0 } else { 1 };
        (Reply::Motion { control, columns }, event, start)
    }
}

/// Serves one PLC connection until the test ends, the PLC disconnects or stops answering, or
/// a malformed request arrives; every request and fault is logged in `log` (at most
/// `max_log` entries: the oldest are dropped beyond).
pub fn serve(
    stream: &mut TcpStream,
    plan: &MotionPlan,
    cfg: &DriverConfig,
    log: &mut Vec<LogEntry>,
    max_log: usize,
) -> Result<(), FrameError> {
    stream.set_read_timeout(Some(Duration::from_secs_f64(cfg.timeout.max(1e-3))))?;
    stream.set_nodelay(true)?;
    let start = Instant::now();
    let mut driver = Driver::new(plan.clone(), *cfg);
    let push = |log: &mut Vec<LogEntry>, e: LogEntry| {
        if log.len() >= max_log {
            log.remove(0);
        }
        log.push(e);
    };
    loop {
        let mut b = [0u8; REQUEST_LEN];
        let got = read_exact(stream, &mut b, cfg.timeout);
        let arrived = start.elapsed().as_secs_f64();
        let req = match got.and_then(|()| Request::decode(&b, &cfg.encoding)) {
            Ok(r) => r,
            Err(e) => {
                let event = match &e {
                    FrameError::Closed => "disconnect",
                    FrameError::Timeout(_) => "timeout",
                    _ => "malformed",
                };
                push(
                    log,
                    LogEntry {
                        wall_s: arrived,
                        event,
                        plc_time_ms: -1,
                        array_start_ms: -1,
                        turnaround_s: 0.0,
                        detail: e.to_string(),
                    },
                );
                return if matches!(e, FrameError::Closed) {
                    Ok(())
                } else {
                    Err(e)
                };
            }
        };
        let mut detail = String::new();
        if req.test_id != plan.test_id {
            detail = format!(
                "the PLC asked for test {}, this driver serves {}",
                req.test_id, plan.test_id
            );
        }
        let (reply, event, array_start) = driver.handle(&req);
        write_frame(stream, &reply.encode(&cfg.encoding))?;
        push(
            log,
            LogEntry {
                wall_s: arrived,
                event,
                plc_time_ms: req.time_ms,
                array_start_ms: array_start,
                turnaround_s: start.elapsed().as_secs_f64() - arrived,
                detail,
            },
        );
        if driver.ended() {
            return Ok(());
        }
    }
}

/// The vessel pose at `t` [s] interpolated in a motion array by cubic Hermite polynomials on
/// the positions and rates of the two columns around `t` (the PLC's interpolation; exact for
/// cubic motion, O(h⁴) otherwise: ~1e-12 of a 9 s roll's amplitude at 10 ms), in SI; `None`
/// outside the array.
pub fn interpolate(columns: &[[f64; ROWS]], t: f64) -> Option<Pose> {
    let ms = t * 1000.0;
    let j = columns
        .windows(2)
        .position(|w| w[0][0] <= ms && ms <= w[1][0])?;
    let (a, b) = (&columns[j], &columns[j + 1]);
    let h = (b[0] - a[0]) * 1e-3;
    let s = (ms - a[0]) * 1e-3 / h;
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    );
    let (d00, d10, d01, d11) = (
        (6.0 * s2 - 6.0 * s) / h,
        3.0 * s2 - 4.0 * s + 1.0,
        (-6.0 * s2 + 6.0 * s) / h,
        3.0 * s2 - 2.0 * s,
    );
    let (e00, e10, e01, e11) = (
        (12.0 * s - 6.0) / (h * h),
        (6.0 * s - 4.0) / h,
        (-12.0 * s + 6.0) / (h * h),
        (6.0 * s - 2.0) / h,
    );
    let rad = std::f64::consts::PI / 180.0;
    let mut p = Pose::default();
    for k in 0..6 {
        let u = if k < 3 { 1.0 } else { rad };
        let (x0, v0, x1, v1) = (a[1 + k] * u, a[7 + k] * u, b[1 + k] * u, b[7 + k] * u);
        p.eta[k] = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1;
        p.eta_d[k] = d00 * x0 + d10 * v0 + d01 * x1 + d11 * v1;
        p.eta_dd[k] = e00 * x0 + e10 * v0 + e01 * x1 + e11 * v1;
    }
    Some(p)
}

/// The reference PLC on the driver's side: the built-in PLC of the model, reading the vessel
/// motion from the driver over TCP (requests every scan with its relative time, Hermite
/// interpolation between the array's columns at every step), on the model's simulated plant.
/// Returns the run's result. `pace` sleeps to the wall clock (one simulated second per second).
pub fn run_client(
    stream: &mut TcpStream,
    m: &gw_core::Model,
    test_id: u32,
    cfg: &DriverConfig,
    rec: &mut dyn gw_run::Recorder,
    pace: bool,
) -> Result<gw_run::RunResult, ClientError> {
    stream.set_read_timeout(Some(Duration::from_secs_f64(cfg.timeout.max(1e-3))))?;
    stream.set_nodelay(true)?;
    let enc = cfg.encoding;
    let ask = |s: &mut TcpStream, control: i32, time_ms: i32| -> Result<Reply, ClientError> {
        write_frame(
            s,
            &Request {
                test_id,
                control,
                time_ms,
            }
            .encode(&enc),
        )?;
        Ok(Reply::read(s, &enc, cfg.depth.max(1) * 4, cfg.timeout)?)
    };
    match ask(stream, 1, 0)? {
        Reply::Init(v) if v[0] as u32 == test_id => {}
        other => {
            return Err(ClientError::Protocol(format!(
                "expected the init array, got {other:?}"
            )))
        }
    }
    let mut run = gw_run::Run::new(m)?;
    let start = Instant::now();
    let mut columns: Vec<[f64; ROWS]> = Vec::new();
    while !run.is_done() {
        let t = run.data().time;
        if gw_core::step::scan_due(m, run.data()) {
            match ask(stream, 2, (t * 1000.0).floor() as i32)? {
                Reply::Motion { columns: c, .. } => columns = c,
                Reply::End => break,
                other => {
                    return Err(ClientError::Protocol(format!(
                        "expected a motion array, got {other:?}"
                    )))
                }
            }
            if pace {
                let ahead = t - start.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(Duration::from_secs_f64(ahead));
                }
            }
        }
        let pose = interpolate(&columns, t).ok_or_else(|| {
            ClientError::Protocol(format!("t = {t} s is outside the motion array"))
        })?;
        run.data_mut().ext.motion = Some(gw_core::motion::MotionInput { t0: t, pose });
        run.advance(1, rec)?;
    }
    let _ = ask(stream, 0, (run.data().time * 1000.0) as i32);
    Ok(run.finish(rec)?)
}

/// Why a reference client stopped.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// A frame could not be exchanged.
    #[error(transparent)]
    Frame(#[from] FrameError),
    /// The peer's answer does not fit the protocol.
    #[error("protocol: {0}")]
    Protocol(String),
    /// The simulation failed.
    #[error(transparent)]
    Run(#[from] gw_run::RunError),
    /// I/O.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}
