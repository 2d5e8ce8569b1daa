"""Time integrators: the one home of the stepping (NUMERICS.md section 1, "Integration").

Every system of a scene offers the same few stage operations through `Systems`:
- `save()`: keep the state at t_n (fluid positions, velocities, densities; each body's kinematics);
- `stage(t_n, h, forces)`: phi = phi^n + h F for the fluid (with the rates last evaluated) and for
  each rigid body (with the fluid's force on it, and its moment about the centre of mass for a
  body that turns freely);
- `evaluate()`: the fluid's rates at the present state, and the fluid's force on every dummy group;
- `accept(dt, forces)`: the rates of the evaluation that moves the fluid over [t_n, t_n + dt] also
  load what is coupled to it: the impulse bookkeeping (exactly what the update applies: the group
  impulses, the free bodies' impulses, angular impulses and work) and the elastic solids' nodal
  loads (coupling.py);
- `advance_solids(t_n, dt)`: the solids over the step, sub-cycled at their own stable step.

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
from .bodies.rigid import RigidBody
from .core import Checkpointed
from .coupling import ElasticBody
from .fluid import readings
from .fluid.shifting import shift_fluid
from .fluid.solver import FluidSolver, stable_dt
from .solid.body import SolidBody


@dataclass
class Systems(Checkpointed):
    """The fluid, its rigid bodies, the elastic solids coupled to it and the solids alone."""

    CHECKPOINT_FIELDS = ('rates_current', 'group_impulse', 'body_load', 'loads_current')

    fluid: FluidSolver | None
    bodies: list[RigidBody] = field(default_factory=list)
    elastic: list[ElasticBody] = field(default_factory=list)
    solids: list[SolidBody] = field(default_factory=list)       # without fluid
    track_impulse: bool = False                        # accumulate group_impulse (an impulse probe asks)

    def __post_init__(self) -> None:
        groups = self.fluid.rates.group_accel.shape[1] if self.fluid is not None else 0
        self.group_impulse = np.zeros((groups, 2))
        self._solid_loads = [np.zeros_like(s.solver.u) for s in self.solids]
        self._needs_forces = bool(self.bodies or self.elastic or self.track_impulse)
        self.rates_current = False     # the fluid's rates (and cell list) belong to the present state
        self._forces = None            # the fluid's force on each group from the last evaluation
        # each rigid body's (F_x, F_y, moment) from the last evaluation, taken with the bodies where
        # that evaluation saw them (checkpointed: a restored run has moved them since)
        self.body_load = np.zeros((len(self.bodies), 3))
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
        for body in self.bodies:
            body.motion.save_level_n()

    def body_loads(self, forces) -> list:
        """Each rigid body's (F_x, F_y [N/m], moment about its centre of mass [N m/m]) from the last
        evaluation; the moment is summed only for the bodies that turn freely."""
        if not self.loads_current:
            for load, body in zip(self.body_load, self.bodies):
                load[:2] = forces[body.group]
                load[2] = body.moment(self.fluid.state, self.fluid.rates.dummy_force) if body.motion.rotates_freely else 0.0
            self.loads_current = True
        return self.body_load

    def stage(self, t_n: float, h: float, forces, final: bool = False) -> None:
        """`final`: the step's last stage (its result is the next step's phi^n, shifted if the case
        asks for particle shifting)."""
        loads = self.body_loads(forces)
        self.fluid.update_from_level_n(h, final)
        if final:
            shift_fluid(self.fluid)
        for body, load in zip(self.bodies, loads):
            body.motion.advance(t_n, h, load)
            body.place(self.fluid.state)
        if not final:                  # the evaluation after this stage sees the solids at t_n + h
            for e in self.elastic:
                e.place(self.fluid.state, ahead_s=h)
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
        for body, load in zip(self.bodies, self.body_loads(forces)):
            body.motion.accept(dt, load)
        for e in self.elastic:
            e.take_fluid_load(self.fluid, forces, dt)

    def advance_solids(self, t_n: float, dt: float) -> int:
        """The solids over [t_n, t_n + dt]; returns the most substeps any of them took."""
        substeps = 0
        for body, load in zip(self.solids, self._solid_loads):
            body.external_forces(t_n, load)
            substeps = max(substeps, body.solver.advance(dt, load))
        for e in self.elastic:
            substeps = max(substeps, e.advance(t_n, dt, self.fluid.state))
        return substeps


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
