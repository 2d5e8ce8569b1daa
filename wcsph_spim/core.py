"""Types every layer shares, kept at the bottom so nothing imports upward: the fluid's parameters
(built by the scene, read by the fluid solver and the coupling) and the checkpoint protocol of every
object whose state a run carries, and the protocol every system beside the fluid offers the time
loop. The errors are in `errors.py`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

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



class System(Protocol):
    """What the time loop, its integrators, guards, checkpoint and summary ask of everything that
    is stepped beside the fluid: a rigid body (bodies/rigid.py), an elastic solid in the water
    (coupling.ElasticBody; its carrier rides in it), a solid alone (solid/body.SolidBody). Each is
    one entry of one list; what a system does not have is an empty operation, not a branch.

    `load` is the system's share of the fluid's last evaluation: (F_x, F_y [N/m], moment about its
    centre of mass [N m/m], zero unless it turns freely), written by the integrators."""

    name: str
    kind: str                  # "body", "elastic" or "solid": its checkpoint groups' prefix
    noun: str                  # how a message names it: "body 'wedge'", "solid 'plate'"
    group: int | None          # its dummies' group (the fluid force on it); None: not in the water
    turns_freely: bool         # its load takes the fluid's moment about its centre of mass (it offers moment())
    solid: "SolidBody | None"  # its ES-PIM solid (solid/body.py, not imported: core sits below it); None: rigid
    wall_speed_m_per_s: float  # the largest speed of its walls the fluid's CFL step must count

    def save_level_n(self) -> None:
        """Keep the state at t_n (a stage restarts from it)."""

    def stage(self, t_n: float, h: float, state, load: np.ndarray, final: bool) -> None:
        """Move with the fluid's stage phi = phi^n + h F: where the evaluation after it sees the
        system (`final`: the step's end, the next step's phi^n)."""

    def accept(self, dt: float, fluid, forces: np.ndarray, load: np.ndarray) -> None:
        """The evaluation that moves the fluid over [t_n, t_n + dt] loads the system."""

    def advance(self, t_n: float, dt: float, state) -> int:
        """Over [t_n, t_n + dt] on its own (a solid's substeps); returns the substeps taken."""

    def shift_dummies(self, delta: int) -> None:
        """The fluid count changed by `delta`: its dummy indices move with it."""

    def penetrations(self, state, dx: float, grid) -> tuple[int, int]:
        """(fluid particles inside it, the first of them or -1)."""

    def checkpointed_parts(self, prefix: str) -> list:
        """(name, Checkpointed) of its state, names starting with `prefix`."""

    def summary(self, max_substeps: int, min_jacobian: float) -> dict:
        """{section of summary.json: its entry}, empty when it has nothing to report."""
