"""The guards that stop a run with a named cause (`SimulationError.cause`), never with silent
garbage: after every step non-finite values and the density deviation off the free surface; at every
sample time inverted solid elements and water inside a wall. Each updates the loop's statistics
(the summary's largest deviation, penetrations, smallest det F) before it judges."""

from __future__ import annotations

import numpy as np

from .errors import SimulationError
from .solid.solver import smallest_jacobian
from .fluid import readings


def after_step(stats, solver, solids, density_deviation_limit: float, step: int) -> None:
    """Non-finite fluid or solid values; |rho - rho0| / rho0 off the free surface above the limit."""
    t = stats.t_s
    if solver is not None:
        vmax, amax, deviation, deviation_all, bad = solver.extremes()
        s = solver.state
        if bad >= 0:
            raise SimulationError("non_finite", f"non-finite value at t = {t:.6g} s, step {step}: fluid "
                                  f"particle {bad} at ({s.x[bad]:.6g}, {s.y[bad]:.6g}) m")
        stats.max_density_deviation = max(stats.max_density_deviation, deviation)
        stats.max_density_deviation_all = max(stats.max_density_deviation_all, deviation_all)
        if deviation > density_deviation_limit:
            raise SimulationError("density_deviation", f"|rho - rho0|/rho0 = {deviation:.3g} off the free "
                                  f"surface exceeds {density_deviation_limit:g} at t = {t:.6g} s, step {step}")
    for body in solids:
        u = body.solver.u
        if not np.all(np.isfinite(u)):
            node = int(np.flatnonzero(~np.isfinite(u).all(axis=1))[0])
            raise SimulationError("non_finite", f"non-finite displacement of solid '{body.name}' at "
                                  f"t = {t:.6g} s, step {step}: node {node} at {body.mesh.nodes[node].tolist()} m")


def at_sample(stats, solver, members, solids, step: int) -> None:
    """Inverted solid elements (det F <= 0); fluid particles inside a tank wall, a body or a solid."""
    t = stats.t_s
    for body in solids:
        j = smallest_jacobian(body.solver)
        stats.min_jacobian = min(stats.min_jacobian, j)
        if j <= 0.0:
            raise SimulationError("inverted_element", f"solid '{body.name}' has an inverted element "
                                  f"(det F = {j:.3g}) at t = {t:.6g} s, step {step}")
    if solver is None:
        return
    s = solver.state
    checks = [("a tank wall",) + tuple(readings.tank_penetrations(solver))]
    checks += [(f"{m.noun} '{m.name}'",) + tuple(m.penetrations(s, solver.params.dx, solver.grid))
               for m in members if m.group is not None]
    stats.max_penetrations = max(stats.max_penetrations, sum(c[1] for c in checks))
    for where, count, first in checks:
        if count:
            raise SimulationError("wall_penetration", f"{count} fluid particle(s) inside {where} at "
                                  f"t = {t:.6g} s, step {step}; first: particle {first} at "
                                  f"({s.x[first]:.6g}, {s.y[first]:.6g}) m")
