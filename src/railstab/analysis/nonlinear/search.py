"""Nonlinear critical speed by time integration: bisection and ramp (SI, speeds in m/s).

- :func:`bisection`: the lowest speed at which a given perturbation leads to sustained
  hunting. Each round runs ``k`` interior points of the bracket at once on an executor (by
  default the shared process pool, ``k`` = its workers), shrinking it ``k + 1`` times per
  round; a run hunts when its end is a limit cycle or diverges. The default perturbation is
  the hunting mode's shape (:func:`railstab.analysis.nonlinear.runs.default_perturbation`);
  with ``shape="uniform"`` (equal wheelset offsets, at rest) the start may miss the basin of
  attraction of the cycle and overstate the speed.
- :func:`ramp`: continuation in time. Start hunting at a high speed, lower the speed in steps,
  each run continuing from the last hunting state; when the cycle dies, go back to the last
  hunting state and halve the step, until the step is within the tolerance. This follows the
  stable branch of limit cycles down to its fold: the nonlinear critical speed (the lowest
  speed of a sustained hunting cycle), independent of the perturbation once the cycle is
  reached.

Both return a :class:`NonlinearCriticalSpeed` whose bracket
(highest speed found decaying, lowest found hunting) has half-width ``tolerance_ms`` at most
the requested ``tol``; the runs are listed in it. Every run is judged by the one hunting
criterion (:class:`railstab.analysis.criterion.HuntingCriterion`, in ``RunOptions``).

The default search range comes from the linear critical speed V_lin (looked for up to
:data:`~railstab.analysis.linear.critical.V_MAX_REFERENCE`): from :data:`BRACKET_LOW` V_lin to
:data:`BRACKET_HIGH` V_lin (:func:`linear_speed_range`).

References
----------
Polach, O. (2006). On non-linear methods of bogie stability assessment using computer
simulations. *Proc. IMechE Part F* 220, 13-27 (ramp and bisection on perturbed runs).
True, H. (1999). On the theory of nonlinear dynamics and its applications in vehicle systems
dynamics. *Veh. Syst. Dyn.* 31, 393-421 (the fold of the limit-cycle branch; basins).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..._checks import positive
from ...numerics.executors import n_workers
from ...numerics.roots import bisect_bracket
from ...vehicle.model import VehicleModel
from ..linear.critical import V_MAX_REFERENCE, critical_speed
from ..results import CriticalSpeedResult
from ..status import Status
from .runs import (
    RunOptions,
    check_start,
    default_executor,
    default_perturbation,
    run_many,
    run_point,
)
from .simulation import Perturbation, check_history, hunting_mode

if TYPE_CHECKING:
    from matplotlib.figure import Figure

Progress = Callable[[dict[str, Any], int, int], None]

#: default search range of the nonlinear critical speed, as multiples of the linear critical
#: speed V_lin: the nonlinear critical speed (the fold of the limit-cycle branch) lies below
#: V_lin for a subcritical Hopf point, by up to 40 % on the built-in models at large flange
#: clearances (bogie6 at 20 mm: 136.5 vs 224.8 km/h), and at V_lin for a supercritical one;
#: 0.25 V_lin leaves a margin below, 1.25 V_lin a start that hunts above it
BRACKET_LOW, BRACKET_HIGH = 0.25, 1.25
#: search range [m/s] without a linear critical speed (stable up to V_MAX_REFERENCE)
FALLBACK_RANGE_MS = (10.0, 150.0)
#: first speed step of the ramp, relative to its start speed
RAMP_FIRST_STEP = 0.04
#: definitions of the two searches (every result states its own)
DEFINITIONS = {
    "bisection": "lowest speed at which the stated perturbation leads to sustained hunting "
                 "(bisection on time integrations)",
    "ramp": "speed at which hunting stops when the speed is lowered in steps from hunting "
            "(continuation in time down the stable branch of limit cycles to its fold)",
}


@dataclass(frozen=True, kw_only=True)
class NonlinearCriticalSpeed(CriticalSpeedResult):
    """Nonlinear critical speed with the runs that located it (a
    :class:`~railstab.analysis.results.CriticalSpeedResult`).

    ``critical_speed_ms`` is the middle of ``bracket_ms`` = (highest speed found decaying,
    lowest speed found hunting), so the true value lies within ``tolerance_ms`` of it
    (assuming the response is monotonic in between); None when no hunting was found.
    ``frequency_hz`` and ``amplitude_m`` are those of the lowest hunting run (the cycle's
    frequency and half peak-to-peak wheelset amplitude); ``mode`` is the hunting mode of the
    Taylor-linearised model at the critical speed, for reference (the runs start in its shape
    by default).

    Attributes (beyond the common ones)
    ----------------------------------
    search : str
        ``bisection`` or ``ramp``.
    amplitude_m : float or None
        Limit-cycle amplitude of the lowest hunting run [m].
    tolerance_ms : float
        Half width of the bracket [m/s].
    bracket_ms : tuple of float or None
        (highest speed decaying, lowest speed hunting) [m/s].
    runs : tuple of dict
        One record per run (:func:`~railstab.analysis.nonlinear.runs.run_point`).
    """

    method: str = "nonlinear"
    definition: str = DEFINITIONS["bisection"]
    search: str = "bisection"
    amplitude_m: float | None = None
    tolerance_ms: float = 0.0
    bracket_ms: tuple[float, float] | None = None
    runs: tuple[dict[str, Any], ...] = ()

    def extras(self) -> dict[str, Any]:
        return {"search": self.search, "amplitude_m": self.amplitude_m,
                "tolerance_ms": self.tolerance_ms,
                "bracket_ms": None if self.bracket_ms is None else list(self.bracket_ms),
                "linear_critical_speed_ms": self.settings.get("linear_critical_speed_ms"),
                "n_runs": len(self.runs), "runs": list(self.runs)}

    def plot(self, title: str = "", ax=None) -> Figure:
        """The runs of the search: each run's end amplitude [mm] vs its speed [km/h], hunting
        or decaying, the final bracket and the critical speed
        (:func:`railstab.plots.nonlinear.plot_search`).

        Parameters
        ----------
        title : str
            Figure title.
        ax : matplotlib.axes.Axes, optional
            Draw on this axes (default: a new figure).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.nonlinear import plot_search

        return plot_search(self, title=title, ax=ax)


