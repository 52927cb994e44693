//! The answers of a campaign, from its results: [`assemble`] evaluates every run against the
//! criteria, builds the results table, and computes operability (overall, per month, per
//! heading, per direction sector) with confidence intervals from the seeds, the limiting
//! criterion per cell, weather windows (persistence) and the plain-Hs-threshold answers, and
//! for series the hour-by-hour go/no-go.
//!
//! **Definitions** (`docs/campaigns.md` §Answers):
//!
//! * A run passes when every criterion passes. p(c, h) = share of the seeds of cell c at
//!   heading h that pass.
//! * Heading per cell: the one candidate for fixed and relative strategies; for `best` the
//!   candidate with the largest p(c, h), ties broken by the smaller mean (over the seeds) of
//!   the run's largest utilisation, then by the order of the candidates.
//! * Sums start at +0 (an empty sum is 0, not −0).
//! * Seed replicate s = 0 … n − 1: every cell takes the verdict of its seed s at its
//!   heading; a condition (scatter class, series record) takes its cell's. Operability of
//!   replicate s: O_s = Σ wᵢ·passᵢ,ₛ over the conditions (weights: probabilities, or 1/N per
//!   record), per month and per sector the same within the group divided by the group's
//!   weight. The answer is the mean over the replicates with the 95 % Student-t interval
//!   (`crate::stats::Estimate`). Cells above `sea.hs_max` count as not passing.
//! * Per heading: operability had the vessel held candidate h in every sea state.
//! * Limiting criterion of a cell (at its heading): `simulation_failed` if a seed's run
//!   failed, else the criterion with the largest utilisation averaged over the seeds.
//! * Windows (series): a window is a maximal run of consecutive operable records; its length
//!   = records × interval. P(window ≥ N h) in month m = share of the records starting in m
//!   (with N hours of series after them) from which the next ⌈N/interval⌉ records are all
//!   operable. Per replicate, then mean and interval. The same with the Hs threshold
//!   (record Hs ≤ threshold) for comparison (no seeds, no interval).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::criteria::{verdict, Verdict, NOT_SIMULATED, SIMULATION_FAILED};
use crate::input::{Campaign, CampaignError, SeaKind};
use crate::run::RunRow;
use crate::spec::{expand, RunSpec};
use crate::stats::Estimate;
use crate::table::{Kind, ResultsTable, Value};

/// Lower edges of the window-length histogram [h] (the last class is open).
pub const WINDOW_EDGES_H: [f64; 10] = [0.0, 3.0, 6.0, 12.0, 24.0, 48.0, 96.0, 168.0, 336.0, 672.0];

/// Operability of a group (month, sector, heading).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Label (`January`, `N`, `165°`).
    pub label: String,
    /// Month 1…12, sector index or heading index.
    pub index: usize,
    /// Probability of the group [-].
    pub weight: f64,
    /// Operability from the simulations.
    pub operability: Estimate,
    /// Operability with the plain Hs threshold.
    pub hs_threshold: f64,
}

/// The answer for one cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellAnswer {
    /// Cell index.
    pub cell_id: usize,
    /// Hs [m].
    pub hs_m: f64,
    /// Tp [s].
    pub tp_s: f64,
    /// Tz of the class (Tz diagrams) [s].
    pub tz_s: Option<f64>,
    /// Direction sector (fixed heading).
    pub sector: Option<usize>,
    /// Probability [-].
    pub weight: f64,
    /// Simulated.
    pub simulated: bool,
    /// Chosen heading index.
    pub heading_id: usize,
    /// Chosen heading: relative β, or the vessel heading for the fixed strategy [deg].
    pub heading_deg: f64,
    /// Share of the seeds passing at the chosen heading.
    pub pass_fraction: f64,
    /// Per candidate heading, share of the seeds passing.
    pub pass_by_heading: Vec<f64>,
    /// Limiting criterion at the chosen heading.
    pub limiting: String,
    /// Mean over the seeds of the limiting criterion's utilisation (`None`: infinite).
    pub utilisation: Option<f64>,
}

/// A class of the heat map (Hs × period).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridCell {
    /// Hs class centre [m].
    pub hs_m: f64,
    /// Period class centre [s] (Tp, or Tz for Tz diagrams).
    pub period_s: f64,
    /// Probability [-].
    pub weight: f64,
    /// Operability (mean over the replicates) [-].
    pub operability: f64,
    /// The limiting criterion carrying most of the class's weight.
    pub limiting: String,
}

