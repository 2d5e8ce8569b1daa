"""Probe histories of one or more runs against their case's reference curves (matplotlib, off-screen).

One panel per probe column, in readable units (time in ms; pressure in MPa; lengths in mm; forces in
kN/m), the runs overlaid, each reference curve of the case labelled with its source.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..io.probes_csv import read_probe_csv
from .reference import load_curve

UNITS = [  # (column suffix, display unit, factor)
    ("_pressure_Pa", "MPa", 1e-6),
    ("_deflection_m", "mm", 1e3),
    ("_penetration_m", "mm", 1e3),
    ("_x_m", "m", 1.0),
    ("_N_per_m", "kN/m", 1e-3),
    ("_N_s_per_m", "N s/m", 1.0),
    ("_m_per_s", "m/s", 1.0),
    ("_J_per_m", "J/m", 1.0),
    ("_kg_m_per_s_per_m", "kg m/s per m", 1.0),
]


def display_unit(column: str) -> tuple[str, float]:
    for suffix, unit, factor in UNITS:
        if column.endswith(suffix):
            return unit, factor
    return "", 1.0


def run_references(run_dir: Path) -> list[dict]:
    """The case's reference curves, found from the run's summary (case file) and case.yaml."""
    import yaml

    summary = json.loads((run_dir / "summary.json").read_text())
    case = yaml.safe_load((run_dir / "case.yaml").read_text())
    case_dir = Path(summary["case_file"]).parent
    out = []
    for ref in case.get("references", []):
        path = case_dir / ref["file"]
        if path.is_file():
            curve = load_curve(path, ref["label"], ref.get("time_column", 0), ref.get("value_column", 1),
                               ref.get("time_scale_s", 1.0), ref.get("value_scale", 1.0))
            out.append({"column": ref["column"], "curve": curve})
    return out


def time_axis_label(run_dir: Path) -> str:
    """Water entries count time from first contact (runner.py); other runs from their start."""
    import yaml

    case = yaml.safe_load((run_dir / "case.yaml").read_text()) or {}
    entry = bool(case.get("bodies")) or (bool(case.get("solids")) and case.get("fluid") is not None)
    return "time from first contact [ms]" if entry else "time [ms]"


def plot_runs(run_dirs: list[Path], out_path: Path, columns: list[str] | None = None,
              width_px: int = 1400, dpi: int = 100) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    histories = [(d, read_probe_csv(d / "probes.csv")) for d in run_dirs]
    if columns is None:
        columns = [c for c in histories[0][1] if c != "time_s"]
    refs = run_references(run_dirs[0])
    x_label = time_axis_label(run_dirs[0])
    n = len(columns)
    ncols = 2 if n > 1 else 1
    nrows = int(np.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(width_px / dpi, 3.2 * nrows), dpi=dpi, squeeze=False)
    for ax, column in zip(axes.ravel(), columns):
        unit, factor = display_unit(column)
        for run_dir, h in histories:
            if column in h:
                label = run_dir.name
                try:
                    s = json.loads((run_dir / "summary.json").read_text())
                    label = f"{run_dir.name} (dx = {s.get('dx_m', '?')} m)"
                except (OSError, ValueError):
                    pass
                ax.plot(h["time_s"] * 1e3, h[column] * factor, lw=1.2, label=label)
        for run_dir, h in histories[:1]:
            theory = run_dir / "theory.csv"
            if theory.is_file():
                th = read_probe_csv(theory)
                if column in th:
                    try:
                        label = json.loads((run_dir / "theory.json").read_text()).get("label", "theory")
                    except (OSError, ValueError):
                        label = "theory"
                    ax.plot(th["time_s"] * 1e3, th[column] * factor, ":", color="k", lw=1.4, label=label)
        for ref in refs:
            if ref["column"] == column:
                c = ref["curve"]
                ax.plot(c.t_s * 1e3, c.value * factor, "--", lw=1.0, label=c.label)
        ax.set_xlabel(x_label)
        ax.set_ylabel(f"{column} [{unit}]" if unit else column)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_path)
    plt.close(fig)
    return out_path
