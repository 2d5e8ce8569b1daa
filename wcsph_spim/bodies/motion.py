"""Rigid-body motions. Each gives the body origin's position, velocity and acceleration at the
stages of the predictor-corrector; only free fall carries dynamics state.

Stage protocol, matching the fluid's Monaghan (1989) predictor-corrector:
`save_level_n()` at t_n, then `advance(t_n, dt, force)` twice: with dt/2 and the force at t_n
(predictor), then with dt and the force at t_n + dt/2 (final).
"""

from __future__ import annotations

from dataclasses import astuple, dataclass, field

import numpy as np

from ..core import Checkpointed


@dataclass
class Kinematics:
    x: float
    y: float
    vx: float
    vy: float
    ax: float = 0.0
    ay: float = 0.0


class KinematicsState(Checkpointed):
    """A motion's checkpointed state is its present kinematics (free fall's also its level n), each
    stored as the 6-vector (x, y, vx, vy, ax, ay)."""

    CHECKPOINT_FIELDS = ("now",)

    def checkpoint_state(self) -> dict:
        return {name: np.array(astuple(getattr(self, name))) for name in self.CHECKPOINT_FIELDS}

    def restore_state(self, values: dict) -> None:
        for name, value in values.items():
            setattr(self, name, Kinematics(*(float(v) for v in value)))


@dataclass
class ConstantVelocity(KinematicsState):
    x0: float
    y0: float
    vx: float
    vy: float
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        self.now = Kinematics(self.x0, self.y0, self.vx, self.vy)

    def save_level_n(self) -> None:
        pass

    def advance(self, t_n: float, dt: float, force: np.ndarray) -> None:
        t = t_n + dt
        self.now = Kinematics(self.x0 + self.vx * t, self.y0 + self.vy * t, self.vx, self.vy)

    def first_contact_time(self, gap: float, g: float) -> float:
        return gap / -self.vy if gap > 0 and self.vy < 0 else 0.0

    def travel_bounds(self, end_s: float) -> tuple[float, float, float, float]:
        """(dx_min, dx_max, dy_min, dy_max) [m]: the range of the displacement over [0, end_s]."""
        return min(0.0, self.vx * end_s), max(0.0, self.vx * end_s), min(0.0, self.vy * end_s), max(0.0, self.vy * end_s)


@dataclass
class VelocityHistory(KinematicsState):
    """v(t) interpolated linearly in a table; x(t) its exact integral; a(t) its slope."""

    x0: float
    y0: float
    t: np.ndarray
    vx_table: np.ndarray
    vy_table: np.ndarray
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        dt = np.diff(self.t)
        self._x_table = self.x0 + np.concatenate([[0.0], np.cumsum(0.5 * dt * (self.vx_table[1:] + self.vx_table[:-1]))])
        self._y_table = self.y0 + np.concatenate([[0.0], np.cumsum(0.5 * dt * (self.vy_table[1:] + self.vy_table[:-1]))])
        self.now = self._at(0.0)

    def _at(self, t: float) -> Kinematics:
        t = min(max(t, self.t[0]), self.t[-1])
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.t.size - 2))
        h = self.t[i + 1] - self.t[i]
        s = t - self.t[i]
        ax = (self.vx_table[i + 1] - self.vx_table[i]) / h
        ay = (self.vy_table[i + 1] - self.vy_table[i]) / h
        vx = self.vx_table[i] + ax * s
        vy = self.vy_table[i] + ay * s
        return Kinematics(self._x_table[i] + self.vx_table[i] * s + 0.5 * ax * s * s,
                          self._y_table[i] + self.vy_table[i] * s + 0.5 * ay * s * s, vx, vy, ax, ay)

    def save_level_n(self) -> None:
        pass

    def advance(self, t_n: float, dt: float, force: np.ndarray) -> None:
        self.now = self._at(t_n + dt)

    def travel_bounds(self, end_s: float) -> tuple[float, float, float, float]:
        """(dx_min, dx_max, dy_min, dy_max) [m]: the range of the displacement at the table's times up
        to end_s and at end_s."""
        at = [self._at(t) for t in np.append(self.t[self.t < end_s], end_s)]
        dx = [k.x - self.x0 for k in at] + [0.0]
        dy = [k.y - self.y0 for k in at] + [0.0]
        return min(dx), max(dx), min(dy), max(dy)

    def first_contact_time(self, gap: float, g: float) -> float:
        if gap <= 0:
            return 0.0
        drop = self.y0 - self._y_table
        hit = np.flatnonzero(drop >= gap)
        if hit.size == 0:
            return 0.0
        i = max(int(hit[0]) - 1, 0)
        return float(np.interp(gap, drop[i:i + 2], self.t[i:i + 2]))


@dataclass
class FreeFallHeave(KinematicsState):
    """M dV/dt = F_y - M g (heave only), integrated with the fluid's predictor-corrector."""

    CHECKPOINT_FIELDS = ("now", "_n")

    x0: float
    y0: float
    vy0: float
    mass: float
    g: float
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        self.now = Kinematics(self.x0, self.y0, 0.0, self.vy0, 0.0, -self.g)
        self._n = self.now

    def acceleration(self, force: np.ndarray) -> float:
        return force[1] / self.mass - self.g

    def save_level_n(self) -> None:
        self._n = self.now

    def advance(self, t_n: float, dt: float, force: np.ndarray) -> None:
        n = self._n
        ay = self.acceleration(force)
        # y^{n+1} = y^n + dt V(stage), V^{n+1} = V^n + dt A(stage), stage = n (predictor) or n+1/2
        self.now = Kinematics(n.x, n.y + dt * self.now.vy, 0.0, n.vy + dt * ay, 0.0, ay)

    def travel_bounds(self, end_s: float) -> tuple[float, float, float, float]:
        """(dx_min, dx_max, dy_min, dy_max) [m]: heave only, the fall no deeper than in air
        (V0 t - g t^2 / 2: the water holds it up) and no rise above the start."""
        fall = self.vy0 * end_s - 0.5 * self.g * end_s * end_s
        return 0.0, 0.0, min(0.0, fall), max(0.0, self.vy0 * end_s)

    def first_contact_time(self, gap: float, g: float) -> float:
        """Before contact only gravity acts: gap = -V0 t + g t^2 / 2."""
        if gap <= 0:
            return 0.0
        v = -self.vy0   # downward speed
        return (-v + np.sqrt(v * v + 2.0 * self.g * gap)) / self.g if self.g > 0 else gap / v