/// Weather windows of a series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Windows {
    /// Window lengths N [h].
    pub hours: Vec<f64>,
    /// P(window ≥ N) over the whole series, per N.
    pub overall: Vec<Estimate>,
    /// Same with the Hs threshold.
    pub overall_hs: Vec<f64>,
    /// Per month (1…12, months present): P(window ≥ N) per N.
    pub per_month: Vec<(u8, Vec<Estimate>, Vec<f64>)>,
    /// Lower edges of the histogram classes [h].
    pub edges_h: Vec<f64>,
    /// Number of windows per class, mean over the replicates.
    pub histogram: Vec<Estimate>,
    /// Same with the Hs threshold.
    pub histogram_hs: Vec<f64>,
    /// Mean window length [h].
    pub mean_length_h: Estimate,
    /// Same with the Hs threshold [h].
    pub mean_length_hs_h: f64,
    /// Number of windows.
    pub count: Estimate,
    /// Same with the Hs threshold.
    pub count_hs: f64,
}

/// One record of the go/no-go list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoNoGo {
    /// Time (ISO 8601, UTC).
    pub time: String,
    /// Hs [m].
    pub hs_m: f64,
    /// Tp [s].
    pub tp_s: f64,
    /// Direction (from) [deg].
    pub direction_deg: Option<f64>,
    /// Cell.
    pub cell_id: usize,
    /// Heading to hold [deg] (relative β, or vessel heading).
    pub heading_deg: f64,
    /// Share of the seeds passing.
    pub p_go: f64,
    /// Go (p_go ≥ `answers.go_probability`).
    pub go: bool,
    /// Limiting criterion.
    pub limiting: String,
    /// Go by the Hs threshold.
    pub hs_go: bool,
}

/// The answers for one gangway configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConfigAnswers {
    /// Configuration name.
    pub configuration: String,
    /// Operability overall.
    pub overall: Estimate,
    /// Operability with the plain Hs threshold.
    pub overall_hs: f64,
    /// Per month (series).
    pub per_month: Vec<Group>,
    /// Per candidate heading, held in every sea state.
    pub per_heading: Vec<Group>,
    /// Per direction sector (when directions are given).
    pub per_sector: Vec<Group>,
    /// Per cell.
    pub cells: Vec<CellAnswer>,
    /// Heat map classes.
    pub grid: Vec<GridCell>,
    /// Share of the non-operable probability per limiting criterion.
    pub limiting_share: Vec<(String, f64)>,
    /// Weather windows (series).
    pub windows: Option<Windows>,
    /// Hour-by-hour go/no-go (series).
    pub go_no_go: Vec<GoNoGo>,
}

/// All answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Answers {
    /// Campaign name.
    pub campaign: String,
    /// Seeds per cell.
    pub seeds: usize,
    /// Runs.
    pub runs: usize,
    /// Runs whose simulation failed.
    pub failed_runs: usize,
    /// Plain Hs threshold [m].
    pub hs_threshold_m: f64,
    /// Per configuration.
    pub configurations: Vec<ConfigAnswers>,
}

/// The results table and the answers.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembled {
    /// One row per run.
    pub table: ResultsTable,
    /// The answers.
    pub answers: Answers,
}

/// Direction sector labels for 4, 8 and 16 sectors; degrees otherwise.
pub fn sector_label(k: usize, n: usize) -> String {
    const L16: [&str; 16] = [
        "N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW",
        "NW", "NNW",
    ];
    match n {
        4 | 8 | 16 => L16[k * 16 / n].to_string(),
        _ => format!("{:.0}°", k as f64 * 360.0 / n as f64),
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a + b) / v.len().max(1) as f64
}

