"""The one time loop every case runs through.

Each step: the integrator prepares the rates dt is chosen from; dt from the CFL and force criteria
(or the case's fixed dt; without fluid, the solids' stable step), reduced so that sample times are
hit exactly; the integrator takes the step (integrators.py: fluid, rigid bodies, coupled and lone
solids); guards stop the run with a named cause. At every sample time the integrator brings what
probes read up to the sampled state, then the observers sample. A scene without fluid, bodies or
solids simply has none of those parts.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, fields
from typing import Callable, Protocol

import numpy as np

from .fluid.solver import FluidSolver
from .integrators import PredictEvaluateCorrect, PredictorCorrector, Systems
from . import guards
from .errors import Interrupted, SimulationError
from .core import Checkpointed, System


class Observer(Protocol):
    def sample(self, t_s: float, loop: "TimeLoop") -> None: ...


class ParticleChanger(Protocol):
    """A pass that changes the water's particles every `interval_steps` steps (adaptivity.SplitMerge)."""

    interval_steps: int

    def adapt(self, solver: FluidSolver) -> tuple[dict, np.ndarray] | None: ...


@dataclass
class LoopStats(Checkpointed):
    steps: int = 0
    dt_min_s: float = math.inf
    dt_max_s: float = 0.0
    max_density_deviation: float = 0.0           # off the free surface
    max_density_deviation_all: float = 0.0       # every fluid particle, spray included
    max_penetrations: int = 0
    min_jacobian: float = 1.0                    # smallest det F of any solid element
    max_solid_substeps: int = 0
    wall_time_s: float = 0.0
    t_s: float = 0.0

    def record_step(self, dt: float, step: int) -> None:
        self.t_s += dt
        self.steps = step
        self.dt_min_s = min(self.dt_min_s, dt)
        self.dt_max_s = max(self.dt_max_s, dt)


LoopStats.CHECKPOINT_FIELDS = tuple(f.name for f in fields(LoopStats))   # every statistic is the run's state


@dataclass
class TimeLoop(Checkpointed):
    CHECKPOINT_FIELDS = ('step', 'n_samples', 'next_sample')

    solver: FluidSolver | None
    end_time_s: float
    cfl: float
    fixed_dt_s: float | None
    sample_interval_s: float
    observers: list[Observer] = field(default_factory=list)
    members: list[System] = field(default_factory=list)   # rigid bodies, elastic solids, solids alone
    reorder_interval_steps: int = 25
    density_deviation_limit: float = 0.2
    dt_floor_s: float = 1e-12
    progress: Callable[[float, int], None] | None = None
    stats: LoopStats = field(default_factory=LoopStats)
    track_impulse: bool = False     # accumulate group_impulse (only when a probe asks for it)
    checkpoint_interval_steps: int | None = None
    checkpoint: Callable[["TimeLoop"], None] | None = None   # writes the state (io/checkpoint.py)
    integrator: PredictorCorrector = field(default_factory=PredictEvaluateCorrect)   # integrators.py
    adaptivity: ParticleChanger | None = None   # split and merge every interval_steps; None: off

    def __post_init__(self) -> None:
        self.systems = Systems(fluid=self.solver, members=self.members, track_impulse=self.track_impulse)
        self.step = 0                 # the loop's own position: part of a checkpoint
        self.n_samples = 0
        self.next_sample = self.sample_interval_s
        self.stop_requested = False   # set by a signal handler: checkpoint, then stop

    def solids(self) -> list:
        """The ES-PIM solids of the systems (solid/body.SolidBody), in the water or alone."""
        return [m.solid for m in self.members if m.solid is not None]

    @property
    def t_s(self) -> float:
        return self.stats.t_s

    # -- stepping --------------------------------------------------------------------------
    def _sample(self) -> None:
        for obs in self.observers:
            obs.sample(self.stats.t_s, self)

    def checkpointed_parts(self) -> list:
        """(stable name, object) of everything whose state makes up the run (`checkpointed_parts`)."""
        return checkpointed_parts(self)

    def run(self, resume: bool = False) -> LoopStats:
        """From t = 0, or (resume) from the state a checkpoint restored into this loop."""
        solver, stats = self.solver, self.stats
        start = time.perf_counter()
        wall_before = stats.wall_time_s if resume else 0.0
        last_progress = -1.0
        eps = 1e-12 * max(self.end_time_s, 1.0)
        try:
            if not resume:
                if solver is not None:
                    solver.sort_fluid_by_cell()
                    self.systems.evaluate()
                self._sample()
                self.next_sample = self.sample_interval_s
            while stats.t_s < self.end_time_s - eps:
                if self.stop_requested:
                    if self.checkpoint is not None:
                        stats.wall_time_s = wall_before + time.perf_counter() - start
                        self.checkpoint(self)
                    raise Interrupted(f"stopped by a signal at t = {stats.t_s:.6g} s, step {self.step}")
                self._one_step(eps)
                if self.checkpoint is not None and self.checkpoint_interval_steps \
                        and self.step % self.checkpoint_interval_steps == 0:
                    stats.wall_time_s = wall_before + time.perf_counter() - start
                    self.checkpoint(self)
                if self.progress is not None:
                    now = time.perf_counter()
                    if now - last_progress > 0.25:
                        self.progress(stats.t_s, self.step)
                        last_progress = now
            stats.wall_time_s = wall_before + time.perf_counter() - start
            if self.checkpoint is not None and self.checkpoint_interval_steps:
                self.checkpoint(self)     # a finished run can be extended: run --resume --end-time LATER
        except SimulationError as exc:
            if "t = " not in str(exc):       # raised below the loop (cell list): say when
                raise SimulationError(exc.cause, f"{exc} at t = {stats.t_s:.6g} s, step {self.step}") from None
            raise
        finally:
            stats.wall_time_s = wall_before + time.perf_counter() - start
        if self.progress is not None:
            self.progress(stats.t_s, self.step)
        return stats

    def replace_fluid(self, fluid: dict, kernel_sum: np.ndarray) -> None:
        """The one place where the fluid count changes (splitting and merging, a restored checkpoint):
        the solver takes the new fluid and every dummy index moves by the change in count."""
        delta = self.solver.replace_fluid(fluid, kernel_sum)
        for m in self.members:
            m.shift_dummies(delta)

    def _one_step(self, eps: float) -> None:
        solver, stats = self.solver, self.stats
        sorted_now = (self.adaptivity is not None and self.step > 0
                      and self.step % self.adaptivity.interval_steps == 0 and adapt(self))
        if solver is not None and self.step % self.reorder_interval_steps == 0 and self.step > 0 and not sorted_now:
            solver.sort_fluid_by_cell()           # the rates are permuted with the particles
        self.integrator.prepare(self.systems)
        dt = step_dt(self)
        substeps = self.integrator.step(self.systems, stats.t_s, dt)
        stats.max_solid_substeps = max(stats.max_solid_substeps, substeps)
        self.step += 1
        stats.record_step(dt, self.step)
        guards.after_step(stats, solver, self.solids(), self.density_deviation_limit, self.step)
        if stats.t_s >= self.next_sample - eps:
            self.n_samples += 1
            if abs(stats.t_s - self.next_sample) <= eps:
                stats.t_s = self.next_sample   # remove round-off so samples fall on the grid
            self.integrator.at_sample(self.systems)   # probes read pressures and the cell list of this state
            guards.at_sample(stats, solver, self.members, self.solids(), self.step)
            self._sample()
            self.next_sample = (self.n_samples + 1) * self.sample_interval_s


