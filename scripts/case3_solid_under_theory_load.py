"""Case 3's ES-PIM wedge, dry, under the hydroelastic theory's pressure: does our solid give the
theory's deflection at B when it is given the theory's load? (`analysis/hydroelastic/dry_solid.py`)

    .venv/bin/python scripts/case3_solid_under_theory_load.py [--set discretisation.dx_m=0.01 ...]
        [--form outer|composite|gw] [--chunk 1e-6] [--points 8]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from wcsph_spim.analysis.hydroelastic.dry_solid import dry_wedge_response
from wcsph_spim.analysis.reference import load_curve
from wcsph_spim.case.loader import load_case

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", type=Path, default=ROOT / "cases" / "scolan_wedge.yaml")
    ap.add_argument("--set", action="append", default=[], help="case override, as for `wcsph-spim run`")
    ap.add_argument("--form", choices=("outer", "composite", "gw"), default="outer")
    ap.add_argument("--chunk", type=float, default=1e-6, help="load update interval [s]")
    ap.add_argument("--points", type=int, default=8, help="Gauss points per segment")
    args = ap.parse_args()
    loaded = load_case(args.case, args.set)
    r = dry_wedge_response(loaded.case, loaded.directory, form=args.form, chunk_s=args.chunk, points=args.points)
    reference = load_curve(ROOT / "reference" / "case3_deflection_B_analytical.csv", "semi-analytical")
    print(f"ES-PIM wedge ({r.nodes} nodes, spacing {r.node_spacing_m * 1e3:.2f} mm), dry, under the theory's "
          f"{args.form} pressure; deflection at B [mm]:\n")
    print("| t [ms] | ES-PIM | theory (EB beam) | semi-analytical |")
    print("|---|---|---|---|")
    for t in (0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3, 2.2e-3):
        print(f"| {t * 1e3:.1f} | {np.interp(t, r.t_s, r.deflection_m) * 1e3:.2f} | "
              f"{np.interp(t, r.theory_t_s, r.theory_deflection_m) * 1e3:.2f} | "
              f"{np.interp(t, reference.t_s, reference.value) * 1e3:.2f} |")


if __name__ == "__main__":
    main()
