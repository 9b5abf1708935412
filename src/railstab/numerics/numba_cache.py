"""numba's on-disk cache, tolerant of an index that names a class no longer there.

numba stores, beside each ``@njit(cache=True)`` function, an index of its compiled signatures
pickled with their argument types. When such a type is a class that has since moved or been
renamed (railstab's element groups are named tuples, registered by module and name: see
:mod:`railstab.vehicle.elements.packing`), numba 0.68 fails while unpickling the index,
*before* it checks whether the source has changed, with ``AttributeError: Can't get attribute
...`` — a stale cache left by an older railstab then breaks every run instead of being
recompiled. :func:`install` wraps the index loader so that an index that cannot be read is a
cache miss: numba compiles anew and overwrites the index, as it does for any stale entry.
"""

from __future__ import annotations

import pickle
from typing import Any

from numba.core import caching

#: what an unreadable index raises: a class or module gone, a truncated or foreign file
UNREADABLE = (AttributeError, ImportError, EOFError, pickle.UnpicklingError, ValueError,
              TypeError)

_original_load_index = caching.IndexDataCacheFile._load_index


def _tolerant_load_index(self: Any) -> dict:
    """numba's ``_load_index``, with an unreadable index read as empty (a cache miss)."""
    try:
        return _original_load_index(self)
    except UNREADABLE:
        return {}


def install() -> None:
    """Make numba read an unreadable cache index as a miss (idempotent)."""
    caching.IndexDataCacheFile._load_index = _tolerant_load_index


install()
