"""Issue 14, class 3: files are atomic, checked first, never clobbered.

Every output is written to a temporary file in the same folder and renamed over the target, so
a failed write (here: a full disk, a real 64 KiB tmpfs when the tests may mount one, else an
equivalent injected ENOSPC) leaves the old file as it was; every output path and extension is
checked before any computation; a write error is one line naming the path, exit code 2; two
studies on one journal are refused.
"""

from __future__ import annotations

import errno
import os
import subprocess
import uuid
from pathlib import Path

import pytest

from railstab.records import OutputError, atomic_open, write_csv, write_text

OLD = "old content, must survive\n"


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


def leftovers(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if p.name.endswith(".part")]


# ------------------------------------------------------------------ the atomic writer itself

def test_a_failing_writer_leaves_the_old_file(tmp_path):
    target = tmp_path / "t.csv"
    target.write_text(OLD)
    with pytest.raises(RuntimeError):
        with atomic_open(target) as fh:
            fh.write("half a row")
            raise RuntimeError("the computation of the rows failed")
    assert target.read_text() == OLD
    assert not leftovers(tmp_path)


def test_a_disk_full_during_the_write_is_one_line_naming_the_path(tmp_path, monkeypatch):
    target = tmp_path / "t.csv"
    target.write_text(OLD)

    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OutputError) as info:
        write_csv(target, [{"a": 1.0}] * 1000)
    assert str(info.value) == f"{target}: cannot write (No space left on device)"
    assert target.read_text() == OLD
    assert not leftovers(tmp_path)


def test_a_permission_error_at_the_rename_is_one_line(tmp_path, monkeypatch):
    target = tmp_path / "page.html"
    target.write_text(OLD)

    def denied(src, dst):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(os, "replace", denied)
    with pytest.raises(OutputError, match=r"page.html: cannot write \(Permission denied\)"):
        write_text(target, "<html></html>")
    assert target.read_text() == OLD


def test_a_rewritten_file_keeps_its_permissions(tmp_path):
    target = tmp_path / "keep.txt"
    target.write_text(OLD)
    target.chmod(0o640)
    write_text(target, "new\n")
    assert target.read_text() == "new\n"
    assert target.stat().st_mode & 0o777 == 0o640


# ------------------------------------------------------------------ a real full disk

@pytest.fixture()
def full_disk(tmp_path):
    """A 64 KiB tmpfs, filled up to about 4 KiB (skip when it cannot be mounted)."""
    mount = tmp_path / "small"
    mount.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)],
                          capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    try:
        (mount / "t.csv").write_text(OLD)
        with open(mount / "filler", "wb") as fh:
            try:
                fh.write(b"x" * (64 * 1024 - 8 * 1024))
            except OSError:
                pass
        yield mount
    finally:
        subprocess.run(["umount", str(mount)], check=False)


def test_contact_table_on_a_full_disk_keeps_the_old_file(cli, full_disk):
    target = full_disk / "t.csv"
    code, _, err = cli("contact-table", "S1002", "60E1", "-o", str(target))
    assert code == 2
    line = one_error_line(err)
    assert str(target) in line and "No space left on device" in line
    assert target.read_text() == OLD
    assert not leftovers(full_disk)


def test_eigen_and_its_figure_on_a_full_disk_keep_the_old_files(cli, full_disk):
    target = full_disk / "t.csv"
    code, _, err = cli("eigen", "bogie6", "--speeds", "100:300:2km/h", "-o", str(target))
    assert code == 2 and str(target) in one_error_line(err)
    assert target.read_text() == OLD
    figure = full_disk / "t.png"
    code, _, err = cli("eigen", "bogie6", "--speeds", "100:300:2km/h", "--plot", str(figure))
    assert code == 2 and str(figure) in one_error_line(err)
    assert not figure.exists() and not leftovers(full_disk)


# ------------------------------------------------------------------ checked before any work

