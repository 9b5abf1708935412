"""Bifurcation diagram (stable branches) by continuation in time, and critical speed vs clearance.

:func:`bifurcation` follows the stable solutions over a grid of speeds in two chains that run
in parallel on an executor:

- ``down``: start at the highest speed from a large perturbation (the hunting mode's shape),
  then lower the speed step by step, each run continuing from the previous final state: the
  stable branch of limit cycles down to its fold (below it the motion decays; the chain
  stops after the first decaying run);
- ``up``: start at the lowest speed from a small perturbation and raise the speed, each run
  continuing from the previous state while it hunts and restarting from the small
  perturbation while it decays: the stable equilibrium up to where it loses stability to
  small perturbations (the linear critical speed for a subcritical Hopf point), then the
  cycle it jumps to.

The limit-cycle amplitude of a point is the half peak-to-peak lateral displacement of the
governing wheelset over the end of the run
(:func:`railstab.analysis.criterion.classify_response`).

:func:`clearance_sweep` gives the linear and nonlinear critical speeds for a list of flange
clearances of conical wheels (the seed paper's Table 1): each clearance is one bisection with
the perturbation ``clearance + margin`` (enough to reach the flange-bounded cycle), the
clearances spread over the executor's workers.

References
----------
True, H. (1999). On the theory of nonlinear dynamics and its applications in vehicle systems
dynamics. *Veh. Syst. Dyn.* 31, 393-421 (bifurcation diagrams by continuation in time).
Polach, O. (2006). On non-linear methods of bogie stability assessment using computer
simulations. *Proc. IMechE Part F* 220, 13-27.
"""

from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ... import limits
from ..._checks import finite, positive
from ...numerics.executors import SerialExecutor, n_workers
from ...vehicle.load import load
from ...vehicle.model import VehicleModel
from ..linear.critical import V_MAX_REFERENCE, critical_speed
from .runs import (
    PERTURBATION_MARGIN,
    TABLE_FRACTION,
    RunOptions,
    check_start,
    default_executor,
    default_perturbation,
    run_point,
)
from .search import bisection, linear_speed_range
from .simulation import KMH, Perturbation, check_history, table_half_width

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: duration [s] of each run of the bifurcation diagram (the last half classified)
BIFURCATION_RUN_S = 20.0
#: default speed grid of the bifurcation diagram: from 0.5 to 1.3 times the linear critical
#: speed in 21 speeds (the fold of the bogies' branches lies above 0.5 V_lin; above 1.3 V_lin
#: the runs leave the contact table)
GRID_RANGE, GRID_POINTS = (0.5, 1.3), 21
#: amplitude [m] of the mode-shaped start of the rising-speed chain (and its restarts)
SMALL_AMPLITUDE = 5e-4


def default_speeds(model: VehicleModel) -> np.ndarray:
    """The default speed grid [m/s] of :func:`bifurcation` (``GRID_RANGE`` times the linear
    critical speed, ``GRID_POINTS`` speeds)."""
    lin = _linear(model)
    if lin is None:
        raise ValueError(f"speeds: needed (the model has no linear critical speed below "
                         f"{V_MAX_REFERENCE:g} m/s to derive a range from)")
    return np.linspace(GRID_RANGE[0] * lin, GRID_RANGE[1] * lin, GRID_POINTS)


