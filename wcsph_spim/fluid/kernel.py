"""Wendland C2 kernel in 2D (Wendland 1995; Dehnen & Aly 2012), NUMERICS.md section 1: the one place
its value and gradient are written.

W(q) = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h <= 2;  grad_a W_ab = -5 7/(4 pi h^4) (1 - q/2)^3 r_ab.
"""

import math

from numba import njit

NORM_2D = 7.0 / (4.0 * math.pi)


@njit(cache=True, inline="always")
def wendland_norms(h):
    """(w_norm, grad_norm) for smoothing length h: W = w_norm t^4 (2q + 1), grad_a W = grad_norm t^3 r_ab,
    t = 1 - q/2; a caller hoists them out of its pair loop."""
    return NORM_2D / (h * h), -5.0 * NORM_2D / (h * h * h * h)


@njit(cache=True, inline="always")
def wendland_pair(q, w_norm, grad_norm):
    """(W_ab, F_ab) at q = r/h < 2 with grad_a W_ab = F_ab r_ab (r_ab = r_a - r_b), the norms of
    `wendland_norms`."""
    t = 1.0 - 0.5 * q
    t3 = t * t * t
    return w_norm * t3 * t * (2.0 * q + 1.0), grad_norm * t3


@njit(cache=True, inline="always")
def wendland_w(r, h):
    """W(r, h), zero beyond 2h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    # the same W as wendland_pair's, multiplied in the order the point kernels have always used (the
    # shipped cases' probes stay bit for bit); the pair loops reuse t^3 for the gradient
    return NORM_2D / (h * h) * t * t * t * t * (2.0 * q + 1.0)
