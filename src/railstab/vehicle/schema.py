"""Vehicle-file schema: validation with key paths, and ``--set KEY=VALUE`` overrides.

A vehicle is a nested dict (the YAML file). Every key is checked against the schema below;
an unknown or missing key, a wrong type or a value out of range raises a ``ValueError``
whose message starts with the key path, e.g. ``bodies.frame.mass: must be > 0, got -3``.
List items that have a ``name`` are addressed by it in key paths (``springs.primary_1``).

All values are SI: m, kg, kg·m², N/m, N·s/m, N, rad.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import yaml

from .. import limits
from .._checks import excerpt


class YamlLoader(yaml.SafeLoader):
    """Safe YAML loader for vehicle files and ``--set`` values.

    It differs from PyYAML's ``SafeLoader`` (YAML 1.1) in three ways, each a trap for a user:

    - ``1e6`` and ``5E6`` are floats (YAML 1.2 style): PyYAML needs a dot and a signed exponent
      (``1.0e+6``) and would read an engineer's ``5e6`` as a string;
    - ``1:40`` is a string, not the sexagesimal (base-60) integer 100 of YAML 1.1, and ``010``
      is ten, not octal 8;
    - every number remembers the text it was written as, so that a *string* field given a
      plain scalar that looks like a number keeps its text: a profile named ``60E1`` or
      ``54E1`` stays ``"60E1"`` (:func:`validate` turns it back into the text), where a plain
      reader would make it the float 600.0.

    :func:`load_yaml` also refuses documents whose aliases expand beyond
    :data:`railstab.limits.MAX_YAML_NODES` nodes or nest deeper than
    :data:`railstab.limits.MAX_ALIAS_DEPTH` (a "billion laughs" file), before building them.
    """


class YamlFloat(float):
    """A float read from YAML, with the text it was written as (``.text``)."""

    text: str = ""


class YamlInt(int):
    """An integer read from YAML, with the text it was written as (``.text``)."""

    text: str = ""


_INT = re.compile(r"^(?:[-+]?[0-9][0-9_]*|0x[0-9a-fA-F_]+|0o[0-7_]+)$")
_FLOAT = re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                 |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                 |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X)

# the YAML 1.1 int and float resolvers of SafeLoader (sexagesimal, octal 010) are replaced
YamlLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers
            if tag not in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
YamlLoader.add_implicit_resolver("tag:yaml.org,2002:int", _INT, list("-+0123456789"))
YamlLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789."))


def _construct_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> YamlInt:
    text = loader.construct_scalar(node)
    body = text.replace("_", "")
    sign = -1 if body.startswith("-") else 1
    body = body.lstrip("+-")
    if len(body) > MAX_INT_DIGITS:
        raise YamlValueError(f"line {node.start_mark.line + 1}: an integer of {len(body):,} "
                             f"digits ({excerpt(text, 30)}); more than {MAX_INT_DIGITS} is no "
                             "physical value")
    if body.startswith("0x"):
        value = int(body[2:], 16)
    elif body.startswith("0o"):
        value = int(body[2:], 8)
    else:
        value = int(body)
    out = YamlInt(sign * value)
    out.text = text
    return out


def _construct_float(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> YamlFloat:
    text = loader.construct_scalar(node)
    body = text.replace("_", "").lower()
    if body.lstrip("+-") == ".inf":
        value = -math.inf if body.startswith("-") else math.inf
    elif body == ".nan":
        value = math.nan
    else:
        value = float(body)
    out = YamlFloat(value)
    out.text = text
    return out


class YamlValueError(ValueError):
    """A value of a YAML document that cannot be read (:func:`load_yaml` adds the source)."""


class DuplicateKeyError(YamlValueError):
    """A mapping of a YAML document names a key twice."""


#: digits of the longest integer a vehicle file may write (Python refuses 4,300 with a message
#: about sys.set_int_max_str_digits; no SI value needs more than a few dozen)
MAX_INT_DIGITS = 100


def _construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, deep: bool = False):
    """SafeLoader's mapping, refusing a key given twice: the last one would win silently (a
    frame ``mass: 2500.0`` followed by ``mass: 25.0``). Keys brought in by a merge (``<<``)
    may be overridden, as YAML defines."""
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge" or not isinstance(key_node, yaml.ScalarNode):
            continue
        key = key_node.value
        line = key_node.start_mark.line + 1
        if key in seen:
            raise DuplicateKeyError(f"line {line}: duplicate key {excerpt(key, 40)} (first at "
                                    f"line {seen[key]}); the last one would win silently")
        seen[key] = line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


YamlLoader.construct_mapping = _construct_mapping  # type: ignore[method-assign]
YamlLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)
YamlLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)


class YamlDumper(yaml.SafeDumper):
    """Safe dumper that quotes strings which :class:`YamlLoader` or a plain YAML 1.1 reader
    would read as numbers (``'60E1'``, ``'1:40'``) and never writes anchors or aliases."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def _represent_str(dumper: yaml.SafeDumper, value: str) -> yaml.Node:
    style = None
    try:
        if not isinstance(load_yaml(value), str) or \
                not isinstance(yaml.load(value, Loader=yaml.SafeLoader), str):  # noqa: S506
            style = "'"
    except (yaml.YAMLError, ValueError):
        style = "'"
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)


