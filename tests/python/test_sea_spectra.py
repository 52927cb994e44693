# SPDX-License-Identifier: MIT OR Apache-2.0
"""Cross-check of gw-sea's wave spectra against independent implementations.

Sources of gw-sea values:
  * the committed golden table crates/sea/tests/data/spectra_golden.csv (always), which the Rust
    test crates/sea/tests/spectra_golden.rs keeps equal to the code;
  * if `cargo` is on PATH, a fresh run of `cargo run --release -p gw-sea --example spectrum --
    --golden` (release: reuses what `cargo test --release` built)
    (skip with GW_SEA_NO_CARGO=1).

Independent references:
  * a short implementation below, written from DNV-RP-C205 (PM, JONSWAP with A_gamma =
    1 - 0.287 ln gamma and the Tp/sqrt(Hs) gamma rule, simplified Torsethaugen), integrated with
    numpy, plus the numeric test values of docs/sea.md (gamma(2.5 m, 7 s) = 1.9323,
    m0 = 0.3897 m^2);
  * MHKiT (`mhkit.wave.resource.jonswap_spectrum` / `pierson_moskowitz_spectrum`, in Hz) if it
    is installed (`pip install "mhkit[wave]"`); skipped otherwise.
"""

import math
import os
import shutil
import subprocess
from pathlib import Path

import pytest

np = pytest.importorskip("numpy")

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "crates" / "sea" / "tests" / "data" / "spectra_golden.csv"
G = 9.81


# --- independent implementation (DNV-RP-C205) -------------------------------------------------

def dnv_gamma(hs, tp):
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r < 5.0:
        return math.exp(5.75 - 1.15 * r)
    return 1.0


def pm(w, hs, tp):
    w = np.asarray(w, dtype=float)
    wp = 2 * math.pi / tp
    return 5.0 / 16.0 * hs**2 * wp**4 * w**-5 * np.exp(-5.0 / 4.0 * (w / wp) ** -4)


def jonswap(w, hs, tp, gamma):
    w = np.asarray(w, dtype=float)
    wp = 2 * math.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    a = 1 - 0.287 * math.log(gamma)
    return a * pm(w, hs, tp) * gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)


def torsethaugen_parts(hs, tp):
    tf = 6.6 * hs ** (1 / 3)
    tl = 2 * math.sqrt(hs)
    k = 35 * (1 + 3.5 * math.exp(-hs))
    if tp <= tf:
        el = min(max((tf - tp) / (tf - tl), 0.0), 1.0)
        rw = 0.3 * math.exp(-((el / 0.5) ** 2)) + 0.7
        hw = rw * hs
        gw = max(k * (2 * math.pi * hw / (G * tp * tp)) ** 0.857, 1.0)
        return [(hw, tp, gw), (math.sqrt(1 - rw * rw) * hs, tf + 2.0, 1.0)]
    eu = min(max((tp - tf) / (25.0 - tf), 0.0), 1.0)
    rs = 0.4 * math.exp(-((eu / 0.3) ** 2)) + 0.6
    gs = max(k * (2 * math.pi * hs / (G * tf * tf)) ** 0.857 * (1 + 6 * eu), 1.0)
    h2 = math.sqrt(1 - rs * rs) * hs
    return [(rs * hs, tp, gs), (h2, 6.6 * h2 ** (1 / 3), 1.0)]


def torsethaugen(w, hs, tp):
    w = np.asarray(w, dtype=float)
    out = np.zeros_like(w)
    for h, t, g in torsethaugen_parts(hs, tp):
        if h <= 0:
            continue
        f = w * t / (2 * math.pi)
        e = h * h * t / 16
        ag = (1 + 1.1 * math.log(g) ** 1.19) / g
        sigma = np.where(f < 1, 0.07, 0.09)
        out += e / (2 * math.pi) * 3.26 * ag * f**-4 * np.exp(-(f**-4)) * g ** np.exp(
            -((f - 1) ** 2) / (2 * sigma**2)
        )
    return out


def reference(kind, hs, tp, gamma, w):
    if kind == "pm":
        return pm(w, hs, tp)
    if kind == "jonswap":
        return jonswap(w, hs, tp, gamma)
    return torsethaugen(w, hs, tp)


def moments(kind, hs, tp, gamma):
    wp = 2 * math.pi / tp
    lo = 0.05 * wp
    hi = 60 * wp
    w = np.linspace(lo, hi, 400_001)
    s = reference(kind, hs, tp, gamma, w)
    p = 4.0 if kind == "torsethaugen" else 5.0
    m = []
    for n in (0, 2):
        body = np.trapezoid(w**n * s, w) if hasattr(np, "trapezoid") else np.trapz(w**n * s, w)
        m.append(body + s[-1] * hi ** (n + 1) / (p - n - 1))
    return m


