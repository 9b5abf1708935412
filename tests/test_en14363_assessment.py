"""The EN 14363 / UIC 518 running-stability assessment (analysis/nonlinear/en14363.py).

Sources: the limits as EN 14363 and UIC 518 state them (docs/track.md: ΣY_rms,lim =
(10 + P0/3)/2 kN, ÿ+_rms,lim = (12 - M_b/5)/2 m/s², Y/Q <= 0.8 on 2 m); the rms of a sine of
amplitude A is A/√2; the gain of a Butterworth band-pass of order N designed by the bilinear
transform with prewarped edges, ``|H|² = 1 / (1 + ((Ω² - Ωl Ωh) / (Ω (Ωh - Ωl)))^(2N))`` with
``Ω = 2 fs tan(π f / fs)``, squared again for the zero-phase (forward-backward) filter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railstab.analysis.nonlinear.en14363 import (
    assess_running_stability,
    bogie_acceleration_peak_limit,
    bogie_acceleration_rms_limit,
    instability_frequency,
    sliding_mean,
    track_shift_limit,
)

FS = 200.0
SPEED = 50.0  # m/s: a 5 Hz sine is 10 m long, 10 whole periods in a 100 m window


def _t(duration=20.0):
    return np.arange(0.0, duration, 1.0 / FS)


def _butterworth_zero_phase_gain(f, lo, hi, order=4, fs=FS):
    def warp(x):
        return 2 * fs * math.tan(math.pi * x / fs)

    w, wl, wh = warp(f), warp(lo), warp(hi)
    h2 = 1.0 / (1.0 + ((w * w - wl * wh) / (w * (wh - wl))) ** (2 * order))
    return h2  # |H|² of one pass = the amplitude gain of forward + backward


def test_sum_y_limit_at_q0_80kn_via_the_assessment():
    """Q0 = 80 kN (P0 = 160 kN): ½ (10 + 2·80/3) = 31.67 kN; track shift 10 + 160/3 = 63.3 kN."""
    t = _t()
    sy = 5e3 * np.sin(2 * np.pi * 5.0 * t)
    a = assess_running_stability(t, SPEED, sum_y=sy, static_wheelset_load=160e3, f0=5.0)
    assert a["sum_y_rms"].limit == pytest.approx(0.5 * (10e3 + 2 * 80e3 / 3), rel=1e-12)
    assert a["sum_y_rms"].limit == pytest.approx(31.67e3, abs=5.0)
    assert a["sum_y_2m"].limit == pytest.approx(10e3 + 160e3 / 3)
    assert track_shift_limit(160e3, alpha=0.85) == pytest.approx(0.85 * (10e3 + 160e3 / 3))
    assert a.passed


def test_bogie_acceleration_limits():
    """M_b = 3 t: peak 12 - 3/5 = 11.4 m/s², rms half of it 5.7 m/s²."""
    assert bogie_acceleration_peak_limit(3000.0) == pytest.approx(11.4)
    assert bogie_acceleration_rms_limit(3000.0) == pytest.approx(5.7)
    with pytest.raises(ValueError, match="bogie_mass must be > 0"):
        bogie_acceleration_rms_limit(-1.0)
    with pytest.raises(ValueError, match="bogie_mass must be below 60 t"):
        bogie_acceleration_peak_limit(60e3)


def test_sliding_rms_of_a_sine_is_a_over_root_2():
    """A sine at f0 through the f0 ± 2 Hz band-pass: rms A/√2 |H(f0)|² in every interior
    window (whole periods per window; |H(5 Hz)|² from the closed form, 1 - 3e-6); the first and
    last 10 windows hold the filter's start and end transients (forward-backward padding)."""
    t = _t()
    amp = 4.0
    acc = amp * np.sin(2 * np.pi * 5.0 * t)
    a = assess_running_stability(t, SPEED, bogie_acceleration=acc, bogie_mass=3000.0, f0=5.0)
    r = a["bogie_acc_rms"]
    gain = _butterworth_zero_phase_gain(5.0, 3.0, 7.0)
    interior = r.values[10:-10, 0]
    assert interior == pytest.approx(amp / math.sqrt(2) * gain, rel=2e-4)
    assert r.band_hz == pytest.approx((3.0, 7.0))
    assert a["bogie_acc_peak"].max_value == pytest.approx(amp * gain, rel=2e-3)


@pytest.mark.parametrize("f", [8.0, 2.0])
def test_band_pass_gain_away_from_f0(f):
    """At f0 ± 3 Hz the zero-phase Butterworth (order 4) band-pass of f0 ± 2 Hz passes
    |H(f)|² of the amplitude (closed form): 0.085 at 8 Hz, 0.0024 at 2 Hz for f0 = 5 Hz,
    against 1 - 3e-6 at f0."""
    t = _t(40.0)
    sy = 10e3 * np.sin(2 * np.pi * f * t)
    a = assess_running_stability(t, SPEED, sum_y=sy, static_wheelset_load=160e3, f0=5.0)
    measured = np.median(a["sum_y_rms"].values[10:-10, 0]) / (10e3 / math.sqrt(2))
    expected = _butterworth_zero_phase_gain(f, 3.0, 7.0)
    assert expected < 0.1
    assert measured == pytest.approx(expected, rel=0.05, abs=2e-6)


