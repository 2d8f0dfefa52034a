"""trackdyn: vertical dynamics of railway slab track under moving trains, from Python.

The same solver, study format and output directories as the ``trackdyn`` command, and the
same numbers bit for bit:

- :func:`simulate` one model (a file or a dict): its results as a dict, its time histories
  as numpy arrays;
- :func:`plan` a study (its runs, without solving), :func:`run` it into an output directory
  (resumable: rerun to finish an interrupted batch) and get ``runs.parquet`` as a
  ``pyarrow.Table``, :func:`read` an existing directory;
- :func:`schema` of the study and model file formats.

Invalid input raises :class:`ModelError` (a ``ValueError``) naming the field path; a run that
fails numerically raises :class:`SimulationError`. All quantities are SI; result names carry
their unit (``_m``, ``_n``, ``_m_s2``, ``_s``). See docs/python.md.
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._errors import Error, ModelError, OutputError, SimulationError

__all__ = [
    "simulate",
    "plan",
    "run",
    "read",
    "schema",
    "History",
    "Error",
    "ModelError",
    "SimulationError",
    "OutputError",
    "__version__",
    "__commit__",
]

#: The git commit the package was built from (``None`` when built outside a git checkout).
__commit__: Optional[str] = _native.commit()
#: The package version, with the commit as a local version label: ``0.1.0+g29966a1c4f2e``.
__version__: str = _native.VERSION + (f"+g{__commit__[:12]}" if __commit__ else "")

PathLike = Union[str, "os.PathLike[str]"]
Sets = Union[Mapping[str, Any], Sequence[str], None]


class History(dict):
    """The time histories of one run: column name -> ``numpy.ndarray`` of float64, one value
    per time step (the columns of ``trackdyn simulate --history``: ``time_s``,
    ``front_position_m``, ``rail_deflection_m``, ``wheel_0.contact_force_n``, ...).

    Attributes:
        units: column name -> unit (``"s"``, ``"m"``, ``"N"``, ``"m/s^2"``).
    """

    units: Dict[str, str]

    def __init__(self, columns: Any = (), units: Optional[Dict[str, str]] = None) -> None:
        super().__init__(columns)
        self.units = dict(units or {})


def _sets(set: Sets) -> list:
    """``--set`` strings from a dict {path: value} (values as JSON) or a list of
    ``"PATH=VALUE"`` strings."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [f"{k}={json.dumps(v, allow_nan=False)}" for k, v in set.items()]
    if isinstance(set, str):
        raise TypeError("set: give a dict {path: value} or a list of 'PATH=VALUE' strings, not one string")
    return [str(s) for s in set]


def simulate(model: Union[PathLike, Mapping[str, Any]], set: Sets = None, history: bool = False) -> Dict[str, Any]:
    """Run one simulation, as ``trackdyn simulate`` does.

    Args:
        model: a model file (or a study file, whose base model is used), JSON or TOML; or a
            model as a dict in the same format (``{"track": {...}, "train": {...}}``; a relative
            ``track.irregularity.file`` is then relative to the current directory).
        set: overrides by dotted path, as ``--set`` gives them: a dict
            ``{"train.speed": 37.0}`` or a list ``["train.speed=37"]``.
        history: also return the time histories.

    Returns:
        The results as a dict with exactly the keys of ``trackdyn simulate``'s JSON, equal to
        it value for value (``wall_time_s`` aside): ``run_id``, ``parameters`` (the
        overrides), the result columns (``impact_factor``, ``rail_deflection_max_m``, ...; a
        non-finite value is ``None``), ``wall_time_s``, ``wheels``, ``vehicles``. With
        ``history=True`` also ``"history"``: a :class:`History`, the columns by name as numpy
        arrays, with their units in ``.units``.

    Raises:
        ModelError: the model is invalid (``.path`` names the field).
        SimulationError: the run failed numerically.
        OSError: the file cannot be read.
        KeyboardInterrupt: Ctrl-C (the run stepping in the background is abandoned).
    """
    sets = _sets(set)
    if isinstance(model, Mapping):
        text, columns = _native.simulate(None, json.dumps(model, allow_nan=False), sets, history)
    else:
        text, columns = _native.simulate(os.fspath(model), None, sets, history)
    result = json.loads(text)
    if columns is not None:
        import numpy as np

        h = History()
        for name, unit, data in columns:
            h[name] = np.frombuffer(data, dtype="<f8").copy()
            h.units[name] = unit
        result["history"] = h
    return result


class _StudyFile:
    """A study given as a path, or a dict written to a temporary file in the current directory
    (so that its relative paths read as relative to the current directory)."""

    def __init__(self, study: Union[PathLike, Mapping[str, Any]]) -> None:
        self.temp: Optional[str] = None
        if isinstance(study, Mapping):
            fd, self.temp = tempfile.mkstemp(prefix=".trackdyn-study-", suffix=".json", dir=os.getcwd())
            with os.fdopen(fd, "w") as f:
                json.dump(study, f, allow_nan=False)
            self.path = self.temp
        else:
            self.path = os.fspath(study)

    def __enter__(self) -> str:
        return self.path

    def __exit__(self, *exc: Any) -> None:
        if self.temp is not None:
            os.unlink(self.temp)


