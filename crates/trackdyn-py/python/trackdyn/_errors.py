"""The exceptions of trackdyn. Their message is the text the ``trackdyn`` command prints after
``error:``."""

from __future__ import annotations

from typing import Any, Dict, List, Optional


class Error(Exception):
    """Base class of the exceptions trackdyn raises (besides ``OSError`` for the file system
    and ``KeyboardInterrupt`` at Ctrl-C)."""


class ModelError(Error, ValueError):
    """An invalid model, study or override.

    Attributes:
        path: dotted path of the offending field (``"track.pads.stiffness"``,
            ``"sweep.grid[1].range.step"``), or ``None`` where the error is not about one field
            (a JSON syntax error, a file that is neither a model nor a study).
        constraint: the constraint the value breaks (``"must be a finite number > 0"``), when
            known.
        value: the offending value as JSON text, when known.
        errors: every invalid field, as dicts with ``path``, ``constraint`` and ``value`` (the
            first is the one above); empty when the error is not about field values.
        file: the model or study file, or ``None`` for a model given as a dict.
        line, column: 1-based position of a syntax error in ``file``.
    """

    def __init__(
        self,
        message: str,
        *,
        path: Optional[str] = None,
        constraint: Optional[str] = None,
        value: Optional[str] = None,
        errors: Optional[List[Dict[str, str]]] = None,
        file: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.path = path
        self.constraint = constraint
        self.value = value
        self.errors: List[Dict[str, str]] = errors or []
        self.file = file
        self.line = line
        self.column = column


class SimulationError(Error, RuntimeError):
    """A run that failed numerically (a non-finite or blown-up response, a singular system).

    Attributes:
        step: the time step at which it failed, when known.
        time_s: the simulated time of that step [s], when known.
    """

    def __init__(self, message: str, *, step: Optional[int] = None, time_s: Optional[float] = None) -> None:
        super().__init__(message)
        self.step = step
        self.time_s = time_s


class OutputError(Error, RuntimeError):
    """An output directory or table that cannot be used: it holds another study or another
    output format, or a table is not what trackdyn wrote."""

    def __init__(self, message: str, **_: Any) -> None:
        super().__init__(message)
