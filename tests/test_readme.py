"""The README runs as written, and its links resolve.

- The first python block (the README's first look) runs in a few seconds and prints exactly the
  ``text`` block that follows it; its quasilinear critical speeds agree with the nonlinear ones
  that time integration gives (docs/validation.md §11: 220.6 km/h ± 0.5 on the elastic contact,
  150.8 km/h by bisection on the raw rigid table).
- Every other python block runs (slow: the API section runs a nonlinear bisection and a fold
  refinement on the coach, about two minutes on 2 cores); so does each command of the first
  look's ``sh`` block, printing the figures of its comment (slow: a time integration).
- Every link of the README to a file of the repository names a file that exists, and every
  ``#anchor`` into a Markdown file names one of its headings (GitHub's heading ids).

Each block runs in a fresh interpreter in a temporary folder (it may write figures there), with
the ``src`` of this checkout first on the path.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
BLOCKS = re.findall(r"```python\n(.*?)```", README, re.S)
FIRST_LOOK = README.split("## A first look", 1)[-1].split("\n## ", 1)[0]
SH_LINES = [line for block in re.findall(r"```sh\n(.*?)```", FIRST_LOOK, re.S)
            for line in block.splitlines() if line.startswith("railstab ")]
# time integration of the same models (docs/validation.md §11): contact model -> km/h, tolerance
NONLINEAR_KMH = {"elastic": (220.6, 0.01), "rigid": (150.8, 0.01)}


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(REPO / "src"), os.environ.get("PYTHONPATH", "")]), "MPLBACKEND": "Agg"}


def _run_python(code: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=_env(),
                          capture_output=True, text=True, timeout=900)


def test_the_readme_has_python_blocks():
    assert BLOCKS, "README.md has no ```python block"
    assert "```python" in FIRST_LOOK and SH_LINES, "the first look needs a python and an sh block"
    for block in BLOCKS:  # what the slow test runs: each block uses the package and prints
        assert re.search(r"^(import railstab|from railstab[.\w]* import)", block, re.M), block
        assert "print(" in block, block


def test_first_look_prints_what_the_readme_says(tmp_path):
    match = re.search(r"```python\n(.*?)```.*?```text\n(.*?)```", FIRST_LOOK, re.S)
    assert match, "the first look's python block must be followed by a ```text block"
    code, shown = match.groups()
    assert code == BLOCKS[0]
    assert len(code.strip().splitlines()) <= 10  # the issue: a 10-line example
    done = _run_python(code, tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip().splitlines() == shown.strip().splitlines()
    for line in done.stdout.strip().splitlines():
        contact, rest = line.split(":", 1)
        ql_kmh = float(re.search(r"quasilinear ([\d.]+) km/h", rest).group(1))
        reference, tolerance = NONLINEAR_KMH[contact]
        assert ql_kmh == pytest.approx(reference, rel=tolerance)


@pytest.mark.slow
@pytest.mark.parametrize("index", range(1, len(BLOCKS)))
def test_readme_python_block_runs(index, tmp_path):
    done = _run_python(BLOCKS[index], tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip()  # the block prints its results


@pytest.mark.slow
@pytest.mark.parametrize("line", SH_LINES)
def test_first_look_command_prints_its_comment(line, tmp_path):
    command, _, comment = line.partition("#")
    args = shlex.split(command)[1:]
    done = subprocess.run([sys.executable, "-m", "railstab", *args], cwd=tmp_path, env=_env(),
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    figures = re.findall(r"\d+\.\d+", comment)
    assert figures, f"the comment of {line!r} states no figure"
    for figure in figures:
        assert figure in done.stdout, (figure, done.stdout)


def _github_anchor(heading: str) -> str:
    """The id GitHub gives a Markdown heading: lower case, punctuation dropped, spaces -> -."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    text = re.sub(r"```.*?```", "", path.read_text(), flags=re.S)
    return {_github_anchor(h) for h in re.findall(r"^#+ (.+)$", text, re.M)}


def test_github_anchor_rule():
    # GitHub Docs, "Basic writing and formatting syntax", Section links: letters to lower case,
    # spaces to hyphens, other punctuation removed
    assert _github_anchor("1–3 in one line each") == "13-in-one-line-each"
    assert _github_anchor("4. The paper's `Tables`") == "4-the-papers-tables"
    assert _github_anchor("12. Yaw dampers (coach_yd)") == "12-yaw-dampers-coach_yd"


def test_readme_links_resolve():
    links = re.findall(r"\]\(([^)\s]+)\)", README)
    local = [link for link in links if not re.match(r"[a-z]+:", link)]
    assert any(link.startswith("docs/validation.md#") for link in local)
    for link in local:
        target, _, anchor = link.partition("#")
        path = REPO / target if target else REPO / "README.md"
        assert path.is_file(), f"README links {link!r}: no file {path.relative_to(REPO)}"
        if anchor:
            assert anchor in _anchors(path), f"README links {link!r}: no such heading"
