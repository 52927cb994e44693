//! `gangway`: the command-line front end of the AMC gangway simulator.
//!
//! ```text
//! gangway quayside <TEST_ID> [--out DIR] [--amc on|off]   # thesis App. A tests, e.g. 13100
//! gangway run <SCENARIO.toml> [--out DIR]                 # a scenario file
//! gangway scenario check <FILE>                           # validate a scenario or parameter file
//! gangway tests                                           # list the quayside test ids
//! gangway params                                          # print the built-in parameter file
//! ```
//!
//! Exit codes: 0 success, 1 the simulation failed (numerical trouble, reported with time and
//! signal), 2 bad input (file, key or line named) or output error.

mod campaign;
mod run;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "gangway",
    version,
    about = "Simulator of actively motion-compensated offshore gangways (Kenz EH 16-26/1800 built in)"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Clone, Copy, ValueEnum)]
enum OnOff {
    On,
    Off,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
    Parquet,
}

#[derive(clap::Args, Clone)]
struct RunOpts {
    /// Output directory (default: out/<test id or scenario name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Log format (default: the scenario's, csv).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Do not render plots.
    #[arg(long)]
    no_plots: bool,
    /// No progress bar and no summary on the terminal.
    #[arg(long, short)]
    quiet: bool,
    /// Save the run's complete state at this simulated time [s] (into --snapshot-file) and
    /// run on; `gangway resume FILE` continues it, in another process or on another machine.
    #[arg(long, value_name = "SECONDS", requires = "snapshot_file")]
    snapshot_at: Option<f64>,
    /// File for --snapshot-at.
    #[arg(long, value_name = "FILE", requires = "snapshot_at")]
    snapshot_file: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a quayside tracking-error test of thesis App. A by its PLC test id (e.g. 13100 =
    /// luffing 100 % PTM, 11100 = telescoping 100 % PTM, 21050 = telescoping 50 % CHM).
    Quayside {
        /// Five-digit test id: mode (1 PTM, 2 CHM), actuator (1 telescoping, 2 slewing, 3 luffing), speed (025/050/075/100).
        test_id: String,
        /// Active motion compensation on or off.
        #[arg(long, value_enum, default_value = "on")]
        amc: OnOff,
        #[command(flatten)]
        opts: RunOpts,
    },
    /// Run a scenario file (TOML; see docs/scenario-format.md).
    Run {
        /// Scenario file.
        scenario: PathBuf,
        /// Active motion compensation on or off (default: the scenario's).
        #[arg(long, value_enum)]
        amc: Option<OnOff>,
        #[command(flatten)]
        opts: RunOpts,
    },
    /// Continue a run saved with --snapshot-at to its end (writes the log from the snapshot
    /// time on, and the summary of the whole run).
    Resume {
        /// The state file written by --snapshot-at.
        file: PathBuf,
        /// Output directory (default: out/<name>_resumed).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Log format (default: the original run's).
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// Do not render plots.
        #[arg(long)]
        no_plots: bool,
        /// No progress bar and no summary on the terminal.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Scenario and parameter file tools.
    Scenario {
        #[command(subcommand)]
        cmd: ScenarioCmd,
    },
    /// List the quayside test ids the model runs.
    Tests,
    /// Print the built-in gangway parameter file (a starting point for your own).
    Params,
    /// Run a campaign over a scatter diagram or a metocean series (docs/campaigns.md).
    Campaign(campaign::Args),
}

#[derive(Subcommand)]
enum ScenarioCmd {
    /// Validate a scenario file (with its gangway parameter file) or a parameter file.
    Check {
        /// The file.
        file: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res = match cli.cmd {
        Cmd::Quayside { test_id, amc, opts } => gw_scenario::quayside::scenario(&test_id)
            .map_err(run::Failure::Input)
            .and_then(|mut sc| {
                sc.amc = matches!(amc, OnOff::On);
                let out = opts
                    .out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("out").join(test_id.trim()));
                run::execute(sc, &out, &options(&opts))
            }),
        Cmd::Run {
            scenario,
            amc,
            opts,
        } => gw_scenario::scenario::read(&scenario)
            .map_err(run::Failure::Input)
            .and_then(|mut sc| {
                if let Some(a) = amc {
                    sc.amc = matches!(a, OnOff::On);
                }
                let out = opts
                    .out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("out").join(sanitize(&sc.name)));
                run::execute(sc, &out, &options(&opts))
            }),
        Cmd::Resume {
            file,
            out,
            format,
            no_plots,
            quiet,
        } => run::resume(
            &file,
            out.as_deref(),
            &run::Options {
                parquet: format.map(|f| matches!(f, Format::Parquet)),
                plots: !no_plots,
                quiet,
                snapshot: None,
            },
        ),
        Cmd::Scenario {
            cmd: ScenarioCmd::Check { file },
        } => run::check(&file),
        Cmd::Tests => {
            for id in gw_scenario::quayside::all_ids() {
                let sc = gw_scenario::quayside::scenario(&id.to_string())
                    .expect("catalogue ids are valid");
                run::say(&format!(
                    "{:5}  {:32} {:6.0} s",
                    id,
                    sc.name.split_once(' ').map(|x| x.1).unwrap_or(""),
                    sc.duration
                ));
            }
            run::say("(crane hook mode tests carry a 1000 kg hook load, heave tests 500 kg)");
            Ok(())
        }
        Cmd::Params => {
            run::say(gw_scenario::BUILTIN_PARAMS.trim_end_matches('\n'));
            Ok(())
        }
        Cmd::Campaign(args) => campaign::main(args),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(run::Failure::Input(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(run::Failure::Output(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(run::Failure::Simulation(e)) => {
            eprintln!("simulation failed: {e}");
            ExitCode::from(1)
        }
    }
}

fn options(o: &RunOpts) -> run::Options {
    run::Options {
        parquet: o.format.map(|f| matches!(f, Format::Parquet)),
        plots: !o.no_plots,
        quiet: o.quiet,
        snapshot: o.snapshot_at.zip(o.snapshot_file.clone()),
    }
}

pub(crate) fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "run".into()
    } else {
        s
    }
}
