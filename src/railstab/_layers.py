"""The layering of railstab: the one source of the layer order.

Read by ``tests/test_architecture.py``, which checks every import of the package (at module
level and inside functions) against it, and by ``tools/architecture_doc.py``, which writes the
layer table of ``docs/architecture.md`` from it (the test fails when the page differs).

Rules. A module may import from its own top-level package and from any package of a lower
layer; packages of the same layer are siblings and do not import each other. Inside
``analysis`` the same holds for its parts (:data:`ANALYSIS`): a part imports its own modules
and the parts below it. The root ``railstab/__init__.py`` and ``railstab/__main__.py`` are a
facade above every layer; from below, only ``__version__`` may be taken from the root.
"""

from __future__ import annotations

from typing import NamedTuple


class Layer(NamedTuple):
    """One layer: its packages or modules (siblings) and what they hold."""

    names: tuple[str, ...]
    role: str


#: the top-level packages and modules of ``railstab``, top layer first
LAYERS: tuple[Layer, ...] = (
    Layer(("cli",), "the command line: parse, call, print"),
    Layer(("report",), "the HTML report"),
    Layer(("plots",), "figures from computed results"),
    Layer(("io",), "quantities with units (km/h, mm) on the command line"),
    Layer(("studies",), "sweeps, sensitivities, optimisation, stability charts over the methods"),
    Layer(("validation",),
          "the independent NumPy oracle of the right-hand side, element loops, a single "
          "paper's reproduction on the methods"),
    Layer(("analysis",), "the three methods (the order of its parts: below)"),
    Layer(("vehicle",), "vehicle files, the model, the element protocol, the compiled RHS"),
    Layer(("geometry", "track"),
          "profiles, contact search, contact tables, conicity, wear; curves and track "
          "irregularities"),
    Layer(("contact",), "Hertz, Kalker, creep-force laws"),
    Layer(("numerics",), "integrators, root finding, executors: no physics"),
    Layer(("units", "_checks", "_layers", "records", "limits"),
          "unit tables, argument checks, this layering, JSON text, CSV and atomic output "
          "files, the size limits of the work accepted"),
)

#: the parts of ``railstab.analysis``, top first: a method may use the methods below it
ANALYSIS: tuple[Layer, ...] = (
    Layer(("compare",), "the three methods side by side"),
    Layer(("quasilinear",), "the first-harmonic method (its fold refined by short runs)"),
    Layer(("nonlinear",), "time integration, searches, bifurcation diagram, EN 14363"),
    Layer(("linear",), "eigenvalues vs speed, the Hopf point, the same in a curve"),
    Layer(("curving",), "the quasi-static curving equilibrium"),
    Layer(("criterion", "results"),
          "the one hunting criterion and response classification; the one result type"),
    Layer(("status",), "the outcomes a result can have (found, stable in range, ...)"),
)

#: the facade modules above every layer (``railstab``, ``railstab.__main__``)
FACADE = ("railstab", "railstab.__main__")
#: the only name a layer may take from the root package
ROOT_EXPORTS = ("__version__",)

#: the only modules that import railstab's own modules inside functions, and the cost it
#: avoids; everywhere else they are imported at module level (an import inside a function
#: hides a dependency from the reader: the package's former import cycles were hidden so)
DEFERRED: dict[str, str] = {
    "railstab": "`import railstab` does not load the vehicle schema and the numba kernels "
                "until `railstab.load` is called",
    "railstab.cli": "each command imports its method, study and figures when it runs, so that "
                    "`railstab --help`, a bad option and the light commands (hertz, creep) "
                    "start without the methods, Dask and matplotlib (1.2 s of CPU against "
                    "1.9-2.5 s with them)",
}

#: the one sanctioned edge up the layers: a method of this name in a result class may import
#: its figure from this layer inside its body, so that matplotlib is loaded only when a figure
#: is asked for (``result.plot()``; :mod:`railstab.plots` imports nothing from above it)
PLOT_METHOD = ("plot", "plots")

TOP_RANK = {name: rank for rank, layer in enumerate(LAYERS) for name in layer.names}
ANALYSIS_RANK = {name: rank for rank, layer in enumerate(ANALYSIS) for name in layer.names}


def part_of(module: str) -> tuple[str | None, str | None]:
    """``(top-level package, analysis part)`` of a dotted ``railstab...`` name (None where the
    name has none: the root facade; a module outside ``analysis``, or ``analysis`` itself)."""
    parts = module.split(".")
    if module in FACADE or len(parts) < 2:
        return None, None
    sub = parts[2] if parts[1] == "analysis" and len(parts) > 2 else None
    return parts[1], sub


def violation(importer: str, imported: str, name: str | None = None) -> str | None:
    """Why ``importer`` may not import ``imported`` (``name`` from it: the imported name when
    it is not a module), or None when the import follows the layering."""
    own, own_sub = part_of(importer)
    if own is None and importer in FACADE:
        return None
    other, other_sub = part_of(imported)
    if other is None:
        if name in ROOT_EXPORTS:
            return None
        return "imports the root package" if name is None else \
            f"imports {name!r} from the root package"
    if own not in TOP_RANK or other not in TOP_RANK:
        return f"{imported} or {importer} is in no declared layer"
    if own != other:
        if TOP_RANK[other] > TOP_RANK[own]:
            return None
        kind = "a sibling" if TOP_RANK[other] == TOP_RANK[own] else "a higher layer"
        return f"imports {imported} ({kind}: {other} vs {own})"
    if own != "analysis" or own_sub is None or own_sub == other_sub:
        return None
    if other_sub is None:
        return f"imports the analysis package {imported} from its part {own_sub}"
    if own_sub not in ANALYSIS_RANK or other_sub not in ANALYSIS_RANK:
        return f"analysis.{other_sub} or analysis.{own_sub} is in no declared part of analysis"
    if ANALYSIS_RANK[other_sub] > ANALYSIS_RANK[own_sub]:
        return None
    kind = "a sibling" if ANALYSIS_RANK[other_sub] == ANALYSIS_RANK[own_sub] else "a higher part"
    return f"imports {imported} ({kind} of analysis: {other_sub} vs {own_sub})"


def _table(title: str, prefix: str, layers: tuple[Layer, ...]) -> list[str]:
    rows = [f"| {title} | what |", "|---|---|"]
    for layer in layers:
        names = ", ".join(f"`{prefix}{n}`" for n in layer.names)
        rows.append(f"| {names} | {layer.role} |")
    return rows


def markdown() -> str:
    """The layer tables of ``docs/architecture.md`` (between its ``layers`` markers)."""
    lines = ["Top layer first. A module imports from its own package and from the layers below "
             "it; packages on one row are siblings and do not import each other.", ""]
    lines += _table("layer", "", LAYERS)
    lines += ["", "Inside `analysis`, top first: a part imports its own modules and the parts "
              "below it.", ""]
    lines += _table("part of `analysis`", "analysis.", ANALYSIS)
    lines += ["", "The root `railstab/__init__.py` and `railstab/__main__.py` are a facade above "
              "every layer; from below, only `__version__` may be taken from the root.", "",
              "Every import is at module level, except in these modules (and why):", ""]
    lines += [f"- `{module}`: {why};" if i < len(DEFERRED) - 1 else f"- `{module}`: {why}."
              for i, (module, why) in enumerate(DEFERRED.items())]
    method, layer = PLOT_METHOD
    lines += ["", f"One edge goes up, and only inside a function: a result class's `{method}()` "
              f"method imports its figure from `railstab.{layer}` in its body, so that "
              "matplotlib is loaded only when a figure is asked for."]
    return "\n".join(lines) + "\n"
