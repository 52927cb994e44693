//! `gangway campaign <CAMPAIGN.toml> [--out DIR] [--jobs N] [--dry-run]`: a campaign of runs
//! over a scatter diagram or a metocean series (`docs/campaigns.md`). Runs are stored in
//! `<out>/runs/` as they finish; running the command again after an interruption (even
//! `kill -9`) runs only what is missing and writes the same results. With everything stored
//! it only re-assembles and re-draws (change the criteria or the answers' settings freely:
//! they do not change the runs).

use std::path::PathBuf;

use gw_campaign::engine;
use gw_campaign::{Campaign, CampaignError};

use crate::run::{say, Failure};

/// Arguments of `gangway campaign`.
#[derive(clap::Args)]
pub struct Args {
    /// Campaign file (TOML; see docs/campaigns.md).
    campaign: PathBuf,
    /// Output directory (default: out/campaigns/<campaign name>); stored runs in it are reused.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    jobs: Option<u32>,
    /// Print the number of runs and the estimated wall time; run nothing.
    #[arg(long)]
    dry_run: bool,
    /// No progress bar and no summary on the terminal.
    #[arg(long, short)]
    quiet: bool,
}

fn fail(e: CampaignError) -> Failure {
    match e {
        CampaignError::Input(f) => Failure::Input(f.into()),
        CampaignError::Scenario(s) => Failure::Input(s),
        CampaignError::Results(s) | CampaignError::Output(s) => Failure::Output(s),
    }
}

fn hms(s: f64) -> String {
    if !s.is_finite() {
        return "unknown".into();
    }
    let s = s.round() as u64;
    match (s / 3600, (s % 3600) / 60, s % 60) {
        (0, 0, x) => format!("{x} s"),
        (0, m, x) => format!("{m} min {x:02} s"),
        (h, m, _) => format!("{h} h {m:02} min"),
    }
}

fn pct(v: f64) -> String {
    format!("{:.1} %", v * 100.0)
}

/// Runs `gangway campaign`.
pub fn main(a: Args) -> Result<(), Failure> {
    let c = Campaign::load(&a.campaign).map_err(fail)?;
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("out")
            .join("campaigns")
            .join(crate::sanitize(&c.name))
    });
    let jobs = a.jobs.map(|j| j as usize).unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let plan = engine::plan(&c, &out);
    let op = &c.operation;
    let sim = c.cells.iter().filter(|x| x.simulated).count();
    let head = format!(
        "campaign {}: {} cells ({} simulated) × {} configuration(s) × {} heading(s) × {} seed(s) = {} runs of {} s; {} stored, {} to do ({:.1} h simulated)",
        c.name,
        c.cells.len(),
        sim,
        op.configurations.len(),
        op.heading.candidates().len(),
        op.seeds,
        plan.specs.len(),
        op.duration,
        plan.done(),
        plan.todo.len(),
        plan.todo_seconds() / 3600.0
    );
    if a.dry_run {
        let e = engine::estimate(&plan, jobs);
        say(&head);
        say(&format!(
            "dry run: estimated wall time {} on {} worker(s) at {:.0}× real time per worker ({})",
            hms(e.wall_seconds),
            jobs.min(e.todo.max(1)),
            e.realtime_factor,
            e.basis
        ));
        return Ok(());
    }
    if !a.quiet {
        say(&head);
    }
    let bar = if a.quiet || plan.todo.is_empty() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new((plan.todo_seconds() * 1e3) as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} campaign [{bar:40}] {percent:>3}% {msg} eta {eta}",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        b
    };
    let todo = plan.todo.len();
    let done = engine::execute(&c, &out, &plan, jobs, &|p| {
        bar.set_position((p.done_seconds * 1e3) as u64);
        bar.set_message(format!("run {}/{}", p.done, todo));
    })
    .map_err(fail)?;
    bar.finish_and_clear();
    engine::write_outputs(&c, &out, &done).map_err(fail)?;
    if a.quiet {
        return Ok(());
    }
    let ans = &done.answers;
    for ca in &ans.configurations {
        let ci = match (ca.overall.lo, ca.overall.hi) {
            (Some(l), Some(h)) => {
                format!(" [{} – {}, 95 % from {} seeds]", pct(l), pct(h), ans.seeds)
            }
            _ => String::new(),
        };
        say(&format!(
            "  {}: operability {}{}; Hs ≤ {} m: {}",
            ca.configuration,
            pct(ca.overall.mean),
            ci,
            ans.hs_threshold_m,
            pct(ca.overall_hs)
        ));
        let lim: Vec<String> = ca
            .limiting_share
            .iter()
            .take(3)
            .map(|(k, s)| format!("{k} {}", pct(*s)))
            .collect();
        if !lim.is_empty() {
            say(&format!(
                "    limiting (share of the non-operable time): {}",
                lim.join(", ")
            ));
        }
        if let Some(w) = &ca.windows {
            say(&format!(
                "    windows: {:.1} (Hs threshold {:.0}), mean length {:.1} h (Hs threshold {:.1} h)",
                w.count.mean, w.count_hs, w.mean_length_h.mean, w.mean_length_hs_h
            ));
        }
    }
    if ans.failed_runs > 0 {
        say(&format!(
            "  {} run(s) failed (results.csv: status, message)",
            ans.failed_runs
        ));
    }
    say(&format!("outputs in {}", out.display()));
    Ok(())
}
