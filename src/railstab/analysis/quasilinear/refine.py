"""The quasilinear method, part 4: the fold refined by short runs on the predicted cycles.

``refine_fold`` removes the guesswork about initial conditions that the plain method shares
with a bisection of time integrations: it bisects on the speed near the quasilinear fold with
short nonlinear runs, each started on the cycle that the quasilinear method predicts at that
speed (the converged mode, scaled to the stable branch's amplitude; :func:`cycle_state`). It is
cheap because the bracket is narrow and the runs start on (or next to) the cycle. The runs
are judged by the one hunting criterion of every method
(:class:`railstab.analysis.criterion.HuntingCriterion`).

References
----------
Alonso, A., Giménez, J. G. (seed paper): quasilinear method, bifurcation diagram.
Seydel, R. (2010). *Practical bifurcation and stability analysis*, 3rd ed., Springer, ch. 7
(stability along a branch of periodic orbits, folds).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...numerics.roots import bisect_bracket
from ...vehicle.elements.base import Cycle
from ...vehicle.model import VehicleModel
from ..criterion import HuntingCriterion
from ..nonlinear.search import NonlinearCriticalSpeed
from ..nonlinear.simulation import simulate
from ..results import CriticalSpeedResult
from ..status import Status
from .branch import QuasilinearBranch
from .point import QuasilinearPoint

#: the definition of the refined fold
DEFINITION = ("lowest speed of sustained hunting near the quasilinear fold: bisection on short "
              "time integrations started on the cycles the quasilinear method predicts")
#: half width of the first bracket around the fold, relative to the fold speed (widened once
#: to twice that when the fold lies outside)
REFINE_BRACKET = 0.1
#: relative speed tolerance of the refinement (bracket width / upper end)
REFINE_TOLERANCE = 0.005
#: length of each run, in periods of the predicted cycle (the last half is classified: 20
#: cycles, the criterion's n_cycles)
REFINE_CYCLES = 40.0
#: lowest frequency [Hz] taken for a run's length (a mode that barely oscillates)
MIN_RUN_FREQUENCY_HZ = 0.5


@dataclass(frozen=True, kw_only=True)
class RefinedFold(CriticalSpeedResult):
    """The fold refined by short time integrations started on the predicted cycles (a
    :class:`~railstab.analysis.results.CriticalSpeedResult`: ``critical_speed_ms`` is the
    refined speed, the middle of ``bracket_ms``; ``frequency_hz`` that of the lowest hunting
    run; ``mode`` the quasilinear mode at the fold).

    Attributes (beyond the common ones)
    ----------------------------------
    fold_speed_ms : float or None
        The quasilinear fold the refinement started from [m/s].
    tolerance_ms : float
        Half width of the final bracket [m/s].
    bracket_ms : tuple of float or None
        (highest speed decaying, lowest speed hunting) [m/s].
    runs : tuple of dict
        One record per run: speed, start amplitude, classification.
    """

    method: str = "refined_fold"
    definition: str = DEFINITION
    fold_speed_ms: float | None = None
    tolerance_ms: float = 0.0
    bracket_ms: tuple[float, float] | None = None
    runs: tuple[dict[str, Any], ...] = ()

    def extras(self) -> dict[str, Any]:
        return {"fold_speed_ms": self.fold_speed_ms, "tolerance_ms": self.tolerance_ms,
                "bracket_ms": None if self.bracket_ms is None else list(self.bracket_ms),
                "n_runs": len(self.runs), "runs": list(self.runs)}

    #: the short runs of the refinement, drawn as a nonlinear search's runs: each run's end
    #: amplitude [mm] vs its speed [km/h], the final bracket and the critical speed
    plot = NonlinearCriticalSpeed.plot


def cycle_state(model: VehicleModel, point: QuasilinearPoint, amplitude: float) -> np.ndarray:
    """State (q, q', z) on the predicted cycle at t = 0: the mode scaled to ``amplitude``, and
    the internal states of every element from its first harmonic over its cycle (a damper with
    series stiffness: z = u - F/k_s)."""
    n = model.n_dof
    ws_y = [w.i_y for w in model.wheelsets]
    shape = point.mode.shape / np.abs(point.mode.shape[ws_y]).max() * amplitude
    omega = abs(point.mode.eigenvalue.imag)
    x0 = np.zeros(model.n_states)
    x0[:n] = shape.real
    x0[n:2 * n] = (1j * omega * shape).real
    for el, k in zip(model.elements, model.state_offsets, strict=True):
        if el.n_states:
            face = el.first_harmonic(Cycle.harmonic(el.coordinates @ shape, omega, point.speed))
            x0[k:k + el.n_states] = face.state_harmonics.real  # z at the phase θ = 0
    return x0


def refine_fold(model: VehicleModel, branch: QuasilinearBranch, *,
                bracket: float = REFINE_BRACKET, tolerance: float = REFINE_TOLERANCE,
                cycles: float = REFINE_CYCLES, criterion: HuntingCriterion | None = None
                ) -> RefinedFold:
    """Bisect the nonlinear critical speed near the quasilinear fold with short runs.

    Each run at speed V starts on the quasilinear cycle at V (the converged mode nearest in
    amplitude to the stable branch at V, scaled to that amplitude) and lasts ``cycles``
    periods; it hunts if ``criterion`` (default ``HuntingCriterion()``, that of every method)
    finds the cycle sustained or growing. The bracket is the fold speed ± ``bracket``
    (relative, widened once if needed); ``tolerance`` is relative.

    Returns
    -------
    RefinedFold
        ``critical_speed_ms`` None (status ``not_converged``) when the branch has no fold or the
        widened bracket does not hold the change from decaying to hunting.
    """
    crit = criterion or HuntingCriterion()
    fold = branch.fold_speed_ms
    settings = {"relative_bracket": bracket, "relative_tolerance": tolerance,
                "run_cycles": cycles, "criterion": crit.to_dict(),
                "amplitudes_m": [float(a) for a in branch.amplitudes]}
    if fold is None:
        return RefinedFold(critical_speed_ms=None, status=Status.NOT_CONVERGED,
                           message="no fold on the quasilinear branch", settings=settings)
    i0 = branch.fold_index
    fold_point = branch.results[i0].point
    points = [r.point for r in branch.results]
    runs: list[dict[str, Any]] = []

    def hunts(v: float) -> bool:
        amp = branch.stable_amplitude_at(v) or branch.fold_amplitude_m
        k = int(np.nanargmin(np.abs(branch.amplitudes - amp)))
        point = points[k] if points[k] is not None else points[i0]
        freq = max(point.mode.frequency_hz, MIN_RUN_FREQUENCY_HZ)
        sim = simulate(model, v, cycles / freq, x0=cycle_state(model, point, amp),
                       criterion=crit)
        runs.append({"speed_ms": v, "start_amplitude_m": amp, "hunting": sim.hunting,
                     "classification": sim.classification.to_dict()})
        return sim.hunting

    def failed(message: str) -> RefinedFold:
        return RefinedFold(critical_speed_ms=None, status=Status.NOT_CONVERGED, message=message,
                           settings=settings, fold_speed_ms=fold, runs=tuple(runs))

    lo, hi = fold * (1.0 - bracket), fold * (1.0 + bracket)
    if hunts(lo):
        lo, hi = fold * (1.0 - 2 * bracket), lo
        if hunts(lo):
            return failed(f"still hunting at {lo:.4g} m/s: the fold lies lower")
    if not hunts(hi):
        lo, hi = hi, fold * (1.0 + 2 * bracket)
        if not hunts(hi):
            return failed(f"no hunting up to {hi:.4g} m/s from the predicted cycle")
    final = bisect_bracket(lambda vs: [hunts(v) for v in vs], lo, hi,
                           lambda a, b: b - a <= tolerance * b)
    lo, hi = final.false_end, final.true_end
    lowest = min((r for r in runs if r["hunting"]), key=lambda r: r["speed_ms"])
    return RefinedFold(critical_speed_ms=0.5 * (lo + hi),
                       frequency_hz=lowest["classification"]["frequency_hz"],
                       mode=None if fold_point is None else fold_point.mode,
                       status=Status.FOUND,
                       message="bisection on short runs started on the predicted cycles",
                       settings=settings, fold_speed_ms=fold, tolerance_ms=0.5 * (hi - lo),
                       bracket_ms=(lo, hi), runs=tuple(runs))
