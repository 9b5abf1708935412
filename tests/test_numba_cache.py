"""A stale numba cache whose index names a class that is gone is a miss, not a crash.

Process 1 compiles and caches a function of a named tuple ``OldGroup``; process 2 sees the same
source with the class renamed ``NewGroup`` (what moving railstab's element groups from one
module to another did: every run failed with ``AttributeError: Can't get attribute``). With
:mod:`railstab.numerics.numba_cache` installed, process 2 recompiles and computes 2 a; without
it numba's index loader raises (checked too, so that the test sees the failure it guards).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
if {tolerant}:
    import railstab.numerics.numba_cache  # noqa: F401
import renamed_group_support as s
print(s.twice(s.Group(1.5)))
"""


def _run(cache: Path, name: str, tolerant: bool) -> subprocess.CompletedProcess:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), RAILSTAB_TEST_GROUP=name)
    env.pop("NUMBA_DISABLE_JIT", None)
    return subprocess.run([sys.executable, "-c", SCRIPT.format(tests=str(TESTS),
                                                                  tolerant=tolerant)],
                          env=env, capture_output=True, text=True, timeout=300, check=False)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="needs the JIT")
def test_an_index_naming_a_renamed_class_is_a_miss(tmp_path):
    first = _run(tmp_path, "OldGroup", tolerant=True)
    assert first.returncode == 0 and first.stdout.split() == ["3.0"], first.stderr[-2000:]
    plain = _run(tmp_path, "NewGroup", tolerant=False)  # numba alone: the crash guarded here
    assert plain.returncode != 0 and "Can't get attribute 'OldGroup'" in plain.stderr
    second = _run(tmp_path, "NewGroup", tolerant=True)
    assert second.returncode == 0 and second.stdout.split() == ["3.0"], second.stderr[-2000:]
