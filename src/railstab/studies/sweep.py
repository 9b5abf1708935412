"""Parameter sweeps: the critical speed over a grid of any model parameters.

``sweep(model, {"springs.primary_*.stiffness.x": kx_values, ...}, method="quasilinear",
amplitude=3e-3)`` evaluates every point of the full grid (the product of the axes, the last
axis varying fastest) on an executor, writes each finished point to the journal at once, and
returns a :class:`SweepResult` (rows, grids, CSV, JSON). Keys are those of ``--set`` with the
additions of :mod:`railstab.studies.keys` (patterns, ``x``/``y``/``z`` components); values SI.

Everything is checked before any work starts: each key must match numbers of the model, each
value must give a valid model, the method settings must be complete, a Dask scheduler must
answer, and ``resume`` needs a journal of the same study (same fingerprint).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import limits
from ..numerics.executors import describe, run_tasks, study_executor
from ..records import write_csv, write_json
from .journal import Journal, NullJournal, fingerprint, journal_path
from .keys import Axis, base_parameters, check_values, get_value, resolve
from .points import (
    PRELOAD,
    Method,
    PointTask,
    evaluate_point,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: result columns of a row, in CSV order (method extras such as iterations follow)
RESULT_COLUMNS = ("critical_speed_ms", "critical_speed_kmh", "frequency_hz", "converged",
                  "status", "message")
#: columns that differ between runs of the same study (timings, processes)
VOLATILE = ("elapsed_s", "pid")

Progress = Callable[[int, int], None]


def make_method(params: dict[str, Any], method: str | Method, amplitude: float | None = None,
                **options: Any) -> Method:
    """A :class:`Method` from its name and settings (``params``, the model's parameters, are
    not needed any more: the automatic quasilinear critical speed takes its amplitude range from
    the model itself)."""
    if isinstance(method, Method):
        return method
    del params
    if options.get("amplitudes") is not None:
        options["amplitudes"] = tuple(float(a) for a in options["amplitudes"])
    return Method(name=method, amplitude=None if amplitude is None else float(amplitude),
                  **options)


def make_axes(params: dict[str, Any], grid: Mapping[str, Any]) -> list[Axis]:
    """Resolve and check the swept keys and their values (before any work)."""
    if not grid:
        raise ValueError("--param: give at least one parameter to sweep")
    axes: list[Axis] = []
    seen: dict[str, str] = {}
    for key, values in grid.items():
        paths = resolve(params, key)
        for p in paths:
            if p in seen:
                raise ValueError(f"--param {key}: {p} is already swept by {seen[p]!r}")
            seen[p] = key
        arr = np.asarray(values, dtype=float).ravel()
        if arr.size == 0:
            raise ValueError(f"--param {key}: no values (empty range)")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"--param {key}: values must be finite")
        if np.unique(arr).size != arr.size:
            raise ValueError(f"--param {key}: repeated values")
        check_values(params, key, paths, arr)
        axes.append(Axis(key, tuple(paths), arr))
    return axes


@dataclass(frozen=True)
class SweepResult:
    """A finished (or partly failed) sweep; every point carries its status.

    Attributes
    ----------
    model : str
        Model name.
    axes : tuple of Axis
        Swept keys, the concrete parameters each sets, their values [SI].
    method : Method
        How each critical speed was computed.
    points : tuple of dict
        One row per grid point, in grid order (see :meth:`rows`).
    fingerprint : str
        SHA-256 of the study (journal header).
    computed, reused : int
        Points computed by this call, and taken from the journal (``resume``).
    """

    model: str
    axes: tuple[Axis, ...]
    method: Method
    points: tuple[dict[str, Any], ...] = field(repr=False)
    fingerprint: str = ""
    computed: int = 0
    reused: int = 0
    executor: str = ""
    #: the model's own value of each key (None where its parameters differ)
    nominal: dict[str, float | None] = field(default_factory=dict)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(a.key for a in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.values.size for a in self.axes)

    def grid(self, column: str = "critical_speed_ms") -> np.ndarray:
        """``column`` over the grid (shape :attr:`shape`), NaN where empty."""
        return np.array([np.nan if p.get(column) is None else float(p[column])
                         for p in self.points]).reshape(self.shape)

    def status_grid(self) -> np.ndarray:
        return np.array([p["status"] for p in self.points], dtype=object).reshape(self.shape)

    def failures(self) -> list[dict[str, Any]]:
        """Rows whose status is not ``found``."""
        return [r for r in self.rows() if r["status"] != "found"]

    def _extras(self) -> list[str]:
        known = {"index", "values", *RESULT_COLUMNS, *VOLATILE}
        extras: list[str] = []
        for p in self.points:
            extras += [k for k in p if k not in known and k not in extras]
        return extras

    def rows(self, volatile: bool = True) -> list[dict[str, Any]]:
        """Flat rows: index, one column per key [SI], the results, method extras, timing."""
        extras = self._extras()
        out = []
        for p in self.points:
            row: dict[str, Any] = {"index": p["index"]}
            row.update({a.key: p["values"][a.key] for a in self.axes})
            row.update({c: p.get(c) for c in RESULT_COLUMNS})
            row.update({c: p.get(c) for c in extras})
            if volatile:
                row["elapsed_s"] = p.get("elapsed_s")
            out.append(row)
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"study": "sweep", "model": self.model, "fingerprint": self.fingerprint,
                "method": self.method.to_dict(),
                "axes": [{"key": a.key, "parameters": list(a.paths), "values": a.values.tolist()}
                         for a in self.axes],
                "nominal": self.nominal,
                "computed": self.computed, "reused": self.reused, "executor": self.executor,
                "counts": {s: sum(p["status"] == s for p in self.points)
                           for s in sorted({p["status"] for p in self.points})},
                "rows": self.rows()}

    def to_csv(self, path: Path) -> Path:
        """Write :meth:`rows` as CSV (SI values; units in the column names)."""
        return write_csv(path, self.rows())

    def plot(self, title: str = "") -> Figure:
        """Critical speed [km/h] vs the parameter (1-D), or its map over two parameters (2-D),
        failed points marked by status (:func:`railstab.plots.studies.plot_sweep`).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            A sweep over more than two parameters.
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.studies import plot_sweep

        return plot_sweep(self, title=title)


