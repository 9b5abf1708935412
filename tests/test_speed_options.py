"""One unit rule for every speed on the command line: a bare number is km/h, a unit may be given.

Sources: the definition of the kilometre per hour (1 km/h = 1000 m / 3600 s, BIPM, *The
International System of Units*, 9th ed. 2019, table 8: units accepted for use with the SI), so
50 m/s is exactly 180 km/h; and the rule itself (railstab.io.units.SPEED_RULE, docs/reliability.md).
For the commands that are cheap, the same run with a bare number, with km/h and with m/s gives
the same result; for those that integrate in time (bisections, diagrams, EN 14363 runs, studies)
the speed the command hands to the analysis is captured instead, so the test stays fast.
"""

from __future__ import annotations

import importlib
import json

import numpy as np
import pytest
import typer

from railstab.cli.app import app
from railstab.cli.common import SPEED_HELP
from railstab.io.units import SPEED_RULE, SPEED_UNITS, parse_speed, parse_speeds
from railstab.units import KMH

#: 1 km/h in m/s by the definition of the unit (1000 m in 3600 s)
KMH_IN_MS = 1000.0 / 3600.0

#: every speed option: (command, option, arguments before it that make a valid call)
POLACH = ["--law", "polach", "--xi", "0.2%", "--wheel-radius", "460mm", "--rail-radius",
          "300mm", "--k-s", "0.4", "--friction-a", "0.4", "--friction-b", "0.6"]
SPEED_OPTIONS = [
    ("eigen", "--speeds", ["bogie6"]),
    ("critical", "--v-max", ["bogie6"]),
    ("sweep", "--v-max", ["bogie6", "--param", "contact.friction=0.3:0.4:2"]),
    ("sensitivity", "--v-max", ["bogie6"]),
    ("optimise", "--v-max", ["bogie6", "--param", "contact.friction=0.2:0.4"]),
    ("simulate", "--speed", ["bogie6"]),
    ("bifurcation", "--speeds", ["bogie6"]),
    ("clearance-sweep", "--tol", ["bogie6"]),
    ("curving", "--speed", ["bogie6", "--radius", "1600m"]),
    ("assess", "--speed", ["coach"]),
    ("assess", "--speeds", ["coach"]),
    ("random-response", "--speeds", ["bogie6"]),
    ("creep", "--speed", POLACH),
]


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


def _options() -> dict[tuple[str, str], str]:
    """(command, option) -> help, for every option of every command."""
    out = {}
    for name, command in typer.main.get_command(app).commands.items():
        for param in command.params:
            for opt in param.opts:
                if opt.startswith("--"):
                    out[(name, opt)] = " ".join((param.help or "").split())
    return out


# ------------------------------------------------------------------ the factor and the parser

def test_the_km_h_factor_is_the_definition_of_the_unit():
    assert KMH == pytest.approx(1.0 / KMH_IN_MS, rel=1e-15)
    assert SPEED_UNITS["km/h"] == pytest.approx(KMH_IN_MS, rel=1e-15)
    assert SPEED_UNITS["kmh"] == SPEED_UNITS["km/h"] and SPEED_UNITS["m/s"] == 1.0


@pytest.mark.parametrize("text", ["180", "180km/h", "180kmh", "180 km/h", "50m/s", "50 m/s"])
def test_a_bare_speed_is_km_h_and_50_m_s_is_exactly_180_km_h(text):
    assert parse_speed("--speed", text) == 50.0


def test_a_bare_list_is_km_h():
    np.testing.assert_array_equal(parse_speeds("--speeds", "180,216"), [50.0, 60.0])
    np.testing.assert_array_equal(parse_speeds("--speeds", "180:252:36"), [50.0, 60.0, 70.0])
    np.testing.assert_array_equal(parse_speeds("--speeds", "50:70:10m/s"), [50.0, 60.0, 70.0])
    np.testing.assert_allclose(parse_speeds("--speeds", "100,200km/h"),
                               [100 * KMH_IN_MS, 200 * KMH_IN_MS], rtol=1e-15)


# ------------------------------------------------------------------ every option, one rule

def test_the_list_has_every_speed_option_of_every_command():
    options = _options()
    named = {key for key in options if "speed" in key[1] or key[1] in ("--v-max", "--v-min")}
    said = {key for key, text in options.items() if SPEED_HELP in text}
    listed = {(c, o) for c, o, _ in SPEED_OPTIONS}
    assert named <= listed, named - listed
    assert said == listed, said ^ listed


@pytest.mark.parametrize(("cmd", "option"), sorted({(c, o) for c, o, _ in SPEED_OPTIONS}))
def test_every_speed_option_says_the_rule_in_the_same_words(cmd, option):
    text = _options()[(cmd, option)]
    assert text.endswith(SPEED_HELP), text
    assert SPEED_RULE in text.lower() and "a bare number is km/h" in text.lower()


@pytest.mark.parametrize(("cmd", "option", "base", "value"), [
    *[(c, o, b, v) for c, o, b in SPEED_OPTIONS for v in ("50mph", "50ms")],
    *[(c, o, b, "100,200knots") for c, o, b in SPEED_OPTIONS if o == "--speeds"]])