def _result(search: str, model: VehicleModel, speed: float | None, best: dict[str, Any] | None,
            status: Status, message: str, tolerance: float, runs: list[dict[str, Any]],
            settings: dict[str, Any], bracket: tuple[float, float] | None = None
            ) -> NonlinearCriticalSpeed:
    mode = None
    if speed is not None:
        try:
            mode = hunting_mode(model, speed)
        except ValueError:  # no oscillatory mode at that speed
            mode = None
    return NonlinearCriticalSpeed(
        definition=DEFINITIONS[search], search=search, critical_speed_ms=speed,
        frequency_hz=None if best is None else best["frequency_hz"], mode=mode,
        status=status, message=message, settings=settings,
        amplitude_m=None if best is None else best["amplitude_m"], tolerance_ms=tolerance,
        bracket_ms=bracket, runs=tuple(runs))


def linear_speed_range(model: VehicleModel, v_min: float | None, v_max: float | None,
                       curve=None) -> tuple[float, float, float | None]:
    """Search range [m/s] and the linear critical speed V_lin [m/s] (or None).

    Defaults: ``v_min = BRACKET_LOW V_lin`` (or ``BRACKET_LOW v_max`` when a given ``v_max``
    lies below that), ``v_max = BRACKET_HIGH V_lin``; without a linear critical speed up to
    ``V_MAX_REFERENCE``, :data:`FALLBACK_RANGE_MS`. V_lin is computed only when a default is
    needed.
    """
    lin = None
    if v_min is None or v_max is None:
        lin = critical_speed(model, v_max=V_MAX_REFERENCE).critical_speed_ms
    hi = positive("v_max", v_max) if v_max is not None else (
        BRACKET_HIGH * lin if lin else FALLBACK_RANGE_MS[1])
    if v_min is not None:
        lo = positive("v_min", v_min)
    else:
        lo = BRACKET_LOW * lin if lin else FALLBACK_RANGE_MS[0]
        if lo >= hi:  # a given v_max below the default v_min
            lo = BRACKET_LOW * hi
    if hi <= lo:
        raise ValueError(f"v_max must exceed v_min, got {hi:.6g} <= {lo:.6g} m/s")
    return lo, hi, lin


def _planned(lo: float, hi: float, tol: float, k: int) -> int:
    rounds = max(0, math.ceil(math.log(max((hi - lo) / (2.0 * tol), 1.0)) / math.log(k + 1)))
    return 2 + k * rounds


