"""railstab — hunting stability of railway vehicles.

Three methods on one vehicle model: ``linear`` (Taylor linearisation and eigenvalues),
``nonlinear`` (time integration) and ``quasilinear`` (the first-harmonic method of
Alonso & Giménez). Physics in SI units (m, kg, N, s, rad) on plain floats and arrays.

The layers of the package are declared in :mod:`railstab._layers` (shown in
``docs/architecture.md``; ``tests/test_architecture.py`` checks every import against them).

Quick use::

    import railstab
    coach = railstab.load("coach", ["contact.friction=0.35"])
    from railstab.analysis.linear import critical_speed
    print(critical_speed(coach).to_dict())
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = ["__version__", "load"]

if TYPE_CHECKING:
    from .vehicle.model import VehicleModel


def load(model: Any, overrides: Any = ()) -> VehicleModel:
    """Load a vehicle: a built-in name, a YAML file or a parameter dict (SI units).

    See :func:`railstab.vehicle.load.load`.
    """
    # imported here so that `import railstab` stays light (railstab._layers.DEFERRED)
    from .vehicle.load import load as _load

    return _load(model, overrides)
