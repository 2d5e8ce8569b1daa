"""The delta-SPH term alone (particles at rest, no pressure, no gravity) on a density bump."""

import numba
import numpy as np

from wcsph_spim.fluid import equations as eq
from wcsph_spim.fluid.neighbours import CellGrid

DX = 0.01
H = 1.3 * DX
RHO0, C0 = 1000.0, 20.0


def bump_setup(amplitude=5.0):
    g = (np.arange(40) + 0.5) * DX
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    r2 = (x - 0.2) ** 2 + (y - 0.2) ** 2
    rho = RHO0 + amplitude * np.exp(-r2 / (0.03 ** 2))
    mass = np.full(x.size, RHO0 * DX * DX)
    grid = CellGrid.covering(0.0, 0.4, 0.0, 0.4, 2 * H, x.size)
    grid.build(x, y)
    return x, y, rho, mass, grid


def diffusion_rate(x, y, rho, mass, grid, hydrostatic=False, gy=0.0):
    n = x.size
    zeros = np.zeros(n)
    drho = np.zeros(n)
    eq.fluid_rates(n, x, y, zeros, zeros, rho, zeros, mass, np.full(n, -1, np.int32), np.full(n, H), C0, RHO0,
                   0.0, 0.1, hydrostatic, 0.0, gy, grid.pair_lists(),
                   (np.zeros(n), np.zeros(n), drho, np.zeros((n, 1, 2)), np.zeros(n), np.zeros((0, 2))),
                   (np.empty((x.size, 9)), np.empty((x.size, 4))), numba.get_num_threads(),
                   (np.zeros(grid.n_levels, np.int64), 0, 0.0))
    return drho


def test_density_diffusion_conserves_mass():
    x, y, rho, mass, grid = bump_setup()
    drho = diffusion_rate(x, y, rho, mass, grid)
    volume = mass / rho
    # sum_a V_a drho_a = 0: the pairwise terms cancel exactly
    assert abs(np.sum(volume * drho)) < 1e-12 * np.sum(np.abs(volume * drho))


def test_density_diffusion_damps_a_density_bump():
    x, y, rho, mass, grid = bump_setup()
    peak = int(np.argmax(rho))
    drho = diffusion_rate(x, y, rho, mass, grid)
    assert drho[peak] < 0.0          # the densest particle loses density
    ring = (np.abs(np.hypot(x - 0.2, y - 0.2) - 0.05) < DX)
    assert np.all(drho[ring] > 0.0)  # the flank of the bump gains it
    amplitude = [rho.max() - RHO0]
    dt = 0.2 * H / C0
    for _ in range(200):
        rho = rho + dt * diffusion_rate(x, y, rho, mass, grid)
        amplitude.append(rho.max() - RHO0)
    assert np.all(np.diff(amplitude) < 0.0)
    assert amplitude[-1] < 0.8 * amplitude[0]


def test_hydrostatic_correction_removes_diffusion_of_a_hydrostatic_column():
    # the plain term diffuses the hydrostatic gradient where the kernel is truncated (edges);
    # the Fourtakas correction makes the term vanish everywhere
    x, y, _, mass, grid = bump_setup(amplitude=0.0)
    g = 9.81
    rho = RHO0 + RHO0 * g * (0.4 - y) / C0 ** 2
    plain = diffusion_rate(x, y, rho, mass, grid, hydrostatic=False, gy=-g)
    corrected = diffusion_rate(x, y, rho, mass, grid, hydrostatic=True, gy=-g)
    assert np.max(np.abs(plain)) > 1e-4
    assert np.max(np.abs(corrected)) < 1e-9 * np.max(np.abs(plain))
