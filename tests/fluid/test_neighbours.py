import numpy as np
import pytest
from numba import njit

from wcsph_spim.fluid.neighbours import CELL, CellGrid, level_window


@njit(cache=True)
def count_pairs_within(x, y, radius, col_of, row_of, levels_i, levels_f, cell_start, sorted_index,
                       out_i, out_j):
    """All ordered pairs (i, j), i != j, closer than `radius`, found through the cell lists the way the
    kernels walk them (level_window per level); with out_i.size == 0 only counts."""
    n = x.size
    r2max = radius * radius
    k = 0
    for i in range(n):
        if col_of[i] < 0:
            continue
        for m in range(levels_i.shape[0]):
            reach = int(np.ceil(radius / levels_f[m, CELL] - 1e-9))
            y_lo, y_hi, x_lo, x_hi, base, nwx = level_window(col_of[i], row_of[i], m, reach, levels_i)
            for yy in range(y_lo, y_hi):
                for s in range(cell_start[base + yy * nwx + x_lo], cell_start[base + yy * nwx + x_hi]):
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


def brute_force_pairs(x, y, radius):
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    i, j = np.nonzero(d2 < radius * radius)
    keep = i != j
    return set(zip(i[keep].tolist(), j[keep].tolist()))


@pytest.mark.parametrize("reach", [1, 2, 3])
def test_cell_list_finds_exactly_the_brute_force_pairs(reach):
    rng = np.random.default_rng(7)
    for n, radius in [(500, 0.05), (2000, 0.031), (50, 0.4)]:
        x = rng.uniform(-0.3, 0.7, n)
        y = rng.uniform(0.1, 1.1, n)
        grid = CellGrid.covering(-0.3, 0.7, 0.1, 1.1, radius / reach, n, reach=reach)
        assert grid.build(x, y) == 0
        count = count_pairs_within(x, y, radius, *grid.args(), np.empty(0, np.int64), np.empty(0, np.int64))
        out_i, out_j = np.empty(count, np.int64), np.empty(count, np.int64)
        count_pairs_within(x, y, radius, *grid.args(), out_i, out_j)
        found = set(zip(out_i.tolist(), out_j.tolist()))
        assert len(found) == count
        assert found == brute_force_pairs(x, y, radius)


def test_cell_list_reports_particles_outside_the_grid():
    x = np.array([0.1, 0.5, 2.0, np.nan])
    y = np.array([0.1, 0.5, 0.5, 0.5])
    grid = CellGrid.covering(0.0, 1.0, 0.0, 1.0, 0.25, 4)
    assert grid.build(x, y) == 2
    assert list(grid.cell_of[2:]) == [-1, -1]


def test_rebuilt_cell_list_equals_a_fresh_one_as_the_particles_move():
    """A rebuild rewrites only the cells near the occupied range: the cells the particles left must be
    emptied, and every cell of the grid (also far from the particles, as a probe reads it) must read
    as a list built from scratch."""
    rng = np.random.default_rng(3)
    n = 400
    reused = CellGrid.covering(0.0, 2.0, 0.0, 3.0, 0.05, n, reach=2)
    for centre_y, spread in [(0.3, 0.2), (2.6, 0.1), (1.4, 0.9), (0.1, 0.05), (2.9, 0.02)]:
        x = rng.uniform(0.5, 1.5, n)
        y = np.clip(rng.normal(centre_y, spread, n), 0.0, 2.999)
        fresh = CellGrid.covering(0.0, 2.0, 0.0, 3.0, 0.05, n, reach=2)
        assert reused.build(x, y) == 0 and fresh.build(x, y) == 0
        assert reused.n_cells == fresh.n_cells
        np.testing.assert_array_equal(reused.cell_start[:reused.n_cells + 1], fresh.cell_start[:fresh.n_cells + 1])
        np.testing.assert_array_equal(reused.sorted_index, fresh.sorted_index)
        assert reused.n_cells < reused.ncx * reused.ncy or spread > 0.5     # the particles' box only


def test_levels_of_smoothing_length_find_exactly_the_brute_force_pairs():
    """Particles of h, 2h and 4h in cells of their own level: a search of any radius visits each
    level's window and misses no pair."""
    rng = np.random.default_rng(11)
    n = 1500
    x = rng.uniform(0.0, 1.0, n)
    y = rng.uniform(0.0, 1.0, n)
    h = 0.01 * 2.0 ** rng.integers(0, 3, n)
    grid = CellGrid.for_particles(0.0, 1.0, 0.0, 1.0, h, cells_per_support=2)
    assert grid.n_levels == 3 and grid.build(x, y, h) == 0
    assert set(grid.level_of.tolist()) == {0, 1, 2}
    for radius in (0.02, 0.05, 0.08):
        count = count_pairs_within(x, y, radius, *grid.args(), np.empty(0, np.int64), np.empty(0, np.int64))
        out_i, out_j = np.empty(count, np.int64), np.empty(count, np.int64)
        count_pairs_within(x, y, radius, *grid.args(), out_i, out_j)
        assert set(zip(out_i.tolist(), out_j.tolist())) == brute_force_pairs(x, y, radius)


def test_a_smoothing_length_off_the_levels_is_refused():
    grid = CellGrid.for_particles(0.0, 1.0, 0.0, 1.0, np.array([0.01, 0.04]), cells_per_support=2)
    with pytest.raises(ValueError, match="h not h_min 2"):
        grid.build(np.array([0.5, 0.6]), np.array([0.5, 0.5]), np.array([0.01, 0.015]))


def test_the_cell_list_after_a_sort_is_the_list_of_the_sorted_particles():
    """`sort_fluid_by_cell` renumbers the cell list instead of building it again: it must be the
    list a fresh build of the sorted particles gives."""
    from tests.conftest import CASES
    from wcsph_spim.case.loader import load_case
    from wcsph_spim.fluid.solver import FluidSolver
    from wcsph_spim.scene import build_scene

    scene = build_scene(load_case(CASES / "dam_break.yaml", ["discretisation.dx_m=0.04"]).case)
    solver = FluidSolver(scene.params, scene.initial, len(scene.group_names), scene.domain, scene.solid_boxes)
    s = solver.state
    rng = np.random.default_rng(5)
    nf = s.n_fluid
    s.x[:nf] += rng.uniform(-0.5, 0.5, nf) * 0.04          # shuffle the order against the cells
    s.y[:nf] += rng.uniform(-0.5, 0.5, nf) * 0.04
    solver.sort_fluid_by_cell()
    fresh = CellGrid.covering(solver.grid.x0, solver.grid.x_max, solver.grid.y0, solver.grid.y_max,
                              solver.grid.cell_size, s.n, reach=solver.grid.reach)
    assert fresh.build(s.x, s.y) == 0
    np.testing.assert_array_equal(solver.grid.cell_start[:solver.grid.n_cells + 1],
                                  fresh.cell_start[:fresh.n_cells + 1])
    np.testing.assert_array_equal(solver.grid.sorted_index, fresh.sorted_index)
    np.testing.assert_array_equal(solver.grid.cell_of, fresh.cell_of)
