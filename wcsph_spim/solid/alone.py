"""A solid without water, as a system of the time loop (core.System): each step it advances over
the step with the case's loads, sub-cycled at its own stable step; nothing of it moves with the
fluid's stages (there is no fluid)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .body import SolidBody


@dataclass
class SolidAlone:
    body: SolidBody
    loads: np.ndarray = field(init=False)          # the case's nodal loads over a step [N/m]

    kind = noun = "solid"
    group = None                                    # no dummies
    turns_freely = False
    wall_speed_m_per_s = 0.0

    def __post_init__(self) -> None:
        self.loads = np.zeros_like(self.body.solver.u)

    name = property(lambda self: self.body.name)
    solid = property(lambda self: self.body)

    def save_level_n(self) -> None:
        """The solver steps from its own state: nothing to keep."""

    def stage(self, t_n: float, h: float, state, load: np.ndarray, final: bool) -> None:
        """No fluid stages to move with."""

    def accept(self, dt: float, fluid, forces: np.ndarray, load: np.ndarray) -> None:
        """No fluid load."""

    def advance(self, t_n: float, dt: float, state) -> int:
        self.body.external_forces(t_n, self.loads)
        return self.body.solver.advance(dt, self.loads)

    def shift_dummies(self, delta: int) -> None:
        """No dummies."""

    def penetrations(self, state, dx: float, grid) -> tuple[int, int]:
        return 0, -1

    def checkpointed_parts(self, prefix: str) -> list:
        return [(prefix, self.body.solver), *self.body.solver.carrier.checkpointed_parts(f"{prefix}_carrier")]

    def summary(self, max_substeps: int, min_jacobian: float) -> dict:
        return {"solids": self.body.summary(max_substeps, min_jacobian)}
