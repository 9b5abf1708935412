"""``railstab warmup``: compile and cache the numba kernels once, so that the first real command
is fast (``make install`` runs it).

numba compiles every kernel at its first call, for each combination of argument types; the
kernels of railstab are cached on disk (``__pycache__/*.nbi``, ``*.nbc`` beside the sources),
so a compile is paid once per machine and not once per process. The types depend on the
model's element kinds, so each built-in is warmed on its own: its linear eigen-analysis (the
Taylor face), one quasilinear point (the harmonic-balance face) and a short time integration
(the right-hand side and the DOPRI5 kernel). A vehicle file with the same element kinds as a
built-in then reuses that built-in's cache.
"""

from __future__ import annotations

import time
from typing import Annotated

import typer

from .app import app

#: the speed of each warm-up [m/s]: below every built-in's critical speed
WARMUP_SPEED = 20.0
#: the simulated time of each warm-up run [s]
WARMUP_TIME = 0.1


def warm_up(model_name: str) -> float:
    """Run the three faces of the built-in ``model_name`` once; the wall time it took [s]."""
    from ..analysis.linear.modes import eigen
    from ..analysis.nonlinear.simulation import simulate
    from ..analysis.quasilinear.fold import amplitude_range
    from ..analysis.quasilinear.point import quasilinear_point
    from ..vehicle.load import load

    start = time.perf_counter()
    model = load(model_name)
    eigen(model, WARMUP_SPEED)
    quasilinear_point(model, WARMUP_SPEED, amplitude_range(model)[0])
    simulate(model, WARMUP_SPEED, WARMUP_TIME)
    return time.perf_counter() - start


@app.command("warmup")
def warmup_command(
    models: Annotated[str, typer.Option(
        help="Comma-separated built-in models to warm up (default: every built-in).")] = "",
) -> None:
    """Compile and cache the numba kernels of the built-in models once (make install runs it;
    about a minute): the first real command is then fast."""
    from ..vehicle.builtin import BUILTIN
    from .progress import bar

    names = [m.strip() for m in models.split(",") if m.strip()] or list(BUILTIN)
    for name in names:
        if name not in BUILTIN:
            raise typer.BadParameter(f"--models: {name!r} is not a built-in "
                                     f"({', '.join(BUILTIN)})")
    total, skipped = 0.0, 0
    with bar("warm-up") as progress:
        task = progress.add_task("warm-up", total=len(names))
        for name in names:
            try:
                seconds = warm_up(name)
            except ValueError as exc:  # a built-in that needs a file this machine lacks
                progress.console.print(f"{name}: skipped ({exc})")
                skipped += 1
            else:
                total += seconds
                progress.console.print(f"{name}: {seconds:.1f} s")
            progress.advance(task)
    typer.echo(f"compiled and cached the kernels of {len(names) - skipped} models in "
               f"{total:.1f} s" + (f" ({skipped} skipped)" if skipped else ""))
