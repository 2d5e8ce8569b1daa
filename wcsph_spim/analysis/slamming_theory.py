"""Rigid-wedge slamming theory per metre of depth, up to chine wetting (CASES.md, case 1).

zeta keel penetration, V = d zeta/dt (downward positive), c wetted half-width, beta deadrise.
- von Karman: c = zeta cot(beta);  Wagner: c = (pi/2) zeta cot(beta);
  force F = d(m_a V)/dt with m_a = (pi/2) rho c^2, i.e. F = pi rho c c' V + m_a V'.
- generalized Wagner (Zhao, Faltinsen & Aarsnes 1996): Wagner's c(t) with the Bernoulli pressure
  p = rho V c' c / sqrt(c^2 - x^2) + rho V' sqrt(c^2 - x^2) - 1/2 rho V^2 x^2 / (c^2 - x^2),
  integrated where p > 0 (|x| < s0 c). With s = x/c the integrals are closed-form:
  F = 2 rho c [V c' asin(s0) + V' c (s0 sqrt(1 - s0^2) + asin s0)/2 - V^2 (atanh s0 - s0)/2].
- free fall: M V' = M g - F, the added-mass part of F (linear in V') solved together with V'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

MODELS = ("vonkarman", "wagner", "gw")


@dataclass(frozen=True)
class WedgeDrop:
    deadrise_deg: float
    half_breadth_m: float
    initial_speed_m_per_s: float          # downward, positive
    density_kg_per_m3: float = 1000.0
    mass_kg_per_m: float | None = None    # None: constant velocity
    gravity_m_per_s2: float = 9.81

    @property
    def cot_beta(self) -> float:
        return 1.0 / math.tan(math.radians(self.deadrise_deg))


def _gw_integrals(s0: float) -> tuple[float, float, float]:
    a = math.asin(s0)
    b = 0.5 * (s0 * math.sqrt(max(1.0 - s0 * s0, 0.0)) + a)
    c = math.atanh(s0) - s0 if s0 < 1.0 else math.inf
    return a, b, c


def _gw_s0(V: float, dV: float, c: float, dc: float) -> float:
    """Edge of the positive-pressure region: root of p (1 - s^2) / rho in s on (0, 1)."""
    def f(s):
        q = math.sqrt(1.0 - s * s)
        return V * dc * q + dV * c * q ** 3 - 0.5 * V * V * s * s
    if f(0.0) <= 0.0:
        return 0.0
    return brentq(f, 0.0, 1.0, xtol=1e-14, rtol=1e-13)


def force_and_acceleration(drop: WedgeDrop, model: str, zeta: float, V: float) -> tuple[float, float, float, float]:
    """(F [N/m], V' [m/s^2], c [m], s0) at penetration zeta and speed V."""
    k = drop.cot_beta * (1.0 if model == "vonkarman" else 0.5 * math.pi)
    c = k * zeta
    dc = k * V
    rho = drop.density_kg_per_m3
    M = drop.mass_kg_per_m
    g = drop.gravity_m_per_s2
    if model in ("vonkarman", "wagner"):
        ma = 0.5 * math.pi * rho * c * c
        dV = 0.0 if M is None else (M * g - math.pi * rho * c * dc * V) / (M + ma)
        return math.pi * rho * c * dc * V + ma * dV, dV, c, 1.0
    if model != "gw":
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    dV = 0.0
    s0 = _gw_s0(V, dV, c, dc)
    if M is not None and c > 0.0:
        for _ in range(100):   # V' and s0 depend on each other: fixed point
            a, b, cc = _gw_integrals(s0)
            dV_new = (M * g - 2.0 * rho * c * (V * dc * a - 0.5 * V * V * cc)) / (M + 2.0 * rho * c * c * b)
            s0_new = _gw_s0(V, dV_new, c, dc)
            converged = abs(dV_new - dV) <= 1e-12 * max(1.0, abs(dV_new)) and abs(s0_new - s0) < 1e-13
            dV, s0 = dV_new, s0_new
            if converged:
                break
    a, b, cc = _gw_integrals(s0)
    F = 2.0 * rho * c * (V * dc * a + dV * c * b - 0.5 * V * V * cc)
    return F, dV, c, s0


def solve(drop: WedgeDrop, model: str, dt_s: float = 1e-5, t_end_s: float | None = None) -> dict[str, np.ndarray]:
    """Integrate (zeta, V) with RK4 from first contact to chine wetting (c = half-breadth) or t_end.

    Returns arrays t_s, zeta_m, V_m_per_s (downward), c_m, F_N_per_m, s0.
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    k = drop.cot_beta * (1.0 if model == "vonkarman" else 0.5 * math.pi)
    zeta_chine = drop.half_breadth_m / k

    def rhs(z, v):
        return v, force_and_acceleration(drop, model, z, v)[1]

    t, z, v = 0.0, 0.0, drop.initial_speed_m_per_s
    rows = []
    while True:
        F, dV, c, s0 = force_and_acceleration(drop, model, z, v)
        rows.append((t, z, v, c, F, s0))
        if (t_end_s is not None and t >= t_end_s - 1e-15) or z >= zeta_chine:
            break
        h = dt_s
        if t_end_s is None and v > 0 and z + v * h > zeta_chine:
            h = (zeta_chine - z) / v   # land on chine wetting
        k1 = rhs(z, v)
        k2 = rhs(z + 0.5 * h * k1[0], v + 0.5 * h * k1[1])
        k3 = rhs(z + 0.5 * h * k2[0], v + 0.5 * h * k2[1])
        k4 = rhs(z + h * k3[0], v + h * k3[1])
        z += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        t += h
        if h < 1e-14:
            break
    arr = np.array(rows)
    return {"t_s": arr[:, 0], "zeta_m": arr[:, 1], "V_m_per_s": arr[:, 2], "c_m": arr[:, 3],
            "F_N_per_m": arr[:, 4], "s0": arr[:, 5]}
