"""The numba gathers against a brute-force numpy version of the same equations: every pair of random
particles, no cell list (NUMERICS-notes, 'Where each equation lives'). Agreement to round-off shows
the cell list misses no neighbour and each kernel codes the equation its docstring states."""

import numba
import numpy as np
import pytest

from wcsph_spim.fluid import equations as eq
from wcsph_spim.fluid.kernel import NORM_2D
from wcsph_spim.fluid.neighbours import CellGrid

H, C0, RHO0, ALPHA, DELTA = 0.02, 40.0, 1000.0, 0.1, 0.1
GX, GY = 0.3, -9.81


@pytest.fixture(scope="module", params=["uniform_h", "graded_h"])
def particles(request):
    """400 fluid particles and 150 dummies in two groups, scattered in a 0.3 m box (~30 neighbours);
    every particle with h = H, or each with one of H, 2H, 4H (three levels; a pair takes the coarser)."""
    rng = np.random.default_rng(7)
    nf, nd = 400, 150
    n = nf + nd
    x, y = rng.uniform(0.0, 0.3, n), rng.uniform(0.0, 0.3, n)
    vx, vy = rng.normal(0.0, 1.0, n), rng.normal(0.0, 1.0, n)
    rho = RHO0 * (1.0 + rng.uniform(-0.01, 0.01, n))
    p = C0 ** 2 * (rho - RHO0)
    mass = rho * (0.3 ** 2 / n) * rng.uniform(0.8, 1.2, n)
    group = np.concatenate([np.full(nf, -1), rng.integers(0, 2, nd)]).astype(np.int32)
    h = np.full(n, H) if request.param == "uniform_h" else H * 2.0 ** rng.integers(0, 3, n)
    grid = CellGrid.for_particles(-0.01, 0.31, -0.01, 0.31, h, cells_per_support=2)   # the solver's cells
    grid.build(x, y, h)
    return dict(nf=nf, x=x, y=y, vx=vx, vy=vy, rho=rho, p=p, mass=mass, group=group, grid=grid, h=h,
                dummy_ax=rng.normal(0.0, 5.0, nd), dummy_ay=rng.normal(0.0, 5.0, nd))


def pairs(s):
    """All pair geometry: dx[a, b] = x_a - x_b, r, the pair's h_ab = max(h_a, h_b), mask of
    0 < r < 2 h_ab, t = 1 - q/2."""
    dx = s["x"][:, None] - s["x"][None, :]
    dy = s["y"][:, None] - s["y"][None, :]
    r = np.hypot(dx, dy)
    hab = np.maximum(s["h"][:, None], s["h"][None, :])
    near = (r < 2.0 * hab) & (r > 0.0)
    t = np.where(near, 1.0 - 0.5 * r / hab, 0.0)
    w = NORM_2D / hab ** 2 * t ** 4 * (2.0 * r / hab + 1.0)
    grad = -5.0 * NORM_2D / hab ** 4 * t ** 3          # grad_a W_ab = grad * (dx, dy)
    return dx, dy, r, near, w, grad, hab


def brute_dummy_pressure(s):
    """Adami et al. (2012) eq. 27 over every fluid particle."""
    nf = s["nf"]
    dx, dy, r, near, w, _, _ = pairs(s)
    wf = np.where(near, w, 0.0)[nf:, :nf]             # dummy rows, fluid columns
    sw = wf.sum(axis=1)
    sp = wf @ s["p"][:nf]
    srx = (wf * dx[nf:, :nf]) @ s["rho"][:nf]
    sry = (wf * dy[nf:, :nf]) @ s["rho"][:nf]
    pw = np.where(sw > 0, (sp + (GX - s["dummy_ax"]) * srx + (GY - s["dummy_ay"]) * sry) / np.where(sw > 0, sw, 1), 0)
    return pw, RHO0 + pw / C0 ** 2


