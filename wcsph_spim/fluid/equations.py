"""WCSPH rate equations as numba kernels (NUMERICS.md section 1).

Particles 0 .. n_fluid-1 are fluid; n_fluid .. n-1 are dummy (wall or body) particles whose
`group` says which wall or body they belong to. Every kernel but `fluid_rates` is a gather: it
loops over the particles it writes (`prange`), visits neighbours through the cell list and writes
only its own entries. `fluid_rates` visits each pair once and adds to both ends, in strips of cell
rows that do not overlap; its sums too are added in an order that does not depend on the number of
threads. One rate evaluation is three passes:

1. `fluid_pressure`: equation of state and free-surface flag for the fluid (no neighbours);
2. `dummy_pressure`: Adami et al. (2012) pressure and density of the dummy particles;
3. `fluid_rates`: continuity with delta-SPH, momentum with artificial viscosity, and the
   pairwise force of every wall or body group on each fluid particle, and the kernel sum.

The pair force is one inlined helper (`pair_momentum_coeff`), shared with the reaction that the
coupling gathers on a solid's nodes (coupling.py), so the two are the same arithmetic.
"""

import numpy as np
from numba import njit, prange

from .kernel import NORM_2D, wendland_w
from .neighbours import particle_cells, point_cells


@njit(cache=True, inline="always")
def pair_momentum_coeff(p_rho2_a, p_rho2_b, v_dot_r, rho_sum, inv_r2eps, viscosity):
    """p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab (paper eq. 1), with Monaghan (1992) viscosity
    Pi_ab = -alpha h c0 (v_ab . r_ab) / (rhobar_ab (r^2 + 0.01 h^2)) for v_ab . r_ab < 0;
    `viscosity` = alpha h c0, `rho_sum` = rho_a + rho_b = 2 rhobar_ab. The force on a from b is
    -m_a m_b coeff grad_a W_ab."""
    coeff = p_rho2_a + p_rho2_b
    if v_dot_r < 0.0:
        coeff -= 2.0 * viscosity * v_dot_r * inv_r2eps / rho_sum
    return coeff


@njit(cache=True, parallel=True)
def fluid_pressure(n_fluid, rho, kernel_sum, c0, rho0, surface_threshold, p, free_surface):
    """p = c0^2 (rho - rho0) (paper eq. 3); p = 0 on the free surface (paper 1.1.2), where the
    kernel sum sum_b V_b W_ab (fluid and dummy, self included) is below the threshold. The kernel
    sum comes from the previous evaluation's `fluid_rates` (half a step old), which saves a pass."""
    for a in prange(n_fluid):
        on_surface = surface_threshold > 0.0 and kernel_sum[a] < surface_threshold
        free_surface[a] = on_surface
        p[a] = 0.0 if on_surface else c0 * c0 * (rho[a] - rho0)


@njit(cache=True, parallel=True)
def dummy_pressure(n_fluid, x, y, rho, p, h, h_uniform, c0, rho0, gx, gy, dummy_ax, dummy_ay,
                   reach_of, ncx, ncy, cell_of, cell_start, sorted_index):
    """Adami, Hu & Adams (2012) eq. 27: p_w = [sum_f p_f W + (g - a_w) . sum_f rho_f r_wf W] / sum_f W,
    and rho_w = rho0 + p_w / c0^2 from the inverse equation of state; W with the pair's coarser h."""
    n = x.size
    for w in prange(n_fluid, n):
        sw = 0.0
        sp = 0.0
        srx = 0.0
        sry = 0.0
        c = cell_of[w]
        if c >= 0:
            y_lo, y_hi, x_lo, x_hi = particle_cells(c, reach_of[w], ncx, ncy)
            for yy in range(y_lo, y_hi):
                for cc in range(yy * ncx + x_lo, yy * ncx + x_hi):
                    for k in range(cell_start[cc], cell_start[cc + 1]):
                        f = sorted_index[k]
                        if f >= n_fluid:
                            break            # a cell lists its fluid first: only dummies follow
                        dx = x[w] - x[f]
                        dy = y[w] - y[f]
                        r2 = dx * dx + dy * dy
                        h_wf = h_uniform if h_uniform > 0.0 else max(h[w], h[f])
                        if r2 < 4.0 * h_wf * h_wf:
                            wk = wendland_w(np.sqrt(r2), h_wf)
                            sw += wk
                            sp += p[f] * wk
                            srx += rho[f] * dx * wk
                            sry += rho[f] * dy * wk
        i = w - n_fluid
        pw = 0.0
        if sw > 0.0:
            pw = (sp + (gx - dummy_ax[i]) * srx + (gy - dummy_ay[i]) * sry) / sw
        p[w] = pw
        rho[w] = rho0 + pw / (c0 * c0)


