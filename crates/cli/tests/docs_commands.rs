//! Every command shown in the README and in `docs/*.md` runs: the lines of each fenced code
//! block marked `sh` are executed in order (per file, in one scratch directory that sees the
//! repository's `scenarios/`, `params/` and `data/`), with `gangway` (or
//! `cargo run --release -p gangway --`) being this build's binary, and each must succeed.
//! Blocks marked `sh no-run` (installation) and `text` (synopses with placeholders) are not
//! run; `cargo test --workspace --release` is this suite itself; any other program in an `sh`
//! block fails the test, so a new command cannot slip into the docs untried.

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gangway");

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `sh` blocks' command lines of a markdown file, with their line numbers.
fn commands(md: &Path) -> Vec<(usize, String)> {
    let text = std::fs::read_to_string(md).unwrap();
    let mut out = Vec::new();
    let mut in_sh = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(info) = t.strip_prefix("```") {
            in_sh = match in_sh {
                Some(_) => None,
                None => Some(info.trim() == "sh"),
            };
            continue;
        }
        if in_sh == Some(true) {
            let cmd = t.split(" # ").next().unwrap().trim();
            if !cmd.is_empty() && !cmd.starts_with('#') {
                out.push((i + 1, cmd.to_string()));
            }
        }
    }
    out
}

/// Splits a command line into words, honouring single and double quotes.
fn words(cmd: &str) -> Vec<String> {
    let (mut out, mut cur, mut quote) = (Vec::new(), String::new(), None);
    let mut started = false;
    for c in cmd.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                started = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if started {
                    out.push(std::mem::take(&mut cur));
                    started = false;
                }
            }
            (_, c) => {
                cur.push(c);
                started = true;
            }
        }
    }
    if started {
        out.push(cur);
    }
    out
}

#[test]
fn commands_in_readme_and_docs_run() {
    let root = workspace();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut ran = 0;
    for md in &files {
        let cmds = commands(md);
        if cmds.is_empty() {
            continue;
        }
        let tmp = tempfile::tempdir().unwrap();
        for d in ["scenarios", "params", "data"] {
            std::os::unix::fs::symlink(root.join(d), tmp.path().join(d)).unwrap();
        }
        for (line, cmd) in cmds {
            let w = words(&cmd);
            let args: Vec<String> = match w.iter().map(String::as_str).collect::<Vec<_>>()[..] {
                ["gangway", ..] => w[1..].to_vec(),
                ["cargo", "run", "--release", "-p", "gangway", "--", ..] => w[6..].to_vec(),
                ["cargo", "test", "--workspace", "--release"] => continue,
                _ => panic!(
                    "{}:{line}: `{cmd}` is not a gangway command; mark its block `sh no-run` if it cannot run here",
                    md.display()
                ),
            };
            let o = Command::new(BIN)
                .args(&args)
                .current_dir(tmp.path())
                .output()
                .unwrap();
            assert!(
                o.status.success(),
                "{}:{line}: `{cmd}` failed ({:?}):\n{}",
                md.display(),
                o.status.code(),
                String::from_utf8_lossy(&o.stderr)
            );
            ran += 1;
        }
    }
    assert!(ran >= 8, "{ran} commands ran");
}
