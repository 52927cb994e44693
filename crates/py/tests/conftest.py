"""Shared fixtures: the repository, the `gangway` CLI (the reference the package and the FMU
are compared with) and its 13100 run.

The CLI and the FMU binary are found in ``$GANGWAY_TARGET_DIR`` or ``$CARGO_TARGET_DIR`` or
``<repo>/target`` (``release/``); build them with
``cargo build --release -p gangway -p gw-fmu``. Missing binaries fail the tests (they are
what the tests compare against), they are not skipped.
"""

from __future__ import annotations

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def target_dir() -> pathlib.Path:
    for var in ("GANGWAY_TARGET_DIR", "CARGO_TARGET_DIR"):
        if os.environ.get(var):
            return pathlib.Path(os.environ[var])
    return REPO / "target"


def binary(name: str) -> pathlib.Path:
    p = target_dir() / "release" / name
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo build --release -p gangway -p gw-fmu` first")
    return p


def read_csv(path: pathlib.Path):
    """(headers, {header: float64 array}) of a log.csv (values read back bit for bit: the
    CSV holds shortest round-trip digits)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    headers = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return headers, {h: data[:, i] for i, h in enumerate(headers)}


class CliRun:
    def __init__(self, out: pathlib.Path):
        self.out = out
        self.headers, self.log = read_csv(out / "log.csv")
        self.summary = json.loads((out / "summary.json").read_text())
        self.meta = json.loads((out / "meta.json").read_text())


def cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(binary("gangway")), *args], capture_output=True, text=True, cwd=cwd
    )


@pytest.fixture(scope="session")
def cli_13100(tmp_path_factory) -> CliRun:
    out = tmp_path_factory.mktemp("cli") / "13100"
    p = cli("quayside", "13100", "--out", str(out), "--no-plots", "--quiet")
    assert p.returncode == 0, p.stderr
    return CliRun(out)


@pytest.fixture(scope="session")
def fmu_13100(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("fmu") / "gangway_13100.fmu"
    so = binary("libgw_fmu.so")
    p = cli("fmu", "build", "--quayside", "13100", "--out", str(out), "--binary", str(so))
    assert p.returncode == 0, p.stderr
    return out
