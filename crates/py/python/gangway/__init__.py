"""gangway: simulator of actively motion-compensated offshore walk-to-work gangways.

Three lines print the tip error of quayside test 13100 (luffing 100 %, PTM)::

    import gangway
    result = gangway.run(gangway.quayside("13100"))
    print(result.summary["tip_error_rms_m"])

* :func:`quayside`, :func:`load` make a :class:`Scenario` (a quayside test, a file, a TOML
  string or a dict), :meth:`Scenario.with_overrides` changes gangway parameters by dotted key;
* :func:`run` runs it to the end and returns a :class:`Result` (log as numpy arrays in SI,
  a pandas DataFrame if pandas is installed, the summary, the signal table with units);
* :class:`Simulation` steps it: ``step_scan`` with the built-in PLC or an external
  controller's set points, ``get``/``set`` by signal key (SI), ``snapshot``/``restore``,
  picklable;
* :mod:`gangway.campaign` runs campaigns, locally or on a ``dask.distributed`` cluster.

Values are SI everywhere (m, rad, Pa, W, ...); each signal's display unit and conversion
(``display = SI * scale_from_si + offset_from_si``) is in the signal table. The core runs
with the GIL released. Errors raise :class:`InputError` (with ``file``, ``line``, ``key``) or
:class:`SimulationError` (with ``time``, ``signal``). See ``docs/python.md``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _gangway
from ._gangway import Scenario, Simulation
from .errors import GangwayError, InputError, SimulationError

__version__: str = _gangway.__version__

__all__ = [
    "Scenario",
    "Simulation",
    "Result",
    "GangwayError",
    "InputError",
    "SimulationError",
    "quayside",
    "quayside_ids",
    "load",
    "run",
    "signals",
    "builtin_params",
    "simulation",
]

ScenarioLike = Union[Scenario, str, "os.PathLike[str]", Mapping[str, Any]]


def quayside(test_id: Union[str, int], amc: bool = True) -> Scenario:
    """The scenario of a quayside test of thesis App. A by its PLC test id, e.g. ``"13100"``
    (luffing 100 % PTM), ``"11100"``, ``"21050"``; ``amc`` switches the motion compensation."""
    return _gangway.quayside(str(test_id), amc)


def quayside_ids() -> List[int]:
    """The test ids of the quayside catalogue."""
    return list(_gangway.quayside_ids())


def builtin_params() -> str:
    """The built-in gangway parameter file (TOML text; start your own from it)."""
    return _gangway.builtin_params()


def _looks_like_toml(text: str) -> bool:
    return "\n" in text or "=" in text or text.lstrip().startswith("[")


def load(
    scenario: ScenarioLike,
    overrides: Optional[Mapping[str, Any]] = None,
    *,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
) -> Scenario:
    """A :class:`Scenario` from a scenario, a file path, TOML text or a dict of sections
    (``{"scenario": {"duration": 10}, "motion": {...}}``), with optional parameter
    ``overrides`` by dotted key of the gangway parameter file
    (``{"mechanics.boom.mass": {"value": 10, "unit": "t"}}``). Relative paths inside TOML
    text or a dict are taken from ``base_dir`` (default: the current directory)."""
    if isinstance(scenario, Scenario):
        sc = scenario
    elif isinstance(scenario, Mapping):
        sc = _gangway.from_toml(dict(scenario), "<dict>", _dir(base_dir))
    elif isinstance(scenario, os.PathLike):
        sc = _gangway.from_file(os.fspath(scenario))
    elif isinstance(scenario, str):
        if _looks_like_toml(scenario) and not os.path.isfile(scenario):
            sc = _gangway.from_toml(scenario, "<string>", _dir(base_dir))
        else:
            sc = _gangway.from_file(scenario)
    else:
        raise TypeError(
            "scenario: expected a Scenario, a path, TOML text or a dict, got "
            + type(scenario).__name__
        )
    if overrides:
        sc = sc.with_overrides(dict(overrides))
    return sc


def _dir(base_dir: Union[str, "os.PathLike[str]", None]) -> Optional[str]:
    return None if base_dir is None else os.fspath(base_dir)


class Result:
    """A finished run.

    Attributes:
        scenario: the :class:`Scenario` that ran.
        columns: the log columns, one dict each (``key``, ``name``, ``si_unit``, ``unit``
            (display), ``scale_from_si``, ``offset_from_si``, ``causality``, ``variability``,
            ``group``, ``description``), in log order.
        log: ``{key: numpy array}`` of every log column in SI (read-only arrays).
        time: the ``time`` column [s].
        summary: ``summary.json`` as a dict (``tip_error_rms_m``, ...).
        wall_time_s: wall time of the run [s].
    """

    def __init__(
        self,
        scenario: Scenario,
        columns: List[Dict[str, Any]],
        arrays: Sequence[np.ndarray],
        summary: Dict[str, Any],
        wall_time_s: float,
    ) -> None:
        self.scenario = scenario
        self.columns = columns
        self.log: Dict[str, np.ndarray] = {c["key"]: a for c, a in zip(columns, arrays)}
        self.summary = summary
        self.wall_time_s = wall_time_s
        self._by_key = {c["key"]: c for c in columns}

    @property
    def time(self) -> np.ndarray:
        """Time of each row [s]."""
        return self.log["time"]

    def __len__(self) -> int:
        return len(self.time)

    def __getitem__(self, key: str) -> np.ndarray:
        """The column ``key`` in SI."""
        return self.log[key]

    def unit(self, key: str) -> str:
        """The SI unit of column ``key``."""
        return self._by_key[key]["si_unit"]

    def display(self, key: str) -> np.ndarray:
        """The column ``key`` in its display unit (as ``log.csv`` has it)."""
        c = self._by_key[key]
        v = self.log[key] * c["scale_from_si"]
        return v + c["offset_from_si"] if c["offset_from_si"] != 0.0 else v

    def header(self, key: str) -> str:
        """The ``log.csv`` header of column ``key``, e.g. ``Luff angle [deg]``."""
        c = self._by_key[key]
        return f"{c['name']} [{c['unit']}]"

    def to_pandas(self, units: str = "si"):
        """The log as a pandas DataFrame: ``units="si"`` gives columns named by key in SI,
        ``units="display"`` the ``log.csv`` table (headers ``Luff angle [deg]``, display
        units). Needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas needs pandas: pip install pandas") from e
        if units == "si":
            return pd.DataFrame(self.log)
        if units == "display":
            return pd.DataFrame({self.header(k): self.display(k) for k in self.log})
        raise ValueError(f'units: expected "si" or "display", got {units!r}')

    @property
    def df(self):
        """The log as a pandas DataFrame in SI (``to_pandas()``), or ``None`` without pandas."""
        try:
            return self.to_pandas("si")
        except ImportError:
            return None

    def __repr__(self) -> str:
        return (
            f"Result({self.scenario.name!r}: {len(self)} rows x {len(self.columns)} columns, "
            f"tip error rms {self.summary.get('tip_error_rms_m')} m)"
        )


