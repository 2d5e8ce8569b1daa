"""Command line: `wcsph-spim run | validate | cases | plot | convergence | theory | stability`.

Exit codes: 0 success; 1 (stability) a scenario blew up uncaught; 2 a case file, option or
checkpoint that cannot be used, or a run too large for the machine (nothing is written); 3 a run
stopped by a guard (outputs flushed, cause in summary.json); 130 stopped by SIGINT / SIGTERM after
a checkpoint.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from .case.loader import LoadedCase, load_case, resolved_yaml
from .case.shipped import locate_case, shipped_case_names, shipped_cases_dir
from .errors import CaseError, NoTheory

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Water entry of rigid and elastic bodies: WCSPH fluid coupled with an ES-PIM solid.")
err = Console(stderr=True)


SetOption = typer.Option(None, "--set", help="override a case field: dotted.path=value (repeatable)")
DxOption = typer.Option(None, "--dx", help="particle spacing dx [m] (same as --set discretisation.dx_m=...)")
EndOption = typer.Option(None, "--end-time", help="simulated end time [s] (same as --set time.end_time_s=...)")
AllowLargeOption = typer.Option(False, "--allow-large", help="go on when the estimated memory exceeds what this "
                                "machine has available")


def _load(case: Path, sets: Optional[List[str]], dx: Optional[float], end_time: Optional[float]) -> LoadedCase:
    overrides = list(sets or [])
    if dx is not None:
        overrides.append(f"discretisation.dx_m={dx!r}")
    if end_time is not None:
        overrides.append(f"time.end_time_s={end_time!r}")
    try:
        loaded = load_case(locate_case(case), overrides)
    except CaseError as exc:
        hint = "" if case.exists() else f" (shipped cases, usable by name: {', '.join(shipped_case_names())})"
        err.print(f"[red]error:[/red] {escape(str(exc) + hint)}", highlight=False, soft_wrap=True)
        raise typer.Exit(2)
    for w in loaded.warnings:
        err.print(f"[yellow]warning:[/yellow] {escape(w)}", highlight=False, soft_wrap=True)
    return loaded


def _check_size(loaded: LoadedCase, allow_large: bool) -> None:
    """State the run's size before anything is allocated; refuse (exit 2) what the machine cannot hold."""
    from .case.size import available_memory_bytes, estimate_size, format_bytes

    size = estimate_size(loaded.case)
    available = available_memory_bytes()
    err.print(escape(f"size: {size.describe()}"
                     + (f" ({format_bytes(available)} available)" if available is not None else "")), highlight=False)
    if available is not None and size.memory_bytes > available and not allow_large:
        err.print("[red]error:[/red] " + escape(
            f"{loaded.path}: discretisation.dx_m = {loaded.case.discretisation.dx_m:g} m: the run needs about "
            f"{format_bytes(size.memory_bytes)} for {size.particles:,} particles, more than the "
            f"{format_bytes(available)} this machine has available; use a coarser dx, or --allow-large to insist"),
            highlight=False, soft_wrap=True)
        raise typer.Exit(2)


@app.command()
def validate(case: Path = typer.Argument(..., help="case file (YAML)"),
             set_: Optional[List[str]] = SetOption, dx: Optional[float] = DxOption,
             end_time: Optional[float] = EndOption, allow_large: bool = AllowLargeOption) -> None:
    """Print the fully resolved case (defaults filled) and its size, or its errors (exit 2)."""
    loaded = _load(case, set_, dx, end_time)
    _check_size(loaded, allow_large)
    sys.stdout.write(resolved_yaml(loaded.case))


