"""The rigid carrier a solid's supports ride on (docs/NUMERICS-notes.md item 34): at a constant
velocity, or free, a rigid mass M_c moved by gravity and the support reactions.

A free carrier is the package's one rigid mass (bodies/free_rigid.FreeRigid, its rotation held),
stepped like the solid's nodes (central difference, its velocity staggered half a substep): with the
held nodes counted in its mass, (M_c + m_held) a_c = sum over held nodes (f_ext - f_int) - M_c g e_y,
and the held nodes take v_c. Its weight is part of that load (the rigid mass has no gravity of its
own), so the arithmetic is the same as when the carrier stepped itself. The solid plus the carrier
then change momentum by exactly the applied loads and the carrier's weight (the internal forces add
up to zero), which `applied_impulse` sums.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..bodies.free_rigid import FreeRigid
from ..core import Checkpointed


@dataclass
class Carrier(Checkpointed):
    CHECKPOINT_FIELDS = ('acceleration', 'applied_impulse')     # a free one's motion is its own part

    held_velocity: np.ndarray            # [m/s]: constant, or a free carrier's at the start
    mass: float | None = None            # [kg/m]; None: the velocity is held
    gravity: float = 0.0                 # on a free carrier's mass, along -y [m/s^2]
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(2))     # a free one's, last substep
    applied_impulse: np.ndarray = field(default_factory=lambda: np.zeros(2))  # int (sum f_ext - M_c g e_y) dt [N s/m]

    def __post_init__(self) -> None:
        self.held_velocity = np.array(self.held_velocity, dtype=np.float64)
        self._weight = np.array([0.0, -(self.mass or 0.0) * self.gravity])
        self._load = np.zeros(3)
        self._velocity, self._velocity_of = np.zeros(2), None     # a free one's, of the motion state it was read from
        # the rigid mass at the origin, turning held; its mass takes the held nodes' (`hold`)
        self.motion = None if self.mass is None else FreeRigid(
            x0=0.0, y0=0.0, theta0=0.0, com_local=(0.0, 0.0), mass=self.mass, inertia=1.0, g=0.0,
            velocity0=(float(self.held_velocity[0]), float(self.held_velocity[1])), fixed=(False, False, True))

    @property
    def free(self) -> bool:
        return self.motion is not None

    @property
    def velocity(self) -> np.ndarray:
        """[m/s]: the held one, or a free carrier's (half a substep behind its position)."""
        if self.motion is None:
            return self.held_velocity
        com = self.motion.com                  # read again only when the motion has stepped (or was restored)
        if com is not self._velocity_of:
            self._velocity[:] = com.vx, com.vy
            self._velocity_of = com
        return self._velocity

    def hold(self, held_mass: float) -> None:
        """The solid's held nodes move with the carrier: their mass joins its inertia."""
        if self.free:
            self.motion.mass = self.mass + held_mass

    def step(self, h_kick: float, h: float, f_ext: np.ndarray, f_int: np.ndarray, held: np.ndarray) -> None:
        """A free carrier over a substep h, its velocity over h_kick (h/2 at the start):
        (M_c + m_held) a_c = sum_held (f_ext - f_int) - M_c g e_y."""
        self._load[:2] = (f_ext[held] - f_int[held]).sum(axis=0) + self._weight
        self.motion.kick_drift(h_kick, h, self._load)
        self.acceleration[:] = self.motion.com.ax, self.motion.com.ay
        self.applied_impulse += h_kick * (f_ext.sum(axis=0) + self._weight)

    def displacement_at(self, t: float) -> np.ndarray:
        """[m] at time t: a held velocity's v t, a free carrier's summed steps."""
        if self.motion is None:
            return self.held_velocity * t
        return np.array([self.motion.com.x, self.motion.com.y])

    @property
    def momentum(self) -> np.ndarray:
        return self.mass * self.velocity if self.free else np.zeros(2)

    def checkpointed_parts(self, prefix: str) -> list:
        """Its own fields, and a free one's rigid mass."""
        return [(prefix, self)] + ([(f"{prefix}_motion", self.motion)] if self.free else [])

    def balance(self, rig_momentum_change: np.ndarray) -> dict:
        """A free carrier's state, and the rig's momentum change beside the impulse of its loads."""
        return {"carrier_mass_kg_per_m": self.mass, "carrier_velocity_m_per_s": self.velocity.tolist(),
                "carrier_displacement_m": self.displacement_at(0.0).tolist(),
                "rig_momentum_change_kg_m_per_s_per_m": rig_momentum_change.tolist(),
                "applied_impulse_N_s_per_m": self.applied_impulse.tolist(),
                "rig_momentum_mismatch_N_s_per_m": float(np.abs(rig_momentum_change - self.applied_impulse).max())}
