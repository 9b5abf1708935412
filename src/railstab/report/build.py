"""The model report: compute everything once (:func:`compute_report`), then draw and write one
self-contained HTML page (:func:`build_report`).

Contents: the model's parameters; its contact geometry (Δr and the equivalent conicity); the
root locus and damping vs speed; the critical speeds (linear Hopf point; quasilinear, automatic
— the fold of its branch — with the seed paper's rule A = the flange clearance beside it, or
at a given amplitude; nonlinear by time integration when it fits the time budget); the
bifurcation diagram; the convergence history of the quasilinear iteration; the versions of
railstab, numpy, scipy, numba and Python; and the SHA-256 of the inputs — the validated
parameter dict as canonical JSON (:func:`railstab.studies.journal.canonical_json`), so that
two reports of the same inputs carry the same hash whatever the file or overrides they came
from.
"""

from __future__ import annotations

import datetime as _dt
import platform
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..analysis.linear import critical_speed, eigen_sweep
from ..analysis.nonlinear.search import bisection
from ..analysis.quasilinear import quasilinear_branch, quasilinear_critical_speed, quasilinear_point
from ..analysis.quasilinear.fold import amplitude_range
from ..analysis.status import Status
from ..geometry import equivalent_conicity
from ..plots.figure import save_figure
from ..plots.linear import plot_eigen_sweep
from ..plots.quasilinear import plot_branch, plot_convergence
from ..plots.studies import plot_contact_geometry
from ..records import write_text
from ..studies.journal import canonical_json, fingerprint
from ..studies.keys import base_parameters
from ..units import KMH
from ..vehicle.model import build_model
from . import html as H

Log = Callable[[str], None]


class _OverBudget(Exception):
    pass


@dataclass
class ReportData:
    """Everything the report shows (SI)."""

    params: dict[str, Any]
    model: Any
    input_hash: str
    linear: Any
    eigen: Any
    quasilinear: Any
    branch: Any
    conicity: Any
    nonlinear: Any = None
    nonlinear_note: str = ""
    convergence: Any = None
    timings: dict[str, float] = field(default_factory=dict)
    versions: dict[str, str] = field(default_factory=dict)
    created: str = ""


def versions() -> dict[str, str]:
    import matplotlib
    import numba
    import scipy

    return {"railstab": __version__, "numpy": np.__version__, "scipy": scipy.__version__,
            "numba": numba.__version__, "matplotlib": matplotlib.__version__,
            "python": platform.python_version(), "platform": platform.platform()}


def input_hash(params: dict[str, Any]) -> str:
    """SHA-256 (hex) of the validated parameters as canonical JSON."""
    return fingerprint(params)


def _nonlinear(model, budget_s: float, log: Log):
    """Nonlinear critical speed (bisection) or None, with a note; stops when the estimate of
    the search's time exceeds ``budget_s``."""
    t0 = time.perf_counter()

    def progress(record, done, planned):
        elapsed = time.perf_counter() - t0
        estimate = elapsed / max(done, 1) * max(planned, done)
        if elapsed > budget_s or (done >= 2 and estimate > 1.5 * budget_s):
            raise _OverBudget(f"left out: the search would take about {estimate:.0f} s, over "
                              f"the budget of {budget_s:g} s (--budget)")

    try:
        result = bisection(model, progress=progress)
    except _OverBudget as exc:
        return None, str(exc)
    log(f"nonlinear critical speed in {time.perf_counter() - t0:.1f} s")
    return result, ""


