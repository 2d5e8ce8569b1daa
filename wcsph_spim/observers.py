"""Observers: what a run measures at every sample time (NUMERICS.md section 4).

A probe is a small object with the CSV columns it fills and a `measure` that reads the solver.
A case without pressure probes builds no pressure sampling.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .case.schema import (BodyMotionProbe, BodyPressureProbe, DeflectionProbe, FluidMomentumProbe, FrontProbe,
                          ImpulseProbe, KineticEnergyProbe, PressureProbe, SolidEnergyProbe, SolidPressureProbe,
                          TankForceProbe)
from .bodies.geometry import OutlineWindowSet, nearest_edges, outline_window
from .fluid.solver import FluidSolver
from .resolution import ResolutionMap
from .scene import Scene
from .errors import MeshError
from .core import Checkpointed
from .fluid import readings


@dataclass
class PointPressureProbes:
    """Shepard average of fluid pressure at fixed points [Pa]."""

    columns: list[str]
    x_m: np.ndarray
    y_m: np.ndarray
    h_m: np.ndarray          # each point's kernel: the smoothing length of the water there at the start
    resolution_map: ResolutionMap | None = None   # boxes that move: the kernel of the water there now

    def __post_init__(self) -> None:
        self._out = np.empty(self.x_m.size)

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        h_m = self.h_m if self.resolution_map is None else self.resolution_map.h_at(self.x_m, self.y_m, solver.state)
        readings.probe_pressure(solver, self.x_m, self.y_m, h_m, self._out)
        return self._out.tolist()


@dataclass
class FrontPositionProbe:
    """Surge front: the largest x reached by the fluid, counting half the spacing of that particle
    for its own extent (so the initial front of a block is its right edge) [m]."""

    columns: list[str]

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s, p = solver.state, solver.params
        front = int(np.argmax(s.x[: s.n_fluid]))
        return [float(s.x[front]) + 0.5 * p.dx * (s.h[front] / p.h)]   # its spacing: h / (h / dx)


@dataclass
class KineticEnergyProbeValue:
    """Kinetic energy of the fluid, sum_a m_a |v_a|^2 / 2 [J/m]."""

    columns: list[str]

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = solver.state
        nf = s.n_fluid
        return [0.5 * float((s.mass[:nf] * (s.vx[:nf] ** 2 + s.vy[:nf] ** 2)).sum())]   # no BLAS dot (__init__.py)


@dataclass
class FluidMomentumValue:
    """Momentum of the fluid, sum_a m_a v_a [kg m/s per m]."""

    columns: list[str]

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = solver.state
        nf = s.n_fluid
        return [float((s.mass[:nf] * s.vx[:nf]).sum()), float((s.mass[:nf] * s.vy[:nf]).sum())]


@dataclass
class GroupForceValue:
    """Force the fluid exerts on one dummy group (tank walls or a body) [N/m]."""

    columns: list[str]
    group: int

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        return readings.group_forces(solver)[self.group].tolist()


@dataclass
class ImpulseValue:
    """Impulse of the fluid force on one group since the start [N s/m] (the loop accumulates it)."""

    columns: list[str]
    group: int

    def measure(self, solver: FluidSolver, loop) -> list[float]:
        return loop.systems.group_impulse[self.group].tolist()


@dataclass
class BodyMotionValue:
    """Fluid force on a body (x, y up) [N/m], vertical velocity [m/s], keel depth [m]."""

    columns: list[str]
    body: object
    still_water_level_m: float

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        fx, fy = readings.group_forces(solver)[self.body.group]
        return [float(fx), float(fy), float(self.body.motion.now.vy), self.body.keel_depth(self.still_water_level_m)]


def body_pushes(solver: FluidSolver, body, scratch: np.ndarray):
    """(nearest outline edge, distance along it, force on the body, scratch) of each water particle
    that pushes on the body in the last evaluation; `scratch` (n_fluid, 2) is replaced when
    splitting and merging changed the count."""
    s = solver.state
    if scratch.shape[0] != s.n_fluid:
        scratch = np.empty((s.n_fluid, 2))
    f = readings.group_forces_by_fluid(solver, body.group, scratch)
    touching = np.flatnonzero((f[:, 0] != 0.0) | (f[:, 1] != 0.0))
    k = body.motion.now
    edge, along, _ = nearest_edges(s.x[touching] - k.x, s.y[touching] - k.y, body.vertices)
    return edge, along, f[touching], scratch


@dataclass
class BodyLoadProbes:
    """Normal load per unit length that a rigid body receives over windows along its outline [Pa].

    Each water particle's force on the body's dummies (its share of the pair forces of the last
    evaluation, the one whose sum moved the body and the `body_motion` probe reports) goes to the
    outline point nearest the particle, spread over one particle spacing along the surface: the water next to a window pushes
    on it, and at a corner the water beside each face pushes on that face. A window reads
    sum(weights * force . inward normal) / window length; windows that tile the outline add up to the
    body's force, less the part of it tangential to the surface."""

    columns: list[str]
    body: object
    windows: object          # OutlineWindowSet (separate windows) or OutlineTiles (windows that meet)
    spacing_m: float
    n_fluid: int

    def __post_init__(self) -> None:
        self._by_fluid = np.empty((self.n_fluid, 2))

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        edge, along, push, self._by_fluid = body_pushes(solver, self.body, self._by_fluid)
        return self.windows.pressures(edge, along, self.spacing_m, push)


