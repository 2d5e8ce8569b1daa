"""Fluid-step throughput: the dam break at about 40,000 fluid particles, fixed number of steps.

    .venv/bin/python scripts/bench_fluid.py [--dx 0.007] [--steps 200] [--breakdown] [--evaluate]

Compiles (or loads the numba cache) and takes a few warm-up steps first, then times `--steps`
predictor-corrector steps and prints particle-steps per second (fluid particles x steps / s) and
particle-RHS-evaluations per second. `--breakdown` also times each kernel of one evaluation;
`--evaluate` the best of 5 x 40 whole rate evaluations (the least noisy figure on a shared machine).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numba

from wcsph_spim.case.loader import load_case
from wcsph_spim.fluid import equations as eq
from wcsph_spim.fluid.solver import FluidSolver, stable_dt
from wcsph_spim.scene import build_scene
from wcsph_spim.timeloop import TimeLoop

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.007, help="particle spacing [m]")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--breakdown", action="store_true")
    ap.add_argument("--evaluate", action="store_true", help="best of 5 x 40 whole rate evaluations")
    args = ap.parse_args()

    loaded = load_case(ROOT / "cases" / "dam_break.yaml", [f"discretisation.dx_m={args.dx}"])
    scene = build_scene(loaded.case)
    solver = FluidSolver(scene.params, scene.initial, len(scene.group_names), scene.domain, scene.solid_boxes)
    nf = solver.state.n_fluid
    cfl = loaded.case.time.cfl

    def steps(n: int) -> float:
        loop = TimeLoop(solver=solver, end_time_s=1e9, cfl=cfl, fixed_dt_s=None, sample_interval_s=1e9)
        start = time.perf_counter()
        t = 0.0
        for k in range(n):
            if k % loop.reorder_interval_steps == 0:
                solver.sort_fluid_by_cell()
            solver.evaluate()
            dt = stable_dt(solver, cfl)
            solver.level_n.save(solver.state)
            solver.update_from_level_n(0.5 * dt)
            solver.evaluate()
            solver.update_from_level_n(dt)
            t += dt
        return time.perf_counter() - start

    t0 = time.perf_counter()
    steps(3)
    warm = time.perf_counter() - t0
    wall = steps(args.steps)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"numba {numba.__version__} threads {numba.get_num_threads()} ({numba.threading_layer()})")
    print(f"dam break dx = {args.dx} m: {nf} fluid + {solver.state.n_dummy} dummy particles")
    print(f"warm-up (compile or cache load + 3 steps): {warm:.2f} s")
    print(f"{args.steps} steps in {wall:.3f} s: {1e3 * wall / args.steps:.2f} ms/step")
    print(f"particle-steps per second: {nf * args.steps / wall:.4g}")
    print(f"particle-RHS-evaluations per second: {2 * nf * args.steps / wall:.4g}")

    if args.evaluate:
        best = min(min(_timed(solver.evaluate) for _ in range(40)) for _ in range(5))
        print(f"one rate evaluation, best of 5 x 40: {1e3 * best:.3f} ms")

    if args.breakdown:
        s, r, p = solver.state, solver.rates, solver.params
        g = solver.grid
        parts = {
            "cell list": lambda: g.build(s.x, s.y, s.h),
            "fluid_pressure": lambda: eq.fluid_pressure(s.n_fluid, s.rho, r.kernel_sum, p.c0, p.rho0,
                                                        p.surface_threshold, s.p, r.free_surface),
            "dummy_pressure": lambda: eq.dummy_pressure(s.n_fluid, s.x, s.y, s.rho, s.p, s.h, p.c0,
                                                        p.rho0, p.gx, p.gy, s.dummy_ax, s.dummy_ay, *g.args()),
            "fluid_rates": solver.pair_rates,
            "update": lambda: solver.update_from_level_n(1e-9),
            "stable_dt": lambda: stable_dt(solver, cfl),
        }
        for name, fn in parts.items():
            fn()
            reps = 50
            start = time.perf_counter()
            for _ in range(reps):
                fn()
            print(f"  {name:16s} {1e3 * (time.perf_counter() - start) / reps:.3f} ms")


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
