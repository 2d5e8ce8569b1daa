"""Polygon geometry: which lattice points a body's dummy particles occupy, and penetration tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


def point_in_polygon(px: np.ndarray, py: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Even-odd rule, vectorised over points; vertices (k, 2)."""
    inside = np.zeros(px.shape, bool)
    vx, vy = vertices[:, 0], vertices[:, 1]
    j = len(vertices) - 1
    for i in range(len(vertices)):
        crosses = ((vy[i] > py) != (vy[j] > py)) & (
            px < (vx[j] - vx[i]) * (py - vy[i]) / np.where(vy[j] != vy[i], vy[j] - vy[i], 1.0) + vx[i])
        inside ^= crosses
        j = i
    return inside


def distance_to_boundary(px: np.ndarray, py: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest polygon edge."""
    return nearest_edges(px, py, vertices)[2]


def body_fitted_shell(vertices: np.ndarray, dx: float, layers: int) -> tuple[np.ndarray, np.ndarray]:
    """Dummy particles in `layers` rows parallel to each face of a counter-clockwise polygon, at
    depths (k + 1/2) dx inside it, spaced about dx along the face. Where the rows of two faces meet
    at a corner, points closer than 0.7 dx to an already placed one are dropped, faces first.

    A face that enters the water then meets it everywhere at once at the resolution dx, instead of
    row by row as a staircase on the fluid lattice does (each row an impact of water-hammer
    pressure rho c0 V)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    candidates = []
    k = len(vertices)
    for i in range(k):
        a = vertices[i]
        b = vertices[(i + 1) % k]
        e = b - a
        length = float(np.hypot(*e))
        t = e / length
        inward = np.array([-t[1], t[0]])       # interior on the left of a counter-clockwise edge
        n_along = max(1, int(round(length / dx)))
        s = (np.arange(n_along) + 0.5) * (length / n_along)
        for layer in range(layers):
            depth = (layer + 0.5) * dx
            candidates.append(a + s[:, None] * t + depth * inward)
    pts = np.concatenate(candidates)
    inside = point_in_polygon(pts[:, 0], pts[:, 1], vertices)
    # half a spacing from every other face, within 5 %: a face's along-face spacing is its length over
    # a whole number of points, up to a few % off dx, and a 45 deg keel's corner point stands at half
    # that spacing from the other face (0.498 dx at dx = 0.005, 0.491 at 0.02): without the margin it
    # was dropped at some dx and kept at others (tests/bodies/test_geometry.py)
    inside &= distance_to_boundary(pts[:, 0], pts[:, 1], vertices) >= 0.475 * dx
    pts = pts[inside]
    # nearest the surface first, so corners keep the outer rows: the points are taken a depth at a time,
    # each dropped when closer than 0.7 dx to one already kept; those of one depth that clash with each
    # other (one from each face of a corner) become one at their mean. No decision depends on the
    # order of the faces, so a shape symmetric about an axis gets a shell symmetric about it (a
    # heave-only body free in surge and roll then feels no sideways force: tests/bodies/test_free_rigid.py)
    depth = distance_to_boundary(pts[:, 0], pts[:, 1], vertices)
    order = np.argsort(depth, kind="stable")
    pts, depth = pts[order], depth[order]
    starts = np.concatenate([[0], np.flatnonzero(np.diff(depth) > 1e-6 * dx) + 1, [len(pts)]])
    kept, kept_depth = np.zeros((0, 2)), np.zeros(0)
    for a, b in zip(starts[:-1], starts[1:]):
        level = pts[a:b]
        close = kept_depth > depth[a] - 0.7 * dx - 1e-9 * dx      # only rows within 0.7 dx can clash
        if close.any():
            near, _ = cKDTree(kept[close]).query(level, distance_upper_bound=0.7 * dx)
            level = level[~np.isfinite(near)]
        if len(level) > 1:
            pairs = cKDTree(level).query_pairs(0.7 * dx, output_type="ndarray")
            graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(level),) * 2)
            n_clusters, label = connected_components(graph, directed=False)
            level = np.column_stack([np.bincount(label, level[:, d]) / np.bincount(label) for d in (0, 1)])
        kept = np.concatenate([kept, level])
        kept_depth = np.concatenate([kept_depth, np.full(len(level), depth[a])])
    pts = kept
    return pts[:, 0], pts[:, 1]


