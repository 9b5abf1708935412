"""CLI of the parametric studies: ``sweep``, ``sensitivity``, ``optimise`` and ``report``.

Thin: parse, call :mod:`railstab.studies` / :mod:`railstab.report`, draw, print. Every check of
the input (keys, ranges, method settings, executor, resume journal) happens before any work,
and a bad one is one line on stderr with exit code 2 (see :func:`railstab.cli.run`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from ..io.units import KMH, TIME_UNITS, check_speed, parse_length, parse_quantity, parse_speed
from .app import app
from .common import (
    SPEED_HELP,
    ClearanceOpt,
    JsonOpt,
    ModelArg,
    SetOpt,
    echo_json,
    model_overrides,
    only_with,
)
from .outputs import FIGURE, HTML, check_outputs
from .progress import LazyProgress, stderr_console
from .quasilinear import branch_amplitudes

MethodOpt = Annotated[str, typer.Option(
    help="linear (Taylor), quasilinear (automatic: the fold of the quasilinear branch; at "
         "--amplitude when given), fold (the same automatic quasilinear critical speed) or "
         "nonlinear (time integration).")]
AmplitudeOpt = Annotated[str | None, typer.Option(
    help="quasilinear: the critical speed at this hunting amplitude, with its unit, e.g. 3mm "
         "(default: automatic, the fold of the branch).")]
AmplitudesOpt = Annotated[str | None, typer.Option(
    help="automatic quasilinear: the amplitude range of the branch searched, with the unit at "
         "the end, e.g. 0.1:12:0.1mm (its lowest and highest value; default from the flange "
         "clearance or the contact geometry).")]
VMaxOpt = Annotated[str | None, typer.Option(
    "--v-max", help=f"Highest speed searched (default 540km/h). {SPEED_HELP}")]
ExecutorOpt = Annotated[str, typer.Option(
    help="Where the points run: local (process pool over the cores), serial, or "
         "dask://HOST:PORT (a Dask scheduler).")]
WorkersOpt = Annotated[int | None, typer.Option(
    help="Processes of the local pool (default: the machine's cores; --executor local only).")]
ResumeOpt = Annotated[bool, typer.Option(
    help="Go on with an interrupted study: the finished points are read from its journal "
         "(beside -o) and not recomputed.")]
PlotOpt = Annotated[Path | None, typer.Option(help="Write the figure to this PNG (or SVG).")]


def _method_options(method: str, amplitude: str | None, amplitudes: str | None,
                    v_max: str | None) -> tuple[float | None, dict]:
    amp = None
    opts: dict = {}
    if amplitude is not None:
        if method != "quasilinear":
            raise ValueError(f"--amplitude: only for --method quasilinear (got --method {method})")
        amp = parse_length("--amplitude", amplitude)
        if amp <= 0.0:
            raise ValueError(f"--amplitude: must be > 0, got {amplitude!r}")
    if amplitudes is not None:
        if method not in ("quasilinear", "fold") or amp is not None:
            raise ValueError(f"--amplitudes: only for the automatic quasilinear critical speed "
                             f"(--method quasilinear without --amplitude, or fold; got --method "
                             f"{method})")
        opts["amplitudes"] = tuple(branch_amplitudes(amplitudes))
    if v_max is not None:
        opts["v_max"] = check_speed("--v-max", parse_speed("--v-max", v_max))
    return amp, opts


def check_executor(executor: str, workers: int | None) -> None:
    from ..numerics.executors import parse_executor

    kind, _ = parse_executor(executor)
    if workers is not None and kind != "local":
        raise ValueError(f"--workers: does nothing here; it applies to --executor local (got "
                         f"--executor {executor})")


def _check_study_outputs(output: Path | None, plot: Path | None) -> None:
    """-o (and the journal beside it) and --plot, before any work."""
    from ..studies.journal import journal_path
    from ..studies.sweep import check_output

    check_output(output, False)
    specs = [("--plot", plot, FIGURE)]
    if output is not None:
        specs.append(("-o/--output", output, (".csv", ".json", ".jsonl")))
        if output.suffix != ".jsonl":
            specs.append(("-o/--output (its journal)", journal_path(output), (".jsonl",)))
    check_outputs(*specs)


def _fmt(v, spec: str = ".1f") -> str:
    return "-" if v is None else format(v, spec)


@app.command()
def sweep(
    model: ModelArg,
    param: Annotated[list[str], typer.Option(
        "--param", help="KEY=START:STOP:N[:log] (SI; keys as --set, patterns such as "
                        "springs.primary_*.stiffness.x allowed). Repeatable: the grid is "
                        "the product.")],
    method: MethodOpt = "quasilinear",
    amplitude: AmplitudeOpt = None,
    amplitudes: AmplitudesOpt = None,
    v_max: VMaxOpt = None,
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Results .csv or .json (journal beside it as .jsonl).")] = None,
    plot: PlotOpt = None,
    executor: ExecutorOpt = "local",
    workers: WorkersOpt = None,
    resume: ResumeOpt = False,
    set_: SetOpt = None,
    clearance: ClearanceOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Critical speed over a grid of model parameters (any keys of --set)."""
    from ..studies.keys import parse_grid
    from ..studies.sweep import sweep as run_sweep

    grid = dict(parse_grid(p) for p in param)
    if len(grid) != len(param):
        raise ValueError("--param: the same key is given twice")
    if plot is not None and len(grid) > 2:
        raise ValueError(f"--plot: draws 1-D and 2-D sweeps, this one has {len(grid)} "
                         "parameters")
    check_executor(executor, workers)
    _check_study_outputs(output, plot)
    amp, opts = _method_options(method, amplitude, amplitudes, v_max)
    sets = model_overrides(model, set_, clearance)
    with LazyProgress(f"sweep ({method})") as bar:
        result = run_sweep(model, grid, method, amp, overrides=sets,
                           executor=executor, workers=workers, output=output, resume=resume,
                           progress=bar, **opts)
    if plot is not None:
        from ..plots.figure import save_figure
        from ..plots.studies import plot_sweep

        save_figure(plot_sweep(result), plot)
    if json_:
        echo_json(result.to_dict())
        return
    console = Console()
    rows = result.rows()
    if len(rows) <= 40:
        table = Table(title=f"{result.model}: {result.method.label()} critical speed")
        for col in [*result.keys, "V [km/h]", "f [Hz]", "status"]:
            table.add_column(col, overflow="fold")
        for r in rows:
            table.add_row(*[f"{r[k]:.6g}" for k in result.keys], _fmt(r["critical_speed_kmh"]),
                          _fmt(r["frequency_hz"], ".2f"), r["status"])
        console.print(table)
    counts = result.to_dict()["counts"]
    console.print(f"{len(rows)} points ({result.computed} computed, {result.reused} from the "
                  f"journal) on {result.executor}: "
                  + ", ".join(f"{n} {s}" for s, n in counts.items()))
    for r in result.failures()[:5]:
        console.print(f"  point {r['index']}: {r['status']}: {r['message']}")


