"""Body outlines: the dummy shell the water sees."""

import math

import numpy as np
import pytest

from wcsph_spim.bodies.geometry import body_fitted_shell
from wcsph_spim.fluid.kernel import NORM_2D


def wall_kernel_sum(x, y, dx, px, py):
    """sum over the shell of dx^2 W(p - x_w), h = 1.3 dx."""
    h = 1.3 * dx
    t = np.clip(1.0 - 0.5 * np.hypot(x - px, y - py) / h, 0.0, None)
    return float((dx * dx * NORM_2D / h ** 2 * t ** 4 * (5.0 - 4.0 * t)).sum())


@pytest.mark.parametrize("deadrise_deg", [10.0, 30.0, 45.0])
def test_wall_seen_below_a_wedge_keel_does_not_depend_on_the_spacing(deadrise_deg):
    """Half a spacing below the keel the water sees the same wall at every dx (within 10 %): the
    keel's corner dummies do not come and go with the rounding of the along-face spacing (at 45 deg
    the sum was 0.006 at dx = 0.005 and 0.085 at 0.0025 before the shell kept points within 5 % of
    half a spacing from the other face)."""
    beta = math.radians(deadrise_deg)
    half = 0.25
    rise = half * math.tan(beta)
    verts = np.array([[0.0, 0.0], [half, rise], [half, rise + 0.15], [-half, rise + 0.15], [-half, rise]])
    sums = []
    for dx in (0.02, 0.01, 0.005, 0.0025):
        x, y = body_fitted_shell(verts, dx, 4)
        sums.append(wall_kernel_sum(x, y, dx, 0.0, -0.5 * dx))
    assert max(sums) / min(sums) < 1.10, sums
