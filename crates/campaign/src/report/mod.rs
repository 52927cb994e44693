//! The campaign report: `report.html` (self-contained, readable offline: figures as inline
//! SVG, no external resources) and the figures beside it as `figures/<stem>.png` and `.svg`:
//! the operability heat map over Hs × period, the limiting-criterion map, per-month bars with
//! intervals, the window-length histogram and persistence curves (series), the heading rose;
//! then the tables (answers, months, headings, sectors, windows, go/no-go, cells, runs) and the
//! inputs and versions.

pub mod figures;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use figures::{BarSeries, Content, Figure, GridBox, LineSeries, RosePanel, Wedge, GREY, PALETTE};
use plotters::style::RGBColor;

use crate::answers::{sector_label, Assembled, ConfigAnswers};
use crate::criteria::{NOT_SIMULATED, SIMULATION_FAILED};
use crate::input::{Campaign, CampaignError, Heading, SeaKind};
use crate::stats::Estimate;
use crate::table::Value;

/// Rows of the run table shown in the page (all rows are in `results.csv`).
pub const MAX_RUN_ROWS: usize = 2000;
/// Records of a hindcast's go/no-go list shown in the page (a forecast shows all).
pub const MAX_GO_ROWS_SERIES: usize = 72;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn pct(v: f64) -> String {
    if v.is_finite() {
        // + 0.0: no "-0.0 %"
        format!("{:.1} %", v * 100.0 + 0.0)
    } else {
        "\u{2013}".into()
    }
}

fn est(e: &Estimate) -> String {
    match (e.lo, e.hi) {
        (Some(l), Some(h)) => format!("{} [{} – {}]", pct(e.mean), pct(l), pct(h)),
        _ => pct(e.mean),
    }
}

fn num(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else if v.is_nan() {
        "\u{2013}".into()
    } else {
        "∞".into()
    }
}

/// Colour of a limiting criterion (campaign order; grey: not simulated; dark red: failed).
fn criterion_color(c: &Campaign, key: &str) -> RGBColor {
    if key == NOT_SIMULATED {
        return GREY;
    }
    if key == SIMULATION_FAILED {
        return figures::FAILED;
    }
    let i = c.criteria.iter().position(|x| x.key == key).unwrap_or(0);
    PALETTE[i % PALETTE.len()]
}

fn pale(c: RGBColor) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * 0.72).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// Smallest positive spacing of sorted distinct values (class width), or `fallback`.
fn spacing(mut v: Vec<f64>, fallback: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 1e-9)
        .fold(f64::INFINITY, f64::min)
        .min(if v.len() < 2 { fallback } else { f64::INFINITY })
}

fn suffix(c: &Campaign, k: usize) -> String {
    if c.operation.configurations.len() > 1 {
        format!("_{}", k + 1)
    } else {
        String::new()
    }
}

