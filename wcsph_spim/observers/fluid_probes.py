"""Probes of the water itself: pressure at fixed points, the surge front, kinetic energy, momentum,
and the force and impulse on a dummy group (the tank, a body)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..case.probe_schema import (FluidMomentumProbe, FrontProbe, ImpulseProbe, KineticEnergyProbe, PressureProbe,
                                 TankForceProbe)
from ..fluid import readings
from ..fluid.solver import FluidSolver
from ..resolution import ResolutionMap
from .registry import builds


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


@builds(PressureProbe)
def _pressure_points(scene, probes: list) -> list:
    """Every pressure point of the case in one kernel call."""
    px, py = np.array([p.x_m for p in probes]), np.array([p.y_m for p in probes])
    moving = scene.resolution_map if scene.resolution_map.moves else None
    return [PointPressureProbes(columns=[p.column for p in probes], x_m=px, y_m=py, h_m=scene.h_at(px, py),
                                resolution_map=moving)]


@builds(FrontProbe, KineticEnergyProbe, FluidMomentumProbe, TankForceProbe)
def _fluid_totals(scene, probes: list) -> list:
    out = []
    for p in probes:
        if isinstance(p, FrontProbe):
            out.append(FrontPositionProbe(columns=p.columns))
        elif isinstance(p, KineticEnergyProbe):
            out.append(KineticEnergyProbeValue(columns=p.columns))
        elif isinstance(p, FluidMomentumProbe):
            out.append(FluidMomentumValue(columns=p.columns))
        else:
            out.append(GroupForceValue(columns=p.columns, group=0))
    return out


@builds(ImpulseProbe)
def _impulses(scene, probes: list) -> list:
    return [ImpulseValue(columns=p.columns, group=0 if p.target == "tank" else scene.system(p.target).group)
            for p in probes]
