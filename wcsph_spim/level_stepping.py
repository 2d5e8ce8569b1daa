"""Time steps by level (`discretisation.time_steps_by_level`): each level of refinement advances at
its own stable step, 2^b times the finest step dt_0 (its time bin b); the levels meet at the cycle,
2^B dt_0, B the largest bin. docs/NUMERICS-notes.md, "Time steps by level".

The scheme is the PEC integrator (integrators.py) of every particle at its own step, with the pairs
shared out in time so that the exchange stays exact:
- a pair is evaluated at the midpoints of its finer-stepped end's steps (half-unit times of odd
  multiples of 2^b inside the cycle), with that end's step as the weight; both ends add the same
  weighted impulse, so momentum is kept to round-off and mass (particles' own) exactly;
- at an event every particle stands at its predicted state, tau into its own step, from the rates of
  its last step (`predict_fluid`); the bodies and the elastic nodes stand where they will be then;
- a particle's step ends with the sums of its events (`finish_steps`): a pair of its own bin enters
  once with its full step, a pair with a finer-stepped neighbour at each of that one's midpoints;
- the bodies, the elastic solids and the impulse bookkeeping take the cycle as one PEC step, with
  the cycle's mean loads (the impulses over it divided by its length).

As in hierarchical time bins (GADGET-2, Springel 2005, MNRAS 364; SWIFT), neighbouring levels'
bins differ by at most one, so no pair joins steps more than a factor two apart; unlike them the
pair impulses are shared, not computed from each end's side, which keeps momentum exact.
"""

from __future__ import annotations

import math

import numpy as np

from .core import Checkpointed
from .fluid import level_passes as lp
from .fluid.solver import FluidSolver, LevelEvent, cfl_force_step
from .integrators import PredictEvaluateCorrect, Systems


# a level keeps its bin when its step is up to 7 % short of 2^b dt_0 (2^-0.1), the finest step
# shrinking to fit: without the margin a coarse level a little faster than the fine one (a ratio of
# 1.99) fell to bin 0 at 40 % of the still tank's cycles
BIN_MARGIN_LOG2 = 0.1


def level_bins(dt_levels: np.ndarray) -> tuple[float, np.ndarray]:
    """(dt_0, bins) from each grid level's stable step (inf for a level without water): bin b_l the
    largest with 2^b within 7 % of the level's step over the smallest, neighbouring levels' bins at
    most one apart (levels without water take what their neighbours allow), and dt_0 the largest
    finest step with every level's 2^b dt_0 within its stable step."""
    dt_min = float(np.min(dt_levels))
    with np.errstate(divide="ignore"):
        ratio = np.log2(dt_levels / dt_min)
    bins = np.where(np.isfinite(ratio), np.floor(ratio + BIN_MARGIN_LOG2), 60).astype(np.int64)
    for lv in range(1, bins.size):                 # upward: at most one coarser than the level below
        bins[lv] = min(bins[lv], bins[lv - 1] + 1)
    for lv in range(bins.size - 2, -1, -1):        # downward: at most one coarser than the level above
        bins[lv] = min(bins[lv], bins[lv + 1] + 1)
    bins = np.maximum(bins, 0)
    return float(np.min(dt_levels / 2.0 ** bins)), bins


def trailing_zeros(n: int) -> int:
    return (n & -n).bit_length() - 1


def level_steps_of(fluid: FluidSolver, cfl: float, body_speed: float, level_of: np.ndarray) -> tuple:
    """(each grid level's stable step [s], its fluid count): paper eq. 4 with the level's own h and
    its own particles' largest speed and acceleration (the bodies' speed for every level); inf for
    a level without water. Writes each fluid particle's level into `level_of`."""
    g, s = fluid.grid, fluid.state
    ext = lp.level_extremes(s.n_fluid, s.h, fluid.h_min, g.n_levels, s.vx, s.vy, fluid.rates.ax, fluid.rates.ay,
                            level_of)
    h = fluid.h_min * 2.0 ** np.arange(g.n_levels)
    dt = cfl_force_step(cfl, h, fluid.params.c0, np.maximum(ext[:, 0], body_speed), ext[:, 1])
    dt[ext[:, 2] == 0] = np.inf
    if not np.isfinite(dt).any():
        dt[:] = cfl * h / fluid.params.c0
    return dt, ext[:, 2]


