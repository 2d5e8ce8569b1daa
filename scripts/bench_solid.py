"""ES-PIM solid cost: nanoseconds per node per substep (internal forces + central-difference update).

    .venv/bin/python scripts/bench_solid.py [--spacing 0.0025] [--steps 2000]

The case-3 plate (0.6093 m x 0.04 m, aluminium, plane strain), clamped at both ends, 1 MPa on
one face, stepped at its stable dt after a warm-up (numba compile or cache load).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numba
import numpy as np

from wcsph_spim.solid.body import face_forces
from wcsph_spim.solid.espim import Material
from wcsph_spim.solid.mesh import plate
from wcsph_spim.solid.solver import ElasticSolid


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.0025, help="node spacing [m]")
    ap.add_argument("--steps", type=int, default=2000)
    args = ap.parse_args()
    mesh = plate(0.6093, 0.04, args.spacing)
    t0 = time.perf_counter()
    solid = ElasticSolid(mesh=mesh, material=Material(2700.0, 67.5e9, 0.34),
                         fixed_nodes=np.concatenate([mesh.node_sets["left_end"], mesh.node_sets["right_end"]]))
    setup = time.perf_counter() - t0
    f = np.zeros_like(solid.u)
    face_forces(solid.positions(), mesh.faces["top_face"], 1e6, f)
    dt = solid.stable_dt
    for _ in range(10):
        solid.step(dt, f)
    start = time.perf_counter()
    for _ in range(args.steps):
        solid.step(dt, f)
    wall = time.perf_counter() - start
    n = len(mesh.nodes)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, numba {numba.__version__}")
    print(f"plate spacing {args.spacing} m: {n} nodes, {len(mesh.triangles)} triangles, "
          f"{len(solid.domains.areas)} smoothing domains")
    print(f"set-up (domains, eigenvalue stable dt): {setup:.2f} s; stable dt {dt:.3e} s "
          f"(critical {solid.critical_dt:.3e} s, 0.9 l_min/c_d = {solid.length_bound_dt():.3e} s)")
    print(f"{args.steps} substeps in {wall:.3f} s: {1e6 * wall / args.steps:.1f} us/substep, "
          f"{1e9 * wall / (args.steps * n):.1f} ns per node per substep")


if __name__ == "__main__":
    main()
