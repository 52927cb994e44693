"""Type stubs of the native module ``gangway._gangway`` (Rust, pyo3). Values are SI."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

SetPoints = Union[Mapping[str, float], Sequence[float], None]

class Scenario:
    """A validated scenario (``docs/scenario-format.md``)."""

    @property
    def name(self) -> str: ...
    @property
    def origin(self) -> str:
        """File name, ``quayside <id>``, ``<string>`` or ``<dict>``."""
    @property
    def duration(self) -> float:
        """Simulated duration [s]."""
    @property
    def dt(self) -> float:
        """Simulation step [s]."""
    @property
    def amc(self) -> bool: ...
    @property
    def mode(self) -> str:
        """``"quayside"`` or ``"offshore"``."""
    @property
    def overrides(self) -> List[str]:
        """Dotted keys of the parameter overrides, in order."""
    def with_amc(self, amc: bool) -> Scenario: ...
    def with_duration(self, duration: float) -> Scenario:
        """A copy with another duration [s] (> 0)."""
    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A copy with parameter overrides by dotted key of the gangway parameter file;
        checked at once (``InputError`` with ``file="<overrides>"`` and the key)."""
    def check(self) -> None:
        """Compiles the model; raises ``InputError`` with file, line and key."""

class Simulation:
    """One simulation stepped from Python, settled at t = 0 (before the first PLC scan)."""

    def __init__(self, scenario: Scenario) -> None: ...
    @staticmethod
    def from_snapshot(state: bytes) -> Simulation:
        """A simulation from ``snapshot()`` bytes (or a serialised FMU state)."""
    @property
    def time(self) -> float:
        """Simulation time [s]."""
    @property
    def steps(self) -> int:
        """Steps of ``dt`` done since t = 0."""
    @property
    def dt(self) -> float:
        """Simulation step [s]."""
    @property
    def scan_time(self) -> float:
        """PLC scan period [s]."""
    @property
    def scan_steps(self) -> int:
        """Steps per PLC scan."""
    @property
    def duration(self) -> float:
        """The scenario's duration [s]."""
    @property
    def external_control(self) -> bool:
        """Whether set points come from outside (the built-in PLC does not run)."""
    def step_scan(self, set_points: SetPoints = None) -> None:
        """One PLC scan from a scan instant: ``None`` keeps the current mode (built-in PLC
        unless set points were written), a dict ``{luff, tls, slew}`` or three numbers
        (−1…1) are an external controller's outputs held over the scan. GIL released."""
    def step(self, n: int = 1) -> None:
        """``n`` steps of ``dt``. GIL released."""
    def advance_to(self, t: float) -> None:
        """Steps to time ``t`` [s] (rounded to a step). GIL released."""
    def sensors(self) -> Dict[str, Any]:
        """What the PLC reads now: ``t``, ``mru`` (``eta``, ``eta_d``, ``eta_dd``), ``luff``
        [rad], ``tls`` [m], ``slew`` [rad], ``supply_pressure`` [Pa], ``mru_valid``,
        ``tip_acceleration`` [m/s², walkway axes]."""
    def get(self, key: Union[str, Sequence[str]]) -> Union[float, npt.NDArray[np.float64]]:
        """A signal's value (SI) by key, or an array for a list of keys."""
    def set(self, key: Union[str, Mapping[str, float]], value: Optional[float] = None) -> None:
        """Writes inputs and tunable parameters (SI); refusals raise ``InputError``."""
    def row(self) -> npt.NDArray[np.float64]:
        """The log columns now (SI), in the order of ``columns()``."""
    def columns(self) -> List[str]: ...
    def signals_json(self) -> str: ...
    def snapshot(self) -> bytes:
        """The complete state (model with tuned parameters, data) as bytes."""
    def restore(self, state: bytes) -> None: ...
    def reset(self) -> None:
        """Back to t = 0 with the compiled parameters."""
    def __reduce__(self) -> Tuple[Any, Tuple[bytes]]: ...

def quayside(test_id: str, amc: bool = True) -> Scenario: ...
def quayside_ids() -> List[int]: ...
def builtin_params() -> str: ...
def from_file(path: Union[str, os.PathLike[str]]) -> Scenario: ...
def from_toml(
    text: Union[str, Mapping[str, Any]], name: str = "<string>", base_dir: Optional[str] = None
) -> Scenario: ...
def run(
    scenario: Scenario, record_every: Optional[int] = None
) -> Tuple[str, List[npt.NDArray[np.float64]], str, float]:
    """(log columns JSON, one SI array per column, summary JSON, wall time [s])."""
def signals(scenario: Scenario) -> str:
    """The signal table as JSON text."""
