"""The pressure forms of a hydroelastic solution on many points, and their generalized forces.

The published model drives its modes with the outer pressure (HYDROELASTIC.md E23); its GW form
(E25) is lower near the contact point. `gw_load_correction` gives `solve(..., load_correction=)`
the generalized force of the difference, so that the modes are driven by the GW pressure instead
(a study: the contact point still follows the Wagner condition, and a'' inside the pressure is the
linear E18 at the stage's state).
"""

from __future__ import annotations

import math

import numpy as np


def outer_pressure(ops, x: np.ndarray, c: float, dc: float, u: np.ndarray, du: np.ndarray) -> np.ndarray:
    """E23 at many x (0 <= x < c), as SymmetricWedge.outer_pressure at one."""
    th = np.arccos(np.clip(x / c, -1.0, 1.0))[:, None]
    s, co = np.sin(ops.n * th), np.cos(ops.n * th)
    return -ops.rho * (dc * (s @ (u / ops.n)) + c * (s @ (du / ops.n)) + dc * (co @ u) / np.tan(th[:, 0]))


class WettedQuadrature:
    """Gauss points x = c cos(theta), theta in (0, pi/2), over the wetted interval: the substitution
    takes the outer pressure's 1/sqrt(c - x) out of the integrand."""

    def __init__(self, ops, speed_m_per_s: float, points: int = 96):
        self.ops, self.V = ops, speed_m_per_s
        z, w = np.polynomial.legendre.leggauss(points)
        self.theta, self.weight = 0.25 * math.pi * (z + 1.0), 0.25 * math.pi * w
        self._K = ops.modes.omega_rad_per_s ** 2
        self._eye = np.eye(ops.modes.count)

    def state(self, c: float, a: np.ndarray, adot: np.ndarray):
        """(x, outer pressure, phi_x, dx weights, a'') at the points, for the state (c, a, a')."""
        ops, V, K = self.ops, self.V, self._K
        o = ops.operators(c)
        cdot = (ops.wagner_t_factor * V - adot @ o.I) / (ops.wagner_c_factor * ops.tan_beta + a @ o.J)   # E21
        addot = np.linalg.solve(self._eye + o.A, V * cdot * o.dB - cdot * o.dA @ adot - K * a)           # E18
        u = o.G.T @ adot
        u[0] -= V                                                                                          # E10
        du = o.G.T @ addot + cdot * (o.dG.T @ adot)                                                        # E23
        x = c * np.cos(self.theta)
        p = outer_pressure(ops, x, c, cdot, u, du)
        phi_x = -(np.cos(np.outer(self.theta, ops.n)) @ u) / np.sin(self.theta)                           # E25
        return x, p, phi_x, self.weight * c * np.sin(self.theta), addot

    def outer_force(self, c: float, a: np.ndarray, adot: np.ndarray) -> np.ndarray:
        """Generalized force of the outer pressure, int_0^c p chi_j dx."""
        x, p, _, dx, _ = self.state(c, a, adot)
        return (dx * p) @ self.ops.chi(x)


def gw_load_correction(ops, speed_m_per_s: float, points: int = 96):
    """Q_j(t, c, a, a') = int_0^c (p_outer - p_gw) chi_j dx, p_gw = max(p_outer - rho phi_x^2 / 2, 0)."""
    quad = WettedQuadrature(ops, speed_m_per_s, points)

    def correction(t: float, c: float, a: np.ndarray, adot: np.ndarray) -> np.ndarray:
        x, p, phi_x, dx, _ = quad.state(c, a, adot)
        gw = np.maximum(p - 0.5 * ops.rho * phi_x ** 2, 0.0)
        return (dx * (p - gw)) @ ops.chi(x)

    return correction
