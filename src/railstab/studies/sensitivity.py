"""Relative sensitivities of the critical speed to the parameters of a model.

For every eligible parameter p (nominal p0) the critical speed is computed at p0(1 + h) and
p0(1 - h) and the relative sensitivity is the central difference

    S = (∂V/V)/(∂p/p) ≈ (V(p0(1+h)) - V(p0(1-h))) / (2 h V(p0)),

(error O(h²) for a smooth V(p); the one-sided values ``s_plus``, ``s_minus`` are given too:
where they differ much, V(p) has a kink or a jump there, e.g. a contact jump of real
profiles). S = 0.5 means: +1 % of p gives +0.5 % of critical speed. All 2N + 1 evaluations
go to the executor at once.

Which parameters (:func:`eligible_parameters`): every non-zero number that describes the
vehicle's physics — masses, roll and yaw inertias, wheel loads, the stiffness and damping of
every spring (each direction), rotational spring and coupling; and what every nonlinear
element type declares (:mod:`railstab.vehicle.elements`: ``parameter_fields`` of its entries,
``global_parameters`` elsewhere): the stops (free play, stiffness, the force table scaled as a
whole), the dampers (series stiffness, damping, blow-off force, friction force, force tables
scaled as a whole), and of the contact: friction, Young's modulus, Poisson's ratio, rolling
radius; for conical wheels also conicity, contact half-distance, rail-head radius, flange
clearance and stiffness; for real profiles the rail inclination. Left out:

- positions (``x``, ``z``, ``at``): a relative change of a coordinate depends on where its
  origin is, and moving one attachment point alone breaks the geometry that ties it to
  others (an axle and its axleboxes). Sweep them explicitly (``railstab sweep``) instead;
- the gauge and the flange-back spacing of real profiles: positions as well (their relevant
  difference, the free play, is millimetres on 1.4 m);
- numerical settings (contact-table width and step, linearisation settings, the derivative
  step) and the constant of gravity;
- zeros (a relative change of 0 is none) and strings, flags.

Identical items are one design parameter: the springs ``primary_ws1`` ... ``primary_ws4`` of
the coach, whose values are equal, become the key ``springs.primary_ws*.stiffness.x`` (all
four changed together), which is what a designer changes; ``group=False`` lists each item.

References
----------
Saltelli, A. et al. (2008). *Global sensitivity analysis: the primer*, Wiley, ch. 1 (local,
one-at-a-time, normalised derivatives).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..numerics.executors import describe, run_tasks, study_executor
from ..records import write_csv, write_json
from ..vehicle.elements import element_types, section_names, section_types
from ..vehicle.schema import validate
from ..vehicle.spec import VEHICLE
from .journal import Journal, NullJournal, fingerprint, journal_path
from .keys import apply, base_parameters, is_number, resolve
from .points import PRELOAD, Method, PointTask, evaluate_point
from .sweep import check_output, make_method

if TYPE_CHECKING:
    from matplotlib.figure import Figure

Progress = Callable[[int, int], None]

_COMPONENT = "xyz"
#: the sections of the linear suspension and of the bodies (the element sections follow)
_LINEAR_SECTIONS = ("bodies", "wheelsets", "springs", "rotational_springs", "couplings")


@dataclass(frozen=True)
class Parameter:
    """One parameter of a sensitivity study.

    ``kind``: ``value`` (the number at each path times the factor), ``free_play`` (a stop's
    clearance, its force-displacement table shifted with it) or ``scale`` (a stop's force
    table scaled as a whole; ``nominal`` is then 1).
    """

    key: str
    paths: tuple[str, ...]
    nominal: float
    group: str
    kind: str = "value"

    def overrides(self, params: dict[str, Any], factor: float) -> list[str]:
        out: list[str] = []
        for path in self.paths:
            if self.kind == "value":
                out.append(f"{path}={self.nominal * factor!r}")
            elif self.kind == "free_play":
                stop = _node(params, path.rsplit(".", 1)[0])
                delta = self.nominal * (factor - 1.0)
                out.append(f"{path}={self.nominal * factor!r}")
                if stop.get("displacement"):
                    shifted = [float(u) + delta for u in stop["displacement"]]
                    out.append(f"{path.rsplit('.', 1)[0]}.displacement={shifted!r}")
            else:  # scale a list
                values = [float(v) * factor for v in _node(params, path)]
                out.append(f"{path}={values!r}")
        return out


def _node(params: dict[str, Any], path: str) -> Any:
    node: Any = params
    for part in path.split("."):
        if isinstance(node, dict):
            node = node[part]
        else:
            node = next((i for i in node if isinstance(i, dict) and i.get("name") == part),
                        None) if not part.isdigit() else node[int(part)]
    return node


def _item_fields(section: str, item: dict[str, Any]) -> list[tuple[str, float, str, str]]:
    """(field suffix, nominal, group, kind) of one list item."""
    out: list[tuple[str, float, str, str]] = []

    def num(name: str, group: str, kind: str = "value") -> None:
        v = item.get(name)
        if is_number(v) and v != 0.0:
            out.append((name, float(v), group, kind))

    if section == "bodies":
        num("mass", "mass")
        if "phi" in item["dofs"]:
            num("roll_inertia", "inertia")
        if "psi" in item["dofs"]:
            num("yaw_inertia", "inertia")
    elif section == "wheelsets":
        num("mass", "mass")
        num("yaw_inertia", "inertia")
        num("wheel_load", "load")
    elif section == "springs":
        for what, group in (("stiffness", "stiffness"), ("damping", "damping")):
            for i, v in enumerate(item[what]):
                if v:
                    out.append((f"{what}.{_COMPONENT[i]}", float(v), group, "value"))
    elif section == "rotational_springs":
        num("stiffness", "stiffness")
        num("damping", "damping")
    elif section == "couplings":
        num("shear_stiffness", "stiffness")
        num("bending_stiffness", "stiffness")
    else:  # a nonlinear element: what its type declares
        for cls in section_types(section):
            if item.get("kind") == cls.kind:
                out += [tuple(f) for f in cls.parameter_fields(item)]
    return out


def eligible_parameters(params: dict[str, Any], group: bool = True) -> list[Parameter]:
    """The parameters of a sensitivity study (see the module docstring), in model order."""
    found: list[Parameter] = []
    for section in (*_LINEAR_SECTIONS, *section_names()):
        families: dict[str, list[dict[str, Any]]] = {}
        for item in params[section]:
            families.setdefault(re.sub(r"\d+", "*", item["name"]), []).append(item)
        for family, members in families.items():
            fields = [_item_fields(section, m) for m in members]
            if group and len(members) > 1 and all(f == fields[0] for f in fields) and all(
                    _matches(params, f"{section}.{family}.{sfx}", members, section, sfx, kind)
                    for sfx, _, _, kind in fields[0]):
                for sfx, nominal, grp, kind in fields[0]:
                    paths = tuple(f"{section}.{m['name']}.{_concrete(sfx)}" for m in members)
                    found.append(Parameter(f"{section}.{family}.{sfx}", paths, nominal, grp,
                                           kind))
                continue
            for m, f in zip(members, fields, strict=True):
                for sfx, nominal, grp, kind in f:
                    found.append(Parameter(f"{section}.{m['name']}.{sfx}",
                                           (f"{section}.{m['name']}.{_concrete(sfx)}",),
                                           nominal, grp, kind))
    for cls in element_types():
        for path, nominal, grp in cls.global_parameters(params):
            found.append(Parameter(path, (path,), nominal, grp))
    return found


def _concrete(suffix: str) -> str:
    head, _, comp = suffix.rpartition(".")
    return f"{head}.{_COMPONENT.index(comp)}" if head and comp in _COMPONENT else suffix


def _matches(params, pattern, members, section, suffix, kind) -> bool:
    if kind == "scale":  # a list: the pattern names the lists themselves
        return True
    try:
        got = set(resolve(params, pattern))
    except ValueError:
        return False
    return got == {f"{section}.{m['name']}.{_concrete(suffix)}" for m in members}


def parameters_for(params: dict[str, Any], keys: list[str]) -> list[Parameter]:
    """Parameters for user-given keys (patterns allowed); their nominal values must agree."""
    out = []
    for key in keys:
        paths = resolve(params, key)
        values = {float(_node(params, p)) for p in paths}
        if len(values) > 1:
            raise ValueError(f"--param {key}: matches parameters of different values "
                             f"({', '.join(f'{v:g}' for v in sorted(values))}): a relative "
                             "change needs one nominal value")
        nominal = values.pop()
        if nominal == 0.0:
            raise ValueError(f"--param {key}: nominal value 0 has no relative change")
        out.append(Parameter(key, tuple(paths), nominal, "given"))
    return out


@dataclass(frozen=True)
class SensitivityResult:
    """Relative sensitivities of the critical speed, ranked by magnitude."""

    model: str
    method: Method
    step: float
    nominal: dict[str, Any]
    entries: tuple[dict[str, Any], ...] = field(repr=False)
    fingerprint: str = ""
    computed: int = 0
    reused: int = 0
    executor: str = ""

    @property
    def nominal_speed_ms(self) -> float | None:
        return self.nominal.get("critical_speed_ms")

    def ranked(self) -> list[dict[str, Any]]:
        """Entries by decreasing |S| (those without an S last)."""
        return sorted(self.entries, key=lambda e: (e["sensitivity"] is None,
                                                    -abs(e["sensitivity"] or 0.0)))

    def rows(self) -> list[dict[str, Any]]:
        return [{"rank": i + 1, **e} for i, e in enumerate(self.ranked())]

    def to_dict(self) -> dict[str, Any]:
        return {"study": "sensitivity", "model": self.model, "method": self.method.to_dict(),
                "relative_step": self.step, "nominal": self.nominal,
                "fingerprint": self.fingerprint, "computed": self.computed,
                "reused": self.reused, "executor": self.executor, "rows": self.rows()}

    def to_csv(self, path: Path) -> Path:
        """Write :meth:`rows` as CSV (units in the column names)."""
        return write_csv(path, self.rows())

    def plot(self, top: int = 15, title: str = "") -> Figure:
        """Ranked bars of the relative sensitivities (∂V/V)/(∂p/p) [-] of the ``top``
        parameters (:func:`railstab.plots.studies.plot_sensitivity`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.studies import plot_sensitivity

        return plot_sensitivity(self, top=top, title=title)


def _entry(par: Parameter, h: float, v0: float | None, plus: dict[str, Any],
           minus: dict[str, Any]) -> dict[str, Any]:
    vp, vm = plus.get("critical_speed_ms"), minus.get("critical_speed_ms")
    e = {"key": par.key, "group": par.group, "kind": par.kind, "nominal": par.nominal,
         "n_parameters": len(par.paths), "v_plus_ms": vp, "v_minus_ms": vm,
         "sensitivity": None, "s_plus": None, "s_minus": None}
    bad = [r for r in (plus, minus) if r.get("status") != "found"]
    if v0 is None:
        e["status"], e["message"] = "error", "no nominal critical speed"
        return e
    if vp is not None and vm is not None:
        e["sensitivity"] = (vp - vm) / (2.0 * h * v0)
    if vp is not None:
        e["s_plus"] = (vp - v0) / (h * v0)
    if vm is not None:
        e["s_minus"] = (v0 - vm) / (h * v0)
    e["status"] = "found" if not bad else bad[0]["status"]
    e["message"] = "; ".join(f"{'+' if r is plus else '-'}{h:g}: {r['message']}" for r in bad)
    return e


def sensitivity(model: Any, method: str | Method = "quasilinear", amplitude: float | None = None,
                *, keys: list[str] | None = None, group: bool = True, step: float = 0.05,
                overrides: Any = (), executor: Any = None, workers: int | None = None,
                output: Path | str | None = None, resume: bool = False,
                progress: Progress | None = None, **method_options: Any) -> SensitivityResult:
    """Relative sensitivities (∂V/V)/(∂p/p) of the critical speed by central differences.

    Parameters
    ----------
    model : str, Path, dict or VehicleModel
        The vehicle.
    method : str or Method
        ``quasilinear`` (default), ``linear``, ``fold`` or ``nonlinear``.
    amplitude : float, optional
        Amplitude [m] of the quasilinear method (default as :func:`~railstab.studies.sweep`).
    keys : list of str, optional
        Parameters to perturb (keys as ``--set``, patterns allowed); default: all
        :func:`eligible_parameters`.
    group : bool
        Treat identical items (``primary_ws1`` ... ``primary_ws4``) as one parameter.
    step : float
        Relative step h (0 < h < 0.5).
    overrides, executor, workers, output, resume, progress
        As :func:`~railstab.studies.sweep.sweep`.
    method_options
        Further method settings; ``speed_tol`` defaults to 1e-6 here (the finite
        difference needs V to better than h).
    """
    if not 0.0 < float(step) < 0.5:
        raise ValueError(f"--step: the relative step must lie in (0, 0.5), got {step!r}")
    check_output(None if output is None else Path(output), resume)
    h = float(step)
    base = base_parameters(model, overrides)
    method_options.setdefault("speed_tol", 1e-6)
    meth = make_method(base, method, amplitude, **method_options)
    pars = parameters_for(base, keys) if keys else eligible_parameters(base, group)
    if not pars:
        raise ValueError("sensitivity: the model has no eligible parameter")

    for par in pars:
        for factor in (1.0 + h, 1.0 - h):
            try:
                validate(apply(base, par.overrides(base, factor)), VEHICLE)
            except ValueError as exc:
                raise ValueError(f"sensitivity {par.key} x {factor:g}: {exc}") from None
    study = {"model": base, "method": meth.to_dict(), "step": h,
             "parameters": [[p.key, list(p.paths), p.nominal, p.kind] for p in pars]}
    fp = fingerprint({"kind": "sensitivity", **study})
    tasks = [PointTask(0, base, (), meth, fp)]
    for j, par in enumerate(pars):
        tasks.append(PointTask(2 * j + 1, base, tuple(par.overrides(base, 1.0 + h)), meth, fp))
        tasks.append(PointTask(2 * j + 2, base, tuple(par.overrides(base, 1.0 - h)), meth, fp))
    with study_executor(executor, workers, preload=PRELOAD, points=len(tasks)) as ex:
        where = describe(ex)
        journal = Journal(journal_path(Path(output)), "sensitivity", study, fp, resume) \
            if output is not None else NullJournal()
        with journal:
            done = {int(r["index"]): r for r in journal.rows}
            reused = len(done)
            todo = [t for t in tasks if t.index not in done]
            if progress is not None:
                progress(len(done), len(tasks))

            def on_result(task: PointTask, row: dict[str, Any]) -> None:
                journal.append(row)
                done[task.index] = row
                if progress is not None:
                    progress(len(done), len(tasks))

            run_tasks(ex, evaluate_point, todo, on_result)
    nominal = done[0]
    v0 = nominal.get("critical_speed_ms") if nominal.get("status") in ("found",
                                                                        "not_converged") else None
    entries = tuple(_entry(par, h, v0, done[2 * j + 1], done[2 * j + 2])
                    for j, par in enumerate(pars))
    result = SensitivityResult(str(base["name"]), meth, h, nominal, entries, fp, len(todo),
                               reused, where)
    if output is not None:
        out = Path(output)
        if out.suffix == ".csv":
            result.to_csv(out)
        elif out.suffix == ".json":
            write_json(out, result.to_dict())
    return result