def bisection(model: VehicleModel, v_min: float | None = None, v_max: float | None = None,
              perturbation: Perturbation | None = None, *, tol: float = 0.25,
              options: RunOptions | None = None, executor: Executor | None = None,
              points_per_round: int | None = None, progress: Progress | None = None,
              max_rounds: int = 30) -> NonlinearCriticalSpeed:
    """Lowest speed [m/s] in [v_min, v_max] at which ``perturbation`` leads to sustained hunting.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    v_min, v_max : float, optional
        Speed range [m/s] (default from the linear critical speed, :func:`linear_speed_range`);
        the run at ``v_max`` must hunt and the one at ``v_min`` must not.
    perturbation : Perturbation, optional
        Start of every run (default :func:`default_perturbation`: mode-shaped).
    tol : float
        Speed tolerance [m/s]: the search stops when the bracket's half width is at most tol.
    options : RunOptions, optional
        Duration and classification of each run.
    executor : concurrent.futures.Executor, optional
        Where the runs go (default: the shared local process pool).
    points_per_round : int, optional
        Interior points run together per round (default: the executor's workers).
    progress : callable, optional
        ``progress(record, done, planned)`` after every run.
    max_rounds : int
        Safety limit on rounds.

    Returns
    -------
    NonlinearCriticalSpeed
        ``search="bisection"``; ``critical_speed_ms`` None when ``v_max`` does not hunt
        (status ``stable_in_range``, for this perturbation) or ``v_min`` already hunts
        (``unstable_at_v_min``: lower ``v_min``); ``not_converged`` (with the best estimate)
        when ``max_rounds`` ended before the tolerance.
    """
    lo, hi, lin = linear_speed_range(model, v_min, v_max,
                                     options.curve if options is not None else None)
    tol = positive("tol", tol)
    if tol >= 0.5 * (hi - lo):
        raise ValueError(f"tol must be below half the range ({0.5 * (hi - lo):.6g} m/s), "
                         f"got {tol:.6g}")
    pert = check_start(perturbation or default_perturbation(model))
    opts = options or RunOptions()
    check_history(model, opts.duration, opts.dt_out)
    ex = executor or default_executor()
    k = int(points_per_round or max(1, n_workers(ex)))
    if k < 1:
        raise ValueError(f"points_per_round must be >= 1, got {points_per_round!r}")
    planned = _planned(lo, hi, tol, k)
    runs: list[dict[str, Any]] = []

    def tick(record: dict[str, Any]) -> None:
        runs.append(record)
        if progress is not None:
            progress(record, len(runs), planned)

    settings = {"v_min_ms": lo, "v_max_ms": hi, "tol_ms": tol, "points_per_round": k,
                "perturbation": pert.to_dict(), "run": opts.to_dict(),
                "linear_critical_speed_ms": lin, "creep_law": model.contact.law,
                "flange_clearance_m": model.flange_clearance}
    (r_lo, _), (r_hi, _) = run_many(ex, model, [lo, hi], pert, opts, tick)
    if not r_hi["hunting"]:
        return _result("bisection", model, None, None, Status.STABLE_IN_RANGE,
                       f"no sustained hunting up to v_max = {hi:.4g} m/s from this "
                       f"perturbation", tol, runs, settings)
    if r_lo["hunting"]:
        return _result("bisection", model, None, None, Status.UNSTABLE_AT_V_MIN,
                       f"already hunting at v_min = {lo:.4g} m/s: lower v_min", tol, runs,
                       settings)
    best = r_hi

    def hunts(points: list[float]) -> list[bool]:
        nonlocal best
        results = [r for r, _ in run_many(ex, model, points, pert, opts, tick)]
        hunting = [r for r in results if r["hunting"]]
        if hunting:
            best = min(hunting, key=lambda r: r["speed_ms"])
        return [r["hunting"] for r in results]

    bracket = bisect_bracket(hunts, lo, hi, lambda a, b: 0.5 * (b - a) <= tol, points=k,
                             max_rounds=max_rounds)
    lo, hi, rounds, monotonic = bracket.false_end, bracket.true_end, bracket.rounds, \
        bracket.monotonic
    status = Status.FOUND if 0.5 * (hi - lo) <= tol else Status.NOT_CONVERGED
    message = (f"bisection in {rounds} rounds of {k} runs: decaying at {lo:.4g} m/s, "
               f"hunting at {hi:.4g} m/s")
    if not monotonic:
        message += " (non-monotonic: some run decayed above a hunting one; the lowest " \
                   "hunting speed is kept)"
    settings["monotonic"] = monotonic
    return _result("bisection", model, 0.5 * (lo + hi), best, status, message,
                   0.5 * (hi - lo), runs, settings, (lo, hi))


