//! # gw-campaign: virtual weather windows at scale
//!
//! Campaigns of the AMC gangway simulator over a scatter diagram or a metocean series
//! (hindcast or forecast): every sea state (binned into cells) × heading × gangway
//! configuration × seed is one run of the same core through `gw-run`; the answers are
//! operability overall, per month, per heading and per direction sector with confidence
//! intervals from the seeds, the limiting criterion per cell, weather windows (persistence)
//! and the plain-Hs-threshold answers beside them, and for series the hour-by-hour go/no-go;
//! a self-contained HTML report with PNG/SVG figures. `docs/campaigns.md` describes the file
//! format, the definitions and a worked example.
//!
//! The interface (stable; `docs/campaigns.md` §Interface), for the local engine and for other
//! schedulers (a Dask map over [`run_one`] gives the identical table):
//!
//! ```no_run
//! let c = gw_campaign::Campaign::load(std::path::Path::new("scenarios/campaigns/north_atlantic_sov.toml"))?;
//! let specs = gw_campaign::expand(&c);                        // every run, serde-serialisable
//! let rows: Vec<_> = specs.iter().map(|s| gw_campaign::run_one(s)).collect::<Result<_, _>>()?;
//! let done = gw_campaign::assemble(&c, &rows)?;               // results table + answers
//! println!("{:.3}", done.answers.configurations[0].overall.mean);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The local engine ([`engine`]) is exactly that, with the runs on a rayon pool, each stored
//! as it finishes (crash-safe and resumable), and the outputs written by
//! [`engine::write_outputs`].
#![deny(missing_docs)]
// Units are written in brackets ("[m]", "[deg]"), which rustdoc would take for links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod answers;
pub mod criteria;
pub mod engine;
pub mod input;
pub mod period;
pub mod report;
pub mod run;
pub mod spec;
pub mod stats;
pub mod table;
pub mod time;

pub use answers::{assemble, Answers, Assembled};
pub use input::{Campaign, CampaignError};
pub use run::{run_one, RunError, RunRow};
pub use spec::{expand, RunSpec};
