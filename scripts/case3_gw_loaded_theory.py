"""Case 3's hydroelastic theory with its plate loaded by the generalized-Wagner pressure instead of
the outer (linear Wagner) one: what B would the theory give with the load our converged SPH gives?

    .venv/bin/python scripts/case3_gw_loaded_theory.py [--dt 1e-6] [--points 96] [--png FILE] [RUN_DIR ...]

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
    ap.add_argument("--png", type=Path, help="also draw B against time: the runs, both models, the digitized curves")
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
    if args.png:
        draw(args.png, args.runs, (outer.t_s, b_outer), (gw.t_s, b_gw), reference)


def draw(path: Path, runs: list[Path], outer, gw, reference) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for run in runs:
        h = read_probe_csv(run / "probes.csv")
        ax.plot(h["time_s"] * 1e3, h["B_deflection_m"] * 1e3, label=f"SPH-ES-PIM, {run.name}")
    ax.plot(outer[0] * 1e3, outer[1] * 1e3, "k:", lw=2, label="hydroelastic theory, modes driven by the outer pressure")
    ax.plot(gw[0] * 1e3, gw[1] * 1e3, "k--", lw=1.5, label="same theory, modes driven by the GW pressure")
    ax.plot(reference.t_s * 1e3, reference.value * 1e3, "r-", lw=1, alpha=0.7, label="semi-analytical (digitized)")
    for name, label in (("fourey2010", "Fourey 2010 SPH-FEM"), ("li2015", "Li 2015 SPH-FEM")):
        c = load_curve(ROOT / "reference" / f"case3_deflection_B_{name}_sphfem.csv", label)
        ax.plot(c.t_s * 1e3, c.value * 1e3, "--", lw=1, alpha=0.7, label=label)
    ax.set_xlabel("time from first contact [ms]")
    ax.set_ylabel("deflection at B, mid-span, inward [mm]")
    ax.set_xlim(0.0, 2.5)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
