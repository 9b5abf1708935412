"""Kill a sweep part-way, resume it: the same complete result, and no finished point computed
again (every evaluation is logged by RAILSTAB_STUDY_TRACE when it starts)."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from railstab.studies.sweep import VOLATILE, sweep
from rowcompare import assert_rows_close

VALUES = np.linspace(3.0e6, 8.0e6, 16)
GRID = {"springs.primary_*.stiffness.y": VALUES}

SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from railstab.studies.sweep import sweep

    if __name__ == "__main__":
        sweep("coach", {"springs.primary_*.stiffness.y": np.linspace(3.0e6, 8.0e6, 16)},
              "quasilinear", 0.003, executor="local", workers=2, output=sys.argv[1])
""")


def stable_rows(result):
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in result.rows()]


def _journal_points(path):
    lines = path.read_text().splitlines()
    points = []
    for line in lines[1:]:
        try:
            points.append(json.loads(line))
        except json.JSONDecodeError:  # the line being written when killed
            pass
    return points


@pytest.mark.slow
def test_killed_sweep_resumes_without_recomputing(tmp_path, monkeypatch):
    out = tmp_path / "coach.csv"
    journal = out.with_suffix(".jsonl")
    trace = tmp_path / "trace.log"
    env = dict(os.environ, RAILSTAB_STUDY_TRACE=str(trace))
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(out)], env=env,
                            start_new_session=True, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    k = 4
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            if journal.exists() and journal.read_text().count("\n") >= 1 + k:
                break
            if proc.poll() is not None:
                pytest.fail(f"the sweep ended before it was killed: {proc.stderr.read()!r}")
            time.sleep(0.01)
        else:
            pytest.fail("the sweep wrote no points in time")
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the script and its pool workers
        proc.wait()
    finished = _journal_points(journal)
    assert k <= len(finished) < VALUES.size, "killed too late to test a resume"
    done_before = {p["index"] for p in finished}
    traced_before = trace.read_text().count("\n")

    monkeypatch.setenv("RAILSTAB_STUDY_TRACE", str(trace))
    resumed = sweep("coach", GRID, "quasilinear", 0.003, executor="local", workers=2,
                    output=out, resume=True)
    assert resumed.reused == len(finished)
    assert resumed.computed == VALUES.size - len(finished)
    evaluated_after = [int(line.split()[1]) for line in
                       trace.read_text().splitlines()[traced_before:]]
    assert not done_before & set(evaluated_after), "a finished point was computed again"
    assert sorted(evaluated_after) == sorted(set(range(VALUES.size)) - done_before)

    clean = sweep("coach", GRID, "quasilinear", 0.003, executor="serial")
    assert_rows_close(stable_rows(resumed), stable_rows(clean))
    # the journal holds every point exactly once; the CSV is the complete table
    indices = [p["index"] for p in _journal_points(journal)]
    assert sorted(indices) == list(range(VALUES.size))
    assert out.read_text().count("\n") == 1 + VALUES.size


def test_resume_refuses_another_study_and_survives_a_cut_line(tmp_path):
    out = tmp_path / "s.csv"
    grid = {"contact.friction": [0.2, 0.25, 0.3]}
    first = sweep("bogie6", grid, "quasilinear", 0.004, executor="serial", output=out)
    journal = out.with_suffix(".jsonl")
    with pytest.raises(ValueError, match="belongs to another study"):
        sweep("bogie6", grid, "quasilinear", 0.005, executor="serial", output=out, resume=True)
    with pytest.raises(ValueError, match="belongs to another study"):
        sweep("bogie6", {"contact.friction": [0.2, 0.3]}, "quasilinear", 0.004,
              executor="serial", output=out, resume=True)
    # cut the last point in the middle of its line, as a kill during the write would
    text = journal.read_text()
    journal.write_text(text[: text.rstrip("\n").rfind("\n") + 1] + text.splitlines()[-1][:20])
    again = sweep("bogie6", grid, "quasilinear", 0.004, executor="serial", output=out,
                  resume=True)
    assert (again.reused, again.computed) == (2, 1)
    assert stable_rows(again) == stable_rows(first)
    assert journal.read_text().count("\n") == 4