YamlDumper.add_representer(str, _represent_str)
YamlDumper.add_representer(YamlFloat, yaml.SafeDumper.represent_float)
YamlDumper.add_representer(YamlInt, yaml.SafeDumper.represent_int)


def _check_expansion(root: yaml.Node, where: str) -> None:
    """Refuse a node graph that expands beyond ``MAX_YAML_NODES`` or nests aliases deeper than
    ``MAX_ALIAS_DEPTH``; a node referenced more than once is the target of an alias."""
    refs: dict[int, int] = {}
    nodes: dict[int, yaml.Node] = {}
    stack = [root]
    while stack:
        node = stack.pop()
        key = id(node)
        refs[key] = refs.get(key, 0) + 1
        if refs[key] > 1:
            continue
        nodes[key] = node
        stack.extend(_kids(node))
    if all(n == 1 for n in refs.values()):
        return  # no alias: the document is no larger than its text
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    state: dict[int, int] = {}  # 1: on the path, 2: done
    stack2: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack2:
        node, expanded = stack2.pop()
        key = id(node)
        if expanded:
            kids = _kids(node)
            size[key] = 1 + sum(size[id(k)] for k in kids)
            depth[key] = max((depth[id(k)] for k in kids), default=0) + (refs[key] > 1)
            state[key] = 2
            if size[key] > limits.MAX_YAML_NODES:
                raise ValueError(f"{where}: its YAML aliases expand to more than "
                                 f"{limits.MAX_YAML_NODES:,} values (a vehicle file has a few "
                                 "hundred); refused unread")
            if depth[key] > limits.MAX_ALIAS_DEPTH:
                raise ValueError(f"{where}: YAML aliases nest {depth[key]} deep, more than "
                                 f"the limit of {limits.MAX_ALIAS_DEPTH}; refused unread")
            continue
        if state.get(key) == 2:
            continue
        if state.get(key) == 1:
            raise ValueError(f"{where}: a YAML alias refers to a node that contains it "
                             "(a recursive structure)")
        state[key] = 1
        stack2.append((node, True))
        stack2.extend((k, False) for k in _kids(node) if state.get(id(k)) != 2)


