"""Where independent tasks run: any ``concurrent.futures.Executor`` (no physics here).

- :class:`SerialExecutor`: every task at once in the calling process (tests, debugging, and the
  inner searches of a study that is itself parallel).
- :func:`process_pool`: a started local process pool (the one factory of every pool). On Linux
  the workers are forked from the calling process when it runs no other thread (they inherit
  its imports, its compiled code and its cached contact tables, and a script needs no
  ``if __name__ == "__main__"`` guard); with other threads running (a Dask client, say)
  forking is unsafe, and the ``forkserver`` method is used instead (``preload`` modules
  imported once by the server; a script then needs the guard).
- :func:`shared_pool`: the process pool shared by every search of this process, created on
  first use and reused (compiling the integrator for a right-hand side costs about 3 s in a
  fresh process, so workers must be reused); its ``initializer`` runs in the parent first, so
  that forked workers inherit what it compiled.
- :func:`submit_all` (results in order) and :func:`run_tasks` (results as they finish).
- :func:`study_executor` turns what the user gave into an executor for the duration of a study:

  - ``None`` or ``"local"``: a :func:`process_pool` over the machine's cores (``workers`` to
    choose), all workers started at once, before any progress display, and reused for every
    point (a fresh worker costs about a second: imports, compiled kernels from numba's cache,
    the contact table of real profiles);
  - ``"serial"``: a plain loop in the calling process;
  - ``"dask://HOST:PORT"`` (or ``"tcp://HOST:PORT"``): a ``dask.distributed.Client`` connected
    to that scheduler (an unreachable scheduler is a ``ValueError`` before any work starts);
  - a ``dask.distributed.Client``: its ``get_executor()``;
  - any other ``concurrent.futures.Executor``: used as it is and left open.

  Executors created there are shut down at the end of the study; those given are not.

A ``dask.distributed.Client`` also works where an executor is taken: only ``submit`` and
``Future.result`` are used.

Interrupts: the workers of every pool made here ignore SIGINT (a Ctrl-C in a terminal goes to
the whole process group; the calling process alone handles it, so no worker prints a
``KeyboardInterrupt`` traceback). When the calling process is interrupted (SIGINT, or SIGTERM
turned into an exception by the CLI), :func:`study_executor` terminates the workers of its
pool instead of waiting for the running tasks, and :func:`stop_pools` terminates every pool
still alive (the CLI calls it on any interrupt), so that no worker outlives the command.
"""

from __future__ import annotations

import functools
import multiprocessing
import os
import signal
import socket
import sys
import threading
import weakref
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from typing import Any

from .. import limits


class SerialExecutor(Executor):
    """An executor that runs every task at once in the calling process."""

    _max_workers = 1

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001  (delivered through the future)
            future.set_exception(exc)
        return future


def _ready() -> int:
    return os.getpid()


_BLAS_SYMBOLS = ("openblas_set_num_threads", "scipy_openblas_set_num_threads64_",
                 "scipy_openblas_set_num_threads", "openblas_set_num_threads64_",
                 "MKL_Set_Num_Threads")
_BLAS_LIMITED = False


def single_threaded_blas() -> None:
    """Limit the BLAS libraries loaded in this process to one thread (once per process).

    Called in the worker processes of a study: the points run in parallel, and each worker's
    BLAS threads would compete with the other workers for the same cores (on 2 cores, two
    workers with 2-thread OpenBLAS run *slower* per point than one). The eigenproblems of a
    vehicle are small; one thread loses nothing. Linux (``/proc/self/maps``) only; elsewhere
    set ``OPENBLAS_NUM_THREADS=1`` for the workers.
    """
    global _BLAS_LIMITED
    if _BLAS_LIMITED:
        return
    _BLAS_LIMITED = True
    import ctypes

    try:
        with open("/proc/self/maps") as fh:
            libs = {line.split()[-1] for line in fh if ".so" in line
                    and ("blas" in line.lower() or "mkl" in line.lower())}
    except OSError:
        return
    for lib in sorted(libs):
        try:
            handle = ctypes.CDLL(lib)
        except OSError:
            continue
        for name in _BLAS_SYMBOLS:
            fn = getattr(handle, name, None)
            if fn is not None:
                fn(1)
                break


def parse_executor(spec: str) -> tuple[str, str | None]:
    """``"local"``, ``"serial"``, ``"dask://H:P"`` -> (kind, address); checks the text."""
    text = str(spec).strip()
    if text in ("local", "serial"):
        return text, None
    for scheme in ("dask://", "tcp://", "tls://"):
        if text.startswith(scheme):
            rest = text[len(scheme):]
            host, _, port = rest.rpartition(":")
            if not host or not port.isdigit() or not 0 < int(port) < 65536:
                raise ValueError(f"--executor: expected {scheme}HOST:PORT, got {spec!r}")
            return "dask", ("tls://" if scheme == "tls://" else "tcp://") + rest
    raise ValueError(f"--executor: must be local, serial or dask://HOST:PORT; got {spec!r}")


