"""Time integrators: the one home of the stepping (NUMERICS.md section 1, "Integration").

`Systems` holds the fluid and one list of the systems stepped beside it (core.System: rigid bodies,
elastic solids in the water, solids alone) and offers the same few stage operations for all:
- `save()`: keep the state at t_n (fluid positions, velocities, densities; each system's own);
- `stage(t_n, h, forces)`: phi = phi^n + h F for the fluid (with the rates last evaluated), and each
  system where the next evaluation sees it (a rigid body moved with the fluid's force on it, and
  its moment about the centre of mass if it turns freely; an elastic solid's nodes h ahead);
- `evaluate()`: the fluid's rates at the present state, and the fluid's force on every dummy group;
- `accept(dt, forces)`: the rates of the evaluation that moves the fluid over [t_n, t_n + dt] also
  load what is coupled to it: the impulse bookkeeping (exactly what the update applies: the group
  impulses, the free bodies' impulses, angular impulses and work) and the elastic solids' nodal
  loads (coupling.py);
- `advance_solids(t_n, dt)`: what steps on its own over the step (the solids, sub-cycled at their
  own stable step).

An integrator calls them in its order; the time loop only asks it for a step. Both integrators are
second order (tests/test_timeloop.py) and differ in one thing, the rates of the predictor:

- `PredictorCorrector` (Monaghan 1989, the paper's): F(phi^n) evaluated afresh, two evaluations a
  step: phi^{n+1/2} = phi^n + dt/2 F(phi^n), phi^{n+1} = phi^n + dt F(phi^{n+1/2}).
- `PredictEvaluateCorrect` (PySPH's `PECIntegrator`): the predictor reuses the rates of the previous
  step's midpoint evaluation, so one evaluation a step; the midpoint state is then off by O(dt^2),
  which keeps the step second order. At a probe sample it refreshes only what probes read of the
  state (cell list, pressures), not the rates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from .core import Checkpointed, System
from .fluid import readings
from .fluid.shifting import shift_fluid
from .fluid.solver import FluidSolver, stable_dt


@dataclass
class Systems(Checkpointed):
    """The fluid and one list of the systems stepped beside it (core.System: rigid bodies, elastic
    solids in the water, solids alone), each given its share of the fluid's last evaluation."""

    CHECKPOINT_FIELDS = ('rates_current', 'group_impulse', 'body_load', 'loads_current')

    fluid: FluidSolver | None
    members: list[System] = field(default_factory=list)
    track_impulse: bool = False                        # accumulate group_impulse (an impulse probe asks)

    def __post_init__(self) -> None:
        groups = self.fluid.rates.group_accel.shape[1] if self.fluid is not None else 0
        self.group_impulse = np.zeros((groups, 2))
        self._needs_forces = self.track_impulse or any(m.group is not None for m in self.members)
        self.rates_current = False     # the fluid's rates (and cell list) belong to the present state
        self._forces = None            # the fluid's force on each group from the last evaluation
        # each system's (F_x, F_y, moment) from the last evaluation, taken with the systems where
        # that evaluation saw them (checkpointed: a restored run has moved them since)
        self.body_load = np.zeros((len(self.members), 3))
        self.loads_current = False

    def forces(self) -> np.ndarray | None:
        """The fluid's force on each dummy group, from the last evaluation (None if nothing needs it)."""
        if self.fluid is None or not self._needs_forces:
            return None
        if self._forces is None:       # e.g. after a checkpoint restored the rates
            self._forces = readings.group_forces(self.fluid)
        return self._forces

    def loads_changed(self) -> None:
        """The rates' group accelerations and node forces were written outside an evaluation (the
        time steps by level put a cycle's means there): forces and loads are taken afresh."""
        self.rates_current = False
        self._forces = None
        self.loads_current = False

    def save(self) -> None:
        self.fluid.level_n.save(self.fluid.state)
        for m in self.members:
            m.save_level_n()

    def body_loads(self, forces) -> np.ndarray:
        """Each system's (F_x, F_y [N/m], moment about its centre of mass [N m/m]) from the last
        evaluation; the moment is summed only for the systems that turn freely, none for a system
        out of the water."""
        if not self.loads_current:
            for load, m in zip(self.body_load, self.members):
                if m.group is None:
                    continue
                load[:2] = forces[m.group]
                load[2] = m.moment(self.fluid.state, self.fluid.rates.dummy_force) if m.turns_freely else 0.0
            self.loads_current = True
        return self.body_load

    def stage(self, t_n: float, h: float, forces, final: bool = False) -> None:
        """`final`: the step's last stage (its result is the next step's phi^n, shifted if the case
        asks for particle shifting)."""
        loads = self.body_loads(forces)
        self.fluid.update_from_level_n(h, final)
        if final:
            shift_fluid(self.fluid)
        for m, load in zip(self.members, loads):
            m.stage(t_n, h, self.fluid.state, load, final)
        self.rates_current = False

    def evaluate(self):
        self.fluid.evaluate()
        self.rates_current = True
        self._forces = None
        self.loads_current = False
        return self.forces()

    def accept(self, dt: float, forces) -> None:
        if self.track_impulse:
            self.group_impulse += dt * forces
        for m, load in zip(self.members, self.body_loads(forces)):
            m.accept(dt, self.fluid, forces, load)

    def advance_solids(self, t_n: float, dt: float) -> int:
        """What steps on its own over [t_n, t_n + dt] (the solids); returns the most substeps any took."""
        state = self.fluid.state if self.fluid is not None else None
        return max((m.advance(t_n, dt, state) for m in self.members), default=0)


