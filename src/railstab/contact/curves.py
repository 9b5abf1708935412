"""Force–creepage curves of one or several tangential laws (for tables, plots and the demo)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _checks
from .creep import creep_forces
from .hertz import STEEL_G, STEEL_NU
from .laws import LAW_IDS
from .results import CreepForces

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["CreepCurve", "creep_curve", "CURVE_DIRECTIONS"]

#: which input a curve sweeps: ξ [-], η [-] or φ [1/m]
CURVE_DIRECTIONS = ("longitudinal", "lateral", "spin")


@dataclass(frozen=True)
class CreepCurve:
    """Creep forces of several laws along a sweep of one creepage.

    Attributes
    ----------
    direction : str
        ``longitudinal`` (ξ swept), ``lateral`` (η swept) or ``spin`` (φ swept).
    creepage : numpy.ndarray
        The swept values: ξ or η [-], or φ [1/m].
    xi, eta, phi : float
        The fixed values of the other two inputs ([-], [-], [1/m]); the swept one is NaN.
    normal_load, a, b, mu, G, nu : float
        Contact data: N [N], semi-axes [m], μ [-], G [Pa], ν [-].
    forces : dict
        Law name → :class:`CreepForces` (arrays along ``creepage``).
    """

    direction: str
    creepage: np.ndarray
    xi: float
    eta: float
    phi: float
    normal_load: float
    a: float
    b: float
    mu: float
    G: float
    nu: float
    forces: dict[str, CreepForces] = field(default_factory=dict)

    @property
    def laws(self) -> list[str]:
        """The laws in the curve, in order."""
        return list(self.forces)

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns for a CSV: the sweep, then fx, fy [N], mz [N·m] of each law."""
        unit = "1/m" if self.direction == "spin" else "-"
        name = {"longitudinal": "xi", "lateral": "eta", "spin": "phi"}[self.direction]
        cols: dict[str, np.ndarray] = {f"{name} [{unit}]": self.creepage}
        for law, f in self.forces.items():
            cols[f"{law} Fx [N]"] = np.asarray(f.fx)
            cols[f"{law} Fy [N]"] = np.asarray(f.fy)
            cols[f"{law} Mz [N m]"] = np.asarray(f.mz)
        return cols

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-ready dict (SI units)."""
        return {
            "direction": self.direction,
            "creepage": self.creepage.tolist(),
            "xi": self.xi, "eta": self.eta, "phi": self.phi,
            "normal_load": self.normal_load, "a": self.a, "b": self.b,
            "mu": self.mu, "G": self.G, "nu": self.nu,
            "forces": {law: f.to_dict() for law, f in self.forces.items()},
        }

    def plot(self, title: str = "") -> Figure:
        """Force [-, over μN] vs creepage of every law of the curve
        (:func:`railstab.plots.contact.plot_creep_curves`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.contact import plot_creep_curves

        return plot_creep_curves([self], title=title)


def creep_curve(
    laws: list[str] | tuple[str, ...],
    direction: str,
    creepage: object,
    normal_load: float,
    a: float,
    b: float,
    mu: float,
    *,
    xi: float = 0.0,
    eta: float = 0.0,
    phi: float = 0.0,
    G: float = STEEL_G,
    nu: float = STEEL_NU,
    options: dict[str, dict[str, object]] | None = None,
) -> CreepCurve:
    """Creep forces of several laws along a sweep of ξ, η or φ.

    Parameters
    ----------
    laws : sequence of str
        Laws to evaluate (names of :data:`railstab.contact.LAW_IDS`).
    direction : str
        ``longitudinal`` (sweep ξ [-]), ``lateral`` (sweep η [-]) or ``spin`` (sweep φ [1/m]).
    creepage : array_like
        The swept values ([-] or [1/m]).
    normal_load : float
        Normal load N [N].
    a, b : float
        Semi-axes of the contact ellipse [m].
    mu : float
        Coefficient of friction [-].
    xi, eta, phi : float
        Values of the inputs not swept ([-], [-], [1/m]); default 0.
    G : float
        Combined shear modulus [Pa]; default steel.
    nu : float
        Combined Poisson's ratio [-]; default 0.28.
    options : dict, optional
        Per-law options, e.g. ``{"fastsim": {"bound": "elliptic"}}``.

    Returns
    -------
    CreepCurve
        The sweep and each law's :class:`CreepForces`.

    References
    ----------
    See :func:`railstab.contact.creep_forces` for the laws and their sources.
    """
    _checks.one_of("direction", direction, CURVE_DIRECTIONS)
    if not laws:
        raise ValueError("laws must name at least one law")
    for law in laws:
        _checks.one_of("law", law, LAW_IDS)
    sweep = _checks.finite_array("creepage", creepage).ravel()
    options = options or {}
    for law in options:
        _checks.one_of("options law", law, LAW_IDS)
    fixed = {"xi": _checks.finite("xi", xi), "eta": _checks.finite("eta", eta),
             "phi": _checks.finite("phi", phi)}
    key = {"longitudinal": "xi", "lateral": "eta", "spin": "phi"}[direction]
    inputs = {**fixed, key: sweep}
    forces = {
        law: creep_forces(
            law, inputs["xi"], inputs["eta"], inputs["phi"], normal_load, a, b, mu,
            G=G, nu=nu, **options.get(law, {}),
        )
        for law in laws
    }
    fixed[key] = float("nan")
    return CreepCurve(
        direction=direction, creepage=sweep, xi=fixed["xi"], eta=fixed["eta"],
        phi=fixed["phi"], normal_load=float(normal_load), a=float(a), b=float(b),
        mu=float(mu), G=float(G), nu=float(nu), forces=forces,
    )