def _worker_start(initializer: Callable[[], Any] | None = None,
                  parent: int | None = None) -> None:
    """Start of every pool worker: ignore SIGINT (the parent handles interrupts and terminates
    the workers), die at once on SIGTERM (whatever handler the parent had when it forked),
    then the pool's own initializer."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent(parent)
    if initializer is not None:
        initializer()


def _die_with_parent(parent: int | None = None) -> None:
    """Linux: have the kernel send this worker SIGTERM when its parent ends, however it ends
    (a SIGKILL of the command left 5,551 orphan workers); elsewhere nothing. ``parent``: the
    pid the worker was forked from, when known (a parent that ended before the request took
    effect is then seen: the worker ends at once)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        expected = os.getppid() if parent is None else parent
        libc.prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG
        if os.getppid() != expected:  # the parent ended before the request took effect
            os._exit(0)
    except (OSError, AttributeError):  # pragma: no cover - no libc
        pass


def check_workers(workers: int | None, points: int | None = None) -> int:
    """The number of worker processes to start for ``workers`` (default: the cores).

    More than :data:`railstab.limits.MAX_WORKERS_PER_CORE` times the cores is refused
    (``--workers 10000`` spawned thousands of processes for a 2-point sweep); with ``points``
    the count is also cut to the number of points, since more workers than tasks only cost
    their start.
    """
    cores = os.cpu_count() or 1
    if workers is None:
        n = cores
    else:
        if isinstance(workers, bool) or int(workers) != workers:
            raise ValueError(f"--workers: must be a whole number, got {workers!r}")
        n = int(workers)
        if n < 1:
            raise ValueError(f"--workers: must be >= 1, got {workers!r}")
        cap = limits.MAX_WORKERS_PER_CORE * cores
        if n > cap:
            raise ValueError(f"--workers: {n:,} is more than {limits.MAX_WORKERS_PER_CORE} "
                             f"per core ({cap} on this machine's {cores} cores); the points "
                             "would only wait for each other")
    if points is not None:
        n = max(1, min(n, int(points)))
    return n


@contextmanager
def _signals_deferred() -> Iterator[list[int]]:
    """Hold SIGINT and SIGTERM while the body runs (in the main thread): the signals that came
    are listed, and delivered again once the old handlers are back. Starting worker processes
    is thus never cut half-way (a Ctrl-C during the spawn printed a traceback)."""
    if threading.current_thread() is not threading.main_thread():
        yield []
        return
    came: list[int] = []
    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        previous[sig] = signal.signal(sig, lambda signum, frame: came.append(signum))
    try:
        yield came
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


#: every process pool made by :func:`process_pool` and still referenced
_POOLS: weakref.WeakSet[ProcessPoolExecutor] = weakref.WeakSet()


