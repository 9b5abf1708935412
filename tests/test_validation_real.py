"""Pure quasilinear vs time integration on real profiles: a subset of the real-geometry matrix
(``bench/validation_real.py``, docs/validation_real.md). Slow (a few minutes).

Target (issue 12, after the seed paper's own accuracy claim): the automatic quasilinear critical
speed within 2 % of the nonlinear critical speed. The reference is computed here, by the
matrix's own definition: the lowest of a ramp-down (continuation down the stable branch of limit
cycles) and a bisection of runs, both from an 8 mm mode-shaped start, and a bisection of 60 s
runs from a 0.15 mm start, all to 0.25 m/s (0.4-0.5 % of these speeds, inside the 2 % band).
Needs the worn wheel file; skips cleanly without it.
"""

import importlib.util
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

BENCH = Path(__file__).resolve().parents[1] / "bench" / "validation_real.py"
#: matrix cases run here (numbers of bench/validation_real.py's CASES): see the docstrings
SUBSET = {
    1: "coach, new S1002 on 60E1 1:40, raw rigid table (issue 12: -9.3 % before)",
    7: "coach, new S1002 on 60E1 1:20, rigid: a supercritical branch whose slowly growing "
       "cycles only the small-start search sees (-5.1 % against the large-start searches)",
    8: "coach, wear 2/3 on 60E1 1:20, 1432 mm, elastic: the carbody-bogie mode and the bogie "
       "hunting mode change roles along the branch (+24 % before the rival-mode restart)",
    14: "bogie6, new S1002, elastic contact (supercritical branch)",
    15: "bogie6, the worn wheel, elastic contact, mu 0.2 (fold near the flange)",
    17: "bogie6, wear state 2/3, elastic, gauge 1437 mm",
    21: "coach, the worn wheel at 1437 mm, mu 0.2, rigid: a fold at 4.5 mm between the nodes of "
        "a geometric grid (the conicity-guided grid; check set)",
    23: "coach, new S1002 at 1437 mm, mu 0.4, rigid: a fold at 7.1 mm next to a failing node "
        "(continuation in shortened steps; check set)",
}


def _bench():
    spec = importlib.util.spec_from_file_location("validation_real", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("index", sorted(SUBSET))
def test_pure_quasilinear_within_2pct_of_time_integration(index, reference_dir):
    worn = reference_dir / "profiles" / "worn_high_mileage.prw"
    if not worn.is_file():
        pytest.skip(f"worn wheel profile not found at {worn}")
    vr = _bench()
    row = vr.run_case((index, vr.CASES[index - 1], str(worn), True))
    assert "error" not in row, row.get("error")
    assert row["quasilinear_converged"], row["quasilinear_message"]
    assert row["reference_kmh"] is not None, row["nonlinear"]
    nl = row["nonlinear"]
    # the search that gives the reference bracketed the change between runs that were checked
    assert nl[row["reference_search"]]["converged"], nl
    assert abs(row["quasilinear_error_pct"]) <= 2.0, (row["quasilinear_kmh"],
                                                      row["reference_kmh"])