def test_an_unknown_speed_unit_is_one_line_exit_2(cli, tmp_path, monkeypatch, cmd, option,
                                                  base, value):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(cmd, *base, option, value)
    assert code == 2, out + err
    line = one_error_line(err)
    assert line.startswith(f"railstab: error: {option}: "), line
    assert repr(value) in line and "unknown unit" in line and "km/h" in line, line


# ------------------------------------------------------------------ the same result

def _json(cli, *args: str) -> dict:
    code, out, err = cli(*args, "--json")
    assert code == 0, err
    return json.loads(out)


def _same(cli, make, texts=("180", "180km/h", "50m/s")) -> dict:
    """The JSON of ``make(text)`` for each spelling of 50 m/s: all equal; the first returned."""
    first, *others = [_json(cli, *make(t)) for t in texts]
    for other in others:
        assert other == first
    return first


def test_simulate_curving_and_creep_give_one_result_for_one_speed(cli):
    run = _same(cli, lambda v: ("simulate", "bogie6", "--speed", v, "--time", "0.2s"))
    assert run["speed_ms"] == 50.0
    curve = _same(cli, lambda v: ("curving", "bogie6", "--radius", "1600m", "--speed", v))
    assert curve["speed_ms"] == 50.0 and curve["speed_kmh"] == pytest.approx(180.0)
    creep = _same(cli, lambda v: ("creep", *POLACH, "--speed", v))
    # Polach's falling friction depends on the speed: a km/h read as m/s would change it
    slow = _json(cli, "creep", *POLACH, "--speed", "50")
    assert slow != creep


def test_eigen_random_response_and_critical_give_one_result_for_one_speed(cli):
    rows = _same(cli, lambda v: ("eigen", "bogie6", "--speeds", v),
                 ("180,216", "180,216km/h", "50,60m/s"))["rows"]
    assert sorted({r["speed_ms"] for r in rows}) == [50.0, 60.0]
    rr = _same(cli, lambda v: ("random-response", "bogie6", "--speeds", v, "--spectrum",
                               "erri-low"))
    assert [r["speed_ms"] for r in rr["results"]] == [50.0]
    # bogie6's linear critical speed is above 180 km/h: none up to --v-max, searched to 50 m/s
    crit = _same(cli, lambda v: ("critical", "bogie6", "--v-max", v))
    assert crit["critical_speed_ms"] is None and crit["settings"]["v_max_ms"] == 50.0


def test_sweep_gives_one_result_for_one_v_max(cli):
    runs = [_json(cli, "sweep", "bogie6", "--param", "contact.friction=0.3:0.3:1", "--method",
                  "linear", "--executor", "serial", "--v-max", v)
            for v in ("180", "180km/h", "50m/s")]
    for data in runs:
        for row in data["rows"]:
            del row["elapsed_s"]  # the wall time of the point
        assert data == runs[0]
    assert runs[0]["method"]["v_max"] == 50.0
    assert runs[0]["rows"][0]["message"] == "stable up to v_max = 50 m/s"


class Reached(Exception):
    """Raised by a stand-in for an analysis: the command got that far."""


@pytest.mark.parametrize(("cmd", "base", "option", "target", "get"), [
    ("bifurcation", ["bogie6"], "--speeds", "railstab.analysis.nonlinear.diagram.bifurcation",
     lambda a, k: list(a[1])),
    ("clearance-sweep", ["bogie6", "--clearances", "5mm"], "--tol",
     "railstab.analysis.nonlinear.diagram.clearance_sweep", lambda a, k: [k["tol"]]),
    ("assess", ["coach", "--seeds", "1"], "--speed",
     "railstab.analysis.nonlinear.irregular.assess_on_irregular_track", lambda a, k: [a[1]]),
    ("assess", ["coach", "--seeds", "1"], "--speeds",
     "railstab.analysis.nonlinear.irregular.speed_sweep", lambda a, k: list(a[1])),
    ("sensitivity", ["bogie6", "--method", "linear"], "--v-max",
     "railstab.studies.sensitivity.sensitivity", lambda a, k: [k["v_max"]]),
    ("optimise", ["bogie6", "--param", "contact.friction=0.2:0.4", "--objective", "linear"],
     "--v-max", "railstab.studies.optimise.optimise", lambda a, k: [k["v_max"]]),
])
def test_the_time_integrating_commands_get_one_speed(cli, monkeypatch, cmd, base, option,
                                                     target, get):
    module, name = target.rsplit(".", 1)  # the module, not a package's function of its name
    got: list[list[float]] = []

    def stand_in(*args, **kwargs):
        got.append([float(v) for v in get(args, kwargs)])
        raise Reached

    monkeypatch.setattr(importlib.import_module(module), name, stand_in)
    for text in ("180", "180km/h", "50m/s"):
        code, _, err = cli(cmd, *base, option, text)
        assert code == 1 and "Reached" in err, err
    assert got == [[50.0]] * 3
