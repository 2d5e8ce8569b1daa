"""Case 3's hydroelastic theory with its plate loaded by the generalized-Wagner pressure instead of
the outer (linear Wagner) one: what B would the theory give with the load our converged SPH gives?

    .venv/bin/python scripts/case3_gw_loaded_theory.py [--dt 1e-6] [--points 96] [RUN_DIR ...]

`analysis/hydroelastic/load_forms.py::gw_load_correction`: at every RK4 stage the modal momentum
equation gets the generalized force of (p_outer - p_gw) subtracted. A study, not a reference: the
GW pressure is evaluated on the hydroelastic solution, not derived from it. Prints B beside the
published (outer-loaded) model at the same step and the digitized curve, and for each run given
its B's relative L2 (0.3-2.2 ms) and error at 2.2 ms against the GW-loaded model.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from wcsph_spim.analysis.hydroelastic.case_theory import elastic_model
from wcsph_spim.analysis.hydroelastic.load_forms import gw_load_correction
from wcsph_spim.analysis.hydroelastic.model import solve
from wcsph_spim.analysis.reference import load_curve
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", type=Path, help="finished scolan_wedge runs to score")
    ap.add_argument("--dt", type=float, default=1e-6, help="RK4 step [s]")
    ap.add_argument("--points", type=int, default=96, help="Gauss points in theta on (0, pi/2)")
    args = ap.parse_args()
    model = elastic_model(load_case(ROOT / "cases" / "scolan_wedge.yaml").case, end_time_s=2.3e-3)
    ops, V = model.solution.ops, model.solution.speed_m_per_s
    outer = solve(ops, V, end_time_s=2.3e-3, dt_s=args.dt, output_interval_s=5 * args.dt)
    gw = solve(ops, V, end_time_s=2.3e-3, dt_s=args.dt, output_interval_s=5 * args.dt,
               load_correction=gw_load_correction(ops, V, args.points))
    arc = 0.5 * model.span_m
    b_outer, b_gw = outer.deflection_m(arc), gw.deflection_m(arc)
    reference = load_curve(ROOT / "reference" / "case3_deflection_B_analytical.csv", "semi-analytical")
    print(f"B [mm] at mid-span (GW-loaded run: {gw.stop_reason})\n")
    print("| t [ms] | outer-loaded (published) | GW-loaded | semi-analytical |")
    print("|---|---|---|---|")
    for t in (0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3, 2.2e-3):
        print(f"| {t * 1e3:.1f} | {np.interp(t, outer.t_s, b_outer) * 1e3:.2f} | "
              f"{np.interp(t, gw.t_s, b_gw) * 1e3:.2f} | {np.interp(t, reference.t_s, reference.value) * 1e3:.2f} |")
    window = (gw.t_s >= 0.3e-3) & (gw.t_s <= 2.2e-3)
    for run in args.runs:
        h = read_probe_csv(run / "probes.csv")
        ours = np.interp(gw.t_s[window], h["time_s"], h["B_deflection_m"])
        l2 = np.sqrt(np.sum((ours - b_gw[window]) ** 2) / np.sum(b_gw[window] ** 2))
        at = np.interp(2.2e-3, h["time_s"], h["B_deflection_m"]) / np.interp(2.2e-3, gw.t_s, b_gw) - 1.0
        print(f"{run}: B against the GW-loaded model: relative L2 {100 * l2:.1f} %, at 2.2 ms {100 * at:+.1f} %")


if __name__ == "__main__":
    main()