/// Evaluates `rows` (one per run of [`expand`]`(c)`, any order) and answers the campaign.
pub fn assemble(c: &Campaign, rows: &[RunRow]) -> Result<Assembled, CampaignError> {
    let specs = expand(c);
    let mut by_id: Vec<Option<&RunRow>> = vec![None; specs.len()];
    for r in rows {
        let s = specs.get(r.run_id).ok_or_else(|| {
            CampaignError::Results(format!(
                "a row for run {} but the campaign has {} runs",
                r.run_id,
                specs.len()
            ))
        })?;
        if s.key != r.key {
            return Err(CampaignError::Results(format!(
                "the row of run {} has key {}, the campaign's run {} has key {} (a row of another campaign or version)",
                r.run_id, r.key, s.run_id, s.key
            )));
        }
        by_id[r.run_id] = Some(r);
    }
    let missing = by_id.iter().filter(|r| r.is_none()).count();
    if missing > 0 {
        let first = by_id.iter().position(|r| r.is_none()).unwrap_or(0);
        return Err(CampaignError::Results(format!(
            "{missing} of {} runs have no row (the first: run {first})",
            specs.len()
        )));
    }
    let rows: Vec<&RunRow> = by_id.into_iter().flatten().collect();
    let verdicts: Vec<Verdict> = rows.iter().map(|r| verdict(&c.criteria, r)).collect();
    let table = results_table(c, &specs, &rows, &verdicts);
    let op = &c.operation;
    let n_seed = op.seeds;
    let cands = op.heading.candidates();
    // runs[cell][conf][heading] = run ids over the seeds
    let mut runs: BTreeMap<(usize, usize, usize), Vec<usize>> = BTreeMap::new();
    for s in &specs {
        runs.entry((s.cell_id, s.config_id, s.heading_id))
            .or_default()
            .push(s.run_id);
    }
    let mut configurations = Vec::new();
    for (ci, conf) in op.configurations.iter().enumerate() {
        configurations.push(answer_config(
            c, ci, &conf.name, &cands, n_seed, &runs, &verdicts,
        ));
    }
    let answers = Answers {
        campaign: c.name.clone(),
        seeds: n_seed,
        runs: specs.len(),
        failed_runs: rows.iter().filter(|r| !r.ok).count(),
        hs_threshold_m: c.answers.hs_threshold,
        configurations,
    };
    Ok(Assembled { table, answers })
}

/// Per cell and heading: pass per seed, mean largest utilisation, limiting criterion and its
/// mean utilisation.
struct CellHeading {
    pass: Vec<bool>,
    mean_max_u: f64,
    limiting: String,
    limiting_u: f64,
}

fn cell_heading(c: &Campaign, ids: &[usize], verdicts: &[Verdict]) -> CellHeading {
    let v: Vec<&Verdict> = ids.iter().map(|&i| &verdicts[i]).collect();
    let pass = v.iter().map(|x| x.pass).collect();
    let mean_max_u = mean(&v.iter().map(|x| x.utilisation).collect::<Vec<_>>());
    if v.iter().any(|x| x.limiting == SIMULATION_FAILED) {
        return CellHeading {
            pass,
            mean_max_u: f64::INFINITY,
            limiting: SIMULATION_FAILED.into(),
            limiting_u: f64::INFINITY,
        };
    }
    let (mut best, mut bu) = (0, f64::NEG_INFINITY);
    for k in 0..c.criteria.len() {
        let u = mean(&v.iter().map(|x| x.each[k].1).collect::<Vec<_>>());
        if u > bu {
            best = k;
            bu = u;
        }
    }
    CellHeading {
        pass,
        mean_max_u,
        limiting: c.criteria[best].key.clone(),
        limiting_u: bu,
    }
}