def plan(study: Union[PathLike, Mapping[str, Any]], shard: Optional[str] = None) -> Dict[str, Any]:
    """Check a study and list its runs without solving, as ``trackdyn plan --json`` does.

    Args:
        study: a study file (JSON or TOML), or a study as a dict in the same format (its
            relative paths, such as ``"model": "model.json"``, relative to the current
            directory).
        shard: ``"K/N"`` to count the runs of shard K of N too.

    Returns:
        ``trackdyn plan --json``'s object: ``name``, ``study_hash``, ``runs`` (the count),
        ``parameters`` (path, unit, values), ``invalid`` (runs whose models do not validate,
        with their messages: ``run`` records them as failed), ``run_list`` (every run's index,
        ``run_id`` and values), ``estimate`` (the time steps of the runs, or of the shard's
        runs, their lane groups and the estimated ``cpu_s`` and ``wall_s`` on all cores, runs
        far longer than the median in ``long_runs``) and, with ``shard``, ``shard``.

    Raises:
        ModelError: the study is invalid (``.path`` names the field).
    """
    with _StudyFile(study) as f:
        return json.loads(_native.plan(f, shard))


def run(
    study: Union[PathLike, Mapping[str, Any]],
    out: PathLike,
    jobs: Optional[int] = None,
    progress: bool = True,
    *,
    retry_failed: bool = False,
    shard: Optional[str] = None,
    set: Sets = None,
    checkpoint_interval: float = 5.0,
) -> "pyarrow.Table":  # noqa: F821
    """Run every run of a study into the output directory ``out``, as ``trackdyn run --out``
    does, and return its table.

    Resumable, like the command: completed runs are checkpointed in ``out/parts``; calling
    again with the same study and ``out`` skips the runs already done and runs only the
    others (runs added to the sweep, or those an interruption left). The directory is the
    command's: ``trackdyn summary``, ``plot`` and ``export`` read it, and the command can
    resume what this function started, and the other way round.

    Args:
        study: a study file, or a study as a dict (see :func:`plan`).
        out: the output directory (created if needed).
        jobs: worker threads (default: the available cores; more are reduced to them).
        progress: show a progress line on ``sys.stderr``: the runs done and failed, the share
            of the time steps taken (runs in flight included) and the time left, as the runner's
            schedule foresees it (the schedule ``plan`` plays out, at the pace kept so far).
        retry_failed: run again the runs recorded as failed.
        shard: ``"K/N"``: run only shard K of N (combine shards with ``trackdyn merge``).
        set: overrides of the base model by dotted path (see :func:`simulate`).
        checkpoint_interval: longest time completed runs wait before they are checkpointed [s].

    Returns:
        ``out/runs.parquet`` as a ``pyarrow.Table`` (:func:`read` of ``out``): one row per
        run. Failed runs are rows with ``status`` ``"failed"`` and their message in ``error``
        (a ``RuntimeWarning`` says how many); they do not raise.

    Raises:
        ModelError: the study is invalid.
        OutputError: ``out`` holds another study or another output format.
        KeyboardInterrupt: Ctrl-C, raised once the finished runs are checkpointed (no new run
            starts; those in flight are checkpointed as they end): call again to resume.
    """
    options = {
        "jobs": jobs,
        "progress": progress,
        "retry_failed": retry_failed,
        "shard": shard,
        "checkpoint_interval": float(checkpoint_interval),
        "sets": _sets(set),
    }
    with _StudyFile(study) as f:
        summary = json.loads(_native.run(f, os.fspath(out), options))
    for p in summary["set_aside"]:
        warnings.warn(f"{p} failed its checksum: set aside, its runs were run again", RuntimeWarning, stacklevel=2)
    if summary["failed"]:
        warnings.warn(
            f"{summary['failed']} of {summary['runs']} runs failed: their messages are in the `error` column; "
            "run again with retry_failed=True to try them again",
            RuntimeWarning,
            stacklevel=2,
        )
    return read(out)


def read(out: PathLike) -> "pyarrow.Table":  # noqa: F821
    """The table of an output directory that ``trackdyn run``, :func:`run` or
    ``trackdyn merge`` wrote: ``out/runs.parquet`` as a ``pyarrow.Table`` (one row per run:
    ``run_id``, ``status``, ``error``, ``wall_time_s``, the swept parameters, the results;
    units in the column names and in the schema's ``trackdyn.units`` metadata).
    ``.to_pandas()`` or ``polars.from_arrow`` turn it into a data frame.

    Raises:
        FileNotFoundError: ``out`` has no ``runs.parquet`` (not run yet, or interrupted: run
            it again to finish).
    """
    import pyarrow.parquet as pq

    table = Path(os.fspath(out)) / "runs.parquet"
    if not table.is_file():
        raise FileNotFoundError(2, "no runs.parquet: the study has not been run to the end into this directory", str(table))
    return pq.read_table(table)


def schema(model: bool = False) -> Dict[str, Any]:
    """The JSON Schema of the study file format, or with ``model=True`` of the model file
    format (those of ``trackdyn schema`` and ``trackdyn schema --model``), as a dict."""
    return json.loads(_native.schema(model))
