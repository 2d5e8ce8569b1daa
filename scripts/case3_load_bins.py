"""Case 3: the load the right plate receives in 0.05 m bins, over time, against the theory's pressure.

    .venv/bin/python scripts/case3_load_bins.py --dx 0.01 --out runs/case3_bins_dx0.01 [--analyse-only]

Runs `cases/scolan_wedge.yaml` with twelve `solid_pressure` probes (`measure: load`, one window per
0.05 m of horizontal distance from the keel) added, unless `--analyse-only`, then prints per bin the
time integral of the load over 0-2.2 ms beside the theory's (HYDROELASTIC.md E23, the outer
pressure that drives the theory's beam, averaged over the bin with Gauss points), and the
generalized force on the first dry mode, sum over bins of p psi_1 ds, at a few times.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from wcsph_spim.analysis.hydroelastic.case_theory import elastic_model
from wcsph_spim.analysis.hydroelastic.load_forms import outer_pressure
from wcsph_spim.case.loader import LoadedCase, load_case
from wcsph_spim.case.schema import SolidPressureProbe
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

ROOT = Path(__file__).resolve().parents[1]
BIN = 0.05


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--analyse-only", action="store_true", help="the run exists; only print")
    args = ap.parse_args()
    loaded = load_case(ROOT / "cases" / "scolan_wedge.yaml", [f"discretisation.dx_m={args.dx}",
                                                              "output.field_interval_s=null"])
    case = loaded.case
    beta = math.radians(case.solids[0].mesh.deadrise_deg)
    extent = case.solids[0].mesh.plate_length_m * math.cos(beta)
    edges = np.linspace(0.0, extent, max(1, round(extent / BIN)) + 1)
    mids = 0.5 * (edges[:-1] + edges[1:])
    probes = [SolidPressureProbe(kind="solid_pressure", name=f"bin{j:02d}", solid=case.solids[0].name,
                                 x_m=float(x), y_m=float(x * math.tan(beta)), measure="load",
                                 window_m=float((edges[j + 1] - edges[j]) / math.cos(beta)), face="outer_face")
              for j, x in enumerate(mids)]
    if not args.analyse_only:
        binned = case.model_copy(update={"probes": list(case.probes) + probes})
        result = run_case(LoadedCase(binned, loaded.path, loaded.sha256, loaded.overrides), args.out)
        print(f"run: {result.summary['status']}, {result.summary['wall_time_s']:.0f} s")
    h = read_probe_csv(args.out / "probes.csv")
    sph = np.column_stack([h[p.column] for p in probes])

    model = elastic_model(case, end_time_s=2.3e-3)
    sol, ops = model.solution, model.solution.ops
    d = sol.derived()
    g, gw = np.polynomial.legendre.leggauss(16)
    theory = np.zeros((sol.t_s.size, mids.size))
    for k, c in enumerate(sol.c_m):
        if c <= 0.0:
            continue
        for j in range(mids.size):
            half = 0.5 * (edges[j + 1] - edges[j])
            x = mids[j] + half * g
            wet = x < c
            if wet.any():
                p = np.zeros(x.size)
                p[wet] = outer_pressure(ops, x[wet], float(c), float(d["cdot_m_per_s"][k]), d["u"][k], d["du"][k])
                theory[k, j] = (p * gw).sum() / 2.0

    # the other pressure forms of the same solution (E25 GW, E27 composite), scalar per point: every 4th row
    rows = np.arange(0, sol.t_s.size, 4)
    g8, gw8 = np.polynomial.legendre.leggauss(8)
    forms = {"outer": np.zeros((rows.size, mids.size)), "gw": np.zeros((rows.size, mids.size)),
             "composite": np.zeros((rows.size, mids.size))}
    for i, k in enumerate(rows):
        c = float(sol.c_m[k])
        if c <= 0.0:
            continue
        for j in range(mids.size):
            x = mids[j] + 0.5 * (edges[j + 1] - edges[j]) * g8
            values = [ops.pressure(float(xi), c, float(d["cdot_m_per_s"][k]), d["u"][k], d["du"][k]) for xi in x]
            for name, table in forms.items():
                table[i, j] = sum(w * v[name] for w, v in zip(gw8, values)) / 2.0

    ts, tt = h["time_s"], sol.t_s
    print(f"\ndx = {args.dx} m: load per bin integrated over 0-2.2 ms [Pa s]\n")
    print("| x [m] | SPH load | theory | SPH / theory |")
    print("|---|---|---|---|")
    for j in range(mids.size):
        a = np.trapezoid(sph[ts <= 2.2e-3, j], ts[ts <= 2.2e-3])
        b = np.trapezoid(theory[tt <= 2.2e-3, j], tt[tt <= 2.2e-3])
        print(f"| {edges[j]:.2f}-{edges[j + 1]:.2f} | {a:.0f} | {b:.0f} | {a / b if b > 0 else float('nan'):.2f} |")
    t4 = sol.t_s[rows] <= 2.2e-3
    form_impulse = {n: np.array([np.trapezoid(f[t4, j], sol.t_s[rows][t4]) for j in range(mids.size)])
                    for n, f in forms.items()}
    sph_impulse = np.array([np.trapezoid(sph[ts <= 2.2e-3, j], ts[ts <= 2.2e-3]) for j in range(mids.size)])
    print("\nthe theory's forms over 0-2.2 ms per bin, relative to its outer form: "
          + ", ".join(f"{mids[j]:.3f} m GW {form_impulse['gw'][j] / form_impulse['outer'][j]:.2f} composite "
                      f"{form_impulse['composite'][j] / form_impulse['outer'][j]:.2f}"
                      for j in range(mids.size) if form_impulse["outer"][j] > 0.0))
    width = edges[1:] - edges[:-1]
    print("vertical impulse over 0-2.2 ms, both plates [N s/m]: SPH " + f"{2.0 * sph_impulse @ width:.0f}, "
          + ", ".join(f"theory {n} {2.0 * v @ width:.0f}" for n, v in form_impulse.items()))
    print("\nfirst time the load in a bin exceeds 3 MPa [ms] (the loading front), SPH / theory: "
          + ", ".join(f"{mids[j]:.3f} m {_first(ts, sph[:, j]):.2f} / {_first(tt, theory[:, j]):.2f}"
                      for j in range(mids.size)))
    ds = (edges[1:] - edges[:-1]) / math.cos(beta)
    psi = ops.modes.shape(np.array([ops.beam_coordinate(x / math.cos(beta)) for x in mids]))[:, 0]
    f_sph, f_theory = sph @ (psi * ds), theory @ (psi * ds)
    print("\nfirst-mode generalized force [MN/m]; its time integral from 0 [kN s/m]\n")
    print("| t [ms] | SPH | theory | integral SPH | integral theory |")
    print("|---|---|---|---|---|")
    for t in (0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3, 2.2e-3):
        print(f"| {t * 1e3:.1f} | {np.interp(t, ts, f_sph) / 1e6:.3f} | {np.interp(t, tt, f_theory) / 1e6:.3f} | "
              f"{np.trapezoid(f_sph[ts <= t], ts[ts <= t]) / 1e3:.3f} | "
              f"{np.trapezoid(f_theory[tt <= t], tt[tt <= t]) / 1e3:.3f} |")


def _first(t: np.ndarray, v: np.ndarray, level: float = 3.0e6) -> float:
    above = np.flatnonzero(v > level)
    return t[above[0]] * 1e3 if above.size else float("nan")


if __name__ == "__main__":
    main()
