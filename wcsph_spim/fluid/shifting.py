"""Particle shifting of delta-plus-SPH (Sun et al. 2017), the case option `fluid.shifting`
(docs/NUMERICS-notes.md item 13). Off by default; why: NUMERICS-notes, "Design decisions", D5."""

import numpy as np
from numba import njit, prange

from .kernel import wendland_norms, wendland_pair, wendland_w
from .neighbours import level_window


@njit(cache=True, parallel=True)
def shifting_displacements(n_fluid, x, y, vx, vy, mass, rho, kernel_sum, h, dx0, strength, r_coeff, exponent,
                           surface_threshold, interior, col_of, row_of, levels_i, levels_f, cell_start,
                           sorted_index, out):
    """Particle shifting of delta-plus-SPH (Sun et al. 2017, eq. 13):
    dr_a = -strength (2h)^2 sum_b [1 + R (W_ab / W(dx0))^n] grad_a W_ab V_b, strength = CFL Ma,
    over the water. A particle whose kernel sum is below `surface_threshold` (on the free surface)
    does not move; between it and `interior` (near the surface) only the part along the surface is
    kept, the surface normal being -grad(kernel sum) / |grad(kernel sum)| (the kernel sum stands for
    Sun et al.'s lambda). Beside a wall only the part along the wall is kept, its normal the dummies'
    part of grad(kernel sum): with the dummies in the sum the water gathered at the walls and in the
    corners of a still tank (bottom pressure 5 % low), without them and unprojected it entered the
    walls (NUMERICS-notes D5).
    out[a] = (dx, dy, d rho, d vx, d vy): the displacement and the first-order change of density and
    velocity it carries, grad(phi) . dr with grad(phi)_a = sum_b (phi_b - phi_a) grad_a W_ab V_b over the
    water, so that a shifted particle takes the field of the place it moves to."""
    r2max = 4.0 * h * h
    inv_h = 1.0 / h
    w_norm, grad_norm = wendland_norms(h)
    w_ref = wendland_w(dx0, h)
    scale = -strength * 4.0 * h * h
    for a in prange(n_fluid):
        for j in range(5):
            out[a, j] = 0.0
        if kernel_sum[a] < surface_threshold:
            continue
        sx = 0.0
        sy = 0.0
        nx = 0.0
        ny = 0.0
        grx = 0.0
        gry = 0.0
        wx = 0.0
        wy = 0.0
        guxx = 0.0
        guxy = 0.0
        guyx = 0.0
        guyy = 0.0
        for m in range(levels_i.shape[0]):
            reach = int(np.ceil(2.0 * h / levels_f[m, 0] - 1e-9))
            y_lo, y_hi, x_lo, x_hi, base, nwx = level_window(col_of[a], row_of[a], m, reach, levels_i)
            for yy in range(y_lo, y_hi):
                for k in range(cell_start[base + yy * nwx + x_lo], cell_start[base + yy * nwx + x_hi]):
                    b = sorted_index[k]
                    if b == a:
                        continue
                    ddx = x[a] - x[b]
                    ddy = y[a] - y[b]
                    r2 = ddx * ddx + ddy * ddy
                    if r2 >= r2max or r2 == 0.0:
                        continue
                    w_ab, f_ab = wendland_pair(np.sqrt(r2) * inv_h, w_norm, grad_norm)
                    g = f_ab * (mass[b] / rho[b])
                    w_ratio = w_ab / w_ref
                    nx += g * ddx
                    ny += g * ddy
                    if b >= n_fluid:         # a wall: its part of the kernel gradient gives its normal
                        wx += g * ddx
                        wy += g * ddy
                        continue
                    f = g * (1.0 + r_coeff * w_ratio ** exponent)
                    sx += f * ddx
                    sy += f * ddy
                    grx += (rho[b] - rho[a]) * g * ddx
                    gry += (rho[b] - rho[a]) * g * ddy
                    guxx += (vx[b] - vx[a]) * g * ddx
                    guxy += (vx[b] - vx[a]) * g * ddy
                    guyx += (vy[b] - vy[a]) * g * ddx
                    guyy += (vy[b] - vy[a]) * g * ddy
        dxa = scale * sx
        dya = scale * sy
        if kernel_sum[a] < interior:
            norm = np.sqrt(nx * nx + ny * ny)
            if norm > 0.0:
                nx = -nx / norm                  # outward: the kernel sum falls towards the surface
                ny = -ny / norm
                along = dxa * nx + dya * ny
                dxa -= along * nx
                dya -= along * ny
        norm = np.sqrt(wx * wx + wy * wy)
        if norm > 0.0:                           # beside a wall: only along it
            wx /= norm
            wy /= norm
            along = dxa * wx + dya * wy
            dxa -= along * wx
            dya -= along * wy
        out[a, 0] = dxa
        out[a, 1] = dya
        out[a, 2] = grx * dxa + gry * dya
        out[a, 3] = guxx * dxa + guxy * dya
        out[a, 4] = guyx * dxa + guyy * dya


def shift_fluid(solver) -> None:
    """delta-plus-SPH shifting of the solver's present state, when the case asks for it
    (`solver.shift` allocated), on a fresh cell list with the last evaluation's kernel sums:
    positions, and the density and velocity they carry to first order. The level-n copy, if it holds
    the present state, moves too."""
    if solver.shift is None:
        return
    s, r, p = solver.state, solver.rates, solver.params
    vmax = solver.extremes()[0]
    solver.build_cell_list()
    shifting_displacements(s.n_fluid, s.x, s.y, s.vx, s.vy, s.mass, s.rho, r.kernel_sum, p.h, p.dx,
                           p.shift_cfl * vmax / p.c0, p.shift_r, p.shift_exponent, p.surface_threshold,
                           p.shift_interior, *solver.grid.args(), solver.shift)
    nf, level_n = s.n_fluid, solver.level_n
    for j, name in enumerate(("x", "y", "rho", "vx", "vy")):
        getattr(s, name)[:nf] += solver.shift[:, j]
        if level_n.is_present:
            np.copyto(level_n.arrays[name], getattr(s, name)[:nf])
    solver.moved()
