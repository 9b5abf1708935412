"""The one critical-speed result type of the three methods.

Every critical-speed search of railstab — linear (:class:`~railstab.analysis.linear.critical.
CriticalSpeed`), nonlinear (:class:`~railstab.analysis.nonlinear.search.NonlinearCriticalSpeed`),
quasilinear at an amplitude or at the fold of its branch (:class:`~railstab.analysis.
quasilinear.critical.QuasilinearCriticalSpeed`) and the fold refined by short runs
(:class:`~railstab.analysis.quasilinear.refine.RefinedFold`) — returns a subclass of
:class:`CriticalSpeedResult`: the same common fields, and one ``to_dict()`` shape with SI
suffixes on every quantity (``_ms``, ``_hz``, ``_m``), the common keys first, then the method's
own. Its ``status`` (:class:`~railstab.analysis.status.Status`) says how the search ended,
in the same words for every method; ``converged`` is derived from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..records import finite_or_none
from ..units import KMH
from .status import Status, status_of


@dataclass(frozen=True, kw_only=True)
class CriticalSpeedResult:
    """A critical speed, which one it is, and how it was found.

    Attributes
    ----------
    method : str
        ``linear``, ``nonlinear``, ``quasilinear`` or ``refined_fold``.
    definition : str
        One sentence: which critical speed this is (the definition the method uses).
    critical_speed_ms : float or None
        [m/s]; None when none was found in the range searched (``status`` says why).
    frequency_hz : float or None
        Hunting frequency at the critical speed [Hz] (None without a critical speed).
    mode : Mode, dict or None
        The hunting mode at the critical speed (a :class:`~railstab.analysis.linear.modes.Mode`
        or its dict), None if there is none.
    status : Status
        How the search ended: ``found``, ``stable_in_range``, ``unstable_at_v_min`` or
        ``not_converged`` (:class:`~railstab.analysis.status.Status`; a plain string is
        accepted and checked). Branch on this, never on ``message``.
    message : str
        What happened, in words (for people; its text may change).
    settings : dict
        Every setting the result depends on (JSON-ready).
    """

    method: str
    definition: str
    critical_speed_ms: float | None
    frequency_hz: float | None = None
    mode: Any = None
    status: Status
    message: str
    settings: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", status_of(self.status))

    @property
    def converged(self) -> bool:
        """Whether the search reached a verdict for its range (``status`` ``found`` or
        ``stable_in_range``; kept for compatibility, derived from ``status``)."""
        return self.status.converged

    @property
    def critical_speed_kmh(self) -> float | None:
        """The critical speed [km/h] (None when there is none)."""
        v = self.critical_speed_ms
        return None if v is None else v * KMH

    def extras(self) -> dict[str, Any]:
        """The method's own keys of :meth:`to_dict` (after the common ones)."""
        return {}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: ``method``, ``definition``, ``critical_speed_ms``,
        ``critical_speed_kmh``, ``frequency_hz``, ``mode``, ``status``, ``converged``,
        ``message``, ``settings``, then :meth:`extras` (NaN -> None)."""
        mode = self.mode.to_dict() if hasattr(self.mode, "to_dict") else self.mode
        return {"method": self.method, "definition": self.definition,
                "critical_speed_ms": finite_or_none(self.critical_speed_ms),
                "critical_speed_kmh": finite_or_none(self.critical_speed_kmh),
                "frequency_hz": finite_or_none(self.frequency_hz), "mode": mode,
                "status": self.status.value, "converged": bool(self.converged),
                "message": self.message, "settings": self.settings, **self.extras()}


def error_pct(value: float | None, reference: float | None) -> float | None:
    """Relative error ``100 (value - reference) / reference`` [%], None when either is None."""
    if value is None or reference is None:
        return None
    return 100.0 * (value - reference) / reference


def kmh_or_none(speed: float | None) -> float | None:
    """A speed [m/s] in km/h, None for None."""
    return None if speed is None else speed * KMH