@app.command()
def sensitivity(
    model: ModelArg,
    method: MethodOpt = "quasilinear",
    amplitude: AmplitudeOpt = None,
    amplitudes: AmplitudesOpt = None,
    v_max: VMaxOpt = None,
    param: Annotated[list[str] | None, typer.Option(
        "--param", help="Only these keys (patterns allowed); default: every eligible "
                        "parameter (docs/studies.md).")] = None,
    per_item: Annotated[bool, typer.Option(
        help="Perturb each item alone (primary_ws1, primary_ws2 ...) instead of identical "
             "items together.")] = False,
    step: Annotated[str, typer.Option(help="Relative step h of the central difference, e.g. "
                                           "0.05 or 5%.")] = "5%",
    top: Annotated[int | None, typer.Option(
        help="Rows shown and bars drawn (default 15; not with --json alone).")] = None,
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Ranked table .csv or .json (journal beside it).")] = None,
    plot: PlotOpt = None,
    executor: ExecutorOpt = "local",
    workers: WorkersOpt = None,
    resume: ResumeOpt = False,
    set_: SetOpt = None,
    clearance: ClearanceOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Relative sensitivity (∂V/V)/(∂p/p) of the critical speed to every parameter, ranked."""
    from ..studies.sensitivity import sensitivity as run_sensitivity

    h = parse_quantity("--step", step, {"1": 1.0, "%": 0.01}, "1")
    only_with("--top", top is not None, not json_ or plot is not None,
              "to the table and the --plot bars, not to --json alone")
    top = 15 if top is None else top
    if top < 1:
        raise ValueError(f"--top: must be >= 1, got {top}")
    check_executor(executor, workers)
    _check_study_outputs(output, plot)
    amp, opts = _method_options(method, amplitude, amplitudes, v_max)
    sets = model_overrides(model, set_, clearance)
    with LazyProgress(f"sensitivity ({method})") as bar:
        result = run_sensitivity(model, method, amp, keys=param or None, group=not per_item,
                                 step=h, overrides=sets,
                                 executor=executor, workers=workers, output=output,
                                 resume=resume, progress=bar, **opts)
    if plot is not None:
        from ..plots.figure import save_figure
        from ..plots.studies import plot_sensitivity

        save_figure(plot_sensitivity(result, top=top), plot)
    if json_:
        echo_json(result.to_dict())
        return
    v0 = result.nominal_speed_ms
    table = Table(title=f"{result.model}: sensitivity of the {result.method.label()} critical "
                        f"speed (V0 = {_fmt(None if v0 is None else v0 * KMH)} km/h, "
                        f"h = {h:g})")
    for col in ("rank", "parameter", "nominal", "S", "S+", "S-", "status"):
        table.add_column(col, overflow="fold")
    for r in result.rows()[:top]:
        table.add_row(str(r["rank"]), r["key"], f"{r['nominal']:.4g}",
                      _fmt(r["sensitivity"], "+.3f"), _fmt(r["s_plus"], "+.3f"),
                      _fmt(r["s_minus"], "+.3f"), r["status"])
    console = Console()
    console.print(table)
    console.print(f"{len(result.entries)} parameters, {len(result.entries) * 2 + 1} "
                  f"evaluations ({result.computed} computed, {result.reused} from the journal) "
                  f"on {result.executor}")


@app.command()
def optimise(
    model: ModelArg,
    param: Annotated[list[str], typer.Option(
        "--param", help="KEY=LO:HI (SI): a design variable and its bounds. Repeatable.")],
    objective: Annotated[str, typer.Option(
        help="quasilinear (automatic: the fold of the quasilinear branch, the nonlinear "
             "critical-speed estimate; at --amplitude when given), fold (the same) or "
             "linear.")] = "quasilinear",
    amplitude: AmplitudeOpt = None,
    amplitudes: AmplitudesOpt = None,
    v_max: VMaxOpt = None,
    constraint: Annotated[list[str] | None, typer.Option(
        "--constraint", help="Linear constraint, e.g. 'springs.primary_*.stiffness.x<=10e6' "
                             "or '2*KEY1 + KEY2 >= 1e6'. Repeatable.")] = None,
    maxiter: Annotated[int, typer.Option(help="Differential-evolution generations.")] = 15,
    popsize: Annotated[int, typer.Option(help="Population per design variable.")] = 8,
    seed: Annotated[int, typer.Option(help="Random seed (same seed, same path).")] = 1,
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Directory: journal.jsonl, history.csv, result.json, best.yaml, "
                               "optimisation.png.")] = None,
    plot: PlotOpt = None,
    executor: ExecutorOpt = "local",
    workers: WorkersOpt = None,
    resume: ResumeOpt = False,
    set_: SetOpt = None,
    clearance: ClearanceOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Maximise the critical speed over bounded parameters (differential evolution)."""
    from ..studies.keys import parse_bounds, parse_constraint
    from ..studies.optimise import optimise as run_optimise

    bounds = {}
    for p in param:
        key, lo, hi = parse_bounds(p)
        if key in bounds:
            raise ValueError(f"--param: {key} is given twice")
        bounds[key] = (lo, hi)
    cons = [parse_constraint(c) for c in constraint or []]
    check_executor(executor, workers)
    check_outputs(("--plot", plot, FIGURE), directories=[("-o/--output", output)])
    method = objective if objective in ("quasilinear", "fold") else "linear"
    amp, opts = _method_options(method, amplitude, amplitudes, v_max)
    sets = model_overrides(model, set_, clearance)
    with LazyProgress(f"optimise ({objective})") as bar:
        result = run_optimise(model, bounds, objective, amp, constraints=cons,
                              overrides=sets, executor=executor,
                              workers=workers, maxiter=maxiter, popsize=popsize, seed=seed,
                              output=output, resume=resume, progress=bar, **opts)
    from ..plots.figure import save_figure
    from ..plots.studies import plot_optimisation

    if plot is not None or output is not None:
        fig = plot_optimisation(result)
        if plot is not None:
            save_figure(fig, plot)
        if output is not None:
            save_figure(fig, output / "optimisation.png")
    if json_:
        echo_json(result.to_dict())
        return
    console = Console()
    v0, vb = result.nominal_speed_ms, result.best_speed_ms
    console.print(f"[bold]{result.model}[/bold]: maximise the {result.method.label()} critical "
                  f"speed over {len(bounds)} parameters, {len(result.history)} evaluations "
                  f"({result.computed} computed, {result.reused} from the journal) on "
                  f"{result.executor}; {result.message}")
    table = Table()
    for col in ("parameter", "lower", "upper", "best"):
        table.add_column(col, overflow="fold")
    for k, lo, hi in zip(result.design.keys, result.design.lower, result.design.upper,
                         strict=True):
        table.add_row(k, f"{lo:.4g}", f"{hi:.4g}", f"{result.best_x[k]:.4g}")
    console.print(table)
    console.print(f"critical speed: nominal {_fmt(None if v0 is None else v0 * KMH)} km/h, "
                  f"best {_fmt(None if vb is None else vb * KMH)} km/h")
    if output is not None:
        console.print(f"written to {output}/: history.csv, result.json, best.yaml, "
                      "optimisation.png")


@app.command()
def report(
    model: ModelArg,
    output: Annotated[Path, typer.Option("-o", "--output", help="The HTML page to write.")]
    = Path("report.html"),
    amplitude: AmplitudeOpt = None,
    amplitudes: AmplitudesOpt = None,
    nonlinear: Annotated[bool, typer.Option(
        "--nonlinear/--no-nonlinear", help="Include the nonlinear critical speed (time "
                                           "integration, within --budget).")] = True,
    budget: Annotated[str | None, typer.Option(
        help="Time budget of the nonlinear search, e.g. 120s (default 180s; it is left out "
             "when its estimate exceeds the budget).")] = None,
    set_: SetOpt = None,
    clearance: ClearanceOpt = None,
) -> None:
    """One self-contained HTML page: parameters, geometry, eigenvalues, critical speeds,
    bifurcation diagram, convergence, versions and the hash of the inputs."""
    from ..report import build_report

    if output.suffix.lower() not in HTML:
        raise ValueError(f"-o/--output: the report is an .html file, got {output.name!r}")
    check_outputs(("-o/--output", output, HTML))
    amp, opts = _method_options("quasilinear", amplitude, None, None)
    amps = None
    if amplitudes is not None:
        amps = branch_amplitudes(amplitudes)
    only_with("--budget", budget is not None, nonlinear, "with --nonlinear")
    seconds = parse_quantity("--budget", budget or "180s", TIME_UNITS, "s")
    if seconds <= 0.0:
        raise ValueError(f"--budget: must be > 0, got {budget!r}")
    del opts
    sets = model_overrides(model, set_, clearance)
    console = stderr_console()
    path = build_report(model, output, overrides=sets, amplitude=amp,
                        amplitudes=amps, nonlinear=nonlinear, budget_s=seconds,
                        log=lambda text: console.print(text, markup=False, highlight=False))
    typer.echo(f"report written to {path}")
