"""`wcsph-spim convergence | stability`: sweeps of runs, each a normal run in its own folder."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer
from rich.markup import escape

from ..case.shipped import shipped_cases_dir
from . import EndOption, SetOption, _load, app, err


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
    from ..studies import convergence as cv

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
def stability(out_dir: Path = typer.Option(Path("runs") / "stability", "--out", help="folder for the runs and tables"),
              only: Optional[List[str]] = typer.Option(None, "--only", help="run just these scenarios (repeatable)")) -> None:
    """Run the built-in matrix of stiff and extreme scenarios; write stability.csv and stability.md."""
    from ..studies import stability as st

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
