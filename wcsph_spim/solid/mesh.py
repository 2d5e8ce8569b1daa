"""Triangle (T3) meshes for the solid: structured plates, the two-plate wedge, or any mesh file.

A `TriMesh` holds reference node coordinates, counter-clockwise triangles and named node sets
(`left_end`, `right_end`, `left_mid`, `right_mid`, `bottom_face`, `top_face` for a plate).
Inverted or degenerate triangles are rejected with the element and its nodes named.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from ..errors import MeshError


@dataclass
class TriMesh:
    nodes: np.ndarray                        # (n, 2) reference coordinates [m]
    triangles: np.ndarray                    # (m, 3) node indices, counter-clockwise
    node_sets: dict[str, np.ndarray] = field(default_factory=dict)
    faces: dict[str, np.ndarray] = field(default_factory=dict)   # name -> (k, 2) boundary segments

    def __post_init__(self) -> None:
        self.nodes = np.ascontiguousarray(self.nodes, dtype=np.float64)
        self.triangles = np.ascontiguousarray(self.triangles, dtype=np.int64)
        check_triangles(self.nodes, self.triangles)

    @property
    def areas(self) -> np.ndarray:
        return triangle_areas(self.nodes, self.triangles)

    def parts(self) -> np.ndarray:
        """Connected part of each node (0, 1, ...: meshes joined side by side keep their order)."""
        t = self.triangles
        edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        n = len(self.nodes)
        graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
        return connected_components(graph, directed=False)[1]

    def face_segments(self, oriented: np.ndarray, face: str) -> np.ndarray:
        """The rows of `oriented` (boundary segments, the solid on their left) that make up `face`."""
        if face not in self.faces:
            raise MeshError(f"no face '{face}'; the mesh has {sorted(self.faces)}")
        wanted = {tuple(sorted(seg)) for seg in self.faces[face].tolist()}
        return oriented[[tuple(sorted(seg)) in wanted for seg in oriented.tolist()]]

    def smallest_height(self) -> float:
        """Smallest triangle height: twice the area over the longest edge."""
        p = self.nodes[self.triangles]
        edges = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]], axis=1)
        longest = np.linalg.norm(edges, axis=2).max(axis=1)
        return float((2.0 * self.areas / longest).min())


def containing_triangle(points: np.ndarray, corners: np.ndarray, tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """For each point (n, 2), the first of the triangles `corners` (m, 3, 2) that holds it, edges
    included to a barycentric tolerance `tol` (-1: none), and its barycentric weights (n, 3). The one
    point-in-triangle of the package's numpy code (coupling.count_inside_triangles is its numba twin
    for the fluid's guard); each triangle visits only the points in its bounding box."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    which = np.full(len(points), -1, np.int64)
    weights = np.zeros((len(points), 3))
    for e, tri in enumerate(np.asarray(corners, dtype=np.float64)):
        pad = tol * np.ptp(tri, axis=0).max()
        lo, hi = tri.min(axis=0) - pad, tri.max(axis=0) + pad
        near = np.flatnonzero((which < 0) & np.all((points >= lo) & (points <= hi), axis=1))
        if near.size == 0:
            continue
        e1, e2, d = tri[1] - tri[0], tri[2] - tri[0], points[near] - tri[0]
        det = e1[0] * e2[1] - e1[1] * e2[0]
        l1 = (d[:, 0] * e2[1] - d[:, 1] * e2[0]) / det
        l2 = (e1[0] * d[:, 1] - e1[1] * d[:, 0]) / det
        l0 = 1.0 - l1 - l2
        hit = (l0 >= -tol) & (l1 >= -tol) & (l2 >= -tol)
        which[near[hit]] = e
        weights[near[hit]] = np.column_stack([l0, l1, l2])[hit]
    return which, weights