# --- gw-sea values ------------------------------------------------------------------------------

def parse(text):
    rows, mom = [], []
    for line in text.splitlines():
        if line.startswith("kind,") or line.startswith("# moments"):
            continue
        if line.startswith("# "):
            f = line[2:].split(",")
            mom.append((f[0], float(f[1]), float(f[2]), float(f[3]), float(f[4]), float(f[6])))
        elif line.strip():
            f = line.split(",")
            rows.append((f[0], float(f[1]), float(f[2]), float(f[3]), float(f[4]), float(f[5])))
    return rows, mom


@pytest.fixture(scope="module")
def golden():
    return parse(GOLDEN.read_text())


def test_density_matches_independent_formula(golden):
    rows, _ = golden
    assert len(rows) > 700
    for kind, hs, tp, gamma, w, s in rows:
        ref = float(reference(kind, hs, tp, gamma, np.array([w]))[0])
        assert s == pytest.approx(ref, rel=1e-10, abs=1e-14), (kind, hs, tp, w)


def test_moments_match_independent_integration(golden):
    _, mom = golden
    for kind, hs, tp, gamma, m0, tz in mom:
        r0, r2 = moments(kind, hs, tp, gamma)
        assert m0 == pytest.approx(r0, rel=2e-4), (kind, hs, tp)
        assert tz == pytest.approx(2 * math.pi * math.sqrt(r0 / r2), rel=2e-3), (kind, hs, tp)


def test_dnv_test_values(golden):
    _, mom = golden
    # docs/sea.md: gamma(Hs 2.5 m, Tp 7 s) = 1.9323 and m0 = 0.3897 m^2.
    j = [m for m in mom if m[0] == "jonswap" and m[1] == 2.5 and m[2] == 7.0][0]
    assert j[3] == pytest.approx(1.9323, abs=5e-5)
    assert dnv_gamma(2.5, 7.0) == pytest.approx(1.9323, abs=5e-5)
    assert j[4] == pytest.approx(0.3897, abs=3e-4)
    for hs, tp, g in [(3.0, 8.0, 1.5502), (2.0, 6.0, 2.3892), (1.5, 5.0, 2.8724), (3.0, 10.0, 1.0)]:
        row = [m for m in mom if m[0] == "jonswap" and m[1] == hs and m[2] == tp][0]
        assert row[3] == pytest.approx(g, abs=5e-5)
    # PM and JONSWAP (gamma <= 5) integrate to Hs^2/16 within 0.5 %.
    for kind, hs, tp, gamma, m0, _ in mom:
        if kind in ("pm", "jonswap"):
            assert m0 == pytest.approx(hs * hs / 16, rel=5e-3)


def test_fresh_cargo_output_equals_golden(golden):
    if os.environ.get("GW_SEA_NO_CARGO") or shutil.which("cargo") is None:
        pytest.skip("cargo not available (or GW_SEA_NO_CARGO set)")
    out = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "gw-sea", "--example", "spectrum", "--", "--golden"],
        cwd=ROOT, capture_output=True, text=True, timeout=1800, check=True,
    ).stdout
    rows, mom = parse(out)
    g_rows, g_mom = golden
    assert len(rows) == len(g_rows)
    for a, b in zip(rows, g_rows):
        assert a[0] == b[0]
        assert a[1:5] == pytest.approx(b[1:5], nan_ok=True)
        assert a[5] == pytest.approx(b[5], rel=1e-12, abs=1e-300)
    for a, b in zip(mom, g_mom):
        assert a[4] == pytest.approx(b[4], rel=1e-12)


def test_against_mhkit(golden):
    resource = pytest.importorskip("mhkit.wave.resource")
    rows, _ = golden
    checked = 0
    for kind, hs, tp, gamma, w, s in rows:
        if kind not in ("pm", "jonswap"):
            continue
        f = np.array([w / (2 * math.pi)])
        if kind == "pm":
            sf = resource.pierson_moskowitz_spectrum(f, float(tp), float(hs))
        else:
            sf = resource.jonswap_spectrum(f, float(tp), float(hs), gamma=float(gamma))
        s_hz = float(np.asarray(sf).ravel()[0])
        # S(omega) = S(f) / (2 pi).
        assert s == pytest.approx(s_hz / (2 * math.pi), rel=1e-9, abs=1e-14), (kind, hs, tp, w)
        checked += 1
    assert checked > 400