def listed_particles(fluid: FluidSolver, bins: np.ndarray, dt: float, out: np.ndarray) -> np.ndarray:
    """Which particles each bin's events list (`listed_bits`): those within 4 h_max (a pair's
    support, and a listed dummy's own) and the cycle's travel of a particle of that bin, on blocks
    of one coarsest support."""
    s, g = fluid.state, fluid.grid
    h_max = float(g.levels_f[-1, 1])
    vmax, amax = fluid.extremes()[:2]
    nf = s.n_fluid
    wall_speed = float(np.sqrt((s.vx[nf:] ** 2 + s.vy[nf:] ** 2).max())) if s.n > nf else 0.0
    travel = 2.0 * (dt * max(vmax, wall_speed) + 0.5 * dt * dt * amax)
    block = 2.0 * h_max
    dilate = int(np.ceil((4.0 * h_max + travel) / block + 1e-9))
    lp.listed_bits(s.x, s.y, s.h, fluid.h_min, bins, g.x0, g.y0, block, dilate, out)
    return out


def event_lists(bits: np.ndarray, top: int, n_fluid: int, level_of: np.ndarray, n_levels: int) -> tuple:
    """Each bin's listed particles (ascending, so the fluid first) and listed fluid, and where each
    level's fluid starts when the fluid is grouped by level (as the cell-order sort leaves it; else
    None)."""
    listed = [np.flatnonzero((bits >> b) & 1) for b in range(top + 1)]
    listed_fluid = [idx[: np.searchsorted(idx, n_fluid)] for idx in listed]
    grouped = level_of.size == 0 or bool(np.all(level_of[1:] >= level_of[:-1]))
    return listed, listed_fluid, np.searchsorted(level_of, np.arange(n_levels + 1)) if grouped else None


def place_solids(systems: Systems, t_n: float, tau: float, load_before: np.ndarray) -> None:
    """The systems where an event sees them: tau into the cycle, each predicted from its level n
    with the last cycle's load (as the PEC predictor)."""
    state = systems.fluid.state
    for m, load in zip(systems.members, load_before):
        m.stage(t_n, 0.0, state, load, False)      # the present back to level n (a stage's rates at it)
        m.stage(t_n, tau, state, load, False)


