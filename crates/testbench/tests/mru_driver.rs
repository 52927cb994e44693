//! The MRU driver (thesis App. A §2.5) on the loopback interface: the reference PLC client fed
//! through it reproduces the offline 13100 run, and every fault gets its documented response.

use gw_testbench::appendix_a::{self, DriverConfig, MotionPlan, Reply, Request};
use gw_testbench::wire::{write_frame, ByteOrder, Encoding, Real};
use std::net::{TcpListener, TcpStream};
use std::thread;
use std::time::Duration;

fn model(duration: f64) -> gw_core::Model {
    let mut sc = gw_scenario::quayside::scenario("13100").unwrap();
    sc.duration = duration;
    sc.compile().unwrap()
}

/// The driver thread's log and result.
type Session = thread::JoinHandle<(Vec<appendix_a::LogEntry>, Result<(), String>)>;

/// A driver on a free loopback port serving one connection; returns its address and the
/// handle with its log and result.
fn driver(plan: MotionPlan, cfg: DriverConfig) -> (std::net::SocketAddr, Session) {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = l.local_addr().unwrap();
    let h = thread::spawn(move || {
        let (mut s, _) = l.accept().unwrap();
        let mut log = Vec::new();
        let r =
            appendix_a::serve(&mut s, &plan, &cfg, &mut log, 100_000).map_err(|e| e.to_string());
        (log, r)
    });
    (addr, h)
}

struct TipErrors(Vec<f64>);

impl gw_run::Recorder for TipErrors {
    fn begin(&mut self, _: &[gw_run::Column]) -> Result<(), gw_record::RecordError> {
        Ok(())
    }
    fn observe(&mut self, _: &gw_core::Model, _: &gw_core::Data, o: &gw_core::signals::Outputs) {
        self.0.push(o.tip_error_norm());
    }
    fn row(&mut self, _: &[f64]) -> Result<(), gw_record::RecordError> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), gw_record::RecordError> {
        Ok(())
    }
}

#[test]
fn reference_client_through_the_driver_reproduces_13100() {
    let m = model(41.0);
    let mut offline = TipErrors(Vec::new());
    let reference = gw_run::run(&m, &mut offline).unwrap();
    for enc in [
        Encoding::default(),
        Encoding {
            order: ByteOrder::Little,
            real: Real::F64,
        },
    ] {
        let cfg = DriverConfig {
            encoding: enc,
            ..Default::default()
        };
        let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
        let mut s = TcpStream::connect(addr).unwrap();
        let mut got = TipErrors(Vec::new());
        let r = appendix_a::run_client(&mut s, &m, 13100, &cfg, &mut got, false).unwrap();
        drop(s);
        let (log, res) = h.join().unwrap();
        assert!(res.is_ok(), "{res:?}");
        // within the interpolation error of 10 ms samples (cubic Hermite: ~1e-12 rad here)
        let (a, b) = (reference.stats.err_rms(), r.stats.err_rms());
        assert!(
            (a - b).abs() < 1e-6,
            "tip error rms {b} m through the driver, {a} m offline"
        );
        assert_eq!(got.0.len(), offline.0.len());
        let worst = got
            .0
            .iter()
            .zip(&offline.0)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "largest tip error difference {worst} m");
        // one array per PLC scan, 22 columns from ⌊t/10 ms⌋·10 ms; round trips logged
        let arrays = log.iter().filter(|e| e.event == "array").count();
        assert!(arrays > 1700, "{arrays} arrays");
        assert!(log
            .iter()
            .all(|e| e.array_start_ms < 0 || e.array_start_ms % 10 == 0));
        assert!(log.iter().any(|e| e.event == "init"));
    }
}

fn ask(s: &mut TcpStream, enc: &Encoding, control: i32, time_ms: i32) -> Reply {
    write_frame(
        s,
        &Request {
            test_id: 13100,
            control,
            time_ms,
        }
        .encode(enc),
    )
    .unwrap();
    Reply::read(s, enc, 1000, 5.0).unwrap()
}

