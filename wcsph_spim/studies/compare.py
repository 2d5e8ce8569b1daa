"""Two finished runs of one case side by side (`wcsph-spim compare RUN_A RUN_B`): particle counts,
wall times, and for every probe column both share, how far run A's history lies from run B's
(relative L2 on B's samples, A interpolated onto them), each run's peak and its time, and each
run's errors against the references. RUN_A is usually the cheaper run (refined), RUN_B the one it
should match (uniform at the fine spacing); VALIDATION.md's refinement rows are made with it."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path


from ..analysis.reference import Curve, peak, relative_l2
from ..errors import CaseError
from ..io.probes_csv import read_probe_csv


@dataclass(frozen=True)
class ColumnComparison:
    column: str
    relative_l2: float                  # || A - B || / || B || over B's samples inside A's time range
    peak_a: float                       # largest |value| of A, with its sign
    peak_time_a_s: float
    peak_b: float
    peak_time_b_s: float
    reference_errors_a: tuple[tuple[str, float], ...]   # (reference label, relative L2) of A's summary
    reference_errors_b: tuple[tuple[str, float], ...]

    @property
    def peak_ratio(self) -> float:
        return self.peak_a / self.peak_b if self.peak_b else float("nan")


def _run(folder: Path) -> tuple[dict, dict]:
    for name in ("summary.json", "probes.csv"):
        if not (folder / name).is_file():
            raise CaseError(f"{folder}: no {name} (not a finished run directory)")
    return json.loads((folder / "summary.json").read_text()), read_probe_csv(folder / "probes.csv")


def _reference_errors(summary: dict, column: str) -> tuple[tuple[str, float], ...]:
    return tuple((e["reference"], e["relative_l2"]) for e in summary.get("errors", [])
                 if e.get("column") == column and e.get("relative_l2") is not None)


def compare_runs(run_a: Path, run_b: Path, columns: list[str] | None = None,
                 window_s: tuple[float, float] | None = None) -> tuple[list[dict], list[ColumnComparison]]:
    """([summary of A, summary of B], one comparison per column); CaseError naming an unknown column."""
    (sa, ha), (sb, hb) = _run(run_a), _run(run_b)
    shared = [c for c in hb if c != "time_s" and c in ha]
    for c in columns or []:
        if c not in shared:
            raise CaseError(f"--column {c}: not a probe column of both runs; they share {shared}")
    ta, tb = ha["time_s"], hb["time_s"]
    keep = (tb >= ta[0]) & (tb <= ta[-1])
    if window_s is not None:
        keep &= (tb >= window_s[0]) & (tb <= window_s[1])
    if not keep.any():
        raise CaseError(f"{run_a} and {run_b}: no common sampled time" + ("" if window_s is None else f" in {window_s}"))
    out = []
    for c in columns or shared:
        a, b = ha[c], hb[c]
        l2 = relative_l2(ta, a, Curve(tb[keep], b[keep], str(run_b), str(run_b)))
        (pa, ta_peak), (pb, tb_peak) = peak(ta, a), peak(tb, b)
        out.append(ColumnComparison(c, l2, pa, ta_peak, pb, tb_peak, _reference_errors(sa, c), _reference_errors(sb, c)))
    return [sa, sb], out


def markdown(run_a: Path, run_b: Path, summaries: list[dict], rows: list[ColumnComparison]) -> str:
    """The comparison as a markdown report: the two runs, then a row per column."""
    lines = ["| run | fluid particles | by spacing [m] | steps | wall [s] |", "|---|---|---|---|---|"]
    for folder, s in zip((run_a, run_b), summaries):
        spacing = ", ".join(f"{n:,} at {d}" for d, n in s.get("fluid_particles_by_spacing_m", {}).items())
        lines.append(f"| {folder} | {s.get('particles', {}).get('fluid', 0):,} | {spacing} | {s.get('steps')} "
                     f"| {s.get('wall_time_s', float('nan')):.1f} |")
    pa = summaries[0].get("particles", {}).get("fluid", 0) / max(summaries[1].get("particles", {}).get("fluid", 0), 1)
    wa = summaries[0].get("wall_time_s", float("nan")) / summaries[1].get("wall_time_s", float("nan"))
    lines += ["", f"A / B: particles {pa:.3f}, wall time {wa:.3f}", "",
              "| column | A vs B relative L2 | peak A (time [ms]) | peak B (time [ms]) | A / B | A vs references | B vs references |",
              "|---|---|---|---|---|---|---|"]
    for r in rows:
        refs = ["; ".join(f"{label[:32]} {l2:.4f}" for label, l2 in errs) or "-"
                for errs in (r.reference_errors_a, r.reference_errors_b)]
        lines.append(f"| {r.column} | {r.relative_l2:.4f} | {r.peak_a:.5g} ({r.peak_time_a_s * 1e3:.3f}) "
                     f"| {r.peak_b:.5g} ({r.peak_time_b_s * 1e3:.3f}) | {r.peak_ratio:.3f} | {refs[0]} | {refs[1]} |")
    return "\n".join(lines) + "\n"
