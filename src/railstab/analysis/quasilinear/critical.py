"""The quasilinear method, part 2: the critical speed — automatic, or at one amplitude.

- Automatic (``quasilinear_critical_speed(model)``, the default everywhere): the lowest speed of
  the quasilinear branch of limit cycles over the amplitudes from the hunting threshold
  (:data:`~railstab.analysis.criterion.HUNTING_AMPLITUDE`: the one amplitude below which every
  method calls the motion decayed) to beyond flange contact
  (:func:`~railstab.analysis.quasilinear.fold.amplitude_range`): the fold of the branch where it
  is subcritical (cycles born unstable at the Hopf point turn back to lower speeds), the speed at
  the threshold where it is supercritical (cycles born small grow with the speed). This is the
  quasilinear estimate of the nonlinear critical speed, found without time integration
  (:func:`~railstab.analysis.quasilinear.fold.fold_search`). The seed paper's rule, the critical
  speed at A = the flange clearance (of conical wheels; of real profiles, the lateral
  displacement of flange contact), is reported beside it.
- At an amplitude A (``quasilinear_critical_speed(model, A)``): the speed at which the
  quasilinear cycle of reference-wheelset amplitude A neither grows nor decays
  (:func:`~railstab.analysis.quasilinear.point.solve_amplitude`: the speed is an unknown of the
  iteration itself).

References
----------
Alonso, A., Giménez, J. G. (seed paper): the quasilinear method, the rule A = flange clearance.
Seydel, R. (2010). *Practical bifurcation and stability analysis*, 3rd ed., Springer, ch. 7
(sub- and supercritical Hopf points, folds of branches of periodic orbits).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..._checks import positive
from ...vehicle.model import VehicleModel
from ..criterion import HUNTING_AMPLITUDE
from ..linear.critical import V_MAX, V_MIN
from ..results import CriticalSpeedResult
from ..status import PointStatus, Status
from .balance import DEFAULT_HARMONICS, Balance
from .iteration import DEFAULT_MAX_ITER, DEFAULT_TOL
from .point import (
    QuasilinearPoint,
    checked_amplitude,
    reference_index,
    solve_amplitude,
    taylor_start,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: the definition of the quasilinear critical speed at one amplitude
DEFINITION = ("speed at which the quasilinear cycle of amplitude amplitude_m (the reference "
              "wheelset's lateral amplitude) neither grows nor decays: the harmonic balance of "
              "the model with every nonlinear element replaced by its exact first-harmonic "
              "equivalent on that cycle")
#: the definition of the automatic quasilinear critical speed
FOLD_DEFINITION = ("lowest speed of the quasilinear branch of limit cycles over the amplitudes "
                   "from the hunting threshold to beyond flange contact: its fold (subcritical "
                   "branch) or its speed at the hunting threshold (supercritical branch); the "
                   "quasilinear estimate of the nonlinear critical speed")


@dataclass(frozen=True, kw_only=True)
class QuasilinearCriticalSpeed(CriticalSpeedResult):
    """A quasilinear critical speed (a :class:`~railstab.analysis.results.CriticalSpeedResult`;
    ``mode`` is the converged hunting mode there).

    Attributes (beyond the common ones)
    ----------------------------------
    amplitude_m : float or None
        Reference wheelset lateral amplitude A [m] of the cycle at the critical speed (the fold
        amplitude of the automatic result).
    point : QuasilinearPoint or None
        The converged point at the critical speed (the last point tried when none was found),
        with its coefficients, waveform and convergence history.
    evaluations : int
        Quasilinear points solved.
    branch_kind : str or None
        Automatic result: ``subcritical`` (a fold) or ``supercritical`` (the branch rises from
        the Hopf point; the critical speed is that at the hunting threshold).
    seed_rule : QuasilinearCriticalSpeed or None
        Automatic result: the seed paper's rule, the critical speed at A = the flange clearance.
    branch : QuasilinearBranch or None
        Automatic result: every point of the branch solved, sorted by amplitude.
    """

    method: str = "quasilinear"
    definition: str = DEFINITION
    amplitude_m: float | None = None
    point: QuasilinearPoint | None = None
    evaluations: int = 0
    branch_kind: str | None = None
    seed_rule: QuasilinearCriticalSpeed | None = None
    branch: Any = field(default=None, repr=False)

    def extras(self) -> dict[str, Any]:
        p = self.point
        out = {"amplitude_m": self.amplitude_m,
               "iterations": None if p is None else p.iterations,
               "third_harmonic_ratio": None if p is None else p.harmonic_ratio(3),
               "equivalent_coefficients": None if p is None else p.coefficients,
               "history": None if p is None else list(p.history),
               "evaluations": self.evaluations}
        if self.branch_kind is not None or self.seed_rule is not None:
            rule = self.seed_rule
            out["branch_kind"] = self.branch_kind
            out["seed_rule"] = None if rule is None else {
                "definition": "critical speed at A = the flange clearance (Alonso & Giménez)",
                "amplitude_m": rule.amplitude_m, "critical_speed_ms": rule.critical_speed_ms,
                "critical_speed_kmh": rule.critical_speed_kmh, "status": rule.status.value,
                "converged": rule.converged,
                "message": rule.message}
            out["branch"] = None if self.branch is None else self.branch.rows()
        return out

    def plot(self, title: str = "", linear_speed_ms: float | None = None) -> Figure:
        """The automatic result's branch of limit cycles, amplitude [mm] vs speed [km/h], with
        its fold (:func:`railstab.plots.quasilinear.plot_branch`); a result at one amplitude
        (no branch): the convergence history of its point
        (:func:`railstab.plots.quasilinear.plot_convergence`).

        Parameters
        ----------
        title : str
            Figure title.
        linear_speed_ms : float, optional
            The linear critical speed [m/s], drawn on the branch as the Hopf point.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            Neither a branch nor a point to draw.
        """
        if self.branch is not None:
            return self.branch.plot(title=title, linear_speed_ms=linear_speed_ms)
        if self.point is None:
            raise ValueError("point: None (this result has neither a branch nor a point "
                             "to plot)")
        return self.point.plot(title=title)


def settings_of(model: VehicleModel, balance: Balance, v_min: float, v_max: float, tol: float,
                max_iter: int, reference: str | None) -> dict[str, Any]:
    """The settings every quasilinear result records."""
    return {"v_min_ms": v_min, "v_max_ms": v_max, "tol": tol, "max_iter": max_iter,
            "harmonics": list(balance.harmonics), "points_per_cycle": balance.points,
            "reference_wheelset": reference or "largest", "creep_law": model.contact.law,
            "hunting_amplitude_m": HUNTING_AMPLITUDE}


def point_status(point: QuasilinearPoint, bounds: tuple[float, float]) -> Status:
    """The critical-speed status of one point solved on the stability boundary, from its
    :class:`~railstab.analysis.status.PointStatus` and speed [m/s] against ``bounds``
    (v_min, v_max): a cycle placed above ``v_max`` (converged there, or its iteration left the
    range or passed the search's ceiling above it) is ``stable_in_range``; one placed below
    ``v_min`` is ``unstable_at_v_min``; a converged one in range ``found``; else
    ``not_converged``."""
    lo, hi = bounds
    placed = point.status in (PointStatus.CONVERGED, PointStatus.OUT_OF_RANGE)
    if (placed or point.status is PointStatus.ABOVE_CEILING) and point.speed > hi:
        return Status.STABLE_IN_RANGE
    if placed and point.speed < lo:
        return Status.UNSTABLE_AT_V_MIN
    return Status.FOUND if point.converged else Status.NOT_CONVERGED


def branch_status(results: tuple[QuasilinearCriticalSpeed, ...] | list) -> Status:
    """The status of a branch without a critical speed in range, from its points' results:
    ``unstable_at_v_min`` when a cycle lies below v_min, ``stable_in_range`` when every point
    lies above v_max, else ``not_converged`` (a point that failed may hide the fold)."""
    statuses = [r.status for r in results]
    if Status.UNSTABLE_AT_V_MIN in statuses:
        return Status.UNSTABLE_AT_V_MIN
    if statuses and all(s is Status.STABLE_IN_RANGE for s in statuses):
        return Status.STABLE_IN_RANGE
    return Status.NOT_CONVERGED


def point_result(point: QuasilinearPoint, bounds: tuple[float, float], settings: dict[str, Any],
                 evaluations: int, definition: str = DEFINITION) -> QuasilinearCriticalSpeed:
    """The critical-speed result of one point solved on the stability boundary (its status
    from :func:`point_status`)."""
    lo, hi = bounds
    status = point_status(point, bounds)
    inside = status is Status.FOUND
    if inside:
        message = "zero damping located (the cycle of this amplitude exists here)"
    elif status in (Status.STABLE_IN_RANGE, Status.UNSTABLE_AT_V_MIN):
        side = "above v_max" if status is Status.STABLE_IN_RANGE else "below v_min"
        where = (f"lies {side} ({point.speed:.4g} m/s)" if point.converged else
                 f"left the range {side} ({point.status.value} at {point.speed:.4g} m/s)")
        message = (f"the cycle of this amplitude {where}: no critical speed in "
                   f"[{lo:.4g}, {hi:.4g}] m/s")
    else:
        message = f"the iteration did not converge: {point.message}"
    return QuasilinearCriticalSpeed(
        definition=definition, critical_speed_ms=point.speed if inside else None,
        frequency_hz=point.mode.frequency_hz if inside else None,
        mode=point.mode if inside else None, status=status, message=message,
        settings=settings, amplitude_m=point.amplitude, point=point, evaluations=evaluations)


def no_fold_message(status: Status, bounds: tuple[float, float], fallback: str) -> str:
    """The message of a branch without a critical speed in range (``fallback`` when its
    status is ``not_converged``)."""
    if status is Status.STABLE_IN_RANGE:
        return (f"stable up to v_max = {bounds[1]:.4g} m/s: every cycle of the branch lies "
                "above it")
    if status is Status.UNSTABLE_AT_V_MIN:
        return (f"already unstable at v_min = {bounds[0]:.4g} m/s: a cycle of the branch lies "
                "below it")
    return fallback


def quasilinear_critical_speed(model: VehicleModel, amplitude: float | None = None, *,
                               v_min: float = V_MIN, v_max: float = V_MAX,
                               tol: float = DEFAULT_TOL, reference: str | None = None,
                               max_iter: int = DEFAULT_MAX_ITER,
                               harmonics: tuple[int, ...] = DEFAULT_HARMONICS,
                               start: QuasilinearPoint | None = None,
                               amplitudes: tuple[float, float] | None = None,
                               progress: Callable[[int, int], None] | None = None
                               ) -> QuasilinearCriticalSpeed:
    """The quasilinear critical speed [m/s]: automatic (the fold of the branch), or at
    ``amplitude`` [m] (see the module docstring).

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    amplitude : float, optional
        Lateral amplitude A [m] of the reference wheelset; None (default): automatic.
    v_min, v_max : float
        Speed range [m/s]: a critical speed outside it is reported as none.
    tol : float
        Residual of the iteration's fixed point [-].
    reference : str, optional
        The wheelset whose amplitude is A; default the one with the largest lateral amplitude.
    max_iter : int
        Iteration limit per point.
    harmonics : tuple of int
        Orders of the cycle's motion: (1,) the plain first-harmonic method; default (1, 3, 5).
    start : QuasilinearPoint, optional
        A converged point to start from (warm start; at an amplitude only).
    amplitudes : (float, float), optional
        The automatic search's amplitude range [m] (default
        :func:`~railstab.analysis.quasilinear.fold.amplitude_range`).
    progress : callable, optional
        ``progress(done, planned)`` after each point of the automatic search.

    Returns
    -------
    QuasilinearCriticalSpeed
        ``critical_speed_ms`` None when no cycle was found in [v_min, v_max]; ``status``
        says why (``stable_in_range``: every cycle lies above v_max; ``unstable_at_v_min``: a
        cycle lies below v_min; ``not_converged``: an iteration did not converge).
    """
    from ...vehicle.load import as_model
    from .fold import amplitude_range, fold_search

    model = as_model(model)
    lo, hi = positive("v_min", v_min), positive("v_max", v_max)
    if hi <= lo:
        raise ValueError(f"v_max must exceed v_min, got {hi!r} <= {lo!r}")
    positive("tol", tol)
    ref = reference_index(model, reference)
    balance = Balance(model, harmonics)
    settings = settings_of(model, balance, lo, hi, tol, max_iter, reference)
    if amplitude is not None:
        amp = checked_amplitude(model, amplitude)
        if start is not None and start.state is not None:
            state = start.state
        else:
            state, _ = taylor_start(model, balance, lo, hi)
        point = solve_amplitude(model, balance, amp, state, reference=ref, tol=tol,
                                max_iter=max_iter, speed_bounds=(lo, hi))
        return point_result(point, (lo, hi), settings, 1)
    a_min, a_max, clearance = amplitude_range(model)
    if amplitudes is not None:
        a_min, a_max = (positive("amplitudes", a) for a in amplitudes)
        if a_max <= a_min:
            raise ValueError(f"amplitudes: the range must increase, got {amplitudes!r}")
    state, lin = taylor_start(model, balance, lo, hi)
    search = fold_search(model, balance, state, a_min, a_max, bounds=(lo, hi), reference=ref,
                         tol=tol, max_iter=max_iter, clearance=clearance, progress=progress)
    settings |= {"amplitude_range_m": [a_min, a_max], "flange_clearance_m": clearance,
                 "linear_critical_speed_ms": lin.critical_speed_ms}
    from .branch import branch_of_points

    branch = branch_of_points(model, search.sorted(), (lo, hi), settings)
    rule = None
    if clearance is not None and a_min < clearance:
        same = [p for p in (*search.points, *search.above)
                if abs(p.amplitude - clearance) <= 1e-9 * clearance]
        near = min((p for p in search.points if p.converged and p.state is not None),
                   key=lambda p: abs(p.amplitude - clearance), default=None)
        if same and not same[-1].converged:
            # the node at the clearance did not converge, or lies above the search's speed
            # ceiling (1.5 times the lowest speed found): say so
            rule_point = same[-1]
        else:  # polish the node at the clearance (a step or two), or solve from the nearest
            rule_point = solve_amplitude(model, balance, clearance,
                                         near.state if near is not None else state,
                                         reference=ref, tol=tol, max_iter=max_iter,
                                         speed_bounds=(lo, hi))
        rule = point_result(rule_point, (lo, hi), settings, 1)
    n = len(search.points) + search.skipped + (rule is not None)
    if search.fold is None or any(r.status is Status.UNSTABLE_AT_V_MIN for r in branch.results):
        # no point in range, or a cycle below v_min: the branch's lowest speed lies outside
        status = branch_status(branch.results)
        return QuasilinearCriticalSpeed(
            definition=FOLD_DEFINITION, critical_speed_ms=None, status=status,
            message=no_fold_message(status, (lo, hi), search.message), settings=settings,
            evaluations=n, seed_rule=rule, branch=branch)
    base = point_result(search.fold, (lo, hi), settings, n, FOLD_DEFINITION)
    return QuasilinearCriticalSpeed(
        definition=FOLD_DEFINITION, critical_speed_ms=base.critical_speed_ms,
        frequency_hz=base.frequency_hz, mode=base.mode, status=base.status,
        message=search.message if base.converged else base.message, settings=settings,
        amplitude_m=search.fold.amplitude, point=search.fold, evaluations=n,
        branch_kind=search.kind, seed_rule=rule, branch=branch)