#[allow(clippy::too_many_arguments)]
fn answer_config(
    c: &Campaign,
    ci: usize,
    name: &str,
    cands: &[f64],
    n_seed: usize,
    runs: &BTreeMap<(usize, usize, usize), Vec<usize>>,
    verdicts: &[Verdict],
) -> ConfigAnswers {
    let nh = cands.len();
    // per cell: per heading results (None: not simulated)
    let per: Vec<Option<Vec<CellHeading>>> = c
        .cells
        .iter()
        .map(|cell| {
            cell.simulated.then(|| {
                (0..nh)
                    .map(|h| cell_heading(c, &runs[&(cell.id, ci, h)], verdicts))
                    .collect()
            })
        })
        .collect();
    let frac = |p: &[bool]| p.iter().filter(|x| **x).count() as f64 / p.len().max(1) as f64;
    // chosen heading per cell
    let chosen: Vec<usize> = per
        .iter()
        .map(|p| match p {
            None => 0,
            Some(hs) => {
                let mut best = 0;
                for h in 1..nh {
                    let (a, b) = (&hs[h], &hs[best]);
                    let (fa, fb) = (frac(&a.pass), frac(&b.pass));
                    if fa > fb || (fa == fb && a.mean_max_u < b.mean_max_u) {
                        best = h;
                    }
                }
                best
            }
        })
        .collect();
    let pass_cell = |cell: usize, h: usize, s: usize| -> bool {
        per[cell].as_ref().is_some_and(|hs| hs[h].pass[s])
    };
    let thr = c.answers.hs_threshold;
    let conds = &c.conditions;
    // replicate verdicts per condition
    let op_rep: Vec<Vec<bool>> = (0..n_seed)
        .map(|s| {
            conds
                .iter()
                .map(|k| pass_cell(k.cell, chosen[k.cell], s))
                .collect()
        })
        .collect();
    let hs_ok: Vec<bool> = conds.iter().map(|k| k.hs <= thr).collect();
    let group = |member: &dyn Fn(usize) -> bool,
                 op: &dyn Fn(usize, usize) -> bool|
     -> (f64, Vec<f64>, f64) {
        let w: f64 = (0..conds.len())
            .filter(|&i| member(i))
            .map(|i| conds[i].weight)
            .fold(0.0, |a, b| a + b);
        let reps = (0..n_seed)
            .map(|s| {
                (0..conds.len())
                    .filter(|&i| member(i) && op(s, i))
                    .map(|i| conds[i].weight)
                    .fold(0.0, |a, b| a + b)
                    / w
            })
            .collect();
        let hs = (0..conds.len())
            .filter(|&i| member(i) && hs_ok[i])
            .map(|i| conds[i].weight)
            .fold(0.0, |a, b| a + b)
            / w;
        (w, reps, hs)
    };
    let chosen_op = |s: usize, i: usize| op_rep[s][i];
    let (_, overall_reps, overall_hs) = group(&|_| true, &chosen_op);
    let mut per_month = Vec::new();
    if c.sea.kind != SeaKind::Scatter {
        for m in 1..=12u8 {
            if !conds.iter().any(|k| k.month == Some(m)) {
                continue;
            }
            let (w, reps, hs) = group(&|i| conds[i].month == Some(m), &chosen_op);
            per_month.push(Group {
                label: crate::time::MONTHS[m as usize - 1].into(),
                index: m as usize,
                weight: w,
                operability: Estimate::of(&reps, true),
                hs_threshold: hs,
            });
        }
    }
    let mut per_sector = Vec::new();
    if let Some(ns) = c.sea.sectors {
        for k in 0..ns {
            if !conds.iter().any(|x| x.sector == Some(k)) {
                continue;
            }
            let (w, reps, hs) = group(&|i| conds[i].sector == Some(k), &chosen_op);
            per_sector.push(Group {
                label: sector_label(k, ns),
                index: k,
                weight: w,
                operability: Estimate::of(&reps, true),
                hs_threshold: hs,
            });
        }
    }
    let per_heading = (0..nh)
        .map(|h| {
            let held = |s: usize, i: usize| pass_cell(conds[i].cell, h, s);
            let (w, reps, hs) = group(&|_| true, &held);
            Group {
                label: format!("{}°", cands[h]),
                index: h,
                weight: w,
                operability: Estimate::of(&reps, true),
                hs_threshold: hs,
            }
        })
        .collect();
    let heading_deg = |h: usize| cands[h];
    let cells: Vec<CellAnswer> = c
        .cells
        .iter()
        .map(|cell| {
            let h = chosen[cell.id];
            let (pf, by, lim, u) = match &per[cell.id] {
                None => (0.0, vec![0.0; nh], NOT_SIMULATED.to_string(), None),
                Some(hs) => (
                    frac(&hs[h].pass),
                    hs.iter().map(|x| frac(&x.pass)).collect(),
                    hs[h].limiting.clone(),
                    hs[h].limiting_u.is_finite().then_some(hs[h].limiting_u),
                ),
            };
            CellAnswer {
                cell_id: cell.id,
                hs_m: cell.hs,
                tp_s: cell.tp,
                tz_s: cell.tz,
                sector: cell.sector,
                weight: cell.weight,
                simulated: cell.simulated,
                heading_id: h,
                heading_deg: heading_deg(h),
                pass_fraction: pf,
                pass_by_heading: by,
                limiting: lim,
                utilisation: u,
            }
        })
        .collect();
    // limiting share of the non-operable probability
    let mut share: BTreeMap<String, f64> = BTreeMap::new();
    let mut total_fail = 0.0;
    for ca in &cells {
        let f = ca.weight * (1.0 - ca.pass_fraction);
        if f > 0.0 {
            *share.entry(ca.limiting.clone()).or_default() += f;
            total_fail += f;
        }
    }
    let mut limiting_share: Vec<(String, f64)> = share
        .into_iter()
        .map(|(k, v)| (k, v / total_fail))
        .collect();
    limiting_share.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    // heat map
    let grid = grid(c, &cells, &op_rep);
    let windows = (c.sea.kind != SeaKind::Scatter).then(|| windows(c, &op_rep, &hs_ok));
    let go_no_go = if c.sea.kind != SeaKind::Scatter {
        conds
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let p = (0..n_seed).filter(|&s| op_rep[s][i]).count() as f64 / n_seed as f64;
                GoNoGo {
                    time: crate::time::format_iso(k.time.unwrap_or(0.0)),
                    hs_m: k.hs,
                    tp_s: k.tp.unwrap_or(f64::NAN),
                    direction_deg: k.direction,
                    cell_id: k.cell,
                    heading_deg: heading_deg(chosen[k.cell]),
                    p_go: p,
                    go: p >= c.answers.go_probability - 1e-12,
                    limiting: cells[k.cell].limiting.clone(),
                    hs_go: hs_ok[i],
                }
            })
            .collect()
    } else {
        Vec::new()
    };
    ConfigAnswers {
        configuration: name.into(),
        overall: Estimate::of(&overall_reps, true),
        overall_hs,
        per_month,
        per_heading,
        per_sector,
        cells,
        grid,
        limiting_share,
        windows,
        go_no_go,
    }
}

