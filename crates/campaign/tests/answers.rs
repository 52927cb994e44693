//! Operability, intervals, limiting criteria, windows and go/no-go from hand-made results
//! tables, against the same quantities computed by hand here.

mod common;

use common::{campaign, row, TINY_SCATTER};
use gw_campaign::{assemble, expand, RunRow};

const T975_DF2: f64 = 4.302652729911275; // t(0.975; 2) = 0.95/√(2·0.975·0.025)
const T975_DF1: f64 = 12.706204736174705; // t(0.975; 1) = tan(0.475π)

fn scatter_campaign() -> String {
    "[campaign]\nname = \"hand\"\n[sea]\nkind = \"scatter\"\nfile = \"d.csv\"\n\
[operation]\nduration = { value = 30, unit = \"s\" }\nseeds = 3\n\
[operation.heading]\nstrategy = \"best\"\ncandidates = { value = [150, 180], unit = \"deg\" }\n\
[criteria]\ntip_error_max = { value = 0.3, unit = \"m\" }\npower_peak_total = { value = 300, unit = \"kW\" }\n\
[answers]\nhs_threshold = { value = 2.5, unit = \"m\" }\n"
        .to_string()
}

/// (cell, heading, seed) → (tip error [m], power [kW]) of the hand-made table.
fn hand(cell: usize, h: usize, s: usize) -> (f64, f64) {
    let (pass, fail_tip) = ((0.1, 100.0), (0.5, 100.0));
    match (cell, h) {
        (0, 0) => pass,
        (0, 1) => [pass, pass, fail_tip][s],
        (1, 0) => [pass, fail_tip, fail_tip][s],
        (1, 1) => [pass, pass, fail_tip][s],
        (2, 0) => (0.1, 400.0),
        (2, 1) => (0.1, 350.0),
        _ => unreachable!(),
    }
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-15, "{a} vs {b}");
}

#[test]
fn scatter_operability_by_hand() {
    let (_d, c) = campaign(&[("c.toml", &scatter_campaign()), ("d.csv", TINY_SCATTER)]);
    let c = c.unwrap();
    let specs = expand(&c);
    assert_eq!(specs.len(), 3 * 2 * 3);
    let rows: Vec<RunRow> = specs
        .iter()
        .rev() // any order
        .map(|s| {
            let (e, p) = hand(s.cell_id, s.heading_id, s.seed_id);
            row(
                s,
                &[
                    ("window.tip_error_max_m", e),
                    ("window.power_peak_total_kw", p),
                ],
            )
        })
        .collect();
    let a = assemble(&c, &rows).unwrap();
    let ans = &a.answers.configurations[0];
    // weights 50/100, 30/100, 20/100; chosen headings: cell 0 → 150° (3/3 vs 2/3),
    // cell 1 → 180° (2/3 vs 1/3), cell 2 → 180° (both 0/3; mean utilisation 350/300 < 400/300)
    let w = [50.0 / 100.0, 30.0 / 100.0, 20.0 / 100.0];
    let chosen: Vec<usize> = ans.cells.iter().map(|x| x.heading_id).collect();
    assert_eq!(chosen, vec![0, 1, 1]);
    let total = w[0] + w[1] + w[2];
    let reps = [(w[0] + w[1]) / total, (w[0] + w[1]) / total, w[0] / total];
    for (x, y) in ans.overall.replicates.iter().zip(reps) {
        close(*x, y);
    }
    let mean = (reps[0] + reps[1] + reps[2]) / 3.0;
    close(ans.overall.mean, mean);
    let var = reps.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / 2.0;
    let half = T975_DF2 * (var / 3.0).sqrt();
    assert!((ans.overall.lo.unwrap() - (mean - half).max(0.0)).abs() < 1e-9);
    assert!((ans.overall.hi.unwrap() - (mean + half).min(1.0)).abs() < 1e-9);
    // held headings: 150° → [w0 + w1, w0, w0]; 180° → [w0 + w1, w0 + w1, 0]
    let h0 = [(w[0] + w[1]) / total, w[0] / total, w[0] / total];
    let h1 = [(w[0] + w[1]) / total, (w[0] + w[1]) / total, 0.0];
    for (g, want) in ans.per_heading.iter().zip([h0, h1]) {
        for (x, y) in g.operability.replicates.iter().zip(want) {
            close(*x, y);
        }
    }
    // the Hs threshold of 2.5 m keeps classes 1 and 2 m
    close(ans.overall_hs, (w[0] + w[1]) / total);
    // limiting criteria: cell 1 tip error (mean u 0.7/0.9), cell 2 power (350/300)
    assert_eq!(ans.cells[1].limiting, "tip_error_max");
    assert!(
        (ans.cells[1].utilisation.unwrap() - (0.1 / 0.3 + 0.1 / 0.3 + 0.5 / 0.3) / 3.0).abs()
            < 1e-15
    );
    assert_eq!(ans.cells[2].limiting, "power_peak_total");
    assert!((ans.cells[2].utilisation.unwrap() - 350.0 / 300.0).abs() < 1e-12);
    // share of the non-operable probability: cell 1 0.3·(1/3), cell 2 0.2·1
    let f1 = w[1] * (1.0 - 2.0 / 3.0);
    let f2 = w[2];
    assert_eq!(ans.limiting_share[0].0, "power_peak_total");
    assert!((ans.limiting_share[0].1 - f2 / (f1 + f2)).abs() < 1e-15);
    assert!((ans.limiting_share[1].1 - f1 / (f1 + f2)).abs() < 1e-15);
    // the table: one row per run in run order, verdicts as by hand
    assert_eq!(a.table.rows.len(), 18);
    for (i, s) in specs.iter().enumerate() {
        let (e, p) = hand(s.cell_id, s.heading_id, s.seed_id);
        let operable = e <= 0.3 && p <= 300.0;
        assert_eq!(a.table.number(i, "run_id"), Some(i as f64));
        assert_eq!(
            a.table.number(i, "operable"),
            Some(f64::from(u8::from(operable)))
        );
        assert_eq!(a.table.number(i, "u.tip_error_max"), Some(e / 0.3));
        assert_eq!(a.table.number(i, "seed"), Some(s.seed as f64));
    }
}

