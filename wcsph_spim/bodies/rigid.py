"""A rigid body: a block of dummy particles moving with one motion (NUMERICS.md section 3).

Body coordinates are the shape's own frame; the body sits at its motion's origin, turned by the
motion's angle theta about it: r = o + R(theta) r_local. The dummies of a turning body move with
v = v_o + omega x (r - o) and accelerate with a = a_o + alpha x (r - o) - omega^2 (r - o), the wall
acceleration of the Adami et al. (2012) dummy pressure (NUMERICS.md section 3). A motion that never
turns places its dummies by translation alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..state import ParticleState
from .geometry import count_inside_polygon
from .motion import KinematicsState


@dataclass
class RigidBody:
    """A system of the time loop (core.System): moved at every fluid stage by its motion."""

    kind = noun = "body"
    solid = None                  # no ES-PIM solid

    name: str
    group: int              # dummy group index: the fluid force on it is group_forces()[group]
    start: int              # its dummy particles are state indices start .. stop-1
    stop: int
    local_x: np.ndarray     # dummy offsets from the body origin, body coordinates [m]
    local_y: np.ndarray
    vertices: np.ndarray    # (k, 2) outline in body coordinates [m]
    motion: KinematicsState  # ConstantVelocity | VelocityHistory | FreeRigid (free_rigid.py)
    com_local: tuple[float, float] = (0.0, 0.0)   # centre of mass, body coordinates [m]: moments about it

    # -- as a system of the time loop (core.System) ----------------------------------------
    turns_freely = property(lambda self: self.motion.rotates_freely)

    def save_level_n(self) -> None:
        self.motion.save_level_n()

    def stage(self, t_n: float, h: float, state: ParticleState, load: np.ndarray, final: bool) -> None:
        self.motion.advance(t_n, h, load)
        self.place(state)

    def accept(self, dt: float, fluid, forces: np.ndarray, load: np.ndarray) -> None:
        self.motion.accept(dt, load)

    def advance(self, t_n: float, dt: float, state: ParticleState | None) -> int:
        return 0                  # it moves with the fluid's stages, nothing of its own between them

    def shift_dummies(self, delta: int) -> None:
        self.start += delta
        self.stop += delta

    def checkpointed_parts(self, prefix: str) -> list:
        return [(f"{prefix}_motion", self.motion)]

    def summary(self, max_substeps: int, min_jacobian: float) -> dict:
        balances = self.motion.balance_summary()
        return {"free_bodies": {"name": self.name, **balances}} if balances else {}

    def place(self, state: ParticleState) -> None:
        """Move the dummy particles to the motion's current kinematics."""
        k = self.motion.now
        s = slice(self.start, self.stop)
        d = slice(self.start - state.n_fluid, self.stop - state.n_fluid)
        if not self.motion.rotates:
            np.add(self.local_x, k.x, out=state.x[s])
            np.add(self.local_y, k.y, out=state.y[s])
            state.vx[s] = k.vx
            state.vy[s] = k.vy
            state.dummy_ax[d] = k.ax
            state.dummy_ay[d] = k.ay
            return
        c, sn = math.cos(k.theta), math.sin(k.theta)
        rx = c * self.local_x - sn * self.local_y          # R(theta) r_local
        ry = sn * self.local_x + c * self.local_y
        np.add(rx, k.x, out=state.x[s])
        np.add(ry, k.y, out=state.y[s])
        np.add(k.vx, -k.omega * ry, out=state.vx[s])
        np.add(k.vy, k.omega * rx, out=state.vy[s])
        w2 = k.omega * k.omega
        np.add(k.ax, -k.alpha * ry - w2 * rx, out=state.dummy_ax[d])
        np.add(k.ay, k.alpha * rx - w2 * ry, out=state.dummy_ay[d])

    def to_world(self, lx, ly) -> tuple[np.ndarray, np.ndarray]:
        """Body coordinates -> world coordinates at the present position [m]."""
        k = self.motion.now
        if not self.motion.rotates:
            return np.asarray(lx) + k.x, np.asarray(ly) + k.y
        c, s = math.cos(k.theta), math.sin(k.theta)
        return k.x + c * np.asarray(lx) - s * np.asarray(ly), k.y + s * np.asarray(lx) + c * np.asarray(ly)

    def to_body(self, wx, wy) -> tuple[np.ndarray, np.ndarray]:
        """World coordinates -> body coordinates at the present position [m]."""
        k = self.motion.now
        dx, dy = np.asarray(wx) - k.x, np.asarray(wy) - k.y
        if not self.motion.rotates:
            return dx, dy
        c, s = math.cos(k.theta), math.sin(k.theta)
        return c * dx + s * dy, -s * dx + c * dy

    def centre_of_mass(self) -> tuple[float, float]:
        """World position of the centre of mass [m]."""
        return tuple(float(c) for c in self.to_world(self.com_local[0], self.com_local[1]))

    def moment(self, state: ParticleState, dummy_force: np.ndarray) -> float:
        """The fluid's moment about the centre of mass [N m/m], counter-clockwise positive: the sum of
        (r_i - X_G) x f_i over the body's dummies, f_i the fluid's force on each (its share of the
        pair forces, `dummy_force` of all dummies)."""
        gx, gy = self.centre_of_mass()
        s = slice(self.start, self.stop)
        f = dummy_force[self.start - state.n_fluid:self.stop - state.n_fluid]
        return float(np.sum((state.x[s] - gx) * f[:, 1]) - np.sum((state.y[s] - gy) * f[:, 0]))

    @property
    def wall_speed_m_per_s(self) -> float:
        """The largest speed of any point of the outline [m/s] (the origin's without turning)."""
        k = self.motion.now
        if not self.motion.rotates or k.omega == 0.0:
            return float(np.hypot(k.vx, k.vy))
        r = np.hypot(self.vertices[:, 0], self.vertices[:, 1]).max()
        return float(np.hypot(k.vx, k.vy) + abs(k.omega) * r)

    def world_vertices(self) -> np.ndarray:
        return np.column_stack(self.to_world(self.vertices[:, 0], self.vertices[:, 1]))

    def keel_depth(self, still_water_level: float) -> float:
        """Depth of the lowest point below the still water surface [m] (negative above it)."""
        return still_water_level - float(self.world_vertices()[:, 1].min())

    def penetrations(self, state: ParticleState, dx: float, grid=None) -> tuple[int, int]:
        """Fluid particles past the body's first layer of dummy particles."""
        k = self.motion.now
        if not self.motion.rotates:
            return count_inside_polygon(state.n_fluid, state.x, state.y, self.vertices, k.x, k.y, 0.5 * dx)
        return count_inside_polygon(state.n_fluid, state.x, state.y, self.world_vertices() - [k.x, k.y],
                                    k.x, k.y, 0.5 * dx)
