"""Two runs of one case side by side: each probe's peak, its error against the references, and how
far the first run's history is from the second's (relative L2 over the second's sampled window).

    .venv/bin/python scripts/compare_runs.py RUN_A RUN_B [--column C_pressure_Pa ...] [--window T0 T1]

RUN_A is usually the cheaper run (refined), RUN_B the one it should match (uniform fine). Prints
particle counts by spacing and wall times; what VALIDATION.md's refinement rows quote.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from wcsph_spim.io.probes_csv import read_probe_csv


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_a", type=Path)
    ap.add_argument("run_b", type=Path)
    ap.add_argument("--column", action="append", help="probe columns (default: every column but time)")
    ap.add_argument("--window", nargs=2, type=float, metavar=("T0_S", "T1_S"), help="time window [s]")
    args = ap.parse_args()
    runs = [args.run_a, args.run_b]
    summaries = [json.loads((r / "summary.json").read_text()) for r in runs]
    histories = [read_probe_csv(r / "probes.csv") for r in runs]
    for r, s in zip(runs, summaries):
        print(f"{r}: {s['particles']['fluid']} fluid particles {s.get('fluid_particles_by_spacing_m', {})}, "
              f"{s['steps']} steps, {s['wall_time_s']:.1f} s wall")
    ratio = summaries[0]["particles"]["fluid"] / summaries[1]["particles"]["fluid"]
    print(f"A / B: particles {ratio:.3f}, wall time {summaries[0]['wall_time_s'] / summaries[1]['wall_time_s']:.3f}")
    columns = args.column or [c for c in histories[1] if c != "time_s" and c in histories[0]]
    ta, tb = histories[0]["time_s"], histories[1]["time_s"]
    for c in columns:
        a, b = histories[0][c], histories[1][c]
        keep = np.ones(tb.size, bool) if args.window is None else (tb >= args.window[0]) & (tb <= args.window[1])
        keep &= (tb >= ta[0]) & (tb <= ta[-1])
        a_on_b = np.interp(tb[keep], ta, a)
        scale = np.sqrt(np.mean(b[keep] ** 2))
        diff = np.sqrt(np.mean((a_on_b - b[keep]) ** 2)) / scale if scale > 0 else float("nan")
        ia, ib = int(np.argmax(np.abs(a))), int(np.argmax(np.abs(b)))
        print(f"{c}: A-B relative L2 {diff:.4f}; peak A {a[ia]:.5g} at {ta[ia] * 1e3:.3f} ms, "
              f"B {b[ib]:.5g} at {tb[ib] * 1e3:.3f} ms (A/B {a[ia] / b[ib]:.3f})")
        for s, name in zip(summaries, "AB"):
            errs = [e for e in s.get("errors", []) if e["column"] == c]
            if errs:
                print("   " + name + ": " + "; ".join(f"{e['reference'][:28]} L2 {e['relative_l2']:.4f}"
                                                   for e in errs if e.get("relative_l2") is not None))


if __name__ == "__main__":
    main()