#[test]
fn rows_of_another_campaign_or_missing_rows_are_refused() {
    let (_d, c) = campaign(&[("c.toml", &scatter_campaign()), ("d.csv", TINY_SCATTER)]);
    let c = c.unwrap();
    let specs = expand(&c);
    let mut rows: Vec<RunRow> = specs.iter().map(|s| row(s, &[])).collect();
    rows.pop();
    let e = assemble(&c, &rows).unwrap_err().to_string();
    assert!(
        e.contains("1 of 18 runs have no row") && e.contains("run 17"),
        "{e}"
    );
    rows.push(RunRow {
        key: "0123456789abcdef".into(),
        ..row(&specs[17], &[])
    });
    let e = assemble(&c, &rows).unwrap_err().to_string();
    assert!(
        e.contains("run 17") && e.contains("another campaign"),
        "{e}"
    );
}

/// Six hourly records across the end of January: Hs 1.2 (cell A) or 2.2 m (cell B).
const SERIES: &str = "time,hs [m],tp [s],direction [deg]\n\
1995-01-31T21:00Z,1.2,7.2,270\n1995-01-31T22:00Z,1.2,7.4,275\n1995-01-31T23:00Z,2.2,8.1,280\n\
1995-02-01T00:00Z,1.2,7.3,10\n1995-02-01T01:00Z,2.2,8.3,90\n1995-02-01T02:00Z,1.2,7.1,265\n";

fn series_campaign() -> String {
    "[campaign]\nname = \"hand series\"\n[sea]\nkind = \"forecast\"\nfile = \"s.csv\"\ndirection_sectors = 4\n\
[operation]\nduration = { value = 30, unit = \"s\" }\nseeds = 2\n\
[operation.heading]\nstrategy = \"relative\"\nrelative = { value = 165, unit = \"deg\" }\n\
[criteria]\ntip_error_max = { value = 0.3, unit = \"m\" }\n\
[answers]\nhs_threshold = { value = 2.0, unit = \"m\" }\nwindow_hours = { value = [1, 2, 4], unit = \"h\" }\n"
        .to_string()
}

