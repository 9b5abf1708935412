"""The element protocol: one class per nonlinear element type, three faces, one compiled kernel.

Every nonlinear element of a vehicle — the wheel-rail contact of one wheelset, a clearance stop
(the flange of conical wheels included), a force-table stop, a hydraulic damper with series
stiffness, a friction element, a dashpot with blow-off — is an instance of a subclass of
:class:`NonlinearElement`. The element acts on its own coordinates ``u = T q`` (``T`` =
``coordinates``, an (m, n_dof) matrix; the contact: the wheelset's (y, ψ); a stop or a damper:
its one relative displacement) and, for elements between a wheelset and the track
(``track_wheelset``), relative to the rail under that wheelset. **Sign convention, one for
all:** the element force ``f`` (m,) acts on the model as the generalized force ``-Tᵀ f`` (a
restoring force: positive ``f`` pushes ``u`` back; for the contact ``f = -(F_y, M_z)``, the
forces of the track on the wheelset with the sign turned).

The faces, and who calls them:

- :meth:`NonlinearElement.forces` — the exact force (and the rates of the internal states
  ``z``), plain NumPy, vectorised over samples: the NumPy reference right-hand side
  (:mod:`railstab.validation.reference_rhs`), the element loops, post-processing;
- the compiled ``kernel`` of the type with its :meth:`NonlinearElement.pack` — the same law for
  the compiled right-hand side of time integration (:mod:`railstab.vehicle.rhs`);
- :meth:`NonlinearElement.taylor` -> :class:`TaylorFace` — the linearisation at the
  equilibrium: the linear method (:mod:`railstab.analysis.linear`);
- :meth:`NonlinearElement.first_harmonic` (a :class:`Cycle`) -> :class:`HarmonicFace` — the
  equivalent complex stiffness over one cycle: the quasilinear method
  (:mod:`railstab.analysis.quasilinear`).

Element types register themselves (:func:`railstab.vehicle.elements.register`); the schema,
the model builder, both right-hand sides, the linear and quasilinear assembly, sensitivities and
the element loops iterate over the registry (``docs/architecture.md``).

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 1-2 (first harmonic, describing functions).
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from typing import Any, ClassVar, NamedTuple

import numpy as np

from ..kinematics import BodyFrame
from ..schema import Field
from .faces import Cycle, HarmonicFace, TaylorFace


class ParameterField(NamedTuple):
    """A number of a vehicle-file entry that sensitivities perturb: the key suffix within the
    entry (``stiffness``, ``force``), its nominal value, its group label and its kind
    (``value``, ``free_play`` (a clearance, a force table shifted with it) or ``scale`` (a
    list scaled as a whole; nominal 1))."""

    suffix: str
    nominal: float
    group: str
    kind: str = "value"


class LoopExtras(NamedTuple):
    """What an element adds to its force-displacement loop: reference curves (key ->
    (legend, forces [N] at the loop's samples)) and force levels (key -> (legend, [N]))."""

    references: dict[str, tuple[str, np.ndarray]]
    levels: dict[str, tuple[str, float]]


class BuildContext(NamedTuple):
    """What an element type's builder gets: the validated vehicle parameters, the body frames
    (``kinematics.BodyFrame`` by name), the number of coordinates, the wheelsets
    (``model.WheelsetDofs``) and the shared wheel-rail contact surface."""

    params: dict[str, Any]
    frames: dict[str, BodyFrame]
    n_dof: int
    wheelsets: tuple[Any, ...]
    surface: Any


# ------------------------------------------------------------------------------ the protocol
class NonlinearElement(ABC):
    """Base of every nonlinear element type (see the module docstring for the protocol).

    Instances carry ``name``, ``coordinates`` (the (m, n_dof) matrix T) and ``track_wheelset``
    (index of the wheelset whose rail the coordinates are relative to, or None). A type sets
    the class attributes below, implements the faces and registers itself with
    :func:`railstab.vehicle.elements.register`.

    Class attributes
    ----------------
    kind : str
        Registry key and the ``kind`` value in its vehicle-file section (where it has one).
    label : str
        Human-readable name of the type (reports, plots).
    order : int
        Place in the model's element order (and so in the compiled right-hand side).
    section : str or None
        The vehicle-file list it is built from (``stops``, ``dampers``, ...), or None.
    fields : dict of Field
        The schema of an entry of its section (the ``kind`` key is added by the registry);
        an entry of this kind is validated against these fields alone.
    section_default : bool
        Whether an entry of its section without ``kind`` is of this type (one per section).
    implied_by : tuple of str
        Keys that make an entry without ``kind`` this type (vehicle files from before kinds).
    example : dict or None
        An entry of its section for the protocol tests and the docs, on the built-in
        ``bogie6`` (bodies ``frame``, ``ws1``, ``ws2``; ``ground`` the track); None for a type
        not built from a section.
    example_scales : tuple
        Typical magnitudes ``(u, u', z)`` (tuples of m, s and s numbers) of the example
        element, for the protocol tests' random samples [SI].
    harmonic_of_exact_law : bool
        Whether the first-harmonic face is the first harmonic of the ``forces`` face (False:
        of an idealised law, as Coulomb friction's against its regularised ``forces``).
    harmonic_tends_to_taylor : bool
        Whether the first-harmonic face tends to the Taylor face as the amplitude -> 0
        (Gelb & Vander Velde 1968; False for Coulomb friction).
    n_states : int
        Internal states per element.
    Params : type
        The ``typing.NamedTuple`` of :meth:`pack`, with defaults that give each field's type.
    kernel : numba dispatcher
        ``kernel(p, u, u_dot, z, speed, f, z_dot)`` over a group: ``p`` the stacked packs
        (each field with a leading axis over the elements), ``u``, ``u_dot``, ``f`` (k, m),
        ``z``, ``z_dot`` (k, s) arrays; fills ``f`` and ``z_dot``.
    exact_label : str
        Legend of the exact cycle in element-loop plots.
    """

    kind: ClassVar[str]
    label: ClassVar[str]
    order: ClassVar[int]
    section: ClassVar[str | None] = None
    fields: ClassVar[dict[str, Field]] = {}
    section_default: ClassVar[bool] = False
    implied_by: ClassVar[tuple[str, ...]] = ()
    example: ClassVar[dict[str, Any] | None] = None
    example_scales: ClassVar[tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]]
    harmonic_of_exact_law: ClassVar[bool] = True
    harmonic_tends_to_taylor: ClassVar[bool] = True
    n_states: ClassVar[int] = 0
    Params: ClassVar[type]
    kernel: ClassVar[Any]
    exact_label: ClassVar[str] = "exact law"

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None

    # -------------------------------------------------------------- building
    @classmethod
    @abstractmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        """The elements of this type in a vehicle (``ValueError`` naming the key path)."""

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        """Numbers of a section entry that sensitivities perturb (default: none)."""
        del item
        return []

    @classmethod
    def global_parameters(cls, params: dict[str, Any]) -> list[tuple[str, float, str]]:
        """(key path, nominal, group) of parameters outside the type's section that
        sensitivities perturb (the contact's friction, the flange clearance, ...)."""
        del params
        return []

    # -------------------------------------------------------------- faces
    @property
    def m(self) -> int:
        """Number of element coordinates."""
        return int(self.coordinates.shape[0])

    @abstractmethod
    def forces(self, u: np.ndarray, u_dot: np.ndarray, z: np.ndarray, speed: float
               ) -> tuple[np.ndarray, np.ndarray]:
        """Exact element force ``f`` (P, m) and state rates ``z'`` (P, s) for samples ``u``,
        ``u_dot`` (P, m) [m, rad, m/s, rad/s] and ``z`` (P, s), at ``speed`` [m/s]; plain
        NumPy, written independently of the compiled kernel."""

    @abstractmethod
    def taylor(self) -> TaylorFace:
        """The linearisation at the equilibrium (see :class:`TaylorFace`)."""

    @abstractmethod
    def first_harmonic(self, cycle: Cycle) -> HarmonicFace:
        """The first-harmonic equivalent over ``cycle`` (see :class:`HarmonicFace`)."""

    @classmethod
    def first_harmonic_group(cls, elements: list[NonlinearElement], cycles: list[Cycle]
                             ) -> list[HarmonicFace]:
        """The faces of several elements of this type at once (the quasilinear iteration calls
        this; a type may evaluate its group in one compiled call). Default: one by one."""
        return [el.first_harmonic(c) for el, c in zip(elements, cycles, strict=True)]

    @abstractmethod
    def pack(self) -> Any:
        """The element's parameters for the compiled kernel (an instance of ``Params``)."""

    # -------------------------------------------------------------- optional faces
    def relaxed_states(self, u: np.ndarray) -> np.ndarray:
        """Internal states (s,) at which the element carries no force at coordinates ``u``
        (m,): the start of a run (default: zeros)."""
        del u
        return np.zeros(self.n_states)

    def peak_stiffness(self) -> np.ndarray:
        """The largest stiffness (m, m) the element's law reaches [N/m ...], for the step
        estimate of fixed-step integration (default: none beyond the Taylor face)."""
        return np.zeros((self.m, self.m))

    def loop_extras(self, u: np.ndarray, u_dot: np.ndarray) -> LoopExtras:
        """Reference curves and force levels of its force-displacement loop (default none)."""
        del u, u_dot
        return LoopExtras({}, {})

    def describe(self) -> dict[str, Any]:
        """Name, kind and coordinates, for reports."""
        return {"name": self.name, "kind": self.kind, "label": self.label,
                "track_wheelset": self.track_wheelset}


#: the attributes of an element that place it in the model, not its law
PLACEMENT = ("name", "coordinates", "track_wheelset")


def same_law(a: NonlinearElement, b: NonlinearElement) -> bool:
    """Whether two elements have the same ``forces`` face: one type and equal parameters (the
    face depends on an element's parameters, not on where it sits), so that one call with the
    samples of both gives both forces. Dataclass elements compare their fields other than
    ``PLACEMENT``; others share with nothing but themselves."""
    if a is b:
        return True
    if type(a) is not type(b) or not dataclasses.is_dataclass(a):
        return False
    for f in dataclasses.fields(a):
        if f.name in PLACEMENT:
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if not np.array_equal(x, y):
                return False
        elif x is not y and x != y:
            return False
    return True
