"""A finished run's errors: against the case's reference curves, and against the case's theory
(written beside the run as theory.csv / theory.json). Used by the runner at the end of every run
and by `wcsph-spim theory RUN_DIR` for a run made before."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..case.loader import LoadedCase
from ..errors import NoTheory
from ..io.probes_csv import read_probe_csv
from .reference import Curve, compare, load_curve


def reference_errors(loaded: LoadedCase, probes_csv: Path) -> list[dict]:
    case = loaded.case
    if not case.references:
        return []
    history = read_probe_csv(probes_csv)
    out = []
    for ref in case.references:
        curve = load_curve(loaded.directory / ref.file, ref.label, ref.time_column, ref.value_column,
                           ref.time_scale_s, ref.value_scale)
        if ref.window_s is not None:
            curve = curve.window(*ref.window_s)
        result = compare(history["time_s"], history[ref.column], curve)
        out.append({"column": ref.column, **result})
    return out


def theory_beside_run(loaded: LoadedCase, out_dir: Path, end_time_s: float, probes_csv: Path | None) -> tuple[dict, list[dict]]:
    """The case's theory (HYDROELASTIC.md or rigid-wedge theory) written as theory.csv/json beside
    the run, and the run's errors against it on the theory's own time range."""
    from .hydroelastic import theory_for_case

    try:
        result = theory_for_case(loaded.case, end_time_s)
    except NoTheory as exc:
        return {"available": False, "reason": str(exc)}, []
    result.write(out_dir)
    label = result.info.get("label", result.model)
    errors = []
    if probes_csv is not None:
        history = read_probe_csv(probes_csv)
        t = result.columns["time_s"]
        for column, values in result.columns.items():
            if column == "time_s" or column not in history:
                continue
            keep = np.isfinite(values)
            curve = Curve(t[keep], values[keep], label, str(out_dir / "theory.csv"))
            errors.append({"column": column, "source": "theory", **compare(history["time_s"], history[column], curve)})
    return {"available": True, "model": result.model, "label": label, "file": "theory.csv",
            "stop_time_s": result.info.get("stop_time_s"), "stop_reason": result.info.get("stop_reason")}, errors
