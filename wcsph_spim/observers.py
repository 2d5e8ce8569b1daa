"""Observers: what a run measures at every sample time (NUMERICS.md section 4).

A probe is a small object with the CSV columns it fills and a `measure` that reads the solver.
A case without pressure probes builds no pressure sampling.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .case.schema import Case, FrontProbe, KineticEnergyProbe, PressureProbe
from .fluid.solver import FluidSolver


@dataclass
class PointPressureProbes:
    """Shepard average of fluid pressure at fixed points [Pa]."""

    columns: list[str]
    x_m: np.ndarray
    y_m: np.ndarray

    def __post_init__(self) -> None:
        self._out = np.empty(self.x_m.size)

    def measure(self, solver: FluidSolver) -> list[float]:
        solver.probe_pressure(self.x_m, self.y_m, self._out)
        return self._out.tolist()


@dataclass
class FrontPositionProbe:
    """Surge front: the largest x reached by the fluid, counting half a particle spacing for
    the particle's own extent (so the initial front of a block is its right edge) [m]."""

    columns: list[str]

    def measure(self, solver: FluidSolver) -> list[float]:
        s = solver.state
        return [float(s.x[: s.n_fluid].max()) + 0.5 * solver.params.dx]


@dataclass
class KineticEnergyProbeValue:
    """Kinetic energy of the fluid, sum_a m_a |v_a|^2 / 2 [J/m]."""

    columns: list[str]

    def measure(self, solver: FluidSolver) -> list[float]:
        s = solver.state
        nf = s.n_fluid
        return [0.5 * float(np.dot(s.mass[:nf], s.vx[:nf] ** 2 + s.vy[:nf] ** 2))]


def build_probes(case: Case) -> list:
    probes: list = []
    pressure = [p for p in case.probes if isinstance(p, PressureProbe)]
    if pressure:
        probes.append(PointPressureProbes(columns=[p.column for p in pressure],
                                          x_m=np.array([p.x_m for p in pressure]),
                                          y_m=np.array([p.y_m for p in pressure])))
    for p in case.probes:
        if isinstance(p, FrontProbe):
            probes.append(FrontPositionProbe(columns=[p.column]))
        elif isinstance(p, KineticEnergyProbe):
            probes.append(KineticEnergyProbeValue(columns=[p.column]))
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

    def sample(self, t_s: float, loop) -> None:
        values = []
        for probe in self.probes:
            values.extend(probe.measure(loop.solver))
        self.sink.write([t_s - self.time_offset_s] + [values[i] for i in self._order])


class FieldRecorder:
    """Writes a particle frame every `interval_s` of simulated time."""

    def __init__(self, writer, interval_s: float, time_offset_s: float = 0.0):
        self.writer = writer
        self.interval_s = interval_s
        self.time_offset_s = time_offset_s
        self._next = 0.0

    def sample(self, t_s: float, loop) -> None:
        if t_s >= self._next - 1e-12 * max(1.0, t_s):
            self.writer.write_frame(t_s - self.time_offset_s, loop.solver.state)
            self._next += self.interval_s
            while self._next <= t_s:
                self._next += self.interval_s
