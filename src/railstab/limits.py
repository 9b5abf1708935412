"""Limits on the size of the work railstab accepts, and the one check that applies them.

Every limit below is checked from the inputs *before* any work starts (and before any large
allocation), and a request beyond it is a ``ValueError`` that says how big the request is and
what the limit is, e.g. ``--speeds: 1,000,001 speeds is more than the limit of 100,000``.
The values are documented in ``docs/reliability.md``; they are set so that the largest
accepted request of each kind takes minutes, not hours or days, on a 2-core machine (costs
measured there are given with each limit), and fits in a few hundred MiB of memory.

This module is in the bottom layer (no railstab imports), so that every layer can use it.
"""

from __future__ import annotations

#: values a list or START:STOP:STEP option may expand to (checked before the array exists)
MAX_LIST_VALUES = 1_000_000
#: speeds of one eigenvalue sweep (``eigen --speeds``; 1.5 ms per speed on bogie6, 4.5 ms on
#: the coach: 100,000 speeds take a few minutes, with a progress bar)
MAX_EIGEN_SPEEDS = 100_000
#: rows of one contact table (``contact-table --step``, ``contact.table_step``; rigid
#: S1002/60E1 about 1 ms per row)
MAX_TABLE_ROWS = 20_001
#: rows of one contact table of the elastic (Kik-Piotrowski) patch (about 60 ms per row)
MAX_ELASTIC_TABLE_ROWS = 2_001
#: amplitudes of one equivalent-conicity evaluation (``conicity --amplitude``; the harmonic
#: method about 7 ms per amplitude)
MAX_CONICITY_AMPLITUDES = 2_000
#: bytes of the state history of one time integration (samples x states x 8 bytes); the
#: coach's 34 states at the default 2 ms sampling give about an hour of simulated time
MAX_HISTORY_BYTES = 512 * 2**20
#: cells (rows x columns) of one time-history CSV file (``simulate -o``: about 400 MB of text)
MAX_CSV_CELLS = 20_000_000
#: speeds of one nonlinear bifurcation diagram (two runs of 20 s each per speed)
MAX_BIFURCATION_SPEEDS = 500
#: amplitudes of one quasilinear branch (about 0.1 s each)
MAX_BRANCH_AMPLITUDES = 5_000
#: flange clearances of ``compare`` and ``clearance-sweep`` (one bisection of ~12 runs each)
MAX_CLEARANCES = 100
#: points of one study (sweep grid, optimisation evaluations)
MAX_STUDY_POINTS = 100_000
#: points per creep curve (``creep-curve --points``)
MAX_CURVE_POINTS = 100_001
#: samples per period of ``element-loop --samples``
MAX_LOOP_SAMPLES = 1_000_000
#: size of a vehicle file or a profile file read as text [bytes]
MAX_TEXT_FILE_BYTES = 10 * 2**20
#: nodes a YAML document may expand to through its aliases (a vehicle file has a few hundred)
MAX_YAML_NODES = 100_000
#: how deep YAML aliases may nest (an alias inside an anchored node that is itself aliased)
MAX_ALIAS_DEPTH = 2


def format_bytes(n: float) -> str:
    """``n`` bytes in binary units: ``512 MiB``, ``179 GiB``."""
    value = float(n)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if value < 1024.0 or unit == "PiB":
            return f"{value:.0f} {unit}" if unit == "B" or value >= 100 else f"{value:.3g} {unit}"
        value /= 1024.0
    return f"{value:.3g} PiB"  # pragma: no cover


def check_count(name: str, count: float, limit: int, what: str, hint: str = "") -> int:
    """Return ``count`` as an int; raise ``ValueError`` when it exceeds ``limit``.

    The message names the option or argument (``name``), says how many ``what`` the request
    would be and the limit, then ``hint`` (e.g. ``"; use a coarser step"``).
    """
    n = float(count)
    if not n <= limit:  # also catches NaN and inf
        size = f"{n:,.0f}" if n < 1e15 else f"{n:.3g}"
        raise ValueError(f"{name}: {size} {what} is more than the limit of {limit:,}{hint}")
    return int(n)


def check_bytes(name: str, nbytes: float, limit: int, what: str, hint: str = "") -> None:
    """Raise ``ValueError`` when ``nbytes`` exceeds ``limit``, saying both in binary units."""
    n = float(nbytes)
    if not n <= limit:
        raise ValueError(f"{name}: {what} would take {format_bytes(n)} of memory, more than the "
                         f"limit of {format_bytes(limit)}{hint}")

#: largest |creepage| (ξ, η) and |spin creepage| [1/m] the creep laws take: a slip a million
#: times the rolling speed is far into full sliding (|F| = μN from about 1 %), and beyond
#: about 1e100 the laws' arithmetic overflows
MAX_CREEPAGE = 1.0e6
MAX_SPIN = 1.0e6

#: worker processes of a local pool per core (``--workers``); a pool is also never larger than
#: the study's number of points
MAX_WORKERS_PER_CORE = 4

#: highest speed a search may reach [m/s] (``--v-max``, checked by
#: :func:`railstab.io.units.check_speed`): 3,600 km/h, six times the fastest train
MAX_SPEED = 1000.0
#: highest excitation frequency of an element loop [Hz] (``element-loop --frequency``);
#: vehicle dynamics lies below about 100 Hz
MAX_LOOP_FREQUENCY = 1.0e4
