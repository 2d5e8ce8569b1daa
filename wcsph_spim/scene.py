"""Case -> scene: the particles, walls and probes a run needs, and nothing it does not.

Water blocks become fluid particles on the lattice (i + 1/2) dx, at rest with hydrostatic density;
the tank becomes layers of dummy particles on the same lattice outside its inner faces.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from .bodies.geometry import body_fitted_shell, distance_to_boundary, point_in_polygon
from .bodies.free_rigid import FreeRigid
from .bodies.motion import ConstantVelocity, VelocityHistory
from .bodies.rigid import RigidBody
from .case.body_schema import Body, polygon_mass_properties
from .case.geometry_checks import filled_block
from .case.schema import Case
from .solid.alone import SolidAlone
from .solid.body import SolidBody
from .core import FluidParameters
from .io.tables import read_reference_csv
from .resolution import Resolution, ResolutionMap
from .state import ParticleState
from .coupling import ElasticBody, node_dummy_volumes
from .errors import CaseError, MeshError


@dataclass
class Scene:
    """What a run needs and nothing more: no fluid parts without water, no mesh without a solid."""

    case: Case
    params: FluidParameters | None
    initial: ParticleState | None
    group_names: list[str]
    solid_boxes: np.ndarray | None     # (k, 4) regions no fluid may enter: x_min, x_max, y_min, y_max
    domain: tuple[float, float, float, float] | None   # x_min, x_max, y_min, y_max a particle may reach
    # everything stepped beside the fluid, one list (core.System): rigid bodies, then elastic solids
    # in the water; without water, the solids alone
    systems: list[RigidBody | ElasticBody | SolidAlone]
    first_contact_s: float             # simulated time at which the first body touches the water
    resolution_map: ResolutionMap | None = None   # the water's spacing, boxes where they are (uniform unless refined)

    def system(self, name: str) -> RigidBody | ElasticBody | SolidAlone:
        """The system of that name (the case's checks made the names unique and the probes' valid)."""
        return next(m for m in self.systems if m.name == name)

    @property
    def bodies(self) -> list[RigidBody]:
        return [m for m in self.systems if isinstance(m, RigidBody)]

    @property
    def elastic(self) -> list[ElasticBody]:
        """The solids in the water."""
        return [m for m in self.systems if isinstance(m, ElasticBody)]

    @property
    def resolution(self) -> Resolution | None:
        return None if self.resolution_map is None else self.resolution_map.resolution

    def h_at(self, x, y) -> np.ndarray:
        """Smoothing length [m] of the water at points at the start (a probe's kernel)."""
        return self.resolution_map.h_at(x, y)


def lattice(x_min: float, x_max: float, y_min: float, y_max: float, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Points (i + 1/2) dx from the lower-left corner that fill the rectangle."""
    nx = int(round((x_max - x_min) / dx))
    ny = int(round((y_max - y_min) / dx))
    xs = x_min + (np.arange(nx) + 0.5) * dx
    ys = y_min + (np.arange(ny) + 0.5) * dx
    gx, gy = np.meshgrid(xs, ys, indexing="xy")
    return gx.ravel(), gy.ravel()


def tank_dummies(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """Wall layers on the left, right and bottom of the tank, corners filled."""
    t = case.tank
    dx = case.discretisation.dx_m
    thick = case.discretisation.resolved_wall_layers * dx
    parts = [
        lattice(t.x_min_m - thick, t.x_min_m, t.y_min_m - thick, t.y_max_m, dx),   # left + corner
        lattice(t.x_max_m, t.x_max_m + thick, t.y_min_m - thick, t.y_max_m, dx),   # right + corner
        lattice(t.x_min_m, t.x_max_m, t.y_min_m - thick, t.y_min_m, dx),           # bottom
    ]
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def inside_mesh(px: np.ndarray, py: np.ndarray, mesh) -> np.ndarray:
    """Points inside any triangle of a mesh (reference configuration)."""
    inside = np.zeros(px.shape, bool)
    lo, hi = mesh.nodes.min(axis=0), mesh.nodes.max(axis=0)
    near = np.flatnonzero((px >= lo[0]) & (px <= hi[0]) & (py >= lo[1]) & (py <= hi[1]))
    if near.size == 0:
        return inside
    qx, qy = px[near], py[near]
    hit = np.zeros(near.size, bool)
    for tri in mesh.nodes[mesh.triangles]:
        a, b = tri.min(axis=0), tri.max(axis=0)
        cand = np.flatnonzero((qx >= a[0]) & (qx <= b[0]) & (qy >= a[1]) & (qy <= b[1]) & ~hit)
        if cand.size:
            hit[cand] = point_in_polygon(qx[cand], qy[cand], tri)
    inside[near] = hit
    return inside


def build_motion(body: Body, x0: float, y0: float, case: Case, case_dir: Path | None):
    m, theta0, g = body.motion, body.heel_rad(), case.fluid.gravity_m_per_s2
    if m.kind == "free_fall":      # heave only: the free body with x and rotation held
        area, com, polar = polygon_mass_properties(body.body_vertices())
        return FreeRigid(x0=x0, y0=y0, theta0=theta0, com_local=com, mass=m.mass_kg_per_m,
                         inertia=m.mass_kg_per_m * polar / area, g=g, velocity0=(0.0, m.initial_velocity_y_m_per_s),
                         fixed=(True, False, True))
    if m.kind == "free":
        mass, com, inertia = m.mass_properties(body.body_vertices())
        return FreeRigid(x0=x0, y0=y0, theta0=theta0, com_local=com, mass=mass, inertia=inertia, g=g,
                         velocity0=tuple(m.initial_velocity_m_per_s), omega0=m.initial_angular_velocity_rad_per_s,
                         fixed=tuple(dof in m.fixed for dof in ("x", "y", "rotation")))
    if m.velocity_m_per_s is not None:
        return ConstantVelocity(x0=x0, y0=y0, vx=m.velocity_m_per_s[0], vy=m.velocity_m_per_s[1], theta0=theta0,
                                omega=m.angular_velocity_rad_per_s)
    path = (case_dir or Path.cwd()) / m.velocity_file
    table = read_reference_csv(path)
    if table.ndim != 2 or table.shape[1] not in (3, 4) or table.shape[0] < 2:
        raise CaseError(f"{path}: bodies '{body.name}' motion.velocity_file needs at least two rows of 3 or 4 "
                        f"columns (t [s], vx [m/s], vy [m/s], optional omega [rad/s]); it has shape {table.shape}")
    return VelocityHistory(x0=x0, y0=y0, t=table[:, 0], vx_table=table[:, 1], vy_table=table[:, 2],
                           omega_table=table[:, 3] if table.shape[1] == 4 else None, theta0=theta0)


def centre_of_mass_local(body: Body) -> tuple[float, float]:
    """Where a body's moments are taken, in body coordinates: a free body's centre of mass, the
    outline's centroid otherwise [m]."""
    if body.motion.kind == "free":
        return body.motion.mass_properties(body.body_vertices())[1]
    return polygon_mass_properties(body.body_vertices())[1]


def build_scene(case: Case, case_dir: Path | None = None) -> Scene:
    level = case.still_water_level_m if case.fluid is not None else 0.0
    solids = [SolidBody.build(spec, case.discretisation.dx_m, case_dir, level) for spec in case.solids]
    if case.fluid is None:
        return Scene(case=case, params=None, initial=None, group_names=[], solid_boxes=None, domain=None,
                     systems=[SolidAlone(s) for s in solids], first_contact_s=0.0)
    return build_fluid_scene(case, case_dir, solids)


def fluid_parameters(case: Case) -> FluidParameters:
    f, d = case.fluid, case.discretisation
    diffusion = f.density_diffusion
    return FluidParameters(
        rho0=f.density_kg_per_m3, c0=f.sound_speed_m_per_s, h=d.h_m, dx=d.dx_m, gx=0.0, gy=-f.gravity_m_per_s2,
        alpha=f.artificial_viscosity_alpha, delta=diffusion.delta if diffusion else 0.0,
        hydrostatic_correction=bool(diffusion and diffusion.hydrostatic_correction),
        surface_threshold=f.free_surface_threshold if f.free_surface_threshold is not None else 0.0,
        **({} if f.shifting is None else dict(shift_cfl=f.shifting.cfl, shift_r=f.shifting.r,
                                              shift_exponent=f.shifting.exponent,
                                              shift_interior=f.shifting.interior_kernel_sum)))


def water_particles(case: Case, resolution: Resolution) -> tuple[np.ndarray, ...]:
    """(x, y, rho, p, spacing) of the water blocks on the (graded) lattice, at rest with hydrostatic
    density."""
    f, dx = case.fluid, case.discretisation.dx_m
    rho0, c0, g = f.density_kg_per_m3, f.sound_speed_m_per_s, f.gravity_m_per_s2
    fx, fy, frho, fp, fs = [], [], [], [], []
    for block in f.blocks:
        x_min, x_max, y_min, surface = filled_block(block, dx)       # whole cells only
        if resolution.uniform:
            bx, by = lattice(x_min, x_max, y_min, surface, dx)
            bs = np.full(bx.size, dx)
        else:
            bx, by, bs = resolution.lattice(x_min, x_max, y_min, surface)
        depth = surface - by
        fx.append(bx)
        fy.append(by)
        fs.append(bs)
        fp.append(rho0 * g * depth)                      # hydrostatic start, p = rho0 g depth
        frho.append(rho0 + rho0 * g * depth / c0 ** 2)   # inverse of p = c0^2 (rho - rho0)
    return tuple(np.concatenate(a) for a in (fx, fy, frho, fp, fs))


def carve_bodies(case: Case, water: tuple[np.ndarray, ...], resolution: Resolution):
    """Rigid bodies' body-fitted dummy layers (docs/NUMERICS-notes.md item 16) at the water's spacing
    where the body starts, and the water with what lies inside a body, or closer than half its
    spacing to its surface, removed."""
    d = case.discretisation
    level = case.still_water_level_m
    parts = []
    for body in case.bodies:
        verts = np.array(body.body_vertices(), dtype=np.float64)
        x0, y0 = body.x_m, level + body.start_gap_m - body.lowest_y()
        world = np.array(body.start_vertices(), dtype=np.float64) + [x0, y0]      # heeled as it starts
        dx = float(resolution.spacing_at(world[:, 0], world[:, 1]).min())
        lx, ly = body_fitted_shell(verts, dx, d.resolved_wall_layers)
        keep = ~point_in_polygon(water[0], water[1], world)
        keep &= distance_to_boundary(water[0], water[1], world) >= 0.5 * water[4] - 1e-9
        water = tuple(a[keep] for a in water)
        parts.append((body, verts, x0, y0, lx, ly, dx))
    return parts, water


def carve_solids(solids: list[SolidBody], water: tuple[np.ndarray, ...]) -> tuple[np.ndarray, ...]:
    """Elastic solids: their mesh nodes are dummy particles, each standing for a cell of size s, so
    the fluid's wall lies s/2 outside the boundary nodes; water inside a solid, or closer than
    (s + dx)/2 to a node (dx the particle's spacing), is removed."""
    for solid in solids:
        near, _ = cKDTree(solid.mesh.nodes).query(np.column_stack(water[:2]))
        keep = (near >= 0.5 * (solid.node_spacing + water[4]) * (1.0 - 1e-6)) & \
            ~inside_mesh(water[0], water[1], solid.mesh)
        water = tuple(a[keep] for a in water)
    return water


def ghost_rows(solid: SolidBody) -> tuple[np.ndarray, np.ndarray]:
    """(host node, depth) of the ghost dummies behind a solid's dry face (item 24), none without one."""
    spec = solid.spec
    if not (spec.dry_face and spec.dry_layers):
        return np.zeros(0, np.int64), np.zeros(0)
    if spec.dry_face not in solid.mesh.faces:
        raise MeshError(f"solid '{solid.name}' dry_face: no face '{spec.dry_face}'; the mesh has "
                        f"{sorted(solid.mesh.faces)}")
    face_nodes = np.unique(solid.mesh.faces[spec.dry_face])
    layers = np.arange(1, spec.dry_layers + 1)
    return np.repeat(face_nodes, layers.size), np.tile(layers * solid.node_spacing, face_nodes.size)


def first_contact_time(case: Case, bodies: list[RigidBody], body_parts, solids: list[SolidBody]) -> float:
    """Simulated time at which the first body or solid with a start gap touches the water (0: at once)."""
    times = [b.motion.first_contact_time(spec.start_gap_m, case.fluid.gravity_m_per_s2)
             for b, (spec, *_rest) in zip(bodies, body_parts)]
    times += [carrier_motion(s.spec).first_contact_time(s.spec.start_gap_m, 0.0) for s in solids
              if s.spec.start_gap_m is not None and s.spec.carrier_velocity_m_per_s[1] < 0.0]
    return min(times, default=0.0)


def carrier_motion(spec):
    """A solid's carrier as a rigid motion, for its travel and first contact: constant velocity, or a
    free carrier's fall in air."""
    vx, vy = spec.carrier_velocity_m_per_s
    if spec.carrier_mass_kg_per_m is None:
        return ConstantVelocity(0.0, 0.0, vx, vy)
    return FreeRigid(0.0, 0.0, 0.0, (0.0, 0.0), spec.carrier_mass_kg_per_m, 1.0, spec.gravity_m_per_s2,
                     velocity0=(vx, vy), fixed=(False, False, True))


def walls_and_domain(case: Case, h: float):
    """Regions no fluid may enter (a particle penetrates a wall when it crosses the wall's first
    layer of dummies) and the box the particles may reach."""
    t, dx = case.tank, case.discretisation.dx_m
    thick = case.discretisation.resolved_wall_layers * dx
    half = 0.5 * dx
    solid_boxes = np.array([
        [t.x_min_m - thick, t.x_min_m - half, t.y_min_m - thick, t.y_max_m],
        [t.x_max_m + half, t.x_max_m + thick, t.y_min_m - thick, t.y_max_m],
        [t.x_min_m - thick, t.x_max_m + thick, t.y_min_m - thick, t.y_min_m - half],
    ])
    height = t.y_max_m - t.y_min_m
    domain = (t.x_min_m - thick - 2 * h, t.x_max_m + thick + 2 * h,
              t.y_min_m - thick - 2 * h, t.y_max_m + max(height, 1.0))
    return solid_boxes, domain


def check_box_travel(case: Case, resolution: Resolution, bodies: list[RigidBody], elastic: list[ElasticBody]) -> None:
    """A box that follows a body or solid must stay inside the tank over the whole run, as far from
    its walls as a box must start (two coarse kernel supports): its travel is the body's prescribed
    motion, a free fall's fall in air, or a solid's carrier's, up to time.end_time_s."""
    end, t = case.time.end_time_s, case.tank
    margin = 4.0 * case.discretisation.h_m
    movers = {b.name: b.motion.travel_bounds(end) for b in bodies}
    for e in elastic:                    # a solid's supports ride on its carrier
        movers[e.name] = carrier_motion(e.body.spec).travel_bounds(end)
    for k, box in enumerate(resolution.boxes):
        if box.follows is None:
            continue
        x_min, x_max, y_min, _ = resolution.swept_box(k, movers[box.follows])
        if x_min < t.x_min_m + margin or x_max > t.x_max_m - margin or y_min < t.y_min_m + margin:
            raise CaseError(
                f"discretisation.refinement.{k} follows '{box.follows}', which takes it over x {x_min:.4g} .. "
                f"{x_max:.4g} m, down to y {y_min:.4g} m by time.end_time_s = {end:.4g} s: it must stay inside "
                f"the tank at least {margin:.4g} m (two coarse kernel supports) from its walls "
                f"(x {t.x_min_m + margin:.4g} .. {t.x_max_m - margin:.4g} m, y >= {t.y_min_m + margin:.4g} m)")


def build_fluid_scene(case: Case, case_dir: Path | None, solids: list[SolidBody]) -> Scene:
    params = fluid_parameters(case)
    dx, rho0 = params.dx, params.rho0
    d = case.discretisation
    resolution = Resolution.build(dx, d.smoothing_length_ratio, d.refinement)
    body_parts, water = carve_bodies(case, water_particles(case, resolution), resolution)
    fx, fy, frho, fp, fspacing = carve_solids(solids, water)

    # particle order: fluid, tank walls (group 0), each rigid body, each elastic solid (+ its ghosts)
    wx, wy = tank_dummies(case)
    n_fluid = fx.size
    xs, ys, groups = [fx, wx], [fy, wy], [np.full(n_fluid, -1, np.int32), np.zeros(wx.size, np.int32)]
    bodies, start = [], n_fluid + wx.size
    spacing = [fspacing, np.full(wx.size, dx)]
    for group, (body, verts, x0, y0, lx, ly, body_dx) in enumerate(body_parts, start=1):
        motion = build_motion(body, x0, y0, case, case_dir)
        rigid = RigidBody(name=body.name, group=group, start=start, stop=start + lx.size, local_x=lx,
                          local_y=ly, vertices=verts, motion=motion, com_local=centre_of_mass_local(body))
        bodies.append(rigid)
        wx_body, wy_body = rigid.to_world(lx, ly)
        xs.append(wx_body)
        ys.append(wy_body)
        groups.append(np.full(lx.size, group, np.int32))
        spacing.append(np.full(lx.size, body_dx))
        start += lx.size
    elastic = []
    for group, solid in enumerate(solids, start=len(bodies) + 1):
        hosts, depths = ghost_rows(solid)
        n = len(solid.mesh.nodes) + hosts.size
        elastic.append(ElasticBody(body=solid, group=group, start=start, stop=start + n,
                                   gravity_m_per_s2=solid.spec.gravity_m_per_s2, ghost_hosts=hosts,
                                   ghost_depths=depths))
        xs.append(np.zeros(n))             # placed below, with the solid's normals
        ys.append(np.zeros(n))
        groups.append(np.full(n, group, np.int32))
        # the nodes' kernel is that of the water where the solid starts; nodes coarser than that water
        # would leave gaps in its wall (2 % allowed: a mesh rounds its spacing to fit its lengths)
        node_dx = float(resolution.spacing_at(solid.mesh.nodes[:, 0], solid.mesh.nodes[:, 1]).min())
        if solid.node_spacing > node_dx * 1.02:
            raise MeshError(f"solids.{group - len(bodies) - 1}.mesh.node_spacing_m = {solid.node_spacing:.6g} m is "
                            f"coarser than the water next to the solid ({node_dx:.6g} m, discretisation.refinement); "
                            f"allowed <= {1.02 * node_dx:.6g} m")
        spacing.append(np.full(n, node_dx))
        start += n
    x = np.concatenate(xs)
    spacing = np.concatenate(spacing)
    y = np.concatenate(ys)
    n_dummy = x.size - n_fluid
    initial = ParticleState(
        x=x, y=y, vx=np.zeros_like(x), vy=np.zeros_like(x),
        rho=np.concatenate([frho, np.full(n_dummy, rho0)]), p=np.concatenate([fp, np.zeros(n_dummy)]),
        mass=rho0 * spacing ** 2, group=np.concatenate(groups), n_fluid=n_fluid,
        h=d.smoothing_length_ratio * spacing)
    # mass from the lattice volume dx^2 and the initial density, so a particle starts at rest
    initial.mass[:n_fluid] = frho * fspacing ** 2
    for body in bodies:
        body.place(initial)
    for body in elastic:
        # a node stands for the area of its mesh cell, s^2 (none where parts overlap); ghosts s^2
        initial.mass[body.start:body.stop] = rho0 * body.body.node_spacing ** 2
        volume = node_dummy_volumes(body.body.mesh, body.body.node_spacing)
        initial.mass[body.start:body.start + volume.size] = rho0 * volume
        body.place(initial)
    solid_boxes, domain = walls_and_domain(case, params.h)
    check_box_travel(case, resolution, bodies, elastic)
    names = ["tank"] + [b.name for b in bodies] + [b.name for b in elastic]
    return Scene(case=case, params=params, initial=initial, group_names=names, solid_boxes=solid_boxes,
                 domain=domain, systems=[*bodies, *elastic],
                 first_contact_s=first_contact_time(case, bodies, body_parts, solids),
                 resolution_map=ResolutionMap.for_particles(resolution, initial, names))