def compute_report(model: Any, overrides: Any = (), *, amplitude: float | None = None,
                   amplitudes: Any = None, nonlinear: bool = True, budget_s: float = 180.0,
                   log: Log | None = None) -> ReportData:
    """Run the analyses of the report (linear, quasilinear, branch, nonlinear, geometry)."""
    say = log or (lambda text: None)
    params = base_parameters(model, overrides)
    amps = None if amplitudes is None else np.asarray(amplitudes, dtype=float)
    if amps is not None and (amps.size < 2 or np.any(np.diff(amps) <= 0) or amps.min() <= 0):
        raise ValueError("--amplitudes: at least 2 increasing amplitudes > 0")
    times: dict[str, float] = {}
    t = time.perf_counter()
    vm = build_model(params)
    lin = critical_speed(vm)
    vref = lin.critical_speed_ms or 100.0
    sweep = eigen_sweep(vm, np.linspace(0.05 * vref, 1.5 * vref, 150))
    times["linear"] = time.perf_counter() - t
    say(f"linear: {lin.message}")
    t = time.perf_counter()
    # the automatic quasilinear critical speed (the fold of the branch), or at --amplitude
    ql = quasilinear_critical_speed(
        vm, amplitude, amplitudes=None if amps is None else (float(amps.min()),
                                                             float(amps.max())))
    # the iteration at the critical speed from the Taylor coefficients (the search itself
    # warm-starts each point from the last, so its final point takes a step or two)
    conv = None
    if ql.critical_speed_ms is not None and ql.amplitude_m is not None:
        conv = quasilinear_point(vm, ql.critical_speed_ms, ql.amplitude_m)
    branch = (quasilinear_branch(vm, amps) if amps is not None and amps.size >= 3
              else ql.branch)
    if branch is None:  # at one amplitude: the branch over the automatic range
        a0, a1, _ = amplitude_range(vm)
        branch = quasilinear_branch(vm, np.geomspace(a0, a1, 12))
    times["quasilinear"] = time.perf_counter() - t
    say(f"quasilinear: {ql.message}; branch fold {branch.fold_speed_ms}")
    table = vm.contact.table
    half = 0.5 * float(table.y[-1] - table.y[0])
    camps = np.linspace(0.5e-3, 0.9 * half, 24)
    try:
        con = equivalent_conicity(table, camps)
    except ValueError as exc:  # an amplitude whose turning points leave the table
        say(f"conicity: {exc}")
        con = equivalent_conicity(table, camps[camps <= 0.5 * half])
    nl, note = None, ""
    if nonlinear:
        t = time.perf_counter()
        nl, note = _nonlinear(vm, budget_s, say)
        times["nonlinear"] = time.perf_counter() - t
    else:
        note = "left out (--no-nonlinear)"
    return ReportData(params, vm, input_hash(params), lin, sweep, ql, branch, con, nl, note,
                      conv, times, versions(),
                      _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"))


def flatten(params: Any, prefix: str = "") -> list[tuple[str, Any]]:
    """(dotted key, value) rows of a parameter dict; list items by name, vectors as values."""
    rows: list[tuple[str, Any]] = []
    if isinstance(params, dict):
        for k, v in params.items():
            rows += flatten(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(params, list) and params and all(isinstance(i, dict) for i in params):
        for i, item in enumerate(params):
            rows += flatten({k: v for k, v in item.items() if k != "name"},
                            f"{prefix}.{item.get('name', i)}")
    else:
        rows.append((prefix, params))
    return rows


def _speed_row(name: str, definition: str, v: float | None, f: float | None,
               status: Status | None, message: str) -> list[Any]:
    """One row of the critical-speed table; its ``status`` (the result's
    :class:`~railstab.analysis.status.Status`) marked good when it is a verdict."""
    shown = "–" if status is None else H.Raw(
        f'<span class="{"ok" if status.converged else "bad"}">{H.esc(status.value)}</span>')
    return [name, definition, None if v is None else round(v * KMH, 1),
            None if v is None else round(v, 2), None if f is None else round(f, 3), shown,
            message]


def _columns(rows: list[tuple[str, Any]]) -> str:
    half = (len(rows) + 1) // 2
    return ('<div class="cols">' + H.table(["key", "value"], rows[:half], cls="params")
            + H.table(["key", "value"], rows[half:], cls="params") + "</div>")


def render(data: ReportData, figures: dict[str, Path]) -> str:
    """The HTML page of ``data`` with the figure files embedded."""
    p, vm = data.params, data.model
    lin, ql, br, nl = data.linear, data.quasilinear, data.branch, data.nonlinear
    speeds = [
        _speed_row("linear", "Hopf point of the Taylor-linearised model", lin.critical_speed_ms,
                   lin.frequency_hz, lin.status, lin.message),
    ]
    if ql.branch_kind is not None or ql.seed_rule is not None:  # the automatic result
        at = "" if ql.amplitude_m is None else f" at A = {ql.amplitude_m * 1e3:.3g} mm"
        speeds.append(_speed_row(f"quasilinear ({ql.branch_kind or 'automatic'})",
                                 ql.definition, ql.critical_speed_ms, ql.frequency_hz,
                                 ql.status, ql.message + at))
        rule = ql.seed_rule
        if rule is not None:
            speeds.append(_speed_row(
                f"quasilinear, A = {rule.amplitude_m * 1e3:.3g} mm",
                "the seed paper's rule: zero damping of the quasilinear cycle at A = the flange "
                "clearance (real profiles: the flange-contact displacement)",
                rule.critical_speed_ms, rule.frequency_hz, rule.status, rule.message))
    else:
        fold = br.fold()
        speeds += [
            _speed_row(f"quasilinear, A = {ql.amplitude_m * 1e3:g} mm",
                       "zero damping of the quasilinear cycle at amplitude A",
                       ql.critical_speed_ms, ql.frequency_hz, ql.status, ql.message),
            _speed_row("quasilinear fold", "lowest speed of the quasilinear limit-cycle branch "
                       "(estimate of the nonlinear critical speed)", br.fold_speed_ms,
                       None if br.fold_index is None else float(br.frequencies[br.fold_index]),
                       fold.status, fold.message)]
    if nl is not None:
        speeds.append(_speed_row("nonlinear", "lowest speed with sustained hunting (bisection "
                                 "on time integrations from the hunting mode)",
                                 nl.critical_speed_ms, nl.frequency_hz, nl.status,
                                 nl.message))
    else:
        speeds.append(["nonlinear", "time integration", None, None, None, "–",
                       data.nonlinear_note])
    body = [f"<h1>railstab report: {H.esc(vm.name)}</h1>",
            f'<p class="sub">{H.esc(p.get("description", ""))}<br>source: '
            f'{H.esc(p.get("source", ""))}<br>created {H.esc(data.created)} · inputs SHA-256 '
            f'<span class="mono">{H.esc(data.input_hash)}</span></p>',
            "<h2>Critical speeds</h2>",
            H.table(["method", "definition", "V [km/h]", "V [m/s]", "f [Hz]", "status",
                     "message"], speeds)]
    if nl is not None and nl.runs:
        runs = [[r.get("speed_ms"), "hunting" if r.get("hunting") else "decaying",
                 r.get("amplitude_m"), r.get("frequency_hz")] for r in nl.runs]
        body.append("<details><summary>nonlinear runs</summary>"
                    + H.table(["V [m/s]", "end of run", "amplitude [m]", "f [Hz]"], runs)
                    + "</details>")
    body += [f"<p>{vm.n_dof} degrees of freedom: <span class=\"mono\">"
             f"{H.esc(', '.join(vm.dof_names))}</span>. Contact: {H.esc(p['contact']['profile'])} "
             f"profiles, creep law {H.esc(p['contact']['law'])}, μ = "
             f"{p['contact']['friction']:g}.</p>",
             "<h2>Contact geometry and equivalent conicity</h2>",
             H.figure(figures["geometry"], "Rolling-radius difference Δr(y) of the model's "
                      "contact table and the equivalent conicity tanγe(ŷ) (EN 15302 method).",
                      "contact geometry"),
             "<h2>Linear analysis: root locus and damping vs speed</h2>",
             H.figure(figures["eigen"], "Eigenvalues of the Taylor-linearised model over speed "
                      "(modes tracked); the red line is the linear critical speed.",
                      "root locus"),
             "<h2>Quasilinear bifurcation diagram</h2>",
             H.figure(figures["branch"], "Limit-cycle branch A(V) of the quasilinear method: "
                      "stable cycles solid, unstable dashed; its fold estimates the nonlinear "
                      "critical speed.", "bifurcation diagram", narrow=True),
             H.table(["A [mm]", "V [km/h]", "f [Hz]", "cycle", "converged", "status"],
                     [[r["amplitude_mm"], None if r["speed_kmh"] is None
                       else round(r["speed_kmh"], 1), r["frequency_hz"],
                       "stable" if r["stable"] else "unstable", r["converged"], r["status"]]
                      for r in br.rows()]),
             "<h2>Convergence of the quasilinear iteration</h2>"]
    if "convergence" in figures:
        amp_mm = (ql.amplitude_m or 0.0) * 1e3
        body.append(H.figure(figures["convergence"], f"Iteration at the quasilinear critical "
                             f"speed, A = {amp_mm:.3g} mm, started from the Taylor "
                             "coefficients: eigenvalue, frequency and residual of the "
                             "harmonic balance.", "convergence"))
    else:
        body.append(f'<p class="note">no converged point to show ({H.esc(ql.message)})</p>')
    body += ["<h2>Model parameters</h2>",
             "<p>The validated parameters (SI: m, kg, kg m², N/m, N s/m, N, rad); their hash is "
             "below.</p>" + _columns(flatten(p)),
             "<h2>Versions and inputs</h2>",
             H.table(["package", "version"], list(data.versions.items())),
             H.table(["step", "wall time [s]"], [[k, round(v, 2)]
                                                 for k, v in data.timings.items()]),
             f"<p>SHA-256 of the inputs (validated parameters as canonical JSON: sorted keys, "
             f"no spaces, exact floats): <span class=\"mono\">{H.esc(data.input_hash)}</span></p>",
             "<details><summary>canonical JSON of the inputs</summary><pre class=\"mono\" "
             "style=\"white-space: pre-wrap\">" + H.esc(canonical_json(p)) + "</pre></details>"]
    return H.page(f"railstab report: {vm.name}", "\n".join(body))


def draw(data: ReportData, directory: Path) -> dict[str, Path]:
    """The report's figures as PNG files in ``directory``."""
    d = Path(directory)
    name = data.model.name
    figures = {"geometry": plot_contact_geometry(data.model.contact.table, data.conicity,
                                                 title=f"{name}: contact geometry"),
               "eigen": plot_eigen_sweep(data.eigen, title=f"{name}: linear",
                                         critical_speed_ms=data.linear.critical_speed_ms),
               "branch": plot_branch(data.branch,
                                     title=f"{name}: quasilinear bifurcation diagram",
                                     linear_speed_ms=data.linear.critical_speed_ms,
                                     clearance_m=data.model.flange_clearance)}
    point = data.convergence or data.quasilinear.point
    if point is not None and point.history:
        figures["convergence"] = plot_convergence(
            list(point.history),
            title=f"{name}: quasilinear iteration at {point.speed * KMH:.1f} km/h, "
                  f"A = {point.amplitude * 1e3:.3g} mm")
    return {key: save_figure(fig, d / f"{key}.png") for key, fig in figures.items()}


def build_report(model: Any, output: Path | str, overrides: Any = (), *,
                 amplitude: float | None = None, amplitudes: Any = None, nonlinear: bool = True,
                 budget_s: float = 180.0, log: Log | None = None) -> Path:
    """Compute, draw and write the report of ``model`` to ``output`` (HTML); returns the path.

    Parameters
    ----------
    model : str, Path, dict or VehicleModel
        The vehicle.
    output : path
        The ``.html`` file.
    overrides : iterable of str
        ``KEY=VALUE`` applied first.
    amplitude : float, optional
        Amplitude [m] of the quasilinear critical speed (default: automatic, the fold of the
        quasilinear branch).
    amplitudes : array, optional
        Amplitudes [m] of the quasilinear branch (default: the automatic search's own points).
    nonlinear : bool
        Include the nonlinear critical speed (bisection on time integrations).
    budget_s : float
        Time budget [s] of the nonlinear search: it is abandoned (and the page says so) when
        its estimated duration exceeds it.
    """
    output = Path(output)
    if output.suffix.lower() not in (".html", ".htm"):  # before any work
        raise ValueError(f"output: the report is an .html file, got {output.name!r}")
    data = compute_report(model, overrides, amplitude=amplitude, amplitudes=amplitudes,
                          nonlinear=nonlinear, budget_s=budget_s, log=log)
    with tempfile.TemporaryDirectory() as tmp:
        text = render(data, draw(data, Path(tmp)))
    return write_text(output, text)  # atomic: a failed write leaves an old page as it was
