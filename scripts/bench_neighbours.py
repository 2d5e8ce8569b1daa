"""Neighbour search: the cell list the solver uses against a Verlet list with a skin (BENCHMARKS.md).

    .venv/bin/python scripts/bench_neighbours.py [--dx 0.007] [--steps 300] [--skin 0.1 0.2 0.3]

Runs the dam break `--steps` steps (predict-evaluate-correct) to a moving state, then times, best
of 5 x 20 calls: the production `fluid_rates` over cells of size h (5 x 5 window, the cell list
rebuilt at each evaluation), and the same pair arithmetic over a Verlet list of radius 2h + skin
(CSR, built from a cell list of that radius), with the list's build time apart. A Verlet list
pays when (build time) / (rebuild interval) + (list loop) < (cell build + cell loop); the list
must be rebuilt when the largest displacement since its build passes skin / 2, so the script also
prints the rebuild interval the run's own speeds and steps give.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

from wcsph_spim.case.loader import load_case
from wcsph_spim.fluid import equations as eq
from wcsph_spim.fluid.kernel import NORM_2D
from wcsph_spim.fluid.neighbours import CellGrid, particle_cells
from wcsph_spim.fluid.solver import FluidSolver
from wcsph_spim.integrators import PredictEvaluateCorrect
from wcsph_spim.scene import build_scene
from wcsph_spim.timeloop import TimeLoop

ROOT = Path(__file__).resolve().parent.parent


@njit(cache=True, parallel=True)
def count_within(n_fluid, x, y, radius, reach_of, ncx, ncy, cell_of, cell_start, sorted_index, counts):
    r2max = radius * radius
    for a in prange(n_fluid):
        k_count = 0
        y_lo, y_hi, x_lo, x_hi = particle_cells(cell_of[a], reach_of[a], ncx, ncy)
        for yy in range(y_lo, y_hi):
            for k in range(cell_start[yy * ncx + x_lo], cell_start[yy * ncx + x_hi]):
                b = sorted_index[k]
                dx = x[a] - x[b]
                dy = y[a] - y[b]
                if b != a and dx * dx + dy * dy < r2max:
                    k_count += 1
        counts[a] = k_count


@njit(cache=True, parallel=True)
def fill_within(n_fluid, x, y, radius, reach_of, ncx, ncy, cell_of, cell_start, sorted_index, start, nbr):
    r2max = radius * radius
    for a in prange(n_fluid):
        j = start[a]
        y_lo, y_hi, x_lo, x_hi = particle_cells(cell_of[a], reach_of[a], ncx, ncy)
        for yy in range(y_lo, y_hi):
            for k in range(cell_start[yy * ncx + x_lo], cell_start[yy * ncx + x_hi]):
                b = sorted_index[k]
                dx = x[a] - x[b]
                dy = y[a] - y[b]
                if b != a and dx * dx + dy * dy < r2max:
                    nbr[j] = b
                    j += 1


@njit(cache=True, parallel=True, error_model="numpy")
def rates_over_list(n_fluid, x, y, vx, vy, rho, p, mass, group, h, c0, rho0, alpha, delta, gx, gy,
                    start, nbr, ax, ay, drho, group_accel, kernel_sum):
    """fluid_rates' pair arithmetic over a neighbour list (benchmark only)."""
    r2max = 4.0 * h * h
    eps = 0.01 * h * h
    diffusion = delta * h * c0
    viscosity = alpha * h * c0
    hydrostatic = rho0 / (c0 * c0)
    inv_h = 1.0 / h
    w_norm = NORM_2D / (h * h)
    grad_norm = -5.0 * NORM_2D / (h * h * h * h)
    for a in prange(n_fluid):
        for g in range(group_accel.shape[1]):
            group_accel[a, g, 0] = 0.0
            group_accel[a, g, 1] = 0.0
        acc_x = 0.0
        acc_y = 0.0
        d_rho = 0.0
        rho_a = rho[a]
        k_sum = w_norm * mass[a] / rho_a
        p_rho2_a = p[a] / (rho_a * rho_a)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            dx = x[a] - x[b]
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= r2max:
                continue
            q = np.sqrt(r2) * inv_h
            t = 1.0 - 0.5 * q
            t3 = t * t * t
            vol_b = mass[b] / rho[b]
            k_sum += vol_b * w_norm * t3 * t * (2.0 * q + 1.0)
            f = grad_norm * t3
            gwx = f * dx
            gwy = f * dy
            dvx = vx[a] - vx[b]
            dvy = vy[a] - vy[b]
            inv_r2eps = 1.0 / (r2 + eps)
            d_rho += mass[b] * (dvx * gwx + dvy * gwy)
            if b < n_fluid:
                diff = rho_a - rho[b] - hydrostatic * (gx * dx + gy * dy)
                d_rho += diffusion * 2.0 * diff * (f * r2) * inv_r2eps * vol_b
            coeff = eq.pair_momentum_coeff(p_rho2_a, p[b] / (rho[b] * rho[b]), dvx * dx + dvy * dy,
                                           rho_a + rho[b], inv_r2eps, viscosity)
            fx = -mass[b] * coeff * gwx
            fy = -mass[b] * coeff * gwy
            acc_x += fx
            acc_y += fy
            if b >= n_fluid:
                group_accel[a, group[b], 0] += fx
                group_accel[a, group[b], 1] += fy
        ax[a] = acc_x + gx
        ay[a] = acc_y + gy
        drho[a] = d_rho
        kernel_sum[a] = k_sum


