"""Simulation state as structure-of-arrays dataclasses.

Particles 0 .. n_fluid-1 are fluid, the rest dummy particles (tank walls, later bodies). Only the
fluid moves with the SPH equations; dummy particles move with their wall or body.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from .core import Checkpointed


@dataclass
class ParticleState(Checkpointed):
    CHECKPOINT_FIELDS = ('x', 'y', 'vx', 'vy', 'rho', 'p', 'mass', 'h', 'ident', 'group', 'dummy_ax', 'dummy_ay')

    x: np.ndarray          # position x [m]
    y: np.ndarray          # position y [m]
    vx: np.ndarray         # velocity x [m/s]
    vy: np.ndarray         # velocity y [m/s]
    rho: np.ndarray        # density [kg/m^3]
    p: np.ndarray          # pressure, gauge [Pa]
    mass: np.ndarray       # mass per metre of depth [kg/m]
    group: np.ndarray      # -1 for fluid, else the wall/body group of a dummy particle
    n_fluid: int
    dummy_ax: np.ndarray = field(default=None)  # acceleration of dummy particles x [m/s^2]
    dummy_ay: np.ndarray = field(default=None)  # acceleration of dummy particles y [m/s^2]
    h: np.ndarray = field(default=None)         # smoothing length of each particle [m]
    ident: np.ndarray = field(default=None)     # particle number at the start (follows a particle through sorts)

    FLUID_FIELDS = ("x", "y", "vx", "vy", "rho", "p", "mass", "h", "ident")   # what a fluid particle carries

    def __post_init__(self) -> None:
        n_dummy = self.x.size - self.n_fluid
        if self.h is None:
            raise ValueError("ParticleState needs h, the smoothing length of each particle [m]")
        if self.ident is None:
            self.ident = np.arange(self.x.size, dtype=np.int64)
        if self.dummy_ax is None:
            self.dummy_ax = np.zeros(n_dummy)
        if self.dummy_ay is None:
            self.dummy_ay = np.zeros(n_dummy)

    @property
    def n(self) -> int:
        return self.x.size

    @property
    def n_dummy(self) -> int:
        return self.x.size - self.n_fluid

    def splice_fluid(self, fluid: dict[str, np.ndarray]) -> int:
        """New fluid particles (`FLUID_FIELDS`, one length) in place of the present ones, the dummies
        kept after them; returns the new fluid count."""
        nf, new_nf = self.n_fluid, fluid["x"].size
        for name in self.FLUID_FIELDS:
            setattr(self, name, np.concatenate([fluid[name].astype(getattr(self, name).dtype), getattr(self, name)[nf:]]))
        self.group = np.concatenate([np.full(new_nf, -1, self.group.dtype), self.group[nf:]])
        self.n_fluid = new_nf
        return new_nf

    def permute_fluid(self, order: np.ndarray) -> None:
        """Reorder the fluid particles (dummy particles keep their indices)."""
        nf = self.n_fluid
        for name in self.FLUID_FIELDS:
            arr = getattr(self, name)
            arr[:nf] = arr[:nf][order]


@dataclass
class FluidRates(Checkpointed):
    """Rates and per-evaluation fields of the fluid, reused every evaluation."""

    CHECKPOINT_FIELDS = ('ax', 'ay', 'drho', 'kernel_sum', 'free_surface', 'group_accel')

    ax: np.ndarray
    ay: np.ndarray
    drho: np.ndarray
    kernel_sum: np.ndarray
    free_surface: np.ndarray
    group_accel: np.ndarray   # (n_fluid, n_groups, 2): dv/dt of each fluid particle due to each group
    dummy_force: np.ndarray   # (n_dummy, 2): the fluid's force on each dummy particle [N/m] (none: not wanted)

    @classmethod
    def allocate(cls, n_fluid: int, n_groups: int, n_dummy_forces: int = 0) -> "FluidRates":
        return cls(ax=np.zeros(n_fluid), ay=np.zeros(n_fluid), drho=np.zeros(n_fluid),
                   kernel_sum=np.zeros(n_fluid), free_surface=np.zeros(n_fluid, np.bool_),
                   group_accel=np.zeros((n_fluid, max(n_groups, 1), 2)), dummy_force=np.zeros((n_dummy_forces, 2)))
