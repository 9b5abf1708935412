"""The package's architecture: imports point down the layers, no import cycle, no module takes
another's private names.

The layers (and the order of the parts of ``analysis``) are declared once, in
:mod:`railstab._layers`; ``docs/architecture.md`` shows them in a table written from it by
``tools/architecture_doc.py`` (checked here). Every import is checked, at module level and
inside functions alike.

One sanctioned edge up: the ``plot()`` method of a result imports its drawing function from
``plots`` inside its body (compute -> result -> plot, as python-control's results do; lazily,
so that importing railstab does not import matplotlib). Nothing else may import ``plots``
from below, and not at module level.

Private names: a name with a leading underscore is used only in the module that defines it.
No module of ``src``, ``tests`` or ``bench`` imports one from another module or reaches one as
``module._name``. The private modules ``_checks`` and ``_layers`` are in the bottom layer and
are imported as modules.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from railstab import _layers

REPO = Path(__file__).resolve().parents[1]
SRC = REPO / "src"
PACKAGE = SRC / "railstab"

#: private modules that are imported as modules (the bottom layer)
PRIVATE_MODULES = {"railstab._checks", "railstab._layers"}
DOC = REPO / "docs" / "architecture.md"
BEGIN, END = "<!-- layers: begin (tools/architecture_doc.py) -->", "<!-- layers: end -->"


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


def plot_method_lines(source: str) -> set[int]:
    """Lines of the imports inside the body of a class's method named
    ``_layers.PLOT_METHOD[0]`` (the sanctioned edge up: a result's figure, imported lazily)."""
    lines: set[int] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == _layers.PLOT_METHOD[0]:
                    lines |= {n.lineno for n in ast.walk(item)
                              if isinstance(n, (ast.Import, ast.ImportFrom))}
    return lines


def layer_violations(source: str, module: str, is_package: bool) -> list[str]:
    """Imports of ``module`` against :mod:`railstab._layers` (up, or sideways to a sibling)."""
    out = []
    lazy_plots = plot_method_lines(source)
    for line, target, name in imports(source, module, is_package):
        if line in lazy_plots and _layers.part_of(target)[0] == _layers.PLOT_METHOD[1]:
            continue
        why = _layers.violation(module, target, name)
        if why is not None:
            out.append(f"{module}:{line} {why}")
    return out


def deferred_imports(source: str, module: str, is_package: bool) -> list[str]:
    """The railstab imports inside the functions of ``module`` (``module:line target``)."""
    lines = {node.lineno for fn in ast.walk(ast.parse(source))
             if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef))
             for node in ast.walk(fn) if isinstance(node, (ast.Import, ast.ImportFrom))}
    lazy_plots = plot_method_lines(source)
    return [f"{module}:{line} {target}" for line, target, _ in
            imports(source, module, is_package) if line in lines
            and not (line in lazy_plots
                     and _layers.part_of(target)[0] == _layers.PLOT_METHOD[1])]


def import_graph() -> dict[str, set[str]]:
    """Module -> the railstab modules it imports (module level and inside functions)."""
    graph: dict[str, set[str]] = {}
    for path, module, is_package in sources(PACKAGE, SRC):
        graph[module] = {target for _, target, _ in imports(path.read_text(), module,
                                                              is_package) if target != module}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of ``graph``: its strongly connected components of more than one
    module (Tarjan 1972, iterative), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    top = stack.pop()
                    on_stack.discard(top)
                    component.append(top)
                    if top == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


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
    assert packages == set(_layers.TOP_RANK)
    parts = {p.stem for p in (PACKAGE / "analysis").iterdir()
             if (p.is_dir() and (p / "__init__.py").is_file())
             or (p.suffix == ".py" and p.name != "__init__.py")}
    assert parts == set(_layers.ANALYSIS_RANK)


def test_imports_inside_functions_only_where_declared():
    found, used = [], set()
    for path, module, is_package in sources(PACKAGE, SRC):
        inside = deferred_imports(path.read_text(), module, is_package)
        owner = next((d for d in _layers.DEFERRED if module == d or
                      (d != "railstab" and module.startswith(d + "."))), None)
        if owner is None:
            found += inside
        elif inside:
            used.add(owner)
    assert not found, "imports inside functions outside railstab._layers.DEFERRED:\n" + \
        "\n".join(found)
    assert used == set(_layers.DEFERRED)  # every declared module still needs it


