"""Issue 14, class 4: sizes and limits.

Every request is sized from its inputs before any work or large allocation: beyond a limit of
:mod:`railstab.limits` it is one line saying how big it would be (exit code 2). A YAML file of
nested aliases ("billion laughs") is refused before it is expanded, and every value echoed in
an error message is cut to a short excerpt.
"""

from __future__ import annotations

import numpy as np
import pytest

import railstab
from railstab import limits
from railstab._checks import excerpt


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


@pytest.fixture()
def no_work(monkeypatch):
    """Every computation reached by the commands below fails loudly."""
    import importlib

    import railstab.analysis.linear as linear
    import railstab.analysis.nonlinear as nonlinear
    import railstab.analysis.nonlinear.diagram as diagram
    import railstab.geometry as geometry

    sweep = importlib.import_module("railstab.studies.sweep")  # the package has a sweep()

    def reached(*args, **kwargs):
        raise AssertionError("work started before the request was sized")

    monkeypatch.setattr(linear, "eigen_sweep", reached)
    monkeypatch.setattr(nonlinear, "simulate", reached)
    monkeypatch.setattr(diagram, "bifurcation", reached)
    monkeypatch.setattr(geometry, "make_contact_table", reached)
    monkeypatch.setattr(sweep, "make_axes", reached)


# the examples of issue 14, each with what its one line must say
@pytest.mark.parametrize(("args", "needles"), [
    (["contact-table", "S1002", "60E1", "--step", "0mm", "-o", "t.csv"],
     ["--step", "must be > 0"]),
    (["contact-table", "S1002", "60E1", "--step", "1e-9mm", "-o", "t.csv"],
     ["--step", "24,000,000,001 rows", "limit of 20,001"]),
    (["simulate", "bogie6", "--speed", "180", "--time", "1e9"],
     ["--time", "500,000,000,001 samples", "TiB of memory", "limit of 512 MiB"]),
    (["eigen", "bogie6", "--speeds", "100:300:0.0002km/h"],
     ["--speeds", "1,000,001 values", "limit of 100,000"]),
    (["sweep", "bogie6", "--param", "contact.friction=5e6:40e6:1000000"],
     ["--param contact.friction", "1,000,000 values", "limit of 100,000"]),
    (["conicity", "S1002", "60E1", "--amplitude", "1:8:0.000007mm"],
     ["--amplitude", "1,000,001 values", "limit of 2,000"]),
    (["bifurcation", "bogie6", "--speeds", "50:70:0.00002m/s"],
     ["--speeds", "1,000,001 values", "limit of 500"]),
    (["contact-table", "S1002", "60E1", "--elastic", "55kN", "--step", "0.001mm", "-o",
      "t.csv"], ["--step", "24,001 rows", "--elastic"]),
    (["creep-curve", "--points", "10000000"], ["--points", "limit of 100,001"]),
    (["element-loop", "coach_yd", "--element", "yaw_damper_frame1", "--amplitude", "2mm",
      "--samples", "100000000"], ["--samples", "limit of 1,000,000"]),
    (["compare", "bogie6", "--clearances", "1:1000:1mm"], ["--clearances", "limit of 100"]),
    (["sweep", "bogie6", "--param", "contact.friction=0.1:0.4:1000",
      "--param", "springs.primary_*.stiffness.x=1e6:1e7:1000"],
     ["1,000,000 points", "limit of 100,000"]),
    (["optimise", "bogie6", "--param", "contact.friction=0.1:0.4", "--maxiter", "100000"],
     ["--maxiter/--popsize", "limit of 100,000"]),
    (["simulate", "coach", "--speed", "180", "--time", "3000", "-o", "r.csv"],
     ["-o/--output", "cells", "--dt"]),
])
def test_oversized_requests_are_refused_before_any_work(cli, tmp_path, monkeypatch, no_work,
                                                        args, needles):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(*args)
    assert code == 2
    line = one_error_line(err)
    for needle in needles:
        assert needle in line, line
    assert not list(tmp_path.iterdir())


