"""Alonso & Giménez's Tables 1 and 2 on their bogie (the built-in ``alonso_gimenez``). Slow
(about 1-3 min on 2 cores: eight bisections of time integrations, the quasilinear branches and
the short runs of the refinement).

The paper's numbers (Alonso & Giménez, Table 1 and Table 2) with the tolerances of issue 13:

- time integration within 2 % of the paper's Table 1 at all eight clearances (railstab's own
  time integration: bisection from C + 2 mm in the hunting mode's shape, the project's hunting
  criterion, a bracket of ±0.02 m/s);
- railstab's quasilinear method within 1 % of railstab's time integration at every clearance,
  with A = C (the paper's rule) and at the fold of its branch, and the fold refined by short
  runs. The 1 % is taken against the time integration's bracket: its half width (±0.07 km/h,
  0.04-0.08 %) is added to the tolerance, since the reference is known only to that.

The linear critical speed (138 km/h ± 0.5 %, Table 1) is tested in test_alonso_gimenez_model.

References
----------
Alonso, A., Giménez, J. G. (seed paper), Table 1 and Table 2.
"""

from __future__ import annotations

import numpy as np
import pytest

from railstab.validation.paper_tables import (
    PAPER_CLEARANCES_M,
    PAPER_NEW_METHOD_KMH,
    PAPER_TIME_INTEGRATION_KMH,
    hunting_cycle_forces,
    paper_tables,
)

pytestmark = pytest.mark.slow

#: Alonso & Giménez, Table 1: time integration [km/h] at 0.5, 1, 2, 4, 6, 8, 10, 20 mm
TABLE1_TI_KMH = [138.0, 136.5, 134.0, 129.5, 124.5, 120.0, 115.5, 93.5]
#: Alonso & Giménez, Table 2: the new method [km/h]
TABLE2_NEW_KMH = [137.0, 136.0, 134.0, 129.8, 125.5, 120.8, 115.9, 95.0]


@pytest.fixture(scope="module")
def rows():
    return paper_tables("alonso_gimenez")


def test_the_paper_columns_are_the_papers_tables(rows):
    # the module's constants are the paper's tables, typed here again from the paper
    assert list(PAPER_TIME_INTEGRATION_KMH) == TABLE1_TI_KMH
    assert list(PAPER_NEW_METHOD_KMH) == TABLE2_NEW_KMH
    assert [r["clearance_mm"] for r in rows] == pytest.approx(
        [c * 1e3 for c in PAPER_CLEARANCES_M])
    assert [r["paper_nonlinear_kmh"] for r in rows] == TABLE1_TI_KMH
    assert [r["paper_new_method_kmh"] for r in rows] == TABLE2_NEW_KMH


@pytest.mark.parametrize("k", range(8))
def test_time_integration_within_2_pct_of_table_1(rows, k):
    # Alonso & Giménez, Table 1 (time integration), tolerance 2 % (issue 13)
    r = rows[k]
    assert r["nonlinear_kmh"] == pytest.approx(TABLE1_TI_KMH[k], rel=0.02)


def _within_1_pct_of_ti(r, key):
    ti, half = r["nonlinear_kmh"], r["nonlinear_tolerance_kmh"]
    assert abs(r[key] - ti) <= 0.01 * ti + half, (
        f"{key} {r[key]:.2f} vs time integration {ti:.2f} ± {half:.2f} km/h at "
        f"C = {r['clearance_mm']:g} mm")


@pytest.mark.parametrize("k", range(8))
def test_quasilinear_at_a_equal_c_within_1_pct_of_time_integration(rows, k):
    # Table 2's comparison on railstab's own methods: target 1 % (the paper: 1.6 %)
    assert rows[k]["quasilinear_converged"]
    _within_1_pct_of_ti(rows[k], "quasilinear_kmh")


@pytest.mark.parametrize("k", range(8))
def test_quasilinear_fold_within_1_pct_of_time_integration(rows, k):
    _within_1_pct_of_ti(rows[k], "fold_kmh")


@pytest.mark.parametrize("k", range(8))
def test_fold_refined_by_short_runs_within_1_pct_of_time_integration(rows, k):
    _within_1_pct_of_ti(rows[k], "refined_kmh")


def test_critical_speed_falls_steadily_from_the_smallest_clearance(rows):
    # the point of Table 1: creep saturation alone lowers the critical speed from the
    # smallest clearance on (no plateau as with a flange-dominated bogie)
    ti = np.array([r["nonlinear_kmh"] for r in rows])
    assert np.all(np.diff(ti) < 0.0)
    assert ti[0] < rows[0]["linear_kmh"]


def test_figure_3_cycle_saturates_the_longitudinal_force():
    # Alonso & Giménez, figure 3: over one hunting cycle at 10 mm the nonlinear (SHE) force
    # stays below μN and below the linear (Kalker) force at the largest creepages, while both
    # agree at small creepage (SHE is tangent to Kalker at zero)
    d = hunting_cycle_forces("alonso_gimenez")
    assert d["hunting"]
    assert d["amplitude_m"] == pytest.approx(0.010, rel=0.05)  # a flange-bounded cycle at C
    xi, fnl, flin = d["xi"], d["fx_nonlinear_n"], d["fx_linear_n"]
    assert np.abs(fnl).max() <= d["mu_n"] * (1.0 + 1e-9)
    big = np.abs(xi) > 0.8 * np.abs(xi).max()
    assert np.all(np.abs(fnl[big]) < 0.95 * np.abs(flin[big]))
    small = np.abs(xi) < 0.05 * np.abs(xi).max()
    assert np.allclose(fnl[small], flin[small], rtol=0.0, atol=0.02 * np.abs(flin).max())
