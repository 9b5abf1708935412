"""Every python block of README.md runs as written (the API section must match the package).

Each block runs in a fresh interpreter in a temporary folder (it may write figures there), with
the ``src`` of this checkout first on the path. Slow: the README's example runs a nonlinear
bisection and a fold refinement on the coach (about two minutes on 2 cores).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)


def test_the_readme_has_python_blocks():
    # the blocks the slow test runs: found, and each one uses the package and prints
    assert BLOCKS, "README.md has no ```python block"
    for block in BLOCKS:
        assert re.search(r"^(import railstab|from railstab[.\w]* import)", block, re.M), block
        assert "print(" in block, block


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index, tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(REPO / "src"), os.environ.get("PYTHONPATH", "")]), "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", BLOCKS[index]], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip()  # the block prints its results
