"""A cached function of a named-tuple argument whose class name comes from the environment
(for test_numba_cache.py: a second process renames the class, as a refactoring does)."""

import os
from collections import namedtuple

from numba import njit

NAME = os.environ.get("RAILSTAB_TEST_GROUP", "OldGroup")
Group = namedtuple(NAME, ["a"])
Group.__module__ = __name__
globals()[NAME] = Group


@njit(cache=True)
def twice(group):
    """2 a."""
    return 2.0 * group.a
