"""The nonlinear method: time integration of the full model, the nonlinear critical speed and
the bifurcation diagram by continuation in time.

- :mod:`~railstab.analysis.nonlinear.simulation`: one run — :class:`Perturbation`,
  :func:`hunting_mode`, :func:`initial_state`, :func:`simulate` -> :class:`Simulation`;
- :mod:`~railstab.analysis.nonlinear.runs`: :class:`RunOptions`, :func:`run_point`,
  :func:`default_perturbation`, the shared pool :func:`default_executor`;
- :mod:`~railstab.analysis.nonlinear.search`: :func:`bisection`, :func:`ramp` ->
  :class:`NonlinearCriticalSpeed`;
- :mod:`~railstab.analysis.nonlinear.diagram`: :func:`bifurcation` -> :class:`BifurcationDiagram`,
  :func:`clearance_sweep` -> :class:`ClearanceSweep`;
- :mod:`~railstab.analysis.nonlinear.response`: the EN 14363 instability criterion (the
  classification of a response is the hunting criterion's,
  :func:`railstab.analysis.criterion.classify_response`);
- :mod:`~railstab.analysis.nonlinear.checks`: checks of the settings of a run.
"""

from __future__ import annotations

from .checks import check_run, check_step
from .diagram import BifurcationDiagram, ClearanceSweep, bifurcation, clearance_sweep
from .response import EN14363Result, en14363_instability, en14363_limit
from .runs import RunOptions, default_executor, default_perturbation, run_many, run_point
from .search import NonlinearCriticalSpeed, bisection, linear_speed_range, ramp
from .simulation import (
    Perturbation,
    Simulation,
    hunting_mode,
    initial_state,
    n_states,
    simulate,
    table_half_width,
)

__all__ = ["BifurcationDiagram", "ClearanceSweep", "EN14363Result", "NonlinearCriticalSpeed",
           "Perturbation", "RunOptions", "Simulation", "bifurcation",
           "bisection", "check_run", "check_step", "clearance_sweep",
           "default_executor", "default_perturbation", "en14363_instability", "en14363_limit",
           "hunting_mode", "initial_state", "linear_speed_range",
           "n_states", "ramp", "run_many",
           "run_point", "simulate", "table_half_width"]