def _kids(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def load_yaml(text: str, where: str = "YAML"):
    """Parse YAML text with :class:`YamlLoader` (aliases checked before anything is built).

    ``where`` names the source in error messages (a file, ``--set KEY``). Raises
    ``yaml.YAMLError`` for a syntax error and ``ValueError`` for a document that its aliases
    would make too large, too deeply nested or recursive.
    """
    loader = YamlLoader(text)
    try:
        try:
            node = loader.get_single_node()
        except RecursionError:
            raise ValueError(f"{where}: nested too deeply") from None
        if node is None:
            return None
        _check_expansion(node, where)
        try:
            return loader.construct_document(node)
        except RecursionError:
            raise ValueError(f"{where}: nested too deeply") from None
        except YamlValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
    finally:
        loader.dispose()


@dataclass(frozen=True)
class Field:
    """One key of a mapping: its kind, whether required, its default and its check.

    ``kind`` is one of ``"float"``, ``"int"``, ``"str"``, ``"bool"``, ``"vector3"``,
    ``"floats"``, ``"strs"``, ``"mapping"`` (then ``spec`` gives the nested fields) or
    ``"list"`` (a list of mappings with the nested ``spec``). A list of **variants** (the
    element sections ``stops``, ``dampers``) has ``variants`` instead of ``spec``: each entry
    selects its schema by its ``kind`` key and is validated against that schema alone; an entry
    without ``kind`` takes the kind ``infer(entry)`` returns (``ValueError`` when it cannot
    tell). ``unit`` is the SI unit of a number (documentation; "" for none).
    """

    kind: str
    required: bool = False
    default: Any = None
    check: str = ""  # "positive", "non_negative", "probability", "fraction", "poisson", or ""
    choices: tuple[str, ...] = ()
    spec: dict[str, Field] = field(default_factory=dict)
    doc: str = ""
    unit: str = ""
    variants: dict[str, dict[str, Field]] = field(default_factory=dict)
    infer: Callable[[dict[str, Any]], str] | None = field(default=None, compare=False)

    def lookup_spec(self) -> dict[str, Field]:
        """The nested fields for looking up a key's documentation: ``spec``, or for a list of
        variants the fields of every variant (the first to name a key wins)."""
        if not self.variants:
            return self.spec
        out: dict[str, Field] = {}
        for spec in self.variants.values():
            for key, fld in spec.items():
                out.setdefault(key, fld)
        return out


def _fail(path: str, message: str) -> ValueError:
    return ValueError(f"{path}: {message}")


def _shown(value: Any) -> str:
    """How an error message shows a value: its text as written for a number read from YAML,
    else a short excerpt (:func:`railstab._checks.excerpt`)."""
    text = getattr(value, "text", "")
    return text if text and len(text) <= 40 else excerpt(
        float(value) if isinstance(value, YamlFloat) else
        int(value) if isinstance(value, YamlInt) else value)


_RATIO = re.compile(r"^\s*[0-9.]+\s*:\s*[0-9.]+\s*$")


def _check_number(path: str, value: Any, check: str, integer: bool = False) -> float | int:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        hint = " (a ratio N:M is not read here: give the number, e.g. 0.025 for 1:40)" \
            if isinstance(value, str) and _RATIO.match(value) else ""
        raise _fail(path, f"must be a number, got {_shown(value)}{hint}")
    if integer and int(value) != value:
        raise _fail(path, f"must be an integer, got {_shown(value)}")
    x = float(value)
    if not math.isfinite(x):
        raise _fail(path, f"must be finite, got {_shown(value)}")
    if check == "positive" and x <= 0.0:
        raise _fail(path, f"must be > 0, got {_shown(value)}")
    if check == "non_negative" and x < 0.0:
        raise _fail(path, f"must be >= 0, got {_shown(value)}")
    if check == "probability" and not 0.0 < x <= 1.0:
        raise _fail(path, f"must lie in (0, 1], got {_shown(value)}")
    if check == "fraction" and not 0.0 <= x <= 1.0:
        raise _fail(path, f"must lie in [0, 1], got {_shown(value)}")
    if check == "poisson" and not 0.0 < x < 0.5:
        raise _fail(path, f"must lie in (0, 0.5), got {_shown(value)}")
    return int(value) if integer else x


def _as_text(value: Any) -> Any:
    """A plain scalar that YAML read as a number, back as the text it was written as (for the
    string fields: profile names such as ``60E1``); anything else unchanged."""
    text = getattr(value, "text", None)
    return text if isinstance(value, (YamlFloat, YamlInt)) and text else value


def validate(data: Any, spec: dict[str, Field], path: str = "") -> dict[str, Any]:
    """Validate ``data`` against ``spec``; return a new dict with defaults filled in."""
    where = path or "vehicle"
    if not isinstance(data, dict):
        raise _fail(where, f"must be a mapping, got {type(data).__name__}")
    unknown = [k for k in data if k not in spec]
    if unknown:
        allowed = ", ".join(spec)
        raise _fail(_join(path, excerpt(unknown[0], 40) if not isinstance(unknown[0], str)
                          or len(unknown[0]) > 40 else unknown[0]),
                    f"unknown key (allowed here: {allowed})")
    out: dict[str, Any] = {}
    for key, fld in spec.items():
        sub = _join(path, key)
        if key in data and data[key] is None and (fld.required or fld.default is not None
                                                   or fld.kind == "mapping"):
            raise _fail(sub, "empty value (YAML null) would put back the default"
                        + (f" {excerpt(fld.default)}" if fld.default is not None else "")
                        + "; give a value, or remove the key")
        if key not in data or data[key] is None:
            if fld.required:
                raise _fail(sub, "missing required key")
            if fld.kind == "mapping":
                out[key] = validate({}, fld.spec, sub)
            else:
                out[key] = copy.deepcopy(fld.default)
            continue
        out[key] = _validate_value(data[key], fld, sub)
    return out


def _validate_value(value: Any, fld: Field, path: str) -> Any:
    kind = fld.kind
    if kind == "float":
        return _check_number(path, value, fld.check)
    if kind == "int":
        return _check_number(path, value, fld.check, integer=True)
    if kind == "bool":
        if not isinstance(value, bool):
            raise _fail(path, f"must be true or false, got {_shown(value)}")
        return value
    if kind == "str":
        value = _as_text(value)
        if not isinstance(value, str):
            raise _fail(path, f"must be a string, got {_shown(value)}")
        if fld.choices and value not in fld.choices:
            raise _fail(path, f"must be one of {', '.join(fld.choices)}; got {excerpt(value)}")
        return value
    if kind == "strs":
        if isinstance(value, list):
            value = [_as_text(v) for v in value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise _fail(path, f"must be a list of strings, got {_shown(value)}")
        for v in value:
            if fld.choices and v not in fld.choices:
                raise _fail(path, f"entries must be among {', '.join(fld.choices)}; got "
                                  f"{excerpt(v)}")
        return list(value)
    if kind in ("vector3", "floats"):
        if not isinstance(value, list):
            raise _fail(path, f"must be a list of numbers, got {_shown(value)}")
        if kind == "vector3" and len(value) != 3:
            raise _fail(path, f"must have 3 entries [x, y, z], got {len(value)}")
        return [_check_number(f"{path}[{i}]", v, fld.check) for i, v in enumerate(value)]
    if kind == "mapping":
        return validate(value, fld.spec, path)
    if kind == "list":
        if not isinstance(value, list):
            raise _fail(path, f"must be a list, got {type(value).__name__}")
        items = []
        names: set[str] = set()
        for i, item in enumerate(value):
            label = _as_text(item.get("name", i)) if isinstance(item, dict) else i
            if not isinstance(label, (str, int)) or len(str(label)) > 40:
                label = excerpt(label, 40)
            spec = _variant_spec(item, fld, path, i, label) if fld.variants else fld.spec
            checked = validate(item, spec, f"{path}.{label}")
            if "name" in checked:
                if checked["name"] in names:
                    raise _fail(f"{path}.{checked['name']}", "duplicated name")
                names.add(checked["name"])
            items.append(checked)
        return items
    raise AssertionError(f"unknown schema kind {kind}")


def _variant_spec(item: Any, fld: Field, path: str, index: int, label: Any
                  ) -> dict[str, Field]:
    """The schema of entry ``index`` of a list of variants (``Field.variants``): the one its
    ``kind`` selects; an unknown key names the section, the entry, the key and the keys that
    kind allows."""
    where = f"{path}.{label}"
    if not isinstance(item, dict):
        raise _fail(where, f"must be a mapping, got {type(item).__name__}")
    kinds = ", ".join(fld.variants)
    if "kind" in item and item["kind"] is not None:
        kind = _as_text(item["kind"])
        if not isinstance(kind, str) or kind not in fld.variants:
            raise _fail(f"{where}.kind", f"must be one of {kinds}; got {excerpt(kind)}")
    elif fld.infer is not None:
        kind = fld.infer(item)
    else:
        raise _fail(f"{where}.kind", f"missing: give the element kind ({kinds})")
    spec = fld.variants[kind]
    for key in item:
        if key not in spec:
            shown = key if isinstance(key, str) and len(key) <= 40 else excerpt(key, 40)
            raise _fail(f"{where}.{shown}",
                        f"unknown key for kind {kind} (entry {index} of {path}; allowed for "
                        f"{kind}: {', '.join(spec)})")
    return spec


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


# --------------------------------------------------------------------------------------
# overrides
# --------------------------------------------------------------------------------------


def apply_override(data: dict[str, Any], assignment: str) -> dict[str, Any]:
    """Return a copy of ``data`` with ``KEY=VALUE`` applied.

    ``KEY`` is a dotted path; list items are addressed by their ``name`` (or an integer
    index); ``VALUE`` is read as YAML (``5e6``, ``[1, 2, 3]``, ``true``, ``S1002``).
    The key must already exist in the data (defaults included): a typo is an error. A key that
    names a whole section (a mapping such as ``contact``, or a list of items such as
    ``springs``) is refused: replacing a section by a value would silently reset every key in
    it to its default (``--set contact={}``); set the keys one by one, or edit a vehicle file.
    """
    if not isinstance(assignment, str) or "=" not in assignment:
        raise ValueError(f"--set: expected KEY=VALUE, got {excerpt(assignment)}")
    key, text = assignment.split("=", 1)
    key = key.strip()
    try:
        value = load_yaml(text, f"--set {key}")
    except yaml.YAMLError:
        raise ValueError(f"--set {key}: cannot read value {excerpt(text)}") from None
    if value is None:
        shown = "an empty value" if not text.strip() else f"{excerpt(text.strip())} (YAML null)"
        raise ValueError(f"--set {key}: {shown} would put back the default instead of setting "
                         "a value (an unset shell variable?); give a value")
    out = copy.deepcopy(data)
    parts = key.split(".")
    node: Any = out
    for depth, part in enumerate(parts):
        here = ".".join(parts[: depth + 1])
        last = depth == len(parts) - 1
        index: Any
        if isinstance(node, dict):
            if part not in node:
                raise ValueError(f"--set {key}: unknown key {here!r}")
            index = part
        elif isinstance(node, list):
            index = _list_index(node, part)
            if index is None:
                raise ValueError(f"--set {key}: no item named {part!r} at {here!r}")
        else:
            raise ValueError(f"--set {key}: {'.'.join(parts[:depth])!r} is not a mapping")
        if last:
            _not_a_section(key, node[index])
            node[index] = value
        else:
            node = node[index]
    return out


def _not_a_section(key: str, old: Any) -> None:
    """Refuse replacing a mapping or a list of items (see :func:`apply_override`)."""
    if isinstance(old, dict):
        what = "a section (a mapping)"
    elif isinstance(old, list) and any(isinstance(v, dict) for v in old):
        what = "a list of items"
    else:
        return
    raise ValueError(f"--set {key}: is {what}; replacing it would reset everything in it; set "
                     f"its keys one by one ({key}.KEY=VALUE) or edit a vehicle file "
                     "(railstab show MODEL --yaml)")


def _list_index(items: list[Any], part: str) -> int | None:
    for i, item in enumerate(items):
        if isinstance(item, dict) and item.get("name") == part:
            return i
    if part.lstrip("-").isdigit() and -len(items) <= int(part) < len(items):
        return int(part)
    return None