@njit(cache=True)
def count_inside_polygon(n_fluid, x, y, vertices, origin_x, origin_y, min_depth):
    """Fluid particles inside the polygon (body coordinates, shifted by the origin) by more than
    `min_depth` from its boundary: penetrations of a body. Returns (count, first index)."""
    count = 0
    first = -1
    k = vertices.shape[0]
    xmin = vertices[:, 0].min() + origin_x
    xmax = vertices[:, 0].max() + origin_x
    ymin = vertices[:, 1].min() + origin_y
    ymax = vertices[:, 1].max() + origin_y
    for a in range(n_fluid):
        px = x[a]
        py = y[a]
        if px < xmin or px > xmax or py < ymin or py > ymax:
            continue
        px -= origin_x
        py -= origin_y
        inside = False
        dmin = np.inf
        j = k - 1
        for i in range(k):
            xi, yi = vertices[i, 0], vertices[i, 1]
            xj, yj = vertices[j, 0], vertices[j, 1]
            if (yi > py) != (yj > py):
                if px < (xj - xi) * (py - yi) / (yj - yi) + xi:
                    inside = not inside
            ex, ey = xj - xi, yj - yi
            t = ((px - xi) * ex + (py - yi) * ey) / (ex * ex + ey * ey)
            t = min(max(t, 0.0), 1.0)
            dmin = min(dmin, np.hypot(px - xi - t * ex, py - yi - t * ey))
            j = i
        if inside and dmin > min_depth:
            count += 1
            if first < 0:
                first = a
    return count, first


def nearest_edges(px: np.ndarray, py: np.ndarray, vertices: np.ndarray) -> tuple[np.ndarray, ...]:
    """For each point: the nearest edge i (vertices i -> i+1) of the polygon, the distance along it
    from vertex i to the foot of the perpendicular (clipped to the edge) [m], and the distance to
    it [m]. A point as near two edges (a corner's bisector) goes to the first."""
    best = np.full(px.shape, np.inf)
    edge = np.zeros(px.shape, np.int64)
    along = np.zeros(px.shape)
    for i in range(len(vertices)):
        ax, ay = vertices[i]
        bx, by = vertices[(i + 1) % len(vertices)]
        ex, ey = bx - ax, by - ay
        length = np.hypot(ex, ey)
        t = np.clip(((px - ax) * ex + (py - ay) * ey) / (length * length), 0.0, 1.0)
        d = np.hypot(px - (ax + t * ex), py - (ay + t * ey))
        closer = d < best - 1e-12 * length
        best = np.where(closer, d, best)
        edge = np.where(closer, i, edge)
        along = np.where(closer, t * length, along)
    return edge, along, best


@dataclass(frozen=True)
class OutlineWindow:
    """A stretch [lo, hi] [m] along edge `edge` of a body outline (from its first vertex), with the
    edge's length and inward unit normal (body coordinates)."""

    edge: int
    lo: float
    hi: float
    edge_length: float
    inward: np.ndarray

    @property
    def length(self) -> float:
        return self.hi - self.lo

    def weights(self, edge: np.ndarray, along: np.ndarray, extent: float) -> np.ndarray:
        """Share of each point's stretch of the outline inside the window: a point owns `extent`
        along its nearest edge centred on its foot, clipped to the edge's ends, so that windows
        tiling the edges share every point's weight of one between them."""
        lo = np.clip(along - 0.5 * extent, 0.0, self.edge_length)
        hi = np.clip(along + 0.5 * extent, 0.0, self.edge_length)
        inside = np.clip(np.minimum(hi, self.hi) - np.maximum(lo, self.lo), 0.0, None)
        share = np.divide(inside, hi - lo, out=np.zeros_like(inside), where=hi > lo)
        return np.where(edge == self.edge, share, 0.0)


def outline_window(vertices: np.ndarray, px: float, py: float, width: float) -> OutlineWindow:
    """The window of `width` centred on the foot of the point on its nearest outline edge, clipped
    to the edge's ends (counter-clockwise outline, body coordinates)."""
    (edge,), (s0,), _ = nearest_edges(np.array([px]), np.array([py]), vertices)
    a = vertices[edge]
    b = vertices[(edge + 1) % len(vertices)]
    length = float(np.hypot(*(b - a)))
    tangent = (b - a) / length
    inward = np.array([-tangent[1], tangent[0]])     # interior on the left of a counter-clockwise edge
    return OutlineWindow(int(edge), max(s0 - 0.5 * width, 0.0), min(s0 + 0.5 * width, length), length, inward)


