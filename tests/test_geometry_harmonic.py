"""The one home of the harmonic linearisation of Δr (geometry/harmonic.py) and its callers,
against the describing function of a piecewise-linear gain (Gelb & Vander Velde 1968, ch. 2):
a biconical tread Δr = 2 λ1 y for |y| < y0, slope 2 λ2 beyond, has the equivalent conicity
λ(A) = λ2 + (λ1 - λ2) (2/π) (asin u + u sqrt(1 - u²)), u = y0 / A, for A > y0, λ1 below."""

from types import SimpleNamespace

import numpy as np
import pytest

from railstab.analysis.quasilinear.fold import harmonic_conicity as fold_conicity
from railstab.geometry.conicity import equivalent_conicity
from railstab.geometry.harmonic import harmonic_conicity, sampler
from railstab.geometry.tables import COL_DELTA_R
from railstab.vehicle.wheel_rail_taylor import harmonic_sampler

LAM1, LAM2, Y0 = 0.05, 0.30, 3e-3
Y = np.linspace(-15e-3, 15e-3, 6001)
DR = np.where(np.abs(Y) < Y0, 2 * LAM1 * Y,
              np.sign(Y) * (2 * LAM1 * Y0 + 2 * LAM2 * (np.abs(Y) - Y0)))
AMP = np.array([1e-3, 2.9e-3, 4e-3, 6e-3, 9e-3])


def exact(amp):
    u = np.minimum(Y0 / amp, 1.0)
    return LAM2 + (LAM1 - LAM2) * (2 / np.pi) * (np.arcsin(u) + u * np.sqrt(1 - u ** 2))


def test_the_home_is_the_describing_function():
    assert harmonic_conicity(Y, DR, AMP, 4096) == pytest.approx(exact(AMP), rel=1e-5)


def test_the_conicity_command_calls_it():
    # a symmetric Δr: the centring bias is 0
    result = equivalent_conicity((Y, DR), AMP, method="harmonic")
    assert result.tan_gamma_e == pytest.approx(exact(AMP), rel=1e-5)
    assert np.abs(result.bias).max() < 1e-9


def test_the_fold_grid_calls_it():
    data = np.zeros((Y.size, COL_DELTA_R + 1))
    data[:, COL_DELTA_R] = DR
    got = fold_conicity(SimpleNamespace(y=Y, data=data), AMP)  # 64 phases: a kink costs 1e-3
    assert got == pytest.approx(exact(AMP), rel=1e-3)


@pytest.mark.parametrize("points", [64, 128])
def test_the_contact_sampler_is_it(points):
    # g = y³: (1/(π A)) ∫ (A sin θ)³ sin θ dθ = 3 A² / 4, exact for the midpoint rule at P > 4
    a = 4e-3
    for y, w in (sampler(a, points), harmonic_sampler(a, points)):
        assert w @ y**3 == pytest.approx(0.75 * a * a, rel=1e-12)


def test_bad_amplitudes():
    with pytest.raises(ValueError, match="amplitude"):
        sampler(0.0, 64)
    with pytest.raises(ValueError, match="amplitudes"):
        harmonic_conicity(Y, DR, np.array([1e-3, -1e-3]), 64)