@dataclass
class BodyPressureProbes:
    """Shepard fluid pressure at points fixed on a body, moving with it [Pa]."""

    columns: list[str]
    body: object
    local_x_m: np.ndarray
    local_y_m: np.ndarray
    h_m: np.ndarray          # the kernel of the water at the body (that of its dummies)

    def __post_init__(self) -> None:
        self._out = np.empty(self.local_x_m.size)

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        k = self.body.motion.now
        readings.probe_pressure(solver, self.local_x_m + k.x, self.local_y_m + k.y, self.h_m, self._out)
        return self._out.tolist()


@dataclass
class DeflectionValue:
    """Displacement of a solid point, relative to the carrier, along a direction [m]."""

    columns: list[str]
    body: object
    nodes: np.ndarray
    weights: np.ndarray
    direction: np.ndarray

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = self.body.solver
        relative = s.u[self.nodes] - s.carrier_displacement(s.t)
        return [float(self.weights @ relative @ self.direction)]


@dataclass
class SolidPressureValue:
    """Pressure on an elastic solid's surface point: the Shepard fluid pressure where the fluid's
    wall is, half a node spacing outside the deformed boundary segment (the same measure as a rigid
    body's surface probe; docs/NUMERICS-notes.md item 30) [Pa]."""

    columns: list[str]
    elastic: object
    nodes: np.ndarray        # the segment's two nodes, the solid on their left
    weights: np.ndarray
    h_m: np.ndarray          # (1,): the kernel of the water at the solid (that of its node dummies)

    def __post_init__(self) -> None:
        self._offset = 0.5 * self.elastic.body.node_spacing
        self._x, self._y, self._out = np.empty(1), np.empty(1), np.empty(1)

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        xy = self.elastic.body.solver.positions()[self.nodes]
        e = xy[1] - xy[0]
        outward = np.array([e[1], -e[0]]) / np.hypot(*e)
        point = self.weights @ xy + self._offset * outward
        self._x[0], self._y[0] = point
        readings.probe_pressure(solver, self._x, self._y, self.h_m, self._out)
        return [float(self._out[0])]


@dataclass
class SolidLoadValue:
    """Normal fluid load per unit length that an elastic solid's nodes receive over a window along
    its surface [Pa]: sum(weights * load . inward normal) / window length, with the loads the solid
    was given at the last step (docs/NUMERICS-notes.md item 31)."""

    columns: list[str]
    elastic: object
    segment: np.ndarray      # nearest boundary segment (its deformed normal), the solid on its left
    nodes: np.ndarray
    weights: np.ndarray
    length_m: float

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        a, b = self.elastic.body.solver.positions()[self.segment]
        e = b - a
        inward = np.array([-e[1], e[0]]) / np.hypot(*e)
        load = self.elastic.fluid_load[self.nodes]
        return [float(self.weights @ (load @ inward)) / self.length_m]


@dataclass
class SolidEnergyValue:
    columns: list[str]
    body: object

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = self.body.solver
        return [s.kinetic_energy, s.strain_energy, s.external_work, s.support_work]


def face_segments(elastic, face: str | None) -> np.ndarray:
    """The solid's boundary segments (the solid on their left), all of them or those of one face."""
    if face is None:
        return elastic.segments
    try:
        return elastic.body.mesh.face_segments(elastic.segments, face)
    except MeshError as exc:
        raise MeshError(f"solid '{elastic.name}' probe face: {exc}") from None


