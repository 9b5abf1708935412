"""Optimisation: maximise the critical speed over bounded parameters, with linear constraints.

The objective is the critical speed of one method (:class:`~railstab.studies.points.Method`):
``quasilinear`` at an amplitude, ``fold`` (the fold of the quasilinear branch, the
quasilinear estimate of the nonlinear critical speed) or ``linear``. It is maximised by
``scipy.optimize.differential_evolution`` — global, derivative-free (the critical speed of a
model with clearances and real profiles is not smooth), and parallel: each generation's
population goes to the executor at once through DE's ``workers=`` map. Constraints
``sum(c_i key_i) <= b`` are linear in the parameters (:func:`~railstab.studies.keys.
parse_constraint`); a key that is not optimised enters as its constant value.

The objective value of a point is ``-V``; a point that finds no instability up to ``v_max``
counts as ``-v_max`` (the best the range can tell), one that fails, does not converge or is
unstable at ``v_min`` counts as 0 (worst). Every evaluation is journalled as it comes; with
the same seed DE repeats its path exactly, so ``resume`` takes the journalled evaluations
instead of recomputing them (``maxiter`` is not part of the fingerprint: a finished run can
be resumed with a larger one to go on). The nominal design is evaluated first, for
comparison.

References
----------
Storn, R., Price, K. (1997). Differential evolution — a simple and efficient heuristic for
global optimization over continuous spaces. *J. Global Optim.* 11, 341-359.
Lampinen, J. (2002). A constraint handling approach for the differential evolution algorithm.
*Proc. CEC 2002*, 1468-1473 (the feasibility rules of scipy's implementation).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import limits
from ..numerics.executors import describe, run_tasks, study_executor
from ..records import write_csv, write_json, write_text
from ..units import KMH
from ..vehicle.load import to_yaml
from ..vehicle.schema import validate
from ..vehicle.spec import VEHICLE
from .journal import Journal, NullJournal, fingerprint
from .keys import (
    Constraint,
    apply,
    assignments,
    base_parameters,
    check_bounds,
    check_values,
    get_value,
    parse_constraint,
    resolve,
)
from .points import PRELOAD, Method, PointTask, evaluate_point
from .sweep import make_method

if TYPE_CHECKING:
    from matplotlib.figure import Figure

OBJECTIVES = ("quasilinear", "fold", "linear")
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class Design:
    """The design variables: keys, the concrete parameters each sets, bounds [SI]."""

    keys: tuple[str, ...]
    paths: tuple[tuple[str, ...], ...]
    lower: np.ndarray
    upper: np.ndarray

    def overrides(self, x: Sequence[float]) -> tuple[str, ...]:
        out: list[str] = []
        for paths, v in zip(self.paths, x, strict=True):
            out += assignments(list(paths), float(v))
        return tuple(out)

    def values(self, x: Sequence[float]) -> dict[str, float]:
        return {k: float(v) for k, v in zip(self.keys, x, strict=True)}


def objective_value(row: dict[str, Any], v_max: float) -> float:
    """-V of a row (see the module docstring for failed and stable points)."""
    if row["status"] == "found":
        return -float(row["critical_speed_ms"])
    if row["status"] == "stable_in_range":
        return -float(v_max)
    return 0.0


def linear_constraints(params: dict[str, Any], design: Design, constraints: Sequence[Any]
                       ) -> tuple[list[Constraint], np.ndarray, np.ndarray]:
    """Rows ``A x <= b`` of the constraints (checked, constants moved to ``b``)."""
    parsed = [c if isinstance(c, Constraint) else parse_constraint(c) for c in constraints]
    owner = {p: j for j, paths in enumerate(design.paths) for p in paths}
    rows, bounds, kept = [], [], []
    for c in parsed:
        a = np.zeros(len(design.keys))
        const = 0.0
        for coef, key in c.terms:
            paths = resolve(params, key)
            js = {owner.get(p) for p in paths}
            if len(js) > 1:
                raise ValueError(f"--constraint {c.text!r}: {key} mixes optimised and fixed "
                                 "parameters, or several design variables")
            j = js.pop()
            if j is None:
                vals = {get_value(params, p) for p in paths}
                if len(vals) > 1:
                    raise ValueError(f"--constraint {c.text!r}: {key} matches parameters of "
                                     "different values")
                const += coef * vals.pop()
            else:
                a[j] += coef
        sign = 1.0 if c.sense == "<=" else -1.0
        if not a.any():
            if sign * const > sign * c.bound:
                raise ValueError(f"--constraint {c.text!r}: involves no optimised parameter and "
                                 f"is violated by the model ({const:g})")
            continue  # always satisfied
        rows.append(sign * a)
        bounds.append(sign * (c.bound - const))
        kept.append(c)
    A = np.array(rows).reshape(len(rows), len(design.keys))
    b = np.array(bounds)
    if rows:
        # a feasible point must exist within the bounds (checked on the box's corners and
        # centre; a linear program would be exact, this catches the usual mistakes)
        corners = np.array(np.meshgrid(*[[lo, hi] for lo, hi in zip(design.lower, design.upper,
                                                                    strict=True)]))
        pts = np.vstack([corners.reshape(len(design.keys), -1).T,
                         0.5 * (design.lower + design.upper)])
        if not np.any(np.all(pts @ A.T <= b + 1e-12 * np.abs(b), axis=1)):
            from scipy.optimize import linprog

            lp = linprog(np.zeros(len(design.keys)), A_ub=A, b_ub=b,
                         bounds=list(zip(design.lower, design.upper, strict=True)))
            if lp.status == 2:
                raise ValueError("--constraint: no design within the bounds satisfies the "
                                 "constraints")
    return kept, A, b


@dataclass(frozen=True)
class OptimisationResult:
    """The best design found, with every evaluation."""

    model: str
    method: Method
    design: Design
    constraints: tuple[Constraint, ...]
    best_x: dict[str, float]
    best_row: dict[str, Any]
    nominal_row: dict[str, Any]
    history: tuple[dict[str, Any], ...] = field(repr=False)
    generations: tuple[dict[str, Any], ...] = field(repr=False)
    success: bool = False
    message: str = ""
    best_params: dict[str, Any] = field(default_factory=dict, repr=False)
    fingerprint: str = ""
    computed: int = 0
    reused: int = 0
    executor: str = ""
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def best_speed_ms(self) -> float | None:
        return self.best_row.get("critical_speed_ms")

    @property
    def nominal_speed_ms(self) -> float | None:
        return self.nominal_row.get("critical_speed_ms")

    def history_rows(self) -> list[dict[str, Any]]:
        out = []
        for r in self.history:
            row = {"evaluation": r["index"], "generation": r.get("generation")}
            row.update(r["values"])
            row.update({k: r.get(k) for k in ("critical_speed_ms", "critical_speed_kmh",
                                              "frequency_hz", "status", "objective",
                                              "feasible", "best_so_far_ms", "message")})
            out.append(row)
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"study": "optimisation", "model": self.model, "method": self.method.to_dict(),
                "parameters": [{"key": k, "parameters": list(p), "lower": float(lo),
                                "upper": float(hi)}
                               for k, p, lo, hi in zip(self.design.keys, self.design.paths,
                                                       self.design.lower, self.design.upper,
                                                       strict=True)],
                "constraints": [c.to_dict() for c in self.constraints],
                "best": {"values": self.best_x, "critical_speed_ms": self.best_speed_ms,
                         "critical_speed_kmh": None if self.best_speed_ms is None
                         else self.best_speed_ms * KMH,
                         "frequency_hz": self.best_row.get("frequency_hz"),
                         "status": self.best_row.get("status"),
                         "message": self.best_row.get("message")},
                "nominal": {"critical_speed_ms": self.nominal_speed_ms,
                            "status": self.nominal_row.get("status"),
                            "message": self.nominal_row.get("message")},
                "success": self.success, "message": self.message,
                "evaluations": len(self.history), "generations": list(self.generations),
                "fingerprint": self.fingerprint, "computed": self.computed,
                "reused": self.reused, "executor": self.executor, "settings": self.settings}

    def write(self, directory: Path) -> dict[str, Path]:
        """history.csv, result.json and best.yaml (the best model as a vehicle file)."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        rows = self.history_rows()
        files = {"history": d / "history.csv", "result": d / "result.json",
                 "best": d / "best.yaml"}
        write_csv(files["history"], rows)
        write_json(files["result"], self.to_dict())
        write_text(files["best"], to_yaml(self.best_params))
        return files

    def plot(self, title: str = "") -> Figure:
        """Best critical speed [km/h] so far vs evaluation, and the evaluated designs over the
        first two parameters (:func:`railstab.plots.studies.plot_optimisation`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.studies import plot_optimisation

        return plot_optimisation(self, title=title)


class _StudyMap:
    """DE's ``workers=`` map: one generation's points at once on the executor, journalled."""

    def __init__(self, executor, base, design, method, fp, journal, done, a_ub, b_ub,
                 progress, planned):
        self.executor, self.base, self.design, self.method = executor, base, design, method
        self.fp, self.journal, self.done = fp, journal, done
        self.a_ub, self.b_ub = a_ub, b_ub
        self.progress, self.planned = progress, planned
        self.counter = 1
        self.generation = 0
        self.calls = 0
        self.rows: list[dict[str, Any]] = []
        self.reused = 0
        self.computed = 0
        self.best = None

    def _feasible(self, x: np.ndarray) -> bool:
        if self.a_ub.size == 0:
            return True
        return bool(np.all(self.a_ub @ x <= self.b_ub + 1e-9 * np.abs(self.b_ub)))

    def __call__(self, func, iterable) -> list[float]:
        del func  # the same objective, evaluated here through the executor and the journal
        xs = [np.asarray(x, dtype=float) for x in iterable]
        self.generation = self.calls  # 0: the initial population, then one per DE iteration
        self.calls += 1
        indices = list(range(self.counter, self.counter + len(xs)))
        self.counter += len(xs)
        results: dict[int, dict[str, Any]] = {}
        todo = []
        for i, x in zip(indices, xs, strict=True):
            old = self.done.get(i)
            if old is not None and np.array_equal(np.asarray(old["x"], dtype=float), x):
                results[i] = old
                self.reused += 1
            else:
                todo.append(PointTask(i, self.base, self.design.overrides(x), self.method,
                                      self.fp))
        xs_of = dict(zip(indices, xs, strict=True))

        def on_result(task: PointTask, row: dict[str, Any]) -> None:
            x = xs_of[task.index]
            row["x"] = [float(v) for v in x]
            row["values"] = self.design.values(x)
            row["generation"] = self.generation
            row["objective"] = objective_value(row, self.method.speed_range[1])
            row["feasible"] = self._feasible(x)
            self.journal.append(row)
            results[task.index] = row
            self.computed += 1
            if self.progress is not None:
                self.progress(len(self.rows) + len(results), self.planned)

        run_tasks(self.executor, evaluate_point, todo, on_result)
        out = []
        for i in indices:
            row = results[i]
            if row["feasible"] and (self.best is None or row["objective"] < self.best["objective"]):
                self.best = row
            row["best_so_far_ms"] = None if self.best is None else -self.best["objective"]
            self.rows.append(row)
            out.append(float(row["objective"]))
        if self.progress is not None:
            self.progress(len(self.rows), self.planned)
        return out


def _serial_objective(x):  # pragma: no cover - DE calls the map, never this
    raise RuntimeError("the objective is evaluated through the study map")


def optimise(model: Any, bounds: Mapping[str, tuple[float, float]],
             objective: str = "quasilinear", amplitude: float | None = None, *,
             constraints: Sequence[Any] = (), overrides: Any = (), executor: Any = None,
             workers: int | None = None, maxiter: int = 15, popsize: int = 8, seed: int = 1,
             tol: float = 1e-3, output: Path | str | None = None, resume: bool = False,
             progress: Progress | None = None, **method_options: Any) -> OptimisationResult:
    """Maximise the critical speed over ``bounds`` by differential evolution.

    Parameters
    ----------
    model : str, Path, dict or VehicleModel
        The vehicle.
    bounds : mapping
        ``{key: (lo, hi)}`` [SI]; keys as ``--set``, patterns allowed (all matches move
        together).
    objective : str
        ``quasilinear`` (at ``amplitude``), ``fold`` or ``linear``.
    amplitude : float, optional
        [m] for ``quasilinear`` (default: flange clearance of conical wheels, else 3 mm).
    constraints : sequence of str or Constraint
        ``"[c*]KEY [+ ...] <= VALUE"`` (or ``>=``), linear in the parameters.
    maxiter, popsize, seed, tol
        Of ``scipy.optimize.differential_evolution`` (population ``popsize * len(bounds)``).
    output : path, optional
        A directory: ``journal.jsonl`` as the evaluations come, then ``history.csv``,
        ``result.json`` and ``best.yaml``.
    overrides, executor, workers, resume, progress, method_options
        As :func:`~railstab.studies.sweep.sweep`.
    """
    from scipy.optimize import LinearConstraint, differential_evolution

    if objective not in OBJECTIVES:
        raise ValueError(f"--objective: must be one of {', '.join(OBJECTIVES)}; "
                         f"got {objective!r}")
    for name, v in (("--maxiter", maxiter), ("--popsize", popsize)):
        if int(v) < 1:
            raise ValueError(f"{name}: must be >= 1, got {v!r}")
    if resume and output is None:
        raise ValueError("--resume: needs -o/--output (the study's journal lives there)")
    if not bounds:
        raise ValueError("--param: give at least one parameter KEY=LO:HI to optimise")
    evaluations = 1 + int(popsize) * len(bounds) * (int(maxiter) + 1)
    limits.check_count("--maxiter/--popsize", evaluations, limits.MAX_STUDY_POINTS,
                       f"evaluations (1 + popsize {int(popsize)} x {len(bounds)} parameters x "
                       f"(maxiter {int(maxiter)} + 1))", " of one study")
    base = base_parameters(model, overrides)
    meth = make_method(base, objective, amplitude, **method_options)
    keys, paths, lo, hi = [], [], [], []
    seen: set[str] = set()
    for key, (a, b) in bounds.items():
        check_bounds(key, float(a), float(b))
        ps = resolve(base, key)
        if seen & set(ps):
            raise ValueError(f"--param {key}: overlaps another optimised parameter")
        seen |= set(ps)
        check_values(base, key, ps, [a, b])
        keys.append(key)
        paths.append(tuple(ps))
        lo.append(float(a))
        hi.append(float(b))
    design = Design(tuple(keys), tuple(paths), np.array(lo), np.array(hi))
    kept, a_ub, b_ub = linear_constraints(base, design, constraints)
    settings = {"popsize": int(popsize), "seed": int(seed), "tol": float(tol),
                "maxiter": int(maxiter), "init": "latinhypercube", "updating": "deferred",
                "polish": False}
    ub_rows = {"a_ub": a_ub.tolist(), "b_ub": b_ub.tolist()}
    study = {"model": base, "method": meth.to_dict(),
             "parameters": [[k, list(p), a, b] for k, p, a, b in zip(keys, paths, lo, hi,
                                                                      strict=True)],
             "constraints": [c.to_dict() for c in kept],
             "de": {k: v for k, v in settings.items() if k != "maxiter"}}
    fp = fingerprint({"kind": "optimisation", **study})
    planned = 1 + int(popsize) * len(keys) * (int(maxiter) + 1)
    out_dir = None if output is None else Path(output)
    if out_dir is not None and out_dir.exists() and not out_dir.is_dir():
        raise ValueError(f"-o/--output: {out_dir} is a file; optimise writes a directory")
    with study_executor(executor, workers, preload=PRELOAD,
                        points=int(popsize) * len(keys)) as ex:
        where = describe(ex)
        journal = Journal(out_dir / "journal.jsonl", "optimisation", study, fp, resume) \
            if out_dir is not None else NullJournal()
        with journal:
            done = {int(r["index"]): r for r in journal.rows}
            study_map = _StudyMap(ex, base, design, meth, fp, journal, done, a_ub, b_ub,
                                  progress, planned)
            nominal = done.get(0)
            if nominal is None:
                nominal = evaluate_point(PointTask(0, base, (), meth, fp))
                nominal["x"] = [get_value(base, p[0]) for p in paths]
                nominal["values"] = design.values(nominal["x"])
                nominal["objective"] = objective_value(nominal, meth.speed_range[1])
                journal.append(nominal)
            generations: list[dict[str, Any]] = []

            def callback(intermediate_result) -> None:
                best = study_map.best
                generations.append({"generation": study_map.generation,
                                    "evaluations": len(study_map.rows),
                                    "best_speed_ms": None if best is None
                                    else -best["objective"],
                                    "best": None if best is None else best["values"]})

            cons = () if a_ub.size == 0 else (LinearConstraint(a_ub, -np.inf, b_ub),)
            res = differential_evolution(
                _serial_objective, list(zip(lo, hi, strict=True)), maxiter=int(maxiter),
                popsize=int(popsize), tol=float(tol), seed=int(seed), workers=study_map,
                updating="deferred", polish=False, init="latinhypercube", constraints=cons,
                callback=callback)
    best = study_map.best
    if best is None:
        raise ValueError("optimise: no feasible design was evaluated")
    best_x = design.values(best["x"])

    best_params = validate(apply(base, list(design.overrides(best["x"]))), VEHICLE)
    result = OptimisationResult(
        str(base["name"]), meth, design, tuple(kept), best_x, best, nominal,
        tuple(study_map.rows), tuple(generations), bool(res.success), str(res.message),
        best_params, fp, study_map.computed, study_map.reused, where, {**settings, **ub_rows})
    if out_dir is not None:
        result.write(out_dir)
    return result