@dataclass(frozen=True)
class BifurcationDiagram:
    """Stable branches: one record per run (``direction``, speed, kind, amplitude, ...).

    ``speeds`` and ``amplitudes`` [m/s, m] are the sustained limit cycles (both chains, by
    speed); ``fold_speed_ms`` the lowest speed with one and ``fold_bracket_ms`` (highest
    decaying speed below it on the ``down`` chain, that speed).
    """

    model: str
    points: tuple[dict[str, Any], ...]
    linear_critical_speed_ms: float | None
    settings: dict[str, Any] = field(default_factory=dict)

    def _cycles(self) -> list[dict[str, Any]]:
        pts = [p for p in self.points if p["kind"] == "limit_cycle"]
        return sorted(pts, key=lambda p: (p["speed_ms"], p["direction"]))

    @property
    def speeds(self) -> np.ndarray:
        return np.array([p["speed_ms"] for p in self._cycles()])

    @property
    def amplitudes(self) -> np.ndarray:
        return np.array([p["amplitude_m"] for p in self._cycles()])

    @property
    def fold_speed_ms(self) -> float | None:
        cyc = self._cycles()
        return cyc[0]["speed_ms"] if cyc else None

    @property
    def fold_bracket_ms(self) -> tuple[float, float] | None:
        v = self.fold_speed_ms
        if v is None:
            return None
        dead = [p["speed_ms"] for p in self.points
                if p["direction"] == "down" and not p["hunting"] and p["speed_ms"] < v]
        return (max(dead), v) if dead else None

    def branch(self, direction: str) -> list[dict[str, Any]]:
        """The records of one chain in the order run."""
        return [p for p in self.points if p["direction"] == direction]

    def rows(self) -> list[dict[str, Any]]:
        """One row per run for CSV (units in the names)."""
        keys = ("direction", "speed_ms", "speed_kmh", "kind", "amplitude_m", "frequency_hz",
                "growth_rate_1ps", "channel", "status", "start")
        return [{k: p.get(k) for k in keys} | {"amplitude_mm": _mm(p)} for p in self.points]

    def to_dict(self) -> dict[str, Any]:
        return {"model": self.model, "method": "nonlinear",
                "linear_critical_speed_ms": self.linear_critical_speed_ms,
                "fold_speed_ms": self.fold_speed_ms,
                "fold_speed_kmh": None if self.fold_speed_ms is None
                else self.fold_speed_ms * KMH,
                "fold_bracket_ms": None if self.fold_bracket_ms is None
                else list(self.fold_bracket_ms),
                "settings": self.settings, "points": list(self.points)}

    def plot(self, title: str = "", critical: dict[str, float | None] | None = None,
             en14363: bool = True) -> Figure:
        """Limit-cycle amplitude [mm] vs speed [km/h] of both chains
        (:func:`railstab.plots.nonlinear.plot_bifurcation`).

        Parameters
        ----------
        title : str
            Figure title.
        critical : dict, optional
            Labels to speeds [m/s] drawn as vertical lines; default the linear critical speed
            of the diagram (when it has one).
        en14363 : bool
            Draw the EN 14363 ratio of the ``down`` chain on a second axis.

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.nonlinear import plot_bifurcation

        if critical is None:
            critical = {"linear": self.linear_critical_speed_ms}
        return plot_bifurcation(self, title=title, critical=critical, en14363=en14363)


def _mm(p: dict[str, Any]) -> float | None:
    a = p.get("amplitude_m")
    return None if a is None else a * 1e3


def _chain_step(model, direction, v, state, perturbation: Perturbation, options: RunOptions):
    record, final = run_point(model, v, perturbation, options, state)
    record["direction"] = direction
    return record, final


def bifurcation(model: VehicleModel, speeds: np.ndarray, perturbation: Perturbation | None = None,
                *, small_amplitude: float = SMALL_AMPLITUDE, options: RunOptions | None = None,
                directions: tuple[str, ...] = ("down", "up"), executor: Executor | None = None,
                progress=None) -> BifurcationDiagram:
    """Stable branches vs speed by continuation in time (see the module docstring).

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    speeds : array_like
        Speed grid [m/s], > 0 (sorted here; at least 2 speeds).
    perturbation : Perturbation, optional
        Start of the ``down`` chain at the highest speed (default
        :func:`~railstab.analysis.nonlinear.runs.default_perturbation`).
    small_amplitude : float
        Mode-shaped start [m] of the ``up`` chain and its restarts after a decay.
    options : RunOptions, optional
        Duration at each speed and the hunting criterion (default: 20 s per speed, the last
        10 s classified by ``HuntingCriterion()``).
    directions : tuple of str
        Chains to run: ``"down"``, ``"up"`` or both.
    executor : concurrent.futures.Executor, optional
        Default: the shared process pool (the two chains run side by side).
    progress : callable, optional
        ``progress(record, done, planned)`` after every run.
    """
    limits.check_count("speeds", np.size(speeds), limits.MAX_BIFURCATION_SPEEDS, "speeds",
                       " of a bifurcation diagram (two runs each); use a coarser grid")
    grid = np.unique(np.asarray(speeds, dtype=float))
    if grid.size < 2:
        raise ValueError(f"speeds: need at least 2 distinct speeds, got {grid.tolist()}")
    for v in grid:
        positive("speeds", v)
    for d in directions:
        if d not in ("down", "up"):
            raise ValueError(f"directions: must be 'down' and/or 'up', got {d!r}")
    positive("small_amplitude", small_amplitude)
    if small_amplitude >= table_half_width(model):
        raise ValueError(f"small_amplitude: {small_amplitude:.6g} m exceeds the contact table")
    first_down = check_start(perturbation or default_perturbation(model))
    shape = first_down.shape
    restart_up = Perturbation(small_amplitude, shape=shape)
    opts = options or RunOptions(duration=BIFURCATION_RUN_S)
    check_history(model, opts.duration, opts.dt_out)
    if len(directions) > 1 and executor is None:
        ex = default_executor()
    else:
        ex = executor or SerialExecutor()
    chains = {"down": list(grid[::-1]), "up": list(grid)}
    chains = {d: chains[d] for d in directions}
    state: dict[str, Any] = {d: None for d in chains}
    done_chain: dict[str, bool] = {d: False for d in chains}
    step = {d: 0 for d in chains}
    planned = sum(len(c) for c in chains.values())
    points: list[dict[str, Any]] = []
    while not all(done_chain.values()):
        active = [d for d in chains if not done_chain[d]]
        futures = {}
        for d in active:
            pert = first_down if d == "down" else restart_up
            futures[d] = ex.submit(_chain_step, model, d, chains[d][step[d]], state[d], pert,
                                   opts)
        for d in active:
            record, final = futures[d].result()
            points.append(record)
            if progress is not None:
                progress(record, len(points), planned)
            step[d] += 1
            if d == "down":
                state[d] = final if record["status"] == "OK" else None
                if not record["hunting"]:
                    done_chain[d] = True  # below the fold: the branch has ended
                elif record["status"] != "OK":
                    state[d] = None  # diverged: restart from the perturbation
            else:
                state[d] = final if (record["hunting"] and record["status"] == "OK") else None
            if step[d] >= len(chains[d]):
                done_chain[d] = True
    lin = _linear(model)
    settings = {"speeds_ms": grid.tolist(), "perturbation": first_down.to_dict(),
                "small_amplitude_m": small_amplitude, "run": opts.to_dict(),
                "directions": list(directions), "workers": n_workers(ex),
                "flange_clearance_m": model.flange_clearance}
    return BifurcationDiagram(model.name, tuple(points), lin, settings)


def _linear(model: VehicleModel) -> float | None:
    return critical_speed(model, v_max=V_MAX_REFERENCE).critical_speed_ms


@dataclass(frozen=True)
class ClearanceSweep:
    """Linear and nonlinear critical speeds vs flange clearance (one row per clearance)."""

    model: str
    rows_: tuple[dict[str, Any], ...]
    settings: dict[str, Any] = field(default_factory=dict)

    def rows(self) -> list[dict[str, Any]]:
        return [dict(r) for r in self.rows_]

    def to_dict(self) -> dict[str, Any]:
        return {"model": self.model, "settings": self.settings, "rows": self.rows()}

    def plot(self, title: str = "",
             extra: dict[str, list[dict[str, Any]]] | None = None) -> Figure:
        """Linear and nonlinear critical speed [km/h] vs flange clearance [mm]
        (:func:`railstab.plots.nonlinear.plot_clearance_sweep`); ``extra`` adds more
        nonlinear series by label (the rows of another sweep).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.nonlinear import plot_clearance_sweep

        return plot_clearance_sweep(self.rows(), title=title, extra=extra)


