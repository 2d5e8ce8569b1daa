"""Cell-linked list with cell size 2h (the kernel support), built by a counting sort.

`CellGrid` holds the fixed grid geometry and the reusable index arrays, so rebuilding the list
every rate evaluation allocates nothing. Kernels visit the cells within `reach` of a particle's own
(the solver uses cells of size h and reach 2, a 5 x 5 window holding the support 2h): the
inlined helpers `particle_cells` / `point_cells` give that window, and each of its rows is one
contiguous range of `sorted_index`:

    y_lo, y_hi, x_lo, x_hi = particle_cells(cell_of[a], reach, ncx, ncy)
    for yy in range(y_lo, y_hi):
        for k in range(cell_start[yy * ncx + x_lo], cell_start[yy * ncx + x_hi]):
            b = sorted_index[k]

The sort is stable and the fluid particles come first in the state (0 .. n_fluid-1), so every
cell lists its fluid particles before its dummies: a kernel that needs only the fluid near a point
(the dummy pressure, the node reactions, the probes) walks cell by cell and stops at the first dummy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def particle_cells(c, reach, ncx, ncy):
    """(y_lo, y_hi, x_lo, x_hi): the window of (2 reach + 1)^2 cells around cell c, clipped to the
    grid; with cells of size 2h / reach it holds the kernel support of any point of cell c."""
    cx = c % ncx
    cy = c // ncx
    return max(cy - reach, 0), min(cy + reach + 1, ncy), max(cx - reach, 0), min(cx + reach + 1, ncx)


@njit(cache=True, inline="always")
def point_cells(px, py, x0, y0, inv_cell, reach, ncx, ncy):
    """The same window around a point that need not be a particle (a probe); empty off the grid."""
    cx = int(np.floor((px - x0) * inv_cell))
    cy = int(np.floor((py - y0) * inv_cell))
    return max(cy - reach, 0), min(cy + reach + 1, ncy), max(cx - reach, 0), min(cx + reach + 1, ncx)


@njit(cache=True, parallel=True)
def _cell_indices(x, y, x0, y0, inv_cell, ncx, ncy, cell_of):
    """Each particle's cell (-1 outside the grid or non-finite), in parallel; returns how many are out."""
    outside = 0
    for i in prange(x.size):
        cx = int(np.floor((x[i] - x0) * inv_cell)) if np.isfinite(x[i]) else -1
        cy = int(np.floor((y[i] - y0) * inv_cell)) if np.isfinite(y[i]) else -1
        if cx < 0 or cy < 0 or cx >= ncx or cy >= ncy:
            cell_of[i] = -1
            outside += 1
        else:
            cell_of[i] = cy * ncx + cx
    return outside


@njit(cache=True)
def build_cell_list(x, y, x0, y0, inv_cell, reach, ncx, ncy, cell_of, cell_start, cell_fill, sorted_index,
                    live_cells):
    """Counting sort of particles into cells (stable: a cell lists its particles in index order);
    returns how many particles lie outside the grid.

    Only the cells a neighbour window can read are rewritten: from `reach` rows and columns before
    the first occupied cell to as far after the last (`live_cells` keeps that range between builds,
    so cells the water has left are emptied). Outside it `cell_start` stays 0 below and the particle
    count above, so a query anywhere on the grid (a probe far from the water) finds its cells empty.
    A tall tank whose water fills its lower part rebuilds only that part.
    """
    n = x.size
    ncell = ncx * ncy
    outside = _cell_indices(x, y, x0, y0, inv_cell, ncx, ncy, cell_of)
    first = ncell
    last = -1
    for i in range(n):
        c = cell_of[i]
        if c >= 0:
            first = min(first, c)
            last = max(last, c)
    lo = max(first - reach * ncx - reach, 0)
    hi = min(last + reach * ncx + reach + 1, ncell)
    if last < 0:
        lo, hi = 0, ncell
    inside = n - outside
    if live_cells[2] != inside:          # the count above the range changes: rewrite everything
        live_cells[0], live_cells[1] = 0, ncell
    a = min(lo, live_cells[0])
    b = max(hi, live_cells[1])
    cell_start[a:b + 1] = 0             # slices and a running sum: numba's fastest loops here
    for i in range(n):
        c = cell_of[i]
        if c >= 0:
            cell_start[c + 1] += 1
    running = 0                          # cell_start[a] = 0: no particle below; above b: `inside`
    for c in range(a + 1, b + 1):
        running += cell_start[c]
        cell_start[c] = running
    if last >= 0:
        cell_fill[first:last + 1] = cell_start[first:last + 1]
    for i in range(n):
        c = cell_of[i]
        if c >= 0:
            sorted_index[cell_fill[c]] = i
            cell_fill[c] += 1
    live_cells[0], live_cells[1], live_cells[2] = lo, hi, inside
    return outside


