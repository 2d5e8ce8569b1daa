"""An elastic solid of a case: its ES-PIM solver, the loads the case puts on it, and the
geometry probes need (which triangle a point lies in)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..case.solid_schema import PointLoad, PressureLoad, Solid
from .espim import Material
from .mesh import TriMesh, containing_triangle, plate, read_mesh, wedge_plates
from .carrier import Carrier
from .solver import ElasticSolid
from ..errors import MeshError


def build_mesh(solid: Solid, dx: float, case_dir: Path | None) -> TriMesh:
    m = solid.mesh
    if m.kind == "plate":
        return plate(m.length_m, m.thickness_m, m.node_spacing_m or dx, m.inclination_deg, m.origin_m)
    if m.kind == "wedge_plates":
        return wedge_plates(m.deadrise_deg, m.plate_length_m, m.thickness_m, m.node_spacing_m or dx, m.keel_m)
    return read_mesh((case_dir or Path.cwd()) / m.path)


def face_forces(positions: np.ndarray, segments: np.ndarray, pressure, out: np.ndarray) -> None:
    """Follower pressure (one value, or one per segment) on boundary segments (solid on their left):
    f = -p n L / 2 to each end node, n the deformed outward normal, L the deformed length
    (NUMERICS.md section 3)."""
    a = positions[segments[:, 0]]
    b = positions[segments[:, 1]]
    e = b - a
    # outward normal times length: the right-hand side of a segment with the solid on its left
    n_len = np.column_stack([e[:, 1], -e[:, 0]])
    f = -0.5 * np.reshape(pressure, (-1, 1)) * n_len
    np.add.at(out, segments[:, 0], f)
    np.add.at(out, segments[:, 1], f)


@dataclass
class SolidBody:
    """An elastic solid: mesh, ES-PIM solver, the case's loads, and the geometry probes ask of it.
    In the water coupling.ElasticBody carries it; alone, solid/alone.SolidAlone."""

    name: str
    spec: Solid
    mesh: TriMesh
    solver: ElasticSolid
    shift: np.ndarray                 # translation applied to the mesh as specified (start_gap_m) [m]

    def summary(self, max_substeps: int, min_jacobian: float) -> dict:
        """Its entry in summary.json's `solids`: mesh, steps, and a free carrier's balance."""
        s = self.solver
        return {"name": self.name, "nodes": len(self.mesh.nodes), "triangles": len(self.mesh.triangles),
                "smoothing_domains": len(s.domains.areas), "critical_dt_s": s.critical_dt,
                "stable_dt_s": s.stable_dt, "length_bound_dt_s": s.length_bound_dt(),
                "max_substeps_per_step": max_substeps, "min_det_F": min_jacobian,
                **({"carrier": s.carrier_balance()} if s.carrier.free else {})}

    @property
    def node_spacing(self) -> float:
        """s, with s^2 = 2 x mean triangle area (the cell size of a structured mesh) [m]."""
        return float(np.sqrt(2.0 * self.mesh.areas.mean()))

    @classmethod
    def build(cls, spec: Solid, dx: float, case_dir: Path | None, water_level: float = 0.0) -> "SolidBody":
        mesh = build_mesh(spec, dx, case_dir)
        shift = np.zeros(2)
        if spec.start_gap_m is not None:
            # the fluid's wall lies s/2 below the lowest node: put it start_gap_m above the water
            s = float(np.sqrt(2.0 * mesh.areas.mean()))
            shift[1] = water_level + spec.start_gap_m + 0.5 * s - mesh.nodes[:, 1].min()
            mesh.nodes[:] += shift
        for where, names in (("supports", [s.nodes for s in spec.supports]),
                             ("loads", [ld.nodes for ld in spec.loads if isinstance(ld, PointLoad)])):
            for name in names:
                if name not in mesh.node_sets:
                    raise MeshError(f"solid '{spec.name}' {where}: no node set '{name}'; the mesh has "
                                    f"{sorted(mesh.node_sets)}")
        for ld in spec.loads:
            if isinstance(ld, PressureLoad) and ld.face not in mesh.faces:
                raise MeshError(f"solid '{spec.name}' loads: no face '{ld.face}'; the mesh has {sorted(mesh.faces)}")
        fixed = np.unique(np.concatenate([mesh.node_sets[s.nodes] for s in spec.supports]))
        mat = spec.material
        material = Material(mat.density_kg_per_m3, mat.youngs_modulus_Pa, mat.poisson_ratio,
                            "strain" if mat.model == "plane_strain" else "stress")
        solver = ElasticSolid(mesh=mesh, material=material, fixed_nodes=fixed, damping_per_s=spec.damping_per_s,
                              carrier=Carrier(np.asarray(spec.carrier_velocity_m_per_s, dtype=np.float64),
                                              spec.carrier_mass_kg_per_m, spec.gravity_m_per_s2))
        return cls(name=spec.name, spec=spec, mesh=mesh, solver=solver, shift=shift)

    def external_forces(self, t: float, out: np.ndarray) -> np.ndarray:
        """Nodal forces of the case's loads at time t [N/m], into `out`."""
        out[:] = 0.0
        positions = None
        for ld in self.spec.loads:
            if t < ld.start_time_s:
                continue
            if isinstance(ld, PressureLoad):
                if positions is None:
                    positions = self.solver.positions()
                face_forces(positions, self.mesh.faces[ld.face], ld.pressure_Pa, out)
            else:
                nodes = self.mesh.node_sets[ld.nodes]
                out[nodes] += np.asarray(ld.force_N_per_m) / len(nodes)
        return out

    def surface_point(self, x: float, y: float, segments: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(two nodes, linear weights) of the reference boundary segment nearest the point, given in
        the mesh's own coordinates (before any start-gap shift)."""
        x, y = x + self.shift[0], y + self.shift[1]
        a = self.mesh.nodes[segments[:, 0]]
        b = self.mesh.nodes[segments[:, 1]]
        e = b - a
        t = np.clip(((x - a[:, 0]) * e[:, 0] + (y - a[:, 1]) * e[:, 1]) / (e ** 2).sum(axis=1), 0.0, 1.0)
        d = np.hypot(a[:, 0] + t * e[:, 0] - x, a[:, 1] + t * e[:, 1] - y)
        k = int(np.argmin(d))
        return segments[k], np.array([1.0 - t[k], t[k]])

    def surface_window(self, x: float, y: float, width: float, segments: np.ndarray):
        """The nodes whose load a surface window of `width` centred on the point gathers: (nearest
        boundary segment, nodes, weights, window length [m]). The window runs along that segment's
        direction over its connected part (one plate), clipped to the part's ends; each node is
        weighted by the share of its column's tributary length (half-way to the neighbouring columns)
        that lies inside the window, so that sum(weights * nodal load) / length is a load per unit
        length. Point in the mesh's own coordinates (before any start-gap shift)."""
        segment, w = self.surface_point(x, y, segments)
        a, b = self.mesh.nodes[segment]
        tangent = (b - a) / np.linalg.norm(b - a)
        centre = w @ self.mesh.nodes[segment]
        part = self.mesh.parts()
        nodes = np.flatnonzero(part == part[segment[0]])
        xi = (self.mesh.nodes[nodes] - centre) @ tangent
        columns, column_of = np.unique(np.round(xi / (1e-9 * np.ptp(xi))), return_inverse=True)
        at = np.array([xi[column_of == k].mean() for k in range(columns.size)])
        mid = 0.5 * (at[1:] + at[:-1])
        lo, hi = np.concatenate([[at[0]], mid]), np.concatenate([mid, [at[-1]]])
        w_lo, w_hi = max(-0.5 * width, at[0]), min(0.5 * width, at[-1])
        share = np.clip(np.minimum(hi, w_hi) - np.maximum(lo, w_lo), 0.0, None) / (hi - lo)
        inside = share[column_of] > 0.0
        return segment, nodes[inside], share[column_of][inside], float(w_hi - w_lo)

    def locate(self, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        """(three nodes, barycentric weights) of the reference triangle holding the point, given in
        the mesh's own coordinates (before any start-gap shift)."""
        x, y = x + self.shift[0], y + self.shift[1]
        which, weights = containing_triangle(np.array([[x, y]]), self.mesh.nodes[self.mesh.triangles])
        if which[0] < 0:
            raise MeshError(f"point ({x}, {y}) m is not inside solid '{self.name}'")
        return self.mesh.triangles[which[0]], weights[0]