def triangle_areas(nodes: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    p = nodes[triangles]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def check_triangles(nodes: np.ndarray, triangles: np.ndarray) -> None:
    if triangles.ndim != 2 or triangles.shape[1] != 3:
        raise MeshError(f"triangles must be an (m, 3) array, got shape {triangles.shape}")
    if triangles.min() < 0 or triangles.max() >= len(nodes):
        raise MeshError(f"triangles reference nodes outside 0..{len(nodes) - 1}")
    areas = triangle_areas(nodes, triangles)
    scale = np.ptp(nodes, axis=0).max() ** 2
    bad = np.flatnonzero(areas <= 1e-12 * scale)
    if bad.size:
        e = int(bad[0])
        kind = "degenerate (zero area)" if abs(areas[e]) <= 1e-12 * scale else "inverted (clockwise)"
        raise MeshError(f"{bad.size} bad triangle(s); first: element {e}, nodes {triangles[e].tolist()} at "
                        f"{nodes[triangles[e]].round(6).tolist()} is {kind}")


def plate(length: float, thickness: float, spacing: float, inclination_deg: float = 0.0,
          origin: tuple[float, float] = (0.0, 0.0)) -> TriMesh:
    """A straight plate: its bottom face runs from `origin` along the inclination; the thickness
    lies to the left of that direction. Cells about `spacing` square, each split into two
    triangles along the same diagonal. That pattern bends best under edge smoothing: a cantilever
    with 4 layers comes out 1.7 % stiff with it, 6.8 % with chequerboard diagonals (measured,
    L/t = 10, docs/NUMERICS-notes.md); tests/solid/test_espim.py holds the 3 % bar."""
    nx = max(1, int(round(length / spacing)))
    ny = max(1, int(round(thickness / spacing)))
    s = np.linspace(0.0, length, nx + 1)
    n = np.linspace(0.0, thickness, ny + 1)
    ss, nn = np.meshgrid(s, n, indexing="xy")           # node (j, i) at index j * (nx + 1) + i
    a = math.radians(inclination_deg)
    t = np.array([math.cos(a), math.sin(a)])
    normal = np.array([-t[1], t[0]])
    nodes = np.asarray(origin) + ss.ravel()[:, None] * t + nn.ravel()[:, None] * normal
    tris = []
    for j in range(ny):
        for i in range(nx):
            n00 = j * (nx + 1) + i
            n10, n01, n11 = n00 + 1, n00 + nx + 1, n00 + nx + 2
            tris += [(n00, n10, n11), (n00, n11, n01)]
    idx = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    bottom = np.stack([idx[0, :-1], idx[0, 1:]], axis=1)
    top = np.stack([idx[-1, 1:], idx[-1, :-1]], axis=1)
    band = min(1, nx)     # nodes within one spacing of an end section
    sets = {"left_end": idx[:, 0], "right_end": idx[:, -1], "bottom_face": idx[0, :], "top_face": idx[-1, :],
            "left_mid": idx[[ny // 2], 0], "right_mid": idx[[ny // 2], -1], "all": idx.ravel(),
            "left_band": idx[:, : band + 1].ravel(), "right_band": idx[:, nx - band:].ravel()}
    return TriMesh(nodes=nodes, triangles=np.array(tris), node_sets=sets,
                   faces={"bottom_face": bottom, "top_face": top})


def merge(parts: dict[str, TriMesh]) -> TriMesh:
    """Meshes side by side in one TriMesh (no shared nodes); sets and faces get '<part>_' prefixes."""
    nodes, tris, sets, faces, offset = [], [], {}, {}, 0
    for name, m in parts.items():
        nodes.append(m.nodes)
        tris.append(m.triangles + offset)
        sets.update({f"{name}_{k}": v + offset for k, v in m.node_sets.items()})
        faces.update({f"{name}_{k}": v + offset for k, v in m.faces.items()})
        offset += len(m.nodes)
    sets["all"] = np.arange(offset)
    return TriMesh(nodes=np.concatenate(nodes), triangles=np.concatenate(tris), node_sets=sets, faces=faces)


def wedge_plates(deadrise_deg: float, plate_length: float, thickness: float, spacing: float,
                 keel: tuple[float, float] = (0.0, 0.0)) -> TriMesh:
    """The elastic wedge of case 3: two plates meeting at the keel, outer (wetted) surface
    y = |x| tan(beta), thickness on the inner side. Sets, besides the prefixed plate sets: `keel`,
    `chine` (end sections), `keel_band`, `chine_band` (within one spacing of them), `outer_face`,
    `inner_face`; faces `outer_face`, `inner_face`."""
    b = math.radians(deadrise_deg)
    right = plate(plate_length, thickness, spacing, deadrise_deg, keel)
    # the left plate runs from its chine down to the keel, so its left side (thickness) is inboard
    chine_left = (keel[0] - plate_length * math.cos(b), keel[1] + plate_length * math.sin(b))
    left = plate(plate_length, thickness, spacing, -deadrise_deg, chine_left)
    m = merge({"right": right, "left": left})
    s = m.node_sets
    s["keel"] = np.concatenate([s["right_left_end"], s["left_right_end"]])
    s["chine"] = np.concatenate([s["right_right_end"], s["left_left_end"]])
    s["keel_band"] = np.concatenate([s["right_left_band"], s["left_right_band"]])
    s["chine_band"] = np.concatenate([s["right_right_band"], s["left_left_band"]])
    s["outer_face"] = np.concatenate([s["right_bottom_face"], s["left_bottom_face"]])
    s["inner_face"] = np.concatenate([s["right_top_face"], s["left_top_face"]])
    m.faces["outer_face"] = np.concatenate([m.faces["right_bottom_face"], m.faces["left_bottom_face"]])
    m.faces["inner_face"] = np.concatenate([m.faces["right_top_face"], m.faces["left_top_face"]])
    return m


def read_mesh(path: Path) -> TriMesh:
    """Any triangle mesh meshio reads (gmsh .msh, .vtu, .xdmf, ...). Triangles are reoriented
    counter-clockwise; named node sets come from meshio's point sets, where the file has them."""
    import meshio

    try:
        m = meshio.read(path)
    except Exception as exc:   # meshio raises many types; the user needs the file and the reason
        raise MeshError(f"{path}: cannot read mesh ({exc})") from None
    tris = [c.data for c in m.cells if c.type == "triangle"]
    if not tris:
        raise MeshError(f"{path}: no triangle cells (found {[c.type for c in m.cells]})")
    triangles = np.concatenate(tris).astype(np.int64)
    nodes = np.asarray(m.points)[:, :2]
    area = triangle_areas(nodes, triangles)
    flip = area < 0
    triangles[flip] = triangles[flip][:, [0, 2, 1]]
    sets = {name: np.asarray(v, dtype=np.int64) for name, v in getattr(m, "point_sets", {}).items()}
    sets["all"] = np.arange(len(nodes))
    try:
        return TriMesh(nodes=nodes, triangles=triangles, node_sets=sets)
    except MeshError as exc:
        raise MeshError(f"{path}: {exc}") from None
