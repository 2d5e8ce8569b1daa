"""How big a run will be, from the case alone (nothing allocated): particle counts and memory.

`run` and `validate` state it before anything is built, and refuse a run whose estimate exceeds the
memory this machine has available (exit 2; `--allow-large` insists). The counts follow the scene's
construction (scene.py): water blocks on the lattice (an upper bound: water a body displaces is
counted), the tank's wall layers, a body's shell (its perimeter times the layers), a solid's nodes.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from .case.geometry_checks import filled_block, whole_cells
from .case.schema import Case
from .resolution import Resolution

# bytes per particle of a run's arrays: state 7 x 8 + group 4, rates 4 x 8 + flag, the predictor's
# level-n copy 5 x 8, the neighbour pack 8 x 8, cell list 3 x 8, plus the scene's build temporaries
# (lattice, masks, k-d tree) and the field writer's frame copy. Measured (peak RSS, dam break, one
# dummy group): 723 MiB at 2.03 M particles, 1256 MiB at 4.13 M, i.e. 267 B per particle on top of
# about 200 MiB; the figures below are those with a margin (the estimate is 16 % above at 4.13 M)
BYTES_PER_PARTICLE = 280
BYTES_PER_GROUP_PER_FLUID = 16          # group_accel: one (x, y) per fluid particle and dummy group
BYTES_BASE = 300 * 2 ** 20              # interpreter, numba, numpy, scipy, h5py and the compiled kernels


@dataclass(frozen=True)
class RunSize:
    fluid: int
    dummy: int
    solid_nodes: int
    groups: int

    @property
    def particles(self) -> int:
        return self.fluid + self.dummy

    @property
    def memory_bytes(self) -> int:
        return (BYTES_BASE + BYTES_PER_PARTICLE * self.particles
                + BYTES_PER_GROUP_PER_FLUID * self.groups * self.fluid + 2000 * self.solid_nodes)

    def describe(self) -> str:
        return (f"about {self.fluid:,} fluid + {self.dummy:,} dummy particles"
                + (f" ({self.solid_nodes:,} solid nodes)" if self.solid_nodes else "")
                + f", about {format_bytes(self.memory_bytes)} of memory")


def format_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if n < 1024 or unit == "TiB":
            return f"{n:.3g} {unit}"
        n /= 1024


def _cells(length: float, dx: float) -> int:
    return max(int(round(length / dx)), 0)


def _solid_nodes(solid, dx: float) -> int:
    m = solid.mesh
    if m.kind == "plate":
        s = m.node_spacing_m or dx
        return (math.ceil(m.length_m / s) + 1) * (math.ceil(m.thickness_m / s) + 1)
    if m.kind == "wedge_plates":
        s = m.node_spacing_m or dx
        return 2 * (math.ceil(m.plate_length_m / s) + 1) * (math.ceil(m.thickness_m / s) + 1)
    return 0          # a mesh file: its size is the file's, known once it is read


def estimate_size(case: Case) -> RunSize:
    d = case.discretisation
    dx = d.dx_m
    nodes = sum(_solid_nodes(s, dx) for s in case.solids)
    if case.fluid is None:
        return RunSize(fluid=0, dummy=0, solid_nodes=nodes, groups=0)
    if d.refinement:                 # the graded lattice, counted coarse cell by coarse cell
        resolution = Resolution.build(dx, d.smoothing_length_ratio, d.refinement)
        fluid = sum(sum(resolution.counts(*filled_block(b, dx)).values()) for b in case.fluid.blocks)
    else:
        fluid = sum(whole_cells(b.x_max_m - b.x_min_m, dx) * whole_cells(b.y_max_m - b.y_min_m, dx)
                    for b in case.fluid.blocks)
    t, layers = case.tank, d.resolved_wall_layers
    height = _cells(t.y_max_m - t.y_min_m, dx) + layers
    dummy = 2 * layers * height + layers * _cells(t.x_max_m - t.x_min_m, dx)
    for body in case.bodies:
        v = body.body_vertices()
        perimeter = sum(math.dist(v[i], v[(i + 1) % len(v)]) for i in range(len(v)))
        dummy += layers * (math.ceil(perimeter / dx) + 4 * layers)
    for s in case.solids:
        dummy += _solid_nodes(s, dx) + (s.dry_layers or 0) * (math.ceil(_solid_length(s) / dx) + 1)
    return RunSize(fluid=fluid, dummy=dummy, solid_nodes=nodes, groups=1 + len(case.bodies) + len(case.solids))


def _solid_length(solid) -> float:
    m = solid.mesh
    return m.length_m if m.kind == "plate" else 2 * m.plate_length_m if m.kind == "wedge_plates" else 0.0


def available_memory_bytes() -> int | None:
    """MemAvailable of /proc/meminfo (Linux), else physical memory; None when neither is known."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None
