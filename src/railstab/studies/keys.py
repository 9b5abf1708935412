"""Parameter keys of a study: patterns over the vehicle parameters, ranges and constraints.

A study parameter is a *key* of ``--set`` (:mod:`railstab.vehicle.keys`, the one resolution
of keys): a dotted path (``contact.friction``, ``springs.primary_ws1.stiffness.0``) whose
vector components may be named ``x``, ``y``, ``z`` and whose parts may be shell-style patterns
standing for every match, all set to the same value (``springs.primary_*.stiffness.x`` is Kx of
every primary spring: the design parameter "primary Kx" of a bogie, not one spring out of four).

Every key must match at least one number of the model (an unknown key, or one that names a
string, a flag or a whole list, is a ``ValueError`` before any work starts). Values are SI.

Ranges: ``KEY=START:STOP:N`` (N values from START to STOP inclusive, linear; append ``:log``
for geometric spacing) for a sweep, ``KEY=LO:HI`` for the bounds of an optimisation.
Constraints: ``[c*]KEY [+ [c*]KEY ...] <= VALUE`` (or ``>=``), linear in the parameters.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import limits
from ..vehicle.keys import children, is_number, match
from ..vehicle.load import read_parameters
from ..vehicle.model import build_model
from ..vehicle.schema import apply_override, validate
from ..vehicle.spec import VEHICLE


def resolve(params: dict[str, Any], key: str) -> list[str]:
    """The concrete dotted paths (``--set`` keys) that ``key`` stands for, in model order
    (:func:`railstab.vehicle.keys.match`), each of which must be a number.

    Raises ``ValueError`` naming the key when nothing matches or a match is not a number.
    """
    label = f"parameter key {key!r}"
    nodes = match(params, key, label)
    bad = [(p, v) for p, v in nodes if not is_number(v)]
    if bad:
        path, value = bad[0]
        what = "a list (name one component, e.g. .0 or .x)" if isinstance(value, list) \
            else (f"not set (None): give it a value first, e.g. --set {path}=..." if value is None
                  else f"not a number ({value!r})")
        raise ValueError(f"{label}: {path} is {what}")
    return [p for p, _ in nodes]


def get_value(params: dict[str, Any], path: str) -> float:
    """The number at a concrete dotted path (as returned by :func:`resolve`)."""
    node: Any = params
    for part in path.split("."):
        node = dict(children(node))[part]
    return float(node)


def assignments(paths: list[str], value: float) -> list[str]:
    """``--set`` overrides that give every path ``value`` (exact float repr)."""
    return [f"{p}={float(value)!r}" for p in paths]


def apply(params: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """``params`` with ``overrides`` applied (no validation)."""
    out = params
    for assignment in overrides:
        out = apply_override(out, assignment)
    return out


# ------------------------------------------------------------------------------ ranges


@dataclass(frozen=True)
class Axis:
    """One swept parameter: its key, the concrete paths it sets, its values [SI]."""

    key: str
    paths: tuple[str, ...]
    values: np.ndarray

    def overrides(self, value: float) -> list[str]:
        return assignments(list(self.paths), value)


def _number(what: str, text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"{what}: cannot read {text!r} as a number") from None
    if not math.isfinite(x):
        raise ValueError(f"{what}: must be finite, got {text!r}")
    return x


def split_assignment(option: str, text: str) -> tuple[str, str]:
    if not isinstance(text, str) or "=" not in text:
        raise ValueError(f"{option}: expected KEY=RANGE, got {text!r}")
    key, rng = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ValueError(f"{option}: empty key in {text!r}")
    return key, rng.strip()


def parse_grid(text: str) -> tuple[str, np.ndarray]:
    """``KEY=START:STOP:N[:log]`` -> (key, values [SI]); a reversed or empty range is an error."""
    key, rng = split_assignment("--param", text)
    parts = [p.strip() for p in rng.split(":")]
    spacing = "lin"
    if len(parts) == 4 and parts[3] in ("lin", "log"):
        spacing = parts.pop()
    if len(parts) != 3:
        raise ValueError(f"--param {key}: expected START:STOP:N[:log], got {rng!r}")
    start = _number(f"--param {key}: START", parts[0])
    stop = _number(f"--param {key}: STOP", parts[1])
    try:
        n = int(parts[2])
    except ValueError:
        raise ValueError(f"--param {key}: N must be an integer, got {parts[2]!r}") from None
    return key, grid_values(key, start, stop, n, spacing)


def grid_values(key: str, start: float, stop: float, n: int, spacing: str = "lin"
                ) -> np.ndarray:
    """N values from START to STOP inclusive; checks the range (empty, reversed, degenerate)."""
    if n < 1:
        raise ValueError(f"--param {key}: the range is empty (N = {n}); N must be >= 1")
    limits.check_count(f"--param {key}", n, limits.MAX_STUDY_POINTS, "values",
                       " of one study")
    if n == 1:
        if start != stop:
            raise ValueError(f"--param {key}: N = 1 needs START = STOP, got {start:g}:{stop:g}")
        return np.array([start])
    if stop < start:
        raise ValueError(f"--param {key}: reversed range {start:g}:{stop:g} (START must be "
                         "below STOP)")
    if stop == start:
        raise ValueError(f"--param {key}: empty range {start:g}:{stop:g} with N = {n}")
    if spacing == "log":
        if start <= 0.0:
            raise ValueError(f"--param {key}: a log range needs START > 0, got {start:g}")
        return np.geomspace(start, stop, n)
    return np.linspace(start, stop, n)


def parse_bounds(text: str) -> tuple[str, float, float]:
    """``KEY=LO:HI`` -> (key, lo, hi) with lo < hi."""
    key, rng = split_assignment("--param", text)
    parts = [p.strip() for p in rng.split(":")]
    if len(parts) != 2:
        raise ValueError(f"--param {key}: expected LO:HI, got {rng!r}")
    lo = _number(f"--param {key}: LO", parts[0])
    hi = _number(f"--param {key}: HI", parts[1])
    check_bounds(key, lo, hi)
    return key, lo, hi


def check_bounds(key: str, lo: float, hi: float) -> None:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"--param {key}: bounds must be finite, got {lo!r}:{hi!r}")
    if hi < lo:
        raise ValueError(f"--param {key}: reversed bounds {lo:g}:{hi:g} (LO must be below HI)")
    if hi == lo:
        raise ValueError(f"--param {key}: empty bounds {lo:g}:{hi:g}")


# ------------------------------------------------------------------------- constraints


@dataclass(frozen=True)
class Constraint:
    """``sum(coef * key) <= bound`` (``>=`` is stored negated); the text as written."""

    text: str
    terms: tuple[tuple[float, str], ...]
    bound: float
    sense: str  # "<=" or ">="

    def to_dict(self) -> dict[str, Any]:
        return {"text": self.text, "terms": [list(t) for t in self.terms],
                "bound": self.bound, "sense": self.sense}


_TERM = re.compile(r"^\s*(?:([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*\*\s*)?"
                   r"([A-Za-z_][\w.*?\[\]-]*)\s*$")


def parse_constraint(text: str) -> Constraint:
    """``"2*springs.a.stiffness.x + springs.b.stiffness.x <= 1e7"`` -> :class:`Constraint`."""
    if not isinstance(text, str):
        raise ValueError(f"--constraint: expected text, got {text!r}")
    for sense in ("<=", ">="):
        if sense in text:
            lhs, rhs = text.split(sense, 1)
            break
    else:
        raise ValueError(f"--constraint: expected EXPR <= VALUE or EXPR >= VALUE, got {text!r}")
    bound = _number(f"--constraint {text!r}: right-hand side", rhs.strip())
    terms = []
    expr = lhs.strip()
    if not expr:
        raise ValueError(f"--constraint {text!r}: empty left-hand side")
    # split on + / - that start a term (not the sign of an exponent)
    pieces = re.split(r"(?<![eE*])\s*(?=[+-]\s*(?:\d|\.|[A-Za-z_]))", expr)
    for piece in pieces:
        piece = piece.strip()
        if not piece:
            continue
        sign = 1.0
        if piece[0] in "+-":
            sign = -1.0 if piece[0] == "-" else 1.0
            piece = piece[1:].strip()
        m = _TERM.match(piece)
        if not m:
            raise ValueError(f"--constraint {text!r}: cannot read the term {piece!r} "
                             "(write [number*]KEY)")
        coef = sign * (float(m.group(1)) if m.group(1) else 1.0)
        terms.append((coef, m.group(2)))
    return Constraint(text.strip(), tuple(terms), bound, sense)


# ------------------------------------------------------------------------------ models


def base_parameters(model: Any, overrides: Any = ()) -> dict[str, Any]:
    """Validated parameters of ``model`` (built-in name, YAML path, dict or a loaded
    ``VehicleModel``) with ``overrides`` applied; the model is built once here, so that an
    inconsistent model fails before any work starts (and a real profile's contact table is
    built, and cached, in the calling process)."""
    if hasattr(model, "params") and hasattr(model, "dof_names"):
        model = model.params
    params = read_parameters(model, overrides)
    build_model(params)
    return params


def check_values(params: dict[str, Any], key: str, paths: list[str], values: Any,
                 option: str = "--param") -> None:
    """Every value must give a valid model (schema checks: > 0, >= 0 ...), before any work."""
    for v in np.atleast_1d(values):
        try:
            validate(apply(params, assignments(paths, float(v))), VEHICLE)
        except ValueError as exc:
            raise ValueError(f"{option} {key} = {float(v):g}: {exc}") from None