def brute_rates(s, p):
    nf, n = s["nf"], s["x"].size
    dx, dy, r, near, w, grad, hab = pairs(s)
    m, rho, vol = s["mass"], s["rho"], s["mass"] / s["rho"]
    dvx = s["vx"][:, None] - s["vx"][None, :]
    dvy = s["vy"][:, None] - s["vy"][None, :]
    gwx, gwy = grad * dx, grad * dy
    eps = 0.01 * hab * hab
    vdotr = dvx * dx + dvy * dy
    coeff = p[:, None] / rho[:, None] ** 2 + p[None, :] / rho[None, :] ** 2
    rho_bar = 0.5 * (rho[:, None] + rho[None, :])
    coeff = coeff + np.where(vdotr < 0, -ALPHA * hab * C0 * vdotr / (rho_bar * (r ** 2 + eps)), 0.0)
    fx = np.where(near, -m[None, :] * coeff * gwx, 0.0)
    fy = np.where(near, -m[None, :] * coeff * gwy, 0.0)
    ax, ay = fx.sum(axis=1)[:nf] + GX, fy.sum(axis=1)[:nf] + GY
    drho = np.where(near, m[None, :] * (dvx * gwx + dvy * gwy), 0.0).sum(axis=1)
    fluid_b = np.arange(n)[None, :] < nf
    diff = rho[:, None] - rho[None, :] - RHO0 / C0 ** 2 * (GX * dx + GY * dy)
    psi_dot_grad = 2.0 * diff * (gwx * dx + gwy * dy) / (r ** 2 + eps)
    drho += (DELTA * hab * C0 * np.where(near & fluid_b, psi_dot_grad * vol[None, :], 0.0)).sum(axis=1)
    kernel_sum = vol * NORM_2D / s["h"] ** 2 + np.where(near, w * vol[None, :], 0.0).sum(axis=1)
    group_accel = np.zeros((nf, 2, 2))
    for g in range(2):
        in_g = (np.arange(n) >= nf) & (s["group"] == g)
        group_accel[:, g, 0] = fx[:nf][:, in_g].sum(axis=1)
        group_accel[:, g, 1] = fy[:nf][:, in_g].sum(axis=1)
    return ax, ay, drho[:nf], kernel_sum[:nf], group_accel, fx, fy


def kernel_rates(s, p, n_threads=None):
    nf = s["nf"]
    n_threads = numba.get_num_threads() if n_threads is None else n_threads
    ax, ay, drho, ks = (np.zeros(nf) for _ in range(4))
    group_accel = np.zeros((nf, 2, 2))
    dummy_force = np.zeros((s["x"].size - nf, 2))
    eq.fluid_rates(nf, s["x"], s["y"], s["vx"], s["vy"], s["rho"], p, s["mass"], s["group"], s["h"],
                   C0, RHO0, ALPHA, DELTA, True, GX, GY, s["grid"].pair_lists(),
                   (ax, ay, drho, group_accel, ks, dummy_force), (np.empty((s["x"].size, 9)), np.empty((s["x"].size, 4))),
                   n_threads, (np.zeros(s["grid"].n_levels, np.int64), 0, 0.0))
    return ax, ay, drho, ks, group_accel, dummy_force


def close(a, b):
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-10 * np.abs(b).max())


def test_dummy_pressure_equals_the_all_pairs_adami_sum(particles):
    s = particles
    p, rho = s["p"].copy(), s["rho"].copy()
    eq.dummy_pressure(s["nf"], s["x"], s["y"], rho, p, s["h"], C0, RHO0, GX, GY, s["dummy_ax"],
                      s["dummy_ay"], *s["grid"].args())
    pw, rhow = brute_dummy_pressure(s)
    assert np.count_nonzero(pw) > 100
    close(p[s["nf"]:], pw)
    close(rho[s["nf"]:], rhow)
    np.testing.assert_array_equal(p[: s["nf"]], s["p"][: s["nf"]])     # fluid untouched