def best(fn, reps=20, rounds=5) -> float:
    out = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        out.append((time.perf_counter() - t0) / reps)
    return min(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.007)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--skin", type=float, nargs="+", default=[0.1, 0.2, 0.3], help="skin / h")
    args = ap.parse_args()
    loaded = load_case(ROOT / "cases" / "dam_break.yaml", [f"discretisation.dx_m={args.dx}"])
    scene = build_scene(loaded.case)
    solver = FluidSolver(scene.params, scene.initial, len(scene.group_names), scene.domain, scene.solid_boxes)
    loop = TimeLoop(solver=solver, end_time_s=1e9, cfl=loaded.case.time.cfl, fixed_dt_s=None, sample_interval_s=1e9,
                    integrator=PredictEvaluateCorrect())
    solver.sort_fluid_by_cell()
    loop.systems.evaluate()
    t0 = time.perf_counter()
    for _ in range(args.steps):
        loop._one_step(1e-12)
    print(f"dam break dx = {args.dx} m, {solver.state.n_fluid} fluid particles, state after {args.steps} steps "
          f"(t = {loop.t_s:.4g} s, {time.perf_counter() - t0:.1f} s)")
    s, r, p = solver.state, solver.rates, solver.params
    nf, h = s.n_fluid, p.h
    vmax = solver.extremes()[0]
    dt = solver.stable_dt(loop.cfl)
    cells = best(lambda: solver.grid.build(s.x, s.y, s.h))
    rates = best(solver.pair_rates)
    print(f"cell list (cells of h, 5 x 5): build {1e3 * cells:.3f} ms + fluid_rates {1e3 * rates:.3f} ms "
          f"= {1e3 * (cells + rates):.3f} ms per evaluation")
    ax, ay, drho, ks = (np.empty(nf) for _ in range(4))
    ga = np.empty_like(r.group_accel)
    for skin in args.skin:
        radius = 2.0 * h + skin * h
        grid = CellGrid.covering(*scene.domain, cell_size=radius / 2.0, n_particles=s.n, reach=2)
        counts = np.empty(nf, np.int64)
        holder = {}

        def build():
            grid.build(s.x, s.y)
            count_within(nf, s.x, s.y, radius, *grid.args(), counts)
            start = np.zeros(nf + 1, np.int64)
            np.cumsum(counts, out=start[1:])
            nbr = np.empty(start[-1], np.int64)
            fill_within(nf, s.x, s.y, radius, *grid.args(), start, nbr)
            holder["start"], holder["nbr"] = start, nbr

        build()
        t_build = best(build, reps=5)
        t_loop = best(lambda: rates_over_list(nf, s.x, s.y, s.vx, s.vy, s.rho, s.p, s.mass, s.group, h, p.c0, p.rho0,
                                              p.alpha, p.delta, p.gx, p.gy, holder["start"], holder["nbr"],
                                              ax, ay, drho, ga, ks))
        np.testing.assert_allclose(ax, r.ax, rtol=1e-9, atol=1e-9 * np.abs(r.ax).max())
        interval = 0.5 * skin * h / max(vmax * dt, 1e-300)
        per_eval = t_loop + t_build / max(interval, 1.0)
        print(f"Verlet list, skin {skin:g} h: {holder['nbr'].size / nf:.1f} entries per particle; build "
              f"{1e3 * t_build:.3f} ms, loop {1e3 * t_loop:.3f} ms; rebuild every {interval:.1f} steps at "
              f"v_max = {vmax:.2f} m/s, dt = {dt:.3g} s: {1e3 * per_eval:.3f} ms per evaluation "
              f"({per_eval / (cells + rates):.2f} x the cell list)")


if __name__ == "__main__":
    main()
