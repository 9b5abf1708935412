"""The quasilinear method: the critical-speed result, at one amplitude or automatic.

:class:`QuasilinearCriticalSpeed` is what
:func:`~railstab.analysis.quasilinear.critical.quasilinear_critical_speed` returns and what a
branch (:mod:`railstab.analysis.quasilinear.branch`) holds at each amplitude;
:func:`point_result` makes one of a point solved on the stability boundary (its status from
:func:`point_status`; a branch without a critical speed in range gets :func:`branch_status` and
:func:`no_fold_message`) and :func:`settings_of` the settings every quasilinear result records.

References
----------
Alonso, A., Giménez, J. G. (seed paper): the quasilinear method, the rule A = flange clearance.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ...vehicle.model import VehicleModel
from ..criterion import HUNTING_AMPLITUDE
from ..results import CriticalSpeedResult
from ..status import PointStatus, Status
from .balance import Balance
from .point import QuasilinearPoint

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
