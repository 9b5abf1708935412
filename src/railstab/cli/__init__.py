"""Command-line interface: thin parse-call-draw wrappers, nothing physical here.

Every command module in this package registers its commands on :data:`app`. :func:`run`
turns every expected error (bad option, bad value, missing file, a file that cannot be
written) into one line on stderr and exit code 2, never a traceback; an interrupt (Ctrl-C, or
SIGTERM, which is handled like Ctrl-C) stops every worker process, prints one line (for a study,
saying that its journal holds the finished points and that ``--resume`` continues) and exits
with 130 (SIGINT) or 143 (SIGTERM). The guarantees are listed in ``docs/reliability.md``.

Each command imports its method, study and figures inside its function, when it runs: this is
what keeps ``railstab --help``, a bad option and the light commands from loading the methods,
Dask and matplotlib (``railstab._layers.DEFERRED``; nowhere else does the package import its own
modules inside a function).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Any

import typer

from . import assess as _assess  # noqa: F401
from . import chart as _chart  # noqa: F401
from . import compare as _compare  # noqa: F401
from . import contact as _contact  # noqa: F401  (registers commands)
from . import curving as _curving  # noqa: F401
from . import demo as _demo  # noqa: F401
from . import geometry as _geometry  # noqa: F401
from . import nonlinear as _nonlinear  # noqa: F401
from . import paper as _paper  # noqa: F401
from . import studies as _studies  # noqa: F401
from . import suspension as _suspension  # noqa: F401
from . import track as _track  # noqa: F401
from . import vehicle as _vehicle  # noqa: F401
from . import warmup as _warmup  # noqa: F401
from .app import app

__all__ = ["Interrupted", "Terminated", "app", "main", "run"]

#: the longest error line printed (a backstop: every message cuts the values it echoes)
MAX_MESSAGE = 400


class Interrupted(KeyboardInterrupt):
    """SIGINT (Ctrl-C), raised in the main thread and remembered by :func:`run` (Typer turns
    a ``KeyboardInterrupt`` into exit code 130 and drops it)."""


class Terminated(Interrupted):
    """SIGTERM, raised in the main thread so that it unwinds like Ctrl-C (pools stopped,
    journals closed with their note)."""


#: the interrupt of the command running now, once it has been raised
_RAISED: list[Interrupted] = []


def _on_signal(signum: int, frame: object) -> None:
    exc = Terminated() if signum == signal.SIGTERM else Interrupted()
    _RAISED.append(exc)
    raise exc


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    line = text.splitlines()[0] if text else type(exc).__name__
    return line if len(line) <= MAX_MESSAGE else line[: MAX_MESSAGE - 3] + "..."


def _interrupted(exc: BaseException) -> int:
    from ..numerics.executors import stop_pools

    cause: BaseException | None = exc
    while cause is not None and not isinstance(cause, KeyboardInterrupt):
        cause = cause.__cause__ or cause.__context__
    if _RAISED:
        cause = _RAISED[0]
        _RAISED.clear()  # handled once
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGINT):  # a second signal must not cut the cleanup
            signal.signal(sig, signal.SIG_IGN)
    stop_pools()
    terminated = isinstance(cause, Terminated)
    notes = list(getattr(cause, "__notes__", []) or [])
    what = "terminated" if terminated else "interrupted"
    print(f"railstab: {what}" + (f"; {'; '.join(notes)}" if notes else ""), file=sys.stderr)
    return 143 if terminated else 130


def run(argv: list[str] | None = None) -> int:
    """Run the CLI with ``argv``; return the exit code (0 ok, 1 failure, 2 bad input, 130
    interrupted, 143 terminated)."""
    previous = {}
    _RAISED.clear()
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGINT):
            previous[sig] = signal.signal(sig, _on_signal)
    try:
        code = _run(argv)
        if _RAISED:  # Typer returned 130 for it: say what happened, stop every worker
            return _interrupted(_RAISED[0])
        return code
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        _RAISED.clear()


def _repeated_option(argv: list[str]) -> None:
    """Refuse an option that takes one value and is given twice (``-o a.csv -o b.csv`` kept
    only the last, silently); options meant to repeat (``--set``, ``--param``) may."""
    command: Any = typer.main.get_command(app)  # typer's own click: duck-typed
    args = list(argv)
    while hasattr(command, "commands") and args and args[0] in command.commands:
        command = command.commands[args.pop(0)]
    if hasattr(command, "commands"):
        return
    names: dict[str, Any] = {}
    for param in command.params:
        if getattr(param, "param_type_name", "") == "option" and not param.multiple \
                and not getattr(param, "is_flag", False) and not getattr(param, "count", False):
            for opt in param.opts + param.secondary_opts:
                names[opt] = param
    seen: dict[int, list[str]] = {}
    skip = False
    for token in args:
        if token == "--":
            break
        if skip:  # the value of an option
            skip = False
            continue
        opt = token.split("=", 1)[0] if token.startswith("--") else token
        param = names.get(opt)
        if param is None:
            continue
        skip = "=" not in token
        seen.setdefault(id(param), []).append(token)
        if len(seen[id(param)]) > 1:
            label = "/".join(param.opts)
            raise ValueError(f"{label}: given {len(seen[id(param)])} times; it takes one value "
                             "(only the last would be used): give it once")


def _run(argv: list[str] | None) -> int:
    try:
        _repeated_option(list(sys.argv[1:] if argv is None else argv))
        result = app(args=argv, prog_name="railstab", standalone_mode=False)
    except typer.Exit as exc:
        return int(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt) as exc:
        return _interrupted(exc)
    except typer.TyperException as exc:  # usage errors: unknown option, bad value, ...
        if type(exc).__name__ == "NoArgsIsHelpError":
            return 0
        print(f"railstab: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except (ValueError, OSError) as exc:  # bad input; a file that cannot be read or written
        print(f"railstab: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except MemoryError:
        print("railstab: error: out of memory (a limit of docs/reliability.md missed this "
              "request: please report it)", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: one line, unless asked for the traceback
        if os.environ.get("RAILSTAB_TRACEBACK"):
            raise
        print(f"railstab: internal error: {type(exc).__name__}: {_one_line(exc)} (a bug: "
              "please report it; RAILSTAB_TRACEBACK=1 shows the traceback)", file=sys.stderr)
        return 1
    return result if isinstance(result, int) else 0


def main() -> None:
    """Console entry point."""
    sys.exit(run())
