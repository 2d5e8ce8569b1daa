"""Reference curves and the error measures of CASES.md.

- Time histories: relative L2 error on the reference's own time points, over the reference's
  range (or a window), with the simulation interpolated onto them.
- Peaks (`peak`: the sample of largest magnitude, sign kept): relative error of the peak value and
  absolute error of its time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.tables import read_reference_csv


@dataclass(frozen=True)
class Curve:
    t_s: np.ndarray
    value: np.ndarray
    label: str
    source: str

    def window(self, start: float | None, end: float | None) -> "Curve":
        keep = np.ones(self.t_s.size, bool)
        if start is not None:
            keep &= self.t_s >= start
        if end is not None:
            keep &= self.t_s <= end
        return Curve(self.t_s[keep], self.value[keep], self.label, self.source)


def load_curve(path: Path, label: str, time_column: int = 0, value_column: int = 1,
               time_scale_s: float = 1.0, value_scale: float = 1.0) -> Curve:
    data = read_reference_csv(path)
    order = np.argsort(data[:, time_column], kind="stable")
    return Curve(data[order, time_column] * time_scale_s, data[order, value_column] * value_scale,
                 label, str(path))


def relative_l2(sim_t: np.ndarray, sim_v: np.ndarray, ref: Curve) -> float:
    """sqrt(sum (sim - ref)^2 / sum ref^2) on the reference points inside the simulated range (the
    one relative L2 of the package: the summary's errors and `compare` both use it)."""
    inside = (ref.t_s >= sim_t[0]) & (ref.t_s <= sim_t[-1])
    if inside.sum() < 2:
        return float("nan")
    sim_on_ref = np.interp(ref.t_s[inside], sim_t, sim_v)
    ref_v = ref.value[inside]
    norm = np.sum(ref_v ** 2)
    if norm == 0.0:          # e.g. a theory pressure at a point still dry: no relative measure
        return float("nan")
    return float(np.sqrt(np.sum((sim_on_ref - ref_v) ** 2) / norm))


def peak(t: np.ndarray, v: np.ndarray) -> tuple[float, float]:
    """(value, time) of the sample of largest magnitude, its sign kept, NaN left out: the one peak of
    the package (a falling body's velocity peaks at its largest speed, not at its smallest)."""
    i = int(np.nanargmax(np.abs(v)))
    return float(v[i]), float(t[i])


def coverage_note(sim_t: np.ndarray, ref: Curve) -> str | None:
    """Why an error measure is missing or partial: the run's time range against the reference's."""
    t0, t1 = float(ref.t_s[0]), float(ref.t_s[-1])
    if sim_t.size == 0:
        return "the run has no finite sample of this probe"
    if sim_t[-1] < t0:
        return (f"the run ended at t = {sim_t[-1]:.6g} s, before the reference's window "
                f"({t0:.6g} to {t1:.6g} s): no error measured")
    if sim_t[0] > t1:
        return f"the run starts at t = {sim_t[0]:.6g} s, after the reference's window ({t0:.6g} to {t1:.6g} s)"
    inside = (ref.t_s >= sim_t[0]) & (ref.t_s <= sim_t[-1])
    if inside.sum() < 2:
        return (f"the run covers fewer than two of the reference's points ({t0:.6g} to {t1:.6g} s): "
                f"no error measured")
    if np.sum(ref.value[inside] ** 2) == 0.0:
        return "the reference is zero wherever the run overlaps it: no relative error"
    if sim_t[-1] < t1:
        return (f"the run ended at t = {sim_t[-1]:.6g} s, inside the reference's window ({t0:.6g} to "
                f"{t1:.6g} s): errors measured up to there")
    return None


def compare(sim_t: np.ndarray, sim_v: np.ndarray, ref: Curve) -> dict:
    """Every error measure of one probe history against one reference curve."""
    keep = np.isfinite(sim_v)
    sim_t, sim_v = sim_t[keep], sim_v[keep]
    inside = (sim_t >= ref.t_s[0]) & (sim_t <= ref.t_s[-1])
    out = {"reference": ref.label, "file": Path(ref.source).name,
           "window_s": [float(ref.t_s[0]), float(ref.t_s[-1])],
           "relative_l2": relative_l2(sim_t, sim_v, ref)}
    note = coverage_note(sim_t, ref)
    if note:
        out["note"] = note
    if inside.sum() >= 1:
        out["mean_reference"] = float(np.trapezoid(ref.value, ref.t_s) / (ref.t_s[-1] - ref.t_s[0])) \
            if ref.t_s[-1] > ref.t_s[0] else float(ref.value.mean())
        out["mean_simulated"] = float(sim_v[inside].mean())
        ref_peak, ref_peak_t = peak(ref.t_s, ref.value)
        sim_peak, sim_peak_t = peak(sim_t[inside], sim_v[inside])
        out.update({"peak_reference": ref_peak, "peak_simulated": sim_peak,
                    "peak_relative_error": (sim_peak - ref_peak) / ref_peak if ref_peak else float("nan"),
                    "peak_time_reference_s": ref_peak_t, "peak_time_simulated_s": sim_peak_t,
                    "peak_time_error_s": sim_peak_t - ref_peak_t})
    return out
