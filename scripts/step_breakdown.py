"""Where a run's wall time goes: each solver stage's total and per-step time (BENCHMARKS.md).

    .venv/bin/python scripts/step_breakdown.py CASE OUT [--set key=value ...]

Wraps the fluid solver's, the solid's and the coupling's stage methods with a timer and runs the
case as `wcsph-spim run` would (no field output); prints the stages by total time. The timers
cost well under 1 % of a step; a stage called inside another (the solid's advance inside the
body's) is counted in both.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from wcsph_spim.case.loader import load_case
from wcsph_spim.coupling import ElasticBody
from wcsph_spim.fluid.solver import FluidSolver
from wcsph_spim.runner import run_case
from wcsph_spim.solid.solver import ElasticSolid

STAGES = {
    FluidSolver: ("build_cell_list", "_pressures", "pair_rates", "extremes", "stable_dt",
                  "update_from_level_n", "sort_fluid_by_cell"),
    ElasticSolid: ("advance",),
    ElasticBody: ("place", "accept", "advance"),
}


def timed(cls, name: str, totals: dict) -> None:
    original = getattr(cls, name)
    key = f"{cls.__name__}.{name}"

    def wrapper(self, *args, **kwargs):
        start = time.perf_counter()
        try:
            return original(self, *args, **kwargs)
        finally:
            calls, seconds = totals.get(key, (0, 0.0))
            totals[key] = (calls + 1, seconds + time.perf_counter() - start)
    setattr(cls, name, wrapper)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--set", action="append", default=[], help="case overrides, as for `wcsph-spim run`")
    args = ap.parse_args()
    totals: dict = {}
    for cls, names in STAGES.items():
        for name in names:
            timed(cls, name, totals)
    loaded = load_case(args.case, ["output.field_interval_s=null"] + args.set)
    summary = run_case(loaded, args.out, overwrite=True).summary
    steps = summary["steps"]
    print(f"{summary['wall_time_s']:.1f} s wall, {steps} steps, {1e3 * summary['wall_time_s'] / steps:.2f} ms a step, "
          f"{summary['particles']['fluid']} fluid particles")
    for key, (calls, seconds) in sorted(totals.items(), key=lambda kv: -kv[1][1]):
        print(f"{key:32s} {calls:7d} calls {seconds:8.2f} s {1e3 * seconds / steps:8.2f} ms a step")


if __name__ == "__main__":
    main()
