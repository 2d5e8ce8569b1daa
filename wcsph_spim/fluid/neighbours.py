"""Cell-linked lists, one per smoothing-length level, built by one counting sort.

Particles take smoothing lengths h_min 2^l (l = 0 finest .. L coarsest: uniform water has one
level). Level l has square cells of size h_min 2^l (the solver's cells of h, a support 2h over
2 cells each side), all levels on one lattice anchored at the domain's lower-left corner, so a cell
of level l is exactly 2 x 2 cells of level l - 1. Each particle carries its column and row on the
finest lattice (`col_of`, `row_of`); its cell at level m is (col >> m, row >> m), exact integer
arithmetic for every level alike. A level's grid covers only the bounding box of its own particles
(its window, re-taken at every build), so a box of fine water pays for fine cells only where it is,
and the coarse water only for coarse cells (SPHinXsys' multi-level cell lists do the same).

The windows are concatenated in one `cell_start` (level 0 first, row-major within a window) and one
`sorted_index`, so a query visits, for each level m, the rows of its window within
`reach = ceil(2 max(h_query, h_m) / cell_m)` cells of its own cell, each row one contiguous range:

    for m in range(n_levels):
        y_lo, y_hi, x_lo, x_hi, base, nwx = level_window(col, row, m, reach, levels_i)
        for yy in range(y_lo, y_hi):
            for k in range(cell_start[base + yy * nwx + x_lo], cell_start[base + yy * nwx + x_hi]):
                b = sorted_index[k]

The sort is stable and the fluid particles come first in the state (0 .. n_fluid-1), so every
cell lists its fluid particles before its dummies: a kernel that needs only the fluid near a point
(the dummy pressure, the node reactions, the probes) walks cell by cell and stops at the first dummy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

# levels_i columns: the window's first column and row (on that level's lattice), its size, and the
# index of its first cell in the concatenated cell_start
CX_LO, CY_LO, NWX, NWY, BASE = range(5)
# levels_f columns: the level's cell size and its particles' largest h [m]
CELL, H_LEVEL = range(2)
NO_LIST = np.zeros(0, np.int64)       # `CellGrid.build` without a list: every particle


@njit(cache=True, inline="always")
def level_reach(h_query, m, levels_f):
    """Cells of level m around a point's that hold the support of a pair of h_query with level m."""
    return int(np.ceil(2.0 * max(h_query, levels_f[m, H_LEVEL]) / levels_f[m, CELL] - 1e-9))


@njit(cache=True, inline="always")
def level_window(col, row, m, reach, levels_i):
    """(y_lo, y_hi, x_lo, x_hi, base, nwx): the rows and columns of level m's window within `reach`
    cells of the cell holding finest-lattice column `col` and row `row`, clipped to the window
    (empty where the window lies farther), and where the window's cells start in cell_start."""
    cx = (col >> m) - levels_i[m, CX_LO]
    cy = (row >> m) - levels_i[m, CY_LO]
    nwx = levels_i[m, NWX]
    y_lo, y_hi = max(cy - reach, 0), min(cy + reach + 1, levels_i[m, NWY])
    x_lo, x_hi = max(cx - reach, 0), min(cx + reach + 1, nwx)
    if x_lo >= x_hi or y_lo >= y_hi:        # beside the window, not over it: no rows (a clipped column
        y_hi = y_lo                         # range past a row's end would read the next row's cells)
        x_hi = x_lo
    return y_lo, y_hi, x_lo, x_hi, levels_i[m, BASE], nwx


@njit(cache=True, inline="always")
def lattice_cell(px, py, x0, y0, inv_cell):
    """(column, row) of a point on the finest lattice (a probe, a triangle's corner)."""
    return int(np.floor((px - x0) * inv_cell)), int(np.floor((py - y0) * inv_cell))


@njit(cache=True, parallel=True)
def locate(x, y, h, x0, y0, inv_cell, ncx, ncy, h_min, n_levels, col_of, row_of, level_of, bounds, listed, use_list):
    """Each particle's finest-lattice column and row and its level (h = h_min 2^level, to 1e-9);
    `bounds[l]` = (first column, last column, first row, last row) of level l's particles on that
    level's lattice. Returns (particles outside the grid or non-finite, particles whose h is not a
    level's). `use_list`: only the particles `listed` (ascending; an event of the time steps by
    level), the rest left out of the cells as if absent."""
    outside = 0
    off_level = 0
    n_visit = listed.size if use_list else x.size
    if use_list:
        for i in prange(x.size):
            col_of[i] = -1
            row_of[i] = -1
    for j in prange(n_visit):
        i = listed[j] if use_list else np.int64(j)
        lv = 0
        level_h = h_min
        while lv < n_levels - 1 and h[i] > 1.5 * level_h:      # no log2: a few comparisons
            lv += 1
            level_h *= 2.0
        if abs(h[i] - level_h) > 1e-9 * level_h:
            off_level += 1
        level_of[i] = lv
        cx = int(np.floor((x[i] - x0) * inv_cell)) if np.isfinite(x[i]) else -1
        cy = int(np.floor((y[i] - y0) * inv_cell)) if np.isfinite(y[i]) else -1
        if cx < 0 or cy < 0 or cx >= ncx or cy >= ncy:
            col_of[i] = -1
            row_of[i] = -1
            outside += 1
        else:
            col_of[i] = cx
            row_of[i] = cy
    for lv in range(n_levels):                  # parallel min / max reductions, level by level
        x_lo, x_hi, y_lo, y_hi = ncx, -1, ncy, -1
        for j in prange(n_visit):
            i = listed[j] if use_list else np.int64(j)
            if level_of[i] == lv and col_of[i] >= 0:
                x_lo = min(x_lo, col_of[i] >> lv)
                x_hi = max(x_hi, col_of[i] >> lv)
                y_lo = min(y_lo, row_of[i] >> lv)
                y_hi = max(y_hi, row_of[i] >> lv)
        bounds[lv, 0] = x_lo
        bounds[lv, 1] = x_hi
        bounds[lv, 2] = y_lo
        bounds[lv, 3] = y_hi
    return outside, off_level