def test_sliding_mean_of_constant_and_window_length():
    s = np.arange(0.0, 100.0, 0.1)
    centre, mean = sliding_mean(s, np.full(s.size, 3.0))
    assert mean == pytest.approx(np.full((centre.size, 1), 3.0))
    assert centre[0] == pytest.approx(1.0) and np.diff(centre) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="window must not exceed the distance run"):
        sliding_mean(s[:5], np.ones(5))


def test_y_over_q_and_verdict_fail():
    """Y/Q held at 0.9 > 0.8 fails; the ratio is 0.9/0.8."""
    t = _t(5.0)
    yq = np.column_stack([np.full(t.size, 0.9), np.full(t.size, 0.3)])
    a = assess_running_stability(t, SPEED, y_over_q=yq, wheel_labels=["1L", "1R"])
    r = a["y_q_2m"]
    assert not a.passed and not r.passed
    assert r.ratio == pytest.approx(0.9 / 0.8, rel=1e-6)
    d = r.to_dict()
    assert [c["verdict"] for c in d["per_channel"]] == ["fail", "pass"]


def test_f0_from_the_sections_of_highest_rms():
    """A 4.3 Hz oscillation in 200 m of an otherwise broadband run (noise dominant at other
    frequencies in total power): f0 = 4.3 Hz within the zero-padded resolution, and the
    sections found lie on the oscillation."""
    rng = np.random.default_rng(1)
    t = _t(60.0)  # 3 km at 50 m/s
    x = 1e3 * rng.standard_normal(t.size)
    s = SPEED * t
    burst = (s > 1400.0) & (s < 1600.0)
    x[burst] += 8e3 * np.sin(2 * np.pi * 4.3 * t[burst])
    f0, starts = instability_frequency(t, x, SPEED)
    assert f0 == pytest.approx(4.3, abs=0.05)
    assert np.all((starts > 1300.0) & (starts < 1600.0))


def test_csv_json_and_plot(tmp_path):
    import csv
    import json

    from figcheck import assert_png_drawn, has_curve
    from railstab.plots.figure import save_figure
    from railstab.plots.track import plot_stability_assessment

    t = _t(10.0)
    sy = np.column_stack([8e3 * np.sin(2 * np.pi * 5 * t), 2e3 * np.sin(2 * np.pi * 5 * t)])
    a = assess_running_stability(t, SPEED, sum_y=sy, static_wheelset_load=160e3)
    a.to_csv(tmp_path / "a.csv")
    a.to_json(tmp_path / "a.json")
    head = (tmp_path / "a.csv").read_text().splitlines()[0]
    assert head == "criterion,channel,distance_m,value,limit,unit"
    rows = list(csv.DictReader((tmp_path / "a.csv").open()))
    gain = _butterworth_zero_phase_gain(5.0, 3.0, 7.0)
    for channel, amp in (("wheelset1", 8e3), ("wheelset2", 2e3)):
        rms = [r for r in rows if r["criterion"] == "sum_y_rms" and r["channel"] == channel]
        # 10 s at 50 m/s in 100 m windows every 10 m: the sine's rms A/√2 |H|² inside, the
        # Q0 = 80 kN limit ½ (10 + 2·80/3) kN, in N
        assert len(rms) == 40 and all(r["unit"] == "N" for r in rms)
        assert [float(r["value"]) for r in rms[10:-10]] == pytest.approx(
            [amp / math.sqrt(2) * gain] * 20, rel=2e-4)
        assert all(float(r["limit"]) == pytest.approx(0.5 * (10e3 + 2 * 80e3 / 3), rel=1e-6)
                   for r in rms)
    d = json.loads((tmp_path / "a.json").read_text())
    assert d["verdict"] == "pass" and d["criteria"][0]["f0_hz"] == pytest.approx(5.0, abs=0.05)
    fig = plot_stability_assessment(a)
    png = save_figure(fig, tmp_path / "a.png")
    assert_png_drawn(png, fig)
    # the ΣY rms panel: each channel in kN at the window centres (+50 m), and the limit line
    r = a["sum_y_rms"]
    for j in range(2):
        assert has_curve(fig, r.distance + 50.0, r.values[:, j] * 1e-3)
    limit = [line.get_ydata()[0] for line in fig.axes[0].get_lines()
             if line.get_linestyle() == "--"]
    assert limit == pytest.approx([31.67], abs=5e-3)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({}, "give at least one of sum_y"),
    ({"sum_y": np.zeros(100)}, "static_wheelset_load"),
    ({"bogie_acceleration": np.zeros(100)}, "bogie_mass"),
    ({"sum_y": np.zeros(99), "static_wheelset_load": 1e5}, "sum_y must have shape"),
])
def test_bad_assessment_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        assess_running_stability(np.arange(100) / FS, SPEED, **kwargs)
