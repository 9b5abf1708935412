"""Packing of element parameters for the compiled kernels: one namedtuple per element type's
group (a record array of its numbers and its arrays stacked), created eagerly by
:func:`railstab.vehicle.elements._discover` so that numba's on-disk cache finds them again."""

from __future__ import annotations

import math
from collections import namedtuple
from typing import Any

import numpy as np

from ...numerics import numba_cache  # noqa: F401  (stale caches of moved groups are misses)


def finite_or_huge(x: float) -> float:
    """An infinite parameter (no blow-off) as 1e300 for compiled kernels."""
    return x if math.isfinite(x) else 1e300


_GROUP_TYPES: dict[type, type] = {}


def group_type(params_type: type) -> type:
    """The namedtuple that a type's kernel gets for a group: ``scalars``, a record array (k,)
    holding every number field of ``params_type`` by name, then every array field of
    ``params_type`` stacked along a leading axis (k, ...)."""
    if params_type not in _GROUP_TYPES:
        template = params_type()
        arrays = [f for f in params_type._fields if isinstance(getattr(template, f), np.ndarray)]
        cls = namedtuple(f"{params_type.__name__}Group", ["scalars", *arrays])
        # a module attribute under its own name: the compiled right-hand side's on-disk cache
        # (numba, cache=True) pickles the argument types by qualified name, and a class it
        # cannot find again is a cache miss, a recompilation of ~15 s in every new process
        cls.__module__ = __name__
        globals()[cls.__name__] = cls
        _GROUP_TYPES[params_type] = cls
    return _GROUP_TYPES[params_type]


def stack_packs(params_type: type, packs: list[Any]) -> Any:
    """The packs of a group of elements, for its kernel (:func:`group_type`): the numbers of
    every pack in one record array ``scalars`` (element i's ``stiffness`` is
    ``scalars[i].stiffness``), each array field stacked along a leading axis (padded with zeros
    to the largest shape). The defaults of ``params_type`` give each field's type."""
    template = params_type()
    cls = group_type(params_type)
    dtype = []
    for name in params_type._fields:
        t = getattr(template, name)
        if isinstance(t, (bool, np.bool_)):
            dtype.append((name, np.bool_))
        elif isinstance(t, (int, np.integer)):
            dtype.append((name, np.int64))
        elif not isinstance(t, np.ndarray):
            dtype.append((name, np.float64))
    scalars = np.zeros(len(packs), dtype=np.dtype(dtype, align=True))
    for i, p in enumerate(packs):
        for name, _ in dtype:
            scalars[i][name] = getattr(p, name)
    out = {"scalars": scalars}
    for name in cls._fields[1:]:
        t = getattr(template, name)
        arrays = [np.asarray(getattr(p, name), dtype=t.dtype) for p in packs]
        shape = tuple(np.max([a.shape for a in arrays], axis=0)) if arrays else t.shape
        stacked = np.zeros((len(arrays), *shape), dtype=t.dtype)
        for i, a in enumerate(arrays):
            stacked[(i, *(slice(0, d) for d in a.shape))] = a
        out[name] = stacked
    return cls(**out)
