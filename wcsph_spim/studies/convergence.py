"""Error against run time: a sweep over dx and time-step policy, each combination a normal run.

Every run lives in its own folder under the sweep folder; a run whose summary says `completed` for
the same case and overrides is not run again, so a stopped sweep picks up where it stopped. The
table (`convergence.csv`, `convergence.md`) has, per run, dx, the step policy, sizes, steps, wall
time, throughput and every error of the run summary; then, per error measure and step policy, the
observed order between successive dx and a Richardson estimate of the peak value from three dx.
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..case.loader import load_case
from ..runner import run_case


@dataclass(frozen=True)
class SweepRun:
    case_file: str
    dx_m: float
    policy: str                 # "cfl=0.25" or "dt=2e-07"
    overrides: tuple[str, ...]
    folder: str
    # the case fields the swept spacing sets: dx, or the fine spacing of every refinement box
    spacing_fields: tuple[str, ...] = ("discretisation.dx_m",)

    @property
    def all_overrides(self) -> list[str]:
        kind, value = self.policy.split("=")
        step = [f"time.cfl={value}", "time.fixed_dt_s=null"] if kind == "cfl" else [f"time.fixed_dt_s={value}"]
        return list(self.overrides) + [f"{f}={self.dx_m}" for f in self.spacing_fields] + step


def refinement_fields(n_boxes: int) -> tuple[str, ...]:
    """The fields a sweep of the fine spacing sets: every refinement box's dx_m."""
    return tuple(f"discretisation.refinement.{i}.dx_m" for i in range(n_boxes))


def plan(case_file: Path, dxs: list[float], cfls: list[float], dts: list[float], overrides: list[str],
         out_dir: Path, spacing_fields: tuple[str, ...] = ("discretisation.dx_m",)) -> list[SweepRun]:
    """One run per spacing and step policy; `spacing_fields` from `refinement_fields` sweeps the
    refinement boxes' fine spacing (folders fine<dx>_...) with the case's dx kept."""
    policies = [f"cfl={c:g}" for c in cfls] + [f"dt={d:g}" for d in dts]
    if not policies:
        policies = ["cfl=0.25"]
    prefix = "dx" if spacing_fields == ("discretisation.dx_m",) else "fine"
    return [SweepRun(str(case_file), dx, pol, tuple(overrides),
                     str(out_dir / f"{prefix}{dx:g}_{pol.replace('=', '')}"), tuple(spacing_fields))
            for dx in sorted(dxs, reverse=True) for pol in policies]


def is_done(run: SweepRun) -> bool:
    path = Path(run.folder) / "summary.json"
    if not path.is_file():
        return False
    try:
        s = json.loads(path.read_text())
    except ValueError:
        return False
    return s.get("status") == "completed" and s.get("overrides") == run.all_overrides


def execute(run: SweepRun, threads: int | None = None) -> dict:
    """Run one combination (in this process); returns its summary. Safe to call in a worker."""
    if threads:
        import numba
        numba.set_num_threads(threads)

    loaded = load_case(run.case_file, run.all_overrides)
    return run_case(loaded, Path(run.folder), overwrite=True).summary   # unfinished: is_done said so


def _pool_worker(args):
    run, threads = args
    return execute(run, threads)


