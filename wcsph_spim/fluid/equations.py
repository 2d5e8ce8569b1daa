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

The pair force is one inlined helper (`pair_momentum_coeff`); the force on each dummy particle (an
elastic solid's nodal load, coupling.py) is summed on the dummy's side of the same pairs, in the
same pass.
"""

import numpy as np
from numba import njit, prange

from .kernel import NORM_2D, wendland_norms, wendland_pair, wendland_w
from .neighbours import BASE, CY_LO, NWX, NWY, lattice_cell, level_reach, level_window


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
def dummy_pressure(n_fluid, x, y, rho, p, h, c0, rho0, gx, gy, dummy_ax, dummy_ay,
                   col_of, row_of, levels_i, levels_f, cell_start, sorted_index):
    """Adami, Hu & Adams (2012) eq. 27: p_w = [sum_f p_f W + (g - a_w) . sum_f rho_f r_wf W] / sum_f W,
    and rho_w = rho0 + p_w / c0^2 from the inverse equation of state; W with the pair's coarser h."""
    n = x.size
    for w in prange(n_fluid, n):
        sw = 0.0
        sp = 0.0
        srx = 0.0
        sry = 0.0
        if col_of[w] >= 0:
            for m in range(levels_i.shape[0]):
                reach = level_reach(h[w], m, levels_f)
                y_lo, y_hi, x_lo, x_hi, base, nwx = level_window(col_of[w], row_of[w], m, reach, levels_i)
                for yy in range(y_lo, y_hi):
                    for cc in range(base + yy * nwx + x_lo, base + yy * nwx + x_hi):
                        for k in range(cell_start[cc], cell_start[cc + 1]):
                            f = sorted_index[k]
                            if f >= n_fluid:
                                break            # a cell lists its fluid first: only dummies follow
                            dx = x[w] - x[f]
                            dy = y[w] - y[f]
                            r2 = dx * dx + dy * dy
                            h_wf = max(h[w], h[f])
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
def fluid_rates(n_fluid, x, y, vx, vy, rho, p, mass, group, h, c0, rho0, alpha, delta,
                hydrostatic_correction, gx, gy, lists, rates, scratch, n_threads, select):
    """Rates of the fluid particles, each pair visited once. Bundles: `lists` the cell lists and the
    row strips (`CellGrid.pair_lists`); `rates` what it writes, (ax, ay, drho, group_accel,
    kernel_sum, dummy_force); `scratch` (pack, acc), (n x 9) and (n x 4) in cell order: the
    neighbours' data, and the sums (ax, ay, drho, kernel sum); `select` (level_bin, active_bin,
    weight), below. `n_threads` (numba.get_num_threads()) only deals the strips out, it changes no
    result.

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
    dummy_force[w - n_fluid] = the force the fluid exerts on dummy w [N/m]: the exact reaction of
    its pair terms, summed on the dummy's side of the same pairs (an elastic solid's nodal loads).

    Smoothing lengths: h_min 2^l at level l (neighbours.py), a pair taking h_ab = max(h_a, h_b) in
    W, grad W, the viscosity and the diffusion, so that every pair term stays symmetric and momentum
    exact across resolutions (docs/NUMERICS-notes.md item 28). The pairs of a particle with one level
    have one h: their constants are hoisted out of the pair loop.

    Every term of a pair is the same arithmetic seen from both ends (grad_b W_ba = -grad_a W_ab, the
    pressure coefficient symmetric, the diffusion antisymmetric), so each pair is visited from one
    end and adds its share to both: a pair of one level from the particle earlier in cell order
    (the rest of its own cell row, then the rows above: half the pairs of a gather, 1.85 x faster on
    one thread), a pair across levels from the particle on the lower finest-lattice row (on one row,
    the finer). Rows are dealt out in strips as tall as the coarsest level's reach: a strip writes
    its own rows and the strip above, so the even strips run in parallel, then the odd ones. Each
    sum is added in the same order whatever the number of threads (docs/NUMERICS-notes.md item 6;
    tests/fluid/test_equations_brute_force.py checks against all pairs).

    Time steps by level (level_stepping.py): `level_bin[l]` is the time bin of level l (its step
    2^bin times the finest), and only the pairs whose finer-stepped end is in bin `active_bin` are
    visited, by the same one-end rule. `weight` 0: every bin 0, the rates written as above; `weight`
    > 0 (the event's step [s]): the pair sums, times `weight`, are added to ax, ay, drho, kernel_sum
    and dummy_force, without gravity and the kernel sum's self term (the stepper adds them once a
    particle's step), and group_accel holds this call's pairs alone.
    """
    col_of, row_of, levels_i, levels_f, cell_start, sorted_index, first_row, strip_rows, n_strips = lists
    ax, ay, drho, group_accel, kernel_sum, dummy_force = rates
    pack, acc = scratch
    level_bin, active_bin, weight = select
    n_groups = group_accel.shape[1]
    n_levels = levels_i.shape[0]
    hydrostatic = rho0 / (c0 * c0) if hydrostatic_correction else 0.0
    # once per call, in cell order: what the pair loop reads of a particle
    # (x, y, vx, vy, rho, m, m/rho, p/rho^2, h), so that the neighbours of a cell range stream from memory
    top = levels_i[n_levels - 1]
    n_listed = cell_start[top[BASE] + top[NWX] * top[NWY]]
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
        acc[k, 3] = NORM_2D / (h[b] * h[b]) * pack[k, 6] if weight == 0.0 else 0.0   # the kernel sum's self term
    for a in prange(n_fluid if weight == 0.0 else 0):          # an event's: only its listed particles
        for g in range(n_groups):
            group_accel[a, g, 0] = 0.0
            group_accel[a, g, 1] = 0.0
    for k in prange(n_listed if weight > 0.0 else 0):
        b = sorted_index[k]
        if b < n_fluid:
            for g in range(n_groups):
                group_accel[b, g, 0] = 0.0
                group_accel[b, g, 1] = 0.0
    cross_reach = np.empty((n_levels, n_levels), np.int64)     # cells of level m that a level-l particle visits
    for lv in range(n_levels):
        for m in range(n_levels):
            cross_reach[lv, m] = level_reach(levels_f[lv, 1], m, levels_f)
    for parity in range(2):
        count = (n_strips + 1 - parity) // 2
        per_thread = (count + n_threads - 1) // n_threads
        for i in prange(n_threads * per_thread):
            s = (i % per_thread) * n_threads + i // per_thread  # thread t (its block of i) takes strips t, t + n, ...
            if s >= count:
                continue
            r0 = first_row + (2 * s + parity) * strip_rows        # finest rows of the strip
            for lv in range(n_levels):
                if level_bin[lv] < active_bin:
                    continue                        # every pair of this level has a finer-stepped end
                own_level = level_bin[lv] == active_bin
                base, nwx, nwy = levels_i[lv, BASE], levels_i[lv, NWX], levels_i[lv, NWY]
                reach = cross_reach[lv, lv]
                for cy in range(max((r0 >> lv) - levels_i[lv, CY_LO], 0),
                                min(((r0 + strip_rows) >> lv) - levels_i[lv, CY_LO], nwy)):
                    for cx in range(nwx):
                        c = base + cy * nwx + cx
                        for ka in range(cell_start[c], cell_start[c + 1]):
                            if own_level:
                                _pair_rates_window(ka, ka + 1, cy, min(cy + reach + 1, nwy), max(cx - reach, 0),
                                                   min(cx + reach + 1, nwx), base, nwx, -1, pack[ka, 8], n_fluid,
                                                   cell_start, sorted_index, group, row_of, pack, acc, group_accel,
                                                   c0, alpha, delta, hydrostatic, gx, gy)
                            a = sorted_index[ka]
                            for m in range(n_levels):
                                if m == lv or min(level_bin[lv], level_bin[m]) != active_bin:
                                    continue
                                # across levels: the pairs with particles on this row or above
                                y_lo, y_hi, x_lo, x_hi, m_base, m_nwx = level_window(col_of[a], row_of[a], m,
                                                                                       cross_reach[lv, m], levels_i)
                                y_first = max((row_of[a] >> m) - levels_i[m, CY_LO], 0)
                                if y_first >= y_hi:
                                    continue                       # no water of level m at or above a
                                _pair_rates_window(ka, -1, y_first, y_hi, x_lo, x_hi, m_base, m_nwx,
                                                   1 if m > lv else 0, max(pack[ka, 8], levels_f[m, 1]), n_fluid,
                                                   cell_start, sorted_index, group, row_of, pack, acc,
                                                   group_accel, c0, alpha, delta, hydrostatic, gx, gy)
    for k in prange(n_listed):
        a = sorted_index[k]
        if weight > 0.0:                   # an event of the steps by level: the weighted sums added
            if a < n_fluid:
                ax[a] += weight * acc[k, 0]
                ay[a] += weight * acc[k, 1]
                drho[a] += weight * acc[k, 2]
                kernel_sum[a] += weight * acc[k, 3]
            elif dummy_force.shape[0] > 0:
                dummy_force[a - n_fluid, 0] += weight * mass[a] * acc[k, 0]
                dummy_force[a - n_fluid, 1] += weight * mass[a] * acc[k, 1]
        elif a < n_fluid:
            ax[a] = acc[k, 0] + gx
            ay[a] = acc[k, 1] + gy
            drho[a] = acc[k, 2]
            kernel_sum[a] = acc[k, 3]
        elif dummy_force.shape[0] > 0:
            dummy_force[a - n_fluid, 0] = mass[a] * acc[k, 0]
            dummy_force[a - n_fluid, 1] = mass[a] * acc[k, 1]


@njit(cache=True, inline="always", error_model="numpy", fastmath={"nsz", "arcp", "contract", "afn", "reassoc"})
def _pair_rates_window(ka, k_first, cy, y_hi, x_lo, x_hi, base, nwx, row_tie, hh, n_fluid, cell_start,
                       sorted_index, group, row_of, pack, acc, group_accel, c0, alpha, delta, hydrostatic, gx, gy):
    """The pairs of the particle at cell-order position ka with the particles of one level's window,
    rows cy .. y_hi-1 and columns x_lo .. x_hi-1 (fluid_rates), adding each pair's share to both.

    Of its own level (`row_tie` < 0): row cy from cell-order position `k_first` (those after ka).
    Of another level (`row_tie` 0 or 1): the particles on a higher finest row than a's, and on a's
    own row if `row_tie` is 1 (the other level is coarser). `hh`: every pair's h_ab = max(h_a, h_b),
    one value for the window (a level's particles all have its h), so the constants are hoisted."""
    a = sorted_index[ka]
    a_fluid = a < n_fluid
    row_a = row_of[a]
    x_a, y_a, vx_a, vy_a = pack[ka, 0], pack[ka, 1], pack[ka, 2], pack[ka, 3]
    rho_a, m_a, vol_a, p_rho2_a = pack[ka, 4], pack[ka, 5], pack[ka, 6], pack[ka, 7]
    same_level = row_tie < 0
    r2max = 4.0 * hh * hh                          # one h for the window: the pair constants, hoisted
    eps = 0.01 * hh * hh
    inv_h = 1.0 / hh
    w_norm, grad_norm = wendland_norms(hh)         # W = w_norm t^4 (2q + 1), grad_a W = grad_norm t^3 r_ab
    viscosity = alpha * hh * c0
    diffusion = delta * hh * c0
    acc_x = 0.0
    acc_y = 0.0
    d_rho = 0.0
    k_sum = 0.0
    for yy in range(cy, y_hi):
        k_lo = k_first if (same_level and yy == cy) else cell_start[base + yy * nwx + x_lo]
        for kb in range(k_lo, cell_start[base + yy * nwx + x_hi]):
            b = sorted_index[kb]
            b_fluid = b < n_fluid
            if not (a_fluid or b_fluid):
                continue                                   # two dummies: nothing to compute
            if not same_level:
                row_b = row_of[b]
                if row_b < row_a or (row_b == row_a and row_tie == 0):
                    continue                               # visited from b's end
            dx = x_a - pack[kb, 0]
            dy = y_a - pack[kb, 1]
            r2 = dx * dx + dy * dy
            if r2 >= r2max or r2 == 0.0:
                continue
            w_ab, f = wendland_pair(np.sqrt(r2) * inv_h, w_norm, grad_norm)   # Wendland C2; r < 2h here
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
            acc_x -= m_b * cgx                             # a dummy's too: the reaction it feels
            acc_y -= m_b * cgy
            if a_fluid:
                k_sum += vol_b * w_ab
                d_rho += m_b * div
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
            acc[kb, 0] += m_a * cgx
            acc[kb, 1] += m_a * cgy
            if b_fluid:
                acc[kb, 2] += m_a * div
                acc[kb, 3] += vol_a * w_ab
                if not a_fluid:
                    g = group[a]
                    group_accel[b, g, 0] += m_a * cgx
                    group_accel[b, g, 1] += m_a * cgy
    acc[ka, 0] += acc_x
    acc[ka, 1] += acc_y
    if a_fluid:
        acc[ka, 2] += d_rho
        acc[ka, 3] += k_sum


@njit(cache=True, parallel=True)
def shepard_fluid_pressure(px, py, probe_h, n_fluid, x, y, p, x0, y0, inv_cell, levels_i, levels_f, cell_start,
                           sorted_index, out):
    """Probe pressure: sum_f p_f W / sum_f W over the fluid around each point (NUMERICS.md 4), W with
    the probe's own smoothing length `probe_h` (that of the water where it sits); 0 (dry: gauge
    pressure) where no fluid particle is within the kernel support."""
    for i in prange(px.size):
        h = probe_h[i]
        r2max = 4.0 * h * h
        sw = 0.0
        sp = 0.0
        col, row = lattice_cell(px[i], py[i], x0, y0, inv_cell)
        for m in range(levels_i.shape[0]):
            reach = int(np.ceil(2.0 * h / levels_f[m, 0] - 1e-9))
            y_lo, y_hi, x_lo, x_hi, base, nwx = level_window(col, row, m, reach, levels_i)
            for yy in range(y_lo, y_hi):
                for cc in range(base + yy * nwx + x_lo, base + yy * nwx + x_hi):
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