/// The figures of configuration `k`.
pub fn figures(c: &Campaign, k: usize, a: &ConfigAnswers) -> Vec<Figure> {
    let sfx = suffix(c, k);
    let tz = c.sea.tz_classes;
    let period = if tz { "Tz" } else { "Tp" };
    let (w, h) = if c.sea.kind == SeaKind::Scatter {
        (
            spacing(a.grid.iter().map(|g| g.period_s).collect(), 1.0),
            spacing(a.grid.iter().map(|g| g.hs_m).collect(), 1.0),
        )
    } else {
        (c.sea.tp_bin, c.sea.hs_bin)
    };
    let conf = if c.operation.configurations.len() > 1 {
        format!(" — {}", a.configuration)
    } else {
        String::new()
    };
    let mut out = Vec::new();
    out.push(Figure {
        stem: format!("operability_map{sfx}"),
        title: format!(
            "Operability over Hs × {period} (share of the seeds passing every criterion){conf}"
        ),
        content: Content::Grid {
            x_label: format!("{period} [s]"),
            y_label: "Hs [m]".into(),
            boxes: a
                .grid
                .iter()
                .map(|g| GridBox {
                    x: g.period_s,
                    y: g.hs_m,
                    w,
                    h,
                    color: if g.limiting == NOT_SIMULATED {
                        GREY
                    } else {
                        figures::scale(g.operability)
                    },
                    label: if g.limiting == NOT_SIMULATED {
                        "n/s".into()
                    } else {
                        format!("{:.0}%", g.operability * 100.0)
                    },
                })
                .collect(),
            legend: Vec::new(),
        },
    });
    let mut used: Vec<String> = Vec::new();
    for g in &a.grid {
        if !used.contains(&g.limiting) {
            used.push(g.limiting.clone());
        }
    }
    used.sort_by_key(|k| {
        c.criteria
            .iter()
            .position(|x| &x.key == k)
            .unwrap_or(usize::MAX)
    });
    let mut legend: Vec<(String, RGBColor)> = used
        .iter()
        .map(|k| {
            let what = if k == NOT_SIMULATED {
                format!(
                    "not simulated (Hs above {} m)",
                    c.sea.hs_max.unwrap_or(f64::NAN)
                )
            } else if k == SIMULATION_FAILED {
                "simulation failed".into()
            } else {
                k.clone()
            };
            (what, criterion_color(c, k))
        })
        .collect();
    legend.push((
        "pale: every seed passes (the criterion closest to its limit); numbers: share of the seeds passing".into(),
        RGBColor(235, 235, 235),
    ));
    out.push(Figure {
        stem: format!("limiting_map{sfx}"),
        title: format!("Limiting criterion per Hs × {period} class{conf}"),
        content: Content::Grid {
            x_label: format!("{period} [s]"),
            y_label: "Hs [m]".into(),
            boxes: a
                .grid
                .iter()
                .map(|g| {
                    let col = criterion_color(c, &g.limiting);
                    GridBox {
                        x: g.period_s,
                        y: g.hs_m,
                        w,
                        h,
                        color: if g.operability >= 1.0 - 1e-12 {
                            pale(col)
                        } else {
                            col
                        },
                        label: if g.limiting == NOT_SIMULATED {
                            "n/s".into()
                        } else {
                            format!("{:.0}%", g.operability * 100.0)
                        },
                    }
                })
                .collect(),
            legend,
        },
    });
    let blue = PALETTE[0];
    if !a.per_month.is_empty() {
        let iv = |e: &Estimate| e.lo.zip(e.hi);
        out.push(Figure {
            stem: format!("months{sfx}"),
            title: format!("Operability per month, 95 % interval from the seeds{conf}"),
            content: Content::Bars {
                groups: a
                    .per_month
                    .iter()
                    .map(|g| g.label[..3].to_string())
                    .collect(),
                y_label: "operability [-]".into(),
                y_max: 1.05,
                series: vec![
                    BarSeries {
                        label: "simulated gangway (criteria)".into(),
                        color: blue,
                        values: a.per_month.iter().map(|g| g.operability.mean).collect(),
                        interval: a.per_month.iter().map(|g| iv(&g.operability)).collect(),
                    },
                    BarSeries {
                        label: format!("Hs ≤ {} m", c.answers.hs_threshold),
                        color: GREY,
                        values: a.per_month.iter().map(|g| g.hs_threshold).collect(),
                        interval: vec![None; a.per_month.len()],
                    },
                ],
            },
        });
    }
    if let Some(wd) = &a.windows {
        let labels: Vec<String> = wd
            .edges_h
            .iter()
            .enumerate()
            .map(|(i, e)| match wd.edges_h.get(i + 1) {
                Some(n) => format!("{e:.0}–{n:.0} h"),
                None => format!("≥ {e:.0} h"),
            })
            .collect();
        let ymax = wd
            .histogram
            .iter()
            .map(|e| e.hi.unwrap_or(e.mean))
            .chain(wd.histogram_hs.iter().copied())
            .fold(1.0, f64::max)
            * 1.15;
        out.push(Figure {
            stem: format!("windows{sfx}"),
            title: format!("Weather windows: number of operable spells by length{conf}"),
            content: Content::Bars {
                groups: labels,
                y_label: "windows [-]".into(),
                y_max: ymax,
                series: vec![
                    BarSeries {
                        label: "simulated gangway (mean of the seeds, 95 % interval)".into(),
                        color: blue,
                        values: wd.histogram.iter().map(|e| e.mean).collect(),
                        interval: wd.histogram.iter().map(|e| e.lo.zip(e.hi)).collect(),
                    },
                    BarSeries {
                        label: format!("Hs ≤ {} m", c.answers.hs_threshold),
                        color: GREY,
                        values: wd.histogram_hs.clone(),
                        interval: vec![None; wd.histogram_hs.len()],
                    },
                ],
            },
        });
        let xmax = wd.hours.iter().copied().fold(1.0, f64::max);
        out.push(Figure {
            stem: format!("persistence{sfx}"),
            title: format!(
                "Probability that a window of at least N hours starts at a random time{conf}"
            ),
            content: Content::Lines {
                x_label: "N [h]".into(),
                y_label: "P(window ≥ N) [-]".into(),
                x_range: (0.0, xmax * 1.05),
                y_range: (0.0, 1.05),
                series: vec![
                    LineSeries {
                        label: "simulated gangway, 95 % interval".into(),
                        color: blue,
                        points: wd
                            .hours
                            .iter()
                            .zip(&wd.overall)
                            .map(|(h, e)| (*h, e.mean))
                            .collect(),
                        band: wd
                            .hours
                            .iter()
                            .zip(&wd.overall)
                            .filter_map(|(h, e)| e.lo.zip(e.hi).map(|(l, u)| (*h, l, u)))
                            .collect(),
                        dashed: false,
                    },
                    LineSeries {
                        label: format!("Hs ≤ {} m", c.answers.hs_threshold),
                        color: GREY,
                        points: wd
                            .hours
                            .iter()
                            .zip(&wd.overall_hs)
                            .map(|(h, p)| (*h, *p))
                            .collect(),
                        band: Vec::new(),
                        dashed: true,
                    },
                ],
            },
        });
    }
    // heading rose
    let mut panels = Vec::new();
    let fixed = matches!(c.operation.heading, Heading::Fixed(_));
    if !fixed {
        // wedges as wide as the closest two candidates are apart, at most 45°
        let cands = c.operation.heading.candidates();
        let mut gap: f64 = 45.0;
        for (i, x) in cands.iter().enumerate() {
            for y in &cands[i + 1..] {
                let d = (x - y).rem_euclid(360.0);
                gap = gap.min(d.min(360.0 - d));
            }
        }
        let width = gap * 0.92;
        panels.push(RosePanel {
            title: "by relative heading (bow up, port left)".into(),
            axes: [
                "bow".into(),
                "starboard".into(),
                "stern".into(),
                "port".into(),
            ],
            wedges: a
                .per_heading
                .iter()
                .zip(c.operation.heading.candidates())
                .map(|(g, beta)| Wedge {
                    angle: (180.0 - beta).rem_euclid(360.0),
                    width,
                    value: g.operability.mean,
                    label: format!("{beta}°: {}", pct(g.operability.mean)),
                })
                .collect(),
        });
    }
    if let Some(ns) = c.sea.sectors {
        let width = 360.0 / ns as f64;
        panels.push(RosePanel {
            title: if fixed {
                format!(
                    "by wave direction (vessel heading {}°)",
                    c.operation.heading.candidates()[0]
                )
            } else {
                "by wave direction (north up)".into()
            },
            // the sector labels name the directions; only north is marked
            axes: ["N".into(), String::new(), String::new(), String::new()],
            wedges: a
                .per_sector
                .iter()
                .map(|g| Wedge {
                    angle: g.index as f64 * width,
                    width: width * 0.92,
                    value: g.operability.mean,
                    label: format!("{} {}", g.label, pct(g.operability.mean)),
                })
                .collect(),
        });
    }
    if !panels.is_empty() {
        out.push(Figure {
            stem: format!("heading_rose{sfx}"),
            title: format!("Operability by heading and wave direction{conf}"),
            content: Content::Rose(panels),
        });
    }
    out
}

