"""Two-way coupling of the fluid with an elastic solid through dummy particles (NUMERICS.md section 3).

The solid's mesh nodes are the fluid's dummy particles of that body. Each fluid step:
1. node positions and velocities -> dummy particles (held over both fluid stages);
2. the fluid step (the dummy pressures come from Adami et al. 2012);
3. fluid -> nodal loads, one of (the case's `fluid_load`):
   'pairwise': each node takes the exact reaction of the SPH pairwise forces on its dummy particle,
   so the solid receives exactly what the fluid feels (docs/NUMERICS-notes.md, item 23);
   'pressure_traction': follower tractions f_I = -sum_{boundary segments at I} p n L / 2 (deformed
   n, L), p the mean of the segment's two dummy pressures (NUMERICS.md section 3);
4. the solid advances over the fluid step, sub-cycled at its own stable step, with that load held.

This module is the coupling's one home: an elastic body is a system of the time loop (core.System);
the integrators call `ElasticBody.accept` after the fluid's half-step evaluation (step 3, with
`fluid_node_loads`) and `ElasticBody.advance` once the fluid has stepped; the nodes'
share of the pair forces is summed on their side of the fluid's pair pass (`fluid_rates`,
fluid/equations.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from .fluid.neighbours import BASE, CX_LO, CY_LO, NWX, NWY, lattice_cell
from .solid.body import SolidBody, face_forces
from .solid.mesh import TriMesh, containing_triangle
from .state import ParticleState
from .core import Checkpointed
from .fluid import readings


def node_dummy_volumes(mesh: TriMesh, spacing: float) -> np.ndarray:
    """Volume of each node's dummy particle [m^2]: its mesh cell s^2, or 0 for a node that lies in or
    on a triangle of an earlier connected part of the mesh. The two plates of the case-3 wedge cross
    at the keel; without this a fluid particle under the keel sees 1.5 walls' worth of dummies
    (extra repulsion, and a keel pressure read 21 % low next to the rigid shell: VALIDATION.md). A hidden
    node is still a solid node; it only stops being a wall for the fluid."""
    volume = np.full(len(mesh.nodes), spacing * spacing)
    t = mesh.triangles
    part = mesh.parts()
    for earlier in range(int(part.max())):
        later = np.flatnonzero(part > earlier)
        which, _ = containing_triangle(mesh.nodes[later], mesh.nodes[t[part[t[:, 0]] == earlier]], tol=1e-6)
        volume[later[which >= 0]] = 0.0
    return volume


def boundary_segments(mesh: TriMesh) -> np.ndarray:
    """Edges of exactly one triangle, oriented with the solid on their left (counter-clockwise)."""
    t = mesh.triangles
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    key = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return directed[counts[inverse.ravel()] == 1]


@njit(cache=True)
def count_inside_triangles(n_fluid, x, y, nodes_x, nodes_y, triangles, x0, y0, inv_cell, levels_i, levels_f,
                           cell_start, sorted_index):
    """Fluid particles inside any deformed triangle of a solid: they have crossed its surface."""
    count = 0
    first = -1
    for e in range(triangles.shape[0]):
        a, b, c = triangles[e, 0], triangles[e, 1], triangles[e, 2]
        xa, ya, xb, yb, xc, yc = nodes_x[a], nodes_y[a], nodes_x[b], nodes_y[b], nodes_x[c], nodes_y[c]
        det = (xb - xa) * (yc - ya) - (xc - xa) * (yb - ya)
        if det == 0.0:
            continue
        col0, row0 = lattice_cell(min(xa, xb, xc), min(ya, yb, yc), x0, y0, inv_cell)
        col1, row1 = lattice_cell(max(xa, xb, xc), max(ya, yb, yc), x0, y0, inv_cell)
        for m in range(levels_i.shape[0]):      # the cells under the triangle's bounding box, each level
            nwx = levels_i[m, NWX]
            base = levels_i[m, BASE]
            cx0 = max((col0 >> m) - levels_i[m, CX_LO], 0)
            cx1 = min((col1 >> m) - levels_i[m, CX_LO], nwx - 1)
            cy0 = max((row0 >> m) - levels_i[m, CY_LO], 0)
            cy1 = min((row1 >> m) - levels_i[m, CY_LO], levels_i[m, NWY] - 1)
            if cx0 > cx1:
                continue
            for cy in range(cy0, cy1 + 1):
                for k in range(cell_start[base + cy * nwx + cx0], cell_start[base + cy * nwx + cx1 + 1]):
                    f = sorted_index[k]
                    if f >= n_fluid:
                        continue
                    l1 = ((x[f] - xa) * (yc - ya) - (xc - xa) * (y[f] - ya)) / det
                    l2 = ((xb - xa) * (y[f] - ya) - (x[f] - xa) * (yb - ya)) / det
                    if l1 > 1e-9 and l2 > 1e-9 and l1 + l2 < 1.0 - 1e-9:
                        count += 1
                        if first < 0:
                            first = f
    return count, first


def face_node_normals(positions: np.ndarray, segments: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Unit outward normals at the nodes of a face: the mean of the adjacent segments' normals."""
    a = positions[segments[:, 0]]
    e = positions[segments[:, 1]] - a
    n_len = np.column_stack([e[:, 1], -e[:, 0]])
    acc = np.zeros_like(positions)
    np.add.at(acc, segments[:, 0], n_len)
    np.add.at(acc, segments[:, 1], n_len)
    out = acc[nodes]
    return out / np.linalg.norm(out, axis=1, keepdims=True)


