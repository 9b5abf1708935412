"""Compiled right-hand side of the full nonlinear vehicle model (the elements' kernels).

State ``x = (q, q', z)`` with ``q`` the generalized coordinates of :class:`VehicleModel` and
``z`` the internal states of its nonlinear elements (model order);

    M q'' = -K q - C q' - Σ_elements Tᵀ f(T q, T q', z; V),     z' = g(T q, T q', z; V)

with every element's force ``f`` and state rates from the compiled kernel of its type
(:mod:`railstab.vehicle.elements`). The elements of one type form a group
(:class:`ElementGroup`: their coordinate rows in sparse form and their stacked packs); the
right-hand side loops over the groups of every registered type — a group may be empty, so
that every model has parameters of the same numba type — and dispatches each to its type's
kernel at compile time (:func:`apply_group`). An optional single lateral track irregularity
(:mod:`railstab.vehicle.irregularity`) shifts the rail under each wheelset in turn: elements
with a ``track_wheelset`` (the contact, the flange) see their coordinates relative to it.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numba import literal_unroll, njit
from numba.core import types
from numba.extending import overload

from .elements import element_types
from .elements.base import group_type, stack_packs
from .irregularity import irregularity
from .model import VehicleModel


class ModelParameters(NamedTuple):
    """The model-level parameters of :func:`vehicle_rhs` (SI), and the coordinates of every
    nonlinear element in sparse form: ``cols`` (E, M, W) the columns of the non-zero entries of
    each element's coordinate rows (-1 beyond them), ``vals`` (E, M, W) the entries, ``rail``
    (E, M) how the rail's lateral displacement enters them (the column of T at the lateral DOF
    of the element's ``track`` wheelset (E,), -1 for none)."""

    mass_inverse: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    speed: float
    wheelset_lag: np.ndarray
    irregularity_amplitude: float
    irregularity_wavelength: float
    cols: np.ndarray
    vals: np.ndarray
    rail: np.ndarray
    track: np.ndarray


class ElementGroup(NamedTuple):
    """The elements of one type: rows ``start`` … ``start + count - 1`` of the coordinate
    arrays, ``m`` coordinates each, internal states from ``z_start`` (after (q, q'),
    ``n_states`` each, consecutive); ``params`` their stacked packs (``stack_packs``)."""

    start: int
    count: int
    m: int
    z_start: int
    n_states: int
    params: Any


class RhsParameters(NamedTuple):
    """Everything :func:`vehicle_rhs` needs: the model part and one group per element type
    present in the model (registry order)."""

    model: ModelParameters
    groups: tuple


def apply_group(params, u, u_dot, z, speed, f, z_dot):
    """Call the kernel of the element type whose packs ``params`` are.

    In compiled code the kernel is chosen at compile time (the overload below); this Python
    body serves ``NUMBA_DISABLE_JIT=1``.
    """
    for cls in element_types():
        if isinstance(params, group_type(cls.Params)):
            cls.kernel(params, u, u_dot, z, speed, f, z_dot)
            return
    raise TypeError(f"no element type packs {type(params).__name__}")


_INLINED: dict[object, object] = {}


def kernel_call(kernel):
    """``impl(params, u, u_dot, z, speed, f, z_dot)`` running one type's kernel inlined (the
    kernel's Python body compiled into the caller: no call with the packed parameters)."""
    if kernel not in _INLINED:
        _INLINED[kernel] = njit(inline="always")(kernel.py_func)
    body = _INLINED[kernel]

    def impl(params, u, u_dot, z, speed, f, z_dot):
        body(params, u, u_dot, z, speed, f, z_dot)

    return impl


@overload(apply_group, inline="always")
def _apply_group_compiled(params, u, u_dot, z, speed, f, z_dot):
    if isinstance(params, types.BaseNamedTuple):
        for cls in element_types():
            if params.instance_class is group_type(cls.Params):
                return kernel_call(cls.kernel)
    return None


