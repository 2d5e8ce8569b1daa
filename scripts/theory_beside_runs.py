"""Set the case's theory beside finished runs: writes theory.csv / theory.json into each run folder
(so `wcsph-spim plot` overlays it) and prints, as markdown, each run's errors against it.

    .venv/bin/python scripts/theory_beside_runs.py RUN_DIR [RUN_DIR ...] [--window COLUMN START END ...]

Windows default to the compared columns' metrics of CASES.md for case 3 (B 0.3-2.2 ms, A 0.2-1.0 ms).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from wcsph_spim.analysis.hydroelastic import theory_for_case
from wcsph_spim.analysis.reference import Curve, compare
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.errors import NoTheory

WINDOWS = {"B_deflection_m": (0.3e-3, 2.2e-3), "A_pressure_Pa": (0.2e-3, 1.0e-3)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path)
    args = ap.parse_args()
    print("| run | dx [m] | column | window [ms] | relative L2 | run mean | theory mean | run peak @ ms | theory peak @ ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in args.runs:
        summary = json.loads((run / "summary.json").read_text())
        loaded = load_case(run / "case.yaml")
        end = summary["simulated_time_s"] - (summary.get("first_contact_s") or 0.0)
        try:
            result = theory_for_case(loaded.case, end)
        except NoTheory as exc:
            print(f"| {run.name} | | no theory: {exc} | | | | | | |")
            continue
        result.write(run)
        history = read_probe_csv(run / "probes.csv")
        t = result.columns["time_s"]
        for column, values in result.columns.items():
            if column not in history or column == "time_s":
                continue
            curve = Curve(t, values, result.info["label"], "theory.csv")
            if column in WINDOWS:
                curve = curve.window(*WINDOWS[column])
            e = compare(history["time_s"], history[column], curve)
            scale, unit = (1e3, "mm") if column.endswith("_m") else (1e-6, "MPa")
            print(f"| {run.name} | {summary.get('dx_m')} | {column} | {curve.t_s[0] * 1e3:.2f}-{curve.t_s[-1] * 1e3:.2f} "
                  f"| {e['relative_l2']:.3f} | {e.get('mean_simulated', np.nan) * scale:.3g} {unit} "
                  f"| {e.get('mean_reference', np.nan) * scale:.3g} {unit} "
                  f"| {e.get('peak_simulated', np.nan) * scale:.3g} @ {e.get('peak_time_simulated_s', np.nan) * 1e3:.3g} "
                  f"| {e.get('peak_reference', np.nan) * scale:.3g} @ {e.get('peak_time_reference_s', np.nan) * 1e3:.3g} |")


if __name__ == "__main__":
    main()