class LevelSteps(PredictEvaluateCorrect, Checkpointed):
    """The PEC step of each level at its own step; one `step` of the time loop is one cycle."""

    name = "time_steps_by_level"
    CHECKPOINT_FIELDS = ("level_steps", "particle_updates")

    def __init__(self, n_levels: int):
        self.level_steps = np.zeros(n_levels, np.int64)    # steps taken by each grid level's particles
        self.particle_updates = 0                           # fluid particle-steps, each at its own step
        self.bins = np.zeros(n_levels, np.int64)           # of the cycle being prepared or taken
        self._counts = np.zeros(n_levels)
        self._level_of = np.zeros(0, np.int64)       # each fluid particle's level, taken with the bins
        self._bits = np.zeros(0, np.int64)           # which events list each particle (`listed_particles`)
        self._sums = None
        self._level_starts = None                    # where each level's fluid starts, if grouped by level

    def stable_dt(self, fluid: FluidSolver, cfl: float, body_speed: float) -> float:
        """The cycle's stable length 2^B dt_0 (`level_steps_of`, `level_bins`)."""
        fluid.extremes()               # the guard's: a non-finite rate is caught before the bins
        if self._level_of.size != fluid.state.n_fluid:
            self._level_of = np.zeros(fluid.state.n_fluid, np.int64)
        dt, self._counts = level_steps_of(fluid, cfl, body_speed, self._level_of)
        dt0, self.bins = level_bins(dt)
        return dt0 * 2 ** int(self.bins.max())

    def fit_step(self, remaining_s: float, stable_s: float) -> float:
        """The cycle towards the next sample: the finest step that covers the time left in equal
        steps within the stable one (as one step for all would take it), and a cycle of fewer bins
        where fewer finest steps than a full cycle are left, so that no sample costs finest steps
        beyond a single step's."""
        top = int(self.bins.max())
        n_fine = math.ceil(remaining_s / (stable_s / 2 ** top) - 1e-9)
        if n_fine < 2 ** top:
            top = n_fine.bit_length() - 1
            np.minimum(self.bins, top, out=self.bins)
        return remaining_s / n_fine * 2 ** top

    def _event_sums(self, fluid: FluidSolver) -> tuple:
        nf, r = fluid.state.n_fluid, fluid.rates
        if self._sums is None or self._sums[0].size != nf or self._sums[3].shape != r.group_accel.shape:
            self._sums = (np.zeros(nf), np.zeros(nf), np.zeros(nf), np.zeros_like(r.group_accel), np.zeros(nf),
                          np.zeros_like(r.dummy_force))
            self._group_sum = np.zeros_like(r.group_accel)
        if self._bits.size != fluid.state.n:
            self._bits = np.zeros(fluid.state.n, np.int64)
        for arr in (self._sums[5], self._group_sum):    # the cycle's sums; a step's own restart at its end
            arr[...] = 0.0
        return self._sums

    def _finish(self, fluid: FluidSolver, t_half: int, dt0: float) -> None:
        """The steps that end at t_half: level by level where the fluid is grouped by level (as
        the cell-order sort leaves it), else one pass that tests each particle."""
        s, r, n, sums = fluid.state, fluid.rates, fluid.level_n.arrays, self._sums
        ranges = [(0, s.n_fluid)] if self._level_starts is None else \
            [(self._level_starts[lv], self._level_starts[lv + 1]) for lv in range(self.bins.size)
             if t_half % (2 << int(self.bins[lv])) == 0 and self._level_starts[lv + 1] > self._level_starts[lv]]
        for first, stop in ranges:
            lp.finish_steps(first, stop, t_half, dt0, self._level_of, self.bins, fluid.params.gx, fluid.params.gy,
                            s.h, s.mass, n["x"], n["y"], n["vx"], n["vy"], n["rho"], r.ax, r.ay, r.drho,
                            r.kernel_sum, sums[0], sums[1], sums[2], sums[4], s.x, s.y, s.vx, s.vy, s.rho)

    def step(self, systems: Systems, t_n: float, dt: float) -> int:
        """One cycle of length dt; returns the most solid substeps taken in it."""
        fluid = systems.fluid
        if fluid is None:
            return systems.advance_solids(t_n, dt)
        top = int(self.bins.max())
        dt0 = dt / 2 ** top
        s, r, n = fluid.state, fluid.rates, fluid.level_n.arrays
        load_before = systems.body_loads(systems.forces()).copy()
        systems.save()
        sums = self._event_sums(fluid)
        bits = listed_particles(fluid, self.bins, dt, self._bits)
        listed, listed_fluid, self._level_starts = event_lists(bits, top, s.n_fluid, self._level_of, self.bins.size)
        for t_half in range(1, 2 << top):       # half-units of dt0: steps end at even ones
            if t_half % 2 == 0:
                self._finish(fluid, t_half, dt0)
            active = trailing_zeros(t_half)     # the bin whose midpoint this is
            lp.predict_fluid(listed_fluid[active], t_half, 0.5 * dt0, self._level_of, self.bins, n["x"], n["y"],
                             n["vx"], n["vy"], n["rho"], r.ax, r.ay, r.drho, s.x, s.y, s.vx, s.vy, s.rho)
            place_solids(systems, t_n, 0.5 * t_half * dt0, load_before)
            weight = dt0 * (1 << active)
            fluid.build_cell_list(listed[active])
            fluid.pressures()
            fluid.pair_rates(LevelEvent(self.bins, active, weight, sums))
            lp.add_scaled(self._group_sum, weight / dt, sums[3], listed_fluid[active])
        self._finish(fluid, 2 << top, dt0)
        fluid.level_n.is_present = True
        fluid.moved()
        steps = (1 << top) >> np.minimum(self.bins, top)
        self.level_steps += steps
        self.particle_updates += int(np.dot(steps, self._counts))
        return self._end_cycle(systems, t_n, dt, load_before)

    def _end_cycle(self, systems: Systems, t_n: float, dt: float, load_before: np.ndarray) -> int:
        """The cycle's mean loads (its impulses over dt) into the rates' group accelerations and node
        forces; the bodies' PEC final stage and bookkeeping with them, the solids over the cycle."""
        fluid, r = systems.fluid, systems.fluid.rates
        np.copyto(r.group_accel, self._group_sum)
        np.multiply(self._sums[5], 1.0 / dt, out=r.dummy_force)
        systems.loads_changed()
        forces = systems.forces()
        loads = systems.body_loads(forces)
        systems.accept(dt, forces)
        for m, before, load in zip(systems.members, load_before, loads):
            m.stage(t_n, 0.0, fluid.state, before, False)
            m.stage(t_n, 0.5 * dt, fluid.state, before, False)   # the midpoint velocity of the predictor
            m.stage(t_n, dt, fluid.state, load, True)
        return systems.advance_solids(t_n, dt)

    def summary(self, fluid: FluidSolver, wall_time_s: float) -> dict:
        """Each grid level's fluid particles (at the end) and steps, levels without water left out;
        the particle-updates (each particle counted at its own steps) and their rate."""
        counts = np.bincount(self._level_of, minlength=self.level_steps.size)
        h = fluid.h_min * 2.0 ** np.arange(self.level_steps.size)
        return {"levels": [{"h_m": float(hh), "fluid_particles": int(c), "steps": int(k)}
                           for hh, c, k in zip(h, counts, self.level_steps) if c > 0],
                "particle_updates": self.particle_updates,
                "particle_updates_per_s": self.particle_updates / wall_time_s if wall_time_s > 0 else None}
