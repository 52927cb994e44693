//! The local engine: the same table for any thread count, a rerun with everything stored
//! gives the same bytes, stored rows read back bit for bit, and a spec sent through JSON (as
//! to another worker) gives the same row.

mod common;

use std::path::Path;

use common::write_files;
use gw_campaign::engine::{self, Stored};
use gw_campaign::{expand, run_one, Campaign, RunSpec};

const CAMPAIGN: &str = "[campaign]\nname = \"engine\"\n[sea]\nkind = \"scatter\"\nfile = \"d.csv\"\nspreading = \"cos2s\"\nspreading_exponent = 8\n\
[operation]\nduration = { value = 25, unit = \"s\" }\nseeds = 2\n\
[operation.heading]\nstrategy = \"relative\"\nrelative = { value = 165, unit = \"deg\" }\n\
[criteria]\ntip_error_max = { value = 0.3, unit = \"m\" }\ntip_acceleration = \"table10\"\n\
[answers]\nhs_threshold = { value = 1.5, unit = \"m\" }\n";
const DIAGRAM: &str = "hs [m],tp [s],probability\n1.0,7,0.6\n2.0,9,0.4\n";

fn run(c: &Campaign, out: &Path, jobs: usize) -> Vec<(String, Vec<u8>)> {
    let plan = engine::plan(c, out);
    let a = engine::execute(c, out, &plan, jobs, &|_| {}).unwrap();
    engine::write_outputs(c, out, &a).unwrap();
    [
        "results.csv",
        "results.parquet",
        "answers.json",
        "report.html",
        "figures/operability_map.png",
        "figures/limiting_map.svg",
    ]
    .iter()
    .map(|f| (f.to_string(), std::fs::read(out.join(f)).unwrap()))
    .collect()
}

#[test]
fn one_and_two_threads_and_a_rerun_give_identical_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let c = Campaign::load(&write_files(
        dir.path(),
        &[("c.toml", CAMPAIGN), ("d.csv", DIAGRAM)],
    ))
    .unwrap();
    let (a, b) = (dir.path().join("one"), dir.path().join("two"));
    let one = run(&c, &a, 1);
    let two = run(&c, &b, 2);
    for ((n, x), (_, y)) in one.iter().zip(&two) {
        assert!(x == y, "{n} differs between 1 and 2 threads");
    }
    // everything stored: nothing to do, the same bytes again
    assert!(engine::plan(&c, &b).todo.is_empty());
    let again = run(&c, &b, 2);
    for ((n, x), (_, y)) in one.iter().zip(&again) {
        assert!(x == y, "{n} differs after re-assembling from stored runs");
    }
    // the table has the run's inputs and every summary number
    let csv = String::from_utf8(one[0].1.clone()).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "run_id",
        "seed",
        "hs_m",
        "tp_s",
        "heading_deg",
        "operable",
        "limiting_criterion",
        "tip_error_rms_m",
        "statistics.tip_error_m.most_probable_max",
        "window.tip_acceleration_utilisation",
        "sea_state.hm0_record_m",
    ] {
        assert!(header.split(',').any(|h| h == col), "no column {col}");
    }
    assert_eq!(csv.lines().count(), 1 + 4);
    let mut names: Vec<&str> = header.split(',').collect();
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), n, "column names repeat");
}

#[test]
fn stored_rows_read_back_bit_for_bit_and_specs_survive_json() {
    let dir = tempfile::tempdir().unwrap();
    let c = Campaign::load(&write_files(
        dir.path(),
        &[("c.toml", CAMPAIGN), ("d.csv", DIAGRAM)],
    ))
    .unwrap();
    let spec = expand(&c).remove(3);
    let row = run_one(&spec).unwrap();
    assert!(row.ok, "{}", row.message);
    // through JSON, as a Dask worker would receive it
    let sent: RunSpec = serde_json::from_str(&serde_json::to_string(&spec).unwrap()).unwrap();
    assert_eq!(sent, spec);
    let row2 = run_one(&sent).unwrap();
    assert_eq!(row, row2);
    // and back from the JSON a worker would return: every number to the bit
    let back: Stored = serde_json::from_slice(
        &serde_json::to_vec(&Stored {
            row: row.clone(),
            wall_time_s: 1.0,
        })
        .unwrap(),
    )
    .unwrap();
    for (k, v) in &row.values {
        let w = back.row.values[k];
        assert_eq!(v.map(f64::to_bits), w.map(f64::to_bits), "{k}");
    }
    // the scenario of a spec is a complete scenario with the cell's sea state and seed
    let sc: toml::Table = spec.scenario.parse().unwrap();
    let ss = &sc["sea_state"];
    assert_eq!(ss["hs"]["value"].as_float(), Some(2.0));
    assert_eq!(ss["tp"]["value"].as_float(), Some(9.0));
    assert_eq!(ss["heading"]["value"].as_float(), Some(165.0));
    assert_eq!(ss["seed"].as_integer(), Some(spec.seed as i64));
    // the wave seed (docs/campaigns.md): FNV-1a 64 of "campaign seed/seed id/the cell's Hs, Tp
    // bits/Tz/sector/swell", top 53 bits; here campaign seed 1, seed id 1, Hs 2 m, Tp 9 s (bits
    // 0x4000000000000000 and 0x4022000000000000), no Tz, sector or swell; FNV-1a by hand
    let fnv = |b: &[u8]| {
        b.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &x| {
            (h ^ u64::from(x)).wrapping_mul(0x0000_0100_0000_01b3)
        })
    };
    assert_eq!(
        spec.seed,
        fnv(b"1/1/4000000000000000/4022000000000000/None/None/None") >> 11
    );
    assert_eq!(spec.seed, gw_campaign::spec::wave_seed(1, 1, &c.cells[1]));
    assert!(spec.seed < 1 << 53);
    // cells get different seeds; the seed ids of a cell differ
    let specs = expand(&c);
    assert_ne!(specs[0].seed, specs[2].seed);
    assert_ne!(specs[0].seed, specs[1].seed);
}