@njit(cache=True, parallel=True)
def _cell_indices(col_of, row_of, level_of, levels_i, cell_of):
    """Each particle's cell in the concatenated windows (-1 outside the grid), in parallel."""
    for i in prange(col_of.size):
        if col_of[i] < 0:
            cell_of[i] = -1
        else:
            lv = level_of[i]
            cell_of[i] = (levels_i[lv, BASE] + ((row_of[i] >> lv) - levels_i[lv, CY_LO]) * levels_i[lv, NWX]
                          + (col_of[i] >> lv) - levels_i[lv, CX_LO])


@njit(cache=True)
def sort_into_cells(col_of, row_of, level_of, levels_i, n_cells, cell_of, cell_start, cell_fill, sorted_index,
                    listed, use_list):
    """Counting sort of the particles (or, `use_list`, those `listed`, ascending) into the levels'
    windows (stable: a cell lists its particles in index order); `cell_of` the concatenated cell
    index (-1 outside the grid or not listed)."""
    n = listed.size if use_list else col_of.size
    _cell_indices(col_of, row_of, level_of, levels_i, cell_of)
    cell_start[: n_cells + 1] = 0
    for j in range(n):
        c = cell_of[listed[j] if use_list else np.int64(j)]
        if c >= 0:
            cell_start[c + 1] += 1
    running = 0
    for c in range(1, n_cells + 1):
        running += cell_start[c]
        cell_start[c] = running
    cell_fill[:n_cells] = cell_start[:n_cells]
    for j in range(n):
        i = listed[j] if use_list else np.int64(j)
        c = cell_of[i]
        if c >= 0:
            sorted_index[cell_fill[c]] = i
            cell_fill[c] += 1


