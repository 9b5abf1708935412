"""The quasilinear method under random excitation (statistical linearisation) against closed
forms and against time integration on realisations of the same spectrum."""

import numpy as np
import pytest

from railstab.analysis.nonlinear.irregular import run_on_track
from railstab.analysis.quasilinear.random import random_response
from railstab.track import TrackIrregularity
from railstab.units import KMH
from railstab.vehicle.load import load
from railstab.vehicle.wheel_rail import gaussian_slopes


def test_gaussian_gain_closed_forms():
    # Booton's gain E[g(y) y]/σ²: a line keeps its slope; y³ gives 3σ² (E[y⁴] = 3σ⁴)
    sigma = 2e-3
    rows = lambda y: np.stack((5.0 * y, y**3), axis=1)  # noqa: E731
    gain = gaussian_slopes(rows, sigma, (-1.0, 1.0))
    assert gain[0] == pytest.approx(5.0, rel=1e-12)
    assert gain[1] == pytest.approx(3.0 * sigma**2, rel=1e-12)


def test_unstable_linearised_model_has_no_stationary_response():
    r = random_response(load("bogie6"), 80.0, "erri-low")  # above its 62.4 m/s critical speed
    assert not r.converged and "unstable" in r.message and np.all(np.isnan(r.sigma_y))


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", [100.0, 150.0])
def test_rms_matches_time_integration_on_conical_wheels(speed_kmh):
    # bogie6's conical wheels make the geometry linear in y and its SHE creep law stays near
    # its tangent at these creepages: the frequency domain and the time integration of three
    # 2 km realisations (ERRI B176 low) must agree within their sampling error (3 records of
    # ~200 wavelengths: a few per cent)
    model = load("bogie6")
    v = speed_kmh / KMH
    predicted = random_response(model, v, "erri-low")
    assert predicted.converged
    ys, fs = [], []
    for seed in (1, 2, 3):
        sim = run_on_track(model, v, TrackIrregularity.from_spectrum("erri-low", 2200.0, seed),
                           2100.0)
        i0 = np.searchsorted(sim.t, 200.0 / v)
        ys.append((sim.wheelset_lateral() - sim.rail_shift())[i0:].std(axis=0))
        fs.append(sim.guiding_force_sum()[i0:].std(axis=0))
    assert predicted.sigma_y == pytest.approx(np.mean(ys, axis=0), rel=0.05)
    assert predicted.sigma_sum_y == pytest.approx(np.mean(fs, axis=0), rel=0.05)


def test_random_response_cli(cli):
    import json

    code, out, err = cli("random-response", "bogie6", "--speeds", "100,250", "--spectrum",
                         "erri-low", "--json")
    assert code == 0, err
    results = json.loads(out)["results"]
    assert results[0]["converged"] and len(results[0]["sigma_y_m"]) == 2
    assert not results[1]["converged"]  # above the critical speed: no stationary response
    code, _, err = cli("random-response", "bogie6", "--speeds", "100", "--spectrum", "rough")
    assert code == 2 and "--spectrum" in err
