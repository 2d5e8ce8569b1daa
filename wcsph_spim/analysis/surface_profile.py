"""Surface profiles after a run (docs/NUMERICS-notes.md, 'Surface profiles').

A `surface_profile` probe writes each window's load pressure at every sample (surface_<name>.csv).
From that history:
- the design envelope: each window's largest pressure and the time it came (surface_<name>_envelope.csv);
- with `self_similar`, the mean self-similar profile of an entry at constant speed V: every sample
  of every window in the time window becomes a point Cp = 2 p / (rho V^2) at z / (V t), z the window
  centre's height above the still water level and V t the keel's depth, and the points are averaged
  in bins of z / (V t) (surface_<name>_similarity.csv). Its peak (read from a local quadratic fit
  over a few bins, the noise of single bins left out, then a parabola through the largest fitted bin
  and its two neighbours) is compared with a similarity solution's Cp_max and z_max / (V t).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..io.probes_csv import read_probe_csv
from ..io.tables import read_reference_csv
from ..errors import CaseError


Z_MAX = 2.0      # the profile's top, z / (V t): past the spray root of any deadrise above 5 deg


def similarity_row(path: Path, deadrise_deg: float) -> tuple[float, float]:
    """(Cp_max, z_max / (V t)) of the row of `deadrise_deg` in a file of deadrise_deg, Cp_max, z_max / (V t)."""
    table = read_reference_csv(path)
    match = np.flatnonzero(np.abs(table[:, 0] - deadrise_deg) < 1e-6)
    if match.size == 0:
        raise ValueError(f"{path}: no row for deadrise {deadrise_deg:g} deg (it has {table[:, 0].tolist()})")
    return float(table[match[0], 1]), float(table[match[0], 2])


def _wedge_deadrise(case, probe) -> float | None:
    body = next(b for b in case.bodies if b.name == probe.body)
    return getattr(body.shape, "deadrise_deg", None) if body.shape.kind == "wedge" else None


def check_similarity_reference(loaded, probe) -> None:
    """A self-similar reference that cannot be read is refused before the run, naming the field."""
    ss = probe.self_similar
    if ss is None or ss.reference_file is None:
        return
    index = loaded.case.probes.index(probe)
    field = f"probes.{index} ({probe.name}).self_similar.reference_file"
    deadrise = _wedge_deadrise(loaded.case, probe)
    if deadrise is None:
        raise CaseError(f"{field}: a similarity reference is tabulated by deadrise; body '{probe.body}' is not a wedge")
    path = loaded.directory / ss.reference_file
    if not path.is_file():
        raise CaseError(f"{field}: no such file {path}")
    try:
        similarity_row(path, deadrise)
    except ValueError as exc:
        raise CaseError(f"{field}: {exc}") from None


def envelope(t_s: np.ndarray, pressure: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each window's (column's) largest pressure [Pa] and the time it came [s]."""
    filled = np.where(np.isfinite(pressure), pressure, -np.inf)
    at = np.argmax(filled, axis=0)
    peak = filled[at, np.arange(pressure.shape[1])]
    return np.where(np.isfinite(peak), peak, np.nan), t_s[at]


def running_mean(t_s: np.ndarray, pressure: np.ndarray, width_s: float) -> np.ndarray:
    """Each column's centred running mean over `width_s` [Pa]: at every sample the mean of the
    samples within +-width_s / 2 of it (fewer at the ends of the run; the samples as they are when
    the width is below the sample interval). NaN (a dry window) counts as zero load."""
    filled = np.where(np.isfinite(pressure), pressure, 0.0)
    summed = np.vstack([np.zeros((1, filled.shape[1])), np.cumsum(filled, axis=0)])
    lo = np.searchsorted(t_s, t_s - 0.5 * width_s * (1.0 + 1e-9), side="left")
    hi = np.searchsorted(t_s, t_s + 0.5 * width_s * (1.0 + 1e-9), side="right")
    return (summed[hi] - summed[lo]) / (hi - lo)[:, None]