def _clearance_point(params: dict[str, Any], clearance: float, margin: float, shape: str,
                     tol: float, options: RunOptions) -> dict[str, Any]:
    model = load(params, [f"contact.flange_clearance={clearance!r}"])
    lo, hi, lin = linear_speed_range(model, None, None)
    cap = TABLE_FRACTION * table_half_width(model)
    pert = Perturbation(min(clearance + margin, cap), shape=shape)
    res = bisection(model, lo, hi, pert, tol=tol, options=options,
                    executor=SerialExecutor(), points_per_round=1)
    return {"clearance_m": clearance, "clearance_mm": clearance * 1e3,
            "linear_critical_speed_ms": lin,
            "nonlinear_critical_speed_ms": res.critical_speed_ms,
            "nonlinear_critical_speed_kmh": res.critical_speed_kmh,
            "tolerance_ms": res.tolerance_ms,
            "bracket_ms": None if res.bracket_ms is None else list(res.bracket_ms),
            "ratio": (res.critical_speed_ms / lin) if (lin and res.critical_speed_ms) else None,
            "frequency_hz": res.frequency_hz, "amplitude_m": res.amplitude_m,
            "perturbation_m": pert.amplitude, "shape": shape, "n_runs": len(res.runs),
            "converged": res.converged, "message": res.message}


def clearance_sweep(model: VehicleModel, clearances: np.ndarray, *,
                    margin: float = PERTURBATION_MARGIN,
                    shape: str = "mode", tol: float = 0.25, options: RunOptions | None = None,
                    executor: Executor | None = None, progress=None) -> ClearanceSweep:
    """Linear and nonlinear (bisection) critical speeds [m/s] vs flange clearance [m].

    Parameters
    ----------
    model : VehicleModel
        A model with conical wheels (its flange clearance is replaced).
    clearances : array_like
        Flange clearances [m], > 0.
    margin : float
        The perturbation is ``clearance + margin`` [m] (capped at 80 % of the table); a
        negative margin starts inside the clearance.
    shape : str
        ``"mode"`` or ``"uniform"``.
    tol : float
        Speed tolerance of each bisection [m/s].
    """
    if model.params["contact"]["profile"] != "conical":
        raise ValueError("clearance_sweep: the model must have conical wheels "
                         "(contact.profile = conical)")
    values = np.asarray(clearances, dtype=float).ravel()
    if values.size == 0:
        raise ValueError("clearances: empty")
    limits.check_count("clearances", values.size, limits.MAX_CLEARANCES, "clearances",
                       " (one bisection each)")
    for c in values:
        positive("clearance", c)
    margin = finite("margin", margin)
    if values.min() + margin <= 0.0:
        raise ValueError(f"margin: the start clearance + margin must be > 0, got "
                         f"{values.min() + margin:.6g} m")
    opts = options or RunOptions()
    ex = executor or default_executor()
    futures = [ex.submit(_clearance_point, model.params, float(c), margin, shape, tol, opts)
               for c in values]
    rows = []
    for f in futures:
        rows.append(f.result())
        if progress is not None:
            progress(rows[-1], len(rows), len(values))
    settings = {"margin_m": margin, "shape": shape, "tol_ms": tol, "run": opts.to_dict(),
                "search": "bisection", "workers": n_workers(ex)}
    return ClearanceSweep(model.name, tuple(rows), settings)