def ramp(model: VehicleModel, v_start: float | None = None, v_stop: float | None = None,
         perturbation: Perturbation | None = None, *, step: float | None = None,
         tol: float = 0.25, options: RunOptions | None = None,
         progress: Progress | None = None) -> NonlinearCriticalSpeed:
    """Speed [m/s] at which hunting stops when the speed is lowered in steps from hunting.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    v_start : float, optional
        First speed [m/s], where the perturbation must lead to hunting (default 1.25 times
        the linear critical speed).
    v_stop : float, optional
        Lowest speed tried [m/s] (default a quarter of the linear critical speed).
    perturbation : Perturbation, optional
        Start of the first run (default :func:`default_perturbation`).
    step : float, optional
        First speed step [m/s] (default 4 % of ``v_start``); halved after each run in which
        hunting stopped, the next run again continuing from the last hunting state.
    tol : float
        Speed tolerance [m/s]: stop when half the last step is at most tol.
    options : RunOptions, optional
        Duration (time at each speed) and classification of each run.
    progress : callable, optional
        ``progress(record, done, planned)`` after every run.

    Returns
    -------
    NonlinearCriticalSpeed
        ``search="ramp"``; None when the first run does not hunt (status
        ``stable_in_range``) or the cycle outlives ``v_stop`` (``unstable_at_v_min``).

    Notes
    -----
    Each run continues from the final state of the last hunting run: the speed changes in a
    jump between runs (a quasi-static ramp). The runs are sequential by nature.
    """
    lo, hi, lin = linear_speed_range(model, v_stop, v_start,
                                     options.curve if options is not None else None)
    tol = positive("tol", tol)
    dv = positive("step", step) if step is not None else RAMP_FIRST_STEP * hi
    if tol >= hi - lo:
        raise ValueError(f"tol must be below the range {hi - lo:.6g} m/s, got {tol:.6g}")
    pert = check_start(perturbation or default_perturbation(model))
    opts = options or RunOptions()
    check_history(model, opts.duration, opts.dt_out)
    runs: list[dict[str, Any]] = []
    planned = int((hi - lo) / dv) + 1 + max(0, math.ceil(math.log2(max(dv / (2 * tol), 1.0))))

    def run(v: float, state) -> tuple[dict[str, Any], Any]:
        record, final = run_point(model, v, pert, opts, state)
        runs.append(record)
        if progress is not None:
            progress(record, len(runs), max(planned, len(runs)))
        return record, final

    settings = {"v_start_ms": hi, "v_stop_ms": lo, "first_step_ms": dv, "tol_ms": tol,
                "perturbation": pert.to_dict(), "run": opts.to_dict(),
                "linear_critical_speed_ms": lin, "creep_law": model.contact.law,
                "flange_clearance_m": model.flange_clearance}
    first, state = run(hi, None)
    state = _continuation(first, state, settings)
    if not first["hunting"]:
        return _result("ramp", model, None, None, Status.STABLE_IN_RANGE,
                       f"no hunting at v_start = {hi:.4g} m/s from this perturbation", tol,
                       runs, settings)
    last = first
    v_dead = None
    while True:
        v = last["speed_ms"] - dv
        if v < lo:
            return _result("ramp", model, None, None, Status.UNSTABLE_AT_V_MIN,
                           f"still hunting at {last['speed_ms']:.4g} m/s, the next step is "
                           f"below v_stop = {lo:.4g} m/s", tol, runs, settings)
        record, final = run(v, state)
        if record["hunting"]:
            last, state = record, _continuation(record, final, settings)
            continue
        v_dead = v
        if 0.5 * dv <= tol:
            break
        dv *= 0.5
    bracket = (v_dead, last["speed_ms"])
    return _result("ramp", model, 0.5 * (bracket[0] + bracket[1]), last, Status.FOUND,
                   f"ramp down from {hi:.4g} m/s in {len(runs)} runs: last hunting at "
                   f"{bracket[1]:.4g} m/s, decayed at {bracket[0]:.4g} m/s",
                   0.5 * (bracket[1] - bracket[0]), runs, settings, bracket)


def _continuation(record: dict[str, Any], final, settings: dict[str, Any]):
    """The state the next run continues from: the final state, or None (restart from the
    perturbation) after a run that left the contact table."""
    if record["status"] == "OK":
        return final
    settings.setdefault("restarts_ms", []).append(record["speed_ms"])
    return None
