"""Wagner operators of a deforming plate (docs/HYDROELASTIC.md sections 3, 5 and 10).

`SymmetricWedge`: the wetted interval |x| < c of a symmetric wedge, odd Chebyshev-U terms (E9-E22).
`OneSidedPanel`: the interval 0 < x < c of a single inclined panel whose lower edge stays at x = 0,
all Chebyshev terms (E31-E38). Both give, at a contact half-width c, the coefficients g_jn (E10 /
E32), the added mass A (E13 / E35), the coupling B (E14 / E35), the Wagner integrals I, J (E19-E20 /
E34) and their c-derivatives (E15), and the outer pressure (E23 / E37), the GW correction (E25) and
the jet-root composite (E27). `Tabulated` interpolates A, B, I, J on a c-grid for the time loop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from .modes import Modes

GEOMETRIES = ("exact", "projected")


@dataclass(frozen=True)
class Operators:
    """Everything the model needs at one contact half-width c (one plate; modal units)."""

    c: float
    G: np.ndarray       # (modes, terms) g_jn
    dG: np.ndarray      # d g_jn / dc
    A: np.ndarray       # (modes, modes)
    dA: np.ndarray
    B: np.ndarray       # (modes,)
    dB: np.ndarray
    I: np.ndarray       # Wagner integrals
    J: np.ndarray       # dI/dc
    dB_heave: float     # d/dc of the rigid heave coupling: rho pi c / 2 (wedge), rho pi c / 4 (panel)


class SymmetricWedge:
    """One plate of a symmetric wedge; x from the keel. `geometry`: 'exact' (chi = psi(x / cos b) / cos b,
    E7) or 'projected' (the beam laid along x, chi = psi(x))."""

    plates = 2                     # the total force counts both plates
    wagner_c_factor = 1.0          # E19: c tan(b) + a.I = (pi/2) V t
    wagner_t_factor = 0.5 * math.pi

    def __init__(self, modes: Modes, deadrise_deg: float, density_kg_per_m3: float = 1000.0,
                 geometry: str = "exact", quadrature_nodes: int = 256, chebyshev_terms: int = 64):
        if geometry not in GEOMETRIES:
            raise ValueError(f"geometry must be one of {GEOMETRIES}, got {geometry!r}")
        self.modes, self.rho, self.geometry = modes, density_kg_per_m3, geometry
        self.beta = math.radians(deadrise_deg)
        self.tan_beta = math.tan(self.beta)
        self._scale = math.cos(self.beta) if geometry == "exact" else 1.0
        self.x_end_m = modes.span_m * self._scale       # chine (wedge) or upper end (panel)
        self._setup(quadrature_nodes, chebyshev_terms)

    # geometry of the plate ------------------------------------------------------------------
    def beam_coordinate(self, arc_length_m: float) -> float:
        """Where the modes are evaluated for a plate point at this arc length from the keel / edge."""
        return arc_length_m if self.geometry == "exact" else arc_length_m * math.cos(self.beta)

    def chi(self, x: np.ndarray) -> np.ndarray:          # E7: vertical rise per unit a_j
        return self.modes.shape(x / self._scale) / self._scale

    def chi_prime(self, x: np.ndarray) -> np.ndarray:
        return self.modes.slope(x / self._scale) / self._scale ** 2

    # quadrature --------------------------------------------------------------------------------
    def _setup(self, nq: int, nc: int) -> None:
        z, w = np.polynomial.legendre.leggauss(nq)
        self.theta = 0.25 * math.pi * (z + 1.0)            # Gauss-Legendre on [0, pi/2]
        self.weight = 0.25 * math.pi * w
        self.n = 2.0 * np.arange(nc) + 1.0                  # odd terms (E9)
        self.S = (4.0 / math.pi) * (self.weight * np.sin(self.theta))[:, None] * np.sin(np.outer(self.theta, self.n))

    def operators(self, c: float) -> Operators:
        th, wq = self.theta, self.weight
        xs = c * np.sin(th)
        I = wq @ self.chi(xs)                                        # E19
        J = (wq * np.sin(th)) @ self.chi_prime(xs)                   # E20
        xg = c * np.cos(th)
        G = self.chi(xg).T @ self.S                                  # E10
        dG = (self.chi_prime(xg) * np.cos(th)[:, None]).T @ self.S   # E15
        GN = G / self.n
        pref = 0.25 * math.pi * self.rho
        A = pref * c * c * GN @ G.T                                  # E13
        dA = pref * (2.0 * c * GN @ G.T + c * c * (dG / self.n @ G.T + GN @ dG.T))   # E15
        B = pref * c * c * G[:, 0]                                   # E14
        dB = self.rho * c * I                                        # E15
        return Operators(c, G, dG, A, dA, B, dB, I, J, 0.5 * math.pi * self.rho * c)

    # pressure -------------------------------------------------------------------------------------
    def _angle(self, x: float, c: float) -> float:
        return math.acos(min(max(x / c, -1.0), 1.0))

    def outer_pressure(self, x: float, c: float, dc: float, u: np.ndarray, du: np.ndarray) -> tuple[float, float]:
        """E23 and the horizontal velocity phi_x (E25) at 0 <= x < c."""
        th = self._angle(x, c)
        s, co = np.sin(self.n * th), np.cos(self.n * th)
        p = -self.rho * (dc * np.sum(u / self.n * s) + c * np.sum(du / self.n * s)
                         + dc * (math.cos(th) / math.sin(th)) * np.sum(u * co))
        return float(p), float(-np.sum(u * co) / math.sin(th))

    def jet_thickness(self, c: float, dc: float, strength: float) -> float:      # E27
        return math.pi * c * strength ** 2 / (8.0 * dc * dc)

    def overlap_pressure(self, x: float, c: float, dc: float, strength: float) -> float:   # E26
        return self.rho * dc * strength * math.sqrt(c / 2.0) / math.sqrt(c - x)

    def pressure(self, x: float, c: float, dc: float, u: np.ndarray, du: np.ndarray) -> dict[str, float]:
        """Outer (E23), GW = outer - rho phi_x^2 / 2 (E25, kept >= 0) and composite (E27) pressure at x."""
        strength = -float(np.sum(u))                       # Lambda (E26)
        inner = 0.0
        if dc > 0.0 and strength > 0.0:
            delta = self.jet_thickness(c, dc, strength)
            r = math.pi * (c - x) / delta                  # tau + 4 sqrt(tau) + ln tau + 1 = r, in sigma = sqrt(tau)
            f = lambda sg: sg * sg + 4.0 * sg + 2.0 * math.log(sg) + 1.0 - r
            lo, hi = 1e-300, 1.0
            while f(hi) < 0.0:
                hi *= 4.0
            if f(lo) < 0.0:
                sg = brentq(f, lo, hi, xtol=1e-15, rtol=1e-13)
                inner = 2.0 * self.rho * dc * dc * sg / (1.0 + sg) ** 2
        if x >= c or c <= 0.0:
            return {"outer": 0.0, "gw": 0.0, "composite": inner}
        p, phi_x = self.outer_pressure(x, c, dc, u, du)
        composite = p + inner - (self.overlap_pressure(x, c, dc, strength) if dc > 0.0 and strength > 0.0 else 0.0)
        return {"outer": p, "gw": max(p - 0.5 * self.rho * phi_x ** 2, 0.0), "composite": composite}


class OneSidedPanel(SymmetricWedge):
    """A single inclined panel, x from its lower edge (x = 0, where the flow separates and p = 0);
    x = b (1 + cos theta), b = c / 2, all Chebyshev terms (E31-E38)."""

    plates = 1
    wagner_c_factor = 0.75 * math.pi   # E33: (3 pi / 4) c tan(b) + a.I = pi V t
    wagner_t_factor = math.pi

    def _setup(self, nq: int, nc: int) -> None:
        z, w = np.polynomial.legendre.leggauss(2 * nq)
        self.theta = 0.5 * math.pi * (z + 1.0)             # Gauss-Legendre on [0, pi]
        self.weight = 0.5 * math.pi * w
        self.n = np.arange(1, 2 * nc + 1, dtype=float)
        self.S = (2.0 / math.pi) * (self.weight * np.sin(self.theta))[:, None] * np.sin(np.outer(self.theta, self.n))

    def operators(self, c: float) -> Operators:
        th, wq = self.theta, self.weight
        b = 0.5 * c
        one_plus = 1.0 + np.cos(th)
        x = b * one_plus
        chi, chi_p = self.chi(x), self.chi_prime(x)
        I = (wq * one_plus) @ chi                                   # E34
        J = (wq * 0.5 * one_plus ** 2) @ chi_p
        G = chi.T @ self.S                                          # E32
        dG = (chi_p * (0.5 * one_plus)[:, None]).T @ self.S
        GN = G / self.n
        pref = 0.5 * math.pi * self.rho
        A = pref * b * b * GN @ G.T                                 # E35
        dA = pref * (b * GN @ G.T + b * b * (dG / self.n @ G.T + GN @ dG.T))
        B = pref * b * b * G[:, 0]
        dB = self.rho * 0.25 * c * I
        return Operators(c, G, dG, A, dA, B, dB, I, J, 0.25 * math.pi * self.rho * c)

    def _angle(self, x: float, c: float) -> float:
        return math.acos(min(max(2.0 * x / c - 1.0, -1.0), 1.0))

    def outer_pressure(self, x: float, c: float, dc: float, u: np.ndarray, du: np.ndarray) -> tuple[float, float]:
        """E37 and phi_x at 0 < x < c."""
        th = self._angle(x, c)
        s, co = np.sin(self.n * th), np.cos(self.n * th)
        sin_t = max(math.sin(th), 1e-300)
        p = -self.rho * (0.5 * dc * np.sum(u / self.n * s) + 0.5 * c * np.sum(du / self.n * s)
                         + dc * (1.0 + math.cos(th)) / (2.0 * sin_t) * np.sum(u * co))
        return float(p), float(-np.sum(u * co) / sin_t)

    def jet_thickness(self, c: float, dc: float, strength: float) -> float:     # E37
        return math.pi * c * strength ** 2 / (16.0 * dc * dc)

    def overlap_pressure(self, x: float, c: float, dc: float, strength: float) -> float:
        return self.rho * dc * strength * math.sqrt(c) / (2.0 * math.sqrt(c - x))


class Tabulated:
    """A, B, I, J of an operator family on a uniform c-grid, as cubic splines evaluated by hand
    (one interval lookup, Horner): the time loop's hot path."""

    def __init__(self, ops: SymmetricWedge, points: int = 801, reach: float = 1.02):
        self.c_max = reach * ops.x_end_m
        self.grid = np.linspace(0.0, self.c_max, points)
        n = ops.modes.count
        ab = np.empty((points, n * n + n))
        ij = np.empty((points, 2 * n))
        for k, c in enumerate(self.grid):
            o = ops.operators(float(c))
            ab[k] = np.concatenate([o.A.ravel(), o.B])
            ij[k] = np.concatenate([o.I, o.J])
        self.n, self.step = n, self.grid[1] - self.grid[0]
        self._ab = CubicSpline(self.grid, ab, axis=0).c       # (4, intervals, values)
        self._ij = CubicSpline(self.grid, ij, axis=0).c

    def _eval(self, coef: np.ndarray, c: float) -> np.ndarray:
        i = min(max(int(c / self.step), 0), self.grid.size - 2)
        t = c - self.grid[i]
        k = coef[:, i]
        return ((k[0] * t + k[1]) * t + k[2]) * t + k[3]

    def added_mass_and_coupling(self, c: float) -> tuple[np.ndarray, np.ndarray]:
        v = self._eval(self._ab, c)
        return v[: self.n * self.n].reshape(self.n, self.n), v[self.n * self.n:]

    def wagner_integrals(self, c: float) -> tuple[np.ndarray, np.ndarray]:
        v = self._eval(self._ij, c)
        return v[: self.n], v[self.n:]
