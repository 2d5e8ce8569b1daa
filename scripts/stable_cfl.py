"""Largest stable CFL of each integrator (VALIDATION.md, "Integrators").

    .venv/bin/python scripts/stable_cfl.py [--case dam_break] [--dx 0.02] [--end-time 0.6] [--cfl 0.25 0.3 ...]

Runs the case at each CFL with each integrator (adaptive dt = CFL h / (c0 + |v|) with the force
criterion) and prints, per run, whether it completed or which guard stopped it, the steps, the rate
evaluations, the wall time and the errors against the case's references.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

from wcsph_spim.case.loader import load_case
from wcsph_spim.case.shipped import shipped_cases_dir
from wcsph_spim.integrators import INTEGRATORS
from wcsph_spim.runner import run_case


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam_break")
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--end-time", type=float, default=0.6)
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0])
    args = ap.parse_args()
    root = Path(tempfile.mkdtemp(prefix="stable_cfl_"))
    print(f"{args.case}, dx = {args.dx} m, to {args.end_time} s")
    print("| integrator | CFL | outcome | steps | evaluations | wall [s] | errors (relative L2) |")
    print("|---|---|---|---|---|---|---|")
    for name in INTEGRATORS:
        for cfl in args.cfl:
            loaded = load_case(shipped_cases_dir() / f"{args.case}.yaml", [
                f"discretisation.dx_m={args.dx}", f"time.end_time_s={args.end_time}", f"time.cfl={cfl}",
                f"time.integrator={name}", "output.field_interval_s=null", "output.checkpoint_interval_steps=null"])
            s = run_case(loaded, root / f"{name}_{cfl}").summary
            outcome = "stable" if s["status"] == "completed" else f"{s['cause']} at {s['simulated_time_s']:.3g} s"
            errors = ", ".join(f"{e['column']} {e['relative_l2']:.4f}" for e in s["errors"]
                               if e.get("relative_l2") is not None and e.get("source") != "theory")
            print(f"| {name} | {cfl:g} | {outcome} | {s['steps']} | {s['rhs_evaluations']} | "
                  f"{s['wall_time_s']:.1f} | {errors or '-'} |", flush=True)
    shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
