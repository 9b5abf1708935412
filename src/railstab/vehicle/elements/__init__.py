"""The registry of nonlinear element types (the protocol is in :mod:`.protocol`, in one import
:mod:`.base`).

Every module of this package other than the helpers (``base``, ``protocol``, ``faces``,
``fields``, ``packing``, ``scalar``, ``describing``) defines one element type and registers it
with :func:`register`; the package finds them itself (:func:`element_types` imports every
module here on first use), so adding a type is adding one file. Everything that handles
nonlinear elements iterates over :func:`element_types`: the vehicle-file schema
(:func:`section_field`: each entry of a section is validated against the fields of the type its
``kind`` names, :func:`entry_spec`), the model builder (:func:`build_elements`), the compiled and
the NumPy right-hand sides, the linear and quasilinear assembly, sensitivities, the element
loops, the protocol tests (each type's ``example`` entry) and the element table of
``docs/vehicle.md`` (:mod:`railstab.vehicle.element_table`).

**Entries without ``kind``** (vehicle files written before kinds) are still read: an entry
that gives a key of exactly one type's ``implied_by`` is that type (a ``stops`` entry with a
``displacement``/``force`` table: ``table_stop``), any other the section's default type
(``section_default``: ``clearance_stop`` in ``stops``, ``maxwell`` in ``dampers``). A new type
needs no edit of the others: its entries give ``kind``.
"""

from __future__ import annotations

import importlib
import pkgutil
from typing import Any

from ..schema import Field
from .base import BuildContext, NonlinearElement, group_type

__all__ = ["NonlinearElement", "build_elements", "element_type", "element_types", "entry_spec",
           "infer_kind", "register", "section_field", "section_items", "section_names",
           "section_types"]

#: the modules of the package that define no element type
_HELPERS = ("base", "describing", "faces", "fields", "packing", "protocol", "scalar")
_TYPES: list[type[NonlinearElement]] = []
_LOADED: list[bool] = [False]


def register(cls: type[NonlinearElement]) -> type[NonlinearElement]:
    """Class decorator: add an element type to the registry (checks its class attributes)."""
    for attr in ("kind", "label", "order", "Params", "kernel", "example_scales"):
        if not hasattr(cls, attr):
            raise TypeError(f"element type {cls.__name__}: missing class attribute {attr!r}")
    for other in _TYPES:
        if other.kind == cls.kind and other is not cls:
            raise TypeError(f"element kind {cls.kind!r} registered twice ({other.__name__}, "
                            f"{cls.__name__})")
        if other.Params is cls.Params and other is not cls:
            raise TypeError(f"element types {other.__name__} and {cls.__name__} share their "
                            f"Params type: the compiled dispatch needs one per type")
    if cls.section is not None and not isinstance(cls.example, dict):
        raise TypeError(f"element type {cls.__name__}: a type built from a section declares an "
                        f"example entry (class attribute 'example')")
    kernel = cls.__dict__.get("kernel")
    if kernel is not None and not isinstance(kernel, staticmethod):
        cls.kernel = staticmethod(kernel)  # a dispatcher would bind as a method
    if cls not in _TYPES:
        _TYPES.append(cls)
    return cls


def _discover() -> None:
    if _LOADED[0]:
        return
    _LOADED[0] = True
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if info.name not in _HELPERS:
            importlib.import_module(f"{__name__}.{info.name}")
    # every type's group namedtuple exists before any compiled function's disk cache is
    # read: its index names the groups of every model it has seen (elements.packing.group_type)
    for cls in _TYPES:
        group_type(cls.Params)


def element_types() -> tuple[type[NonlinearElement], ...]:
    """Every registered element type, in model order (``order``, then ``kind``)."""
    _discover()
    return tuple(sorted(_TYPES, key=lambda c: (c.order, c.kind)))


def element_type(kind: str) -> type[NonlinearElement]:
    """The element type registered as ``kind``."""
    for cls in element_types():
        if cls.kind == kind:
            return cls
    raise ValueError(f"element kind {kind!r} is not registered "
                     f"(registered: {', '.join(c.kind for c in element_types())})")


def section_names() -> tuple[str, ...]:
    """The vehicle-file sections that element types are built from, in registry order."""
    out: list[str] = []
    for cls in element_types():
        if cls.section is not None and cls.section not in out:
            out.append(cls.section)
    return tuple(out)


def section_types(section: str) -> tuple[type[NonlinearElement], ...]:
    """The element types built from the vehicle-file section ``section``."""
    return tuple(c for c in element_types() if c.section == section)


def entry_spec(cls: type[NonlinearElement]) -> dict[str, Field]:
    """The schema of one entry of ``cls``'s section: its own ``fields`` with the ``kind`` key
    (after ``name``) that selects it."""
    kinds = tuple(c.kind for c in section_types(cls.section or ""))
    kind = Field("str", default=cls.kind, choices=kinds,
                 doc=f"element type: {', '.join(kinds)}")
    spec = {k: f for k, f in cls.fields.items() if k == "name"}
    return {**spec, "kind": kind, **{k: f for k, f in cls.fields.items() if k != "name"}}


def infer_kind(section: str, item: dict[str, Any]) -> str:
    """The kind of an entry of ``section`` written without ``kind`` (vehicle files from before
    kinds): the one type whose ``implied_by`` keys it gives, else the section's default type
    (``section_default``); ``ValueError`` naming the entry when neither decides."""
    types = section_types(section)
    implied = [c for c in types if any(k in item for k in c.implied_by)]
    if len(implied) == 1:
        return implied[0].kind
    defaults = [c for c in types if c.section_default]
    label = item.get("name", "?")
    if implied:
        raise ValueError(f"{section}.{label}.kind: missing, and its keys fit "
                         f"{', '.join(c.kind for c in implied)}: give the kind")
    if len(defaults) != 1:
        raise ValueError(f"{section}.{label}.kind: missing: give the element kind "
                         f"({', '.join(c.kind for c in types)})")
    return defaults[0].kind


def section_field(section: str) -> Field:
    """The vehicle-file list ``section``: a list of variants (``schema.Field.variants``), one
    per element type built from it, each entry validated against its own type's fields."""
    types = section_types(section)
    if not types:
        raise ValueError(f"no element type is built from the section {section!r}")
    return Field("list", default=[], variants={c.kind: entry_spec(c) for c in types},
                 infer=lambda item: infer_kind(section, item),
                 doc=f"nonlinear elements: {', '.join(c.kind for c in types)}")


def build_elements(context: BuildContext) -> tuple[NonlinearElement, ...]:
    """Every nonlinear element of a vehicle, in model order (the entries of the element
    sections are built by the type their validated ``kind`` names)."""
    out: list[NonlinearElement] = []
    for cls in element_types():
        out += cls.build(context)
    names = [e.name for e in out]
    for name in names:
        if names.count(name) > 1:
            raise ValueError(f"{name}: two nonlinear elements share this name")
    return tuple(out)


def section_items(params: dict[str, Any], cls: type[NonlinearElement]) -> list[dict[str, Any]]:
    """The entries of ``cls``'s section that it builds (their ``kind`` is its ``kind``)."""
    if cls.section is None:
        return []
    return [item for item in params.get(cls.section, []) if item.get("kind") == cls.kind]
