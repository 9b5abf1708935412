"""Checks of written figures by their content, not their file size.

A figure test should fail when the figure is blank, has the wrong size, or draws other numbers
than the ones the command computed and wrote beside it. :func:`capture_figures` records every
figure saved while a command runs (whatever module saves it), :func:`assert_png_drawn` opens
the PNG and checks its size in pixels against the figure's own (size in inches × dpi) and that
it is neither empty nor one block of ink, and :func:`curves` gives the (x, y) data of every
line drawn, to compare with the CSV or JSON the command wrote.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure


def capture_figures(monkeypatch) -> list[Figure]:
    """Record every :class:`~matplotlib.figure.Figure` that is saved from now on."""
    saved: list[Figure] = []
    original = Figure.savefig

    def savefig(self, *args, **kwargs):
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    return saved


def assert_png_drawn(path: str | Path, fig: Figure | None = None,
                     min_ink: float = 0.01) -> np.ndarray:
    """Open the PNG at ``path``; check it is a PNG, of ``fig``'s size in pixels (when given),
    and drawn: between ``min_ink`` and 90 % of its pixels darker than near-white, with more
    than a handful of grey levels (text, lines). Returns the grey image (0-255)."""
    from PIL import Image

    with Image.open(path) as image:
        assert image.format == "PNG", image.format
        if fig is not None:
            width, height = fig.get_size_inches() * fig.dpi
            assert abs(image.size[0] - width) < 1 and abs(image.size[1] - height) < 1, \
                (image.size, width, height)
        grey = np.asarray(image.convert("L"), dtype=float)
    ink = float((grey < 240).mean())
    assert min_ink < ink < 0.9, f"{path}: {ink:.1%} of the pixels drawn"
    assert np.unique(grey).size > 16, f"{path}: only {np.unique(grey).size} grey levels"
    return grey


def curves(fig: Figure) -> list[tuple[np.ndarray, np.ndarray]]:
    """The (x, y) data of every line of every axes of ``fig`` (at least two points each)."""
    out = []
    for ax in fig.axes:
        for line in ax.get_lines():
            x = np.asarray(line.get_xdata(), dtype=float)
            y = np.asarray(line.get_ydata(), dtype=float)
            if x.size >= 2:
                out.append((x, y))
    return out


def has_curve(fig: Figure, x, y, rel: float = 1e-9) -> bool:
    """Whether some line of ``fig`` draws exactly the points (x, y) (to ``rel``)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    for cx, cy in curves(fig):
        if cx.shape == x.shape and np.allclose(cx, x, rtol=rel, atol=0.0, equal_nan=True) \
                and np.allclose(cy, y, rtol=rel, atol=1e-300, equal_nan=True):
            return True
    return False
