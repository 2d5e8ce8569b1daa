"""Checks of where probes sit, done at validation so that a misplaced probe is refused with its
field named before anything runs: a deflection probe must lie in its solid, a surface-pressure
probe on its solid's surface, a body-pressure probe on its body's outline (within one node
spacing / one dx). File meshes are checked when the scene is built."""

from __future__ import annotations

import math

import numpy as np


def _plates(mesh) -> list[tuple[np.ndarray, np.ndarray, float, float]]:
    """(origin of the bottom face, unit tangent, length, thickness) of each straight plate."""
    if mesh.kind == "plate":
        a = math.radians(mesh.inclination_deg)
        return [(np.array(mesh.origin_m), np.array([math.cos(a), math.sin(a)]), mesh.length_m, mesh.thickness_m)]
    b = math.radians(mesh.deadrise_deg)
    keel = np.array(mesh.keel_m)
    L = mesh.plate_length_m
    chine_left = keel + L * np.array([-math.cos(b), math.sin(b)])
    return [(keel, np.array([math.cos(b), math.sin(b)]), L, mesh.thickness_m),
            (chine_left, np.array([math.cos(b), -math.sin(b)]), L, mesh.thickness_m)]


def _distances(point, plate) -> tuple[float, float]:
    """(distance outside the plate's rectangle, distance to its outline) of a point."""
    origin, t, length, thick = plate
    n = np.array([-t[1], t[0]])
    d = np.asarray(point) - origin
    s, h = float(d @ t), float(d @ n)
    outside = math.hypot(max(-s, 0.0, s - length), max(-h, 0.0, h - thick))
    if outside > 0.0:
        return outside, outside
    return 0.0, min(s, length - s, h, thick - h)


def _probe_points(probe) -> list[tuple[str, tuple[float, float]]]:
    """(how to name it, point) of each point a probe places: its x_m, y_m, or a stretch's two ends."""
    if hasattr(probe, "start_m"):
        return [("start_m", tuple(probe.start_m)), ("end_m", tuple(probe.end_m))]
    return [("", (probe.x_m, probe.y_m))]


def solid_probe_problem(case, index: int, probe, spacing: float) -> str | None:
    solid = next(s for s in case.solids if s.name == probe.solid)
    if solid.mesh.kind == "file":
        return None
    tol = 0.5 * (solid.mesh.node_spacing_m or spacing) + 1e-9
    for field, point in _probe_points(probe):
        where = f"probes.{index} ({probe.name}){' ' + field if field else ''} at ({point[0]}, {point[1]}) m"
        dist = [_distances(point, p) for p in _plates(solid.mesh)]
        if probe.kind == "deflection" and min(d[0] for d in dist) > tol:
            return f"{where} is outside solid '{solid.name}' (by {min(d[0] for d in dist):.3g} m)"
        if probe.kind != "deflection" and min(max(d) for d in dist) > tol:
            return (f"{where} is not on the surface of solid '{solid.name}' (off by {min(max(d) for d in dist):.3g} m; "
                    f"allowed half a node spacing, {tol:.3g} m)")
    return None


def body_probe_problem(case, index: int, probe) -> str | None:
    body = next(b for b in case.bodies if b.name == probe.body)
    v = np.array(body.body_vertices(), dtype=float)
    tol = case.discretisation.dx_m
    for field, point in _probe_points(probe):
        p = np.array(point)
        best = math.inf
        for a, b in zip(v, np.roll(v, -1, axis=0)):
            ab = b - a
            u = min(max(float((p - a) @ ab) / float(ab @ ab), 0.0), 1.0)
            best = min(best, float(np.linalg.norm(a + u * ab - p)))
        if best > tol:
            return (f"probes.{index} ({probe.name}){' ' + field if field else ''} at ({point[0]}, {point[1]}) m "
                    f"(body coordinates) is {best:.3g} m from the outline of body '{body.name}'; allowed one dx, {tol:g} m")
    return None


def output_problem(case) -> str | None:
    """A sample or frame count no run can write."""
    end, pi, fi = case.time.end_time_s, case.output.probe_interval_s, case.output.field_interval_s
    if end / pi > 1e7:
        return (f"output.probe_interval_s = {pi:g} s gives {end / pi:.3g} samples over time.end_time_s = {end:g} s; "
                f"allowed at most 1e7 (use >= {end / 1e7:.3g} s)")
    if fi is not None and end / fi > 1e5:
        return (f"output.field_interval_s = {fi:g} s gives {end / fi:.3g} field frames; allowed at most 1e5 "
                f"(use >= {end / 1e5:.3g} s)")
    return None


def whole_cells(length: float, dx: float) -> int:
    """Cells of dx that fit whole in a length (to a millionth of a cell)."""
    return int(math.floor(length / dx + 1e-6))


def filled_block(block, dx: float) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) [m] of the water the lattice puts in a block: the whole cells of
    dx (with refinement boxes the coarse dx, which the graded lattice fills whole) from its
    lower-left corner; a cell that does not fit is left empty, so water never overflows its block
    (nor a tank wall the block meets). Its y_max is the free surface bodies and solids are placed
    against, and the depth of the hydrostatic start counts from it."""
    return (block.x_min_m, block.x_min_m + whole_cells(block.x_max_m - block.x_min_m, dx) * dx,
            block.y_min_m, block.y_min_m + whole_cells(block.y_max_m - block.y_min_m, dx) * dx)


def lattice_fit_warnings(case) -> list[str]:
    """Water blocks that are not a whole number of lattice cells (dx; with refinement boxes the
    coarse cells): the water fills the whole cells only (`filled_block`), so its surface lies below
    the block's top, and bodies and solids placed by `start_gap_m` are placed against that surface,
    not the block's top; where the block meets a tank wall, the water starts short of it."""
    dx = case.discretisation.dx_m
    out = []
    for i, b in enumerate(case.fluid.blocks):
        filled = filled_block(b, dx)
        for name, lo, hi, top in (("height", b.y_min_m, b.y_max_m, filled[3]), ("width", b.x_min_m, b.x_max_m, filled[1])):
            if hi - top > 1e-6 * dx:
                out.append(f"fluid.blocks.{i}: its {name} {hi - lo:g} m is {(hi - lo) / dx:.6g} x dx = {dx:g} m; the water "
                           f"fills {whole_cells(hi - lo, dx)} whole cells, {top - lo:.6g} m ({1e3 * (top - hi):+.3g} mm"
                           + (f": its surface at y = {top:.6g} m, from which start_gap_m is measured)" if name == "height"
                              else f": it ends at x = {top:.6g} m)"))
    return out
