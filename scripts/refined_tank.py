"""The still tank with a refined box: pressure probes against rho g depth, kinetic energy, and how
far particles go past the region of their own spacing (VALIDATION.md, "Resolution where the slam is").

    .venv/bin/python scripts/refined_tank.py OUT --fine-dx 0.01 [--coarse-dx 0.02] [--relax-sweeps 150]

--fine-dx equal to --coarse-dx runs the uniform tank with the same probes. --relax-sweeps moves the
water near the level interfaces towards sum_b V_b grad W_ab = 0 before the run (dr = -0.05 h^2
sum_b V_b grad_a W_ab, the pair's coarser h, walls and free surface rows held), the hydrostatic
density and pressure then set at the new positions.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import h5py
import numpy as np
from scipy.spatial import cKDTree

import wcsph_spim.runner as runner
from wcsph_spim.case.loader import load_case
from wcsph_spim.fluid.kernel import NORM_2D
from wcsph_spim.io.probes_csv import read_probe_csv

BOX = (0.3, 0.7)
PROBES = [("bottom", 0.5, 0.02), ("depth_0p75m", 0.5, 0.25), ("depth_0p50m", 0.5, 0.5), ("depth_0p25m", 0.5, 0.75),
          ("box_below", 0.5, 0.3), ("box_above", 0.5, 0.7), ("box_side", 0.3, 0.5), ("box_inside", 0.5, 0.35)]


def zeroth_order_sum(x, y, h, vol):
    """sum_b V_b grad_a W_ab (pair h the coarser) for every particle, all pairs from a k-d tree."""
    i, j = cKDTree(np.column_stack([x, y])).query_pairs(2.0 * h.max(), output_type="ndarray").T
    dx, dy = x[i] - x[j], y[i] - y[j]
    hab = np.maximum(h[i], h[j])
    q = np.hypot(dx, dy) / hab
    ok = q < 2.0
    i, j, dx, dy, q, hab = i[ok], j[ok], dx[ok], dy[ok], q[ok], hab[ok]
    f = -5.0 * NORM_2D / hab ** 4 * (1 - 0.5 * q) ** 3
    zx, zy = np.zeros(x.size), np.zeros(x.size)
    np.add.at(zx, i, vol[j] * f * dx)
    np.add.at(zy, i, vol[j] * f * dy)
    np.add.at(zx, j, -vol[i] * f * dx)
    np.add.at(zy, j, -vol[i] * f * dy)
    return zx, zy


def relaxed_build(sweeps: int, surface_m: float, coarse_dx: float):
    original = runner._build

    def build(loaded):
        scene, probes, solver = original(loaded)
        s, res = scene.initial, scene.resolution
        nf = s.n_fluid
        b = res.boxes[0]
        d = np.maximum.reduce([b.x_min_m - s.x, s.x - b.x_max_m, b.y_min_m - s.y, s.y - b.y_max_m])
        edges = np.array([0.0] + list(np.cumsum(b.band_widths_m)))
        support = 2 * res.h_ratio * coarse_dx
        near = np.min(np.abs(d[:, None] - edges[None, :]), axis=1) < 2 * support
        movable = (np.arange(s.n) < nf) & near & (s.y < surface_m - support)
        vol = s.mass / loaded.case.fluid.density_kg_per_m3
        for _ in range(sweeps):
            zx, zy = zeroth_order_sum(s.x, s.y, s.h, vol)
            s.x[movable] -= (0.05 * s.h ** 2 * zx)[movable]
            s.y[movable] -= (0.05 * s.h ** 2 * zy)[movable]
        f = loaded.case.fluid
        depth = surface_m - s.y[:nf]
        s.p[:nf] = f.density_kg_per_m3 * f.gravity_m_per_s2 * depth
        s.rho[:nf] = f.density_kg_per_m3 + s.p[:nf] / f.sound_speed_m_per_s ** 2
        return scene, probes, solver
    return build


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--fine-dx", type=float, required=True)
    ap.add_argument("--coarse-dx", type=float, default=0.02)
    ap.add_argument("--relax-sweeps", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], help="further case overrides")
    ap.add_argument("--analyse-only", action="store_true", help="read the run already in OUT")
    args = ap.parse_args()
    probes = ", ".join(f"{{kind: pressure, name: {n}, x_m: {x}, y_m: {y}}}" for n, x, y in PROBES)
    overrides = [f"discretisation.dx_m={args.coarse_dx}", "output.field_interval_s=0.5",
                 f"probes=[{{kind: kinetic_energy, name: fluid}}, {probes}]"]
    if args.fine_dx < args.coarse_dx:
        overrides.append(f"discretisation.refinement=[{{dx_m: {args.fine_dx}, x_min_m: {BOX[0]}, x_max_m: {BOX[1]}, "
                         f"y_min_m: {BOX[0]}, y_max_m: {BOX[1]}, band_supports: 4}}]")
    loaded = load_case(Path(__file__).resolve().parents[1] / "cases" / "hydrostatic_tank.yaml", overrides + args.set)
    surface = loaded.case.still_water_level_m
    if args.relax_sweeps and loaded.case.discretisation.refinement:
        runner._build = relaxed_build(args.relax_sweeps, surface, args.coarse_dx)
    if args.analyse_only:                 # the run in OUT, as it is
        s = json.loads((args.out / "summary.json").read_text())
    else:
        s = runner.run_case(loaded, args.out, overwrite=True).summary
    history = read_probe_csv(args.out / "probes.csv")
    settled = history["time_s"] >= 4.0
    f = loaded.case.fluid
    print(" ".join(f"{n} {history[f'{n}_pressure_Pa'][settled].mean() / (f.density_kg_per_m3 * f.gravity_m_per_s2 * (surface - y)):.4f}"
                   for n, _, y in PROBES))
    ke = history["fluid_kinetic_energy_J_per_m"]
    print(f"KE at the end {ke[-1]:.3e} J/m (peak {ke.max():.3e}); {s['fluid_particles_by_spacing_m']}; "
          f"{s['wall_time_s']:.1f} s; penetrations {s['wall_penetrations']}; {s['status']}")
    if not loaded.case.discretisation.refinement:
        return
    from wcsph_spim.resolution import Resolution
    d = loaded.case.discretisation
    box = Resolution.build(d.dx_m, d.smoothing_length_ratio, d.refinement).boxes[0]
    edges = np.array([-np.inf, 0.0] + list(np.cumsum(box.band_widths_m)) + [np.inf])
    with h5py.File(args.out / "fields.h5") as h5:
        frames = sorted(k for k in h5 if k.startswith("frame_"))
        times, positions, spacings = [], [], []
        for k in frames:
            g = h5[k]
            fluid = g["kind"][:] == 0
            order = np.argsort(g["particle_id"][:][fluid])
            positions.append(g["position_m"][:][fluid][order][:, :2])
            times.append(float(g.attrs["time_s"]))
            spacings.append(g["smoothing_length_m"][:][fluid][order] / d.smoothing_length_ratio)
    finest = d.dx_m / 2 ** box.levels

    def past(p, spacing=None):
        """How far each particle lies beyond the region of its own level [m]."""
        level = np.round(np.log2((spacings[-1] if spacing is None else spacing) / finest)).astype(int)
        lo, hi = edges[level], edges[level + 1]
        d_ = np.maximum.reduce([box.x_min_m - p[:, 0], p[:, 0] - box.x_max_m, box.y_min_m - p[:, 1], p[:, 1] - box.y_max_m])
        return np.maximum(np.maximum(lo - d_, d_ - hi), 0.0)
    if d.split_merge is not None:      # particles come and go: at each frame, how far any lies off its level
        worst = max(float(past(p, sp).max()) for p, sp in zip(positions, spacings))
        off = [int(np.count_nonzero(past(p, sp) > 0.25 * d.dx_m)) for p, sp in zip(positions, spacings)]
        print(f"split/merge: furthest any particle lies past its level's region at a frame {worst / d.dx_m:.3f} "
              f"coarse dx; particles beyond dx/4 per frame {off}")
        return
    for start in (0, len(times) // 2):
        gone = max(float((past(p) - past(positions[start])).max()) for p in positions[start + 1:])
        print(f"from t = {times[start]:.1f} s: furthest past its level's region {gone / d.dx_m:.3f} coarse dx")


if __name__ == "__main__":
    main()
