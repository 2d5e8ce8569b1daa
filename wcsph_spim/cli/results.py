"""`wcsph-spim plot | theory | compare`: what finished runs show, beside their references and theory."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional, Tuple

import typer
from rich.markup import escape

from ..errors import CaseError, NoTheory
from . import EndOption, SetOption, _load, _print_errors, app, err


@app.command()
def plot(run_dirs: List[Path] = typer.Argument(..., help="run directories (with probes.csv, case.yaml, summary.json)"),
         out: Optional[Path] = typer.Option(None, "--out", help="image file, or a folder to write probes.png into "
                                            "(an existing folder, or a name without suffix) [default <first run>/probes.png]"),
         column: Optional[List[str]] = typer.Option(None, "--column", help="probe column to plot (repeatable)"),
         svg: bool = typer.Option(False, "--svg", help="write SVG instead of PNG"),
         at: Optional[str] = typer.Option(None, "--at", help="field snapshots at these times, e.g. 1.0ms,2.0ms "
                                          "(written as <run>/snapshot_<t>ms.png)"),
         animate: bool = typer.Option(False, "--animate", help="GIF of every field frame (<run>/fields.gif)"),
         region: Optional[str] = typer.Option(None, "--region", help="snapshot window x_min,x_max,y_min,y_max [m] "
                                              "[default around the elastic solid, else everything]"),
         size: str = typer.Option("1200x800", "--size", help="snapshot size in pixels, WIDTHxHEIGHT")) -> None:
    """Probe histories of runs against the case's references and theory; field snapshots and a GIF."""
    for d in run_dirs:
        if not (d / "probes.csv").is_file():
            err.print(f"[red]error:[/red] {escape(str(d))}: no probes.csv (not a run directory)", highlight=False)
            raise typer.Exit(2)
    times, window, pixels = _snapshot_options(at, region, size)
    from ..analysis.plots import plot_runs, plot_surfaces
    from ..io.probes_csv import read_probe_csv

    name = "probes.svg" if svg else "probes.png"
    if out is None:
        target = run_dirs[0] / name
    elif out.is_dir() or str(out).endswith(("/", "\\")) or not out.suffix:
        target = out / name            # a folder (existing, or named as one): write inside it
    else:
        target = out
    first = set(read_probe_csv(run_dirs[0] / "probes.csv"))
    for c in column or []:
        if c not in first:
            err.print("[red]error:[/red] " + escape(f"--column {c}: not in {run_dirs[0] / 'probes.csv'}; it has "
                                                    f"{sorted(first - {'time_s'})}"), highlight=False)
            raise typer.Exit(2)
    path = plot_runs(list(run_dirs), target, columns=list(column) if column else None)
    err.print(escape(f"wrote {path}"), highlight=False)
    for extra in plot_surfaces(list(run_dirs), target.parent, target.suffix):   # surface profiles
        err.print(escape(f"wrote {extra}"), highlight=False)
    if not times and not animate:
        return
    from ..analysis.snapshots import SnapshotRenderer

    for d in run_dirs:
        try:
            renderer = SnapshotRenderer(d, pixels, window)
        except FileNotFoundError as exc:
            err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False)
            raise typer.Exit(2)
        for t in times:
            png, t_frame = renderer.snapshot(t, d / f"snapshot_{t * 1e3:.4g}ms.png")
            note = "" if abs(t_frame - t) <= 1e-12 + 1e-9 * abs(t) else f" (nearest frame, t = {t_frame * 1e3:.4g} ms)"
            err.print(escape(f"wrote {png}{note}"), highlight=False)
        if animate:
            err.print(escape(f"wrote {renderer.animate(d / 'fields.gif')}"), highlight=False)


def _snapshot_options(at: Optional[str], region: Optional[str], size: str):
    """Parse --at, --region and --size, or exit 2 naming the option."""
    from ..analysis.snapshots import parse_times

    try:
        times = parse_times(at) if at else []
    except ValueError as exc:
        err.print(f"[red]error:[/red] {escape(f'--at {at}: {exc}')}", highlight=False)
        raise typer.Exit(2)
    window = None
    if region:
        try:
            window = tuple(float(v) for v in region.split(","))
        except ValueError:
            window = ()
        if not (len(window) == 4 and window[0] < window[1] and window[2] < window[3]):
            err.print(f"[red]error:[/red] {escape(f'--region {region}: give x_min,x_max,y_min,y_max in m with min < max')}",
                      highlight=False)
            raise typer.Exit(2)
    try:
        w, h = (int(v) for v in size.lower().split("x"))
    except ValueError:
        w = h = 0
    if not (64 <= w <= 8000 and 64 <= h <= 8000):
        err.print(f"[red]error:[/red] {escape(f'--size {size}: give WIDTHxHEIGHT in pixels, 64-8000 each')}",
                  highlight=False)
        raise typer.Exit(2)
    return times, window, (w, h)