class PredictorCorrector:
    """Monaghan (1989): the predictor with F(phi^n), evaluated at the start of every step (reused when
    a probe sample has just evaluated the same state); two evaluations a step."""

    name = "predictor_corrector"

    def prepare(self, systems: Systems) -> None:
        """Rates for choosing dt and for the predictor: those of phi^n."""
        if systems.fluid is not None and not systems.rates_current:
            systems.evaluate()

    @staticmethod
    def fit_step(remaining_s: float, stable_s: float) -> float:
        """The step that covers the time to the next sample in equal steps within the stable one."""
        return remaining_s / math.ceil(remaining_s / stable_s - 1e-9)

    def stable_dt(self, fluid: FluidSolver, cfl: float, body_speed: float) -> float:
        """The fluid's CFL and force step (FluidSolver.stable_dt), every particle at the finest h."""
        return stable_dt(fluid, cfl, body_speed)

    def step(self, systems: Systems, t_n: float, dt: float) -> int:
        """One step; returns the most solid substeps taken in it."""
        if systems.fluid is not None:
            forces = systems.forces()
            systems.save()
            systems.stage(t_n, 0.5 * dt, forces)       # predictor: phi^n + dt/2 F
            forces = systems.evaluate()               # F(phi^{n+1/2})
            systems.accept(dt, forces)
            systems.stage(t_n, dt, forces, final=True)  # phi^{n+1} = phi^n + dt F(phi^{n+1/2})
        return systems.advance_solids(t_n, dt)

    def at_sample(self, systems: Systems) -> None:
        """Probes read pressures and the cell list of the sampled state: a full evaluation, which the
        next step then uses as its F(phi^n)."""
        if systems.fluid is not None:
            systems.evaluate()


class PredictEvaluateCorrect(PredictorCorrector):
    """PySPH's PEC: the predictor reuses the rates of the last (midpoint) evaluation; one evaluation
    a step. Force probes read the force of that evaluation, the one the step applied."""

    name = "predict_evaluate_correct"

    def prepare(self, systems: Systems) -> None:
        """The last evaluation's rates serve (the run's first step has the initial evaluation's)."""

    def at_sample(self, systems: Systems) -> None:
        if systems.fluid is not None:
            systems.fluid.refresh_pressures()


INTEGRATORS = {cls.name: cls for cls in (PredictorCorrector, PredictEvaluateCorrect)}
