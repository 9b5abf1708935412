"""SI factors of the units accepted at the I/O boundary (CLI options, profile files).

Inside railstab every quantity is SI; these tables say what a unit name means, one table per
dimension, and no unit name stands for two things (``ms`` is a millisecond; a speed in metres
per second is ``m/s``). The parsers of quantities with units are in :mod:`railstab.io.units`;
the tables live here, below every layer, so that geometry (profile files given in mm) can use
them without reaching up to ``io``.
"""

from __future__ import annotations

import math

#: km/h per m/s, the one factor of speeds in km/h (railway practice) at the I/O boundary:
#: ``v_kmh = v_ms * KMH``, ``v_ms = v_kmh / KMH``
KMH = 3.6

#: lengths [m]
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "µm": 1e-6}
#: speeds [m/s]
SPEED_UNITS = {"m/s": 1.0, "km/h": 1.0 / KMH, "kmh": 1.0 / KMH}
#: forces [N]
FORCE_UNITS = {"N": 1.0, "kN": 1e3, "MN": 1e6}
#: times [s]
TIME_UNITS = {"s": 1.0, "ms": 1e-3}
#: stress and elastic moduli [Pa]
PRESSURE_UNITS = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "N/mm2": 1e6}
#: curvature [1/m] and spin creepage [rad/m]; a leading digit cannot start a unit, so "/m"
CURVATURE_UNITS = {"/m": 1.0, "/mm": 1e3, "m^-1": 1.0, "mm^-1": 1e3, "rad/m": 1.0, "rad/mm": 1e3}
#: dimensionless creepage ("1" is the unit of a bare number)
CREEPAGE_UNITS = {"1": 1.0, "%": 1e-2, "permille": 1e-3}
#: angles [rad] (rail inclination may also be given as a ratio "1:40", see railstab.cli.geometry)
ANGLE_UNITS = {"rad": 1.0, "mrad": 1e-3, "deg": math.pi / 180.0}
#: frequency [Hz]; "rad/s" gives an angular frequency (ω / 2π Hz)
FREQUENCY_UNITS = {"Hz": 1.0, "kHz": 1e3, "rad/s": 1.0 / (2.0 * math.pi)}

#: every table by dimension
UNIT_TABLES = {"length": LENGTH_UNITS, "speed": SPEED_UNITS, "force": FORCE_UNITS,
               "time": TIME_UNITS, "pressure": PRESSURE_UNITS, "curvature": CURVATURE_UNITS,
               "creepage": CREEPAGE_UNITS, "angle": ANGLE_UNITS, "frequency": FREQUENCY_UNITS}