@dataclass(frozen=True)
class OutlineWindowSet:
    """Separate windows along an outline (`OutlineWindow`s, anywhere on it), read one by one."""

    windows: tuple

    def pressures(self, edge: np.ndarray, along: np.ndarray, extent: float, push: np.ndarray) -> list[float]:
        """Each window's normal load per unit length from the points' forces `push` (n, 2)."""
        return [float(w.weights(edge, along, extent) @ (push @ w.inward)) / w.length for w in self.windows]


@dataclass(frozen=True)
class OutlineTiles:
    """`n` windows of one `width` tiling a straight stretch of one outline edge from the distance
    `start` along it (from its first vertex), towards its end (`direction` 1) or its start (-1):
    n `OutlineWindow`s that meet, whose shares are computed together."""

    edge: int
    start: float
    direction: float
    width: float
    n: int
    edge_length: float
    inward: np.ndarray

    def loads(self, edge: np.ndarray, along: np.ndarray, extent: float, weight: np.ndarray) -> np.ndarray:
        """Sum of share * weight in each tile, the shares those of `OutlineWindow.weights`: a point
        owns `extent` along its nearest edge centred on its foot, clipped to the edge's ends."""
        on = edge == self.edge
        lo = np.clip(along[on] - 0.5 * extent, 0.0, self.edge_length)
        hi = np.clip(along[on] + 0.5 * extent, 0.0, self.edge_length)
        span, w = hi - lo, weight[on]
        keep = span > 0.0
        u0, u1 = (lo[keep] - self.start) * self.direction / self.width, (hi[keep] - self.start) * self.direction / self.width
        u_lo, u_hi = np.minimum(u0, u1), np.maximum(u0, u1)       # in tiles, from the stretch's start
        per_length = w[keep] / span[keep]
        first = np.floor(u_lo).astype(np.int64)
        out = np.zeros(self.n)
        for k in range(int(np.ceil(extent / self.width)) + 2):        # the tiles a point's extent can touch
            j = first + k
            overlap = np.clip(np.minimum(u_hi, j + 1) - np.maximum(u_lo, j), 0.0, None) * self.width
            valid = (j >= 0) & (j < self.n) & (overlap > 0.0)
            out += np.bincount(j[valid], weights=(per_length * overlap)[valid], minlength=self.n)
        return out

    def pressures(self, edge: np.ndarray, along: np.ndarray, extent: float, push: np.ndarray) -> list[float]:
        """Each tile's normal load per unit length from the points' forces `push` (n, 2)."""
        return (self.loads(edge, along, extent, push @ self.inward) / self.width).tolist()


def outline_tiles(vertices: np.ndarray, start: tuple[float, float], end: tuple[float, float], n: int,
                  tolerance: float) -> OutlineTiles:
    """The tiles of the stretch from `start` to `end` (body coordinates), which must lie along one
    edge (within `tolerance` [m]); ValueError naming the distance otherwise."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    mid = 0.5 * (start + end)
    (edge,), _, _ = nearest_edges(np.array([mid[0]]), np.array([mid[1]]), vertices)
    a, b = vertices[edge], vertices[(edge + 1) % len(vertices)]
    length = float(np.hypot(*(b - a)))
    tangent = (b - a) / length
    normal = np.array([-tangent[1], tangent[0]])      # inward: interior on the left of a counter-clockwise edge
    off = max(abs(float((start - a) @ normal)), abs(float((end - a) @ normal)))
    if off > tolerance:
        raise ValueError(f"the stretch from {start.tolist()} to {end.tolist()} m does not lie along one outline "
                         f"edge (off edge {edge} by {off:.3g} m; allowed {tolerance:.3g} m)")
    s0, s1 = float((start - a) @ tangent), float((end - a) @ tangent)
    return OutlineTiles(int(edge), s0, 1.0 if s1 >= s0 else -1.0, abs(s1 - s0) / n, n, length, normal)
