"""A rigid body: a block of dummy particles moving with one motion (NUMERICS.md section 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..state import ParticleState
from .geometry import count_inside_polygon


@dataclass
class RigidBody:
    name: str
    group: int              # dummy group index: the fluid force on it is group_forces()[group]
    start: int              # its dummy particles are state indices start .. stop-1
    stop: int
    local_x: np.ndarray     # dummy offsets from the body origin [m]
    local_y: np.ndarray
    vertices: np.ndarray    # (k, 2) outline in body coordinates [m]
    motion: object          # ConstantVelocity | VelocityHistory | FreeFallHeave
    lowest_y_local: float   # lowest point of the outline, body coordinates [m]

    def place(self, state: ParticleState) -> None:
        """Move the dummy particles to the motion's current kinematics."""
        k = self.motion.now
        s = slice(self.start, self.stop)
        d = slice(self.start - state.n_fluid, self.stop - state.n_fluid)
        np.add(self.local_x, k.x, out=state.x[s])
        np.add(self.local_y, k.y, out=state.y[s])
        state.vx[s] = k.vx
        state.vy[s] = k.vy
        state.dummy_ax[d] = k.ax
        state.dummy_ay[d] = k.ay

    @property
    def speed(self) -> float:
        k = self.motion.now
        return float(np.hypot(k.vx, k.vy))

    def keel_depth(self, still_water_level: float) -> float:
        """Depth of the lowest point below the still water surface [m] (negative above it)."""
        return still_water_level - (self.motion.now.y + self.lowest_y_local)

    def penetrations(self, state: ParticleState, dx: float) -> tuple[int, int]:
        """Fluid particles past the body's first layer of dummy particles."""
        k = self.motion.now
        return count_inside_polygon(state.n_fluid, state.x, state.y, self.vertices, k.x, k.y, 0.5 * dx)
