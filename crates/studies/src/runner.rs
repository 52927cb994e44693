//! A resumable, deterministic runner for batches of independent runs: each finished run is
//! appended as one JSON line (`{"id", "key", "result"}`) to a results file and flushed; a
//! rerun reads the file, keeps the lines whose id and key match the plan, and runs only the
//! missing ones (in parallel, rayon). The assembled results are in plan order, so they — and
//! every table made from them — are the same bytes whatever the thread count or how often
//! the batch was interrupted. A line cut off by an interruption is dropped (and its run
//! redone).

use crate::error::{Result, StudyError};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

/// One planned run: a key that names its inputs completely (a changed study gives new keys,
/// so stale lines are not reused) and its specification.
#[derive(Clone, Debug)]
pub struct Planned<S> {
    /// Canonical description of the run's inputs.
    pub key: String,
    /// What to run.
    pub spec: S,
}

#[derive(serde::Deserialize)]
struct Line<R> {
    id: usize,
    key: String,
    result: R,
}

#[derive(Serialize)]
struct LineOut<'a, R> {
    id: usize,
    key: &'a str,
    result: &'a R,
}

fn io(path: &Path, action: &'static str, e: std::io::Error) -> StudyError {
    StudyError::Output(gw_record::RecordError::Io {
        path: path.to_path_buf(),
        action,
        source: e,
    })
}

/// Results of a batch: per planned run its result, `None` if not run (a limit stopped it).
pub struct Batch<R> {
    /// Results in plan order.
    pub results: Vec<Option<R>>,
    /// Runs found done in the results file.
    pub reused: usize,
    /// Runs done now.
    pub ran: usize,
}

/// Runs the plan, resuming from `file`; at most `limit` new runs (`None`: all). `f` runs one
/// specification; its errors stop the batch (the finished lines stay in the file).
pub fn run<S, R, F>(
    file: &Path,
    plan: &[Planned<S>],
    limit: Option<usize>,
    f: F,
) -> Result<Batch<R>>
where
    S: Sync,
    R: Serialize + DeserializeOwned + Send + Clone,
    F: Fn(&S) -> Result<R> + Sync,
{
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, "create", e))?;
    }
    let mut results: Vec<Option<R>> = vec![None; plan.len()];
    let mut keep = String::new();
    if let Ok(text) = std::fs::read_to_string(file) {
        // only whole lines count (an interrupted write leaves a partial last line)
        let whole = match text.rfind('\n') {
            Some(i) => &text[..=i],
            None => "",
        };
        for line in whole.lines() {
            if let Ok(l) = serde_json::from_str::<Line<R>>(line) {
                if l.id < plan.len() && plan[l.id].key == l.key && results[l.id].is_none() {
                    results[l.id] = Some(l.result);
                    keep.push_str(line);
                    keep.push('\n');
                }
            }
        }
    }
    // rewrite the file with the valid lines only, then append
    gw_record::write_atomic(file, keep.as_bytes())?;
    let reused = results.iter().filter(|r| r.is_some()).count();
    let todo: Vec<usize> = (0..plan.len())
        .filter(|&i| results[i].is_none())
        .take(limit.unwrap_or(usize::MAX))
        .collect();
    let handle = std::fs::OpenOptions::new()
        .append(true)
        .open(file)
        .map_err(|e| io(file, "open", e))?;
    let out = Mutex::new(handle);
    let done: Vec<(usize, Result<R>)> = todo
        .par_iter()
        .map(|&i| {
            let r = f(&plan[i].spec);
            if let Ok(v) = &r {
                let line = serde_json::to_string(&LineOut {
                    id: i,
                    key: &plan[i].key,
                    result: v,
                })
                .unwrap_or_default();
                let mut h = out.lock().unwrap_or_else(|p| p.into_inner());
                let w = writeln!(h, "{line}").and_then(|()| h.flush());
                if let Err(e) = w {
                    return (i, Err(io(file, "append to", e)));
                }
            }
            (i, r)
        })
        .collect();
    let ran = done.len();
    for (i, r) in done {
        results[i] = Some(r?);
    }
    Ok(Batch {
        results,
        reused,
        ran,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resumes_and_drops_partial_lines() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("runs.jsonl");
        let plan: Vec<Planned<u32>> = (0..6)
            .map(|k| Planned {
                key: format!("k{k}"),
                spec: k,
            })
            .collect();
        let sq = |k: &u32| Ok(k * k);
        let b = run(&file, &plan, Some(4), sq).unwrap();
        assert_eq!((b.reused, b.ran), (0, 4));
        // an interrupted write
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&file)
            .unwrap();
        write!(f, "{{\"id\":5,\"key\":\"k5\",\"res").unwrap();
        drop(f);
        let b = run(&file, &plan, None, sq).unwrap();
        assert_eq!((b.reused, b.ran), (4, 2));
        let v: Vec<u32> = b.results.into_iter().map(|r| r.unwrap()).collect();
        assert_eq!(v, vec![0, 1, 4, 9, 16, 25]);
        // a changed plan does not reuse stale lines
        let plan2: Vec<Planned<u32>> = (0..6)
            .map(|k| Planned {
                key: format!("new{k}"),
                spec: k,
            })
            .collect();
        let b = run(&file, &plan2, None, sq).unwrap();
        assert_eq!((b.reused, b.ran), (0, 6));
    }
}
