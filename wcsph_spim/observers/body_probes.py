"""Probes of rigid bodies: the body's motion and force, the load its outline receives over windows
(NUMERICS-notes item 31), and the water's pressure at points fixed on it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bodies.geometry import OutlineTiles, OutlineWindowSet, nearest_edges, outline_window
from ..bodies.rigid import RigidBody
from ..case.probe_schema import BodyMotionProbe, BodyPressureProbe
from ..fluid import readings
from ..fluid.solver import FluidSolver
from .registry import builds


@dataclass
class BodyMotionValue:
    """Fluid force on a body (x, y up) [N/m], the origin's vertical velocity [m/s], keel depth [m];
    the fluid's moment about the centre of mass [N m/m], the centre of mass's position [m] and
    velocity [m/s], the angle [deg] and angular velocity [rad/s]."""

    columns: list[str]
    body: RigidBody
    still_water_level_m: float

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        body = self.body
        fx, fy = readings.group_forces(solver)[body.group]
        k = body.motion.now
        gx, gy = body.centre_of_mass()
        # the centre of mass moves with the origin's velocity plus omega x (X_G - o)
        gvx, gvy = k.vx - k.omega * (gy - k.y), k.vy + k.omega * (gx - k.x)
        return [float(fx), float(fy), float(k.vy), body.keel_depth(self.still_water_level_m),
                body.moment(solver.state, solver.rates.dummy_force), gx, gy, float(gvx), float(gvy),
                math.degrees(k.theta), float(k.omega)]


def body_pushes(solver: FluidSolver, body, scratch: np.ndarray):
    """(nearest outline edge, distance along it, force on the body, scratch) of each water particle
    that pushes on the body in the last evaluation; `scratch` (n_fluid, 2) is replaced when
    splitting and merging changed the count."""
    s = solver.state
    if scratch.shape[0] != s.n_fluid:
        scratch = np.empty((s.n_fluid, 2))
    f = readings.group_forces_by_fluid(solver, body.group, scratch)
    touching = np.flatnonzero((f[:, 0] != 0.0) | (f[:, 1] != 0.0))
    edge, along, _ = nearest_edges(*body.to_body(s.x[touching], s.y[touching]), body.vertices)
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
    body: RigidBody
    windows: OutlineWindowSet | OutlineTiles   # OutlineWindowSet (separate windows) or OutlineTiles (windows that meet)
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
    body: RigidBody
    local_x_m: np.ndarray
    local_y_m: np.ndarray
    h_m: np.ndarray          # the kernel of the water at the body (that of its dummies)

    def __post_init__(self) -> None:
        self._out = np.empty(self.local_x_m.size)

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        readings.probe_pressure(solver, *self.body.to_world(self.local_x_m, self.local_y_m), self.h_m, self._out)
        return self._out.tolist()


@builds(BodyMotionProbe)
def _body_motions(scene, probes: list) -> list:
    return [BodyMotionValue(columns=p.columns, body=scene.system(p.body), still_water_level_m=scene.case.still_water_level_m)
            for p in probes]


@builds(BodyPressureProbe)
def _body_pressures(scene, probes: list) -> list:
    """Per body: its Shepard points in one kernel call, its load windows in one pass."""
    out = []
    for body in scene.bodies:
        on_body = [p for p in probes if p.body == body.name]
        body_h = float(scene.initial.h[body.start])
        shepard = [p for p in on_body if p.measure == "fluid"]
        if shepard:
            out.append(BodyPressureProbes(columns=[p.column for p in shepard], body=body,
                                          local_x_m=np.array([p.x_m for p in shepard]),
                                          local_y_m=np.array([p.y_m for p in shepard]),
                                          h_m=np.full(len(shepard), body_h)))
        load = [p for p in on_body if p.measure == "load"]
        if load:
            windows = OutlineWindowSet(tuple(outline_window(body.vertices, p.x_m, p.y_m, p.window_m or 2.0 * body_h)
                                             for p in load))
            out.append(BodyLoadProbes(columns=[p.column for p in load], body=body, windows=windows,
                                      spacing_m=body_h / scene.case.discretisation.smoothing_length_ratio,
                                      n_fluid=scene.initial.n_fluid))
    return out