def stable_dt(loop: TimeLoop) -> float:
    """The case's fixed dt, or the fluid's CFL and force criteria (the bodies' speed included), or,
    without fluid, the solids' stable step."""
    if loop.fixed_dt_s is not None:
        return loop.fixed_dt_s
    if loop.solver is not None:
        wall_speed = max((m.wall_speed_m_per_s for m in loop.members), default=0.0)
        return loop.integrator.stable_dt(loop.solver, loop.cfl, wall_speed)
    return min(s.solver.stable_dt for s in loop.solids())


def step_dt(loop: TimeLoop) -> float:
    """The stable dt, reduced so that the next sample (or the end) is reached in equal steps; a dt
    below the floor stops the run (`dt_collapse`)."""
    dt = stable_dt(loop)
    if not dt > loop.dt_floor_s:
        raise SimulationError("dt_collapse", f"time step {dt:.3g} s fell below the floor "
                              f"{loop.dt_floor_s:g} s at t = {loop.stats.t_s:.6g} s, step {loop.step}")
    remaining = min(loop.next_sample, loop.end_time_s) - loop.stats.t_s
    return loop.integrator.fit_step(remaining, dt)


def checkpointed_parts(loop: TimeLoop) -> list:
    """(stable name, object) of everything whose state makes up the run, each a `Checkpointed`;
    the names are the checkpoint file's groups."""
    out = [("loop", loop), ("systems", loop.systems), ("stats", loop.stats)]
    if loop.solver is not None:
        out += [("fluid", loop.solver), ("particles", loop.solver.state), ("rates", loop.solver.rates)]
    if loop.adaptivity is not None:
        out.append(("adaptivity", loop.adaptivity))
    if isinstance(loop.integrator, Checkpointed) and loop.integrator.CHECKPOINT_FIELDS:
        out.append(("integrator", loop.integrator))      # the time steps by level: each level's steps
    counted: dict[str, int] = {}         # each kind numbered apart: body0, body1, elastic0, ...
    for m in loop.members:
        i = counted[m.kind] = counted.get(m.kind, -1) + 1
        out += m.checkpointed_parts(f"{m.kind}{i}")
    for i, obs in enumerate(loop.observers):
        parts = getattr(obs, "checkpointed_parts", None)     # a probe recorder or a field recorder
        if parts is not None:
            out += parts(f"observer{i}")
    return out


def adapt(loop: TimeLoop) -> bool:
    """A split-and-merge pass; when it changed the water, the particles are cell-ordered and the
    rates evaluated afresh (the next step's F(phi^n)). Returns whether it sorted them."""
    new = loop.adaptivity.adapt(loop.solver)
    if new is None:
        return False
    loop.replace_fluid(*new)
    loop.solver.sort_fluid_by_cell()
    loop.systems.evaluate()
    return True