@dataclass
class ElasticBody(Checkpointed):
    """A solid in the water: its nodes are dummy particles start .. start+n_nodes-1 of group `group`;
    behind a dry face, `dry_layers` rows of ghost dummies follow each face node along its deformed
    outward normal (start+n_nodes .. stop-1), and their fluid forces go to their host node."""

    CHECKPOINT_FIELDS = ('impulse_from_fluid', 'impulse_received', 'fluid_load')
    kind, noun = "elastic", "solid"
    turns_freely = False
    # the fluid's CFL step counts its fluid's speeds only: the nodes' speed enters through the water
    # they move (as before the systems were one list; the elastic cases' steps are unchanged)
    wall_speed_m_per_s = 0.0

    body: SolidBody
    group: int
    start: int
    stop: int
    gravity_m_per_s2: float
    ghost_hosts: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))   # host node per ghost
    ghost_depths: np.ndarray = field(default_factory=lambda: np.zeros(0))           # distance along the normal [m]
    segments: np.ndarray = field(init=False)
    impulse_from_fluid: np.ndarray = field(default_factory=lambda: np.zeros(2))    # pairwise, as the fluid feels it
    impulse_received: np.ndarray = field(default_factory=lambda: np.zeros(2))      # sum of the tractions applied

    def __post_init__(self) -> None:
        self.segments = boundary_segments(self.body.mesh)
        self.fluid_load = np.zeros_like(self.body.solver.u)   # (nodes, 2) fluid load held over the step [N/m]
        self._seg_pressure = np.zeros(len(self.segments))
        self.n_nodes = len(self.body.mesh.nodes)
        self._all_forces = np.zeros((self.stop - self.start, 2))
        self._loads = np.zeros_like(self.body.solver.u)
        spec = self.body.spec
        self._dry_segments = self.body.mesh.faces[spec.dry_face] if spec.dry_face else None

    name = property(lambda self: self.body.name)
    solid = property(lambda self: self.body)             # its SolidBody

    # -- as a system of the time loop (core.System) ----------------------------------------
    def save_level_n(self) -> None:
        """The solid steps after the fluid (`advance`), from its own state: nothing to keep."""

    def stage(self, t_n: float, h: float, state: ParticleState, load: np.ndarray, final: bool) -> None:
        if not final:                  # the evaluation after this stage sees the nodes at t_n + h
            self.place(state, ahead_s=h)

    def accept(self, dt: float, fluid, forces: np.ndarray, load: np.ndarray) -> None:
        """Step 3, after the fluid's half-step evaluation (t_n + dt/2): the load on the nodes from the
        same state whose pairwise forces move the fluid over dt, and the impulse the fluid feels."""
        fluid_node_loads(self, fluid, self.fluid_load)
        self.impulse_from_fluid += dt * forces[self.group]

    def shift_dummies(self, delta: int) -> None:
        self.start += delta
        self.stop += delta

    def checkpointed_parts(self, prefix: str) -> list:
        return [(prefix, self), (f"{prefix}_solid", self.body.solver),
                *self.body.solver.carrier.checkpointed_parts(f"{prefix}_carrier")]

    def summary(self, max_substeps: int, min_jacobian: float) -> dict:
        """The solid's, with the impulse the fluid exerts on it (pairwise, as the fluid feels it)
        beside that of the tractions it received (NUMERICS.md section 3, step 5)."""
        felt, received = self.impulse_from_fluid, self.impulse_received
        scale = float(np.linalg.norm(felt))
        return {"solids": {**self.body.summary(max_substeps, min_jacobian),
                           "impulse_from_fluid_N_s_per_m": felt.tolist(), "impulse_received_N_s_per_m": received.tolist(),
                           "momentum_mismatch": float(np.linalg.norm(received - felt) / scale) if scale > 0 else None}}

    def place(self, state: ParticleState, ahead_s: float = 0.0) -> None:
        """Node positions and velocities -> dummy particles, the positions `ahead_s` seconds ahead at
        the present velocity (a predictor stage's evaluation time). Their wall acceleration in the
        Adami term is the carrier's rigid one, not the deformation's, which made the hydrostatic plate
        unstable within 40-75 steps (docs/NUMERICS-notes.md, item 22)."""
        s = self.body.solver
        pos = s.positions()
        if ahead_s:
            pos = pos + ahead_s * s.v
        sl = slice(self.start, self.start + self.n_nodes)
        state.x[sl] = pos[:, 0]
        state.y[sl] = pos[:, 1]
        state.vx[sl] = s.v[:, 0]
        state.vy[sl] = s.v[:, 1]
        if s.carrier.free:
            d = slice(self.start - state.n_fluid, self.stop - state.n_fluid)
            state.dummy_ax[d] = s.carrier.acceleration[0]
            state.dummy_ay[d] = s.carrier.acceleration[1]
        if self.ghost_hosts.size:
            normals = face_node_normals(pos, self._dry_segments, self.ghost_hosts)
            g = slice(self.start + self.n_nodes, self.stop)
            state.x[g] = pos[self.ghost_hosts, 0] + self.ghost_depths * normals[:, 0]
            state.y[g] = pos[self.ghost_hosts, 1] + self.ghost_depths * normals[:, 1]
            state.vx[g] = s.v[self.ghost_hosts, 0]
            state.vy[g] = s.v[self.ghost_hosts, 1]

    def advance(self, t_n: float, dt: float, state: ParticleState) -> int:
        """Step 4: the solid over [t_n, t_n + dt] with the load held (sub-cycled), then step 1 for
        the next fluid step (nodes -> dummies). Returns the number of substeps. The load: the
        case's, the captured fluid load and gravity on the solid."""
        self.body.external_forces(t_n, self._loads)
        self._loads += self.fluid_load
        if self.gravity_m_per_s2:
            self._loads[:, 1] -= self.gravity_m_per_s2 * self.body.solver.mass
        self.impulse_received += dt * self.fluid_load.sum(axis=0)
        substeps = self.body.solver.advance(dt, self._loads)
        self.place(state)
        return substeps

    def penetrations(self, state: ParticleState, dx: float, grid) -> tuple[int, int]:
        pos = self.body.solver.positions()
        return count_inside_triangles(state.n_fluid, state.x, state.y, np.ascontiguousarray(pos[:, 0]),
                                      np.ascontiguousarray(pos[:, 1]), self.body.mesh.triangles, *grid.point_args())


def fluid_node_loads(e: ElasticBody, fluid, out: np.ndarray) -> np.ndarray:
    """Step 3: nodal loads of the fluid [N/m] of its last evaluation, into `out`, as the case's
    `fluid_load` says: the nodes' (and their ghosts') share of the pair forces, or the follower
    tractions of the dummy pressures on the boundary segments."""
    if e.body.spec.fluid_load == "pairwise":
        readings.dummy_forces(fluid, e.start, e.stop, e._all_forces)
        out[:] = e._all_forces[: e.n_nodes]
        if e.ghost_hosts.size:
            np.add.at(out, e.ghost_hosts, e._all_forces[e.n_nodes:])
        return out
    p = fluid.state.p[e.start:e.start + e.n_nodes]
    out[:] = 0.0
    np.multiply(0.5, p[e.segments[:, 0]] + p[e.segments[:, 1]], out=e._seg_pressure)
    face_forces(e.body.solver.positions(), e.segments, e._seg_pressure, out)
    return out
