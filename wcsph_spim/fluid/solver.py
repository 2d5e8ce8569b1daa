"""The WCSPH fluid: rate evaluation, the stable time step and the fluid's part of a stage (the
integrators, integrators.py, take the steps).

Python orchestrates here; every loop over particles is a numba kernel from `equations`.
All arrays are allocated once, at construction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ..core import Checkpointed, FluidParameters
from ..state import FluidRates, ParticleState
from . import equations as eq
from . import particle_passes as passes
from .neighbours import CellGrid
from ..errors import SimulationError

# cells of size h visited 2 around a particle's (5 x 5) instead of 2h and 1 (3 x 3): 25 h^2 of
# candidates instead of 36 h^2; one evaluation of the dam break 13 % faster at dx = 0.007 (5.82 against
# 6.7 ms), 30 % at dx = 0.02, 3 % at dx = 0.0035 (BENCHMARKS.md); 3 cells each side was slower again
CELL_REACH = 2


class LevelN:
    """The fluid's level-n copy (Monaghan's predictor-corrector updates from it). `is_present`: it
    holds the present state, as a step's final update writes both, so the next save is free."""

    def __init__(self, arrays: dict[str, np.ndarray]):
        self.arrays = arrays
        self.is_present = False

    def save(self, s: ParticleState) -> None:
        if self.is_present:
            return
        for name, arr in self.arrays.items():
            np.copyto(arr, getattr(s, name)[:s.n_fluid])
        self.is_present = True


@dataclass
class LevelEvent:
    """One evaluation of the time steps by level (level_stepping.py): the bin of each grid level,
    the bin whose pairs are visited, the weight [s] the sums are added with, and where they go (ax,
    ay, drho, group_accel, kernel_sum, dummy_force of `fluid_rates`)."""

    level_bin: np.ndarray
    active_bin: int
    weight_s: float
    sums: tuple


class FluidSolver(Checkpointed):
    CHECKPOINT_FIELDS = ('evaluations', '_kernel_sum_ready')

    def __init__(self, params: FluidParameters, state: ParticleState, n_groups: int,
                 domain: tuple[float, float, float, float], solid_boxes: np.ndarray,
                 h_range_m: tuple[float, float] | None = None):
        """`h_range_m`: the finest and coarsest h the run will hold (splitting and merging make
        levels the start may lack); default the start's own."""
        self.params = params
        self.state = state
        self.n_groups = n_groups
        self.rates = FluidRates.allocate(state.n_fluid, n_groups, state.n - state.n_fluid)
        # a cell grid per level of h, cells of that level's h (docs/NUMERICS-notes.md item 28)
        h_range = h_range_m or (float(state.h.min()), float(state.h.max()))
        self.h_min, h_max = float(min(h_range[0], state.h.min())), float(max(h_range[1], state.h.max()))
        self.grid = CellGrid.for_particles(*domain, np.array([self.h_min, h_max]), cells_per_support=CELL_REACH)
        self.grid.resize(state.n)
        self.solid_boxes = np.ascontiguousarray(solid_boxes, dtype=np.float64)
        self.evaluations = 0
        self._kernel_sum_ready = False
        self._one_bin = (np.zeros(self.grid.n_levels, np.int64), 0, 0.0)   # every level in bin 0: all pairs
        self._extremes_scratch = (np.zeros((64, 4)), np.full(64, -1, np.int64))   # per-chunk maxima
        self.forces_scratch = np.zeros((64, max(n_groups, 1), 2))                   # per-chunk sums (readings.py)
        self._allocate_scratch()

    def _allocate_scratch(self) -> None:
        s, nf = self.state, self.state.n_fluid
        self.level_n = LevelN({name: np.empty(nf) for name in ("x", "y", "vx", "vy", "rho")})
        self._neighbour_pack = np.empty((s.n, 9))   # fluid_rates scratch: no allocation per call
        self._pair_sums = np.empty((s.n, 4))
        self._extremes = None       # of the present state and rates; cleared by whatever changes them
        self.shift = np.zeros((nf, 5)) if self.params.shift_cfl > 0.0 else None   # shifting.shift_fluid

    def replace_fluid(self, fluid: dict[str, np.ndarray], kernel_sum: np.ndarray) -> int:
        """Put new fluid particles (`ParticleState`'s fluid fields, one length) in place of the
        present ones, keeping the dummies; the rates are those of no evaluation yet (the kernel
        sums given, for the free-surface flags of the next). Returns the change in the fluid count:
        every dummy index moves by it."""
        s, nf = self.state, self.state.n_fluid
        new_nf = s.splice_fluid(fluid)
        self.rates = FluidRates.allocate(new_nf, self.n_groups, s.n - new_nf)
        self.rates.kernel_sum[:] = kernel_sum
        self.grid.resize(s.n)
        self._allocate_scratch()
        return new_nf - nf

    def build_cell_list(self, listed: np.ndarray | None = None) -> None:
        """All particles, or (`listed`, ascending indices) those of an event of the steps by level."""
        s = self.state
        outside = self.grid.build(s.x, s.y, s.h, listed)
        if outside:
            raise left_the_domain(self.state, self.grid, outside)

    def pressures(self) -> None:
        """Equation of state and free surface of the fluid, then the dummies' Adami pressure."""
        s, r, p = self.state, self.rates, self.params
        eq.fluid_pressure(s.n_fluid, s.rho, r.kernel_sum, p.c0, p.rho0, p.surface_threshold, s.p, r.free_surface)
        eq.dummy_pressure(s.n_fluid, s.x, s.y, s.rho, s.p, s.h, p.c0, p.rho0, p.gx, p.gy,
                          s.dummy_ax, s.dummy_ay, *self.grid.args())

    def evaluate(self) -> None:
        self.build_cell_list()
        for _ in range(1 if self._kernel_sum_ready else 2):   # first call: rates once for kernel sums
            self.pressures()
            self.pair_rates()
            self._kernel_sum_ready = True
        self.evaluations += 1
        self._extremes = None

    def pair_rates(self, event: "LevelEvent | None" = None) -> None:
        """`fluid_rates` of the present state on the present cell list (after the pressures): into
        the rates, or (`event`, time steps by level) only the pairs of one time bin, added with the
        event's weight into the event's sums."""
        s, r, p = self.state, self.rates, self.params
        if event is None:
            out, select = (r.ax, r.ay, r.drho, r.group_accel, r.kernel_sum, r.dummy_force), self._one_bin
        else:
            out, select = event.sums, (event.level_bin, event.active_bin, event.weight_s)
        eq.fluid_rates(s.n_fluid, s.x, s.y, s.vx, s.vy, s.rho, s.p, s.mass, s.group, s.h,
                       p.c0, p.rho0, p.alpha, p.delta, p.hydrostatic_correction, p.gx, p.gy,
                       self.grid.pair_lists(), out, (self._neighbour_pack, self._pair_sums), numba.get_num_threads(),
                       select)

    def refresh_pressures(self) -> None:
        """The cell list and the pressures of the present state, without the rates: what probes and
        the penetration checks read at a sample (the free-surface flags from the last kernel sums)."""
        self.build_cell_list()
        self.pressures()
        self._extremes = None

    def extremes(self) -> tuple[float, float, float, float, int]:
        """(max |v|, max |a|, max |rho-rho0|/rho0 off the free surface, the same for all, first bad)."""
        if self._extremes is None:        # the guard and the next step's dt read the same state
            s, r = self.state, self.rates
            self._extremes = passes.fluid_extremes(s.n_fluid, s.vx, s.vy, r.ax, r.ay, s.rho, self.params.rho0,
                                                   r.free_surface, *self._extremes_scratch)
        return self._extremes

    def update_from_level_n(self, dt: float, final: bool = False) -> None:
        """phi = phi^n + dt F; `final`: the step's last update, whose result is the next level n."""
        s, r, n = self.state, self.rates, self.level_n.arrays
        passes.euler_update(s.n_fluid, dt, n["x"], n["y"], n["vx"], n["vy"], n["rho"], r.ax, r.ay, r.drho,
                            s.x, s.y, s.vx, s.vy, s.rho, final)
        self.level_n.is_present = final
        self._extremes = None

    def moved(self) -> None:
        """The particles were moved outside a stage (shifted): the extremes are stale."""
        self._extremes = None

    def sort_fluid_by_cell(self) -> None:
        """Cell-order the fluid particles so neighbours sit close in memory (`sort_by_cell`)."""
        self.build_cell_list()
        sort_by_cell(self.state, self.rates, self.grid)
        self.level_n.is_present = False
        self._extremes = None


