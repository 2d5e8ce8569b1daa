"""`wcsph-spim stability`: a built-in matrix of short, stiff and extreme scenarios derived from the
shipped cases, each run through the normal driver, one table row each.

Outcomes: `stable`; `caught: <cause>` (a guard stopped it, exit 3 in a normal run); `refused: <reason>`
(validation said no before anything ran). Anything else, an exception or non-finite probes in a run
that says it completed, is `UNCAUGHT` and makes the command fail.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..case.loader import load_case
from ..io.probes_csv import read_probe_csv
from ..errors import CaseError
from ..runner import run_case

E_ALU = 67.5e9
BASE_WINDOW_S = 5e-4


@dataclass
class Scenario:
    name: str
    change: str
    case: str                                   # shipped case file name
    edits: dict = field(default_factory=dict)   # dotted path -> value, on the parsed case
    compare_rigid: bool = False                 # also run the rigid body of the same geometry


def _elastic(name: str, change: str, edits: dict | None = None, **kw) -> Scenario:
    base = {"discretisation.dx_m": 0.02, "time.end_time_s": BASE_WINDOW_S, "output.field_interval_s": None,
            "output.probe_interval_s": 1e-5}
    return Scenario(name, change, "scolan_wedge.yaml", {**base, **(edits or {})}, **kw)


def scenarios() -> list[Scenario]:
    """The matrix of issue 7 on case 3 (coarse dx = 0.02 m, first 0.5 ms unless said)."""
    out = [_elastic("baseline", "scolan_wedge at dx = 0.02 m, 0.5 ms"),
           _elastic("stiff_E10", "E x 10 (675 GPa)", {"solids.0.material.youngs_modulus_Pa": 10 * E_ALU}),
           _elastic("stiff_E100", "E x 100", {"solids.0.material.youngs_modulus_Pa": 100 * E_ALU}),
           # nodes on the fluid lattice, as the rigid shell's dummies are: the comparison then isolates the
           # coupling; with the case's 5 mm nodes (a 4x finer wall) the impulse reads +7.8 % (VALIDATION.md)
           _elastic("near_rigid_E1000", "E x 1000, nodes on the fluid lattice, against the rigid wedge of the "
                    "same outline", {"solids.0.material.youngs_modulus_Pa": 1000 * E_ALU,
                                     "solids.0.mesh.node_spacing_m": None}, compare_rigid=True),
           _elastic("soft_E_over_100", "E / 100 (675 MPa), large deflection, 2 ms",
                    {"solids.0.material.youngs_modulus_Pa": E_ALU / 100, "time.end_time_s": 2e-3}),
           _elastic("light_rho100", "solid density 100 kg/m^3 (added-mass ratio ~ 70)",
                    {"solids.0.material.density_kg_per_m3": 100.0}),
           _elastic("heavy_rho8000", "solid density 8000 kg/m^3",
                    {"solids.0.material.density_kg_per_m3": 8000.0})]
    for v, c0 in ((60.0, 3000.0), (100.0, 5000.0)):
        out.append(_elastic(f"speed_{v:g}", f"entry at {v:g} m/s, c0 = {c0:g} m/s, window x 30/{v:g}",
                            {"solids.0.carrier_velocity_m_per_s": [0.0, -v], "fluid.sound_speed_m_per_s": c0,
                             "fluid.expected_max_speed_m_per_s": 0.5 * math.pi * v / math.tan(math.radians(10.0)),
                             "time.end_time_s": BASE_WINDOW_S * 30.0 / v}))
    out.append(_elastic("low_c0", "c0 = 300 m/s at 30 m/s (not weakly compressible: must warn)",
                        {"fluid.sound_speed_m_per_s": 300.0}))
    out.append(_elastic("fixed_dt_too_large", "fixed dt = 6e-5 s, 4 x the acoustic limit h/(c0 + v) = 1.5e-5 s "
                        "(samples every 1e-4 s, so the step is not cut to the sample interval)",
                        {"time.fixed_dt_s": 6e-5, "output.probe_interval_s": 1e-4}))
    return out


def _set(data: dict, dotted: str, value) -> None:
    keys = dotted.split(".")
    node = data
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    node[int(keys[-1]) if isinstance(node, list) else keys[-1]] = value


def _write_case(source: Path, edits: dict, target: Path) -> Path:
    data = yaml.safe_load(source.read_text())
    data.pop("references", None)                # scenarios are compared with each other, not the papers
    data["theory"] = {"enabled": False}
    solid = data.get("solids", [{}])[0].get("name")
    if solid:
        data["probes"] = data.get("probes", []) + [{"kind": "solid_energy", "name": "energy", "solid": solid}]
    for k, v in edits.items():
        _set(data, k, copy.deepcopy(v))
    target.mkdir(parents=True, exist_ok=True)
    path = target / "scenario.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _rigid_counterpart(source: Path, edits: dict, target: Path) -> Path:
    """The elastic wedge's outline as a rigid body moving at the carrier's velocity."""
    data = yaml.safe_load(source.read_text())
    solid = data["solids"][0]
    mesh = solid["mesh"]
    beta = math.radians(mesh["deadrise_deg"])
    data["bodies"] = [{"name": "wedge", "motion": {"kind": "prescribed", "velocity_m_per_s": solid["carrier_velocity_m_per_s"]},
                       "shape": {"kind": "wedge", "deadrise_deg": mesh["deadrise_deg"],
                                 "breadth_m": 2.0 * mesh["plate_length_m"] * math.cos(beta),
                                 "side_height_m": mesh["thickness_m"]}}]
    data["solids"] = []
    data["probes"] = [{"kind": "body_pressure", "name": "A", "body": "wedge", "x_m": 0.0, "y_m": 0.0},
                      {"kind": "impulse", "name": "I", "target": "wedge"}]
    data.pop("references", None)
    data["theory"] = {"enabled": False}
    for k, v in edits.items():
        if not k.startswith("solids."):
            _set(data, k, copy.deepcopy(v))
    target.mkdir(parents=True, exist_ok=True)
    path = target / "rigid.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def energy_balance_error(history: dict) -> float | None:
    """|kinetic + strain - (initial kinetic + external work + support work)| at the end, over the
    largest energy exchanged during the run."""
    keys = [f"energy_{k}_J_per_m" for k in ("kinetic", "strain", "external_work", "support_work")]
    if not all(k in history for k in keys):
        return None
    ke, se, we, ws = (history[k] for k in keys)
    residual = ke + se - ke[0] - we - ws
    scale = float(np.max(np.abs(we) + np.abs(ws) + se))
    return float(abs(residual[-1]) / scale) if scale > 0 else None


def _short(warning: str, case) -> str:
    if warning.startswith("fluid.sound_speed_m_per_s"):
        return f"c0 = {case.fluid.sound_speed_m_per_s / case.expected_max_speed():.2g} x the largest expected speed"
    if warning.startswith("time.fixed_dt_s"):
        return "fixed dt above h/(c0 + v)"
    return warning.split(":")[0]


def _window_mean(history: dict, column: str, start: float, end: float) -> float:
    t = history["time_s"]
    keep = (t >= start) & (t <= end)
    return float(np.mean(history[column][keep]))


def run_scenario(sc: Scenario, cases_dir: Path, out_dir: Path) -> dict:
    row = {"scenario": sc.name, "change": sc.change}
    started = time.perf_counter()
    try:
        loaded = load_case(_write_case(cases_dir / sc.case, sc.edits, out_dir / sc.name))
    except CaseError as exc:
        return {**row, "outcome": f"refused: {str(exc).splitlines()[-1].strip()}", "wall_time_s": 0.0}
    row["warnings"] = list(loaded.warnings)
    try:
        s = run_case(loaded, out_dir / sc.name, overwrite=True).summary   # the matrix owns its folders
    except Exception as exc:     # noqa: BLE001 - the command's job is to report it
        return {**row, "outcome": f"UNCAUGHT: {type(exc).__name__}: {exc}",
                "wall_time_s": time.perf_counter() - started}
    history = read_probe_csv(out_dir / sc.name / "probes.csv")
    solid = (s.get("solids") or [{}])[0]
    outcome = "stable" if s["status"] == "completed" else f"caught: {s['cause']} at step {s['steps']}"
    if loaded.warnings:
        outcome += " (warned: " + "; ".join(_short(w, loaded.case) for w in loaded.warnings) + ")"
    if s["status"] == "completed" and not all(np.all(np.isfinite(v)) for v in history.values()):
        outcome = "UNCAUGHT: non-finite probe values in a completed run"
    row.update({"outcome": outcome, "message": s.get("message"), "simulated_time_s": s["simulated_time_s"],
                "max_density_deviation": s.get("max_density_deviation"),
                "energy_balance_error": energy_balance_error(history),
                "wall_penetrations": s.get("wall_penetrations"), "min_det_F": solid.get("min_det_F"),
                "max_solid_substeps": solid.get("max_substeps_per_step"),
                "wall_time_s": time.perf_counter() - started})
    if sc.compare_rigid and s["status"] == "completed":
        rigid = run_case(load_case(_rigid_counterpart(cases_dir / sc.case, sc.edits, out_dir / sc.name)),
                         out_dir / sc.name / "rigid", overwrite=True).summary
        if rigid["status"] == "completed":
            rh = read_probe_csv(out_dir / sc.name / "rigid" / "probes.csv")
            # the vertical impulse of the fluid on the body over the window: momentum-exact on both sides
            elastic_impulse = s["solids"][0]["impulse_from_fluid_N_s_per_m"][1]
            rigid_impulse = float(rh["I_impulse_y_N_s_per_m"][-1])
            row["rigid_difference"] = elastic_impulse / rigid_impulse - 1.0
            window = (0.2e-3, sc.edits.get("time.end_time_s", BASE_WINDOW_S))
            row["change"] += (f": vertical impulse {elastic_impulse:.1f} vs rigid {rigid_impulse:.1f} N s/m "
                              f"({100 * row['rigid_difference']:+.1f} %); keel pressure 0.2-0.5 ms "
                              f"{_window_mean(history, 'A_pressure_Pa', *window) / 1e6:.2f} vs "
                              f"{_window_mean(rh, 'A_pressure_Pa', *window) / 1e6:.2f} MPa")
        else:
            row["rigid_difference"] = None
            row["change"] += f" (the rigid run stopped: {rigid['cause']})"
    return row


COLUMNS = [("scenario", "scenario"), ("change", "what was changed"), ("outcome", "outcome"),
           ("max_density_deviation", "max abs(rho-rho0)/rho0"), ("energy_balance_error", "energy balance error"),
           ("wall_penetrations", "penetrations"), ("min_det_F", "smallest det F"),
           ("max_solid_substeps", "solid substeps / fluid step"), ("wall_time_s", "wall [s]")]


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v).replace("|", "/")


def write_tables(rows: list[dict], out_dir: Path) -> tuple[Path, Path]:
    import csv

    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = out_dir / "stability.csv", out_dir / "stability.md"
    with open(csv_path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow([c for c, _ in COLUMNS] + ["rigid_difference", "message"])
        for r in rows:
            w.writerow([r.get(c) for c, _ in COLUMNS] + [r.get("rigid_difference"), r.get("message")])
    lines = ["| " + " | ".join(h for _, h in COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(r.get(c)) for c, _ in COLUMNS) + " |" for r in rows]
    md_path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return csv_path, md_path


def failures(rows: list[dict], rigid_tolerance: float = 0.05) -> list[str]:
    out = [f"{r['scenario']}: {r['outcome']}" for r in rows if r["outcome"].startswith("UNCAUGHT")]
    for r in rows:
        if "rigid_difference" in r and (r["rigid_difference"] is None or abs(r["rigid_difference"]) > rigid_tolerance):
            out.append(f"{r['scenario']}: impulse differs from the rigid wedge's by "
                       f"{_fmt(r['rigid_difference'])} (allowed {rigid_tolerance:g})")
        if r["scenario"] == "low_c0" and not any("sound_speed" in w for w in r.get("warnings", [])):
            out.append("low_c0: no warning about the sound speed")
    return out