def test_fluid_rates_equal_the_all_pairs_sums(particles):
    s = particles
    got = kernel_rates(s, s["p"])[:5]
    want = brute_rates(s, s["p"])[:5]
    for name, a, b in zip(("ax", "ay", "drho", "kernel_sum", "group_accel"), got, want):
        close(a, b)
    assert np.abs(want[4]).max() > 0.0 and np.abs(want[2]).max() > 0.0


def test_fluid_rates_are_bitwise_the_same_on_any_number_of_threads(particles):
    """Each pair adds to both its particles, strip by strip: the order of every sum is fixed."""
    s = particles
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = kernel_rates(s, s["p"], n_threads=1)
    finally:
        numba.set_num_threads(threads)
    for dealt_to in (threads, 3, 7):
        for a, b in zip(one, kernel_rates(s, s["p"], n_threads=dealt_to)):
            np.testing.assert_array_equal(a, b)


def test_node_forces_are_the_exact_reaction_of_the_fluid_rates(particles):
    """The force on each dummy (a solid's nodal load), summed on its side of the pair pass, is minus
    what it does to the fluid, pair by pair."""
    s = particles
    nf = s["nf"]
    out = kernel_rates(s, s["p"])[5]
    _, _, _, _, _, fx, fy = brute_rates(s, s["p"])
    m = s["mass"]
    want_x = -(m[:nf, None] * fx[:nf, nf:]).sum(axis=0)      # reaction on each dummy from every fluid particle
    want_y = -(m[:nf, None] * fy[:nf, nf:]).sum(axis=0)
    close(out[:, 0], want_x)
    close(out[:, 1], want_y)
    group_accel = kernel_rates(s, s["p"])[4]
    for g in range(2):
        in_g = s["group"][nf:] == g
        total = -np.einsum("a,ak->k", m[:nf], group_accel[:, g, :])
        np.testing.assert_allclose(out[in_g].sum(axis=0), total, rtol=1e-10, atol=1e-12 * np.abs(total).max())


def test_shepard_probe_equals_the_all_particles_average(particles):
    s = particles
    nf = s["nf"]
    rng = np.random.default_rng(3)
    px, py = rng.uniform(-0.02, 0.32, 50), rng.uniform(-0.02, 0.32, 50)
    out = np.zeros(50)
    probe_h = H * rng.uniform(1.0, 2.0, 50)          # each point its own kernel
    eq.shepard_fluid_pressure(px, py, probe_h, nf, s["x"], s["y"], s["p"], *s["grid"].point_args(), out)
    r = np.hypot(px[:, None] - s["x"][None, :nf], py[:, None] - s["y"][None, :nf])
    hp = probe_h[:, None]
    t = np.where(r < 2 * hp, 1 - 0.5 * r / hp, 0.0)
    w = t ** 4 * (2 * r / hp + 1)
    sw = w.sum(axis=1)
    want = np.where(sw > 0, (w @ s["p"][:nf]) / np.where(sw > 0, sw, 1), 0.0)
    close(out, want)


def test_fluid_pairs_conserve_momentum_with_any_mix_of_smoothing_lengths(particles):
    """A pair's force takes one h (the coarser) from both ends, so fluid-fluid forces cancel pairwise:
    sum_a m_a (a_a - g - what the dummies do) = 0 to round-off, graded h or not (issue 17's
    'symmetric pair interaction, so momentum stays exact')."""
    s = particles
    nf = s["nf"]
    ax, ay, _, _, group_accel, _ = kernel_rates(s, s["p"])
    m = s["mass"][:nf]
    fluid_x = ax - GX - group_accel[:, :, 0].sum(axis=1)
    fluid_y = ay - GY - group_accel[:, :, 1].sum(axis=1)
    scale = np.abs(m * fluid_x).sum() + np.abs(m * fluid_y).sum()
    assert scale > 0.0
    assert abs((m * fluid_x).sum()) < 1e-12 * scale and abs((m * fluid_y).sum()) < 1e-12 * scale
