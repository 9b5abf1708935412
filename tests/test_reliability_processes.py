"""Issue 14, class 5: processes and clusters.

Real processes: a sweep on a local pool is started in a subprocess and sent SIGTERM (or the
terminal's Ctrl-C, SIGINT to its whole process group); it must stop its worker processes (none
survives it), print one line saying that the journal holds the finished points and that
``--resume`` continues, and print no worker traceback. A ``dask://`` address of something that
is not a Dask scheduler (an HTTP server) fails within the timeout, in one line.
"""

from __future__ import annotations

import http.server
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def command(*args: str) -> list[str]:
    return [sys.executable, "-m", "railstab.cli", *args]


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO / "src") + os.pathsep + env.get("PYTHONPATH", "")
    return env


def alive(pid: int) -> bool:
    """The process exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            state = fh.read().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state not in ("Z", "X")


def children(pid: int) -> set[int]:
    out: set[int] = set()
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as fh:
                out |= {int(p) for p in fh.read().split()}
    except FileNotFoundError:
        pass
    return out


def wait_for(condition, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def journal_points(path: Path) -> list[dict]:
    if not path.exists():
        return []
    lines = path.read_text().splitlines()[1:]
    rows = []
    for line in lines:
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:  # a line being written
            pass
    return rows


pytestmark = pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs /proc")

SWEEP = ("sweep", "bogie6", "--param", "springs.primary_*.stiffness.x=5e6:40e6:40",
         "--method", "fold", "--executor", "local", "--workers", "2")


@pytest.mark.parametrize(("sig", "group", "code", "word"), [
    (signal.SIGTERM, False, 143, "terminated"),
    (signal.SIGINT, True, 130, "interrupted"),
])
def test_an_interrupted_sweep_stops_its_pool_and_says_how_to_resume(tmp_path, sig, group, code,
                                                                    word):
    out = tmp_path / "map.csv"
    journal = tmp_path / "map.jsonl"
    proc = subprocess.Popen(command(*SWEEP, "-o", str(out)), cwd=tmp_path, env=environment(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        wait_for(lambda: len(journal_points(journal)) >= 2 or proc.poll() is not None, 240,
                 "two finished points")
        assert proc.poll() is None, proc.communicate()
        workers = {int(r["pid"]) for r in journal_points(journal)} | children(proc.pid)
        workers.discard(proc.pid)
        assert workers and all(alive(p) for p in workers if p in children(proc.pid))
        if group:
            os.killpg(proc.pid, sig)  # what a terminal's Ctrl-C does
        else:
            proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == code, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith(f"railstab: {word}; the journal {journal} holds the ")
    assert "finished point" in lines[0] and "--resume" in lines[0]
    assert "Traceback" not in err
    wait_for(lambda: not any(alive(p) for p in workers), 10, "the workers to end")
    assert not out.exists()  # the result is written only when the study is complete


def test_ctrl_c_during_bifurcation_prints_no_worker_traceback(tmp_path):
    proc = subprocess.Popen(command("bifurcation", "coach", "--speeds", "30:110:1m/s", "--time",
                                    "20s"), cwd=tmp_path, env=environment(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        wait_for(lambda: len(children(proc.pid)) >= 2 or proc.poll() is not None, 240,
                 "the worker processes")
        assert proc.poll() is None, proc.communicate()
        workers = children(proc.pid)
        time.sleep(3.0)  # the runs are going on in the workers
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert [ln for ln in err.splitlines() if ln.strip()] == ["railstab: interrupted"]
    wait_for(lambda: not any(alive(p) for p in workers), 10, "the workers to end")


# ------------------------------------------------------------------ dask addresses

class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep the test output clean
        pass


@pytest.fixture()
def http_server():
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield server.server_address[1]
    finally:
        server.shutdown()
        server.server_close()


def test_a_dask_address_that_is_not_a_scheduler_fails_within_the_timeout(http_server):
    pytest.importorskip("distributed")
    from railstab.numerics.executors import dask_client

    with pytest.raises(ValueError, match="no Dask scheduler answered at tcp://127.0.0.1"):
        dask_client(f"tcp://127.0.0.1:{http_server}", timeout=1.0)


def test_the_cli_says_so_in_one_line(cli, http_server):
    pytest.importorskip("distributed")
    code, _, err = cli("sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2",
                       "--executor", f"dask://127.0.0.1:{http_server}")
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines == [f"railstab: error: --executor: no Dask scheduler answered at "
                     f"tcp://127.0.0.1:{http_server} within 10 s (is it a scheduler's "
                     "address?)"]


def test_workers_of_a_pool_ignore_sigint():
    from railstab.numerics.executors import process_pool, terminate_pool

    pool = process_pool(1)
    try:
        handler = pool.submit(signal.getsignal, signal.SIGINT).result()
        assert handler == signal.SIG_IGN
    finally:
        procs = list(pool._processes.values())  # noqa: SLF001  (the pool's own processes)
        terminate_pool(pool)
    assert not any(p.is_alive() for p in procs)