@dataclass
class CellGrid:
    """The finest lattice over the domain, the levels' windows of the last build, and the arrays of
    the linked lists (reused between builds; `cell_start` grows when the windows do)."""

    x0: float
    y0: float
    cell_size: float       # the finest level's cell [m]
    reach: int             # cells of its own level from a particle's cell to the edge of its support
    ncx: int               # the finest lattice's columns and rows over the domain
    ncy: int
    h_min: float           # level l holds particles of h = h_min 2^l
    levels_i: np.ndarray   # (levels, 5) window of the last build: CX_LO, CY_LO, NWX, NWY, BASE
    levels_f: np.ndarray   # (levels, 2): CELL, H_LEVEL
    col_of: np.ndarray
    row_of: np.ndarray
    level_of: np.ndarray
    cell_of: np.ndarray
    sorted_index: np.ndarray
    cell_start: np.ndarray
    cell_fill: np.ndarray
    bounds: np.ndarray
    n_cells: int = 0

    @classmethod
    def covering(cls, x_min: float, x_max: float, y_min: float, y_max: float, cell_size: float,
                 n_particles: int, reach: int = 1, n_levels: int = 1, h_min: float | None = None) -> "CellGrid":
        """Cells of `cell_size` at the finest level, `reach` of them holding a particle's support
        (cell_size * reach >= 2h); level l has cells and h 2^l times the finest (default h:
        cell_size * reach / 2)."""
        ncx = max(1, int(np.ceil((x_max - x_min) / cell_size)))
        ncy = max(1, int(np.ceil((y_max - y_min) / cell_size)))
        h_min = h_min if h_min is not None else 0.5 * cell_size * reach
        levels_f = np.array([[cell_size * 2.0 ** l, h_min * 2.0 ** l] for l in range(n_levels)])
        grid = cls(x0=x_min, y0=y_min, cell_size=cell_size, reach=reach, ncx=ncx, ncy=ncy, h_min=h_min,
                   levels_i=np.zeros((n_levels, 5), np.int64), levels_f=levels_f,
                   col_of=np.empty(0, np.int64), row_of=np.empty(0, np.int64), level_of=np.empty(0, np.int64),
                   cell_of=np.empty(0, np.int64), sorted_index=np.empty(0, np.int64),
                   cell_start=np.zeros(1, np.int64), cell_fill=np.zeros(0, np.int64),
                   bounds=np.zeros((n_levels, 4), np.int64))
        grid.resize(n_particles)
        return grid

    @classmethod
    def for_particles(cls, x_min: float, x_max: float, y_min: float, y_max: float, h: np.ndarray,
                      cells_per_support: int) -> "CellGrid":
        """Levels from the finest h to the coarsest in `h` (each a power of two of the finest), cells
        of 2 h_l / `cells_per_support` at level l."""
        h_min, h_max = float(np.min(h)), float(np.max(h))
        n_levels = int(round(np.log2(h_max / h_min))) + 1
        return cls.covering(x_min, x_max, y_min, y_max, 2.0 * h_min / cells_per_support, np.size(h),
                            reach=cells_per_support, n_levels=n_levels, h_min=h_min)

    @property
    def n_levels(self) -> int:
        return self.levels_i.shape[0]

    def resize(self, n_particles: int) -> None:
        """Per-particle arrays for another particle count (splitting and merging)."""
        for name in ("col_of", "row_of", "level_of", "cell_of", "sorted_index"):
            setattr(self, name, np.empty(n_particles, np.int64))

    @property
    def x_max(self) -> float:
        return self.x0 + self.ncx * self.cell_size

    @property
    def y_max(self) -> float:
        return self.y0 + self.ncy * self.cell_size

    def build(self, x: np.ndarray, y: np.ndarray, h: np.ndarray | None = None, listed: np.ndarray | None = None) -> int:
        """Sort particles into their levels' cells; returns the number outside the grid. Without `h`
        every particle has the finest level's; with `listed` (ascending indices) only those."""
        use = (listed, True) if listed is not None else (NO_LIST, False)
        if h is None:
            h = np.full(x.size, self.h_min)
        if self.col_of.size != x.size:
            self.resize(x.size)
        outside, off_level = locate(x, y, h, self.x0, self.y0, 1.0 / self.cell_size, self.ncx, self.ncy,
                                    self.h_min, self.n_levels, self.col_of, self.row_of, self.level_of, self.bounds,
                                    *use)
        if off_level:
            bad = h[np.abs(h / (self.h_min * 2.0 ** np.round(np.log2(h / self.h_min))) - 1.0) > 1e-9]
            raise ValueError(f"CellGrid.build: {off_level} particle(s) with h not h_min 2^l "
                             f"(h_min {self.h_min:.6g} m, {self.n_levels} level(s)); first: {bad[:1]} m")
        base = 0
        for lv in range(self.n_levels):
            cx0, cx1, cy0, cy1 = (int(v) for v in self.bounds[lv])
            if cx1 < cx0:                                   # no particle at this level: an empty window
                cx0, cx1, cy0, cy1 = 0, -1, 0, -1
            self.levels_i[lv] = (cx0, cy0, cx1 - cx0 + 1, cy1 - cy0 + 1, base)
            base += (cx1 - cx0 + 1) * (cy1 - cy0 + 1)
        self.n_cells = base
        if self.cell_start.size < base + 1:
            self.cell_start = np.zeros(int(1.25 * base) + 1, np.int64)
            self.cell_fill = np.zeros(int(1.25 * base) + 1, np.int64)
        sort_into_cells(self.col_of, self.row_of, self.level_of, self.levels_i, base, self.cell_of,
                        self.cell_start, self.cell_fill, self.sorted_index, *use)
        return outside

    def args(self):
        """The lists as the positional arguments of the kernels that visit a particle's neighbours."""
        return (self.col_of, self.row_of, self.levels_i, self.levels_f, self.cell_start, self.sorted_index)

    def pair_lists(self):
        """The same and the strips, as the one bundle `fluid_rates` takes."""
        return self.args() + row_strips(self)

    def point_args(self):
        """The lists as the positional arguments of the kernels that visit the particles near a point."""
        return (self.x0, self.y0, 1.0 / self.cell_size, self.levels_i, self.levels_f, self.cell_start,
                self.sorted_index)


def row_strips(grid: CellGrid) -> tuple[int, int, int]:
    """(first finest row, finest rows a strip, strips) of the row strips `fluid_rates` deals out:
    strips as tall as the coarsest level's `reach` rows, starting `reach` coarsest rows below the
    lowest particle, on whole coarsest rows."""
    top = grid.n_levels - 1
    scale = 1 << top
    lowest = min((int(grid.levels_i[lv, CY_LO]) << lv) for lv in range(grid.n_levels)
                 if grid.levels_i[lv, NWY] > 0) if grid.n_cells else 0
    first = max((lowest >> top) - grid.reach, 0) * scale
    highest = max(((int(grid.levels_i[lv, CY_LO] + grid.levels_i[lv, NWY])) << lv) for lv in range(grid.n_levels))
    rows = grid.reach * scale
    return first, rows, max((highest - first + rows - 1) // rows, 0)