@pytest.fixture()
def no_work(monkeypatch):
    """Make every computation of the commands below fail loudly if it is reached."""
    import railstab.analysis.linear as linear
    import railstab.analysis.nonlinear as nonlinear
    import railstab.geometry as geometry

    def reached(*args, **kwargs):
        raise AssertionError("the computation started before the outputs were checked")

    monkeypatch.setattr(linear, "eigen_sweep", reached)
    monkeypatch.setattr(nonlinear, "simulate", reached)
    monkeypatch.setattr(geometry, "make_contact_table", reached)


@pytest.mark.parametrize(("args", "option"), [
    (["eigen", "bogie6", "-o", "{d}/k.csv", "--plot", "{d}/e.docx"], "--plot"),
    (["eigen", "bogie6", "-o", "{d}/k.txt"], "-o/--output"),
    (["simulate", "bogie6", "--speed", "216", "-o", "{d}/k.csv", "--plot", "{d}/r.pdf"],
     "--plot"),
    (["contact-table", "S1002", "60E1", "-o", "{d}/k.csv", "--plot", "{d}/p.jpg"], "--plot"),
    (["contact-table", "S1002", "60E1", "-o", "{d}/missing/t.csv"], "-o/--output"),
    (["simulate", "bogie6", "--speed", "216", "-o", "{d}/k.csv", "--plot", "{d}/k.csv"],
     "--plot"),
    (["creep-curve", "-o", "{d}/c.png", "--csv", "{d}/c.json"], "--csv"),
    (["report", "bogie6", "-o", "{d}/r.pdf"], "-o/--output"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2", "-o", "{d}/s.xlsx"],
     "-o/--output"),
    (["show", "bogie6", "--yaml", "-o", "{d}/b.txt"], "-o/--output"),
])
def test_outputs_are_checked_before_any_work(cli, tmp_path, no_work, args, option):
    keep = tmp_path / "k.csv"
    keep.write_text(OLD)
    code, _, err = cli(*[a.format(d=tmp_path) for a in args])
    assert code == 2
    assert one_error_line(err).startswith(f"railstab: error: {option}")
    assert keep.read_text() == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv"]


def test_a_missing_folder_is_named(cli, tmp_path):
    code, _, err = cli("eigen", "bogie6", "-o", str(tmp_path / "nope" / "k.csv"))
    assert code == 2
    assert "the folder" in one_error_line(err) and "nope" in err


# ------------------------------------------------------------------ one study per journal

def test_a_second_study_on_a_locked_journal_is_refused(tmp_path):
    from railstab.studies.journal import Journal

    path = tmp_path / "s.jsonl"
    with Journal(path, "sweep", {"a": 1}, "f" * 64):
        with pytest.raises(ValueError, match="another study is writing the journal"):
            Journal(path, "sweep", {"a": 1}, "f" * 64)
        with pytest.raises(ValueError, match="another study is writing the journal"):
            Journal(path, "sweep", {"a": 1}, "f" * 64, resume=True)
    with Journal(path, "sweep", {"a": 1}, "f" * 64, resume=True) as again:  # free again
        assert again.resumed


def test_the_cli_refuses_a_study_whose_journal_is_in_use(cli, tmp_path):
    import fcntl

    out = tmp_path / "map.csv"
    journal = tmp_path / "map.jsonl"
    journal.write_text("")
    with open(journal, "a") as other:  # another process' study, as far as flock can tell
        fcntl.flock(other, fcntl.LOCK_EX | fcntl.LOCK_NB)
        code, _, err = cli("sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2",
                           "--method", "linear", "--executor", "serial", "-o", str(out))
    assert code == 2
    assert "another study is writing the journal" in one_error_line(err)
    assert not out.exists()


def test_a_binary_journal_is_refused_in_one_line(cli, tmp_path):
    out = tmp_path / "map.csv"
    (tmp_path / "map.jsonl").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00" + uuid.uuid4().bytes)
    code, _, err = cli("sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2",
                       "--method", "linear", "--executor", "serial", "-o", str(out),
                       "--resume")
    assert code == 2
    line = one_error_line(err)
    assert "--resume" in line and "map.jsonl" in line and "not UTF-8" in line
