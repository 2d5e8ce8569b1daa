"""Per-particle passes of the time steps by level (level_stepping.py): the predicted state at an
event, the end of a particle's step, each level's extremes for its stable step.

Times inside a cycle are counted in half-units of the finest step dt_0 (`t_half`): a particle of
bin b steps 2^b dt_0, that is 2^(b+1) half-units, from the cycle's start.
"""

import numpy as np
from numba import njit, prange

from .kernel import NORM_2D


@njit(cache=True, parallel=True)
def predict_fluid(listed_fluid, t_half, half_dt, level_of, level_bin, x_n, y_n, vx_n, vy_n, rho_n, ax, ay, drho,
                  x, y, vx, vy, rho):
    """Each fluid particle the event lists at the event time, tau into its own step, from its level
    n with the rates of its last step (the predictor of NUMERICS.md section 1, "Integration", at
    any tau): r = r^n + tau (v^n + tau a / 2), v = v^n + tau a, rho = rho^n + tau drho/dt."""
    for j in prange(listed_fluid.size):
        i = listed_fluid[j]
        period = 2 << level_bin[level_of[i]]
        tau = (t_half % period) * half_dt
        x[i] = x_n[i] + tau * (vx_n[i] + 0.5 * tau * ax[i])
        y[i] = y_n[i] + tau * (vy_n[i] + 0.5 * tau * ay[i])
        vx[i] = vx_n[i] + tau * ax[i]
        vy[i] = vy_n[i] + tau * ay[i]
        rho[i] = rho_n[i] + tau * drho[i]


@njit(cache=True, parallel=True)
def finish_steps(first, stop, t_half, dt0, level_of, level_bin, gx, gy, h, mass, x_n, y_n, vx_n, vy_n, rho_n,
                 ax, ay, drho, kernel_sum, sum_ax, sum_ay, sum_drho, sum_kernel, x, y, vx, vy, rho):
    """The particles whose step ends at `t_half`: phi^{n+1} from the sums of their step's events
    (each pair's impulse at the events of its finer-stepped end), as the PEC final update
    (NUMERICS.md section 1): r^{n+1} = r^n + dt (v^n + dt a^- / 2), v^{n+1} = v^n + sum dt_e a_e + dt g,
    rho^{n+1} = rho^n + sum dt_e D_e; their rates for the next step's predictor become the step's
    means (gravity and the kernel sum's self term added once); the sums restart from zero. Over
    the fluid particles first .. stop-1 (one level's, when the fluid is grouped by level)."""
    for i in prange(first, stop):
        b = level_bin[level_of[i]]
        if t_half % (2 << b) != 0:
            continue
        dt = dt0 * (1 << b)
        inv_dt = 1.0 / dt
        x[i] = x_n[i] + dt * (vx_n[i] + 0.5 * dt * ax[i])
        y[i] = y_n[i] + dt * (vy_n[i] + 0.5 * dt * ay[i])
        vx[i] = vx_n[i] + sum_ax[i] + dt * gx
        vy[i] = vy_n[i] + sum_ay[i] + dt * gy
        rho[i] = rho_n[i] + sum_drho[i]
        ax[i] = sum_ax[i] * inv_dt + gx
        ay[i] = sum_ay[i] * inv_dt + gy
        drho[i] = sum_drho[i] * inv_dt
        kernel_sum[i] = sum_kernel[i] * inv_dt + NORM_2D / (h[i] * h[i]) * mass[i] / rho[i]
        x_n[i] = x[i]
        y_n[i] = y[i]
        vx_n[i] = vx[i]
        vy_n[i] = vy[i]
        rho_n[i] = rho[i]
        sum_ax[i] = 0.0
        sum_ay[i] = 0.0
        sum_drho[i] = 0.0
        sum_kernel[i] = 0.0


@njit(cache=True, parallel=True)
def add_scaled(out, weight, src, listed_fluid):
    """out += weight src for (n, groups, 2) arrays over the listed fluid particles, in parallel (the
    groups' accelerations of an event)."""
    for j in prange(listed_fluid.size):
        i = listed_fluid[j]
        for g in range(src.shape[1]):
            out[i, g, 0] += weight * src[i, g, 0]
            out[i, g, 1] += weight * src[i, g, 1]


@njit(cache=True, parallel=True)
def level_extremes(n_fluid, h, h_min, n_levels, vx, vy, ax, ay, level_of):
    """(n_levels, 3): each level's largest speed [m/s], acceleration [m/s^2] and fluid count; writes
    each fluid particle's level (h = h_min 2^level) into `level_of`. Parallel over 64 chunks, reduced
    in a fixed order."""
    n_chunks = 64
    size = (n_fluid + n_chunks - 1) // n_chunks
    part = np.zeros((n_chunks, n_levels, 3))
    for c in prange(n_chunks):
        for i in range(c * size, min((c + 1) * size, n_fluid)):
            lv = int(np.log2(h[i] / h_min) + 0.5)
            level_of[i] = lv
            part[c, lv, 0] = max(part[c, lv, 0], vx[i] * vx[i] + vy[i] * vy[i])
            part[c, lv, 1] = max(part[c, lv, 1], ax[i] * ax[i] + ay[i] * ay[i])
            part[c, lv, 2] += 1.0
    out = np.zeros((n_levels, 3))
    for c in range(n_chunks):
        for lv in range(n_levels):
            out[lv, 0] = max(out[lv, 0], part[c, lv, 0])
            out[lv, 1] = max(out[lv, 1], part[c, lv, 1])
            out[lv, 2] += part[c, lv, 2]
    out[:, 0] = np.sqrt(out[:, 0])
    out[:, 1] = np.sqrt(out[:, 1])
    return out


@njit(cache=True)
def _or_along_rows(src, dst, dilate):
    """dst[r, c] = the OR of src[r, c - dilate .. c + dilate] (clipped to the row)."""
    n_rows, n_cols = src.shape
    for r in range(n_rows):
        for c in range(n_cols):
            acc = 0
            for cc in range(max(c - dilate, 0), min(c + dilate + 1, n_cols)):
                acc |= src[r, cc]
            dst[r, c] = acc


@njit(cache=True, parallel=True)
def listed_bits(x, y, h, h_min, level_bin, x0, y0, block, dilate, out):
    """out[i]: bit b set where particle i (fluid or dummy) lies within `dilate` blocks of square
    blocks of side `block` [m] of a particle of bin b: the particles an event of bin b lists (its
    pairs' ends, and the water around every listed dummy). Bins by level, h = h_min 2^level."""
    n = x.size
    col = np.empty(n, np.int64)
    row = np.empty(n, np.int64)
    bit = np.empty(n, np.int64)
    for i in prange(n):
        col[i] = max(int((x[i] - x0) / block), 0)
        row[i] = max(int((y[i] - y0) / block), 0)
        bit[i] = 1 << level_bin[min(int(np.log2(h[i] / h_min) + 0.5), level_bin.size - 1)]
    ncx, ncy = col.max() + 1, row.max() + 1
    cells = np.zeros((ncy, ncx), np.int64)
    for i in range(n):
        cells[row[i], col[i]] |= bit[i]
    wide = np.zeros((ncy, ncx), np.int64)                # the OR over the window, along x then y
    _or_along_rows(cells, wide, dilate)
    _or_along_rows(wide.T, cells.T, dilate)
    for i in prange(n):
        out[i] = cells[row[i], col[i]]
