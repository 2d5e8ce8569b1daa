"""Dry modes of a plate strip (docs/HYDROELASTIC.md sections 2 and 6.1).

A strip of span L, thickness h, density rho_s and bending stiffness D per unit depth:
- analytic clamped-clamped Euler-Bernoulli modes (E6), evaluated without the cosh - sigma sinh
  cancellation of the high modes;
- finite elements for any end conditions ('C' clamped, 'S' simply supported, 'F' free per end):
  Hermite cubic Euler-Bernoulli elements, or linear Timoshenko elements (E3) with one-point shear
  integration; mass-normalised by the generalized symmetric eigensolver (E5).
Every family ends as a `Modes` object: shapes psi_j(s) and slopes psi_j'(s) from one vector-valued
cubic spline on a fine table, and the dry circular frequencies omega_j.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.linalg import eigh
from scipy.optimize import brentq

END_CONDITIONS = ("C", "S", "F")


@dataclass(frozen=True)
class Strip:
    """A plate strip per unit depth. `stiffness`: 'plane_strain' D = E h^3 / (12 (1 - nu^2)) or
    'beam' D = E h^3 / 12 (E4)."""

    span_m: float
    thickness_m: float
    density_kg_per_m3: float
    youngs_modulus_Pa: float
    poisson_ratio: float
    stiffness: str = "plane_strain"

    def __post_init__(self):
        if self.stiffness not in ("plane_strain", "beam"):
            raise ValueError(f"stiffness must be 'plane_strain' or 'beam', got {self.stiffness!r}")

    @property
    def mass_per_area_kg_per_m2(self) -> float:
        return self.density_kg_per_m3 * self.thickness_m

    @property
    def bending_stiffness_N_m(self) -> float:   # E4
        d = self.youngs_modulus_Pa * self.thickness_m ** 3 / 12.0
        return d / (1.0 - self.poisson_ratio ** 2) if self.stiffness == "plane_strain" else d

    @property
    def shear_stiffness_N_per_m(self) -> float:   # E3: kappa G h, kappa = 5/6
        return 5.0 / 6.0 * self.youngs_modulus_Pa / (2.0 * (1.0 + self.poisson_ratio)) * self.thickness_m

    @property
    def rotary_inertia_kg(self) -> float:   # E3: rho_s h^3 / 12
        return self.density_kg_per_m3 * self.thickness_m ** 3 / 12.0


@dataclass(frozen=True)
class Modes:
    """Mass-normalised dry modes psi_j(s) on [0, span] (E5) and their circular frequencies [rad/s]."""

    span_m: float
    omega_rad_per_s: np.ndarray
    _spline: CubicSpline          # s -> psi_j(s), shape (n_modes,)

    @property
    def count(self) -> int:
        return self.omega_rad_per_s.size

    @property
    def frequencies_Hz(self) -> np.ndarray:
        return self.omega_rad_per_s / (2.0 * math.pi)

    def shape(self, s: np.ndarray) -> np.ndarray:
        """psi_j(s), shape s.shape + (n_modes,)."""
        return self._spline(s)

    def slope(self, s: np.ndarray) -> np.ndarray:
        """d psi_j / ds, shape s.shape + (n_modes,)."""
        return self._spline(s, 1)


def _tabulated(span: float, omega: np.ndarray, s: np.ndarray, psi: np.ndarray) -> Modes:
    """psi[k, j] on the points s[k] -> Modes; the spline extrapolates a little past the ends (the
    contact point overshoots the chine by at most one time step before the run stops)."""
    return Modes(span_m=span, omega_rad_per_s=np.asarray(omega, float), _spline=CubicSpline(s, psi, axis=0))


def _sign_rule(w: np.ndarray) -> np.ndarray:
    """+1 or -1 per column of w (points x modes): a mode's first lobe from s = 0 is positive."""
    first = np.argmax(np.abs(w) > 0.1 * np.abs(w).max(axis=0), axis=0)
    return np.sign(w[first, np.arange(w.shape[1])])


def clamped_clamped_roots(n: int) -> np.ndarray:
    """k_j L, the roots of cos(kL) cosh(kL) = 1 (4.7300, 7.8532, ... -> (j + 1/2) pi)."""
    roots = []
    for j in range(1, n + 1):
        guess = (j + 0.5) * math.pi
        roots.append(brentq(lambda z: math.cos(z) - 1.0 / math.cosh(z), guess - 0.4, guess + 0.4, xtol=1e-15))
    return np.array(roots)


def analytic_clamped_modes(strip: Strip, n_modes: int, n_points: int = 4001) -> Modes:
    """E6: psi_j = C_j [cosh ks - cos ks - sigma (sinh ks - sin ks)], C_j = 1 / sqrt(m L),
    omega_j = (k_j L)^2 sqrt(D / (m L^4)); cosh - sigma sinh written as
    (1 - sigma)/2 e^{ks} + (1 + sigma)/2 e^{-ks} against cancellation."""
    L, m, D = strip.span_m, strip.mass_per_area_kg_per_m2, strip.bending_stiffness_N_m
    kl = clamped_clamped_roots(n_modes)
    s = np.linspace(0.0, L, n_points)
    psi = np.empty((n_points, n_modes))
    for j, z in enumerate(kl):
        k = z / L
        den = math.sinh(z) - math.sin(z)
        sigma = (math.cosh(z) - math.cos(z)) / den
        one_minus_sigma = (math.cos(z) - math.sin(z) - math.exp(-z)) / den
        ks = k * s
        hyper = 0.5 * one_minus_sigma * np.exp(ks) + 0.5 * (1.0 + sigma) * np.exp(-ks)
        psi[:, j] = (hyper - np.cos(ks) + sigma * np.sin(ks)) / math.sqrt(m * L)
    psi *= _sign_rule(psi)
    omega = kl ** 2 * math.sqrt(D / (m * L ** 4))
    return _tabulated(L, omega, s, psi)