#[test]
fn driver_faults_get_their_documented_responses() {
    let m = model(41.0);
    let enc = Encoding {
        order: ByteOrder::Big,
        real: Real::F32,
    };
    let cfg = DriverConfig {
        encoding: enc,
        depth: 22,
        ramp_down: 1.0,
        timeout: 0.3,
    };
    // duplicated and reordered requests are answered and logged; a request outside the last
    // array starts the ramp-down (control 0), which ends the test
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    let mut s = TcpStream::connect(addr).unwrap();
    assert!(matches!(ask(&mut s, &enc, 1, 0), Reply::Init(v) if v[0] == 13100.0 && v[7] == 41.0));
    let first = ask(&mut s, &enc, 2, 10_000);
    let again = ask(&mut s, &enc, 2, 10_000);
    assert_eq!(first, again, "a duplicated request gets the same array");
    let Reply::Motion {
        control: 1,
        columns,
    } = ask(&mut s, &enc, 2, 10_005)
    else {
        panic!()
    };
    assert_eq!(columns.len(), 22);
    assert_eq!(columns[0][0], 10_000.0);
    assert!(matches!(
        ask(&mut s, &enc, 2, 10_003),
        Reply::Motion { control: 1, .. }
    ));
    // the PLC asks for 10.5 s, outside the array [10.0, 10.21] s: ramp down
    let Reply::Motion {
        control: 0,
        columns,
    } = ask(&mut s, &enc, 2, 10_500)
    else {
        panic!("expected a ramp-down array")
    };
    let Reply::Motion { columns: later, .. } = ask(&mut s, &enc, 2, 11_200) else {
        panic!()
    };
    // roll (row 4) ramps to zero: at 0.7 of the 1 s ramp 1 − S(0.7) = 0.216
    let roll = |c: &[[f64; 13]]| c[0][4];
    let full = appendix_a::Driver::new(MotionPlan::of(&m, 13100), cfg).column(11.2)[4];
    assert!(
        (roll(&later) - 0.216 * full).abs() < 1e-4 * full.abs().max(1.0),
        "{} vs {full}",
        roll(&later)
    );
    assert!(roll(&columns).abs() > 0.0);
    assert_eq!(ask(&mut s, &enc, 2, 11_600), Reply::End);
    drop(s);
    let (log, res) = h.join().unwrap();
    assert!(res.is_ok());
    let events: Vec<&str> = log.iter().map(|e| e.event).collect();
    for want in [
        "init",
        "array",
        "duplicate",
        "reordered",
        "ramp_down",
        "end",
    ] {
        assert!(events.contains(&want), "{want} not logged: {events:?}");
    }
    // control 0 from the PLC ramps down as well
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    let mut s = TcpStream::connect(addr).unwrap();
    ask(&mut s, &enc, 2, 0);
    assert!(matches!(
        ask(&mut s, &enc, 0, 100),
        Reply::Motion { control: 0, .. }
    ));
    assert_eq!(ask(&mut s, &enc, 0, 1200), Reply::End);
    drop(s);
    assert!(h.join().unwrap().0.iter().any(|e| e.event == "ramp_down"));
    // a malformed request (wrong magic) is logged and ends the session with an error
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    let mut s = TcpStream::connect(addr).unwrap();
    write_frame(&mut s, b"XXXXaaaabbbbcccc").unwrap();
    let (log, res) = h.join().unwrap();
    assert!(res.is_err() && log.last().unwrap().event == "malformed");
    // a truncated request (8 of 16 bytes, then silence) is logged as malformed
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    let mut s = TcpStream::connect(addr).unwrap();
    write_frame(
        &mut s,
        &Request {
            test_id: 13100,
            control: 2,
            time_ms: 0,
        }
        .encode(&enc)[..8],
    )
    .unwrap();
    let (log, _) = h.join().unwrap();
    assert!(
        log.last().unwrap().detail.contains("truncated"),
        "{:?}",
        log.last()
    );
    // a PLC that goes silent: timeout; one that disconnects: logged, no error
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    let _silent = TcpStream::connect(addr).unwrap();
    let (log, res) = h.join().unwrap();
    assert!(res.is_err() && log.last().unwrap().event == "timeout");
    let (addr, h) = driver(MotionPlan::of(&m, 13100), cfg);
    drop(TcpStream::connect(addr).unwrap());
    let (log, res) = h.join().unwrap();
    assert!(res.is_ok() && log.last().unwrap().event == "disconnect");
    // a flood of requests: every one answered in turn, the log bounded
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = l.local_addr().unwrap();
    let plan = MotionPlan::of(&m, 13100);
    let h = thread::spawn(move || {
        let (mut s, _) = l.accept().unwrap();
        let mut log = Vec::new();
        let _ = appendix_a::serve(&mut s, &plan, &cfg, &mut log, 50);
        log.len()
    });
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    for k in 0..2000 {
        write_frame(
            &mut s,
            &Request {
                test_id: 13100,
                control: 2,
                time_ms: k % 200,
            }
            .encode(&enc),
        )
        .unwrap();
    }
    for _ in 0..2000 {
        Reply::read(&mut s, &enc, 1000, 5.0).unwrap();
    }
    drop(s);
    assert_eq!(h.join().unwrap(), 50, "the log keeps its bound");
}
