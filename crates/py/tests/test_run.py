"""Whole runs from Python equal the CLI's: log rows and summary of 13100, scenarios from a
file, a TOML string and a dict, overrides by dotted key, the pandas view, the units."""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

import gangway
from conftest import REPO, CliRun

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

VOLATILE = {"wall_time_s", "realtime_factor"}


def same_log(r: gangway.Result, cli: CliRun) -> None:
    """Every column, header and value, bit for bit (display = SI * scale + offset, as the
    CLI's DisplaySink computes it)."""
    assert [r.header(c["key"]) for c in r.columns] == cli.headers
    for c in r.columns:
        a, b = r.display(c["key"]), cli.log[r.header(c["key"])]
        assert a.shape == b.shape, c["key"]
        assert np.array_equal(a, b), c["key"]


def same_summary(a: dict, b: dict) -> None:
    assert {k: v for k, v in a.items() if k not in VOLATILE} == {
        k: v for k, v in b.items() if k not in VOLATILE
    }


@pytest.fixture(scope="module")
def run_13100() -> gangway.Result:
    return gangway.run(gangway.quayside("13100"))


def test_13100_log_equals_cli(run_13100, cli_13100):
    same_log(run_13100, cli_13100)
    assert len(run_13100) == 2051  # 41 s every 0.02 s, t = 0 included


def test_13100_summary_equals_cli(run_13100, cli_13100):
    same_summary(run_13100.summary, cli_13100.summary)
    # the summary is the log's (an independent recomputation of one number)
    err = run_13100.log["tip_error_norm"]
    assert run_13100.summary["tip_error_max_m"] == pytest.approx(err.max(), abs=5e-7)


def test_three_line_example(capsys, cli_13100):
    result = gangway.run(gangway.quayside("13100"))
    print(result.summary["tip_error_rms_m"])
    assert capsys.readouterr().out.strip() == str(cli_13100.summary["tip_error_rms_m"])


def test_units_equal_meta_json(run_13100, cli_13100):
    meta = {c["key"]: c for c in cli_13100.meta["channels"]}
    assert [c["key"] for c in run_13100.columns] == list(meta)
    for c in run_13100.columns:
        m = meta[c["key"]]
        for f in ("unit", "si_unit", "scale_from_si", "offset_from_si", "causality", "variability"):
            assert c[f] == m[f], (c["key"], f)
    assert run_13100.unit("luff_angle") == "rad"
    assert run_13100.header("luff_angle") == "Luff angle [deg]"


def test_file_toml_and_dict_give_the_same_run(run_13100):
    path = REPO / "scenarios" / "quayside_13100.toml"
    text = path.read_text()
    from_file = gangway.run(path)
    from_text = gangway.run(text)
    from_dict = gangway.run(tomllib.loads(text))
    for r in (from_file, from_text, from_dict):
        for k, v in run_13100.log.items():
            assert np.array_equal(r.log[k], v), k
        same_summary(r.summary, run_13100.summary)
    assert from_text.scenario.origin == "<string>"
    assert from_dict.scenario.origin == "<dict>"


def test_overrides_by_dotted_key_equal_the_overrides_section():
    path = REPO / "scenarios" / "skydrol_large_accumulator.toml"
    doc = tomllib.loads(path.read_text())
    overrides = {}

    def flatten(prefix, t):
        for k, v in t.items():
            key = f"{prefix}.{k}" if prefix else k
            if isinstance(v, dict) and "value" not in v:
                flatten(key, v)
            else:
                overrides[key] = v

    flatten("", doc.pop("overrides"))
    assert overrides, "the example scenario has overrides"
    base = gangway.load(doc, base_dir=path.parent)
    a = gangway.run(path)
    b = gangway.run(base, overrides)
    plain = gangway.run(base)
    for k in ("luff_angle", "acc_press", "p_cap"):
        assert np.array_equal(a.log[k], b.log[k]), k
    # and the overrides do something
    assert not np.array_equal(a.log["acc_press"], plain.log["acc_press"])


def test_amc_off_and_duration(cli_13100):
    r = gangway.run(gangway.quayside("13100", amc=False), duration=5.0)
    assert r.time[-1] == 5.0 and len(r) == 251
    # without compensation the virtual tip follows the imposed motion: a larger error
    on = gangway.run(gangway.quayside("13100"), duration=5.0)
    assert r.summary["tip_error_rms_m"] > 3 * on.summary["tip_error_rms_m"]


def test_record_every():
    r = gangway.run(gangway.quayside("13100"), duration=2.3, record_every=23)
    assert np.allclose(r.time, np.arange(0, 2.3 + 1e-9, 0.023), atol=1e-12)


def test_pandas(run_13100, cli_13100):
    pd = pytest.importorskip("pandas")
    df = run_13100.df
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == [c["key"] for c in run_13100.columns]
    assert np.array_equal(df["luff_angle"].to_numpy(), run_13100.log["luff_angle"])
    shown = run_13100.to_pandas("display")
    assert list(shown.columns) == cli_13100.headers
    assert np.array_equal(shown["Luff angle [deg]"].to_numpy(), cli_13100.log["Luff angle [deg]"])


def test_signal_table():
    sig = {s["key"]: s for s in gangway.signals(gangway.quayside("13100"))}
    assert sig["luff_kp"]["causality"] == "parameter" and sig["luff_kp"]["variability"] == "tunable"
    assert sig["luff_kp"]["writable"] and sig["luff_kp"]["start"] == 2.0
    assert sig["vessel_heave"]["causality"] == "input" and sig["vessel_heave"]["si_unit"] == "m"
    assert sig["p_cap"]["unit"] == "bar" and sig["p_cap"]["scale_from_si"] == 1e-5
    assert [s["id"] for s in sig.values()] == list(range(len(sig)))


def test_log_arrays_are_read_only(run_13100):
    with pytest.raises(ValueError):
        run_13100.log["luff_angle"][0] = 1.0


def test_gil_released_while_running():
    """Another Python thread runs freely while the core computes. With the GIL held (a C
    call that keeps it, e.g. ``sum(range(10**7))``) the main thread gets only the slices of
    the interpreter's forced switches, about 1e4 loop turns per second here; with the GIL
    released it runs at full speed (1e6 and more per second, 3e5 on a loaded machine)."""
    window = {}
    ticks = []

    def work():
        window["start"] = time.perf_counter()
        gangway.run(gangway.quayside("13100"), duration=20.0)
        window["end"] = time.perf_counter()

    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    start, end = window["start"], window["end"]
    assert end - start > 0.02
    inside = sum(1 for x in ticks if start < x < end)
    assert inside / (end - start) > 1e5, (inside, end - start)


def test_docs_notebook_runs(tmp_path, monkeypatch):
    """The notebook of docs/python.md runs as written (from the repository root)."""
    import re

    text = (REPO / "docs" / "python.md").read_text()
    code = re.search(r"## A notebook\n\n```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(REPO)
    env: dict = {}
    exec(compile(code, "docs/python.md", "exec"), env)
    assert env["result"].summary["tip_error_rms_m"] == 0.022105
    assert env["twin"].time == env["sim"].time
