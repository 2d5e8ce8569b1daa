import numpy as np
import pytest

from wcsph_spim.fluid.kernel import wendland_norms, wendland_pair, wendland_w


@pytest.mark.parametrize("h", [0.013, 1.0, 2.7])
def test_wendland_integrates_to_one_over_the_plane(h):
    # radial quadrature: int_0^2h W(r) 2 pi r dr
    r = np.linspace(0.0, 2.0 * h, 20001)
    w = np.array([wendland_w(ri, h) for ri in r])
    integral = np.trapezoid(w * 2.0 * np.pi * r, r)
    assert integral == pytest.approx(1.0, rel=1e-7)


def test_wendland_lattice_sum_is_within_one_and_a_half_percent_of_one():
    # the discrete sum on a square lattice at h = 1.3 dx is 1.0105: what the free-surface threshold sees
    h, dx = 1.3, 1.0
    g = np.arange(-5, 6) * dx
    x, y = np.meshgrid(g, g)
    total = sum(wendland_w(np.hypot(a, b), h) for a, b in zip(x.ravel(), y.ravel())) * dx * dx
    assert total == pytest.approx(1.0105, abs=5e-4)


def test_wendland_pair_gives_the_kernel_and_a_gradient_matching_finite_differences():
    """The pair loops' form: (W, F) with grad_a W_ab = F r_ab, so dW/dr = F r."""
    h = 0.5
    eps = 1e-6
    w_norm, grad_norm = wendland_norms(h)
    for r in np.linspace(0.01, 2.0 * h - 0.01, 37):
        w, f = wendland_pair(r / h, w_norm, grad_norm)
        assert w == pytest.approx(wendland_w(r, h), rel=1e-14)
        fd = (wendland_w(r + eps, h) - wendland_w(r - eps, h)) / (2 * eps)
        assert f * r == pytest.approx(fd, rel=1e-6, abs=1e-9)


def test_wendland_has_compact_support():
    w_norm, grad_norm = wendland_norms(1.0)
    assert wendland_w(2.0, 1.0) == 0.0 and wendland_w(2.5, 1.0) == 0.0
    assert wendland_pair(2.0, w_norm, grad_norm) == (0.0, 0.0)