def run_sweep(runs: list[SweepRun], jobs: int = 1, scheduler: str | None = None, log=print) -> list[dict]:
    todo = [r for r in runs if not is_done(r)]
    for r in runs:
        if r not in todo:
            log(f"skip {r.folder}: already completed")
    if scheduler:
        from dask.distributed import Client   # optional extra: pip install 'wcsph-spim[dask]'

        with Client(scheduler) as client:
            futures = client.map(execute, todo, pure=False)
            for r, f in zip(todo, futures):
                f.result()
                log(f"done {r.folder}")
    elif jobs > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        threads = max(1, (os.cpu_count() or 1) // jobs)
        # spawn, not fork: a forked child of a process whose OpenMP threads are running can die
        with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            for r, _ in zip(todo, pool.map(_pool_worker, [(r, threads) for r in todo])):
                log(f"done {r.folder}")
    else:
        for r in todo:
            execute(r)
            log(f"done {r.folder}")
    return [json.loads((Path(r.folder) / "summary.json").read_text()) for r in runs]


def observed_order(h: np.ndarray, e: np.ndarray) -> np.ndarray:
    """p_i = log(e_i / e_{i+1}) / log(h_i / h_{i+1}) between successive resolutions (h descending)."""
    h, e = np.asarray(h, float), np.asarray(e, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


def richardson(h: np.ndarray, f: np.ndarray) -> float:
    """Extrapolated value from the three finest resolutions (constant or varying ratio): the order
    from f's differences, then f_fine + (f_fine - f_mid)/(r^p - 1). NaN without three values, without
    monotone convergence, or with differences that grow (a negative order: not yet asymptotic)."""
    if len(f) < 3:
        return float("nan")
    (h1, h2, h3), (f1, f2, f3) = h[-3:], f[-3:]
    d1, d2 = f1 - f2, f2 - f3
    if d1 == 0 or d2 == 0 or d1 * d2 < 0 or abs(d2) >= abs(d1):
        return float("nan")          # not converging, or differences that grow: no asymptotic order
    r = h2 / h3
    p = math.log(abs(d1 / d2)) / math.log(h1 / h2)
    return float(f3 + (f3 - f2) / (r ** p - 1.0))


def peak_convergence(h: np.ndarray, summaries: list[dict], idx: list[int], key: str) -> str:
    """Observed order of a peak's error against its exact value between successive dx, and the
    Richardson estimate: from three dx by their differences; where those do not give an order (two
    dx, or differences that grow), from the two finest at an assumed first order (the order of the
    error against the exact value would return the exact value itself)."""
    found = [next((e for e in summaries[i].get("errors", []) if _error_key(e) == key), {}) for i in idx]
    peaks = np.array([e.get("peak_simulated", np.nan) for e in found], float)
    exact = np.array([e.get("peak_reference", np.nan) for e in found], float)
    orders = observed_order(h, np.abs(peaks - exact))
    text = "observed order of the peak error between successive dx: " + ", ".join(f"{p:.2f}" for p in orders)
    if len(peaks) >= 3 and np.isfinite(richardson(h, peaks)):
        return text + f"; Richardson peak estimate {richardson(h, peaks):.4g} (three finest dx); exact {exact[-1]:.4g}"
    if len(peaks) >= 3:
        text += "; the three finest dx are not yet in the asymptotic range (their differences grow)"
    if len(peaks) >= 2:              # the order is not known from the runs: first order assumed, and said
        r = h[-2] / h[-1]
        text += (f"; Richardson peak estimate {peaks[-1] + (peaks[-1] - peaks[-2]) / (r - 1.0):.4g} from the two "
                 f"finest dx at an assumed first order")
    return text + f"; exact {exact[-1]:.4g}"


def _error_key(e: dict) -> str:
    return f"{e['column']} vs {e['reference']}"


def tabulate(summaries: list[dict], runs: list[SweepRun]) -> tuple[list[str], list[list], list[str]]:
    """(header, rows, notes): one row per run; notes hold observed orders and Richardson estimates."""
    keys = []
    for s in summaries:
        for e in s.get("errors", []):
            if _error_key(e) not in keys:
                keys.append(_error_key(e))
    heights = [k for k in keys if any("height_relative_error" in e for s in summaries for e in s.get("errors", [])
                                      if _error_key(e) == k)]       # a profile peak's height (surface_profile)
    fine = bool(runs) and runs[0].spacing_fields != ("discretisation.dx_m",)
    header = ["fine_dx_m" if fine else "dx_m", "step_policy", "fluid_particles", "fluid_particles_by_spacing_m",
              "solid_nodes", "steps", "wall_time_s", "particle_steps_per_s"] \
        + [f"{k} [relative L2]" for k in keys] + [f"{k} [peak error]" for k in keys] \
        + [f"{k} [height error]" for k in heights]
    rows = []
    for s, r in zip(summaries, runs):
        errs = {_error_key(e): e for e in s.get("errors", [])}
        nodes = sum(x["nodes"] for x in s.get("solids", []))
        levels = " ".join(f"{n}@{dx}" for dx, n in s.get("fluid_particles_by_spacing_m", {}).items())
        rows.append([r.dx_m, r.policy, s.get("particles", {}).get("fluid", 0), levels, nodes, s["steps"],
                     round(s["wall_time_s"], 3), s.get("particle_steps_per_s")]
                    + [errs.get(k, {}).get("relative_l2") for k in keys]
                    + [errs.get(k, {}).get("peak_relative_error") for k in keys]
                    + [errs.get(k, {}).get("height_relative_error") for k in heights])
    notes = []
    for policy in sorted({r.policy for r in runs}):
        idx = [i for i, r in enumerate(runs) if r.policy == policy]
        if len(idx) < 2:
            continue
        h = np.array([runs[i].dx_m for i in idx])
        for k in keys:
            l2 = np.array([(rows[i][header.index(f"{k} [relative L2]")] or np.nan) for i in idx], float)
            peaks = [next((e.get("peak_simulated") for e in summaries[i].get("errors", []) if _error_key(e) == k), None)
                     for i in idx]
            if np.isfinite(l2).any():
                orders = ", ".join(f"{p:.2f}" for p in observed_order(h, l2))
                line = f"{policy}, {k}: observed order of the relative L2 between successive dx: {orders}"
                if all(p is not None for p in peaks):
                    line += f"; Richardson peak estimate {richardson(h, np.array(peaks, float)):.4g}"
            else:                        # a peak against an exact value (a similarity solution's)
                line = f"{policy}, {k}: " + peak_convergence(h, summaries, idx, k)
            notes.append(line)
    return header, rows, notes


def write_tables(out_dir: Path, header: list[str], rows: list[list], notes: list[str]) -> None:
    with open(out_dir / "convergence.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)

    def fmt(v):
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return ""
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    text = "# Convergence\n\n" + "\n".join(lines) + "\n\n" + "\n".join(f"- {n}" for n in notes) + "\n"
    (out_dir / "convergence.md").write_text(text, encoding="utf-8")


def plot_error_vs_runtime(out_dir: Path, header: list[str], rows: list[list]) -> Path:
    """Error (log) against wall time (log): a colour per probe, a marker and line style per
    reference, each run named once at the top at its wall time."""
    import textwrap

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.transforms import blended_transform_factory

    fig, ax = plt.subplots(figsize=(9, 6), dpi=100)
    wall = np.array([r[header.index("wall_time_s")] for r in rows], float)
    # "<probe column> vs <reference label> [relative L2]" -> (column index, probe, reference)
    columns = [(j, *name.removesuffix(" [relative L2]").split(" vs ", 1)) for j, name in enumerate(header)
               if name.endswith("[relative L2]")]
    probes = list(dict.fromkeys(probe for _, probe, _ in columns))
    refs = list(dict.fromkeys(ref for _, _, ref in columns))
    colours = plt.get_cmap("tab10").colors
    styles = [("o", "-"), ("s", "--"), ("^", ":"), ("D", "-."), ("v", (0, (5, 1))), ("P", (0, (1, 1)))]
    for j, probe, ref in columns:
        err = np.array([np.nan if r[j] is None else r[j] for r in rows], float)
        ok = np.isfinite(err) & (err > 0)
        if not ok.any():
            continue
        order = np.argsort(wall[ok])
        marker, style = styles[refs.index(ref) % len(styles)]
        label = textwrap.shorten(f"{probe} vs {ref}", 70, placeholder=" ...")
        ax.loglog(wall[ok][order], err[ok][order], marker=marker, linestyle=style,
                  color=colours[probes.index(probe) % len(colours)], label=label)
    top = blended_transform_factory(ax.transData, ax.transAxes)
    for r, w_ in zip(rows, wall):
        if np.isfinite(w_) and w_ > 0:
            ax.axvline(w_, color="0.85", linewidth=0.8, zorder=0)
            ax.text(w_, 1.01, f"{header[0].removesuffix('_m').replace('_', ' ')}={r[0]:g}\n{r[1]}", transform=top, fontsize=7, ha="center", va="bottom")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("relative L2 error [-]")
    ax.grid(alpha=0.3, which="both")
    if ax.get_legend_handles_labels()[0]:       # no curve has an error to show: no legend (and no warning)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)
    else:
        ax.text(0.5, 0.5, "no error against a reference in these runs", transform=ax.transAxes, ha="center")
    fig.subplots_adjust(left=0.09, right=0.97, top=0.9, bottom=0.3)
    path = out_dir / "error_vs_runtime.png"
    fig.savefig(path)
    plt.close(fig)
    return path