def cfl_force_step(cfl: float, h, c0: float, speed, accel):
    """Paper eq. 4: CFL h/(c0 + |v|) with the force criterion 0.25 sqrt(h/|a|) (none where |a| = 0),
    for one h or, element by element, for arrays of them [s]."""
    dt = cfl * h / (c0 + speed)
    with np.errstate(divide="ignore"):
        return np.minimum(dt, np.where(np.greater(accel, 0.0), 0.25 * np.sqrt(np.divide(h, accel)), np.inf))


def stable_dt(fluid: FluidSolver, cfl: float, extra_speed: float = 0.0) -> float:
    """Paper eq. 4 with the finest h and the fluid's largest speed and acceleration (a bound of the
    minimum over particles)."""
    vmax, amax, _, _, _ = fluid.extremes()
    return float(cfl_force_step(cfl, fluid.h_min, fluid.params.c0, max(vmax, extra_speed), amax))


def sort_by_cell(s: ParticleState, r: FluidRates, g: CellGrid) -> None:
    """The fluid in the order of its just-built cell list; the rates of the last evaluation move with
    their particles (an integrator may reuse them). The order is the cell list's own (a stable
    counting sort), so the list of the new order follows without a rebuild: every cell keeps its
    range, and its k-th fluid entry overall is now particle k."""
    nf = s.n_fluid
    fluid_entries = g.sorted_index < nf
    order = g.sorted_index[fluid_entries]
    s.permute_fluid(order)
    for arr in (r.ax, r.ay, r.drho, r.kernel_sum, r.free_surface, r.group_accel):
        arr[:] = arr[order]
    g.sorted_index[fluid_entries] = np.arange(nf)
    for arr in (g.cell_of, g.col_of, g.row_of, g.level_of):
        arr[:nf] = arr[:nf][order]


def left_the_domain(s: ParticleState, g: CellGrid, outside: int) -> SimulationError:
    """The error for particles the cell list could not place: a non-finite position, or the domain left."""
    first = int(np.flatnonzero(g.cell_of < 0)[0])
    kind = "fluid" if first < s.n_fluid else "dummy"
    if not (np.isfinite(s.x[first]) and np.isfinite(s.y[first])):
        return SimulationError("non_finite", f"non-finite position of {kind} particle {first}: "
                               f"({s.x[first]:.6g}, {s.y[first]:.6g}) m")
    return SimulationError("particle_left_domain", f"{outside} particle(s) left the domain; first: {kind} "
                           f"particle {first} at ({s.x[first]:.6g}, {s.y[first]:.6g}) m")