def terminate_pool(pool: Executor) -> None:
    """Stop a process pool now: cancel its queued tasks and terminate its worker processes
    (SIGTERM, then SIGKILL after 5 s), without waiting for the running tasks. Other
    executors are shut down without waiting."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for p in procs:
        try:
            if p.is_alive():
                p.terminate()
        except (OSError, ValueError, AttributeError):
            pass
    try:
        pool.shutdown(wait=False, cancel_futures=True)
    except Exception:  # noqa: BLE001  (a broken pool: its workers are gone already)
        pass
    for p in procs:
        try:
            p.join(timeout=5.0)
            if p.is_alive():
                p.kill()
                p.join(timeout=1.0)
        except (OSError, ValueError, AttributeError, AssertionError):
            pass


def stop_pools() -> None:
    """Terminate every process pool of this process that is still alive (the shared pool
    included, which is made anew on its next use)."""
    global _SHARED
    for pool in list(_POOLS):
        terminate_pool(pool)
    if _SHARED is not None and not isinstance(_SHARED, SerialExecutor):
        terminate_pool(_SHARED)
    _SHARED = None


def process_pool(workers: int | None = None, *, initializer: Callable[[], Any] | None = None,
                 preload: Sequence[str] = ()) -> ProcessPoolExecutor:
    """A started process pool with ``workers`` processes (default: the machine's cores).

    ``initializer`` runs in every worker at its start (after the worker has set SIGINT to be
    ignored); ``preload`` names the modules that a ``forkserver`` imports once (see the module
    docstring for the start method).
    """
    n = check_workers(workers)
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        method = "fork"
    else:
        method = "forkserver" if "forkserver" in methods else "spawn"
    ctx = multiprocessing.get_context(method)
    if method == "forkserver" and preload:
        ctx.set_forkserver_preload(list(preload))
    with _signals_deferred() as came:
        parent = os.getpid() if method == "fork" else None  # forkserver: the server's child
        pool = ProcessPoolExecutor(max_workers=n, mp_context=ctx,
                                   initializer=functools.partial(_worker_start, initializer,
                                                                 parent))
        _POOLS.add(pool)
        try:
            for f in [pool.submit(_ready) for _ in range(n)]:
                f.result()
        except BaseException:
            terminate_pool(pool)
            raise
        if came:
            terminate_pool(pool)
    if came:  # delivered now, to the handlers of the caller (the CLI: exit 130 or 143)
        signal.raise_signal(came[0])
        raise KeyboardInterrupt  # pragma: no cover - a handler that did not raise
    return pool


_SHARED: Executor | None = None


def shared_pool(workers: int | None = None,
                initializer: Callable[[], Any] | None = None) -> Executor:
    """The process pool shared by every search of this process (created on first use).

    ``workers`` defaults to the number of cores; one core gives a :class:`SerialExecutor`.
    The workers are started here, before any progress display exists (forking a process with
    running threads is unsafe). ``initializer`` (e.g. compiling a right-hand side) runs once in
    the calling process first, so that forked workers inherit its result, and in every worker
    at its start (for the other start methods). Later calls return the same pool, whatever
    their arguments.
    """
    global _SHARED
    if _SHARED is None:
        n = workers or os.cpu_count() or 1
        if initializer is not None:
            initializer()
        _SHARED = SerialExecutor() if n <= 1 else process_pool(n, initializer=initializer)
    return _SHARED


def submit_all(executor: Executor, fn: Callable[..., Any], arguments: Iterable[tuple],
               on_result: Callable[[Any], None] | None = None) -> list[Any]:
    """Submit ``fn(*args)`` for every ``args`` at once; the results in the same order
    (``on_result(result)`` called for each, in that order)."""
    futures = [executor.submit(fn, *args) for args in arguments]
    out = []
    for f in futures:
        res = f.result()
        out.append(res)
        if on_result is not None:
            on_result(res)
    return out


def probe_scheduler(address: str, timeout: float = 10.0) -> dict[str, Any]:
    """Ask ``address`` who it is, in the Dask protocol, within ``timeout`` [s] in all
    (connection, handshake and reply): its ``identity`` if it is a Dask scheduler.

    Raises ``ValueError`` (one line) when nothing answers in time or the answer is not a
    scheduler's: an HTTP server, say, accepts the connection and then never replies in the
    Dask protocol, which a plain ``Client`` would wait on past its own timeout.
    """
    import asyncio

    from distributed.comm import connect

    async def ask() -> Any:
        comm = await connect(address, timeout=timeout)
        box["connected"] = True
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    box: dict[str, Any] = {}

    def target() -> None:
        try:  # in a thread with its own event loop, whatever loop the caller runs
            box["reply"] = asyncio.run(asyncio.wait_for(ask(), timeout))
        except BaseException as exc:  # noqa: BLE001  (reported below)
            box["error"] = exc

    thread = threading.Thread(target=target, name="railstab-dask-probe", daemon=True)
    thread.start()
    thread.join(timeout + 2.0)
    if thread.is_alive() or isinstance(box.get("error"), (TimeoutError, asyncio.TimeoutError)):
        raise ValueError(f"--executor: no Dask scheduler answered at {address} within "
                         f"{timeout:g} s (is it a scheduler's address?)")
    if "error" in box:
        exc = box["error"]
        text = str(exc).strip().splitlines()
        if box.get("connected") or _accepts(address, timeout):  # it took the connection, and
            # its answer made no sense (a length header of 2.82 EiB, a frame cut short, ...)
            raise ValueError(f"--executor: {address} answered, but not in the Dask protocol "
                             f"(its reply could not be read: {type(exc).__name__}); is it a "
                             "scheduler's address?")
        raise ValueError(f"--executor: cannot reach the Dask scheduler at {address} "
                         f"({text[0] if text else type(exc).__name__})")
    reply = box.get("reply")
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise ValueError(f"--executor: {address} answered, but not as a Dask scheduler")
    return reply


def _accepts(address: str, timeout: float) -> bool:
    """Something accepts a TCP connection at ``address`` (``tcp://HOST:PORT``)."""
    host, _, port = address.split("://", 1)[-1].rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=min(timeout, 5.0)).close()
    except (OSError, ValueError):
        return False
    return True


def dask_client(address: str, timeout: float = 10.0):
    """A ``dask.distributed.Client`` connected to ``address``; ``ValueError`` (one line)
    if nothing answers, or something that is not a Dask scheduler, within ``timeout`` [s]."""
    try:
        from distributed import Client
    except ImportError:
        raise ValueError("--executor dask://...: dask.distributed is not installed "
                         "(pip install 'railstab[dask]')") from None
    host, _, port = address.split("://", 1)[1].rpartition(":")
    try:  # a refused connection or an unknown host: say so at once, not after the timeout
        socket.create_connection((host.strip("[]"), int(port)), timeout=min(timeout, 5.0)).close()
    except OSError as exc:
        raise ValueError(f"--executor: cannot reach the Dask scheduler at {address} "
                         f"({exc.strerror or exc})") from None
    probe_scheduler(address, timeout)
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        text = str(exc).strip().splitlines()
        raise ValueError(f"--executor: cannot reach the Dask scheduler at {address} "
                         f"({text[0] if text else type(exc).__name__})") from None


def _is_dask_client(obj: Any) -> bool:
    return hasattr(obj, "get_executor") and hasattr(obj, "scheduler_info") \
        and not isinstance(obj, Executor)


@contextmanager
def study_executor(executor: Any = None, workers: int | None = None,
                   connect_timeout: float = 10.0, *, preload: Sequence[str] = (),
                   points: int | None = None) -> Iterator[Executor]:
    """An executor for one study (see the module docstring); cleaned up on exit.

    ``preload``: modules a ``forkserver`` pool imports once (see :func:`process_pool`);
    ``points``: the study's tasks, which bound the local pool's size (:func:`check_workers`).
    """
    if workers is not None:
        workers = check_workers(workers, points)
    if isinstance(executor, Executor):
        yield executor
        return
    if _is_dask_client(executor):
        ex = executor.get_executor(pure=False)
        ex._railstab_client = executor
        yield ex
        return
    kind, address = parse_executor("local" if executor is None else executor)
    if kind == "serial":
        yield SerialExecutor()
        return
    if kind == "local":
        pool = process_pool(workers if workers is not None else check_workers(None, points),
                            preload=preload)
        try:
            yield pool
        except BaseException:  # an interrupt or an error: stop the workers, do not wait
            terminate_pool(pool)
            raise
        pool.shutdown(wait=True, cancel_futures=True)
        return
    client = dask_client(address, connect_timeout)
    ex = client.get_executor(pure=False)
    ex._railstab_client = client
    try:
        yield ex
    finally:
        ex.shutdown(wait=False)
        client.close()


def n_workers(executor: Executor) -> int:
    """Tasks that ``executor`` runs at once (a Dask client or its executor: the cluster's
    total threads)."""
    client = executor if hasattr(executor, "nthreads") else (
        getattr(executor, "_railstab_client", None) or getattr(executor, "_client", None))
    if client is not None and hasattr(client, "nthreads"):
        try:
            return max(1, int(sum(client.nthreads().values())))
        except Exception:  # noqa: BLE001
            return 1
    return int(getattr(executor, "_max_workers", None) or os.cpu_count() or 1)


def describe(executor: Executor) -> str:
    """A short name of ``executor`` for a study's record (``serial``, ``local pool (2
    processes)``, ``dask tcp://... (4 threads)``)."""
    client = getattr(executor, "_railstab_client", None)
    if client is not None:
        return f"dask {getattr(client.scheduler, 'address', '?')} ({n_workers(executor)} threads)"
    if isinstance(executor, SerialExecutor):
        return "serial"
    if isinstance(executor, ProcessPoolExecutor):
        return f"local pool ({n_workers(executor)} processes)"
    return type(executor).__name__


def run_tasks(executor: Executor, fn: Callable[[Any], dict[str, Any]], tasks: Iterable[Any],
              on_result: Callable[[Any, dict[str, Any]], None]) -> None:
    """Submit ``fn(task)`` for every task, call ``on_result(task, row)`` as each finishes.

    A serial executor runs them one by one (results stream as they come, as in the pool). On
    an interrupt the tasks not yet started are cancelled before the exception goes on.
    """
    tasks = list(tasks)
    if isinstance(executor, SerialExecutor):
        for task in tasks:
            on_result(task, fn(task))
        return
    pending: dict[Future, Any] = {}
    try:
        for task in tasks:
            pending[executor.submit(fn, task)] = task
        while pending:
            done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
            for f in done:
                task = pending.pop(f)
                on_result(task, f.result())
    except BaseException:
        for f in pending:
            f.cancel()
        raise