# no zero-division checks in the pair loop; sums may be reassociated and fused (10-14 % faster, best of
# 5 x 40 evaluations: 5.46-5.61 against 5.98-6.38 ms, BENCHMARKS.md), but NaN and inf keep their IEEE
# meaning ("nnan" and "ninf" left out) so that the non-finite guard still sees a broken state
@njit(cache=True, parallel=True, error_model="numpy", fastmath={"nsz", "arcp", "contract", "afn", "reassoc"})
def fluid_rates(n_fluid, x, y, vx, vy, rho, p, mass, group, h, h_uniform, c0, rho0, alpha, delta,
                hydrostatic_correction, gx, gy, reach_of, ncx, ncy, cell_of, cell_start, sorted_index, reach,
                live_cells, ax, ay, drho, group_accel, kernel_sum, pack, acc, n_threads):
    """Rates of the fluid particles, each pair visited once. `pack` (n x 9) and `acc` (n x 4) are
    scratch in cell order: the neighbours' data, and the sums (ax, ay, drho, kernel sum);
    `n_threads` (numba.get_num_threads()) only deals the strips out, it changes no result.

    Continuity (paper eq. 2) + delta-SPH (Molteni & Colagrossi 2009, with the hydrostatic
    correction of Fourtakas et al. 2019): D_a = delta h c0 sum_b psi_ab . grad_a W_ab V_b with
    psi_ab = 2 (rho_a - rho_b + rho_ab^H) r_ab / (r^2 + 0.01 h^2), rho_ab^H = -rho0 g.r_ab / c0^2.
    (NUMERICS.md writes rho_b - rho_a; with r_ab = r_a - r_b that lowers rho_a where neighbours are
    denser, so the sign here is the one that diffuses; tests/fluid/test_density_diffusion.py.)
    Momentum (paper eq. 1) with Monaghan (1992) viscosity
    Pi_ab = -alpha h c0 (v_ab . r_ab) / (rhobar_ab (r^2 + 0.01 h^2)) for v_ab . r_ab < 0.
    group_accel[a, g, :] is the part of dv_a/dt due to dummy group g (wall or body): the force the
    fluid exerts on that group is -sum_a m_a group_accel[a, g, :].
    kernel_sum[a] = sum_b V_b W_ab (self included), for the next free-surface detection.

    Smoothing lengths: `h[a]` per particle, a pair taking h_ab = max(h_a, h_b) in W, grad W, the
    viscosity and the diffusion, so that every pair term stays symmetric and momentum exact across
    resolutions (docs/NUMERICS-notes.md item 28); `h_uniform` > 0 says every particle has that h (the
    constants are then hoisted out of the pair loop). A particle visits the cells within its own
    `reach_of` (at most `reach`, the strip height).

    Every term of a pair is the same arithmetic seen from both ends (grad_b W_ba = -grad_a W_ab, the
    pressure coefficient symmetric, the diffusion antisymmetric), so a particle visits only the
    neighbours after it in cell order (the rest of its own cell row, then the rows above) and adds
    the pair's share to both: half the pairs of a gather, 1.85 x faster on one thread. Rows are
    dealt out in strips of `reach` rows: a strip writes its own rows and the `reach` above, so the
    even strips run in parallel, then the odd ones. Each sum is added in the same order whatever the
    number of threads (docs/NUMERICS-notes.md item 29; tests/fluid/test_equations_brute_force.py
    checks against all pairs).
    """
    n_groups = group_accel.shape[1]
    hydrostatic = rho0 / (c0 * c0) if hydrostatic_correction else 0.0
    # once per call, in cell order: what the pair loop reads of a particle
    # (x, y, vx, vy, rho, m, m/rho, p/rho^2, h), so that the neighbours of a cell range stream from memory
    n_listed = cell_start[ncx * ncy]
    for k in prange(n_listed):
        b = sorted_index[k]
        pack[k, 0] = x[b]
        pack[k, 1] = y[b]
        pack[k, 2] = vx[b]
        pack[k, 3] = vy[b]
        pack[k, 4] = rho[b]
        pack[k, 5] = mass[b]
        pack[k, 6] = mass[b] / rho[b]
        pack[k, 7] = p[b] / (rho[b] * rho[b])
        pack[k, 8] = h[b]
        acc[k, 0] = 0.0
        acc[k, 1] = 0.0
        acc[k, 2] = 0.0
        acc[k, 3] = NORM_2D / (h[b] * h[b]) * pack[k, 6]          # the kernel sum's self term
    for a in prange(n_fluid):
        for g in range(n_groups):
            group_accel[a, g, 0] = 0.0
            group_accel[a, g, 1] = 0.0
    row_lo = live_cells[0] // ncx                # the rows the cell list has written
    row_hi = min((live_cells[1] + ncx - 1) // ncx, ncy)
    n_strips = (row_hi - row_lo + reach - 1) // reach
    for parity in range(2):
        count = (n_strips + 1 - parity) // 2
        per_thread = (count + n_threads - 1) // n_threads
        for i in prange(n_threads * per_thread):
            s = (i % n_threads) * per_thread + i // n_threads   # cyclic: each thread gets every height
            if s >= count:
                continue
            r0 = row_lo + (2 * s + parity) * reach
            for cy in range(r0, min(r0 + reach, ncy)):
                for cx in range(ncx):
                    c = cy * ncx + cx
                    for ka in range(cell_start[c], cell_start[c + 1]):
                        ra = reach_of[sorted_index[ka]]
                        _pair_rates_forward(ka, cy, min(cy + ra + 1, ncy), max(cx - ra, 0), min(cx + ra + 1, ncx),
                                            ncx, n_fluid, cell_start, sorted_index, group, pack, acc, group_accel,
                                            h_uniform, c0, alpha, delta, hydrostatic, gx, gy)
    for k in prange(n_listed):
        a = sorted_index[k]
        if a < n_fluid:
            ax[a] = acc[k, 0] + gx
            ay[a] = acc[k, 1] + gy
            drho[a] = acc[k, 2]
            kernel_sum[a] = acc[k, 3]


@njit(cache=True, inline="always", error_model="numpy", fastmath={"nsz", "arcp", "contract", "afn", "reassoc"})
def _pair_rates_forward(ka, cy, y_hi, x_lo, x_hi, ncx, n_fluid, cell_start, sorted_index, group, pack, acc,
                        group_accel, h_uniform, c0, alpha, delta, hydrostatic, gx, gy):
    """The pairs of the particle at cell-order position ka with those after it (fluid_rates)."""
    a = sorted_index[ka]
    a_fluid = a < n_fluid
    x_a, y_a, vx_a, vy_a = pack[ka, 0], pack[ka, 1], pack[ka, 2], pack[ka, 3]
    rho_a, m_a, vol_a, p_rho2_a, h_a = pack[ka, 4], pack[ka, 5], pack[ka, 6], pack[ka, 7], pack[ka, 8]
    hh = h_uniform if h_uniform > 0.0 else h_a
    r2max = 4.0 * hh * hh                          # with h_uniform: the pair constants, hoisted
    eps = 0.01 * hh * hh
    inv_h = 1.0 / hh
    w_norm = NORM_2D / (hh * hh)                   # W = w_norm t^4 (2q + 1), t = 1 - q/2
    grad_norm = -5.0 * NORM_2D / (hh * hh * hh * hh)   # grad_a W = grad_norm t^3 r_ab
    viscosity = alpha * hh * c0
    diffusion = delta * hh * c0
    acc_x = 0.0
    acc_y = 0.0
    d_rho = 0.0
    k_sum = 0.0
    for yy in range(cy, y_hi):
        k_lo = ka + 1 if yy == cy else cell_start[yy * ncx + x_lo]
        for kb in range(k_lo, cell_start[yy * ncx + x_hi]):
            b = sorted_index[kb]
            b_fluid = b < n_fluid
            if not (a_fluid or b_fluid):
                continue                                   # two dummies: nothing to compute
            dx = x_a - pack[kb, 0]
            dy = y_a - pack[kb, 1]
            r2 = dx * dx + dy * dy
            if h_uniform <= 0.0:                           # the pair's h_ab = max(h_a, h_b)
                hh = max(h_a, pack[kb, 8])
                r2max = 4.0 * hh * hh
            if r2 >= r2max or r2 == 0.0:
                continue
            if h_uniform <= 0.0:
                eps = 0.01 * hh * hh
                inv_h = 1.0 / hh
                w_norm = NORM_2D * inv_h * inv_h
                grad_norm = -5.0 * w_norm * inv_h * inv_h
                viscosity = alpha * hh * c0
                diffusion = delta * hh * c0
            q = np.sqrt(r2) * inv_h                        # Wendland C2 (kernel.py), fused: r < 2h here
            t = 1.0 - 0.5 * q
            t3 = t * t * t
            w_ab = w_norm * t3 * t * (2.0 * q + 1.0)
            f = grad_norm * t3
            gwx = f * dx                                   # grad_a W_ab = -grad_b W_ba
            gwy = f * dy
            dvx = vx_a - pack[kb, 2]
            dvy = vy_a - pack[kb, 3]
            rho_b = pack[kb, 4]
            m_b = pack[kb, 5]
            vol_b = pack[kb, 6]
            inv_r2eps = 1.0 / (r2 + eps)
            div = dvx * gwx + dvy * gwy                    # v_ab . grad_a W_ab = v_ba . grad_b W_ba
            coeff = pair_momentum_coeff(p_rho2_a, pack[kb, 7], dvx * dx + dvy * dy, rho_a + rho_b, inv_r2eps,
                                        viscosity)
            cgx = coeff * gwx
            cgy = coeff * gwy
            if a_fluid:
                k_sum += vol_b * w_ab
                d_rho += m_b * div
                acc_x -= m_b * cgx
                acc_y -= m_b * cgy
                if b_fluid:
                    if diffusion > 0.0:                    # psi_ab . grad_a W_ab, antisymmetric in a, b
                        diff = (diffusion * 2.0 * (rho_a - rho_b - hydrostatic * (gx * dx + gy * dy))
                                * (f * r2) * inv_r2eps)
                        d_rho += diff * vol_b
                        acc[kb, 2] -= diff * vol_a
                else:
                    g = group[b]
                    group_accel[a, g, 0] -= m_b * cgx
                    group_accel[a, g, 1] -= m_b * cgy
            if b_fluid:
                acc[kb, 0] += m_a * cgx
                acc[kb, 1] += m_a * cgy
                acc[kb, 2] += m_a * div
                acc[kb, 3] += vol_a * w_ab
                if not a_fluid:
                    g = group[a]
                    group_accel[b, g, 0] += m_a * cgx
                    group_accel[b, g, 1] += m_a * cgy
    if a_fluid:
        acc[ka, 0] += acc_x
        acc[ka, 1] += acc_y
        acc[ka, 2] += d_rho
        acc[ka, 3] += k_sum


@njit(cache=True, parallel=True)
def shepard_fluid_pressure(px, py, probe_h, n_fluid, x, y, p, x0, y0, inv_cell, ncx, ncy, cell_start, sorted_index,
                           out):
    """Probe pressure: sum_f p_f W / sum_f W over the fluid around each point (NUMERICS.md 4), W with
    the probe's own smoothing length `probe_h` (that of the water where it sits); 0 (dry: gauge
    pressure) where no fluid particle is within the kernel support."""
    for i in prange(px.size):
        h = probe_h[i]
        r2max = 4.0 * h * h
        reach = int(np.ceil(2.0 * h * inv_cell - 1e-9))
        sw = 0.0
        sp = 0.0
        y_lo, y_hi, x_lo, x_hi = point_cells(px[i], py[i], x0, y0, inv_cell, reach, ncx, ncy)
        for yy in range(y_lo, y_hi):
            for cc in range(yy * ncx + x_lo, yy * ncx + x_hi):
                for k in range(cell_start[cc], cell_start[cc + 1]):
                    f = sorted_index[k]
                    if f >= n_fluid:
                        break                # a cell lists its fluid first
                    dx = px[i] - x[f]
                    dy = py[i] - y[f]
                    r2 = dx * dx + dy * dy
                    if r2 < r2max:
                        wk = wendland_w(np.sqrt(r2), h)
                        sw += wk
                        sp += p[f] * wk
        out[i] = sp / sw if sw > 0.0 else 0.0   # no water within reach: dry, gauge pressure 0


@njit(cache=True, inline="always")
def _force_on_dummy(a, w, x, y, vx, vy, rho, p, mass, h_aw, c0, alpha):
    """(fx, fy) that fluid particle a exerts on dummy w: minus the pressure and viscous pair force of
    `fluid_rates` on a from w (the same `pair_momentum_coeff`, the pair's coarser h); zero beyond the
    support."""
    dx = x[a] - x[w]
    dy = y[a] - y[w]
    r2 = dx * dx + dy * dy
    if r2 >= 4.0 * h_aw * h_aw or r2 == 0.0:
        return 0.0, 0.0
    inv_h = 1.0 / h_aw
    t = 1.0 - 0.5 * np.sqrt(r2) * inv_h
    coeff = pair_momentum_coeff(p[a] / (rho[a] * rho[a]), p[w] / (rho[w] * rho[w]),
                                (vx[a] - vx[w]) * dx + (vy[a] - vy[w]) * dy, rho[a] + rho[w],
                                1.0 / (r2 + 0.01 * h_aw * h_aw), alpha * h_aw * c0)
    grad_norm = -5.0 * NORM_2D * inv_h * inv_h * inv_h * inv_h     # grad_a W = grad_norm t^3 r_aw
    s = mass[a] * mass[w] * coeff * grad_norm * t * t * t    # on a from w: -m_a m_w coeff grad_a W_aw
    return s * dx, s * dy


@njit(cache=True, parallel=True)
def dummy_fluid_forces(start, stop, n_fluid, x, y, vx, vy, rho, p, mass, h, h_uniform, c0, alpha,
                       reach_of, ncx, ncy, cell_of, cell_start, sorted_index, out):
    """Force the fluid exerts on each dummy particle start .. stop-1 [N/m]: the exact reaction of
    the pressure and viscous pair terms of `fluid_rates`, gathered on the dummy side, so their sum
    is minus the group's part of sum_a m_a dv_a/dt."""
    for w in prange(start, stop):
        fx = 0.0
        fy = 0.0
        c = cell_of[w]
        if c >= 0:
            y_lo, y_hi, x_lo, x_hi = particle_cells(c, reach_of[w], ncx, ncy)
            for yy in range(y_lo, y_hi):
                for cc in range(yy * ncx + x_lo, yy * ncx + x_hi):
                    for k in range(cell_start[cc], cell_start[cc + 1]):
                        a = sorted_index[k]
                        if a >= n_fluid:
                            break            # a cell lists its fluid first: only dummies follow
                        h_aw = h_uniform if h_uniform > 0.0 else max(h[a], h[w])
                        gx, gy = _force_on_dummy(a, w, x, y, vx, vy, rho, p, mass, h_aw, c0, alpha)
                        fx += gx
                        fy += gy
        out[w - start, 0] = fx
        out[w - start, 1] = fy
