"""One machine-readable outcome for every method (railstab.analysis.status).

The same situation gets the same status from every method: bogie6 with a 10 mm flange clearance
has its Hopf point at 62.4 m/s (the linear critical speed does not depend on the clearance, the
dead zone has no Taylor stiffness) and its flange-bounded cycles below it (a subcritical branch,
True 1999, Veh. Syst. Dyn. 31): every method must call [10, 27.78] m/s (100 km/h) stable in
range and [70, 90] m/s unstable at v_min, each finding it out its own way (eigenvalues, time
integration, harmonic balance). The studies take the status from the result, never from its
message: a result whose message is rewritten to say the opposite keeps its row's status.
"""

import ast
import dataclasses
import json
from pathlib import Path

import pytest

import railstab
from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import Perturbation, bisection, ramp
from railstab.analysis.quasilinear import quasilinear_critical_speed
from railstab.analysis.status import PointStatus, Status, status_of
from railstab.numerics.executors import SerialExecutor
from railstab.studies.journal import Journal
from railstab.studies.keys import base_parameters
from railstab.studies.points import STATUSES, Method, PointTask, evaluate_point
from railstab.vehicle.load import load

#: (v_min, v_max) [m/s] and the status every method must give there (see the module docstring)
CASES = {"stable_in_range": (10.0, 100.0 / 3.6), "unstable_at_v_min": (70.0, 90.0)}


@pytest.fixture(scope="module")
def bogie10():
    return load("bogie6", ["contact.flange_clearance=0.010"])


def _methods(model, lo: float, hi: float) -> dict:
    pert = Perturbation(0.012)  # beyond the flange: the start reaches the flange-bounded cycle
    return {
        "linear": critical_speed(model, v_min=lo, v_max=hi),
        "quasilinear": quasilinear_critical_speed(model, v_min=lo, v_max=hi),
        "quasilinear_6mm": quasilinear_critical_speed(model, 0.006, v_min=lo, v_max=hi),
        "bisection": bisection(model, lo, hi, pert, tol=1.0, executor=SerialExecutor()),
        "ramp": ramp(model, hi, lo, pert, step=5.0, tol=1.0),
    }


@pytest.mark.parametrize("expected", sorted(CASES))
def test_every_method_names_the_same_situation_alike(bogie10, expected):
    lo, hi = CASES[expected]
    results = _methods(bogie10, lo, hi)
    got = {name: r.status for name, r in results.items()}
    assert got == dict.fromkeys(results, Status(expected)), got
    for name, r in results.items():
        d = json.loads(json.dumps(r.to_dict(), default=str))
        assert d["status"] == expected, name
        assert d["critical_speed_ms"] is None, name
        # converged is derived from the status: a verdict for the range, or not
        assert d["converged"] is (expected == "stable_in_range"), name


def test_quasilinear_points_carry_their_own_status(bogie10):
    # the cycle of 6 mm lies near 61 m/s: above a range ending at 100 km/h the iteration
    # leaves the range; with one iteration it cannot converge
    out = quasilinear_critical_speed(bogie10, 0.006, v_max=100.0 / 3.6)
    assert out.point.status is PointStatus.OUT_OF_RANGE and not out.point.converged
    assert out.status is Status.STABLE_IN_RANGE
    short = quasilinear_critical_speed(bogie10, 0.006, max_iter=1)
    assert short.point.status is PointStatus.NOT_CONVERGED
    assert short.status is Status.NOT_CONVERGED and not short.converged
    assert short.to_dict()["status"] == "not_converged"
    full = quasilinear_critical_speed(bogie10, 0.006)
    assert full.point.status is PointStatus.CONVERGED and full.status is Status.FOUND
    assert full.point.to_dict()["status"] == "converged"


def test_status_is_checked():
    assert status_of("found") is Status.FOUND
    with pytest.raises(ValueError, match="status.*'ok'"):
        status_of("ok")
    assert set(STATUSES) == {"found", "stable_in_range", "unstable_at_v_min", "not_converged",
                             "error"}
    assert [s.converged for s in Status] == [True, True, False, False]


@pytest.mark.parametrize(("expected", "lie"), [
    ("stable_in_range", "already unstable at v_min; already hunting"),
    ("unstable_at_v_min", "stable up to v_max; no sustained hunting"),
    ("found", "not converged"),
])
def test_studies_take_the_status_not_the_message(monkeypatch, expected, lie):
    from railstab.studies import points

    real = points.critical_speed_in_curve

    def rewritten(*args, **kwargs):
        return dataclasses.replace(real(*args, **kwargs), message=lie)

    monkeypatch.setattr(points, "critical_speed_in_curve", rewritten)
    lo, hi = {"found": (10.0, 90.0)}.get(expected) or CASES[expected]
    task = PointTask(0, base_parameters("bogie6"), (), Method("linear", v_min=lo, v_max=hi))
    row = evaluate_point(task)
    assert row["message"] == lie  # the rewritten result was the one evaluated
    assert row["status"] == expected


def test_no_code_branches_on_a_message():
    """No comparison or prefix test on a ``message`` attribute anywhere in the package."""
    offenders = []
    for path in Path(railstab.__file__).parent.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Compare):
                names = [node.left, *node.comparators]
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                    and node.func.attr in ("startswith", "endswith", "find", "index"):
                names = [node.func.value]
            for n in names:
                while isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute):
                    n = n.func.value  # message.lower()
                if isinstance(n, ast.Attribute) and n.attr == "message":
                    offenders.append(f"{path.name}:{node.lineno}")
    assert offenders == []


def test_a_journal_of_the_old_words_resumes_in_the_new(tmp_path):
    path = tmp_path / "study.jsonl"
    header = {"railstab_study": "sweep", "fingerprint": "f" * 64, "study": {}}
    rows = [{"index": i, "status": s} for i, s in enumerate(("ok", "stable", "unstable",
                                                            "not_converged", "error"))]
    path.write_text("\n".join(json.dumps(r) for r in (header, *rows)) + "\n", encoding="utf-8")
    with Journal(path, "sweep", {}, "f" * 64, resume=True) as journal:
        assert [r["status"] for r in journal.rows] == [
            "found", "stable_in_range", "unstable_at_v_min", "not_converged", "error"]
