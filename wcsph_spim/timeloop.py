"""The one time loop every case runs through.

Each step: evaluate rates at t_n, pick dt (CFL and force criteria, or the case's fixed dt, clipped
so that sample times are hit exactly), predictor to t_n + dt/2, evaluate, final update to t_n + dt.
Observers are called at every sample time; guards stop the run with a named cause.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Protocol

from .fluid.solver import FluidSolver, SimulationError


class Observer(Protocol):
    def sample(self, t_s: float, loop: "TimeLoop") -> None: ...


@dataclass
class LoopStats:
    steps: int = 0
    dt_min_s: float = math.inf
    dt_max_s: float = 0.0
    max_density_deviation: float = 0.0
    max_penetrations: int = 0
    wall_time_s: float = 0.0
    t_s: float = 0.0


@dataclass
class TimeLoop:
    solver: FluidSolver
    end_time_s: float
    cfl: float
    fixed_dt_s: float | None
    sample_interval_s: float
    observers: list[Observer] = field(default_factory=list)
    reorder_interval_steps: int = 25
    density_deviation_limit: float = 0.2
    dt_floor_s: float = 1e-12
    progress: Callable[[float, int], None] | None = None
    stats: LoopStats = field(default_factory=LoopStats)

    @property
    def t_s(self) -> float:
        return self.stats.t_s

    def _guard(self, step: int) -> None:
        t = self.stats.t_s
        vmax, amax, deviation, bad = self.solver.extremes()
        s = self.solver.state
        if bad >= 0:
            raise SimulationError("non_finite", f"non-finite value at t = {t:.6g} s, step {step}: fluid "
                                  f"particle {bad} at ({s.x[bad]:.6g}, {s.y[bad]:.6g}) m")
        self.stats.max_density_deviation = max(self.stats.max_density_deviation, deviation)
        if deviation > self.density_deviation_limit:
            raise SimulationError("density_deviation", f"|rho - rho0|/rho0 = {deviation:.3g} exceeds "
                                  f"{self.density_deviation_limit:g} at t = {t:.6g} s, step {step}")

    def _check_penetration(self, step: int) -> None:
        count, first = self.solver.penetrations()
        self.stats.max_penetrations = max(self.stats.max_penetrations, count)
        if count:
            s = self.solver.state
            raise SimulationError("wall_penetration", f"{count} fluid particle(s) inside a wall at "
                                  f"t = {self.stats.t_s:.6g} s, step {step}; first: particle {first} at "
                                  f"({s.x[first]:.6g}, {s.y[first]:.6g}) m")

    def _sample(self) -> None:
        for obs in self.observers:
            obs.sample(self.stats.t_s, self)

    def run(self) -> LoopStats:
        solver, stats = self.solver, self.stats
        start = time.perf_counter()
        last_progress = -1.0
        eps = 1e-12 * max(self.end_time_s, 1.0)
        n_samples = 0
        step = 0
        rates_current = False     # rates (and cell list) belong to the present state
        try:
            solver.sort_fluid_by_cell()
            solver.evaluate()
            rates_current = True
            self._sample()
            next_sample = self.sample_interval_s
            while stats.t_s < self.end_time_s - eps:
                if step % self.reorder_interval_steps == 0 and step > 0:
                    solver.sort_fluid_by_cell()
                    rates_current = False
                if not rates_current:
                    solver.evaluate()
                dt = self.fixed_dt_s if self.fixed_dt_s is not None else solver.stable_dt(self.cfl)
                if not dt > self.dt_floor_s:
                    raise SimulationError("dt_collapse", f"time step {dt:.3g} s fell below the floor "
                                          f"{self.dt_floor_s:g} s at t = {stats.t_s:.6g} s, step {step}")
                # reach the next sample (or the end) in equal steps no longer than dt
                remaining = min(next_sample, self.end_time_s) - stats.t_s
                dt = remaining / math.ceil(remaining / dt - 1e-9)
                solver.save_level_n()
                solver.update_from_level_n(0.5 * dt)      # predictor: phi^n + dt/2 F(phi^n)
                solver.evaluate()                         # F(phi^{n+1/2})
                solver.update_from_level_n(dt)            # phi^{n+1} = phi^n + dt F(phi^{n+1/2})
                rates_current = False
                stats.t_s += dt
                step += 1
                stats.steps = step
                stats.dt_min_s = min(stats.dt_min_s, dt)
                stats.dt_max_s = max(stats.dt_max_s, dt)
                self._guard(step)
                if stats.t_s >= next_sample - eps:
                    n_samples += 1
                    if abs(stats.t_s - next_sample) <= eps:
                        stats.t_s = next_sample   # remove round-off so samples fall on the grid
                    self._check_penetration(step)
                    solver.evaluate()         # probes read pressures and the cell list of this state
                    rates_current = True
                    self._sample()
                    next_sample = (n_samples + 1) * self.sample_interval_s
                if self.progress is not None:
                    now = time.perf_counter()
                    if now - last_progress > 0.25:
                        self.progress(stats.t_s, step)
                        last_progress = now
        finally:
            stats.wall_time_s = time.perf_counter() - start
        if self.progress is not None:
            self.progress(stats.t_s, step)
        return stats
