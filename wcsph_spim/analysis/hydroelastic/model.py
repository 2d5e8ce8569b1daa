"""Modal momentum equations with the deflection-aware Wagner contact point
(docs/HYDROELASTIC.md sections 4-6).

State (a, Pi) with Pi = (I + A(c)) a' - V B(c) (E17): a' = (I + A)^-1 (Pi + V B), Pi' = -K a; c(t)
from the Wagner condition (E19 / E33) by Newton at every stage; classical RK4 at a fixed step.
Stops at chine / full wetting (c = x_end), or when the Wagner stage is no longer valid (E22 / E38).
With `after_wetting='frozen'` it goes on with c frozen at x_end (E39, indicative only).
Derived quantities at the output steps: c' (E21 / E36), a'' (E18), pressures (E23-E27 / E37), force (E28).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .operators import SymmetricWedge, Tabulated
from ...errors import WagnerBreakdown


@dataclass
class Solution:
    ops: SymmetricWedge
    speed_m_per_s: float
    t_s: np.ndarray
    c_m: np.ndarray
    a: np.ndarray                   # (rows, modes)
    momentum: np.ndarray            # Pi
    frozen: np.ndarray              # rows after full wetting (E39)
    dt_s: float
    stop_time_s: float
    stop_reason: str
    min_margin: float               # min of G'(c) / (factor tan b) over the steps (E22 / E38)
    wetting_time_s: float | None
    _derived: dict = field(default_factory=dict, repr=False)

    # derived quantities ---------------------------------------------------------------------------
    def derived(self) -> dict[str, np.ndarray]:
        """a', a'', c', total vertical force (E17, E18, E21, E28) at every output row."""
        if self._derived:
            return self._derived
        ops, V = self.ops, self.speed_m_per_s
        K = ops.modes.omega_rad_per_s ** 2
        n = ops.modes.count
        rows = self.t_s.size
        adot, addot = np.zeros((rows, n)), np.zeros((rows, n))
        cdot, force = np.zeros(rows), np.zeros(rows)
        u, du = np.zeros((rows, ops.n.size)), np.zeros((rows, ops.n.size))
        for k in range(rows):
            c, a = float(self.c_m[k]), self.a[k]
            if c <= 0.0:
                continue
            o = ops.operators(c)
            M = np.eye(n) + o.A
            adot[k] = np.linalg.solve(M, self.momentum[k] + V * o.B)
            if self.frozen[k]:
                cdot[k] = 0.0
            else:
                cdot[k] = (ops.wagner_t_factor * V - adot[k] @ o.I) / (ops.wagner_c_factor * ops.tan_beta + a @ o.J)  # E21
            addot[k] = np.linalg.solve(M, V * cdot[k] * o.dB - cdot[k] * o.dA @ adot[k] - K * a)                     # E18
            force[k] = ops.plates * (V * cdot[k] * o.dB_heave - o.B @ addot[k] - cdot[k] * o.dB @ adot[k])          # E28
            u[k] = o.G.T @ adot[k]
            u[k, 0] -= V                                            # E10: u_n = -V d_n1 + sum_j a'_j g_jn
            du[k] = o.G.T @ addot[k] + cdot[k] * (o.dG.T @ adot[k])  # E23
        self._derived = {"adot": adot, "addot": addot, "cdot_m_per_s": cdot, "force_N_per_m": force, "u": u, "du": du}
        return self._derived

    def deflection_m(self, arc_length_m: float) -> np.ndarray:
        """w at a plate point, positive inward (E29)."""
        psi = self.ops.modes.shape(np.array([self.ops.beam_coordinate(arc_length_m)]))[0]
        return self.a @ psi

    def pressure_Pa(self, x_m: float) -> dict[str, np.ndarray]:
        """Outer, GW and composite pressure histories at horizontal distance x_m from the keel / edge."""
        d = self.derived()
        out = {k: np.zeros(self.t_s.size) for k in ("outer", "gw", "composite")}
        for k in range(self.t_s.size):
            if self.c_m[k] <= 0.0:
                continue
            p = self.ops.pressure(x_m, float(self.c_m[k]), float(d["cdot_m_per_s"][k]), d["u"][k], d["du"][k])
            for name, v in p.items():
                out[name][k] = v
        return out


def default_step_s(ops: SymmetricWedge, speed_m_per_s: float) -> float:
    """min(0.2 us (30 / V), 0.3 / omega_N) (HYDROELASTIC.md section 11)."""
    return min(0.2e-6 * 30.0 / speed_m_per_s, 0.3 / float(ops.modes.omega_rad_per_s[-1]))


class _WagnerStage:
    """The Wagner stage at constant downward speed V: the contact point (E19 / E33) and the rates
    of the generalized coordinates and momenta (E17), with [c], [I + A], [B] frozen once the
    plate is wet to its end (E39)."""

    def __init__(self, ops: SymmetricWedge, speed_m_per_s: float, table: Tabulated, load_correction):
        self.V, self.tab, self.load_correction = speed_m_per_s, table, load_correction
        self.K = ops.modes.omega_rad_per_s ** 2
        self.eye = np.eye(ops.modes.count)
        self.kc, self.kt, self.tb = ops.wagner_c_factor, ops.wagner_t_factor, ops.tan_beta
        self.frozen: tuple | None = None

    def freeze(self, x_end: float) -> None:
        A, B = self.tab.added_mass_and_coupling(x_end)
        self.frozen = (x_end, self.eye + A, B)

    def contact(self, t: float, a: np.ndarray, guess: float) -> tuple[float, float]:
        """Newton on G(c) = kc c tan b + a.I(c) - kt V t (E19 / E33); returns c and G'/(kc tan b)."""
        if self.frozen is not None:
            return self.frozen[0], 1.0
        if t <= 0.0:
            return 0.0, 1.0
        kc, tb = self.kc, self.tb
        c = max(guess, 0.0)
        for _ in range(60):
            I, J = self.tab.wagner_integrals(c)
            slope = kc * tb + a @ J
            if slope <= 0.0:
                raise WagnerBreakdown(f"G'(c) = {slope:.3g} <= 0 at t = {t:.6g} s, c = {c:.6g} m (E22)")
            step = (kc * tb * c + a @ I - self.kt * self.V * t) / slope
            c -= step
            if abs(step) < 1e-13:
                break
        I, J = self.tab.wagner_integrals(c)
        return c, (kc * tb + a @ J) / (kc * tb)

    def rates(self, t: float, a: np.ndarray, Pi: np.ndarray, guess: float):
        if self.frozen is not None:
            return np.linalg.solve(self.frozen[1], Pi + self.V * self.frozen[2]), -self.K * a, self.frozen[0], 1.0
        c, margin = self.contact(t, a, guess)
        A, B = self.tab.added_mass_and_coupling(c)
        adot = np.linalg.solve(self.eye + A, Pi + self.V * B)                        # E17
        if self.load_correction is None or c <= 0.0:
            return adot, -self.K * a, c, margin
        return adot, -self.K * a - self.load_correction(t, c, a, adot), c, margin

    def rk4(self, t: float, a: np.ndarray, Pi: np.ndarray, c: float, dt: float):
        """One classical Runge-Kutta step: (a, Pi, c, margin) at t + dt."""
        k1a, k1p, c1, _ = self.rates(t, a, Pi, c)
        k2a, k2p, c2, _ = self.rates(t + 0.5 * dt, a + 0.5 * dt * k1a, Pi + 0.5 * dt * k1p, c1)
        k3a, k3p, c3, _ = self.rates(t + 0.5 * dt, a + 0.5 * dt * k2a, Pi + 0.5 * dt * k2p, c2)
        k4a, k4p, c4, _ = self.rates(t + dt, a + dt * k3a, Pi + dt * k3p, c3)
        a_new = a + dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a)
        P_new = Pi + dt / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p)
        return (a_new, P_new, *self.contact(t + dt, a_new, c4))