@app.command()
def run(case: Optional[Path] = typer.Argument(None, help="case file (YAML); with --resume, default the run's own"),
        out_dir: Optional[Path] = typer.Option(None, "--out", help="run directory [default runs/<case name>]"),
        set_: Optional[List[str]] = SetOption, dx: Optional[float] = DxOption,
        end_time: Optional[float] = EndOption,
        resume: Optional[Path] = typer.Option(None, "--resume", help="continue the run in this directory from its "
                                              "last checkpoint (only --end-time may change)"),
        overwrite: bool = typer.Option(False, "--overwrite", help="replace an earlier run in the output folder"),
        allow_large: bool = AllowLargeOption,
        quiet: bool = typer.Option(False, "--quiet", help="no progress bar")) -> None:
    """Run a case and write case.yaml, probes.csv, fields.xdmf/.h5 and summary.json."""
    if resume is not None:
        case, set_, out_dir = _resume_source(resume, case, set_, dx, out_dir)
    elif case is None:
        err.print("[red]error:[/red] give a case file, or --resume RUN_DIR", highlight=False)
        raise typer.Exit(2)
    loaded = _load(case, set_, dx, end_time)
    _check_size(loaded, allow_large)
    from .runner import earlier_run, run_case   # numba kernels load only when a run needs them

    target = out_dir if out_dir is not None else Path("runs") / loaded.case.name
    if resume is None and earlier_run(target):
        if not overwrite:
            err.print("[red]error:[/red] " + escape(
                f"{target} holds an earlier run ({', '.join(earlier_run(target))}): give --overwrite to replace it, "
                f"--resume {target} to continue it, or another --out"), highlight=False, soft_wrap=True)
            raise typer.Exit(2)
        err.print(escape(f"replacing the earlier run in {target} (--overwrite)"), highlight=False)
    end = loaded.case.time.end_time_s
    show = not quiet and sys.stderr.isatty()
    with Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                  TextColumn("t = {task.fields[t_ms]:.4g} / {task.fields[end_ms]:.4g} ms"),
                  TextColumn("step {task.fields[step]}"), TimeElapsedColumn(), TextColumn("ETA"),
                  TimeRemainingColumn(), console=err, disable=not show, transient=False) as bar:
        task = bar.add_task(loaded.case.name, total=end, t_ms=0.0, end_ms=end * 1e3, step=0)

        def progress(t_s: float, step: int) -> None:
            bar.update(task, completed=t_s, t_ms=t_s * 1e3, step=step)

        try:
            result = run_case(loaded, target, progress=progress, resume=resume is not None, overwrite=overwrite)
        except CaseError as exc:
            err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False, soft_wrap=True)
            raise typer.Exit(2)
    s = result.summary
    parts = [f"{s['steps']} steps, {s['simulated_time_s']:.6g} s simulated in {s['wall_time_s']:.1f} s wall"]
    if "particles" in s:
        levels = s.get("fluid_particles_by_spacing_m", {})
        graded = f" ({', '.join(f'{n} at dx {dx} m' for dx, n in levels.items())})" if len(levels) > 1 else ""
        parts.append(f"{s['particles']['fluid']} fluid{graded} + {s['particles']['dummy']} dummy particles, "
                     f"max |rho-rho0|/rho0 = {s['max_density_deviation']:.3g}")
    if "split_merge" in s:
        sm = s["split_merge"]
        parts.append(f"{sm['splits']} splits, {sm['merges']} merges (largest relative change of mass "
                     f"{sm['max_mass_change_per_pass']:.1g}, of momentum {sm['max_momentum_change_per_pass']:.1g})")
    for solid in s.get("solids", []):
        parts.append(f"solid {solid['name']}: {solid['nodes']} nodes, <= {solid['max_substeps_per_step']} substeps")
    err.print(escape(f"{s['status']}: " + "; ".join(parts) + f"; output in {target}"), highlight=False)
    _print_errors(s["errors"])
    if not result.completed:
        err.print(f"[red]stopped:[/red] {escape(str(s['cause']))}: {escape(str(s['message']))}", highlight=False)
        raise typer.Exit(130 if s["status"] == "interrupted" else 3)


def _print_errors(errors: list[dict]) -> None:
    """One line per error measure; where there is none, why (coverage note of analysis.reference)."""
    for e in errors:
        note = f" ({e['note']})" if e.get("note") else ""
        if "height_simulated" in e:          # a profile's peak (analysis.surface_profile)
            err.print(escape(f"  {e['column']} vs {e['reference']}: Cp {e['peak_simulated']:.4g} against "
                             f"{e['peak_reference']:.4g} ({e['peak_relative_error']:+.1%}) at z/(Vt) "
                             f"{e['height_simulated']:.4g} against {e['height_reference']:.4g} "
                             f"({e['height_relative_error']:+.1%}){note}"), highlight=False)
            continue
        l2 = e["relative_l2"]
        value = f"{l2:.3g}" if l2 is not None and l2 == l2 else "n/a"
        err.print(escape(f"  {e['column']} vs {e['reference']}: relative L2 = {value}{note}"), highlight=False)


