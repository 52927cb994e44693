//! Scenario files with a sea state, an MRU model and recorded motion: parsing, defaults and
//! refusals with file, line and key.

use gw_core::model::Mode;
use gw_core::motion::Excitation;
use gw_scenario::doc::Doc;
use gw_scenario::scenario::from_doc;
use std::path::Path;

fn parse(text: &str, dir: &Path) -> Result<gw_scenario::Scenario, gw_scenario::Error> {
    let d = Doc::parse(text, "s.toml", dir).unwrap();
    from_doc(&d)
}

const SEA: &str = r#"
[scenario]
name = "sea"
duration = { value = 30, unit = "s" }
[sea_state]
hs = { value = 2.5, unit = "m" }
tp = { value = 8, unit = "s" }
heading = { value = 150, unit = "deg" }
spreading = "cos2s"
spreading_exponent = 10
seed = 3
[mru]
model = "kongsberg_mru5"
output_interval = { value = 10, unit = "ms" }
latency = { value = 5, unit = "ms" }
seed = 1
dropouts = [[12.0, 12.5]]
"#;

#[test]
fn sea_state_scenario_defaults_to_offshore_on_the_rao_reference_point() {
    let dir = tempfile::tempdir().unwrap();
    let sc = parse(SEA, dir.path()).unwrap();
    assert_eq!(sc.mode, Mode::Offshore);
    assert!(matches!(sc.excitation, Excitation::Table(_)));
    let c = sc.sea_check.clone().unwrap();
    assert_eq!(sc.motion_point, Some(c.reference_point));
    assert!((c.hm0_spectral - 2.5).abs() < 1e-9);
    let m = sc.compile().unwrap();
    let mru = m.mru.clone().unwrap();
    assert_eq!((mru.output_interval, mru.latency, mru.seed), (10, 5, 1));
    assert_eq!(mru.dropouts, vec![(12.0, 12.5)]);
    // same seed, same motion; another seed, another
    let again = parse(SEA, dir.path()).unwrap();
    assert_eq!(again.excitation, sc.excitation);
    let other = parse(&SEA.replace("seed = 3", "seed = 4"), dir.path()).unwrap();
    assert_ne!(other.excitation, sc.excitation);
}

#[test]
fn bad_sea_state_and_mru_keys_are_named_with_their_line() {
    let dir = tempfile::tempdir().unwrap();
    for (find, replace, key) in [
        (
            "hs = { value = 2.5, unit = \"m\" }",
            "hs = { value = -2.5, unit = \"m\" }",
            "sea_state.hs",
        ),
        (
            "spreading = \"cos2s\"",
            "spreading = \"cos3s\"",
            "sea_state.spreading",
        ),
        (
            "tp = { value = 8, unit = \"s\" }",
            "tp = { value = 8, unit = \"bar\" }",
            "sea_state.tp",
        ),
        (
            "model = \"kongsberg_mru5\"",
            "model = \"mru9000\"",
            "mru.model",
        ),
        (
            "dropouts = [[12.0, 12.5]]",
            "dropouts = [[12.5, 12.0]]",
            "mru.dropouts[0]",
        ),
        (
            "seed = 3",
            "seed = 3\nrao = \"missing.csv\"",
            "sea_state.rao",
        ),
    ] {
        let text = SEA.replace(find, replace);
        let e = parse(&text, dir.path()).expect_err(key).to_string();
        assert!(e.contains("s.toml:") && e.contains(key), "{key}: {e}");
        let line: usize = e.split(':').nth(1).unwrap().trim().parse().unwrap();
        assert!(line > 1, "{key}: {e}");
    }
}

#[test]
fn recorded_motion_replays_and_refuses_missing_files() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from(
        "time [s],Surge [m],Sway [m],Heave [m],Roll [deg],Pitch [deg],Heading [deg]\n",
    );
    for i in 0..=300 {
        let t = i as f64 * 0.1;
        csv += &format!(
            "{t},0,{},0,{},0,0\n",
            0.5 * (0.5 * t).sin(),
            2.0 * (0.7 * t).sin()
        );
    }
    std::fs::write(dir.path().join("rec.csv"), csv).unwrap();
    let text =
        "[scenario]\nduration = { value = 20, unit = \"s\" }\n[motion]\nfile = \"rec.csv\"\n";
    let sc = parse(text, dir.path()).unwrap();
    match &sc.excitation {
        Excitation::Table(_) => {
            let p = sc.excitation.eval(5.0);
            assert!((p.eta[1] - 0.5 * 2.5f64.sin()).abs() < 1e-3);
            assert!((p.eta[3] - 2f64.to_radians() * 3.5f64.sin()).abs() < 1e-3);
        }
        other => panic!("expected a table, got {other:?}"),
    }
    let e = parse(&text.replace("rec.csv", "nope.csv"), dir.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("motion.file") && e.contains("nope.csv"), "{e}");
}

#[test]
fn plain_table_replays_through_a_column_map() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,phi,y\n");
    for i in 0..=200 {
        let t = i as f64 * 0.1;
        csv += &format!("{t},{},{}\n", 3.0 * (0.5 * t).sin(), 0.2 * t);
    }
    std::fs::write(dir.path().join("plain.csv"), csv).unwrap();
    let text = "[scenario]\nduration = { value = 15, unit = \"s\" }\n[motion]\nfile = \"plain.csv\"\n[motion.columns]\ntime = { column = \"t\", unit = \"s\" }\nroll = { column = \"phi\", unit = \"deg\" }\nsway = { column = \"y\", unit = \"m\" }\n";
    let sc = parse(text, dir.path()).unwrap();
    let p = sc.excitation.eval(4.0);
    assert!(
        (p.eta[3] - 3f64.to_radians() * 2f64.sin()).abs() < 1e-4,
        "{}",
        p.eta[3]
    );
    assert!((p.eta[1] - 0.8).abs() < 1e-9);
    let e = parse(&text.replace("roll = {", "rol = {"), dir.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("motion.columns.rol"), "{e}");
}
