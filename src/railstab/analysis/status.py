"""The machine-readable outcome of every critical-speed search and of every quasilinear point.

Callers branch on these values, never on the text of a result's ``message`` (which is for
people, and may change). The three methods — linear, nonlinear, quasilinear — name the same
situation by the same :class:`Status`: a model that does not become unstable below ``v_max``
is ``stable_in_range`` whichever method found it out. Each value is documented with what each
method can end in in docs/results.md.
"""

from __future__ import annotations

from enum import StrEnum


class Status(StrEnum):
    """How a critical-speed search ended (``CriticalSpeedResult.status``).

    - ``found``: the critical speed lies in [v_min, v_max] and was located to the tolerance;
    - ``stable_in_range``: no instability up to ``v_max`` (no critical speed in the range);
    - ``unstable_at_v_min``: already unstable at ``v_min`` (the critical speed lies lower);
    - ``not_converged``: the search or its iterations did not converge; ``critical_speed_ms``
      may still hold the best estimate (a bisection stopped by its round limit).
    """

    FOUND = "found"
    STABLE_IN_RANGE = "stable_in_range"
    UNSTABLE_AT_V_MIN = "unstable_at_v_min"
    NOT_CONVERGED = "not_converged"

    @property
    def converged(self) -> bool:
        """Whether the search reached a verdict for its range: ``found`` or
        ``stable_in_range`` (an instability at ``v_min`` asks for a lower ``v_min``)."""
        return self in (Status.FOUND, Status.STABLE_IN_RANGE)


class PointStatus(StrEnum):
    """How the iteration of one quasilinear point ended (``QuasilinearPoint.status``).

    - ``converged``: the fixed point was reached (residual below the tolerance, or on the
      stability boundary the speed and frequency settled);
    - ``out_of_range``: on the boundary, the speed left the range searched (the cycle of this
      amplitude lies far outside [v_min, v_max]; ``speed`` says on which side);
    - ``above_ceiling``: on the boundary, stopped by the fold search's speed ceiling (the cycle
      lies above speeds the search still needs);
    - ``failed``: the predicted cycle could not be evaluated (it leaves the contact table) or
      the hunting mode of the equivalent model was lost;
    - ``not_converged``: the iteration limit was reached.
    """

    CONVERGED = "converged"
    OUT_OF_RANGE = "out_of_range"
    ABOVE_CEILING = "above_ceiling"
    FAILED = "failed"
    NOT_CONVERGED = "not_converged"

    @property
    def converged(self) -> bool:
        """Whether the fixed point was reached."""
        return self is PointStatus.CONVERGED


#: the status of a study's point whose evaluation raised (beside the values of Status)
ERROR = "error"
#: every status of a study's point (:mod:`railstab.studies.points`)
STUDY_STATUSES = (*(s.value for s in Status), ERROR)


def status_of(value: Status | str, field: str = "status") -> Status:
    """``value`` as a :class:`Status`, or ``ValueError`` naming ``field`` and the value."""
    try:
        return Status(value)
    except ValueError:
        raise ValueError(f"{field}: must be one of {', '.join(s.value for s in Status)}; got "
                         f"{value!r}") from None
