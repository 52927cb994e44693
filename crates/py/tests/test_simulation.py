"""Stepping from Python: the built-in PLC through step_scan equals the run, an external
controller drives the plant, get/set refusals, snapshots and pickling continue bit for bit."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import gangway

PLANT = ["luff_angle", "luff_rate", "tls_stroke", "slew_angle", "p_cap", "p_rod", "acc_press",
         "spool", "q_pump", "rope_front", "rope_rear"]


@pytest.fixture(scope="module")
def run_13100():
    return gangway.run(gangway.quayside("13100"))


def test_step_scan_with_the_builtin_plc_equals_the_run(run_13100):
    """Rows at the common instants of the log (every 20 steps) and the scans (every 23):
    every 460 steps = 0.46 s."""
    sim = gangway.simulation(gangway.quayside("13100"))
    assert sim.scan_steps == 23 and sim.dt == 0.001 and sim.time == 0.0
    cols = sim.columns()
    assert cols == [c["key"] for c in run_13100.columns]
    rows = 0
    for k in range(1, 89):  # 88 * 0.46 s = 40.48 s
        for _ in range(20):
            sim.step_scan()
        assert sim.steps == 460 * k
        row = sim.row()
        for i, key in enumerate(cols):
            assert row[i] == run_13100.log[key][23 * k] or (
                np.isnan(row[i]) and np.isnan(run_13100.log[key][23 * k])
            ), (key, sim.time)
        rows += 1
    assert rows == 88 and not sim.external_control


def test_replayed_set_points_reproduce_the_plc_run():
    """The set points the built-in PLC applied, fed back as an external controller's, give
    the same plant trajectory bit for bit (the tip reference aside)."""
    sc = gangway.quayside("13100")
    a, b = gangway.simulation(sc), gangway.simulation(sc)
    axes = ["setpoint_luff", "setpoint_tls", "setpoint_slew"]
    for _ in range(400):  # 9.2 s
        a.step_scan()
        sp = a.get(axes)  # the set points held over the scan just done
        b.step_scan({"luff": sp[0], "tls": sp[1], "slew": sp[2]})
        assert np.array_equal(a.get(PLANT), b.get(PLANT)), a.time
    assert b.external_control and not a.external_control
    assert abs(a.get("luff_angle")) > 1e-3  # the PLC did move the boom


def test_external_controller_holds_a_luffing_angle():
    """A proportional controller in Python on the luffing encoder (what sensors() gives)
    brings the boom to a target angle without overshoot, like a first-order lag (the luffing
    speed is proportional to the set point); the built-in PLC does not run."""
    sim = gangway.simulation(gangway.quayside("13100"))
    target = np.radians(3.0)
    kp = 0.1  # set point per degree of error
    angles = []
    for _ in range(int(30.0 / sim.scan_time)):
        s = sim.sensors()
        assert s["t"] == pytest.approx(sim.time)
        sp = float(np.clip(kp * np.degrees(target - s["luff"]), -0.5, 0.5))
        sim.step_scan([sp, 0.0, 0.0])
        angles.append(sim.get("luff_angle"))
    a = np.array(angles)
    assert a[-1] == pytest.approx(target, abs=np.radians(0.05))
    assert a.max() < target + np.radians(0.05)  # no overshoot
    assert np.all(np.diff(a[::43]) > -1e-6)  # approaches monotonically (once a second)
    assert sim.external_control
    assert sim.get("luff_fbck_sp") == 0.0  # the PLC's own feedback never ran


def test_set_points_are_applied_at_the_next_scan():
    sim = gangway.simulation(gangway.quayside("13100"))
    sim.set("setpoint_luff", 0.25)
    assert sim.external_control
    sim.step_scan()
    assert sim.get("setpoint_luff") == 0.25
    sim.set("external_controller", 0)
    assert not sim.external_control


def test_get_set_by_key_in_si():
    sim = gangway.simulation(gangway.quayside("13100"))
    assert sim.get("luff_kp") == 2.0
    sim.set("luff_kp", 0.5)
    assert sim.get("luff_kp") == 0.5
    sim.set({"tls_kp": 1.5, "mru_fault": 1})
    assert list(sim.get(["tls_kp", "mru_fault"])) == [1.5, 1.0]
    # SI: the log's 'Luff angle [deg]' is radians here
    r = gangway.run(gangway.quayside("13100"), duration=0.02)
    assert sim.get("luff_angle") == r.log["luff_angle"][0]


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("luff_angle", 0.1, "an output"),
        ("gangway_mode", 2.0, "fixed parameter"),
        ("heading_offset", 1.0, "local"),
        ("time", 1.0, "independent"),
        ("hyd.luffing.accumulator.gas_pressure", 1e5, "local"),
        ("setpoint_luff", 1.5, "within"),
        ("mru_fault", 0.5, "0 or 1"),
        ("luff_tf", -1.0, "≥ 0"),
        ("luff_kp", float("nan"), "finite"),
    ],
)
def test_set_refusals_name_the_key(key, value, words):
    sim = gangway.simulation(gangway.quayside("13100"))
    before = sim.row()
    with pytest.raises(gangway.InputError) as e:
        sim.set(key, value)
    assert e.value.key == key and words in str(e.value), str(e.value)
    assert np.array_equal(sim.row(), before, equal_nan=True)  # nothing changed


def test_unknown_keys_list_similar_ones():
    sim = gangway.simulation(gangway.quayside("13100"))
    with pytest.raises(gangway.InputError) as e:
        sim.get("luff_angel")
    assert e.value.key == "luff_angel" and "similar" in str(e.value)
    with pytest.raises(gangway.InputError):
        sim.set("no_such_signal", 1.0)


def test_step_scan_refuses_off_scan_instants_and_bad_set_points():
    sim = gangway.simulation(gangway.quayside("13100"))
    with pytest.raises(gangway.InputError) as e:
        sim.step_scan({"luff": 2.0})
    assert e.value.key == "set_points.luff"
    with pytest.raises(gangway.InputError):
        sim.step_scan([0.1, 0.2])
    with pytest.raises(gangway.InputError) as e:
        sim.step_scan({"lift": 0.1})
    assert e.value.key == "set_points.lift"
    sim.step(1)
    with pytest.raises(gangway.InputError) as e:
        sim.step_scan()
    assert e.value.key == "step_scan" and "scan instant" in str(e.value)


def continue_rows(sim, scans=150):
    out = []
    for k in range(scans):
        sim.step_scan({"luff": 0.3 * np.sin(0.05 * k), "tls": 0.0, "slew": 0.0} if k % 2 else None)
        out.append(sim.row())
    return np.array(out)


def test_pickle_round_trip_continues_identically():
    sim = gangway.simulation(gangway.quayside("13100"))
    sim.set("luff_kp", 3.0)  # a tuned gain travels with the state
    sim.advance_to(10.051)  # 10051 steps: a scan instant (437 scans)
    assert sim.steps == 10051
    blob = pickle.dumps(sim)
    twin = pickle.loads(blob)
    assert twin.time == sim.time and twin.get("luff_kp") == 3.0
    a, b = continue_rows(sim), continue_rows(twin)
    assert np.array_equal(a, b, equal_nan=True)


def test_snapshot_restore_continues_identically():
    sim = gangway.simulation(gangway.quayside("13100"))
    for _ in range(200):
        sim.step_scan()
    snap = sim.snapshot()
    a = continue_rows(sim)
    sim.restore(snap)
    assert sim.steps == 200 * 23
    b = continue_rows(sim)
    assert np.array_equal(a, b, equal_nan=True)
    # a snapshot is bytes that survive a new Simulation object too
    c = continue_rows(gangway.Simulation.from_snapshot(snap))
    assert np.array_equal(a, c, equal_nan=True)


def test_reset_returns_to_the_settled_start():
    sim = gangway.simulation(gangway.quayside("13100"))
    first = sim.row()
    sim.set("luff_kp", 0.1)
    for _ in range(50):
        sim.step_scan()
    sim.reset()
    assert sim.time == 0.0 and sim.get("luff_kp") == 2.0
    assert np.array_equal(sim.row(), first, equal_nan=True)