def _resume_source(run_dir: Path, case: Optional[Path], sets, dx, out_dir):
    """The case file and overrides a run was started with (from its checkpoint)."""
    from .io.checkpoint import FILE, read_checkpoint

    if not (run_dir / FILE).is_file():
        err.print(f"[red]error:[/red] {escape(f'--resume {run_dir}: no {FILE} there (nothing to resume)')}",
                  highlight=False)
        raise typer.Exit(2)
    if sets or dx is not None or (out_dir is not None and out_dir != run_dir):
        err.print("[red]error:[/red] --resume takes the case as it was; only --end-time may change", highlight=False)
        raise typer.Exit(2)
    try:
        meta = read_checkpoint(run_dir)["meta"]
        return (case or Path(meta["case_file"])), list(meta["overrides"]), run_dir
    except CaseError as exc:
        err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(2)
    except (KeyError, TypeError):
        err.print(f"[red]error:[/red] {escape(f'{run_dir / FILE}: its meta data lack the case file and overrides')}",
                  highlight=False)
        raise typer.Exit(2)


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
    from .analysis.plots import plot_runs, plot_surfaces
    from .io.probes_csv import read_probe_csv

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
    from .analysis.snapshots import SnapshotRenderer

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
    from .analysis.snapshots import parse_times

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
def convergence(case: Path = typer.Argument(..., help="case file (YAML)"),
                dx: Optional[List[float]] = typer.Option(None, "--dx", help="particle spacing [m] (repeatable)"),
                fine_dx: Optional[List[float]] = typer.Option(
                    None, "--fine-dx", help="fine spacing of every refinement box [m] (repeatable; the case's dx kept)"),
                cfl: Optional[List[float]] = typer.Option(None, "--cfl", help="adaptive step with this CFL (repeatable)"),
                dt: Optional[List[float]] = typer.Option(None, "--dt", help="fixed time step [s] (repeatable)"),
                set_: Optional[List[str]] = SetOption, end_time: Optional[float] = EndOption,
                jobs: int = typer.Option(1, "--jobs", min=1, help="runs in parallel local processes"),
                scheduler: Optional[str] = typer.Option(None, "--scheduler", help="address of a Dask distributed "
                                                        "scheduler to send the runs to (extra: wcsph-spim[dask])"),
                out_dir: Optional[Path] = typer.Option(None, "--out", help="sweep folder [default runs/<case>_convergence]")) -> None:
    """Sweep dx and the time-step policy; tabulate error against run time (skips finished runs)."""
    from .analysis import convergence as cv

    policies = [f"cfl={c:g}" for c in (cfl or [])] + [f"dt={d:g}" for d in (dt or [])]
    sets = list(set_ or []) + ([f"time.end_time_s={end_time!r}"] if end_time is not None else [])
    if bool(dx) == bool(fine_dx):
        err.print("[red]error:[/red] give --dx (the spacing) or --fine-dx (the refinement boxes' fine spacing), "
                  "one of the two", highlight=False)
        raise typer.Exit(2)
    fields = ("discretisation.dx_m",)
    if fine_dx:
        boxes = len(_load(case, sets, None, None).case.discretisation.refinement)
        if not boxes:
            err.print(escape(f"error: {case}: --fine-dx sweeps discretisation.refinement[].dx_m, and the case "
                             f"has no refinement box"), highlight=False)
            raise typer.Exit(2)
        fields = cv.refinement_fields(boxes)
    spacings = list(dx or fine_dx)
    for d in spacings:
        loaded = _load(case, sets + [f"{f}={d!r}" for f in fields], None, None)   # validate every run first
    target = out_dir if out_dir is not None else Path("runs") / f"{loaded.case.name}_convergence"
    target.mkdir(parents=True, exist_ok=True)
    runs = cv.plan(loaded.path.resolve(), spacings, list(cfl or []), list(dt or []), sets, target, fields)
    kind = "fine dx" if fine_dx else "dx"
    err.print(escape(f"{len(runs)} runs ({len(spacings)} {kind} x {max(len(policies), 1)} step policies) in {target}"),
              highlight=False)
    summaries = cv.run_sweep(runs, jobs=jobs, scheduler=scheduler, log=lambda m: err.print(escape(m), highlight=False))
    header, rows, notes = cv.tabulate(summaries, runs)
    cv.write_tables(target, header, rows, notes)
    cv.plot_error_vs_runtime(target, header, rows)
    err.print(escape(f"wrote {target / 'convergence.csv'}, convergence.md, error_vs_runtime.png"), highlight=False)