def write_output(result: Any, output: Path) -> None:
    """``.csv`` -> ``to_csv``, ``.json`` -> ``to_dict``; a ``.jsonl`` output is the journal."""
    output = Path(output)
    if output.suffix == ".csv":
        result.to_csv(output)
    elif output.suffix == ".json":
        write_json(output, result.to_dict())
    elif output.suffix != ".jsonl":
        raise ValueError(f"-o/--output: write .csv, .json or .jsonl, got {output.name!r}")


def check_output(output: Path | None, resume: bool) -> None:
    if output is not None and Path(output).suffix not in (".csv", ".json", ".jsonl"):
        raise ValueError(f"-o/--output: write .csv, .json or .jsonl, got {Path(output).name!r}")
    if resume and output is None:
        raise ValueError("--resume: needs -o/--output (the study's journal lives beside it)")


def sweep(model: Any, params: Mapping[str, Any], method: str | Method = "quasilinear",
          amplitude: float | None = None, *, overrides: Any = (), executor: Any = None,
          workers: int | None = None, output: Path | str | None = None, resume: bool = False,
          progress: Progress | None = None, **method_options: Any) -> SweepResult:
    """Critical speed at every point of a grid over model parameters.

    Parameters
    ----------
    model : str, Path, dict or VehicleModel
        Built-in name, vehicle file, parameter dict or loaded model.
    params : mapping
        ``{key: values}``: the swept parameters (keys as ``--set``, patterns allowed) and
        their values [SI]; the grid is their product, the last key varying fastest.
    method : str or Method
        ``linear``, ``quasilinear``, ``fold`` or ``nonlinear``.
    amplitude : float, optional
        Hunting amplitude [m] of ``quasilinear`` (default: the flange clearance of conical
        wheels, else 3 mm).
    overrides : iterable of str
        ``KEY=VALUE`` applied to the model first (fixed for the whole sweep).
    executor : None, "local", "serial", "dask://HOST:PORT", Executor or dask Client
        Where the points run (:func:`railstab.numerics.executors.study_executor`).
    workers : int, optional
        Processes of the local pool (default: the machine's cores).
    output : path, optional
        ``.csv`` / ``.json`` result; the journal is written beside it as ``.jsonl`` while the
        sweep runs (or ``output`` itself when it ends in ``.jsonl``).
    resume : bool
        Take the finished points from the journal of an interrupted run of the same study.
    progress : callable, optional
        ``progress(done, total)`` after every point.
    method_options
        Further :class:`~railstab.studies.points.Method` fields (``v_min``, ``v_max``,
        ``speed_tol``, ``amplitudes``, ``nonlinear_search`` ...).

    Returns
    -------
    SweepResult
    """
    check_output(None if output is None else Path(output), resume)
    points = math.prod(int(np.size(v)) for v in params.values()) if params else 0
    limits.check_count("--param", points, limits.MAX_STUDY_POINTS, "points (the product of "
                       "the swept values)", " of one study; use fewer values")
    base = base_parameters(model, overrides)
    meth = make_method(base, method, amplitude, **method_options)
    axes = make_axes(base, params)
    study = {"model": base, "axes": [{"key": a.key, "parameters": list(a.paths),
                                      "values": a.values.tolist()} for a in axes],
             "method": meth.to_dict()}
    fp = fingerprint({"kind": "sweep", **study})
    tasks = []
    for index, combo in enumerate(itertools.product(*[range(a.values.size) for a in axes])):
        ovr: list[str] = []
        for a, i in zip(axes, combo, strict=True):
            ovr += a.overrides(float(a.values[i]))
        tasks.append(PointTask(index, base, tuple(ovr), meth, fp))
    values = {t.index: {a.key: float(a.values[i]) for a, i in zip(axes, combo, strict=True)}
              for t, combo in zip(tasks, itertools.product(*[range(a.values.size)
                                                              for a in axes]), strict=True)}
    with study_executor(executor, workers, preload=PRELOAD, points=len(tasks)) as ex:
        where = describe(ex)
        journal = Journal(journal_path(Path(output)), "sweep", study, fp, resume) \
            if output is not None else NullJournal()
        with journal:
            done = {int(r["index"]): r for r in journal.rows if "index" in r}
            reused = len(done)
            todo = [t for t in tasks if t.index not in done]
            if progress is not None:
                progress(len(done), len(tasks))

            def on_result(task: PointTask, row: dict[str, Any]) -> None:
                row["values"] = values[task.index]
                journal.append(row)
                done[task.index] = row
                if progress is not None:
                    progress(len(done), len(tasks))

            run_tasks(ex, evaluate_point, todo, on_result)
    name = str(base["name"])
    points = tuple({**done[t.index], "values": values[t.index]} for t in tasks)
    nominal = {}
    for a in axes:
        vals = {get_value(base, p) for p in a.paths}
        nominal[a.key] = vals.pop() if len(vals) == 1 else None
    result = SweepResult(name, tuple(axes), meth, points, fp, len(todo), reused, where, nominal)
    if output is not None:
        write_output(result, Path(output))
    return result