def filter_time_s(case, probe) -> float:
    """The filtered envelope's running-mean width [s]: the probe's, or 4 dx / c0 at the finest dx."""
    if probe.filter_time_s is not None:
        return probe.filter_time_s
    d = case.discretisation
    dx_min = min([d.dx_m] + [box.dx_m for box in d.refinement])
    return 4.0 * dx_min / case.fluid.sound_speed_m_per_s


def self_similar_profile(pressure: np.ndarray, height_m: np.ndarray, depth_m: np.ndarray, speed_m_per_s: np.ndarray,
                         rho_kg_per_m3: float, bin_width: float,
                         shift: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(bin centres of z / (V t), mean Cp, samples per bin) from pressure[sample, window], each
    window's centre height above the keel and each sample's keel depth and entry speed; `shift`
    moves each sample's z / (V t) before binning (root_following_profile)."""
    z = height_m[None, :] / depth_m[:, None] - 1.0
    if shift is not None:
        z = z + shift[:, None]
    cp = 2.0 * pressure / (rho_kg_per_m3 * speed_m_per_s[:, None] ** 2)
    keep = np.isfinite(cp) & np.isfinite(z) & (z <= Z_MAX)
    z, cp = z[keep], cp[keep]
    lo = math.floor(z.min() / bin_width) * bin_width
    which = np.floor((z - lo) / bin_width + 1e-9).astype(np.int64)
    counts = np.bincount(which)
    sums = np.bincount(which, weights=cp)
    mean = np.divide(sums, counts, out=np.full(counts.size, np.nan), where=counts > 0)
    return lo + (np.arange(counts.size) + 0.5) * bin_width, mean, counts


def root_following_profile(pressure: np.ndarray, height_m: np.ndarray, depth_m: np.ndarray,
                           speed_m_per_s: np.ndarray, rho_kg_per_m3: float, bin_width: float,
                           smooth_windows: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The self-similar profile with each sample placed on its own jet root before the mean: (bin
    centres of z / (V t), mean Cp, samples per bin, the mean root height z* / (V t)). A sample's root
    is where its Cp, after a running mean over `smooth_windows` neighbouring windows (a single
    window's spike is not a root), is largest; its profile is shifted by the distance from there to
    the mean root before the points are binned. Where the root's place jitters by more than the
    peak's width from one sample to the next, the plain mean flattens the peak; this one keeps it (a
    little above it: each sample's own largest value is aligned, noise included)."""
    z = height_m[None, :] / depth_m[:, None] - 1.0
    cp = 2.0 * pressure / (rho_kg_per_m3 * speed_m_per_s[:, None] ** 2)
    k = max(1, int(smooth_windows))
    finite = np.isfinite(cp)
    local = np.apply_along_axis(lambda row: np.convolve(row, np.ones(k) / k, "same"), 1, np.where(finite, cp, 0.0))
    local[~finite] = -np.inf                    # a dry window is never a root
    root_z = z[np.arange(z.shape[0]), np.argmax(local, axis=1)]
    mean_root = float(np.mean(root_z))
    centres, mean, counts = self_similar_profile(pressure, height_m, depth_m, speed_m_per_s, rho_kg_per_m3, bin_width,
                                                 shift=mean_root - root_z)
    return centres, mean, counts, mean_root


def smoothed(cp: np.ndarray, bins: int) -> np.ndarray:
    """The profile after a local quadratic least-squares fit over `bins` bins (Savitzky-Golay,
    order 2: a quadratic's peak is kept), empty bins filled linearly first; as it is for 1 bin."""
    from scipy.signal import savgol_filter

    ok = np.isfinite(cp)
    if bins < 3 or ok.sum() < bins:
        return cp.copy()
    i = np.arange(cp.size)
    filled = np.interp(i, i[ok], cp[ok])
    return np.where(ok, savgol_filter(filled, bins, 2, mode="interp"), np.nan)


def profile_peak(centres: np.ndarray, cp: np.ndarray) -> tuple[float, float]:
    """(peak Cp, its z / (V t)): the vertex of the parabola through the largest bin and its
    neighbours (the bin itself at an end or beside an empty bin)."""
    i = int(np.nanargmax(cp))
    if 0 < i < cp.size - 1 and np.isfinite(cp[i - 1]) and np.isfinite(cp[i + 1]):
        y0, y1, y2 = cp[i - 1], cp[i], cp[i + 1]
        curvature = y0 - 2.0 * y1 + y2
        if curvature < 0.0:
            shift = 0.5 * (y0 - y2) / curvature            # in bins, within +-1/2
            return float(y1 - 0.25 * (y0 - y2) * shift), float(centres[i] + shift * (centres[1] - centres[0]))
    return float(cp[i]), float(centres[i])


def _write_csv(path: Path, header: list[str], columns: list[np.ndarray], comment: str) -> None:
    data = np.column_stack(columns)
    np.savetxt(path, data, delimiter=",", header=comment + "\n" + ",".join(header), comments="# ", fmt="%.8g")


def surface_results(loaded, out_dir: Path) -> tuple[dict, list[dict]]:
    """({probe name: envelope peak and self-similar peak}, errors against the similarity references)
    for every surface_profile probe of the case whose file has samples; writes the envelope and
    similarity CSVs beside it."""
    from ..case.schema import SurfaceProfileProbe

    case = loaded.case
    results, errors = {}, []
    for probe in (p for p in case.probes if isinstance(p, SurfaceProfileProbe)):
        path = out_dir / probe.file_name
        if not path.is_file():
            continue
        with open(path, encoding="utf-8") as fh:
            fh.readline()                     # the header
            sampled = bool(fh.readline())
        if not sampled:
            continue
        history = read_probe_csv(path)
        p = np.column_stack([history[c] for c in probe.profile_columns[: probe.windows]])
        out = _envelope_result(case, probe, history["time_s"], p, out_dir)
        if probe.self_similar is not None:
            out["self_similar"] = _similarity_result(loaded, probe, history, p, out_dir, errors)
        results[probe.name] = out
    return results, errors


def _envelope_result(case, probe, t: np.ndarray, p: np.ndarray, out_dir: Path) -> dict:
    """The design envelope of one probe, raw and filtered: written to its CSV, its peak returned."""
    s, x, y = probe.window_centres_m()
    peak, when = envelope(t, p)
    width = filter_time_s(case, probe)
    peak_f, when_f = envelope(t, running_mean(t, p, width))
    _write_csv(out_dir / f"surface_{probe.name}_envelope.csv",
               ["s_m", "x_m", "y_m", "peak_pressure_Pa", "time_s", "peak_filtered_pressure_Pa", "time_filtered_s"],
               [s, x, y, peak, when, peak_f, when_f],
               f"surface_profile '{probe.name}': each window's largest load pressure over the run and its time "
               f"from first contact, raw and after a centred running mean over {width:.4g} s (filter_time_s); "
               f"s along the stretch from start_m, x, y in {'body' if probe.body else 'undeformed solid'} coordinates")
    best = int(np.nanargmax(peak)) if np.isfinite(peak).any() else 0
    best_f = int(np.nanargmax(peak_f)) if np.isfinite(peak_f).any() else 0
    out = {"file": probe.file_name, "windows": probe.windows, "window_m": probe.length_m / probe.windows,
           "measure": "load", "peak_pressure_Pa": float(peak[best]), "peak_s_m": float(s[best]),
           "peak_x_m": float(x[best]), "peak_y_m": float(y[best]), "peak_time_s": float(when[best]),
           "filter_time_s": width, "peak_filtered_pressure_Pa": float(peak_f[best_f]),
           "peak_filtered_s_m": float(s[best_f]), "peak_filtered_time_s": float(when_f[best_f])}
    interval = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    if interval and width < 2.0 * interval:
        out["filter_note"] = (f"filter_time_s {width:.3g} s is shorter than two sample intervals ({interval:.3g} s): "
                              f"the filtered envelope is the raw one; sample more often (output.probe_interval_s)")
    return out


def _similarity_result(loaded, probe, history: dict, p: np.ndarray, out_dir: Path, errors: list) -> dict:
    """The mean self-similar profile of one probe, plain and root-following: written to their CSVs,
    their peaks returned, and their errors against the similarity reference appended to `errors`."""
    case, ss, t = loaded.case, probe.self_similar, history["time_s"]
    _, _, y = probe.window_centres_m()
    body = next(b for b in case.bodies if b.name == probe.body)
    keel_y = min(v[1] for v in body.body_vertices())
    inside = (t >= ss.window_s[0]) & (t <= ss.window_s[1]) & (history["keel_depth_m"] > 0.0)
    speed = history["entry_speed_m_per_s"][inside]
    similarity = {"window_s": list(ss.window_s), "samples": int(inside.sum())}
    if inside.sum() == 0:
        return similarity
    depth, rho = history["keel_depth_m"][inside], case.fluid.density_kg_per_m3
    centres, cp, counts = self_similar_profile(p[inside], y - keel_y, depth, speed, rho, ss.bin_width)
    fitted = smoothed(cp, ss.smoothing_bins)
    _write_csv(out_dir / f"surface_{probe.name}_similarity.csv", ["z_over_Vt", "Cp", "Cp_fitted", "samples"],
               [centres, cp, fitted, counts], f"surface_profile '{probe.name}': mean self-similar profile "
               f"over {ss.window_s[0]:g}-{ss.window_s[1]:g} s from first contact; Cp = 2 p / (rho V^2), "
               f"z above the still water level over the keel depth V t (the keel at -1); Cp_fitted: "
               f"a local quadratic fit over {ss.smoothing_bins} bins, which the peak is read from")
    cp_peak, z_peak = profile_peak(centres, fitted)
    spread = float(np.ptp(speed) / np.mean(speed))
    similarity.update(peak_cp=cp_peak, peak_z_over_Vt=z_peak, entry_speed_spread=spread)
    r_centres, r_cp, r_counts, root = root_following_profile(p[inside], y - keel_y, depth, speed, rho, ss.bin_width)
    r_fitted = smoothed(r_cp, ss.smoothing_bins)
    _write_csv(out_dir / f"surface_{probe.name}_similarity_root.csv",
               ["z_over_Vt", "Cp", "Cp_fitted", "samples"], [r_centres, r_cp, r_fitted, r_counts],
               f"surface_profile '{probe.name}': the self-similar profile with each sample placed on its "
               f"own jet root (its largest Cp over 3 windows) before the mean; the mean root at z / (V t) "
               f"= {root:.4f}")
    r_peak, r_z = profile_peak(r_centres, r_fitted)
    similarity["root_following"] = {"peak_cp": r_peak, "peak_z_over_Vt": r_z, "mean_root_z_over_Vt": root,
                                    "file": f"surface_{probe.name}_similarity_root.csv"}
    if ss.reference_file is not None:
        ref_cp, ref_z = similarity_row(loaded.directory / ss.reference_file, _wedge_deadrise(case, probe))
        entry = {"column": f"surface {probe.name}: self-similar Cp peak", "reference": ss.reference_label,
                 "file": Path(ss.reference_file).name, "window_s": list(ss.window_s),
                 "peak_reference": ref_cp, "peak_simulated": cp_peak, "peak_relative_error": (cp_peak - ref_cp) / ref_cp,
                 "height_reference": ref_z, "height_simulated": z_peak, "height_relative_error": (z_peak - ref_z) / ref_z}
        if spread > 0.01:
            entry["note"] = (f"the entry speed varied by {spread:.1%} over the window: the profile is "
                             f"self-similar only at constant speed")
        errors.append(entry)
        errors.append({**entry, "column": f"surface {probe.name}: root-following self-similar Cp peak",
                       "peak_simulated": r_peak, "peak_relative_error": (r_peak - ref_cp) / ref_cp,
                       "height_simulated": r_z, "height_relative_error": (r_z - ref_z) / ref_z})
        similarity["reference"] = {"label": ss.reference_label, "peak_cp": ref_cp, "peak_z_over_Vt": ref_z}
    return similarity
