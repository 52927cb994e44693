//! The `[output]` section of a scenario: log interval, format, plots.

use crate::doc::Doc;
use crate::units::Dim;
use crate::Error;

use super::compile::steps;
use super::OutputSpec;

/// Reads `[output]` for a simulation step of `dt` [s].
pub(super) fn output(d: &Doc, dt: f64) -> Result<OutputSpec, Error> {
    let given = d.has("output.log_interval");
    let log_interval = d.num_in_or(
        "output.log_interval",
        Dim::Time,
        0.02,
        0.0,
        super::bounds::LOG_INTERVAL_MAX,
    )?;
    if steps("output.log_interval", log_interval, dt).is_err() {
        // blame the key the user wrote: the log interval when given, else the step that does
        // not divide the default interval
        let (key, message) = if given || !d.has("simulation.step") {
            (
                "output.log_interval",
                format!(
                    "{} s is not a positive integer multiple of the simulation step {} s",
                    crate::doc::num(log_interval),
                    crate::doc::num(dt)
                ),
            )
        } else {
            (
                "simulation.step",
                format!(
                    "{} s does not divide the default log interval {} s (output.log_interval): choose a step that does, or set output.log_interval to a multiple of the step",
                    crate::doc::num(dt),
                    crate::doc::num(log_interval)
                ),
            )
        };
        return Err(d.err(key, message).into());
    }
    let output = OutputSpec {
        log_interval,
        parquet: match d.str_opt("output.format")?.as_deref() {
            None | Some("csv") => false,
            Some("parquet") => true,
            Some(o) => {
                return Err(d
                    .err(
                        "output.format",
                        format!(
                            "expected \"csv\" or \"parquet\", got \"{}\"",
                            crate::doc::shown(o)
                        ),
                    )
                    .into())
            }
        },
        plots: d.bool_or("output.plots", true)?,
    };
    Ok(output)
}