def _constrained_dofs(ends: tuple[str, str], n_nodes: int) -> list[int]:
    """DOFs (w, second) per node held at zero: C holds both, S holds w, F none."""
    fixed = []
    for end, node in zip(ends, (0, n_nodes - 1)):
        if end not in END_CONDITIONS:
            raise ValueError(f"end condition must be one of {END_CONDITIONS}, got {end!r}")
        if end in ("C", "S"):
            fixed.append(2 * node)
        if end == "C":
            fixed.append(2 * node + 1)
    return fixed


def _solve_modes(K: np.ndarray, M: np.ndarray, fixed: list[int], n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)
    vals, vecs = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], subset_by_index=[0, n_modes - 1])
    full = np.zeros((K.shape[0], n_modes))
    full[free] = vecs                       # eigh normalises v^T M v = I (E5)
    return np.sqrt(np.clip(vals, 0.0, None)), full * _sign_rule(full[0::2])


def fe_euler_bernoulli_modes(strip: Strip, n_modes: int, ends: tuple[str, str] = ("C", "C"),
                             n_elements: int = 200, n_points: int = 4001) -> Modes:
    """Hermite cubic elements (dofs w, w' per node), consistent mass; shapes evaluated exactly with
    the element's Hermite interpolation."""
    L, m, D = strip.span_m, strip.mass_per_area_kg_per_m2, strip.bending_stiffness_N_m
    le = L / n_elements
    ke = D / le ** 3 * np.array([[12, 6 * le, -12, 6 * le], [6 * le, 4 * le ** 2, -6 * le, 2 * le ** 2],
                                 [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le ** 2, -6 * le, 4 * le ** 2]])
    me = m * le / 420.0 * np.array([[156, 22 * le, 54, -13 * le], [22 * le, 4 * le ** 2, 13 * le, -3 * le ** 2],
                                    [54, 13 * le, 156, -22 * le], [-13 * le, -3 * le ** 2, -22 * le, 4 * le ** 2]])
    n_dof = 2 * (n_elements + 1)
    K, M = np.zeros((n_dof, n_dof)), np.zeros((n_dof, n_dof))
    for e in range(n_elements):
        i = slice(2 * e, 2 * e + 4)
        K[i, i] += ke
        M[i, i] += me
    omega, vec = _solve_modes(K, M, _constrained_dofs(ends, n_elements + 1), n_modes)
    s = np.linspace(0.0, L, n_points)
    e = np.minimum((s / le).astype(int), n_elements - 1)
    xi = s / le - e
    h1, h2 = 1 - 3 * xi ** 2 + 2 * xi ** 3, le * (xi - 2 * xi ** 2 + xi ** 3)
    h3, h4 = 3 * xi ** 2 - 2 * xi ** 3, le * (xi ** 3 - xi ** 2)
    psi = (h1[:, None] * vec[2 * e] + h2[:, None] * vec[2 * e + 1]
           + h3[:, None] * vec[2 * e + 2] + h4[:, None] * vec[2 * e + 3])
    return _tabulated(L, omega, s, psi)


def fe_timoshenko_modes(strip: Strip, n_modes: int, ends: tuple[str, str] = ("C", "C"),
                        n_elements: int = 400) -> Modes:
    """E3 by linear elements (dofs w, rotation per node), shear integrated at the element midpoint
    (no locking), consistent translational and rotary mass. 'C' holds w and the rotation."""
    L = strip.span_m
    m, J = strip.mass_per_area_kg_per_m2, strip.rotary_inertia_kg
    D, kGh = strip.bending_stiffness_N_m, strip.shear_stiffness_N_per_m
    le = L / n_elements
    kb = D / le * np.array([[0, 0, 0, 0], [0, 1, 0, -1], [0, 0, 0, 0], [0, -1, 0, 1]], float)
    bs = np.array([-1.0 / le, -0.5, 1.0 / le, -0.5])          # gamma = w' - theta at the midpoint
    ke = kb + kGh * le * np.outer(bs, bs)
    lin = le / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    me = np.zeros((4, 4))
    me[np.ix_([0, 2], [0, 2])] = m * lin
    me[np.ix_([1, 3], [1, 3])] = J * lin
    n_dof = 2 * (n_elements + 1)
    K, M = np.zeros((n_dof, n_dof)), np.zeros((n_dof, n_dof))
    for e in range(n_elements):
        i = slice(2 * e, 2 * e + 4)
        K[i, i] += ke
        M[i, i] += me
    omega, vec = _solve_modes(K, M, _constrained_dofs(ends, n_elements + 1), n_modes)
    return _tabulated(L, omega, np.linspace(0.0, L, n_elements + 1), vec[0::2])


def dry_modes(strip: Strip, n_modes: int, ends: tuple[str, str] = ("C", "C"), beam_theory: str = "EB") -> Modes:
    """The analytic modes where they exist (clamped-clamped Euler-Bernoulli), finite elements otherwise."""
    if n_modes < 1:
        raise ValueError(f"n_modes must be >= 1, got {n_modes}")
    if beam_theory == "EB":
        if tuple(ends) == ("C", "C"):
            return analytic_clamped_modes(strip, n_modes)
        return fe_euler_bernoulli_modes(strip, n_modes, tuple(ends))
    if beam_theory == "Timoshenko":
        return fe_timoshenko_modes(strip, n_modes, tuple(ends))
    raise ValueError(f"beam_theory must be 'EB' or 'Timoshenko', got {beam_theory!r}")