@app.command()
def theory(case: Path = typer.Argument(..., help="case file (YAML)"),
           out_dir: Optional[Path] = typer.Option(None, "--out", help="folder [default runs/<case name>_theory]"),
           set_: Optional[List[str]] = SetOption, end_time: Optional[float] = EndOption,
           stiffness: Optional[str] = typer.Option(None, "--stiffness", help="plane_strain (default) or beam"),
           beam_theory: Optional[str] = typer.Option(None, "--beam-theory", help="EB (default) or Timoshenko"),
           modes: Optional[int] = typer.Option(None, "--modes", help="number of dry modes [default 10]"),
           pressure_form: Optional[str] = typer.Option(None, "--pressure-form", help="gw (default), composite or outer"),
           modal_load: Optional[str] = typer.Option(None, "--modal-load",
                                                    help="outer (default, the published model) or gw (a study)"),
           after_wetting: Optional[str] = typer.Option(None, "--after-wetting",
                                                       help="stop (default) or frozen (E39, indicative)")) -> None:
    """Semi-analytical answer for the case's body: theory.csv (a run's probe columns) and theory.json."""
    sets = list(set_ or [])
    for name, value in (("stiffness", stiffness), ("beam_theory", beam_theory), ("modes", modes),
                        ("pressure_form", pressure_form), ("modal_load", modal_load), ("after_wetting", after_wetting)):
        if value is not None:
            sets.append(f"theory.{name}={value}")
    loaded = _load(case, sets, None, end_time)
    from .analysis.hydroelastic import theory_for_case
    from .analysis.hydroelastic.case_theory import reference_errors_of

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


@app.command()
def stability(out_dir: Path = typer.Option(Path("runs") / "stability", "--out", help="folder for the runs and tables"),
              only: Optional[List[str]] = typer.Option(None, "--only", help="run just these scenarios (repeatable)")) -> None:
    """Run the built-in matrix of stiff and extreme scenarios; write stability.csv and stability.md."""
    from .analysis import stability as st

    matrix = st.scenarios()
    names = [s.name for s in matrix]
    for name in only or []:
        if name not in names:
            err.print("[red]error:[/red] " + escape(f"--only {name}: no such scenario; they are {names}"), highlight=False)
            raise typer.Exit(2)
    rows = []
    for sc in matrix:
        if only and sc.name not in only:
            continue
        err.print(escape(f"{sc.name}: {sc.change} ..."), highlight=False)
        row = st.run_scenario(sc, shipped_cases_dir(), out_dir)
        rows.append(row)
        err.print(escape(f"  -> {row['outcome']} ({row['wall_time_s']:.1f} s)"), highlight=False)
    csv_path, md_path = st.write_tables(rows, out_dir)
    sys.stdout.write(md_path.read_text())
    err.print(escape(f"wrote {csv_path} and {md_path.name}"), highlight=False)
    problems = st.failures(rows)
    for p in problems:
        err.print(f"[red]failure:[/red] {escape(p)}", highlight=False)
    if problems:
        raise typer.Exit(1)


@app.command()
def cases(directory: Optional[Path] = typer.Option(None, "--dir", help="folder of case files "
                                                   "[default the cases shipped with the package]")) -> None:
    """List the shipped cases (or those of --dir), one line each."""
    directory = directory if directory is not None else shipped_cases_dir()
    files = sorted(directory.glob("*.yaml"))
    if not files:
        err.print(escape(f"no case files in {directory}"), highlight=False)
        raise typer.Exit(2)
    width = max(len(f.stem) for f in files)
    for f in files:
        try:
            loaded = load_case(f)
            line = loaded.case.description
        except CaseError as exc:
            line = f"INVALID: {str(exc).splitlines()[0]}"
        sys.stdout.write(f"{f.stem:<{width}}  {line}\n")


if __name__ == "__main__":   # pragma: no cover
    app()
