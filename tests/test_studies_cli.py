"""The study commands: results and files, and bad input as one line with exit code 2."""

import csv

import pytest

from railstab.studies.sweep import sweep


def _error_line(err):
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error: ")
    return lines[0]


@pytest.mark.parametrize("args,match", [
    (["sweep", "bogie6", "--param", "springs.nope.stiffness.x=1:2:3"], "unknown key"),
    (["sweep", "bogie6", "--param", "contact.friction=0.4:0.2:3"], "reversed range"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:0"], "empty"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--executor",
      "dask://127.0.0.1:1"], "cannot reach the Dask scheduler"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--executor", "cloud"],
     "--executor"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--resume"], "--resume"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.4:3", "--method", "linear",
      "--amplitude", "3mm"], "--amplitude"),
    (["sensitivity", "bogie6", "--param", "contact.nope"], "unknown key"),
    (["sensitivity", "bogie6", "--step", "80%"], "relative step"),
    (["optimise", "bogie6", "--param", "contact.friction=0.5:0.1"], "reversed"),
    (["optimise", "bogie6", "--param", "contact.friction=0.1:0.5", "--constraint",
      "contact.friction = 1"], "--constraint"),
    (["report", "bogie6", "-o", "report.pdf"], ".html"),
])
def test_bad_input_is_one_line_and_exit_2(cli, args, match, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    trace = tmp_path / "trace.log"
    monkeypatch.setenv("RAILSTAB_STUDY_TRACE", str(trace))
    code, _, err = cli(*args)
    assert code == 2
    assert match in _error_line(err)
    assert not trace.exists()  # nothing was computed


def test_sweep_command_writes_what_the_api_computes(cli, tmp_path):
    out, fig = tmp_path / "w.csv", tmp_path / "w.png"
    code, stdout, err = cli("sweep", "wickens", "--param", "contact.conicity=0.1:0.3:3",
                            "--method", "linear", "--executor", "serial", "-o", str(out),
                            "--plot", str(fig))
    assert code == 0, err
    assert "3 found" in stdout
    rows = list(csv.DictReader(out.open()))
    api = sweep("wickens", {"contact.conicity": [0.1, 0.2, 0.3]}, "linear", executor="serial")
    assert [float(r["critical_speed_ms"]) for r in rows] == [r["critical_speed_ms"]
                                                            for r in api.rows()]
    assert fig.stat().st_size > 5_000
    code, stdout, _ = cli("sweep", "wickens", "--param", "contact.conicity=0.1:0.3:3",
                          "--method", "linear", "--executor", "serial", "-o", str(out),
                          "--resume")
    assert code == 0 and "0 computed, 3 from the journal" in stdout


def test_sensitivity_and_optimise_commands(cli, tmp_path):
    out, fig = tmp_path / "s.csv", tmp_path / "s.png"
    code, stdout, err = cli("sensitivity", "bogie6", "--method", "linear", "--param",
                            "springs.primary_*.stiffness.x", "--param", "contact.conicity",
                            "--executor", "serial", "-o", str(out), "--plot", str(fig))
    assert code == 0, err
    rows = list(csv.DictReader(out.open()))
    assert [r["rank"] for r in rows] == ["1", "2"]
    assert fig.stat().st_size > 5_000
    d = tmp_path / "opt"
    code, stdout, err = cli("optimise", "bogie6", "--param",
                            "springs.primary_*.stiffness.x=2e6:3e7", "--objective", "linear",
                            "--maxiter", "2", "--popsize", "4", "--executor", "serial",
                            "-o", str(d))
    assert code == 0, err
    assert {p.name for p in d.iterdir()} >= {"journal.jsonl", "history.csv", "result.json",
                                             "best.yaml", "optimisation.png"}
    assert "best" in stdout


def test_report_command(cli, tmp_path):
    out = tmp_path / "r.html"
    code, stdout, err = cli("report", "wickens", "-o", str(out), "--no-nonlinear")
    assert code == 0, err
    assert out.read_text().startswith("<!DOCTYPE html>")
