"""`wcsph-spim validate | run | cases`: a case checked, run (or resumed), and the shipped cases listed."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer
from rich.markup import escape

from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..case.loader import load_case, resolved_yaml
from ..case.shipped import shipped_cases_dir
from ..errors import CaseError
from . import AllowLargeOption, DxOption, EndOption, SetOption, _check_size, _load, _print_errors, app, err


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
    from ..runner import earlier_run, run_case   # numba kernels load only when a run needs them

    target = out_dir if out_dir is not None else Path("runs") / loaded.case.name
    if resume is None and overwrite and earlier_run(target):       # without --overwrite run_case refuses it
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


def _resume_source(run_dir: Path, case: Optional[Path], sets, dx, out_dir):
    """The case file and overrides a run was started with (from its checkpoint)."""
    from ..io.checkpoint import FILE, read_checkpoint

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
def cases(directory: Optional[Path] = typer.Option(None, "--dir", help="folder of case files "
                                                   "[default the cases shipped with the package]"),
          fields: bool = typer.Option(False, "--fields", help="print instead every field a case file may set "
                                      "(meaning, unit, default, allowed range) as markdown")) -> None:
    """List the shipped cases (or those of --dir), one line each; or, with --fields, the case-file reference."""
    if fields:
        from ..case.field_reference import field_reference_markdown

        sys.stdout.write(field_reference_markdown())
        return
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