/// Heat-map classes: scatter classes as given (directions merged), series records binned
/// with the campaign's Hs and Tp classes.
fn grid(c: &Campaign, cells: &[CellAnswer], op_rep: &[Vec<bool>]) -> Vec<GridCell> {
    let n_seed = op_rep.len() as f64;
    // (Hs, period) class → (Hs, period, weight, weighted operability, weight per limiting)
    type Class = (f64, f64, f64, f64, BTreeMap<String, f64>);
    let mut map: BTreeMap<(i64, i64), Class> = BTreeMap::new();
    for (i, k) in c.conditions.iter().enumerate() {
        let period = k.tz.or(k.tp).unwrap_or(f64::NAN);
        let (hc, pc) = if c.sea.kind == SeaKind::Scatter {
            (k.hs, period)
        } else {
            (
                ((k.hs / c.sea.hs_bin).floor() + 0.5) * c.sea.hs_bin,
                ((period / c.sea.tp_bin).floor() + 0.5) * c.sea.tp_bin,
            )
        };
        let key = ((hc * 1e6).round() as i64, (pc * 1e6).round() as i64);
        let e = map
            .entry(key)
            .or_insert((hc, pc, 0.0, 0.0, BTreeMap::new()));
        let op = op_rep.iter().filter(|r| r[i]).count() as f64 / n_seed;
        e.2 += k.weight;
        e.3 += k.weight * op;
        *e.4.entry(cells[k.cell].limiting.clone()).or_default() += k.weight;
    }
    map.into_values()
        .map(|(h, p, w, o, lim)| GridCell {
            hs_m: h,
            period_s: p,
            weight: w,
            operability: o / w,
            limiting: lim
                .into_iter()
                .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
                .map(|x| x.0)
                .unwrap_or_default(),
        })
        .collect()
}

/// Window lengths [records] of the operable runs of `op`.
pub fn window_lengths(op: &[bool]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut n = 0;
    for &o in op {
        if o {
            n += 1;
        } else if n > 0 {
            out.push(n);
            n = 0;
        }
    }
    if n > 0 {
        out.push(n);
    }
    out
}