#[test]
fn series_months_windows_and_go_no_go_by_hand() {
    let (_d, c) = campaign(&[("c.toml", &series_campaign()), ("s.csv", SERIES)]);
    let c = c.unwrap();
    // cells: A = (Hs [1.0, 1.5), Tp [7, 8)), B = (Hs [2.0, 2.5), Tp [8, 9))
    assert_eq!(c.cells.len(), 2);
    let specs = expand(&c);
    let rows: Vec<RunRow> = specs
        .iter()
        .map(|s| {
            // cell A passes; cell B passes with seed 0 only
            let e = if s.cell_id == 1 && s.seed_id == 1 {
                0.6
            } else {
                0.1
            };
            row(s, &[("window.tip_error_max_m", e)])
        })
        .collect();
    let a = assemble(&c, &rows).unwrap();
    let ans = &a.answers.configurations[0];
    // replicate 0: all six records operable; replicate 1: P P F P F P
    close(ans.overall.replicates[0], 1.0);
    assert!((ans.overall.replicates[1] - 4.0 / 6.0).abs() < 1e-15);
    let half = T975_DF1 * ((1.0f64 - 4.0 / 6.0).powi(2) / 2.0 / 2.0).sqrt();
    assert!((ans.overall.lo.unwrap() - (5.0 / 6.0 - half).max(0.0)).abs() < 1e-9);
    // months: January records 0..2 (replicate 1: 2/3), February 3..5 (2/3)
    assert_eq!(ans.per_month.len(), 2);
    assert_eq!((ans.per_month[0].index, ans.per_month[1].index), (1, 2));
    for m in &ans.per_month {
        close(m.operability.replicates[0], 1.0);
        assert!((m.operability.replicates[1] - 2.0 / 3.0).abs() < 1e-15);
        assert!((m.hs_threshold - 2.0 / 3.0).abs() < 1e-15);
        close(m.weight, 0.5);
    }
    // sectors (4, from): 270, 275, 280, 265 → W; 10 → N; 90 → E
    let labels: Vec<&str> = ans.per_sector.iter().map(|g| g.label.as_str()).collect();
    assert_eq!(labels, vec!["N", "E", "W"]);
    let w = &ans.per_sector[2];
    assert!((w.operability.replicates[1] - 3.0 / 4.0).abs() < 1e-15); // P P F P of 270, 275, 280, 265
    let wd = ans.windows.as_ref().unwrap();
    // P(window ≥ 1 h): replicate 1: 4 of 6 starts; ≥ 2 h: starts 0..4, only 0 → 1/5; ≥ 4 h: starts
    // 0..2, none
    assert!((wd.overall[0].replicates[1] - 4.0 / 6.0).abs() < 1e-15);
    assert!((wd.overall[1].replicates[1] - 1.0 / 5.0).abs() < 1e-15);
    assert_eq!(wd.overall[2].replicates, vec![1.0, 0.0]);
    assert!((wd.overall_hs[1] - 1.0 / 5.0).abs() < 1e-15);
    // per starting month, ≥ 2 h: January starts 0, 1, 2 → 1/3; February starts 3, 4 → 0
    let (jan, feb) = (&wd.per_month[0], &wd.per_month[1]);
    assert!((jan.1[1].replicates[1] - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(feb.1[1].replicates[1], 0.0);
    assert_eq!(feb.1[1].replicates[0], 1.0);
    // windows: replicate 0 one of 6 h (class 6–12 h), replicate 1 2 h, 1 h, 1 h (class 0–3 h)
    assert_eq!(wd.histogram[0].replicates, vec![0.0, 3.0]);
    assert_eq!(wd.histogram[2].replicates, vec![1.0, 0.0]);
    assert_eq!(wd.histogram_hs[0], 3.0);
    assert!((wd.mean_length_h.mean - (6.0 + 4.0 / 3.0) / 2.0).abs() < 1e-15);
    assert!((wd.mean_length_hs_h - 4.0 / 3.0).abs() < 1e-15);
    // go/no-go (all seeds must pass): records 2 and 4 no-go, limited by the tip error
    let go: Vec<bool> = ans.go_no_go.iter().map(|g| g.go).collect();
    assert_eq!(go, vec![true, true, false, true, false, true]);
    assert_eq!(ans.go_no_go[2].p_go, 0.5);
    assert_eq!(ans.go_no_go[2].limiting, "tip_error_max");
    assert_eq!(ans.go_no_go[3].time, "1995-02-01T00:00Z");
    let hs_go: Vec<bool> = ans.go_no_go.iter().map(|g| g.hs_go).collect();
    assert_eq!(hs_go, vec![true, true, false, true, false, true]);
}

#[test]
fn fixed_vessel_heading_gives_the_relative_heading_of_each_sector() {
    let text = series_campaign().replace(
        "strategy = \"relative\"\nrelative = { value = 165, unit = \"deg\" }",
        "strategy = \"fixed\"\nvessel = { value = 270, unit = \"deg\" }",
    );
    let (_d, c) = campaign(&[("c.toml", &text), ("s.csv", SERIES)]);
    let c = c.unwrap();
    // cells now also by sector: A-W, A-N, B-W, B-E
    assert_eq!(c.cells.len(), 4);
    for s in expand(&c) {
        let theta = s.sea.wave_direction_deg.unwrap();
        // β = ψ − θ − 180°: waves from the bow (θ = ψ = 270°) are head seas (180°)
        let want = (270.0 - theta - 180.0f64).rem_euclid(360.0);
        assert_eq!(s.sea.heading_deg, want, "θ {theta}");
        if theta == 270.0 {
            assert_eq!(s.sea.heading_deg, 180.0);
        }
        if theta == 0.0 {
            // from the north with the bow to the west: from starboard, travelling toward port
            assert_eq!(s.sea.heading_deg, 90.0);
        }
    }
}
