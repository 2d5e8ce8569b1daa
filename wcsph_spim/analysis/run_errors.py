"""What is computed from a finished run (`run_results`, the one results step the runner calls after
the loop): its errors against the case's reference curves, the case's theory written beside it
(theory.csv / theory.json) with the errors against it, and the surface profiles' envelopes and
self-similar profiles (surface_profile.py). `wcsph-spim theory RUN_DIR` redoes the theory for a run
made before."""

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


def run_results(loaded: LoadedCase, out_dir: Path, end_time_s: float, probes_csv: Path | None) -> dict:
    """The results of a finished run in out_dir, from its files: {"theory": what the theory is,
    "errors": against references, theory and similarity solutions, "surfaces": the profiles}."""
    from .surface_profile import surface_results

    theory, theory_errors = theory_beside_run(loaded, out_dir, end_time_s, probes_csv)
    surfaces, surface_errors = surface_results(loaded, out_dir)
    errors = (reference_errors(loaded, probes_csv) if probes_csv else []) + theory_errors + surface_errors
    return {"theory": theory, "errors": errors, "surfaces": surfaces}
