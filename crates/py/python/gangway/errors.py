"""Exceptions raised by the gangway simulator.

Every error from bad input names where it is: ``file`` (a scenario or parameter file,
``<string>``, ``<dict>``, ``<overrides>``), ``line`` (1-based, ``None`` when unknown) and
``key`` (the dotted key or the signal key), and says what was expected.
"""

from __future__ import annotations

from typing import Optional


class GangwayError(Exception):
    """Base class of the simulator's errors."""


class InputError(GangwayError, ValueError):
    """Bad input: a malformed scenario or parameter file, an unknown key, a wrong unit, an
    impossible value, a refused write to a signal (an output, a fixed parameter, a value
    out of range)."""

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        line: Optional[int] = None,
        key: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key


class SimulationError(GangwayError, RuntimeError):
    """Numerical trouble while stepping, with the simulated ``time`` [s] and the ``signal``
    (state or log column) that failed."""

    def __init__(
        self, message: str, time: Optional[float] = None, signal: Optional[str] = None
    ) -> None:
        super().__init__(message)
        self.message = message
        self.time = time
        self.signal = signal