def run(
    scenario: ScenarioLike,
    overrides: Optional[Mapping[str, Any]] = None,
    *,
    amc: Optional[bool] = None,
    duration: Optional[float] = None,
    record_every: Optional[int] = None,
) -> Result:
    """Runs a scenario to its end (see :func:`load` for what ``scenario`` may be) and
    returns its :class:`Result`: the same log rows and summary as ``gangway run`` /
    ``gangway quayside`` write. ``amc`` and ``duration`` [s] replace the scenario's;
    ``record_every`` records every n steps instead of the scenario's log interval."""
    sc = load(scenario, overrides)
    if amc is not None:
        sc = sc.with_amc(bool(amc))
    if duration is not None:
        sc = sc.with_duration(float(duration))
    columns, arrays, summary, wall = _gangway.run(sc, record_every)
    return Result(sc, json.loads(columns), arrays, json.loads(summary), wall)


def signals(scenario: ScenarioLike) -> List[Dict[str, Any]]:
    """The signal registry of a scenario's model: every log column, input, parameter and
    component signal with ``id`` (its FMI value reference), ``key``, ``name``, ``si_unit``,
    ``unit`` (display), ``scale_from_si``, ``offset_from_si``, ``causality``,
    ``variability``, ``group``, ``start``, ``logged``, ``writable``, ``description``."""
    return json.loads(_gangway.signals(load(scenario)))


def simulation(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None) -> Simulation:
    """A settled :class:`Simulation` of a scenario, at t = 0."""
    return Simulation(load(scenario, overrides))