def test_the_library_sizes_its_work_too():
    from railstab.analysis.linear import eigen_sweep
    from railstab.analysis.nonlinear import simulate
    from railstab.geometry.tables import lateral_grid

    bogie = railstab.load("bogie6")
    with pytest.raises(ValueError, match="speeds: 100,001 speeds is more than the limit"):
        eigen_sweep(bogie, np.linspace(1.0, 100.0, limits.MAX_EIGEN_SPEEDS + 1))
    with pytest.raises(ValueError, match="dy: 24,000,000,001 rows"):
        lateral_grid(0.012, 1e-12)
    with pytest.raises(ValueError, match="duration: .* would take .* of memory"):
        simulate(bogie, 50.0, 1e9)
    with pytest.raises(ValueError, match="rows .* of a contact table"):
        railstab.load("coach", ["contact.table_step=1e-9"])


def test_limits_say_how_big_in_binary_units():
    assert limits.format_bytes(179 * 2**30) == "179 GiB"
    assert limits.format_bytes(512 * 2**20) == "512 MiB"
    with pytest.raises(ValueError, match=r"x: 11 things is more than the limit of 10; hint"):
        limits.check_count("x", 11, 10, "things", "; hint")
    with pytest.raises(ValueError, match="inf things"):
        limits.check_count("x", float("inf"), 10, "things")
    assert limits.check_count("x", 10, 10, "things") == 10


# ------------------------------------------------------------------ billion laughs

def laughs(depth: int, width: int = 9) -> str:
    lines = ['a0: &a0 "lol"']
    for k in range(1, depth + 1):
        refs = ", ".join([f"*a{k - 1}"] * width)
        lines.append(f"a{k}: &a{k} [{refs}]")
    lines.append(f"name: *a{depth}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("depth", [3, 7, 8])
def test_nested_aliases_are_refused_before_they_expand(cli, tmp_path, depth):
    path = tmp_path / "laughs.yaml"
    path.write_text(laughs(depth))
    assert path.stat().st_size < 1024
    code, _, err = cli("show", str(path))
    assert code == 2
    line = one_error_line(err)
    assert "laughs.yaml" in line and "alias" in line
    assert len(line) < 300


def test_a_wide_alias_that_expands_too_far_is_refused(tmp_path):
    from railstab.vehicle.schema import load_yaml

    big = "[" + ", ".join(["1"] * 2000) + "]"
    text = f"a: &a {big}\nb: [" + ", ".join(["*a"] * 100) + "]\n"
    with pytest.raises(ValueError, match=r"expand to more than 100,000"):
        load_yaml(text, "wide.yaml")


def test_a_plain_anchor_still_works(tmp_path):
    from railstab.vehicle.load import read_parameters, to_yaml

    lines = to_yaml(read_parameters("bogie6")).splitlines()
    at = [i for i, ln in enumerate(lines) if ln.strip().startswith("stiffness: [")]
    assert len(at) >= 2
    first = lines[at[0]].split("stiffness: ", 1)[1]
    lines[at[0]] = lines[at[0]].replace("stiffness: ", "stiffness: &k ", 1)
    lines[at[1]] = lines[at[1]].split("stiffness: ")[0] + "stiffness: *k"
    path = tmp_path / "b.yaml"
    path.write_text("\n".join(lines) + "\n")
    springs = read_parameters(path)["springs"]
    values = [s["stiffness"] for s in springs]
    assert values[1] == values[0] == [float(v) for v in first.strip("[]").split(",")]


def test_a_recursive_alias_is_refused():
    from railstab.vehicle.schema import load_yaml

    with pytest.raises(ValueError, match="recursive"):
        load_yaml("a: &a [1, *a]\n", "rec.yaml")


def test_echoed_values_are_cut_to_an_excerpt(cli, tmp_path):
    path = tmp_path / "long.yaml"
    path.write_text("name: [" + ", ".join(str(i) for i in range(200_000)) + "]\nwheelsets: []\n")
    code, _, err = cli("show", str(path))
    assert code == 2
    line = one_error_line(err)
    assert "name: must be a string, got [0, 1, 2" in line
    assert "characters)" in line and len(line) < 200


def test_the_excerpt_helper():
    assert excerpt("60E1") == "'60E1'"
    long = excerpt(list(range(100_000)))
    assert len(long) < 80 and long.startswith("[0, 1, 2") and "characters)" in long
    nested = ["lol"] * 9
    for _ in range(8):
        nested = [nested] * 9  # 9**9 leaves, shared: must not be expanded to be measured
    assert len(excerpt(nested)) < 100