def build_probes(scene: Scene) -> list:
    """Only the probes the case declares; pressure points are batched into one kernel call."""
    case = scene.case
    bodies = {b.name: b for b in scene.bodies}
    solids = {s.name: s for s in scene.solids} | {e.name: e.body for e in scene.elastic}
    elastic = {e.name: e for e in scene.elastic}
    probes: list = []
    pressure = [p for p in case.probes if isinstance(p, PressureProbe)]
    if pressure:
        px, py = np.array([p.x_m for p in pressure]), np.array([p.y_m for p in pressure])
        moving = scene.resolution_map if scene.resolution_map.moves else None
        probes.append(PointPressureProbes(columns=[p.column for p in pressure], x_m=px, y_m=py,
                                          h_m=scene.h_at(px, py), resolution_map=moving))
    for name, body in bodies.items():
        on_body = [p for p in case.probes if isinstance(p, BodyPressureProbe) and p.body == name]
        body_h = float(scene.initial.h[body.start])
        shepard = [p for p in on_body if p.measure == "fluid"]
        if shepard:
            probes.append(BodyPressureProbes(columns=[p.column for p in shepard], body=body,
                                             local_x_m=np.array([p.x_m for p in shepard]),
                                             local_y_m=np.array([p.y_m for p in shepard]),
                                             h_m=np.full(len(shepard), body_h)))
        load = [p for p in on_body if p.measure == "load"]
        if load:
            windows = OutlineWindowSet(tuple(outline_window(body.vertices, p.x_m, p.y_m, p.window_m or 2.0 * body_h)
                                             for p in load))
            probes.append(BodyLoadProbes(columns=[p.column for p in load], body=body, windows=windows,
                                         spacing_m=body_h / case.discretisation.smoothing_length_ratio,
                                         n_fluid=scene.initial.n_fluid))
    for p in case.probes:
        if isinstance(p, FrontProbe):
            probes.append(FrontPositionProbe(columns=p.columns))
        elif isinstance(p, KineticEnergyProbe):
            probes.append(KineticEnergyProbeValue(columns=p.columns))
        elif isinstance(p, FluidMomentumProbe):
            probes.append(FluidMomentumValue(columns=p.columns))
        elif isinstance(p, TankForceProbe):
            probes.append(GroupForceValue(columns=p.columns, group=0))
        elif isinstance(p, ImpulseProbe):
            group = 0 if p.target == "tank" else bodies[p.target].group
            probes.append(ImpulseValue(columns=p.columns, group=group))
        elif isinstance(p, BodyMotionProbe):
            probes.append(BodyMotionValue(columns=p.columns, body=bodies[p.body],
                                          still_water_level_m=case.still_water_level_m))
        elif isinstance(p, DeflectionProbe):
            body = solids[p.solid]
            nodes, weights = body.locate(p.x_m, p.y_m)
            direction = np.asarray(p.direction, dtype=np.float64)
            probes.append(DeflectionValue(columns=p.columns, body=body, nodes=nodes, weights=weights,
                                          direction=direction / np.linalg.norm(direction)))
        elif isinstance(p, SolidPressureProbe) and p.measure == "load":
            e = elastic[p.solid]
            width = p.window_m or 2.0 * float(scene.initial.h[e.start])
            segment, nodes, weights, length = e.body.surface_window(p.x_m, p.y_m, width, face_segments(e, p.face))
            probes.append(SolidLoadValue(columns=p.columns, elastic=e, segment=segment, nodes=nodes,
                                         weights=weights, length_m=length))
        elif isinstance(p, SolidPressureProbe):
            e = elastic[p.solid]
            nodes, weights = e.body.surface_point(p.x_m, p.y_m, face_segments(e, p.face))
            probes.append(SolidPressureValue(columns=p.columns, elastic=e, nodes=nodes, weights=weights,
                                             h_m=np.full(1, float(scene.initial.h[e.start]))))
        elif isinstance(p, SolidEnergyProbe):
            probes.append(SolidEnergyValue(columns=p.columns, body=solids[p.solid]))
    return probes


class ProbeRecorder:
    """Samples every probe and hands the row, in the case's probe order, to a sink (the CSV)."""

    def __init__(self, probes: list, sink, column_order: list[str], time_offset_s: float = 0.0):
        self.probes = probes
        self.sink = sink
        self.time_offset_s = time_offset_s
        produced = [c for p in probes for c in p.columns]
        self._order = [produced.index(c) for c in column_order]
        self.columns = ["time_s"] + column_order
        sink.start(self.columns)

    def checkpointed_parts(self, name: str) -> list:
        """What of this recorder a checkpoint holds: its sink's row count."""
        return [(f"{name}_csv", self.sink)]

    def sample(self, t_s: float, loop) -> None:
        values = []
        for probe in self.probes:
            values.extend(probe.measure(loop.solver, loop))
        self.sink.write([t_s - self.time_offset_s] + [values[i] for i in self._order])


class FieldRecorder(Checkpointed):
    """Writes a frame every `interval_s` of simulated time; `frame(loop)` picks what to write."""

    CHECKPOINT_FIELDS = ('_next',)

    def __init__(self, writer, interval_s: float, time_offset_s: float = 0.0, frame=None):
        self.writer = writer
        self.frame = frame or (lambda loop: loop.solver.state)
        self.interval_s = interval_s
        self.time_offset_s = time_offset_s
        self._next = 0.0

    def checkpointed_parts(self, name: str) -> list:
        """What of this recorder a checkpoint holds: its next frame time, and its writer's frames."""
        return [(name, self), (f"{name}_writer", self.writer)]

    def sample(self, t_s: float, loop) -> None:
        if t_s >= self._next - 1e-12 * max(1.0, t_s):
            self.writer.write_frame(t_s - self.time_offset_s, self.frame(loop))
            self._next += self.interval_s
            while self._next <= t_s:
                self._next += self.interval_s
