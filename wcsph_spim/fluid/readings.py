"""What the rest of a run reads of the fluid after an evaluation: the forces on dummy groups and
single dummies, each water particle's force on a group, water inside the tank walls, and the Shepard
pressure at points. Each is a view of the solver's last evaluation (fluid/solver.py), nothing is
recomputed but the point pressures."""

from __future__ import annotations

import numpy as np

from . import equations as eq
from . import particle_passes as passes


def group_forces(solver) -> np.ndarray:
    """(n_groups, 2) force [N/m] that the fluid exerts on each dummy group, as the exact reaction of
    the pairwise forces the group exerts on the fluid."""
    return passes.group_forces(solver.state.n_fluid, solver.state.mass, solver.rates.group_accel,
                               solver.forces_scratch)


def dummy_forces(solver, start: int, stop: int, out: np.ndarray) -> np.ndarray:
    """(stop - start, 2) force [N/m] the fluid exerts on each dummy start .. stop-1 in the last
    evaluation: its share of the pair forces, summed in `fluid_rates` on the dummy's side."""
    nf = solver.state.n_fluid
    np.copyto(out, solver.rates.dummy_force[start - nf:stop - nf])
    return out


def group_forces_by_fluid(solver, group: int, out: np.ndarray) -> np.ndarray:
    """(n_fluid, 2): the force [N/m] each fluid particle exerts on dummy group `group` in the last
    evaluation, -m_a group_accel[a, group]; they add up to `group_forces(solver)[group]`."""
    nf = solver.state.n_fluid
    np.multiply(solver.rates.group_accel[:, group, :], -solver.state.mass[:nf, None], out=out)
    return out


def tank_penetrations(solver) -> tuple[int, int]:
    """(count, first) of the fluid particles inside the tank's walls."""
    s = solver.state
    return passes.count_inside_boxes(s.n_fluid, s.x, s.y, solver.solid_boxes)


def probe_pressure(solver, px: np.ndarray, py: np.ndarray, probe_h: np.ndarray, out: np.ndarray) -> None:
    """Shepard fluid pressure at points, each with its kernel's smoothing length `probe_h` [m]; the
    cell list must be current (after an evaluation or a pressure refresh)."""
    s = solver.state
    eq.shepard_fluid_pressure(px, py, probe_h, s.n_fluid, s.x, s.y, s.p, *solver.grid.point_args(), out)