def module_table() -> dict[str, str]:
    """The rows of the module table of docs/architecture.md: package -> its modules' cell."""
    rows = {}
    for line in DOC.read_text().split("## Modules", 1)[1].split("\n## ", 1)[0].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 2 and cells[0] not in ("package", "---"):
            rows[cells[0].strip("`")] = cells[1]
    return rows


def test_architecture_page_names_every_module():
    rows = module_table()
    missing = []
    for key, cell in rows.items():
        if key == "the bottom":
            names = [p.stem for p in PACKAGE.glob("*.py")
                     if p.name not in ("__init__.py", "__main__.py")]
        else:
            folder = PACKAGE / key
            assert (folder / "__init__.py").is_file(), f"no package {key}"
            names = [p.stem for p in folder.glob("*.py") if p.name != "__init__.py"]
            names += [f"{p.name}/" for p in folder.iterdir() if (p / "__init__.py").is_file()
                      and f"{key}{p.name}/" not in rows]
        missing += [f"{key}{n}" for n in names if n not in ("__main__",)
                    and f"`{n}`" not in cell]
    packages = {f"{p.parent.relative_to(PACKAGE).as_posix()}/"
                for p in PACKAGE.rglob("__init__.py") if p.parent != PACKAGE}
    nested = {k for k in packages if any(k.startswith(r) and k != r and
                                         f"`{k[len(r):]}`" in rows[r] for r in rows)}
    assert not missing, "modules missing from docs/architecture.md:\n" + "\n".join(missing)
    assert packages - nested <= set(rows), sorted(packages - nested - set(rows))


def test_no_import_cycles():
    graph = import_graph()
    assert sum(len(v) for v in graph.values()) > 300  # the scan sees the package's imports
    found = cycles(graph)
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


@pytest.mark.parametrize(("graph", "expected"), [
    ({"a": {"b"}, "b": {"c"}, "c": set()}, []),
    ({"a": {"b"}, "b": {"a"}, "c": {"a"}}, [["a", "b"]]),
    ({"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": {"e"}, "e": {"d"}}, [["d", "e"],
                                                                         ["a", "b", "c"]]),
])
def test_cycle_finder_finds(graph, expected):
    assert cycles(graph) == expected


def test_deferred_import_finder_finds():
    source = ("from .modes import eigen\n\ndef f():\n    import numpy\n"
              "    from ..nonlinear.simulation import simulate\n")
    assert deferred_imports(source, "railstab.analysis.linear.critical", False) == [
        "railstab.analysis.linear.critical:5 railstab.analysis.nonlinear.simulation"]


def test_architecture_page_shows_the_layers():
    text = DOC.read_text()
    assert text.count(BEGIN) == 1 and text.count(END) == 1
    shown = text.split(BEGIN, 1)[1].split(END, 1)[0].strip("\n") + "\n"
    assert shown == _layers.markdown(), (
        "docs/architecture.md differs from railstab._layers: run tools/architecture_doc.py")
    for layer in _layers.LAYERS:  # the table names every package
        assert all(f"`{n}`" in shown for n in layer.names)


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
     "higher layer"),
    ("from ..track.curve import Curve\n", "railstab.geometry.build", "sibling"),
    ("def f():\n    from ..analysis.linear import eigen\n", "railstab.vehicle.model",
     "higher layer"),
    ("from .. import __version__\n", "railstab.report.build", None),
    ("from .. import load\n", "railstab.studies.keys", "root package"),
    ("import railstab\n", "railstab.cli.demo", "root package"),
    # the parts of analysis
    ("def f():\n    from ..nonlinear.response import en14363_limit\n",
     "railstab.analysis.linear.modes", "higher part"),
    ("from ..criterion import HuntingCriterion\n", "railstab.analysis.nonlinear.response",
     None),
    ("from .results import CriticalSpeedResult\n", "railstab.analysis.criterion", "sibling"),
    ("from .quasilinear import quasilinear_critical_speed\n", "railstab.analysis.compare",
     None),
    ("from ... import analysis\n", "railstab.analysis.linear.modes", "analysis package"),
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
