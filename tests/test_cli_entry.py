"""The command line as a user starts it: ``python -m railstab``, the MODEL help (every built-in
of the registry named), and a study on a local pool that exits cleanly (no resource-tracker
warning on stderr).

Every test runs the CLI in a fresh interpreter (``sys.executable -m railstab``), as a user
would; ``COLUMNS`` is set wide so that rich does not wrap the help text.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from railstab.vehicle import load as load_module
from railstab.vehicle.builtin import BUILTIN

REPO = Path(__file__).resolve().parents[1]
#: a two-point linear sweep of bogie6 (seconds): what the studies run on a local pool
SWEEP = ["sweep", "bogie6", "--param", "springs.primary_*.stiffness.x=5e6:40e6:2",
         "--method", "linear", "--workers", "2"]


def _env() -> dict[str, str]:
    return {**os.environ, "COLUMNS": "400", "MPLBACKEND": "Agg",
            "PYTHONPATH": os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")])}


def _railstab(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "railstab", *args], cwd=cwd, env=_env(),
                          capture_output=True, text=True, timeout=timeout)


def _names(text: str) -> set[str]:
    """The built-in names that ``text`` names as whole words (``coach`` is not in
    ``coach_yd``)."""
    return {n for n in BUILTIN if re.search(rf"(?<![\w-]){re.escape(n)}(?![\w-])", text)}


def test_python_m_railstab_is_the_cli(tmp_path):
    done = _railstab("--help", cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "Usage: railstab" in done.stdout
    assert "sweep" in done.stdout and "critical" in done.stdout


@pytest.mark.parametrize("command", ["show", "sweep"])
def test_model_help_names_every_builtin(command, tmp_path):
    done = _railstab(command, "--help", cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    model_line = next(line for line in done.stdout.splitlines() if "Built-in model" in line)
    assert _names(model_line) == set(BUILTIN), model_line


def test_load_docstring_names_every_builtin():
    # the registry is the "Built-in models" table of docs/vehicle.md (so the name checks
    # here cannot pass on an empty registry)
    doc = (REPO / "docs" / "vehicle.md").read_text()
    table = re.findall(r"^\| `(\w+)` \|", doc[doc.index("## Built-in models"):], re.M)
    assert table and set(table) == set(BUILTIN)
    assert _names(load_module.__doc__ or "") == set(BUILTIN)


def test_a_sweep_on_a_local_pool_leaks_no_semaphore(tmp_path):
    done = _railstab(*SWEEP, "-o", str(tmp_path / "s.csv"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "s.csv").is_file()
    assert "leaked semaphore" not in done.stderr, done.stderr[-2000:]
    assert "resource_tracker" not in done.stderr, done.stderr[-2000:]


def test_a_sweep_on_a_forkserver_pool_leaks_no_semaphore(tmp_path):
    # with another thread running, the pool is started by a forkserver (forking a process
    # with threads is unsafe), and only then does multiprocessing's resource tracker, which
    # prints the "leaked semaphore" warning, take part
    script = tmp_path / "drive.py"
    script.write_text(textwrap.dedent(f"""
        import sys, threading
        if __name__ == "__main__":
            stop = threading.Event()
            threading.Thread(target=stop.wait, daemon=True).start()
            from railstab.cli import run
            code = run({[*SWEEP, "-o", str(tmp_path / "s.csv")]!r})
            stop.set()
            sys.exit(code)
    """))
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=_env(),
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "leaked semaphore" not in done.stderr, done.stderr[-2000:]
    assert "resource_tracker" not in done.stderr, done.stderr[-2000:]
