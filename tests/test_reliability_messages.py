"""Issue 14, class 6: messages name the option or file; the Python API names the argument;
progress bars; one rule for bare numbers on length options (the unit is required)."""

from __future__ import annotations

import pytest
import typer.main

import railstab
from railstab.cli.app import app


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


@pytest.mark.parametrize(("args", "needles"), [
    (["eigen", "bogie6", "--speeds", "100km/h,30m/s"],
     ["--speeds", "one unit at the end applies to every value", "'100km/h'"]),
    (["conicity", "S1002", "60E1", "--gauge", "1000mm"], ["--gauge", "--flange-back"]),
    (["contact-table", "S1002", "60E1", "-o", "t.csv", "--radius", "-5mm"], ["--radius"]),
    (["critical", "nowhere.yaml"], ["model: 'nowhere.yaml'"]),
])
def test_messages_name_the_option(cli, tmp_path, monkeypatch, args, needles):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(*args)
    assert code == 2
    line = one_error_line(err)
    for needle in needles:
        assert needle in line, line
    assert "could not convert" not in line


def test_hertz_without_arguments_names_only_its_own_options(cli):
    code, _, err = cli("hertz")
    assert code == 2
    line = one_error_line(err)
    assert "--A/--B" in line and "--wheel-radius/--rail-radius" in line
    assert "--a/--b" not in line  # hertz has no --a/--b
    hertz = typer.main.get_command(app).commands["hertz"]
    options = {o for p in hertz.params for o in p.opts}
    assert "--a" not in options


def test_the_api_names_its_arguments():
    with pytest.raises(ValueError, match=r"model: must be a built-in name .* got list \[1, 2\]"):
        railstab.load([1, 2])
    with pytest.raises(ValueError, match=r"overrides: each must be a 'KEY=VALUE' string, got "
                                         r"int 3"):
        railstab.load("bogie6", [3])
    # a single override string is one override (not its characters)
    assert railstab.load("bogie6", "contact.friction=0.3").params["contact"]["friction"] == 0.3


# ------------------------------------------------------------------ the rule for lengths

#: every length option of the command line, with a command that takes it
LENGTH_OPTIONS = [
    ("conicity", ["S1002", "60E1"], "--gauge"), ("conicity", ["S1002", "60E1"], "--radius"),
    ("conicity", ["S1002", "60E1"], "--flange-back"),
    ("conicity", ["S1002", "60E1"], "--radius-right"),
    ("conicity", ["S1002", "60E1"], "--step"), ("conicity", ["S1002", "60E1"], "--y-max"),
    ("conicity", ["S1002", "60E1"], "--amplitude"),
    ("contact-table", ["S1002", "60E1", "-o", "t.csv"], "--smoothing"),
    ("critical", ["bogie6"], "--clearance"),
    ("critical", ["bogie6", "--method", "quasilinear"], "--amplitude"),
    ("critical", ["bogie6", "--method", "nonlinear"], "--perturbation"),
    ("simulate", ["bogie6", "--speed", "180"], "--irregularity"),
    ("simulate", ["bogie6", "--speed", "180", "--irregularity", "1mm"], "--wavelength"),
    ("bifurcation", ["bogie6"], "--small"), ("compare", ["bogie6"], "--clearances"),
    ("clearance-sweep", ["bogie6"], "--margin"),
    ("sweep", ["bogie6", "--param", "contact.friction=0.2:0.3:2"], "--amplitude"),
    ("element-loop", ["coach_yd", "--element", "yaw_damper_frame1"], "--amplitude"),
    ("hertz", ["--rail-radius", "300mm"], "--wheel-radius"),
    ("creep", ["--b", "5mm"], "--a"),
]


@pytest.mark.parametrize(("cmd", "base", "option"), LENGTH_OPTIONS)
def test_a_bare_number_on_a_length_option_is_refused(cli, tmp_path, monkeypatch, cmd, base,
                                                     option):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(cmd, *base, option, "0.46")
    assert code == 2
    line = one_error_line(err)
    assert line.startswith(f"railstab: error: {option}: give a unit"), line
    assert "lengths need a unit" in line


@pytest.mark.parametrize(("cmd", "option"), sorted({(c, o) for c, _, o in LENGTH_OPTIONS}))
def test_every_length_option_says_it_needs_its_unit(cmd, option):
    command = typer.main.get_command(app).commands[cmd]
    param = next(p for p in command.params if option in p.opts)
    assert "unit" in (param.help or ""), f"{cmd} {option}: {param.help!r}"


# ------------------------------------------------------------------ progress bars

def test_progress_bars_are_off_when_stderr_is_not_a_terminal(cli):
    code, out, err = cli("eigen", "bogie6", "--speeds", "100:300:5km/h")
    assert code == 0 and err == ""


def test_progress_bars_show_on_a_terminal(cli, monkeypatch):
    from rich.console import Console

    import railstab.cli.progress as progress

    monkeypatch.setattr(progress, "stderr_console",
                        lambda: Console(stderr=True, force_terminal=True, width=100))
    for args, label in ((["eigen", "bogie6", "--speeds", "100:300:5km/h"], "eigenvalues"),
                        (["simulate", "bogie6", "--speed", "180", "--time", "5"], "simulate"),
                        (["bifurcation", "bogie6", "--method", "quasilinear", "--amplitudes",
                          "1:3:1mm"], "quasilinear branch")):
        code, out, err = cli(*args)
        assert code == 0
        assert label in err, (args, err)
        assert label not in out  # stdout stays clean


def test_a_long_run_reports_its_progress_and_gives_the_same_samples():
    import numpy as np

    from railstab.analysis.nonlinear import simulate

    bogie = railstab.load("bogie6")
    seen: list[tuple[float, float]] = []
    plain = simulate(bogie, 60.0, 20.0)
    watched = simulate(bogie, 60.0, 20.0, progress=lambda done, total: seen.append((done, total)))
    assert np.array_equal(plain.x, watched.x) and np.array_equal(plain.t, watched.t)
    assert seen and all(total == 20.0 and 0.0 <= done <= 20.0 for done, total in seen)


def test_an_interrupt_stops_the_compiled_run():
    import threading

    from railstab.analysis.nonlinear import simulate

    bogie = railstab.load("bogie6")
    simulate(bogie, 60.0, 1.0)  # compiled

    def interrupt(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulate(bogie, 60.0, 2000.0, progress=interrupt)
    assert not any(t.name == "railstab-integrate" and t.is_alive()
                   for t in threading.enumerate())
