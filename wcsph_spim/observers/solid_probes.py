"""Probes of elastic solids: deflection at a point, the pressure at a surface point as the water reads
it, the load the nodes receive over a surface window, the solid's energies, and its carrier."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..coupling import ElasticBody
from ..solid.body import SolidBody
from ..case.probe_schema import CarrierProbe, DeflectionProbe, SolidEnergyProbe, SolidPressureProbe
from ..errors import MeshError
from ..fluid import readings
from ..fluid.solver import FluidSolver
from .registry import builds


@dataclass
class DeflectionValue:
    """Displacement of a solid point, relative to the carrier, along a direction [m]."""

    columns: list[str]
    body: SolidBody
    nodes: np.ndarray
    weights: np.ndarray
    direction: np.ndarray

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = self.body.solver
        relative = s.u[self.nodes] - s.carrier.displacement_at(s.t)
        return [float(self.weights @ relative @ self.direction)]


@dataclass
class SolidPressureValue:
    """Pressure on an elastic solid's surface point: the Shepard fluid pressure where the fluid's
    wall is, half a node spacing outside the deformed boundary segment (the same measure as a rigid
    body's surface probe; docs/NUMERICS-notes.md item 30) [Pa]."""

    columns: list[str]
    elastic: ElasticBody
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
    elastic: ElasticBody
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
    body: SolidBody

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


@builds(DeflectionProbe, SolidEnergyProbe)
def _solid_states(scene, probes: list) -> list:
    out = []
    for p in probes:
        body = scene.system(p.solid).solid
        if isinstance(p, SolidEnergyProbe):
            out.append(SolidEnergyValue(columns=p.columns, body=body))
            continue
        nodes, weights = body.locate(p.x_m, p.y_m)
        direction = np.asarray(p.direction, dtype=np.float64)
        out.append(DeflectionValue(columns=p.columns, body=body, nodes=nodes, weights=weights,
                                   direction=direction / np.linalg.norm(direction)))
    return out


@builds(SolidPressureProbe)
def _solid_pressures(scene, probes: list) -> list:
    out = []
    for p in probes:
        e = scene.system(p.solid)
        if p.measure == "load":
            width = p.window_m or 2.0 * float(scene.initial.h[e.start])
            segment, nodes, weights, length = e.body.surface_window(p.x_m, p.y_m, width, face_segments(e, p.face))
            out.append(SolidLoadValue(columns=p.columns, elastic=e, segment=segment, nodes=nodes,
                                      weights=weights, length_m=length))
        else:
            nodes, weights = e.body.surface_point(p.x_m, p.y_m, face_segments(e, p.face))
            out.append(SolidPressureValue(columns=p.columns, elastic=e, nodes=nodes, weights=weights,
                                          h_m=np.full(1, float(scene.initial.h[e.start]))))
    return out


@dataclass
class CarrierValue:
    """The fluid's force on a solid, its carrier's velocity and displacement, and the momentum of
    solid plus carrier beside the impulse of what loads them (CarrierProbe)."""

    columns: list[str]
    elastic: ElasticBody

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        s = self.elastic.body.solver
        fx, fy = readings.group_forces(solver)[self.elastic.group]
        p, impulse = s.momentum, s.carrier.applied_impulse
        return [float(fx), float(fy), float(s.carrier.velocity[0]), float(s.carrier.velocity[1]),
                float(s.carrier.displacement_at(s.t)[1]), float(p[0]), float(p[1]), float(impulse[0]), float(impulse[1])]


@builds(CarrierProbe)
def _carriers(scene, probes: list) -> list:
    return [CarrierValue(columns=p.columns, elastic=scene.system(p.solid)) for p in probes]
