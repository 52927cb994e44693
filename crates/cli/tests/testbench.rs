//! `gangway testbench` as separate processes on loopback: the virtual plant with the reference
//! PLC (lockstep), and the MRU driver with the reference client; both reproduce the offline
//! 13100 run's tip error; bad options are refused.

mod common;

use common::{gangway, json, ok, p, BIN};
use std::process::Command;

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Runs `client` against a `server` command started first (retrying until it listens).
fn pair(server: &[&str], client: &[&str]) {
    let mut srv = Command::new(BIN).args(server).spawn().unwrap();
    let mut done = false;
    for _ in 0..100 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if gangway(client).status.success() {
            done = true;
            break;
        }
    }
    let status = srv.wait().unwrap();
    assert!(done, "the client never ran through");
    assert!(status.success(), "{server:?}");
}

#[test]
fn plant_and_driver_loops_reproduce_13100() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("ref");
    ok(&[
        "quayside",
        "13100",
        "--no-plots",
        "-q",
        "--out",
        p(&reference),
    ]);
    let rms = |d: &std::path::Path| {
        json(&d.join("summary.json"))["tip_error_rms_m"]
            .as_f64()
            .unwrap()
    };
    let addr = format!("127.0.0.1:{}", free_port());
    let plant_out = tmp.path().join("plant");
    pair(
        &[
            "testbench",
            "plant",
            "--listen",
            &addr,
            "--test",
            "13100",
            "--pace",
            "lockstep",
            "-q",
            "--out",
            p(&plant_out),
        ],
        &[
            "testbench",
            "client-plant",
            "--connect",
            &addr,
            "--test",
            "13100",
            "-q",
        ],
    );
    assert_eq!(
        rms(&plant_out),
        rms(&reference),
        "the virtual plant with the reference PLC"
    );
    let tb = json(&plant_out.join("testbench.json"));
    assert_eq!(tb["missed"], 0);
    assert_eq!(tb["applied"], tb["scans"]);
    let addr = format!("127.0.0.1:{}", free_port());
    let client_out = tmp.path().join("client");
    let log = tmp.path().join("driver.csv");
    pair(
        &[
            "testbench",
            "mru",
            "--listen",
            &addr,
            "--test",
            "13100",
            "--once",
            "-q",
            "--log",
            p(&log),
        ],
        &[
            "testbench",
            "client-mru",
            "--connect",
            &addr,
            "--test",
            "13100",
            "-q",
            "--out",
            p(&client_out),
        ],
    );
    assert!((rms(&client_out) - rms(&reference)).abs() < 1e-6);
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.lines().count() > 1700 && text.contains(",init,") && text.contains(",array,"));
    // refusals: exit 2 with the reason
    for bad in [
        vec![
            "testbench",
            "plant",
            "--listen",
            "127.0.0.1:1",
            "--test",
            "13100",
            "--deadline-ms",
            "30",
        ],
        vec![
            "testbench",
            "mru",
            "--listen",
            "127.0.0.1:1",
            "--test",
            "13100",
            "--depth",
            "1",
        ],
        vec!["testbench", "plant", "--listen", "127.0.0.1:1"],
        vec![
            "testbench",
            "plant",
            "--listen",
            "127.0.0.1:1",
            "--test",
            "99999",
        ],
    ] {
        let o = gangway(&bad);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{bad:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
