"""Wendland C2 kernel in 2D (Wendland 1995; Dehnen & Aly 2012), NUMERICS.md section 1.

W(q) = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h <= 2;  dW/dr = 7/(4 pi h^3) (-5q) (1 - q/2)^3.
"""

import math

from numba import njit

NORM_2D = 7.0 / (4.0 * math.pi)


@njit(cache=True, inline="always")
def wendland_w(r, h):
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return NORM_2D / (h * h) * t * t * t * t * (2.0 * q + 1.0)


@njit(cache=True, inline="always")
def wendland_dwdr(r, h):
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return NORM_2D / (h * h * h) * (-5.0 * q) * t * t * t