const SCRIPT: &str = "<script>(function(){var f=document.getElementById('run-filter');\
var t=document.getElementById('run-table');if(f&&t){f.addEventListener('input',function(){\
var q=f.value.toLowerCase();var rows=t.tBodies[0].rows;for(var i=0;i<rows.length;i++){\
rows[i].style.display=rows[i].textContent.toLowerCase().indexOf(q)<0?'none':'';}});}\
document.documentElement.setAttribute('data-report-ready','1');})();</script>";

/// Writes `figures/*.png|svg` and `report.html` into `out`; returns the files written.
pub fn write(c: &Campaign, out: &Path, a: &Assembled) -> Result<Vec<PathBuf>, CampaignError> {
    gw_report::register_font();
    let werr = |e: gw_record::RecordError| CampaignError::Output(e.to_string());
    let fig_dir = out.join("figures");
    std::fs::create_dir_all(&fig_dir)
        .map_err(|e| CampaignError::Output(format!("cannot create {}: {e}", fig_dir.display())))?;
    let mut files = Vec::new();
    let mut all: Vec<(usize, Vec<(Figure, String)>)> = Vec::new();
    for (k, ca) in a.answers.configurations.iter().enumerate() {
        let mut figs = Vec::new();
        for f in figures(c, k, ca) {
            let svg = f.svg()?;
            let png = f.png()?;
            let (ps, pp) = (
                fig_dir.join(format!("{}.svg", f.stem)),
                fig_dir.join(format!("{}.png", f.stem)),
            );
            gw_record::write_atomic(&ps, svg.as_bytes()).map_err(werr)?;
            gw_record::write_atomic(&pp, &png).map_err(werr)?;
            files.push(pp);
            files.push(ps);
            figs.push((f, svg));
        }
        all.push((k, figs));
    }
    let html = page(c, a, &all);
    let path = out.join("report.html");
    gw_record::write_atomic(&path, html.as_bytes()).map_err(werr)?;
    files.push(path);
    Ok(files)
}

