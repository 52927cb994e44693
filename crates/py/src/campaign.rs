//! Campaigns (`docs/campaigns.md`) for any scheduler: the campaign file expanded into run
//! specs, one run, and the assembly of rows into the results, exactly the three steps of the
//! local engine (`gw_campaign::{expand, run_one, assemble}`). Specs and rows cross into
//! Python as JSON text (numbers in shortest round-trip form, read back bit for bit), so they
//! pickle and travel to Dask workers unchanged; the Python side (`gangway.campaign`) turns
//! them into dicts and drives `dask.distributed`.

use crate::errors;
use gw_campaign::{Campaign, CampaignError, RunRow, RunSpec};
use pyo3::prelude::*;
use std::path::Path;

/// A campaign error as a Python exception: file, line and key of bad input.
fn campaign_err(py: Python<'_>, e: CampaignError) -> PyErr {
    match e {
        CampaignError::Input(f) => {
            let line = (f.line > 0).then_some(f.line);
            errors::input(py, f.to_string(), Some(&f.file), line, Some(&f.key))
        }
        CampaignError::Scenario(s) => errors::scenario(py, s),
        CampaignError::Results(m) => errors::input(py, m, None, None, Some("rows")),
        CampaignError::Output(m) => pyo3::exceptions::PyOSError::new_err(m),
    }
}

fn load(py: Python<'_>, path: &str) -> PyResult<Campaign> {
    py.detach(|| Campaign::load(Path::new(path)))
        .map_err(|e| campaign_err(py, e))
}

/// Every run of the campaign file `path`, in `run_id` order, as JSON text (`RunSpec`).
#[pyfunction]
pub fn campaign_expand(py: Python<'_>, path: &str) -> PyResult<Vec<String>> {
    let c = load(py, path)?;
    Ok(gw_campaign::expand(&c)
        .iter()
        .map(|s| serde_json::to_string(s).expect("a spec serialises"))
        .collect())
}

/// Runs one spec (JSON text of a `RunSpec`) with the GIL released; returns the row (JSON text
/// of a `RunRow`). A simulation that fails gives a row with `ok = false`; a spec that does not
/// read or whose scenario does not compile raises `InputError`.
#[pyfunction]
pub fn campaign_run_one(py: Python<'_>, spec: &str) -> PyResult<String> {
    let s: RunSpec = serde_json::from_str(spec).map_err(|e| {
        errors::input(
            py,
            format!("run spec: not a campaign run spec ({e})"),
            None,
            None,
            Some("spec"),
        )
    })?;
    match py.detach(|| gw_campaign::run_one(&s)) {
        Ok(row) => Ok(serde_json::to_string(&row).expect("a row serialises")),
        Err(gw_campaign::RunError::Scenario { source, .. }) => Err(errors::scenario(py, source)),
    }
}

/// Assembles the rows (JSON text of `RunRow`s, any order) of the campaign file `path` and
/// writes the results into directory `out` (`results.csv`, `results.parquet`,
/// `answers.json`, `go_no_go.csv` for series, `report.html`, `figures/`), as the local engine
/// writes `results/`. Returns the answers (JSON text). Rows of another campaign, a row
/// missing or twice raise `InputError` (key `rows`).
#[pyfunction]
pub fn campaign_assemble(
    py: Python<'_>,
    path: &str,
    rows: Vec<String>,
    out: &str,
) -> PyResult<String> {
    let c = load(py, path)?;
    let rows: Vec<RunRow> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            serde_json::from_str(r).map_err(|e| {
                errors::input(
                    py,
                    format!("rows[{i}]: not a campaign result row ({e})"),
                    None,
                    None,
                    Some("rows"),
                )
            })
        })
        .collect::<PyResult<_>>()?;
    py.detach(|| {
        let done = gw_campaign::assemble(&c, &rows)?;
        gw_campaign::engine::write_outputs(&c, Path::new(out), &done)?;
        Ok(serde_json::to_string(&done.answers).expect("answers serialise"))
    })
    .map_err(|e| campaign_err(py, e))
}
