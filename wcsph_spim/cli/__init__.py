"""Command line: `wcsph-spim run | validate | cases | plot | theory | compare | convergence | stability`.

Exit codes: 0 success; 1 (stability) a scenario blew up uncaught; 2 a case file, option or
checkpoint that cannot be used, or a run too large for the machine (nothing is written); 3 a run
stopped by a guard (outputs flushed, cause in summary.json); 130 stopped by SIGINT / SIGTERM after
a checkpoint.
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer
from rich.console import Console
from rich.markup import escape

from ..case.loader import LoadedCase, load_case
from ..case.shipped import locate_case, shipped_case_names
from ..errors import CaseError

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
    path = locate_case(case)
    try:
        loaded = load_case(path, overrides)
    except CaseError as exc:        # the shipped names help only when no case file was found
        hint = "" if path.exists() else f" (shipped cases, usable by name: {', '.join(shipped_case_names())})"
        err.print(f"[red]error:[/red] {escape(str(exc) + hint)}", highlight=False, soft_wrap=True)
        raise typer.Exit(2)
    for w in loaded.warnings:
        err.print(f"[yellow]warning:[/yellow] {escape(w)}", highlight=False, soft_wrap=True)
    return loaded


def _check_size(loaded: LoadedCase, allow_large: bool) -> None:
    """State the run's size before anything is allocated; refuse (exit 2) what the machine cannot hold."""
    from ..size import available_memory_bytes, estimate_size, format_bytes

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


# the commands register themselves on `app`
from . import results, runs, studies  # noqa: E402,F401
