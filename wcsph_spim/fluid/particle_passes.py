"""Per-particle passes of the fluid that need no neighbours: the stage update, the extremes the
guards and the time step read, the force sums of the dummy groups, the penetration count."""

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def euler_update(n_fluid, dt, x_n, y_n, vx_n, vy_n, rho_n, ax, ay, drho, x, y, vx, vy, rho, keep_as_level_n):
    """phi = phi^n + dt F, with the position rate the velocity held in (vx, vy) on entry.

    Predictor (dt/2, rates at n) and final update (dt, rates at n+1/2) of the Monaghan (1989)
    predictor-corrector: phi^{n+1} = 2 phi^{n+1/2} - phi^n = phi^n + dt F(phi^{n+1/2}).
    `keep_as_level_n`: also write phi^{n+1} into the level-n arrays (the next step's phi^n), which
    saves the next step its copy.
    """
    for i in prange(n_fluid):
        x[i] = x_n[i] + dt * vx[i]
        y[i] = y_n[i] + dt * vy[i]
        vx[i] = vx_n[i] + dt * ax[i]
        vy[i] = vy_n[i] + dt * ay[i]
        rho[i] = rho_n[i] + dt * drho[i]
        if keep_as_level_n:
            x_n[i] = x[i]
            y_n[i] = y[i]
            vx_n[i] = vx[i]
            vy_n[i] = vy[i]
            rho_n[i] = rho[i]


@njit(cache=True, parallel=True)
def fluid_extremes(n_fluid, vx, vy, ax, ay, rho, rho0, free_surface, part, first_bad):
    """Largest speed, acceleration, |rho - rho0|/rho0 off the free surface (the weak-compressibility
    check: a spray particle expanding at p = 0 says nothing about it), the same over all fluid
    particles, and the first particle with a non-finite value (-1 if none). Parallel over chunks,
    each with its own maxima in the scratch `part` (chunks x 4) and `first_bad` (chunks), reduced at
    the end (the result does not depend on the thread count)."""
    n_chunks = part.shape[0]
    size = (n_fluid + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        first_bad[c] = -1
        v2 = 0.0
        a2 = 0.0
        dev = 0.0
        dev_all = 0.0
        for i in range(c * size, min((c + 1) * size, n_fluid)):
            s = vx[i] * vx[i] + vy[i] * vy[i]
            q = ax[i] * ax[i] + ay[i] * ay[i]
            d = abs(rho[i] - rho0) / rho0
            if not (np.isfinite(s) and np.isfinite(q) and np.isfinite(d)):
                if first_bad[c] < 0:
                    first_bad[c] = i
                continue
            v2 = max(v2, s)
            a2 = max(a2, q)
            dev_all = max(dev_all, d)
            if not free_surface[i]:
                dev = max(dev, d)
        part[c, 0] = v2
        part[c, 1] = a2
        part[c, 2] = dev
        part[c, 3] = dev_all
    bad = -1
    for c in range(n_chunks):
        if first_bad[c] >= 0:
            bad = first_bad[c]
            break
    return (np.sqrt(part[:, 0].max()), np.sqrt(part[:, 1].max()), part[:, 2].max(), part[:, 3].max(), bad)


@njit(cache=True, parallel=True)
def group_forces(n_fluid, mass, group_accel, part):
    """(groups, 2) force the fluid exerts on each dummy group: -sum_a m_a group_accel[a, g, :], the
    exact reaction of the pair forces (chunked partial sums in the scratch `part`, chunks x groups x 2,
    reduced in a fixed order). A kernel and not a BLAS product: BLAS's own threads, left spinning,
    slowed every numba kernel after it 5-20x."""
    n_chunks = part.shape[0]
    size = (n_fluid + n_chunks - 1) // n_chunks
    n_groups = group_accel.shape[1]
    for c in prange(n_chunks):
        part[c, :, :] = 0.0
        for a in range(c * size, min((c + 1) * size, n_fluid)):
            for g in range(n_groups):
                part[c, g, 0] -= mass[a] * group_accel[a, g, 0]
                part[c, g, 1] -= mass[a] * group_accel[a, g, 1]
    out = np.zeros((n_groups, 2))
    for c in range(n_chunks):
        out += part[c]
    return out


@njit(cache=True)
def count_inside_boxes(n_fluid, x, y, boxes):
    """Fluid particles strictly inside any solid box (x_min, x_max, y_min, y_max): penetrations."""
    count = 0
    first = -1
    for i in range(n_fluid):
        for k in range(boxes.shape[0]):
            if boxes[k, 0] < x[i] < boxes[k, 1] and boxes[k, 2] < y[i] < boxes[k, 3]:
                count += 1
                if first < 0:
                    first = i
                break
    return count, first