fn page(c: &Campaign, a: &Assembled, figs: &[(usize, Vec<(Figure, String)>)]) -> String {
    let ans = &a.answers;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width,initial-scale=1\"><title>{} — campaign</title>{}<style>{}</style></head><body>\n",
        esc(&c.name),
        gw_report::html::ERROR_CATCHER,
        gw_report::html::STYLE
    );
    let _ = write!(
        h,
        "<h1>Campaign {}</h1><div id=\"js-errors\"></div>",
        esc(&c.name)
    );
    if !c.description.is_empty() {
        let _ = write!(h, "<p>{}</p>", esc(&c.description));
    }
    let sea_kind = match c.sea.kind {
        SeaKind::Scatter => "scatter diagram",
        SeaKind::Series => "metocean series (hindcast)",
        SeaKind::Forecast => "forecast series",
    };
    let op = &c.operation;
    let n_cells = c.cells.len();
    let n_sim = c.cells.iter().filter(|x| x.simulated).count();
    let _ = write!(
        h,
        "<p>{} <code>{}</code>: {} conditions in {} cells ({} simulated); {} runs ({} seeds, {} s each, criteria from {} s on){}; gw-campaign {}.</p>",
        sea_kind,
        esc(&c.sea.source),
        c.conditions.len(),
        n_cells,
        n_sim,
        ans.runs,
        ans.seeds,
        op.duration,
        op.evaluate_from,
        if ans.failed_runs > 0 { format!(", <span class=\"alarm\">{} failed</span>", ans.failed_runs) } else { String::new() },
        env!("CARGO_PKG_VERSION")
    );
    h.push_str("<nav><a href=\"#answers\">Answers</a><a href=\"#figures\">Figures</a><a href=\"#tables\">Tables</a><a href=\"#runs\">Runs</a><a href=\"#inputs\">Inputs</a></nav>\n");

    // answers
    h.push_str("<h2 id=\"answers\">Answers</h2><table><tr><th>configuration</th><th>operability [95 % interval from the seeds]</th>");
    let _ = write!(h, "<th>Hs ≤ {} m</th>", c.answers.hs_threshold);
    let has_windows = ans.configurations.iter().any(|x| x.windows.is_some());
    if has_windows {
        h.push_str(
            "<th>windows</th><th>mean window [h]</th><th>mean window, Hs threshold [h]</th>",
        );
    }
    h.push_str("<th>limiting (share of the non-operable time)</th></tr>");
    for ca in &ans.configurations {
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>",
            esc(&ca.configuration),
            est(&ca.overall),
            pct(ca.overall_hs)
        );
        if let Some(w) = &ca.windows {
            let iv = |e: &Estimate| match (e.lo, e.hi) {
                (Some(l), Some(u)) => format!("{} [{} – {}]", num(e.mean, 1), num(l, 1), num(u, 1)),
                _ => num(e.mean, 1),
            };
            let _ = write!(
                h,
                "<td class=\"n\">{} (Hs: {})</td><td class=\"n\">{}</td><td class=\"n\">{}</td>",
                iv(&w.count),
                num(w.count_hs, 0),
                iv(&w.mean_length_h),
                num(w.mean_length_hs_h, 1)
            );
        }
        let lim: Vec<String> = ca
            .limiting_share
            .iter()
            .map(|(k, s)| format!("{} {}", esc(k), pct(*s)))
            .collect();
        let _ = write!(h, "<td>{}</td></tr>", lim.join(", "));
    }
    h.push_str("</table>");

    // figures
    h.push_str(
        "<h2 id=\"figures\">Figures</h2><p>PNG and SVG of each in <code>figures/</code>.</p>",
    );
    for (_, fs) in figs {
        for (f, svg) in fs {
            let _ = write!(
                h,
                "<div class=\"fig\" id=\"fig-{}\">{}</div>",
                esc(&f.stem),
                svg
            );
        }
    }

    // tables
    h.push_str("<h2 id=\"tables\">Tables</h2>");
    for ca in &ans.configurations {
        if ans.configurations.len() > 1 {
            let _ = write!(h, "<h3>{}</h3>", esc(&ca.configuration));
        }
        let group_table = |h: &mut String, title: &str, groups: &[crate::answers::Group]| {
            if groups.is_empty() {
                return;
            }
            let _ = write!(
                h,
                "<h3>{title}</h3><table><tr><th></th><th>probability</th><th>operability [95 %]</th><th>Hs ≤ {} m</th></tr>",
                c.answers.hs_threshold
            );
            for g in groups {
                let _ = write!(
                    h,
                    "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                    esc(&g.label),
                    pct(g.weight),
                    est(&g.operability),
                    pct(g.hs_threshold)
                );
            }
            h.push_str("</table>");
        };
        group_table(&mut h, "Per month", &ca.per_month);
        group_table(
            &mut h,
            "Per heading (held in every sea state)",
            &ca.per_heading,
        );
        group_table(&mut h, "Per direction sector (waves from)", &ca.per_sector);
        if let Some(w) = &ca.windows {
            h.push_str(
                "<h3>Persistence: P(window ≥ N h) by starting month</h3><table><tr><th>month</th>",
            );
            for n in &w.hours {
                let _ = write!(
                    h,
                    "<th>≥ {n} h</th><th>Hs ≤ {} m</th>",
                    c.answers.hs_threshold
                );
            }
            h.push_str("</tr><tr><td>all</td>");
            for (e, p) in w.overall.iter().zip(&w.overall_hs) {
                let _ = write!(
                    h,
                    "<td class=\"n\">{}</td><td class=\"n\">{}</td>",
                    est(e),
                    pct(*p)
                );
            }
            h.push_str("</tr>");
            for (m, es, ps) in &w.per_month {
                let _ = write!(h, "<tr><td>{}</td>", crate::time::MONTHS[*m as usize - 1]);
                for (e, p) in es.iter().zip(ps) {
                    let _ = write!(
                        h,
                        "<td class=\"n\">{}</td><td class=\"n\">{}</td>",
                        est(e),
                        pct(*p)
                    );
                }
                h.push_str("</tr>");
            }
            h.push_str("</table>");
        }
        if !ca.go_no_go.is_empty() {
            let all = c.sea.kind == SeaKind::Forecast;
            let shown = if all {
                ca.go_no_go.len()
            } else {
                ca.go_no_go.len().min(MAX_GO_ROWS_SERIES)
            };
            let _ = write!(
                h,
                "<h3>Go / no-go{}</h3><table><tr><th>time (UTC)</th><th>Hs [m]</th><th>Tp [s]</th><th>from [deg]</th><th>heading [deg]</th><th>seeds passing</th><th>go</th><th>limiting</th><th>Hs ≤ {} m</th></tr>",
                if all { String::new() } else { format!(" (first {shown} of {} records; all in go_no_go.csv)", ca.go_no_go.len()) },
                c.answers.hs_threshold
            );
            for g in ca.go_no_go.iter().take(shown) {
                let _ = write!(
                    h,
                    "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"{}\">{}</td><td>{}</td><td>{}</td></tr>",
                    g.time,
                    num(g.hs_m, 2),
                    num(g.tp_s, 1),
                    g.direction_deg.map(|d| num(d, 0)).unwrap_or_default(),
                    num(g.heading_deg, 0),
                    pct(g.p_go),
                    if g.go { "" } else { "alarm" },
                    if g.go { "go" } else { "no-go" },
                    esc(&g.limiting),
                    if g.hs_go { "go" } else { "no-go" }
                );
            }
            h.push_str("</table>");
        }
        h.push_str("<h3>Cells</h3><table><tr><th>cell</th><th>Hs [m]</th><th>Tp [s]</th><th>Tz [s]</th><th>sector</th><th>probability</th><th>heading [deg]</th><th>seeds passing</th><th>per heading</th><th>limiting</th><th>utilisation</th></tr>");
        for x in &ca.cells {
            let _ = write!(
                h,
                "<tr><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}</td></tr>",
                x.cell_id,
                num(x.hs_m, 2),
                num(x.tp_s, 2),
                x.tz_s.map(|v| num(v, 1)).unwrap_or_default(),
                x.sector.map(|s| sector_label(s, c.sea.sectors.unwrap_or(1))).unwrap_or_default(),
                pct(x.weight),
                num(x.heading_deg, 0),
                if x.simulated { pct(x.pass_fraction) } else { "not simulated".into() },
                x.pass_by_heading.iter().map(|p| format!("{:.0}%", p * 100.0)).collect::<Vec<_>>().join(" "),
                esc(&x.limiting),
                x.utilisation.map(|u| num(u, 3)).unwrap_or_else(|| "∞".into())
            );
        }
        h.push_str("</table>");
    }

    // runs
    let t = &a.table;
    let shown_cols: Vec<&str> = [
        "run_id",
        "cell_id",
        "configuration",
        "heading_id",
        "seed",
        "hs_m",
        "tp_s",
        "heading_deg",
        "status",
        "operable",
        "limiting_criterion",
        "utilisation",
        "window.tip_error_max_m",
        "window.tip_acceleration_utilisation",
        "window.alarm_time_s",
        "window.power_peak_total_kw",
        "tip_error_rms_m",
    ]
    .into_iter()
    .filter(|n| t.column(n).is_some())
    .collect();
    let _ = write!(
        h,
        "<h2 id=\"runs\">Runs</h2><p>{} runs, {} columns each in <code>results.csv</code> and <code>results.parquet</code> (every summary statistic, the window metrics, the inputs and the seed); shown: {} columns{}. Filter: <input id=\"run-filter\" type=\"search\" placeholder=\"e.g. failed, tip_acceleration\"></p><table id=\"run-table\"><thead><tr>",
        t.rows.len(),
        t.columns.len(),
        shown_cols.len(),
        if t.rows.len() > MAX_RUN_ROWS { format!(", the first {MAX_RUN_ROWS} rows") } else { String::new() }
    );
    for n in &shown_cols {
        let _ = write!(h, "<th>{}</th>", esc(n));
    }
    h.push_str("</tr></thead><tbody>");
    let idx: Vec<usize> = shown_cols.iter().filter_map(|n| t.column(n)).collect();
    for r in t.rows.iter().take(MAX_RUN_ROWS) {
        h.push_str("<tr>");
        for &j in &idx {
            match &r[j] {
                Value::Int(v) => {
                    let _ = write!(h, "<td class=\"n\">{v}</td>");
                }
                Value::Float(Some(v)) => {
                    let _ = write!(h, "<td class=\"n\">{}</td>", num(*v, 4));
                }
                Value::Float(None) => h.push_str("<td></td>"),
                Value::Text(Some(s)) => {
                    let _ = write!(h, "<td>{}</td>", esc(s));
                }
                Value::Text(None) => h.push_str("<td></td>"),
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table>");

    // inputs
    h.push_str("<h2 id=\"inputs\">Inputs and versions</h2><h3>Criteria</h3><table><tr><th>criterion</th><th>limit</th><th>metric</th><th>meaning</th></tr>");
    for cr in &c.criteria {
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"n\">{} {} {}</td><td><code>{}</code></td><td>{}</td></tr>",
            esc(&cr.key),
            if cr.at_least { "≥" } else { "≤" },
            cr.limit,
            esc(&cr.unit),
            esc(&cr.metric),
            esc(&cr.what)
        );
    }
    h.push_str("</table><h3>Operation</h3><table>");
    let heading = match &op.heading {
        Heading::Fixed(v) => format!("fixed vessel heading {v}° (clockwise from north)"),
        Heading::Relative(v) => format!(
            "relative heading β = {v}° (direction of travel in vessel axes; 180° head seas)"
        ),
        Heading::Best(v) => format!("best of β = {v:?}°"),
    };
    let rows: Vec<(&str, String)> = vec![
        (
            "base scenario",
            op.scenario_file
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "built in (DEFAULT_BASE_SCENARIO)".into()),
        ),
        ("RAOs", op.rao.clone()),
        ("mode", if op.chm { "CHM".into() } else { "PTM".into() }),
        ("duration per sea state", format!("{} s", op.duration)),
        (
            "criteria evaluated from",
            format!("{} s (AMC lock at {} s)", op.evaluate_from, op.amc_on_time),
        ),
        (
            "seeds",
            format!(
                "{} per cell (campaign seed {}; the wave seed of each run is in the run table)",
                op.seeds, op.seed
            ),
        ),
        ("heading", heading),
        (
            "configurations",
            op.configurations
                .iter()
                .map(|k| {
                    format!(
                        "{}: slew {:.1}°, luff {:.1}°, stroke {} m",
                        k.name,
                        k.slew.to_degrees(),
                        k.luff.to_degrees(),
                        k.stroke
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
        ),
        (
            "allowable tip accelerations (App. A table 10)",
            format!("{:?} m/s²", op.tip_acceleration_allowable),
        ),
        (
            "spectrum",
            format!(
                "{}{}",
                c.sea.family.name(),
                c.sea
                    .gamma
                    .map(|g| format!(", γ = {g}"))
                    .unwrap_or_else(|| ", γ from DNV-RP-C205".into())
            ),
        ),
        (
            "spreading",
            format!(
                "{} {}",
                c.sea.spreading.kind,
                c.sea
                    .spreading
                    .exponent
                    .map(|e| e.to_string())
                    .unwrap_or_default()
            ),
        ),
        (
            "data",
            format!("{} (digest {})", c.sea.source, c.sea.digest),
        ),
        (
            "classes",
            if c.sea.kind == SeaKind::Scatter {
                "as in the diagram".into()
            } else {
                format!(
                    "Hs {} m × Tp {} s, interval {} h",
                    c.sea.hs_bin,
                    c.sea.tp_bin,
                    c.sea.interval.unwrap_or(f64::NAN) / 3600.0
                )
            },
        ),
        (
            "simulated up to",
            c.sea
                .hs_max
                .map(|m| format!("Hs {m} m"))
                .unwrap_or_else(|| "all cells".into()),
        ),
        (
            "tool",
            format!(
                "gw-campaign {} (gangway-sim workspace)",
                env!("CARGO_PKG_VERSION")
            ),
        ),
    ];
    for (k, v) in rows {
        let _ = write!(h, "<tr><td>{}</td><td>{}</td></tr>", esc(k), esc(&v));
    }
    h.push_str("</table>");
    let _ = write!(
        h,
        "<details><summary>campaign file {}</summary><pre>{}</pre></details><details><summary>base scenario</summary><pre>{}</pre></details>",
        esc(&c.file),
        esc(&c.text),
        esc(&op.scenario_text)
    );
    h.push_str(SCRIPT);
    h.push_str("</body></html>\n");
    h
}
