"""A rigid body free in surge, heave and roll: Newton and Euler about its centre of mass,

    M dV/dt = F - M g e_y,        I d(omega)/dt = M_G,

F the fluid's force on the body, M_G its moment about the centre of mass G, I the moment of inertia
about G (per metre of depth). A fixed degree of freedom keeps its initial velocity (its acceleration
is zero: the constraint takes the rest); a heave-only free fall is this body with x and rotation
held. Integrated with the fluid's stages: phi^{n+1} = phi^n + dt (rates at the stage), for G's
position and velocity and for the angle and angular velocity; a solid's free carrier (solid/carrier.py)
is this body too, stepped inside the solid's central-difference substeps (`kick`, `drift`).

The body's origin, which places its dummy particles, follows from G: o = X_G - R(theta) c, with c
the centre of mass in body coordinates; its velocity V + omega x (o - X_G) and acceleration
A + alpha x (o - X_G) - omega^2 (o - X_G) are what the dummies of a turning body take (rigid.py).

Bookkeeping for the balances (docs/NUMERICS-notes.md item 33): `accept` adds, with the rates of the
evaluation that moves the fluid over the step, the fluid's impulse dt F, its angular impulse dt M_G,
and its work dt (F . (V^n + V^{n+1}) / 2 + M_G (omega^n + omega^{n+1}) / 2), which is exactly the
kinetic energy the update gives the body; gravity's impulse and work likewise.
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass, field

import numpy as np

from .motion import Kinematics, KinematicsState


def origin_kinematics(com: Kinematics, cx: float, cy: float) -> Kinematics:
    """The body origin's kinematics from the centre of mass's (c = (cx, cy) in body coordinates)."""
    c, s = math.cos(com.theta), math.sin(com.theta)
    rx, ry = -(c * cx - s * cy), -(s * cx + c * cy)          # o - X_G = -R(theta) c
    w, al = com.omega, com.alpha
    return Kinematics(com.x + rx, com.y + ry, com.vx - w * ry, com.vy + w * rx,
                      com.ax - al * ry - w * w * rx, com.ay + al * rx - w * w * ry, com.theta, w, al)


@dataclass
class FreeRigid(KinematicsState):
    """Three degrees of freedom (x, y, roll) about the centre of mass; `fixed` holds any of them."""

    CHECKPOINT_FIELDS = ("now", "com", "_n", "fluid_impulse", "gravity_impulse", "fluid_angular_impulse",
                         "fluid_work", "gravity_work")

    x0: float                    # body origin at t = 0 [m]
    y0: float
    theta0: float                # angle at t = 0 [rad]
    com_local: tuple[float, float]     # centre of mass in body coordinates [m]
    mass: float                  # [kg/m]
    inertia: float               # about the centre of mass [kg m^2/m]
    g: float                     # [m/s^2], along -y
    velocity0: tuple[float, float] = (0.0, 0.0)   # of the centre of mass at t = 0 [m/s]
    omega0: float = 0.0          # [rad/s]
    fixed: tuple[bool, bool, bool] = (False, False, False)   # x, y, rotation held at their initial rate
    now: Kinematics = field(init=False)

    def __post_init__(self) -> None:
        cx, cy = self.com_local
        c, s = math.cos(self.theta0), math.sin(self.theta0)
        self.com = Kinematics(self.x0 + c * cx - s * cy, self.y0 + s * cx + c * cy, self.velocity0[0],
                              self.velocity0[1], 0.0, 0.0 if self.fixed[1] else -self.g, self.theta0, self.omega0)
        self._n = self.com
        self.now = origin_kinematics(self.com, cx, cy)
        self.rotates_freely = not self.fixed[2]
        self.rotates = self.rotates_freely or self.theta0 != 0.0 or self.omega0 != 0.0   # else dummies translate
        self.fluid_impulse = np.zeros(2)          # int F dt [N s/m]
        self.gravity_impulse = np.zeros(2)        # int -M g e_y dt on the free translations [N s/m]
        self.fluid_angular_impulse = 0.0          # int M_G dt [N m s/m]
        self.fluid_work = 0.0                     # [J/m]
        self.gravity_work = 0.0
        self._start = (self.mass * np.array([self.com.vx, self.com.vy]), self.inertia * self.com.omega,
                       self.kinetic_energy)

    # -- dynamics --------------------------------------------------------------------------
    def accelerations(self, load: np.ndarray) -> tuple[float, float, float]:
        """(A_x, A_y [m/s^2], alpha [rad/s^2]) under the fluid's load (F_x, F_y, M_G) and gravity."""
        free_x, free_y, free_turn = (not f for f in self.fixed)
        return (load[0] / self.mass if free_x else 0.0, load[1] / self.mass - self.g if free_y else 0.0,
                load[2] / self.inertia if free_turn else 0.0)

    def save_level_n(self) -> None:
        self._n = self.com

    def advance(self, t_n: float, dt: float, load: np.ndarray) -> None:
        """phi = phi^n + dt (rates at the stage): the position with the present velocity, the velocity
        with the acceleration of `load`."""
        n, k = self._n, self.com
        ax, ay, alpha = self.accelerations(load)
        self.com = Kinematics(n.x + dt * k.vx, n.y + dt * k.vy, n.vx + dt * ax, n.vy + dt * ay, ax, ay,
                              n.theta + dt * k.omega, n.omega + dt * alpha, alpha)
        self.now = origin_kinematics(self.com, *self.com_local)

    def kick_drift(self, h_kick: float, h: float, load: np.ndarray) -> None:
        """A staggered (central-difference) step, a solid's carrier's in its substeps:
        V^{n+1/2} = V^{n-1/2} + h_kick A(load) (h_kick = h/2 at the start), X^{n+1} = X^n + h V^{n+1/2}."""
        ax, ay, alpha = self.accelerations(load)
        k = self.com
        vx, vy, omega = k.vx + h_kick * ax, k.vy + h_kick * ay, k.omega + h_kick * alpha
        self.com = Kinematics(k.x + h * vx, k.y + h * vy, vx, vy, ax, ay, k.theta + h * omega, omega, alpha)
        self.now = origin_kinematics(self.com, *self.com_local)

    def accept(self, dt: float, load: np.ndarray) -> None:
        """The step's impulses and work, from the load that moves the body from level n over dt."""
        n = self._n
        ax, ay, alpha = self.accelerations(load)
        mean_vx, mean_vy = n.vx + 0.5 * dt * ax, n.vy + 0.5 * dt * ay      # (V^n + V^{n+1}) / 2
        mean_omega = n.omega + 0.5 * dt * alpha
        self.fluid_impulse += dt * np.asarray(load[:2])
        self.fluid_angular_impulse += dt * float(load[2])
        self.fluid_work += dt * (load[0] * mean_vx + load[1] * mean_vy + load[2] * mean_omega)
        if not self.fixed[1]:
            self.gravity_impulse[1] -= dt * self.mass * self.g
            self.gravity_work -= dt * self.mass * self.g * mean_vy

    # -- observed --------------------------------------------------------------------------
    def balance_summary(self) -> dict:
        return balances(self)

    @property
    def kinetic_energy(self) -> float:
        k = self.com
        return 0.5 * self.mass * (k.vx * k.vx + k.vy * k.vy) + 0.5 * self.inertia * k.omega * k.omega

    def checkpoint_state(self) -> dict:
        out = {name: np.array(astuple(getattr(self, name))) for name in ("now", "com", "_n")}
        out.update({name: np.atleast_1d(np.asarray(getattr(self, name), dtype=np.float64)).copy()
                    for name in self.CHECKPOINT_FIELDS[3:]})
        return out

    def restore_state(self, values: dict) -> None:
        for name, value in values.items():
            if name in ("now", "com", "_n"):
                setattr(self, name, Kinematics(*(float(v) for v in value)))
            elif name in ("fluid_impulse", "gravity_impulse"):
                setattr(self, name, np.array(value, dtype=np.float64))
            else:
                setattr(self, name, float(np.asarray(value).ravel()[0]))

    # -- before the run --------------------------------------------------------------------
    def travel_bounds(self, end_s: float) -> tuple[float, float, float, float]:
        """(dx_min, dx_max, dy_min, dy_max) [m] of the origin: the fall no deeper than in air, the
        sideways travel that of the initial velocity (a refinement box following a body that drifts
        further is not caught here), the turn's sweep of the origin about G ignored."""
        vx, vy = self.velocity0
        g = 0.0 if self.fixed[1] else self.g
        fall = vy * end_s - 0.5 * g * end_s * end_s
        return min(0.0, vx * end_s), max(0.0, vx * end_s), min(0.0, fall), max(0.0, vy * end_s)

    def first_contact_time(self, gap: float, g: float) -> float:
        """Before contact only gravity acts: gap = -V0 t + g t^2 / 2 (the initial spin ignored)."""
        if gap <= 0:
            return 0.0
        v = -self.velocity0[1]
        gg = 0.0 if self.fixed[1] else self.g
        if gg > 0:
            return (-v + math.sqrt(v * v + 2.0 * gg * gap)) / gg
        return gap / v if v > 0 else 0.0