@app.command()
def theory(targets: List[Path] = typer.Argument(..., help="a case file (YAML), or run directories (with case.yaml, "
                                                "summary.json and probes.csv)"),
           out_dir: Optional[Path] = typer.Option(None, "--out", help="with a case: folder [default runs/<case name>_theory]"),
           set_: Optional[List[str]] = SetOption, end_time: Optional[float] = EndOption,
           stiffness: Optional[str] = typer.Option(None, "--stiffness", help="plane_strain (default) or beam"),
           beam_theory: Optional[str] = typer.Option(None, "--beam-theory", help="EB (default) or Timoshenko"),
           modes: Optional[int] = typer.Option(None, "--modes", help="number of dry modes [default 10]"),
           pressure_form: Optional[str] = typer.Option(None, "--pressure-form", help="gw (default), composite or outer"),
           modal_load: Optional[str] = typer.Option(None, "--modal-load",
                                                    help="outer (default, the published model) or gw (a study)"),
           after_wetting: Optional[str] = typer.Option(None, "--after-wetting",
                                                       help="stop (default) or frozen (E39, indicative)")) -> None:
    """Semi-analytical answer for the case's body: theory.csv (a run's probe columns) and theory.json.
    Given run directories, it writes them into each run and prints the run's errors against it."""
    sets = list(set_ or [])
    for name, value in (("stiffness", stiffness), ("beam_theory", beam_theory), ("modes", modes),
                        ("pressure_form", pressure_form), ("modal_load", modal_load), ("after_wetting", after_wetting)):
        if value is not None:
            sets.append(f"theory.{name}={value}")
    runs = [t for t in targets if t.is_dir()]
    if runs:
        if len(runs) != len(targets) or out_dir is not None or sets or end_time is not None:
            err.print("[red]error:[/red] give one case file (with any options), or run directories alone: a run's "
                      "theory is the one its case.yaml asks for, to its simulated time", highlight=False)
            raise typer.Exit(2)
        for run_dir in runs:
            _theory_beside(run_dir)
        return
    if len(targets) != 1:
        err.print("[red]error:[/red] " + escape(f"{[str(t) for t in targets]}: give one case file"), highlight=False)
        raise typer.Exit(2)
    loaded = _load(targets[0], sets, None, end_time)
    from ..analysis.hydroelastic import theory_for_case
    from ..analysis.hydroelastic.case_theory import reference_errors_of

    try:
        result = theory_for_case(loaded.case)
    except NoTheory as exc:
        err.print(f"[red]error:[/red] {escape(f'{loaded.path}: no theory for this case: {exc}')}", highlight=False)
        raise typer.Exit(2)
    errors = reference_errors_of(loaded, result)
    result.info["errors"] = errors
    target = out_dir if out_dir is not None else Path("runs") / f"{loaded.case.name}_theory"
    csv, js = result.write(target)
    err.print(escape(f"{result.info.get('label', result.model)}: {result.info.get('stop_reason')}; "
                     f"wrote {csv} and {js.name}"), highlight=False)
    _print_errors(errors)


def _theory_beside(run_dir: Path) -> None:
    """theory.csv / theory.json into a finished run and its errors against them, as a new run does."""
    import json

    from ..analysis.run_errors import theory_beside_run
    from ..case.loader import load_case

    for name in ("case.yaml", "summary.json", "probes.csv"):
        if not (run_dir / name).is_file():
            err.print(f"[red]error:[/red] {escape(f'{run_dir}: no {name} (not a run directory)')}", highlight=False)
            raise typer.Exit(2)
    summary = json.loads((run_dir / "summary.json").read_text())
    try:
        loaded = load_case(run_dir / "case.yaml")
    except CaseError as exc:
        err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(2)
    end = summary["simulated_time_s"] - (summary.get("first_contact_s") or 0.0)
    info, errors = theory_beside_run(loaded, run_dir, end, run_dir / "probes.csv")
    if not info["available"]:
        err.print(escape(f"{run_dir}: no theory for this case: {info['reason']}"), highlight=False)
        raise typer.Exit(2)
    err.print(escape(f"{run_dir}: {info['label']}: {info['stop_reason']}; wrote theory.csv and theory.json"),
              highlight=False)
    _print_errors(errors)


@app.command()
def compare(run_a: Path = typer.Argument(..., help="the run to check (e.g. refined)"),
            run_b: Path = typer.Argument(..., help="the run it should match (e.g. uniform at the fine spacing)"),
            column: Optional[List[str]] = typer.Option(None, "--column", help="probe column (repeatable) "
                                                       "[default every column both runs have]"),
            window: Optional[Tuple[float, float]] = typer.Option(None, "--window", help="time window START END [s]")) -> None:
    """Two runs of a case side by side: each probe's history A against B (relative L2), peaks, particles,
    wall time and each run's errors against the references, as markdown."""
    from ..studies.compare import compare_runs, markdown

    try:
        summaries, rows = compare_runs(run_a, run_b, list(column) if column else None, window)
    except CaseError as exc:
        err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(2)
    sys.stdout.write(markdown(run_a, run_b, summaries, rows))
