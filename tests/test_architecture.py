"""The package's architecture: imports point down the layers, no module takes another's private
names.

Layers of ``src/railstab``, top to bottom. A module may import from its own package and from any
package below it; packages on the same line are siblings and do not import each other::

    cli                      the command line: parse, call, print
    report                   the HTML report
    plots                    figures from computed results
    io                       quantities with units on the command line
    studies                  sweeps, sensitivities, optimisation over model parameters
    analysis, validation     the three methods; the independent NumPy oracle
    vehicle                  bodies, suspension elements, wheelsets -> the model; vehicle files
    geometry, track          profiles, contact search, contact tables, conicity; track
                             irregularities (spectra, realisations, measured records)
    contact                  Hertz, Kalker, creep-force laws
    numerics                 integrators, root finding, executors: no physics
    units, _checks, records, limits
                             unit tables, argument checks, JSON text, CSV and atomic output
                             files, the size limits of the work accepted

``io`` sits above ``studies`` because only the CLI parses units; vehicle files are read in the
vehicle layer (``railstab.vehicle.load``), since the methods and the studies take any model
argument, a file path included. The root ``railstab/__init__.py`` is a facade above every layer
(and so is ``railstab/__main__.py``, ``python -m railstab``); from below, only ``__version__``
may be taken from it.

One sanctioned edge up: the ``plot()`` method of a result imports its drawing function from
``plots`` inside its body (compute -> result -> plot, as python-control's results do; lazily,
so that importing railstab does not import matplotlib). Nothing else may import ``plots``
from below, and not at module level.

Private names: a name with a leading underscore is used only in the module that defines it.
No module of ``src``, ``tests`` or ``bench`` imports one from another module or reaches one as
``module._name``. The private module ``_checks`` is the bottom layer itself and is imported as a
module.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SRC = REPO / "src"
PACKAGE = SRC / "railstab"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("cli",),
    ("report",),
    ("plots",),
    ("io",),
    ("studies",),
    ("analysis", "validation"),
    ("vehicle",),
    ("geometry", "track"),
    ("contact",),
    ("numerics",),
    ("units", "_checks", "records", "limits"),
)
RANK = {name: rank for rank, group in enumerate(LAYERS) for name in group}
#: private modules that are imported as modules (the bottom layer)
PRIVATE_MODULES = {"railstab._checks"}


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def is_module(name: str) -> bool:
    """Whether the dotted ``railstab...`` name is a module or package of the source tree."""
    rel = Path(*name.split("."))
    return (SRC / rel).with_suffix(".py").is_file() or (SRC / rel / "__init__.py").is_file()


def resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute module of a ``from ... import`` in ``module``."""
    if not node.level:
        return node.module or ""
    parts = module.split(".")
    base = parts if is_package else parts[:-1]
    if node.level > 1:
        base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(source: str, module: str, is_package: bool):
    """Yield ``(line, target module, imported name or None)`` of every railstab import."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "railstab":
                    yield node.lineno, alias.name, None
        elif isinstance(node, ast.ImportFrom):
            target = resolve(module, is_package, node)
            if target.split(".")[0] != "railstab":
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if is_module(sub):
                    yield node.lineno, sub, None
                else:
                    yield node.lineno, target, alias.name


def layer_of(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] != "__main__" else None


def plot_method_lines(source: str) -> set[int]:
    """Lines of the imports inside the body of a method ``plot`` (the sanctioned edge up to
    ``plots``: a result's figure, imported lazily)."""
    lines: set[int] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "plot":
                    lines |= {n.lineno for n in ast.walk(item)
                              if isinstance(n, (ast.Import, ast.ImportFrom))}
    return lines


def layer_violations(source: str, module: str, is_package: bool) -> list[str]:
    """Imports of ``module`` that point up the layers or sideways to a sibling package."""
    own = layer_of(module)
    if own is None:  # the root facade
        return []
    out = []
    lazy_plots = plot_method_lines(source)
    for line, target, name in imports(source, module, is_package):
        other = layer_of(target)
        if other == "plots" and line in lazy_plots:
            continue
        if other is None:
            if name != "__version__":
                what = "the root package" if name is None else f"{name!r} from the root package"
                out.append(f"{module}:{line} imports {what}")
            continue
        if other == own:
            continue
        if other not in RANK or own not in RANK:
            out.append(f"{module}:{line}: {target} or {module} is in no declared layer")
        elif RANK[other] <= RANK[own]:
            kind = "a sibling" if RANK[other] == RANK[own] else "a higher layer"
            out.append(f"{module}:{line} imports {target} ({kind}: {other} vs {own})")
    return out


def private_violations(source: str, module: str, is_package: bool) -> list[str]:
    """Private names of another module imported, or reached as ``module._name``."""
    out = []
    for line, target, name in imports(source, module, is_package):
        if name is None:
            last = target.rsplit(".", 1)[-1]
            if last.startswith("_") and not last.startswith("__") \
                    and target not in PRIVATE_MODULES:
                out.append(f"{module}:{line} imports the private module {target}")
        elif name.startswith("_") and not name.startswith("__") and target != module:
            out.append(f"{module}:{line} imports the private name {name} from {target}")
    tree = ast.parse(source)
    bound: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "railstab":
                    bound.add(alias.asname or alias.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            target = resolve(module, is_package, node)
            for alias in node.names:
                if target.split(".")[0] == "railstab" and is_module(f"{target}.{alias.name}"):
                    bound.add(alias.asname or alias.name)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                and not node.attr.startswith("__"):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            if isinstance(base, ast.Name) and base.id in bound:
                out.append(f"{module}:{node.lineno} uses the private name {node.attr} of "
                           f"{ast.unparse(node.value)}")
    return out


def sources(root: Path, base: Path):
    for path in sorted(root.rglob("*.py")):
        yield path, module_name(path, base), path.name == "__init__.py"


def test_imports_point_down_the_layers():
    found = []
    count = 0
    for path, module, is_package in sources(PACKAGE, SRC):
        text = path.read_text()
        count += sum(1 for _ in imports(text, module, is_package))
        found += layer_violations(text, module, is_package)
    assert count > 300  # the scan sees the package's imports
    assert not found, "imports against the layering:\n" + "\n".join(found)


def test_every_package_is_in_a_layer():
    packages = {p.stem for p in PACKAGE.iterdir()
                if (p.is_dir() and (p / "__init__.py").is_file())
                or (p.suffix == ".py" and p.name not in ("__init__.py", "__main__.py"))}
    assert packages == set(RANK)


@pytest.mark.parametrize("root", ["src", "tests", "bench"])
def test_no_private_names_across_modules(root):
    found = []
    for path, module, is_package in sources(REPO / root, SRC if root == "src" else REPO):
        found += private_violations(path.read_text(), module, is_package)
    assert not found, "private names used across modules:\n" + "\n".join(found)


# the checker itself, on made-up modules: each must be caught
@pytest.mark.parametrize(("source", "module", "expected"), [
    ("from ..io.units import LENGTH_UNITS\n", "railstab.geometry.profile_io", "higher layer"),
    ("from ...vehicle.load import load\n", "railstab.analysis.nonlinear.runs", None),
    ("from railstab.cli import run\n", "railstab.studies.sweep", "higher layer"),
    ("from ..validation.reference_rhs import stop_law\n", "railstab.analysis.compare",
     "sibling"),
    ("def f():\n    from ..analysis.linear import eigen\n", "railstab.vehicle.model",
     "higher layer"),
    ("from .. import __version__\n", "railstab.report.build", None),
    ("from .. import load\n", "railstab.studies.keys", "root package"),
    ("import railstab\n", "railstab.cli.demo", "root package"),
    # a result's plot() may import its figure from plots (lazily), nothing else may
    ("class R:\n    def plot(self):\n        from ...plots.linear import plot_eigen_sweep\n",
     "railstab.analysis.linear.critical", None),
    ("from ...plots.linear import plot_eigen_sweep\n", "railstab.analysis.linear.critical",
     "higher layer"),
    ("class R:\n    def draw(self):\n        from ...plots.linear import plot_eigen_sweep\n",
     "railstab.analysis.linear.critical", "higher layer"),
    ("class R:\n    def plot(self):\n        from ...cli import run\n",
     "railstab.analysis.linear.critical", "higher layer"),
])
def test_layer_checker_catches(source, module, expected):
    found = layer_violations(source, module, False)
    if expected is None:
        assert found == []
    else:
        assert len(found) == 1 and expected in found[0]


@pytest.mark.parametrize(("source", "expected"), [
    ("from .modes import _helper\n", "private name _helper"),
    ("from railstab.analysis.linear.modes import first_order_matrix\n", None),
    ("from railstab.analysis.linear import modes\nmodes._helper(1)\n", "private name _helper"),
    ("import railstab.analysis.linear.modes\nrailstab.analysis.linear.modes._x\n",
     "private name _x"),
    ("from ... import _checks\n", None),
])
def test_private_checker_catches(source, expected):
    found = private_violations(source, "railstab.analysis.linear.critical", False)
    if expected is None:
        assert found == []
    else:
        assert len(found) == 1 and expected in found[0]
