"""Types every layer shares, kept at the bottom so nothing imports upward: the fluid's parameters
(built by the scene, read by the fluid solver and the coupling) and the error that stops a run
(raised by the fluid, the solids and the loop alike)."""

from __future__ import annotations

from dataclasses import dataclass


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