@njit(cache=True, inline="always")
def group_forces(g, cols, vals, rail, track, x, shift, rate, speed, n, force, dxdt):
    """Add the generalized forces ``-Tᵀ f`` of one group to ``force`` and write its state
    rates into ``dxdt``."""
    k, m, s, first = g.count, g.m, g.n_states, g.start
    w = cols.shape[2]
    work = np.empty((3, k, m))  # one allocation: u, u', f
    u, ud, f = work[0], work[1], work[2]
    for i in range(k):
        e = first + i
        tw = track[e]
        for r in range(m):
            a = 0.0
            b = 0.0
            for j in range(w):
                c = cols[e, r, j]
                if c < 0:
                    break
                v = vals[e, r, j]
                a += v * x[c]
                b += v * x[n + c]
            if tw >= 0:
                a -= rail[e, r] * shift[tw]
                b -= rail[e, r] * rate[tw]
            u[i, r] = a
            ud[i, r] = b
    lo = 2 * n + g.z_start
    z = x[lo:lo + k * s].reshape((k, s))
    z_dot = dxdt[lo:lo + k * s].reshape((k, s))
    apply_group(g.params, u, ud, z, speed, f, z_dot)
    for i in range(k):
        e = first + i
        for r in range(m):
            fr = f[i, r]
            if fr != 0.0:
                for j in range(w):
                    c = cols[e, r, j]
                    if c < 0:
                        break
                    force[c] -= vals[e, r, j] * fr


@njit(cache=True)
def vehicle_rhs(t, x, p, dxdt):
    """``dxdt = f(t, x)`` of the nonlinear vehicle; ``p`` from :func:`rhs_parameters`."""
    mp = p.model
    minv, stiff, damp, lag = mp.mass_inverse, mp.stiffness, mp.damping, mp.wheelset_lag
    cols, vals, rail, track = mp.cols, mp.vals, mp.rail, mp.track
    speed = mp.speed
    n = minv.shape[0]
    force = np.empty(n)
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc -= stiff[i, j] * x[j] + damp[i, j] * x[n + j]
        force[i] = acc
    n_ws = lag.shape[0]
    shift = np.empty(n_ws)
    rate = np.empty(n_ws)
    for w in range(n_ws):
        yr, slope = irregularity(mp.irregularity_amplitude, mp.irregularity_wavelength,
                                 speed * t - lag[w])
        shift[w] = yr
        rate[w] = speed * slope
    for g in literal_unroll(p.groups):
        group_forces(g, cols, vals, rail, track, x, shift, rate, speed, n, force, dxdt)
    for i in range(n):
        dxdt[i] = x[n + i]
        acc = 0.0
        for j in range(n):
            acc += minv[i, j] * force[j]
        dxdt[n + i] = acc


def coordinate_arrays(model: VehicleModel) -> tuple[np.ndarray, ...]:
    """``cols``, ``vals``, ``rail``, ``track`` of :class:`ModelParameters` (elements in model
    order)."""
    els = model.elements
    rows = [[np.flatnonzero(row) for row in el.coordinates] for el in els]
    big_m = max([1] + [el.m for el in els])
    w = max([1] + [r.size for el_rows in rows for r in el_rows])
    cols = np.full((len(els), big_m, w), -1, dtype=np.int64)
    vals = np.zeros((len(els), big_m, w))
    rail = np.zeros((len(els), big_m))
    track = np.full(len(els), -1, dtype=np.int64)
    for e, el in enumerate(els):
        for r, nz in enumerate(rows[e]):
            cols[e, r, :nz.size] = nz
            vals[e, r, :nz.size] = el.coordinates[r, nz]
        if el.track_wheelset is not None:
            track[e] = el.track_wheelset
            rail[e, :el.m] = el.coordinates[:, model.wheelsets[el.track_wheelset].i_y]
    return cols, vals, rail, track


def rhs_parameters(model: VehicleModel, speed: float, irregularity_amplitude: float = 0.0,
                   irregularity_wavelength: float = 20.0) -> RhsParameters:
    """The parameters of :func:`vehicle_rhs` for ``model`` at ``speed`` [m/s]; the optional
    irregularity's amplitude and wavelength [m]. The element types present in the model each
    form one group (their elements are consecutive in model order)."""
    groups = []
    els = model.elements
    for cls in element_types():
        index = [e for e, el in enumerate(els) if type(el) is cls]
        if not index:
            continue
        first = index[0]
        if index != list(range(first, first + len(index))):
            raise ValueError(f"{cls.kind}: the elements of a type must be consecutive")
        z_start = model.state_offsets[first] - 2 * model.n_dof
        groups.append(ElementGroup(first, len(index), els[first].m, z_start,
                                   els[first].n_states,
                                   stack_packs(cls.Params, [els[e].pack() for e in index])))
    cols, vals, rail, track = coordinate_arrays(model)
    mp = ModelParameters(np.linalg.inv(model.mass), model.stiffness.copy(),
                         model.damping.copy(), float(speed), model.wheelset_lags,
                         float(irregularity_amplitude), float(irregularity_wavelength),
                         cols, vals, rail, track)
    return RhsParameters(mp, tuple(groups))
