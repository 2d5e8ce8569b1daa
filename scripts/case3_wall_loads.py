"""Case 3: where the fluid's load on the right plate goes, frame by frame, beside the theory.

    .venv/bin/python scripts/case3_wall_loads.py runs/scolan_conv/dx0.01_cfl0.25 [--bin 0.05]

For each field frame of a finished `scolan_wedge` run, in bins of horizontal distance from the keel:
- `load`: the normal fluid load the plate's nodes receive (the pairwise reactions the coupling
  passes on, recomputed from the frame), per unit plate length [MPa];
- `probe`: the Shepard fluid pressure at the fluid's wall at the bin centre, what a
  `solid_pressure` probe reads there [MPa];
- `theory`: the hydroelastic Wagner theory's composite pressure, averaged over the bin [MPa];
and, for the fluid particles of the first row along the plate (0.1 < x < 0.25 m), their kernel sum
split into its fluid and wall parts and their distance from the outer node row (the lattice puts
them (s + dx)/2 from it). The fluid particles' masses are taken as rho0 dx^2 (the frames do not
store them; the hydrostatic part is 1e-5 of it).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import h5py
import numpy as np
from scipy.spatial import cKDTree

from wcsph_spim.analysis.hydroelastic.case_theory import elastic_theory
from wcsph_spim.case.loader import load_case
from wcsph_spim.case.schema import SolidPressureProbe
from wcsph_spim.fluid.equations import dummy_fluid_forces
from wcsph_spim.fluid import equations as eq
from wcsph_spim.fluid.neighbours import CellGrid
from wcsph_spim.scene import build_scene


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="run directory with case.yaml and fields.h5")
    ap.add_argument("--bin", type=float, default=0.05, help="bin width [m]")
    args = ap.parse_args()
    loaded = load_case(args.run / "case.yaml")
    case = loaded.case
    scene = build_scene(case, loaded.directory)
    params, state, body = scene.params, scene.initial, scene.elastic[0]
    nf, dx, s = state.n_fluid, params.dx, body.body.node_spacing
    beta = math.radians(case.solids[0].mesh.deadrise_deg)
    inward = np.array([-math.sin(beta), math.cos(beta)])          # right plate, into the solid

    edges = np.arange(0.0, 0.6 + 1e-9, args.bin)
    centres = 0.5 * (edges[:-1] + edges[1:])
    samples = np.linspace(0.0, 1.0, 6)[:-1] + 0.1                  # five points in each bin
    points = (edges[:-1, None] + args.bin * samples[None, :]).ravel()
    probes = [SolidPressureProbe(kind="solid_pressure", name=f"Q{i}", solid=case.solids[0].name,
                                 x_m=float(x), y_m=float(x * math.tan(beta))) for i, x in enumerate(points)]
    theory = elastic_theory(case.model_copy(update={"probes": probes}))
    t_theory = theory.columns["time_s"]

    grid = CellGrid.covering(*scene.domain, cell_size=2.0 * params.h, n_particles=state.n)
    mass = state.mass.copy()
    mass[:nf] = params.rho0 * dx * dx
    loads = np.zeros((body.stop - body.start, 2))
    with h5py.File(args.run / "fields.h5", "r") as h5:
        frames = sorted((float(h5[k].attrs["time_s"]), k) for k in h5 if k.startswith("frame"))
        for t, key in frames:
            if t <= 0.0:
                continue
            g = h5[key]
            pos, vel = g["position_m"][:, :2], g["velocity_m_per_s"][:, :2]
            x, y = np.ascontiguousarray(pos[:, 0]), np.ascontiguousarray(pos[:, 1])
            vx, vy = np.ascontiguousarray(vel[:, 0]), np.ascontiguousarray(vel[:, 1])
            rho, p = g["density_kg_per_m3"][:].copy(), g["pressure_Pa"][:].copy()
            grid.build(x, y)
            dummy_fluid_forces(body.start, body.stop, nf, x, y, vx, vy, rho, p, mass, np.full(x.size, params.h),
                              params.h, params.c0, params.alpha, *grid.args(), loads)
            nx, ny = x[body.start:body.stop], y[body.start:body.stop]
            normal = loads @ inward
            right = nx > 0.0
            which = np.digitize(nx, edges) - 1
            plate_length = args.bin / math.cos(beta)
            load = np.array([normal[right & (which == k)].sum() for k in range(centres.size)]) / plate_length
            # the fluid's wall: s/2 outside the lowest node near the bin centre, along the outward normal
            wall = np.array([[c, ny[right & (np.abs(nx - c) < s)].min()] for c in centres]) - 0.5 * s * inward
            probe = np.zeros(centres.size)
            eq.shepard_fluid_pressure(wall[:, 0].copy(), wall[:, 1].copy(), np.full(centres.size, params.h), nf, x, y,
                                      p, *grid.point_args(), probe)
            th = np.array([np.interp(t, t_theory, theory.columns[f"Q{i}_pressure_Pa"]) for i in range(points.size)])
            th = th.reshape(centres.size, samples.size).mean(axis=1)
            print(f"t = {t * 1e3:.2f} ms   bins from x = 0 by {args.bin:g} m   "
                  f"(plate load {load.sum() * plate_length / 1e3:.0f} kN/m; probe pressure x length "
                  f"{probe.sum() * plate_length / 1e3:.0f})")
            for label, row in (("load  ", load), ("probe ", probe), ("theory", th)):
                print(f"   {label} [MPa]", " ".join(f"{v / 1e6:5.1f}" for v in row))
            first_row(pos, rho, g["kind"][:], body, s, dx, params.h, inward)


def first_row(pos, rho, kind, body, s, dx, h, inward) -> None:
    from wcsph_spim.fluid.kernel import wendland_w
    fluid = kind == 0
    nodes = pos[body.start:body.stop]
    volume = np.where(fluid, 1000.0 * dx * dx / rho, 0.0)
    volume[body.start:body.stop] = s * s
    d, _ = cKDTree(nodes).query(pos[:body.start])
    row = np.flatnonzero(fluid[:body.start] & (d < 0.5 * (s + dx) + 0.6 * dx)
                         & (pos[:body.start, 0] > 0.1) & (pos[:body.start, 0] < 0.25))
    if row.size == 0:
        return
    tree = cKDTree(pos)
    parts, standoff = [], []
    for a in row:
        nb = np.array(tree.query_ball_point(pos[a], 2.0 * h))
        w = np.array([wendland_w(r, h) for r in np.linalg.norm(pos[nb] - pos[a], axis=1)]) * volume[nb]
        solid = (nb >= body.start) & (nb < body.stop)
        parts.append((w[~solid & fluid[nb]].sum(), w[solid].sum()))
        standoff.append(((pos[nb[solid]] - pos[a]) @ inward).min())   # nodes within 2h
    fluid_part, wall_part = np.mean(parts, axis=0)
    print(f"   first row, 0.1 < x < 0.25 m ({row.size} particles): kernel sum {fluid_part + wall_part:.3f} = "
          f"fluid {fluid_part:.3f} + wall {wall_part:.3f}; {np.mean(standoff) / dx:.2f} dx from the outer nodes "
          f"(lattice: {0.5 * (s + dx) / dx:.2f} dx)")


if __name__ == "__main__":
    main()
