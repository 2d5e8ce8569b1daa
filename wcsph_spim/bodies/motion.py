"""Rigid-body motions. Each gives the body origin's position, velocity and acceleration, and the
body's angle about its origin, at the stages of the predictor-corrector; only the free motions
(free fall here, three degrees of freedom in free_rigid.py) carry dynamics state.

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
    """The body origin's position [m], velocity [m/s] and acceleration [m/s^2]; the body's angle
    [rad] (counter-clockwise from its own frame), angular velocity [rad/s] and acceleration [rad/s^2]."""

    x: float
    y: float
    vx: float
    vy: float
    ax: float = 0.0
    ay: float = 0.0
    theta: float = 0.0
    omega: float = 0.0
    alpha: float = 0.0


class KinematicsState(Checkpointed):
    """A motion's checkpointed state is its present kinematics (free fall's also its level n), each
    stored as the 9-vector (x, y, vx, vy, ax, ay, theta, omega, alpha)."""

    CHECKPOINT_FIELDS = ("now",)
    rotates = False          # the body turns: dummies placed with the angle (False keeps translation only)
    rotates_freely = False   # the fluid's moment turns it (the moment is summed for its dynamics)

    def checkpoint_state(self) -> dict:
        return {name: np.array(astuple(getattr(self, name))) for name in self.CHECKPOINT_FIELDS}

    def restore_state(self, values: dict) -> None:
        for name, value in values.items():
            setattr(self, name, Kinematics(*(float(v) for v in value)))

    def accept(self, dt: float, load: np.ndarray) -> None:
        """The load that moves the body over [t_n, t_n + dt] (bookkeeping of the free motions)."""

    def balance_summary(self) -> dict:
        """A free motion's balances for summary.json (free_rigid.balances); a prescribed one has none."""
        return {}


@dataclass
class ConstantVelocity(KinematicsState):
    """The origin at a constant velocity; the body turning about it at a constant angular velocity."""

    x0: float
    y0: float
    vx: float
    vy: float
    theta0: float = 0.0          # angle at t = 0 [rad]
    omega: float = 0.0           # angular velocity [rad/s]
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        self.rotates = self.theta0 != 0.0 or self.omega != 0.0
        self.now = Kinematics(self.x0, self.y0, self.vx, self.vy, theta=self.theta0, omega=self.omega)

    def save_level_n(self) -> None:
        pass

    def advance(self, t_n: float, dt: float, load: np.ndarray) -> None:
        t = t_n + dt
        self.now = Kinematics(self.x0 + self.vx * t, self.y0 + self.vy * t, self.vx, self.vy,
                              theta=self.theta0 + self.omega * t, omega=self.omega)

    def first_contact_time(self, gap: float, g: float) -> float:
        return gap / -self.vy if gap > 0 and self.vy < 0 else 0.0

    def travel_bounds(self, end_s: float) -> tuple[float, float, float, float]:
        """(dx_min, dx_max, dy_min, dy_max) [m]: the range of the displacement over [0, end_s]."""
        return min(0.0, self.vx * end_s), max(0.0, self.vx * end_s), min(0.0, self.vy * end_s), max(0.0, self.vy * end_s)


def _integral_table(t: np.ndarray, rate: np.ndarray, start: float) -> np.ndarray:
    """The exact integral of a piecewise-linear rate at the table's times."""
    return start + np.concatenate([[0.0], np.cumsum(0.5 * np.diff(t) * (rate[1:] + rate[:-1]))])


def _piecewise(t_table, values, integral, i: int, s: float) -> tuple[float, float, float]:
    """(integral, value, slope) of a piecewise-linear table in interval i, s into it."""
    slope = (values[i + 1] - values[i]) / (t_table[i + 1] - t_table[i])
    return integral[i] + values[i] * s + 0.5 * slope * s * s, values[i] + slope * s, slope


@dataclass
class VelocityHistory(KinematicsState):
    """v(t) and omega(t) interpolated linearly in a table; x(t) and theta(t) their exact integrals;
    a(t) and alpha(t) their slopes. Without an omega column the body does not turn."""

    x0: float
    y0: float
    t: np.ndarray
    vx_table: np.ndarray
    vy_table: np.ndarray
    omega_table: np.ndarray | None = None
    theta0: float = 0.0
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        if self.omega_table is None:
            self.omega_table = np.zeros_like(self.t)
        self.rotates = self.theta0 != 0.0 or bool(np.any(self.omega_table != 0.0))
        self._x_table = _integral_table(self.t, self.vx_table, self.x0)
        self._y_table = _integral_table(self.t, self.vy_table, self.y0)
        self._theta_table = _integral_table(self.t, self.omega_table, self.theta0)
        self.now = self._at(0.0)

    def _at(self, t: float) -> Kinematics:
        t = min(max(t, self.t[0]), self.t[-1])
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.t.size - 2))
        s = t - self.t[i]
        x, vx, ax = _piecewise(self.t, self.vx_table, self._x_table, i, s)
        y, vy, ay = _piecewise(self.t, self.vy_table, self._y_table, i, s)
        theta, omega, alpha = _piecewise(self.t, self.omega_table, self._theta_table, i, s)
        return Kinematics(x, y, vx, vy, ax, ay, theta, omega, alpha)

    def save_level_n(self) -> None:
        pass

    def advance(self, t_n: float, dt: float, load: np.ndarray) -> None:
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
