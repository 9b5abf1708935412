"""Python API of the tangential laws: validated, vectorised (broadcast) creep forces."""

from __future__ import annotations

import numpy as np

from .. import _checks, limits
from .hertz import STEEL_G, STEEL_NU
from .kalker import kalker_coefficients_array_kernel
from .laws import LAW_IDS, creep_kernel_vec, describe_options, law_options
from .results import CreepForces

__all__ = ["creep_forces", "linear_creep_forces"]


def _poisson_array(values: object) -> np.ndarray:
    arr = _checks.finite_array("nu", values)
    bad = ~((arr > 0.0) & (arr < 0.5))
    if bad.any():
        idx = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(
            f"nu must lie in (0, 0.5), got {float(arr.ravel()[idx]):.6g} at index {idx}"
        )
    return arr


def _bounded(name: str, values: object, bound: float, unit: str) -> np.ndarray:
    """``values`` as a finite array with every ``|value| <= bound``: beyond it the laws'
    arithmetic overflows (SHE gave Fx = -0 at ξ = 1e150, FASTSIM 0 at 1e155, every law NaN
    at 1e308) where full sliding gives |F| = μN."""
    arr = _checks.finite_array(name, values)
    bad = np.abs(arr) > bound
    if bad.any():
        idx = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(f"{name} must lie in [-{bound:g}, {bound:g}]{unit} (a creepage is a "
                         f"slip velocity over the rolling speed), got "
                         f"{float(arr.ravel()[idx]):.6g}{unit}"
                         + (f" at index {idx}" if arr.ndim else ""))
    return arr