def solve(ops: SymmetricWedge, speed_m_per_s: float, end_time_s: float | None = None, dt_s: float | None = None,
          output_interval_s: float | None = None, after_wetting: str = "stop", table: Tabulated | None = None,
          load_correction=None) -> Solution:
    """Integrate from first contact (t = 0, c = 0, a = a' = 0) at constant downward speed V.

    `load_correction(t, c, a, a')`, if given, is a generalized force subtracted from the outer
    pressure's in dPi/dt (a study of other pressure forms; none in the published model)."""
    if speed_m_per_s <= 0.0:
        raise ValueError(f"entry speed must be > 0 (downward), got {speed_m_per_s}")
    if after_wetting not in ("stop", "frozen"):
        raise ValueError(f"after_wetting must be 'stop' or 'frozen', got {after_wetting!r}")
    if after_wetting == "frozen" and end_time_s is None:
        raise ValueError("after_wetting='frozen' needs an end time")
    V = speed_m_per_s
    dt = dt_s if dt_s is not None else default_step_s(ops, V)
    every = max(1, int(round((output_interval_s or dt) / dt)))
    stage = _WagnerStage(ops, V, table if table is not None else Tabulated(ops), load_correction)
    x_end = ops.x_end_m
    t, a, Pi, c = 0.0, np.zeros(ops.modes.count), np.zeros(ops.modes.count), 0.0
    rows_t, rows_c, rows_a, rows_P, rows_f = [0.0], [0.0], [a.copy()], [Pi.copy()], [False]
    reason, min_margin, wet_time = None, 1.0, None
    step = 0
    while True:
        if end_time_s is not None and t >= end_time_s - 0.5 * dt:
            reason = f"end time {end_time_s:g} s"
            break
        try:
            a_new, P_new, c_new, margin = stage.rk4(t, a, Pi, c, dt)
        except WagnerBreakdown as exc:
            reason = f"Wagner stage breaks down: {exc}"
            break
        if stage.frozen is None and c_new >= x_end:
            wet_time = t + dt * (x_end - c) / (c_new - c)
            if after_wetting == "stop":
                reason = f"contact point reached the end of the plate (x = {x_end:.6g} m) at {wet_time:.6g} s"
                break
            stage.freeze(x_end)
            c_new = x_end
        if stage.frozen is None and c_new < c:
            reason = f"contact point recedes at t = {t + dt:.6g} s (c' < 0, E22)"
            break
        min_margin = min(min_margin, margin)
        t, a, Pi, c = t + dt, a_new, P_new, c_new
        step += 1
        if step % every == 0:
            rows_t.append(t)
            rows_c.append(c)
            rows_a.append(a.copy())
            rows_P.append(Pi.copy())
            rows_f.append(stage.frozen is not None)
    return Solution(ops=ops, speed_m_per_s=V, t_s=np.array(rows_t), c_m=np.array(rows_c), a=np.array(rows_a),
                    momentum=np.array(rows_P), frozen=np.array(rows_f), dt_s=dt, stop_time_s=t,
                    stop_reason=reason, min_margin=min_margin, wetting_time_s=wet_time)
