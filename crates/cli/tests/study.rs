//! `gangway study`: bad study files are refused naming the file, line and key (exit 2); the
//! output directory is replaced as a whole or not at all, as a run's; a sensitivity study
//! stopped by `--max-runs` continues on the rerun to the same files as an uninterrupted one.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gangway");

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn gangway(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn bad_study_files_name_file_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str); 7] = [
        ("[study]\nquayside = \"13100\"\n", "study.kind", "modes"),
        ("[study]\nkind = \"modez\"\nquayside = \"13100\"\n", "study.kind", "unknown study kind"),
        ("[study]\nkind = \"modes\"\nquayside = \"13100\"\n[modes]\nbrakes = \"loose\"\n", "modes.brakes", "\"released\""),
        ("[study]\nkind = \"modes\"\nquayside = \"13100\"\nfoo = 1\n", "study.foo", ""),
        ("[study]\nkind = \"bode\"\nquayside = \"13100\"\n\n[bode.sweep]\nmotion = \"rol\"\namplitude = 0.01\nfrequencies = [0.1]\n", "bode.sweep.motion", "roll"),
        ("[study]\nkind = \"sensitivity\"\nquayside = \"13100\"\n[[sensitivity.parameters]]\nkey = \"mechanics.boom.mas\"\nrange = [0.9, 1.1]\n", "sensitivity.parameters[0].key", "not a key"),
        (
            "[study]\nkind = \"sensitivity\"\nquayside = \"13100\"\n[[sensitivity.parameters]]\nkey = \"mechanics.boom.mass\"\nrange = [0.9, 1.1]\nlable = \"boom\"\n",
            "sensitivity.parameters[0].lable",
            "unknown",
        ),
    ];
    for (i, (text, key, what)) in cases.iter().enumerate() {
        let f = tmp.path().join(format!("bad{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let o = gangway(tmp.path(), &["study", f.to_str().unwrap(), "--out", "o"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "case {i}: {e}");
        assert!(
            e.contains(&format!("bad{i}.toml")),
            "case {i}: no file in {e}"
        );
        assert!(e.contains(key), "case {i}: no key `{key}` in {e}");
        assert!(e.contains(what), "case {i}: `{what}` not in {e}");
        // the line of the key (1-based)
        if let Some(line) = text.lines().position(|l| {
            let last = key.rsplit('.').next().unwrap();
            l.trim_start().starts_with(last.split('[').next().unwrap())
        }) {
            assert!(
                e.contains(&format!(":{}", line + 1)) || e.contains(&format!("line {}", line + 1)),
                "case {i}: line {} not in {e}",
                line + 1
            );
        }
        assert!(!tmp.path().join("o").exists(), "case {i}: nothing written");
    }
}

#[test]
fn output_directory_is_replaced_whole_or_not_at_all() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("m.toml");
    std::fs::write(&f, "[study]\nkind = \"modes\"\nname = \"m13100\"\nquayside = \"13100\"\n[modes]\nringing = false\n").unwrap();
    let o = gangway(tmp.path(), &["study", "m.toml", "--out", "o", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for n in ["study.json", "report.html", "modes_plant.csv", "checks.csv"] {
        assert!(tmp.path().join("o").join(n).is_file(), "{n}");
    }
    // a named --out holding a study needs --force
    let o = gangway(tmp.path(), &["study", "m.toml", "--out", "o", "-q"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    std::fs::write(tmp.path().join("o/extra.txt"), "x").unwrap();
    let o = gangway(
        tmp.path(),
        &["study", "m.toml", "--out", "o", "--force", "-q"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !tmp.path().join("o/extra.txt").exists(),
        "replaced as a whole"
    );
    // a directory that is not a study's is never touched
    std::fs::create_dir(tmp.path().join("mine")).unwrap();
    std::fs::write(tmp.path().join("mine/notes.txt"), "keep").unwrap();
    let o = gangway(
        tmp.path(),
        &["study", "m.toml", "--out", "mine", "--force", "-q"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("mine/notes.txt")).unwrap(),
        "keep"
    );
    // the default out/<name> is replaced by a rerun; no staging left behind
    for _ in 0..2 {
        let o = gangway(tmp.path(), &["study", "m.toml", "-q"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert!(tmp.path().join("out/m13100/study.json").is_file());
    let left: Vec<_> = std::fs::read_dir(tmp.path().join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn sensitivity_stopped_by_max_runs_resumes_to_the_same_files() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenarios().join("sea_state_hs2.5_tp8_60s.toml");
    let f = tmp.path().join("s.toml");
    std::fs::write(
        &f,
        format!(
            "[study]\nkind = \"sensitivity\"\nscenario = \"{}\"\nrecord = {{ value = 15, unit = \"s\" }}\n[sensitivity]\ntrajectories = 1\n[[sensitivity.parameters]]\nkey = \"mechanics.telescope.mass\"\nrange = [0.9, 1.1]\n[[sensitivity.parameters]]\nkey = \"mechanics.ropes.ea\"\nrange = [0.7, 1.3]\n",
            sc.display()
        ),
    )
    .unwrap();
    // 1 + 2·2 + 1·3 = 8 runs
    let o = gangway(tmp.path(), &["study", "s.toml", "--out", "full", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = gangway(
        tmp.path(),
        &["study", "s.toml", "--out", "part", "--max-runs", "3"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("stopped after 3 of 8 runs"));
    assert!(
        !tmp.path().join("part").exists(),
        "no output until the study is complete"
    );
    assert!(tmp.path().join(".part.runs.jsonl").is_file());
    let o = gangway(tmp.path(), &["study", "s.toml", "--out", "part", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !tmp.path().join(".part.runs.jsonl").exists(),
        "the journal went into the output"
    );
    let (a, b) = (
        files(&tmp.path().join("full")),
        files(&tmp.path().join("part")),
    );
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(x == y, "{} differs after the resume", x.0);
    }
    let ranking = std::fs::read_to_string(tmp.path().join("full/ranking.csv")).unwrap();
    assert_eq!(ranking.lines().count(), 1 + 2 * 2);
}