def creep_forces(
    law: str,
    xi: object,
    eta: object,
    phi: object,
    normal_load: object,
    a: object,
    b: object,
    mu: object,
    G: object = STEEL_G,
    nu: object = STEEL_NU,
    **options: object,
) -> CreepForces:
    """Tangential creep forces on the wheel for one or many contact states.

    All array arguments broadcast against each other. Sign convention (Kalker/CONTACT):
    positive creepage gives a negative force on the wheel.

    Parameters
    ----------
    law : str
        ``linear`` (Kalker), ``fastsim`` (Kalker 1982), ``she`` (Shen–Hedrick–Elkins 1983) or
        ``polach`` (Polach 1999/2005).
    xi, eta : float or array_like
        Longitudinal and lateral creepage [-], finite.
    phi : float or array_like
        Spin creepage [1/m], finite.
    normal_load : float or array_like
        Normal load N [N], ≥ 0 (N = 0: no contact, zero force, except for ``linear``).
    a, b : float or array_like
        Semi-axes of the contact ellipse, rolling and lateral direction [m], > 0.
    mu : float or array_like
        Coefficient of friction [-], > 0 (``polach``: μ0, the value at zero slip velocity).
    G : float or array_like
        Combined shear modulus [Pa], > 0; default steel 82.03 GPa.
    nu : float or array_like
        Combined Poisson's ratio [-], in (0, 0.5); default 0.28.
    **options
        Law options, see :func:`railstab.contact.laws.law_options` (FASTSIM ``nx``, ``ny``,
        ``bound``; Polach ``k_A``, ``k_S``, ``friction_A``, ``friction_B``, ``speed``).

    Returns
    -------
    CreepForces
        fx, fy [N] and mz [N·m]: floats when every input is a scalar, else arrays of the
        broadcast shape; the law's name and options.

    Raises
    ------
    ValueError
        Unknown law or option; NaN/inf creepage, or one beyond
        :data:`railstab.limits.MAX_CREEPAGE` (:data:`~railstab.limits.MAX_SPIN` for φ); a
        force that overflowed; N < 0; a, b, μ or G ≤ 0; ν outside (0, 0.5).
        The message names the argument.

    References
    ----------
    Kalker, J.J. (1990) *Three-dimensional elastic bodies in rolling contact*, Kluwer;
    Kalker, J.J. (1982) A fast algorithm for the simplified theory of rolling contact, Veh.
    Syst. Dyn. 11, 1–13; Shen, Z.Y., Hedrick, J.K., Elkins, J.A. (1983) A comparison of
    alternative creep force models for rail vehicle dynamic analysis, Proc. 8th IAVSD Symp.,
    591–605; Polach, O. (1999) A fast wheel–rail forces calculation computer code, Veh. Syst.
    Dyn. 33 suppl., 728–739; Polach, O. (2005) Creep forces in simulations of traction vehicles
    running on adhesion limit, Wear 258, 992–1000.
    """
    _checks.one_of("law", law, LAW_IDS)
    opts = law_options(law, **options)
    arrays = [
        _bounded("xi", xi, limits.MAX_CREEPAGE, ""),
        _bounded("eta", eta, limits.MAX_CREEPAGE, ""),
        _bounded("phi", phi, limits.MAX_SPIN, " 1/m"),
        _checks.non_negative_array("normal_load", normal_load),
        _checks.positive_array("a", a),
        _checks.positive_array("b", b),
        _checks.positive_array("mu", mu),
        _checks.positive_array("G", G),
        _poisson_array(nu),
    ]
    scalar = all(arr.ndim == 0 for arr in arrays)
    try:
        shaped = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(str(arr.shape) for arr in arrays)
        raise ValueError(f"inputs cannot be broadcast together (shapes {shapes})") from None
    shape = shaped[0].shape
    x, e, p, n, aa, bb, m, g, v = (np.ascontiguousarray(s, dtype=np.float64).ravel()
                                   for s in shaped)
    coefs = kalker_coefficients_array_kernel(aa / bb, v)
    out = creep_kernel_vec(
        LAW_IDS[law], x, e, p, n, aa, bb, m, g,
        np.ascontiguousarray(coefs[:, 0]), np.ascontiguousarray(coefs[:, 1]),
        np.ascontiguousarray(coefs[:, 2]), np.ascontiguousarray(coefs[:, 3]), opts,
    )
    bad = ~np.isfinite(out)
    if bad.any():  # an overflow inside the law: never reported as a force
        i = int(np.flatnonzero(bad.any(axis=1))[0])
        raise ValueError(f"{law}: the creep force overflowed at xi={x[i]:.6g}, eta={e[i]:.6g}, "
                         f"phi={p[i]:.6g} 1/m, N={n[i]:.6g} N, a={aa[i]:.6g} m, b={bb[i]:.6g} m, "
                         f"G={g[i]:.6g} Pa (state {i})")
    if scalar:
        fx, fy, mz = (float(out[0, k]) for k in range(3))
    else:
        fx, fy, mz = (out[:, k].reshape(shape) for k in range(3))
    return CreepForces(fx=fx, fy=fy, mz=mz, law=law, options=describe_options(law, opts))


def linear_creep_forces(
    xi: object,
    eta: object,
    phi: object,
    a: object,
    b: object,
    G: object = STEEL_G,
    nu: object = STEEL_NU,
) -> CreepForces:
    """Kalker's linear creep forces (no saturation).

    ``Fx = −G c² C11 ξ``, ``Fy = −G c² C22 η − G c³ C23 φ``, ``Mz = G c³ C23 η − G c⁴ C33 φ``,
    c² = ab.

    Parameters
    ----------
    xi, eta : float or array_like
        Longitudinal and lateral creepage [-].
    phi : float or array_like
        Spin creepage [1/m].
    a, b : float or array_like
        Semi-axes, rolling and lateral direction [m], > 0.
    G : float or array_like
        Combined shear modulus [Pa]; default steel.
    nu : float or array_like
        Combined Poisson's ratio [-], in (0, 0.5); default 0.28.

    Returns
    -------
    CreepForces
        fx, fy [N], mz [N·m] (law ``linear``).

    References
    ----------
    Kalker, J.J. (1967) PhD thesis, Delft; Kalker, J.J. (1990) *Three-dimensional elastic bodies
    in rolling contact*, Kluwer, Table E.3.
    """
    return creep_forces("linear", xi, eta, phi, 0.0, a, b, 1.0, G=G, nu=nu)