/// P(window ≥ n records) from starts satisfying `member`: (count of good starts, count of
/// starts).
pub fn persistence(op: &[bool], n: usize, member: &dyn Fn(usize) -> bool) -> (usize, usize) {
    // run[i] = consecutive operable records from i on
    let mut run = vec![0usize; op.len() + 1];
    for i in (0..op.len()).rev() {
        run[i] = if op[i] { run[i + 1] + 1 } else { 0 };
    }
    let (mut good, mut all) = (0, 0);
    for (i, &r) in run.iter().enumerate().take(op.len()) {
        if i + n > op.len() || !member(i) {
            continue;
        }
        all += 1;
        if r >= n {
            good += 1;
        }
    }
    (good, all)
}

fn windows(c: &Campaign, op_rep: &[Vec<bool>], hs_ok: &[bool]) -> Windows {
    let dt_h = c.sea.interval.unwrap_or(3600.0) / 3600.0;
    let conds = &c.conditions;
    let records = |h: f64| ((h / dt_h) - 1e-9).ceil().max(1.0) as usize;
    let p = |op: &[bool], h: f64, member: &dyn Fn(usize) -> bool| {
        let (g, a) = persistence(op, records(h), member);
        if a == 0 {
            f64::NAN
        } else {
            g as f64 / a as f64
        }
    };
    let hours = c.answers.window_hours.clone();
    let overall = hours
        .iter()
        .map(|&h| {
            Estimate::of(
                &op_rep
                    .iter()
                    .map(|o| p(o, h, &|_| true))
                    .collect::<Vec<_>>(),
                true,
            )
        })
        .collect();
    let overall_hs = hours.iter().map(|&h| p(hs_ok, h, &|_| true)).collect();
    let mut per_month = Vec::new();
    for m in 1..=12u8 {
        if !conds.iter().any(|k| k.month == Some(m)) {
            continue;
        }
        let member = |i: usize| conds[i].month == Some(m);
        let est = hours
            .iter()
            .map(|&h| {
                Estimate::of(
                    &op_rep.iter().map(|o| p(o, h, &member)).collect::<Vec<_>>(),
                    true,
                )
            })
            .collect();
        let hs = hours.iter().map(|&h| p(hs_ok, h, &member)).collect();
        per_month.push((m, est, hs));
    }
    let hist = |op: &[bool]| -> Vec<f64> {
        let mut counts = vec![0.0; WINDOW_EDGES_H.len()];
        for l in window_lengths(op) {
            let hrs = l as f64 * dt_h;
            let k = WINDOW_EDGES_H.iter().rposition(|&e| hrs >= e).unwrap_or(0);
            counts[k] += 1.0;
        }
        counts
    };
    let reps: Vec<Vec<f64>> = op_rep.iter().map(|o| hist(o)).collect();
    let histogram = (0..WINDOW_EDGES_H.len())
        .map(|k| Estimate::of(&reps.iter().map(|r| r[k]).collect::<Vec<_>>(), false))
        .collect();
    let mean_len = |op: &[bool]| {
        let l = window_lengths(op);
        if l.is_empty() {
            0.0
        } else {
            l.iter().sum::<usize>() as f64 * dt_h / l.len() as f64
        }
    };
    Windows {
        hours,
        overall,
        overall_hs,
        per_month,
        edges_h: WINDOW_EDGES_H.to_vec(),
        histogram,
        histogram_hs: hist(hs_ok),
        mean_length_h: Estimate::of(
            &op_rep.iter().map(|o| mean_len(o)).collect::<Vec<_>>(),
            false,
        ),
        mean_length_hs_h: mean_len(hs_ok),
        count: Estimate::of(
            &op_rep
                .iter()
                .map(|o| window_lengths(o).len() as f64)
                .collect::<Vec<_>>(),
            false,
        ),
        count_hs: window_lengths(hs_ok).len() as f64,
    }
}

fn opt(v: Option<f64>) -> Value {
    Value::Float(v)
}