def balances(body: FreeRigid) -> dict:
    """A free body's change in momentum, angular momentum about G and kinetic energy since the
    start beside the impulses and work of the fluid and gravity (equal to round-off), for the
    run's summary."""
    momentum0, spin0, energy0 = body._start
    k = body.com
    d_momentum = body.mass * np.array([k.vx, k.vy]) - momentum0
    impulse = body.fluid_impulse + body.gravity_impulse
    free = ~np.array(body.fixed[:2])
    return {
        "mass_kg_per_m": body.mass, "moment_of_inertia_kg_m2_per_m": body.inertia,
        "centre_of_mass_local_m": list(body.com_local),
        "fixed": [n for n, f in zip(("x", "y", "rotation"), body.fixed) if f],
        "fluid_impulse_N_s_per_m": body.fluid_impulse.tolist(), "gravity_impulse_N_s_per_m": body.gravity_impulse.tolist(),
        "momentum_change_kg_m_per_s_per_m": d_momentum.tolist(),
        "fluid_angular_impulse_N_m_s_per_m": body.fluid_angular_impulse,
        "angular_momentum_change_kg_m2_per_s_per_m": body.inertia * k.omega - spin0,
        "fluid_work_J_per_m": body.fluid_work, "gravity_work_J_per_m": body.gravity_work,
        "kinetic_energy_change_J_per_m": body.kinetic_energy - energy0,
        "momentum_mismatch_N_s_per_m": float(np.abs((d_momentum - impulse)[free]).max(initial=0.0)),
    }
