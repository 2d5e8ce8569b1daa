"""Types every layer shares, kept at the bottom so nothing imports upward: the fluid's parameters
(built by the scene, read by the fluid solver and the coupling) and the checkpoint protocol of every
object whose state a run carries. The errors are in `errors.py`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FluidParameters:
    rho0: float                # reference density [kg/m^3]
    c0: float                  # artificial sound speed [m/s]
    h: float                   # smoothing length [m]
    dx: float                  # particle spacing [m]
    gx: float                  # gravity [m/s^2]
    gy: float
    alpha: float               # Monaghan artificial viscosity [-]
    delta: float               # delta-SPH coefficient [-] (0: off)
    hydrostatic_correction: bool
    surface_threshold: float   # <= 0: no free-surface detection
    shift_cfl: float = 0.0     # particle shifting's CFL factor (0: no shifting)
    shift_r: float = 0.2
    shift_exponent: int = 4
    shift_interior: float = 0.95


class Checkpointed:
    """An object whose state a checkpoint holds: its `CHECKPOINT_FIELDS`, written by
    `checkpoint_state()` (arrays and numbers, nothing else) and put back by `restore_state()`
    (arrays copied in place, so views other objects hold stay views). `io/checkpoint.py` stores and
    checks what these give; an object whose fields need converting (a body's kinematics) overrides
    the two methods."""

    CHECKPOINT_FIELDS: tuple[str, ...] = ()

    def checkpoint_state(self) -> dict:
        return {name: getattr(self, name) for name in self.CHECKPOINT_FIELDS}

    def restore_state(self, values: dict) -> None:
        for name, value in values.items():
            current = getattr(self, name)
            if isinstance(current, np.ndarray):
                np.copyto(current, value)
            else:
                setattr(self, name, value)

