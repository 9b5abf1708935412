"""railstab.plots: every function returns a matplotlib Figure; one helper saves PNG or SVG.

Drawing only, so the inputs are small results: computed ones where they are cheap (an eigen
sweep of the Wickens wheelset, a short run, creep curves) and hand-made records of the result
types otherwise (the plots read nothing but the fields).
"""

import subprocess
import sys
from xml.etree import ElementTree

import numpy as np
import pytest
from matplotlib.figure import Figure

from figcheck import assert_png_drawn, curves, has_curve
from railstab.plots.figure import save_figure

# each factory returns the figure and the (x, y) data it must draw, computed here from the
# inputs by the units each figure states on its axes (km/h, mm, mrad, kN, −F/μN)


def _eigen():
    from railstab.analysis.linear import eigen_sweep
    from railstab.plots.linear import plot_eigen_sweep
    from railstab.vehicle.load import load

    sweep = eigen_sweep(load("wickens"), np.linspace(5.0, 60.0, 12))
    fig = plot_eigen_sweep(sweep, title="wickens", critical_speed_ms=40.0)
    lam = sweep.eigenvalues
    zeta = -lam.real / np.abs(lam)  # damping ratio of each tracked eigenvalue
    oscillatory = [j for j in range(lam.shape[1])
                   if 0.05 < np.abs(lam[:, j].imag).max() / (2 * np.pi) <= 30.0]
    assert oscillatory
    return fig, [(sweep.speeds * 3.6, zeta[:, j]) for j in oscillatory]


def _simulation():
    from railstab.analysis.nonlinear import Perturbation, simulate
    from railstab.plots.nonlinear import plot_simulation
    from railstab.vehicle.load import load

    model = load("wheelset")
    sim = simulate(model, 10.0, 0.5, Perturbation(0.001, shape="uniform"))
    y = sim.x[:, [model.dof_names.index(f"{w.name}.y") for w in model.wheelsets]]
    assert abs(y[0, 0]) == pytest.approx(0.001)  # the stated perturbation
    return plot_simulation(sim), [(sim.t, y[:, k] * 1e3) for k in range(y.shape[1])]


def _bifurcation():
    from railstab.analysis.nonlinear import BifurcationDiagram
    from railstab.plots.nonlinear import plot_bifurcation

    points = tuple({"direction": d, "speed_ms": v, "kind": k, "amplitude_m": a,
                    "status": "OK", "hunting": k != "decaying", "en14363_ratio": 0.5}
                   for d, v, k, a in (("down", 60.0, "limit_cycle", 0.006),
                                      ("down", 55.0, "decaying", 1e-5),
                                      ("up", 55.0, "decaying", 1e-5),
                                      ("up", 60.0, "diverging", 0.004)))
    diagram = BifurcationDiagram("made-up", points, 58.0, {"flange_clearance_m": 0.006})
    # the down chain in km/h and mm, the decaying run drawn at zero amplitude
    return plot_bifurcation(diagram, critical={"linear": 58.0}), [([198.0, 216.0], [0.0, 6.0])]


def _clearances():
    from railstab.plots.nonlinear import plot_clearance_sweep

    rows = [{"clearance_mm": c, "linear_critical_speed_ms": 62.4,
             "nonlinear_critical_speed_ms": v, "tolerance_ms": 0.25}
            for c, v in ((1.0, 62.6), (10.0, 53.3), (20.0, None))]
    return plot_clearance_sweep(rows, extra={"uniform start": rows}), [
        ([1.0, 10.0, 20.0], [62.4 * 3.6] * 3)]


def _convergence():
    from railstab.plots.quasilinear import plot_convergence

    history = [{"iteration": i, "eigenvalue": [0.0, 12.0], "speed_ms": 60 + 1 / (i + 1),
                "frequency_hz": 2.0, "residual": 10.0 ** -i} for i in range(5)]
    return plot_convergence(history), [
        (range(5), [(60 + 1 / (i + 1)) * 3.6 for i in range(5)]),
        (range(5), [2.0] * 5)]


def _comparison():
    from railstab.plots.quasilinear import plot_comparison

    rows = [{"clearance_mm": c, "linear_kmh": 224.8, "nonlinear_kmh": v,
             "quasilinear_kmh": q, "fold_kmh": None}
            for c, v, q in ((1.0, 225.3, 225.5), (10.0, 193.6, 196.0))]
    return plot_comparison(rows), [([1.0, 10.0], [224.8, 224.8]), ([1.0, 10.0], [225.3, 193.6]),
                                   ([1.0, 10.0], [225.5, 196.0])]


def _creep():
    from railstab.contact.curves import creep_curve
    from railstab.plots.contact import plot_creep_curves

    eta = np.linspace(-0.01, 0.01, 21)
    curve = creep_curve(["linear", "she"], "lateral", eta, 80e3, 6e-3, 5e-3, 0.3)
    fig = plot_creep_curves([curve], title="creep")
    # the saturating law, normalised by μN and with the sign reversed (a force opposing η)
    fy = np.asarray(curve.forces["she"].fy)
    drawn = [y for x, y in curves(fig) if x.size == eta.size]
    assert any(y == pytest.approx(-fy / (0.3 * 80e3), rel=1e-12, abs=1e-15) for y in drawn)
    return fig, []


FIGURES = [_eigen, _simulation, _bifurcation, _clearances, _convergence, _comparison, _creep]


@pytest.mark.parametrize("make", FIGURES, ids=lambda f: f.__name__.strip("_"))
def test_plots_draw_their_data_saved_as_png_and_svg(make, tmp_path):
    fig, expected = make()
    assert isinstance(fig, Figure) and fig.axes
    for x, y in expected:
        assert has_curve(fig, x, y), (x, y)
    png = save_figure(fig, tmp_path / "out" / "f.png")
    assert_png_drawn(png, fig)
    svg = ElementTree.parse(save_figure(fig, tmp_path / "f.svg")).getroot()
    assert svg.tag == "{http://www.w3.org/2000/svg}svg"
    width_in, height_in = fig.get_size_inches()  # SVG sizes are in points, 72 to the inch
    assert float(svg.get("width").removesuffix("pt")) == pytest.approx(72 * width_in, abs=0.5)
    assert float(svg.get("height").removesuffix("pt")) == pytest.approx(72 * height_in, abs=0.5)


def test_save_figure_checks_the_format(tmp_path):
    fig, _ = _convergence()
    for name in ("f.jpg", "f"):
        with pytest.raises(ValueError, match=r"written as \.png or \.svg"):
            save_figure(fig, tmp_path / name)
    assert not list(tmp_path.iterdir())


def test_importing_the_plots_leaves_the_backend_alone():
    # no matplotlib.use() at import: a user's backend (here the SVG one) stays as chosen
    code = ("import matplotlib; matplotlib.use('svg')\n"
            "import railstab.plots.contact, railstab.plots.geometry, railstab.plots.linear\n"
            "import railstab.plots.nonlinear, railstab.plots.quasilinear\n"
            "import railstab.plots.studies, railstab.plots.suspension\n"
            "print(matplotlib.get_backend())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "svg"
