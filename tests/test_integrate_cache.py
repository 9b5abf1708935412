"""The integrator's kernels are cached on disk for a disk-cached right-hand side.

A new process must load the DOPRI5 kernel of such a right-hand side from numba's cache instead
of compiling it (the coach's costs about 9 s), and two right-hand sides with the same argument
types must never get each other's kernel. Each check runs in fresh processes that share one
empty ``NUMBA_CACHE_DIR``; the solutions are held to the closed form y0 exp(-k t).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

SCRIPT = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
import cached_rhs_support as support
from railstab.numerics.integrate import integrate, make_integrator
out = {{}}
for name in sys.argv[1:]:
    rhs = getattr(support, name)
    run = integrate(rhs, (1.0,), np.array([1.0]), 1.0, dt_out=0.5, rtol=1e-10, atol=1e-12)
    stats = make_integrator(rhs).dopri5.stats
    out[name] = {{"y_end": float(run.y[-1, 0]), "hits": sum(stats.cache_hits.values()),
                 "misses": sum(stats.cache_misses.values())}}
print(json.dumps(out))
"""


def _run(cache_dir: Path, *names: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir))
    env.pop("NUMBA_DISABLE_JIT", None)
    code = SCRIPT.format(tests=str(TESTS))
    done = subprocess.run([sys.executable, "-c", code, *names], env=env, capture_output=True,
                          text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="needs the JIT")
def test_kernels_of_a_cached_rhs_come_from_the_disk_cache_in_a_new_process(tmp_path):
    first = _run(tmp_path, "decay_one")["decay_one"]
    assert first["misses"] == 1 and first["hits"] == 0  # compiled once, and written
    second = _run(tmp_path, "decay_one", "decay_two")
    assert second["decay_one"]["hits"] == 1 and second["decay_one"]["misses"] == 0
    # the second rhs has the same types and shape: it must compile its own kernel...
    assert second["decay_two"]["misses"] == 1
    # ...and each solution is its own closed form, y(1) = exp(-k) (rtol 1e-10)
    assert second["decay_one"]["y_end"] == pytest.approx(0.36787944117144233, rel=1e-8)
    assert second["decay_two"]["y_end"] == pytest.approx(0.1353352832366127, rel=1e-8)
    assert first["y_end"] == second["decay_one"]["y_end"]