@njit(cache=True)
def count_pairs_within(x, y, radius, reach_of, ncx, ncy, cell_of, cell_start, sorted_index, out_i, out_j):
    """All ordered pairs (i, j), i != j, closer than `radius`, found through the cell list.

    With out_i.size == 0 only counts; used by tests and diagnostics, not by the solver.
    """
    n = x.size
    r2max = radius * radius
    k = 0
    for i in range(n):
        c = cell_of[i]
        if c < 0:
            continue
        y_lo, y_hi, x_lo, x_hi = particle_cells(c, reach_of[i], ncx, ncy)
        for yy in range(y_lo, y_hi):
            for s in range(cell_start[yy * ncx + x_lo], cell_start[yy * ncx + x_hi]):
                j = sorted_index[s]
                if j == i:
                    continue
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                if dx * dx + dy * dy < r2max:
                    if out_i.size > 0:
                        out_i[k] = i
                        out_j[k] = j
                    k += 1
    return k


@njit(cache=True, parallel=True)
def graded_reach(h, cell_of, ncx, ncy, cell_size, block, block_hmax, reach_of):
    """Each particle's reach in cells when the smoothing length varies (a pair takes the coarser h):
    2 max(h_a, the largest h in the blocks of `block` x `block` cells around a's) / cell_size. Blocks
    are at least 2 h_max wide, so every neighbour b (r < 2 max(h_a, h_b) <= 2 h_max) lies in a's block
    or one beside it: both ends of every pair reach each other, and particles with no coarser water
    nearby visit only their own support."""
    nbx = (ncx + block - 1) // block
    nby = (ncy + block - 1) // block
    block_hmax[: nbx * nby] = 0.0
    for i in range(h.size):
        c = cell_of[i]
        if c >= 0:
            k = ((c // ncx) // block) * nbx + (c % ncx) // block
            block_hmax[k] = max(block_hmax[k], h[i])
    for i in prange(h.size):
        c = cell_of[i]
        if c < 0:
            continue
        bx = (c % ncx) // block
        by = (c // ncx) // block
        hn = h[i]
        for yy in range(max(by - 1, 0), min(by + 2, nby)):
            for xx in range(max(bx - 1, 0), min(bx + 2, nbx)):
                hn = max(hn, block_hmax[yy * nbx + xx])
        reach_of[i] = int(np.ceil(2.0 * hn / cell_size - 1e-9))


@dataclass
class CellGrid:
    """A fixed grid of square cells covering the domain, and the arrays of its linked list."""

    x0: float
    y0: float
    cell_size: float
    reach: int             # cells from a particle's own to the edge of its kernel support
    ncx: int
    ncy: int
    cell_of: np.ndarray
    cell_start: np.ndarray
    cell_fill: np.ndarray
    sorted_index: np.ndarray
    live_cells: np.ndarray   # [first, last) cells the last build wrote, and its particle count
    reach_of: np.ndarray     # cells each particle visits around its own (its support), at most `reach`
    block_hmax: np.ndarray | None = None   # graded h: the largest h in each block of `block` x `block` cells
    block: int = 0

    @classmethod
    def covering(cls, x_min: float, x_max: float, y_min: float, y_max: float, cell_size: float,
                 n_particles: int, reach: int = 1) -> "CellGrid":
        """Cells of `cell_size`, visited `reach` cells around a particle's: cell_size * reach must be
        at least the interaction radius (2h)."""
        ncx = max(1, int(np.ceil((x_max - x_min) / cell_size)))
        ncy = max(1, int(np.ceil((y_max - y_min) / cell_size)))
        return cls(x0=x_min, y0=y_min, cell_size=cell_size, reach=reach, ncx=ncx, ncy=ncy,
                   cell_of=np.empty(n_particles, np.int64),
                   cell_start=np.empty(ncx * ncy + 1, np.int64),
                   cell_fill=np.empty(ncx * ncy, np.int64),
                   sorted_index=np.empty(n_particles, np.int64),
                   live_cells=np.array([0, ncx * ncy, -1], np.int64),
                   reach_of=np.full(n_particles, reach, np.int64))

    @classmethod
    def for_particles(cls, x_min: float, x_max: float, y_min: float, y_max: float, h: np.ndarray,
                      cells_per_support: int) -> "CellGrid":
        """Cells of 2 h_min / `cells_per_support` (the finest support over that many cells); `reach`
        covers the coarsest support. With one h every particle visits `reach`; with several, each
        build sets every particle's `reach_of` from the coarsest h near it (`graded_reach`)."""
        h_min, h_max = float(h.min()), float(h.max())
        cell = 2.0 * h_min / cells_per_support
        reach = int(np.ceil(2.0 * h_max / cell - 1e-9))
        grid = cls.covering(x_min, x_max, y_min, y_max, cell, h.size, reach=reach)
        if h_max > h_min:
            grid.block = reach
            nb = (-(-grid.ncx // reach)) * (-(-grid.ncy // reach))
            grid.block_hmax = np.zeros(nb)
        return grid

    def resize(self, n_particles: int) -> None:
        """Per-particle arrays for another particle count (splitting and merging); the next build
        rewrites every cell."""
        self.cell_of = np.empty(n_particles, np.int64)
        self.sorted_index = np.empty(n_particles, np.int64)
        self.reach_of = np.full(n_particles, self.reach, np.int64)
        self.live_cells[:] = (0, self.ncx * self.ncy, -1)

    @property
    def x_max(self) -> float:
        return self.x0 + self.ncx * self.cell_size

    @property
    def y_max(self) -> float:
        return self.y0 + self.ncy * self.cell_size

    def build(self, x: np.ndarray, y: np.ndarray, h: np.ndarray | None = None) -> int:
        """Sort particles into cells; returns the number outside the grid. A grid `for_particles` of
        several h needs their `h` to set each particle's reach."""
        outside = build_cell_list(x, y, self.x0, self.y0, 1.0 / self.cell_size, self.reach, self.ncx, self.ncy,
                                  self.cell_of, self.cell_start, self.cell_fill, self.sorted_index,
                                  self.live_cells)
        if self.block_hmax is not None:
            if h is None:
                raise ValueError("CellGrid.build: a grid of several smoothing lengths needs the particles' h")
            graded_reach(h, self.cell_of, self.ncx, self.ncy, self.cell_size, self.block, self.block_hmax,
                         self.reach_of)
        return outside

    def args(self):
        """The grid as the positional arguments of the kernels that visit a particle's neighbours."""
        return (self.reach_of, self.ncx, self.ncy, self.cell_of, self.cell_start, self.sorted_index)

    def pair_args(self):
        """The same, and the largest reach and the rows last built, for `fluid_rates` (its strips)."""
        return self.args() + (self.reach, self.live_cells)

    def point_args(self):
        """The grid as the positional arguments of the kernels that visit the particles near a point."""
        return (self.x0, self.y0, 1.0 / self.cell_size, self.ncx, self.ncy, self.cell_start, self.sorted_index)

    def box_args(self):
        """The grid as the positional arguments of the kernels that visit the cells under a box."""
        return (self.x0, self.y0, 1.0 / self.cell_size, self.ncx, self.ncy, self.cell_start, self.sorted_index)
