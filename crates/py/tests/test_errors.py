"""Bad input through Python raises InputError with the file, line and key, and says what was
expected; nothing crashes."""

from __future__ import annotations

import pytest

import gangway

GOOD = """[scenario]
name = "t"
duration = 2

[[motion.sine]]
dof = "heave"
amplitude = { value = 0.5, unit = "m" }
period = { value = 8, unit = "s" }
"""


def test_good_text_runs():
    assert gangway.run(GOOD).time[-1] == 2.0


def test_unknown_key_names_file_line_and_key():
    text = GOOD.replace("duration = 2\n", "duration = 2\nbogus = 3\n")
    with pytest.raises(gangway.InputError) as e:
        gangway.load(text)
    assert (e.value.file, e.value.line, e.value.key) == ("<string>", 4, "scenario.bogus")


def test_wrong_unit_in_a_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(GOOD.replace('unit = "m" }', 'unit = "kg" }'))
    with pytest.raises(gangway.InputError) as e:
        gangway.run(p)
    assert e.value.file == str(p) and e.value.line == 7
    assert e.value.key == "motion.sine[0].amplitude" and "kg" in str(e.value)


def test_dict_with_a_wrong_type():
    with pytest.raises(gangway.InputError) as e:
        gangway.load({"scenario": {"name": "d", "duration": "ten"}})
    assert e.value.file == "<dict>" and e.value.key == "scenario.duration"
    assert e.value.line is None  # the TOML made from a dict has no lines of the user's


def test_missing_file():
    with pytest.raises(gangway.InputError) as e:
        gangway.load("no/such/scenario.toml")
    assert "no/such/scenario.toml" in e.value.file


def test_unknown_override_key():
    with pytest.raises(gangway.InputError) as e:
        gangway.quayside("13100").with_overrides({"mechanics.boom.masss": 1.0})
    assert e.value.file == "<overrides>" and e.value.key == "mechanics.boom.masss"
    assert "existing parameter" in str(e.value)


def test_impossible_override_value():
    with pytest.raises(gangway.InputError) as e:
        gangway.run(gangway.quayside("13100"), {"mechanics.boom.mass": {"value": -1, "unit": "t"}})
    assert e.value.file == "<overrides>" and e.value.key == "mechanics.boom.mass"


def test_override_with_an_unusable_value():
    with pytest.raises(gangway.InputError) as e:
        gangway.quayside("13100").with_overrides({"mechanics.boom.mass": object()})
    assert e.value.key == "mechanics.boom.mass"
    with pytest.raises(gangway.InputError):
        gangway.quayside("13100").with_overrides({"mechanics.boom.mass": float("inf")})


def test_unknown_quayside_test():
    with pytest.raises(gangway.InputError) as e:
        gangway.quayside("99999")
    assert e.value.key == "test_id"


def test_bad_duration_and_record_interval():
    with pytest.raises(gangway.InputError):
        gangway.run(gangway.quayside("13100"), duration=-1)
    with pytest.raises(gangway.InputError):
        gangway.run(gangway.quayside("13100"), duration=1, record_every=0)


def test_garbage_snapshot():
    with pytest.raises(gangway.InputError) as e:
        gangway.Simulation.from_snapshot(b"not a state")
    assert e.value.key == "snapshot"
    good = gangway.simulation(gangway.quayside("13100")).snapshot()
    with pytest.raises(gangway.InputError):
        gangway.Simulation.from_snapshot(good[: len(good) // 2])


def test_wrong_types_raise_type_errors():
    with pytest.raises(TypeError):
        gangway.load(42)
    sim = gangway.simulation(gangway.quayside("13100"))
    with pytest.raises(TypeError):
        sim.step_scan("up")
    with pytest.raises(TypeError):
        sim.set("luff_kp")
