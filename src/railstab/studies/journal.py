"""The journal of a study: a JSON-lines file written as the points come in, for ``--resume``.

Line 1 is the header: ``{"railstab_study": KIND, "fingerprint": SHA256, "study": {...},
"railstab": VERSION, "created": ISO-8601}``; every further line is one finished point (its
row, as :func:`railstab.studies.points.evaluate_point` returns it). Each line is written and
flushed whole as soon as its point is done, so a study killed at any moment loses at most the
points that were running. The fingerprint is the SHA-256 of the canonical JSON of everything
that determines the results (validated parameters, swept keys and values, method settings):
resuming with anything changed is refused instead of mixing two studies.

One study at a time: the journal is locked (``fcntl.flock``, released when the process ends,
however it ends) from before its first byte is written until the study is over. A second
study started on the same journal is refused with one line, instead of interleaving its
points with the first one's. An interrupted study (Ctrl-C, SIGTERM) leaves a note on the
interrupt saying how many finished points the journal holds and that ``--resume`` continues.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

from .. import __version__

try:  # POSIX; elsewhere the journal is not locked
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

#: the study statuses of journals written before the one status vocabulary of every result
#: (:class:`railstab.analysis.status.Status`), read back in its words
LEGACY_STATUS = {"ok": "found", "stable": "stable_in_range", "unstable": "unstable_at_v_min"}


def _plain(obj: Any) -> Any:
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    if isinstance(obj, (tuple, set)):
        return list(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _finite(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def canonical_json(obj: Any) -> str:
    """Sorted keys, no spaces, exact float repr, NaN/inf as null: the same data, the same text."""
    plain = json.loads(json.dumps(obj, default=_plain))
    return json.dumps(_finite(plain), sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False)


def fingerprint(obj: Any) -> str:
    """SHA-256 (hex) of :func:`canonical_json`."""
    return hashlib.sha256(canonical_json(obj).encode("utf-8")).hexdigest()


def dumps_row(row: dict[str, Any]) -> str:
    return json.dumps(_finite(json.loads(json.dumps(row, default=_plain))), allow_nan=False)


class Journal:
    """Append-only journal of one study (see the module docstring)."""

    def __init__(self, path: Path, kind: str, study: dict[str, Any], fp: str,
                 resume: bool = False) -> None:
        self.path = Path(path)
        self.kind = kind
        self.fingerprint = fp
        self.rows: list[dict[str, Any]] = []
        self.resumed = False
        existed = self.path.exists()
        if self.path.is_dir():
            raise ValueError(f"-o/--output: the journal {self.path} is a directory")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            lock(fd, self.path)
            if resume and existed:
                self.rows = self._read(fd)
                self.resumed = True
                os.lseek(fd, 0, os.SEEK_END)
            else:
                header = {"railstab_study": kind, "fingerprint": fp, "railstab": __version__,
                          "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
                          "study": study}
                os.ftruncate(fd, 0)
                os.write(fd, (dumps_row(header) + "\n").encode("utf-8"))
            self._fh = os.fdopen(fd, "w", encoding="utf-8")
        except BaseException:
            os.close(fd)
            raise

    def _read(self, fd: int) -> list[dict[str, Any]]:
        os.lseek(fd, 0, os.SEEK_SET)
        chunks = []
        while chunk := os.read(fd, 1 << 20):
            chunks.append(chunk)
        raw = b"".join(chunks)
        end = raw.rfind(b"\n")
        if end < 0:
            raise ValueError(f"--resume: {self.path} has no header line (not a study journal)")
        try:
            text = raw[: end + 1].decode("utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"--resume: {self.path} is not a study journal (not UTF-8 text)"
                             ) from None
        lines = text.splitlines()
        try:
            header = json.loads(lines[0])
        except json.JSONDecodeError:
            raise ValueError(f"--resume: {self.path} does not start with a study header") \
                from None
        if not isinstance(header, dict):
            raise ValueError(f"--resume: {self.path} does not start with a study header")
        if end + 1 < len(raw):  # a line cut off by the interruption: drop it
            os.ftruncate(fd, end + 1)
        if header.get("railstab_study") != self.kind:
            raise ValueError(f"--resume: {self.path} is the journal of a "
                             f"{header.get('railstab_study')!r} study, not of a {self.kind!r} one")
        if header.get("fingerprint") != self.fingerprint:
            raise ValueError(f"--resume: {self.path} belongs to another study (its fingerprint "
                             f"{str(header.get('fingerprint'))[:12]} differs from "
                             f"{self.fingerprint[:12]}: model, parameters or method changed); "
                             "remove it or run without --resume")
        rows = []
        for n, line in enumerate(lines[1:], start=2):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                raise ValueError(f"--resume: {self.path}: line {n} is not valid JSON") from None
            if not isinstance(row, dict):
                raise ValueError(f"--resume: {self.path}: line {n} is not a point")
            if row.get("status") in LEGACY_STATUS:
                row["status"] = LEGACY_STATUS[row["status"]]
            rows.append(row)
        return rows

    def append(self, row: dict[str, Any]) -> None:
        self._fh.write(dumps_row(row) + "\n")
        self._fh.flush()
        self.rows.append(row)

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.close()

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, exc_type: Any, exc: BaseException | None, tb: Any) -> None:
        self.close()
        if isinstance(exc, KeyboardInterrupt):
            done = sum(1 for r in self.rows if "index" in r)
            exc.add_note(f"the journal {self.path} holds the {done} finished point"
                         f"{'' if done == 1 else 's'}; run the same command with --resume to "
                         "continue")


def lock(fd: int, path: Path) -> None:
    """Take the journal's exclusive lock, or refuse at once (another study holds it)."""
    if fcntl is None:  # pragma: no cover
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise ValueError(f"-o/--output: another study is writing the journal {path} now; wait "
                         "for it to end, or give another -o") from None


class NullJournal:
    """No file: keeps the rows in memory only."""

    resumed = False

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []

    def append(self, row: dict[str, Any]) -> None:
        self.rows.append(row)

    def close(self) -> None:
        pass

    def __enter__(self) -> NullJournal:
        return self

    def __exit__(self, *exc: Any) -> None:
        pass


def journal_path(output: Path) -> Path:
    """The journal beside an output file: ``results.csv`` -> ``results.jsonl``."""
    output = Path(output)
    return output if output.suffix == ".jsonl" else output.with_suffix(".jsonl")