/// The results table: the run's inputs, its verdict, then every metric (sorted by name).
fn results_table(
    c: &Campaign,
    specs: &[RunSpec],
    rows: &[&RunRow],
    verdicts: &[Verdict],
) -> ResultsTable {
    let mut cols: Vec<(String, Kind)> = [
        ("run_id", Kind::Int),
        ("cell_id", Kind::Int),
        ("config_id", Kind::Int),
        ("heading_id", Kind::Int),
        ("seed_id", Kind::Int),
        ("key", Kind::Text),
        ("configuration", Kind::Text),
        ("status", Kind::Text),
        ("message", Kind::Text),
        ("cell_probability", Kind::Float),
        ("hs_m", Kind::Float),
        ("tp_s", Kind::Float),
        ("tz_s", Kind::Float),
        ("gamma", Kind::Float),
        ("spectrum", Kind::Text),
        ("heading_deg", Kind::Float),
        ("wave_direction_deg", Kind::Float),
        ("vessel_heading_deg", Kind::Float),
        ("spreading", Kind::Text),
        ("spreading_exponent", Kind::Float),
        ("swell_hs_m", Kind::Float),
        ("swell_tp_s", Kind::Float),
        ("swell_heading_deg", Kind::Float),
        ("slew_deg", Kind::Float),
        ("luff_deg", Kind::Float),
        ("stroke_m", Kind::Float),
        ("mode", Kind::Text),
        ("run_duration_s", Kind::Float),
        ("evaluate_from_s", Kind::Float),
        ("seed", Kind::Int),
        ("operable", Kind::Int),
        ("limiting_criterion", Kind::Text),
        ("utilisation", Kind::Float),
    ]
    .iter()
    .map(|(n, k)| (n.to_string(), *k))
    .collect();
    for cr in &c.criteria {
        cols.push((format!("u.{}", cr.key), Kind::Float));
    }
    let mut num_keys: std::collections::BTreeSet<String> = Default::default();
    let mut text_keys: std::collections::BTreeSet<String> = Default::default();
    for r in rows {
        num_keys.extend(r.values.keys().cloned());
        text_keys.extend(r.text.keys().cloned());
    }
    // metric names are unique among themselves; one equal to an input column's name is
    // prefixed `summary.`
    let fixed: std::collections::BTreeSet<String> = cols.iter().map(|c| c.0.clone()).collect();
    let name = |k: &String| {
        if fixed.contains(k) {
            format!("summary.{k}")
        } else {
            k.clone()
        }
    };
    for k in &num_keys {
        cols.push((name(k), Kind::Float));
    }
    for k in &text_keys {
        cols.push((name(k), Kind::Text));
    }
    let mut out = Vec::with_capacity(specs.len());
    for ((s, r), v) in specs.iter().zip(rows).zip(verdicts) {
        let sw = s.sea.swell.as_ref();
        let mut row = vec![
            Value::Int(s.run_id as i64),
            Value::Int(s.cell_id as i64),
            Value::Int(s.config_id as i64),
            Value::Int(s.heading_id as i64),
            Value::Int(s.seed_id as i64),
            Value::Text(Some(s.key.clone())),
            Value::Text(Some(s.configuration.clone())),
            Value::Text(Some(if r.ok { "ok" } else { "failed" }.into())),
            Value::Text((!r.message.is_empty()).then(|| r.message.clone())),
            opt(Some(c.cells[s.cell_id].weight)),
            opt(Some(s.sea.hs_m)),
            opt(Some(s.sea.tp_s)),
            opt(s.sea.tz_s),
            opt(s.sea.gamma),
            Value::Text(Some(s.sea.spectrum.clone())),
            opt(Some(s.sea.heading_deg)),
            opt(s.sea.wave_direction_deg),
            opt(s.sea.vessel_heading_deg),
            Value::Text(Some(s.sea.spreading.clone())),
            opt(s.sea.spreading_exponent),
            opt(sw.map(|x| x.hs_m)),
            opt(sw.map(|x| x.tp_s)),
            opt(sw.map(|x| x.heading_deg)),
            opt(Some(s.slew_deg)),
            opt(Some(s.luff_deg)),
            opt(Some(s.stroke_m)),
            Value::Text(Some(if s.chm { "chm" } else { "ptm" }.into())),
            opt(Some(s.duration_s)),
            opt(Some(s.evaluate_from_s)),
            Value::Int(s.seed as i64),
            Value::Int(i64::from(v.pass)),
            Value::Text(Some(v.limiting.clone())),
            opt(Some(v.utilisation)),
        ];
        for e in &v.each {
            row.push(opt(Some(e.1)));
        }
        for k in &num_keys {
            row.push(opt(r.values.get(k).copied().flatten()));
        }
        for k in &text_keys {
            row.push(Value::Text(r.text.get(k).cloned()));
        }
        out.push(row);
    }
    ResultsTable {
        columns: cols,
        rows: out,
    }
}
