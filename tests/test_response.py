"""Response classification and EN 14363 criterion on synthetic signals with known answers.

Every expected value is a closed form of the synthetic signal; tolerances follow from the
sampling (1 kHz), the local parabola used for the extremum values (bias w^4/280 = 2.7e-4 of the
amplitude over +-30 deg of a sinusoid) and, where there is noise, its size.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from railstab.analysis.criterion import classify_response, peak_amplitude_history
from railstab.analysis.nonlinear.response import en14363_instability, en14363_limit

DT = 1e-3


def damped(t, a, sigma, f, offset=0.0):
    return offset + a * np.exp(sigma * t) * np.sin(2 * np.pi * f * t)


def test_decaying_sinusoid_with_offset():
    t = np.arange(0.0, 5.0, DT)
    r = classify_response(t, damped(t, 5e-3, -0.4, 4.5, offset=2e-3))
    assert r.kind == "decaying"
    # crossings of e^{-st} sin(wt) at its mid levels are exactly one period apart
    assert r.frequency_hz == pytest.approx(4.5, rel=1e-4)
    # successive half-cycle amplitudes have the exact ratio e^{-s T/2}
    assert r.growth_rate == pytest.approx(-0.4, rel=1e-3)
    assert r.n_cycles == 20  # the default criterion's cycles; the record holds 22
    assert json.loads(json.dumps(r.to_dict()))["kind"] == "decaying"


def test_amplitude_history_of_a_damped_sinusoid_is_its_envelope():
    """Half cycle between extrema of a e^{-st} sin(wt): amplitude = a w / sqrt(w^2 + s^2)
    e^{-s t_mid} cosh(s T / 4) at its mid time t_mid (exact for this signal)."""
    s, f, a = 0.4, 4.5, 5e-3
    t = np.arange(0.0, 5.0, DT)
    t_mid, amp = peak_amplitude_history(t, damped(t, a, -s, f, offset=-1e-3))
    w = 2 * np.pi * f
    expected = a * w / np.hypot(w, s) * np.exp(-s * t_mid) * np.cosh(s / f / 4)
    assert amp.size >= 40  # 4.5 Hz over 5 s: ~44 half cycles
    np.testing.assert_allclose(amp, expected, rtol=1e-3)  # parabola bias 2.7e-4 + sampling


def test_sustained_sinusoid_with_offset_and_noise_is_a_limit_cycle():
    rng = np.random.default_rng(12345)
    t = np.arange(0.0, 10.0, DT)
    a = 4e-3
    x = 3e-3 + a * np.sin(2 * np.pi * 3.2 * t + 0.3) + rng.normal(0.0, 0.01 * a, t.size)
    r = classify_response(t, x)
    assert r.kind == "limit_cycle"
    # noise 1 % of a: each extremum is a fit over ~50 samples (sd ~0.2 % of a), 10 averaged
    assert r.amplitude == pytest.approx(a, rel=3e-3)
    # crossing time jitter ~ 0.01 a / (a w) = 5e-4 s over a 1.56 s span of 5 cycles
    assert r.frequency_hz == pytest.approx(3.2, rel=2e-3)
    assert abs(r.growth_rate) < 0.01


def test_growing_sinusoid_is_diverging():
    t = np.arange(0.0, 10.0, DT)
    r = classify_response(t, damped(t, 1e-4, 0.3, 5.0))
    assert r.kind == "diverging"
    assert r.growth_rate == pytest.approx(0.3, rel=1e-3)
    assert r.frequency_hz == pytest.approx(5.0, rel=1e-4)


def test_residual_below_the_amplitude_floor_counts_as_decayed():
    t = np.arange(0.0, 10.0, DT)
    x = 1e-3 + 5e-5 * np.sin(2 * np.pi * 5.0 * t)  # 0.05 mm: below the 0.1 mm floor
    assert classify_response(t, x).kind == "decaying"
    r = classify_response(t, x, amplitude_floor=0.0)
    assert r.kind == "limit_cycle" and r.amplitude == pytest.approx(5e-5, rel=1e-3)


def test_several_wheelsets_governed_by_the_hunting_one():
    t = np.arange(0.0, 8.0, DT)
    x = np.column_stack([damped(t, 5e-3, -0.5, 4.0), 3e-3 * np.sin(2 * np.pi * 6.0 * t)])
    r = classify_response(t, x)
    assert r.kind == "limit_cycle" and r.channel == 1
    assert r.amplitude == pytest.approx(3e-3, rel=1e-3)
    assert r.frequency_hz == pytest.approx(6.0, rel=1e-4)


def test_non_oscillating_records():
    t = np.arange(0.0, 10.0, DT)
    settle = classify_response(t, 1e-3 * (1.0 - np.exp(-t)))
    assert settle.kind == "decaying"
    drift = classify_response(t, 1e-4 * np.exp(t))
    # ranges of e^t over two equal spans q dt apart have the ratio e^(q dt) exactly
    assert drift.kind == "diverging" and drift.growth_rate == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize(
    ("t", "x", "kw", "name"),
    [
        (np.array([0.0, 1.0, 1.0, 2.0]), np.zeros(4), {}, "t"),
        (np.arange(5.0), np.zeros(4), {}, "x"),
        (np.arange(5.0), np.zeros(5), {"amplitude_floor": -1.0}, "amplitude_floor"),
        (np.arange(5.0), np.zeros(5), {"n_cycles": 1}, "n_cycles"),
        (np.arange(5.0), np.zeros(5), {"rel_change": 0.0}, "rel_change"),
    ],
)
def test_bad_arguments(t, x, kw, name):
    with pytest.raises(ValueError, match=name):
        classify_response(t, x, **kw)


def test_en14363_limit_for_a_160_kn_wheelset():
    # EN 14363:2016, limit of the rms sum of guiding forces: (10 kN + P0/3) / 2
    # = (10 + 160/3) / 2 kN = 31.667 kN  (= (10 + 2 Q0/3)/2, Q0 = 80 kN)
    assert en14363_limit(160e3) == pytest.approx((10e3 + 160e3 / 3.0) / 2.0, rel=1e-15)
    assert en14363_limit(160e3) == pytest.approx(31_666.67, abs=0.01)


def test_en14363_rms_of_a_pure_sinusoid_is_amplitude_over_sqrt2():
    """50 m/s over 20 s: 100 m windows = 2 s = 10 whole cycles of 5 Hz, so the discrete mean of
    sin^2 is exactly 1/2; the Butterworth band 3-7 Hz passes 5 Hz with |H|^2 = 1 - O(1e-6)."""
    t = np.arange(0.0, 20.0, DT)
    a = 20e3
    r = en14363_instability(t, 3e3 + a * np.sin(2 * np.pi * 5.0 * t), 50.0, 160e3, f0=5.0)
    # the record runs 999.95 m: window starts 0, 10, ..., 890 m (the last ends at 990 m)
    assert r.band_hz == (3.0, 7.0) and r.window_start.size == 90
    np.testing.assert_allclose(r.window_start[:3], [0.0, 10.0, 20.0])
    # the zero-phase filter rings down over ~1-2 s (4th order, 4 Hz band) at the record ends
    interior = (r.window_start >= 100.0) & (r.window_start <= 790.0)  # >= 2 s from the ends
    np.testing.assert_allclose(r.rms[interior, 0], a / np.sqrt(2), rtol=1e-4)
    np.testing.assert_allclose(r.rms[:, 0], a / np.sqrt(2), rtol=1e-2)  # zero-phase edges
    assert not r.exceeded and r.ratio == pytest.approx(r.max_rms / en14363_limit(160e3))


def test_en14363_finds_f0_and_flags_the_unstable_wheelset():
    t = np.arange(0.0, 20.0, DT)
    a = 50e3  # rms 35.4 kN > 31.7 kN on wheelset 1; 0.3 a on wheelset 0 stays below
    base = np.sin(2 * np.pi * 4.0 * t)
    r = en14363_instability(t, np.column_stack([0.3 * a * base, a * base]),
                            np.full(t.size, 50.0), 160e3)
    assert r.f0_hz == pytest.approx(4.0, abs=0.01)  # 20 s record, zero-padded periodogram
    assert r.exceeded and r.rms.shape == (90, 2)
    interior = (r.window_start >= 100.0) & (r.window_start <= 790.0)
    expected = np.broadcast_to([0.3 * a / np.sqrt(2), a / np.sqrt(2)], r.rms[interior].shape)
    np.testing.assert_allclose(r.rms[interior], expected, rtol=1e-3)
    assert json.loads(json.dumps(r.to_dict()))["exceeded"] is True


def test_en14363_bad_arguments():
    t = np.arange(0.0, 1.0, DT)
    with pytest.raises(ValueError, match="window_length"):
        en14363_instability(t, np.sin(20 * t), 50.0, 160e3, f0=5.0)  # 50 m run < 100 m
    with pytest.raises(ValueError, match="static_wheelset_load"):
        en14363_instability(t, np.sin(20 * t), 500.0, -1.0, f0=5.0)
    with pytest.raises(ValueError, match="speed"):
        en14363_instability(t, np.sin(20 * t), 0.0, 160e3, f0=5.0)
