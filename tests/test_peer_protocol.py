"""The peer-comparison protocol of bench/dytsi_peer.py (DYTSI's: half peak-to-peak over the last
2 s, frequency from the zero up-crossings about the mean) against closed forms on a sine."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import dytsi_peer  # noqa: E402  (bench/dytsi_peer.py)


def test_cycle_measures_of_a_biased_sine():
    t = np.arange(0.0, 10.0, 0.002)
    y = np.stack([3e-3 + 4e-3 * np.sin(2 * np.pi * 4.7 * t),
                  -1e-3 + 2e-3 * np.cos(2 * np.pi * 4.7 * t)], axis=1)
    amps, freq = dytsi_peer.cycle_measures(t, y)
    np.testing.assert_allclose(amps, [4e-3, 2e-3], rtol=2e-3)  # 2 ms sampling of the peaks
    assert freq == pytest.approx(4.7, rel=1e-3)


def test_end_of_hunting_per_bogie():
    rows = [{"speed_ms": v, "hunting": h} for v, h in (
        (70.0, [True, True, True, True]), (60.0, [False, False, True, True]),
        (55.0, [False, False, False, False]))]
    assert dytsi_peer.end_of(rows) == {"leading_bogie_ms": 70.0, "trailing_bogie_ms": 60.0}
