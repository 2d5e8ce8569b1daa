"""The theory that fits a case, with the same probe columns as a run of it.

- An elastic wedge (`wedge_plates` mesh) on a carrier moving straight down: the symmetric
  hydroelastic Wagner model; an elastic `plate` inclined to the water: the one-sided panel model
  (docs/HYDROELASTIC.md). Deflection probes on the solid give `<probe>_deflection_m` (sign
  from the probe's direction), surface pressure probes `<probe>_pressure_Pa` in the chosen form
  (and all three forms as `<probe>_pressure_{outer,gw,composite}_Pa`).
- A rigid wedge body (constant velocity or free fall): the generalized Wagner curves of
  `analysis/slamming_theory.py` in its `body_motion` probe columns (and Wagner, von Karman forces);
  heeled, at a constant downward velocity: generalized Wagner theory for unequal faces
  (`analysis/asymmetric_wagner.py`), forces and the moment about the outline's centroid.
`NoTheory` says why a case has none.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...case.schema import Case
from ...io.atomic import write_text_atomic
from .. import slamming_theory as st
from ..asymmetric_wagner import AsymmetricWedgeEntry
from ...case.body_schema import polygon_mass_properties
from .load_forms import gw_load_correction
from .model import Solution, default_step_s, solve
from .modes import Strip, dry_modes
from .operators import OneSidedPanel, SymmetricWedge
from ...errors import NoTheory


@dataclass
class TheoryResult:
    model: str
    columns: dict[str, np.ndarray]          # time_s first
    info: dict = field(default_factory=dict)

    def write(self, out_dir: Path, stem: str = "theory") -> tuple[Path, Path]:
        out_dir.mkdir(parents=True, exist_ok=True)
        names = list(self.columns)
        data = np.column_stack([self.columns[n] for n in names])
        lines = [",".join(names)] + [",".join(f"{v:.10g}" for v in row) for row in data]
        csv, js = out_dir / f"{stem}.csv", out_dir / f"{stem}.json"
        write_text_atomic(csv, "\n".join(lines) + "\n")
        write_text_atomic(js, json.dumps({"model": self.model, **self.info}, indent=2) + "\n")
        return csv, js


def _end_of(name: str, kind: str) -> int | None:
    """Which end of the plate (0: s = 0, keel / lower edge; 1: s = L) a support's node set is at."""
    if kind == "wedge_plates":
        if name in ("keel", "keel_band"):
            return 0
        if name in ("chine", "chine_band"):
            return 1
        for plate, keel_side in (("right_", "left_"), ("left_", "right_")):   # each plate's own sets
            if name.startswith(plate):
                rest = name[len(plate):]
                return 0 if rest.startswith(keel_side) else 1 if rest.startswith(("left_", "right_")) else None
        return None
    return 0 if name.startswith("left_") else 1 if name.startswith("right_") else None


def _end_conditions(solid, kind: str, reversed_: bool) -> tuple[str, str]:
    """'C' / 'S' / 'F' at (s = 0, s = L) from the supports' node sets; a single node (`*_mid`) or
    a `pinned` support holds the deflection only."""
    ends = ["F", "F"]
    for sup in solid.supports:
        end = _end_of(sup.nodes, kind)
        if end is None or sup.nodes.endswith(("face", "all")):
            raise NoTheory(f"solid '{solid.name}': support on node set '{sup.nodes}' is not an end of the plate")
        if reversed_:
            end = 1 - end
        ends[end] = "S" if sup.kind == "pinned" or sup.nodes.endswith("_mid") else "C"
    return ends[0], ends[1]


def _elastic_geometry(solid):
    """(model class, deadrise [deg], span, thickness, origin of s, tangent, s-reversed) of a solid."""
    mesh = solid.mesh
    if mesh.kind == "wedge_plates":
        return SymmetricWedge, mesh.deadrise_deg, mesh.plate_length_m, mesh.thickness_m, np.array(mesh.keel_m), False
    if mesh.kind == "plate":
        inc = mesh.inclination_deg
        if not 0.5 <= abs(inc) <= 60.0:
            raise NoTheory(f"solid '{solid.name}': a plate inclined {inc} deg (the panel model needs 0.5-60 deg)")
        return OneSidedPanel, abs(inc), mesh.length_m, mesh.thickness_m, np.array(mesh.origin_m), inc < 0.0
    raise NoTheory(f"solid '{solid.name}': a '{mesh.kind}' mesh (the theory knows wedge_plates and plate)")


@dataclass
class ElasticModel:
    """The hydroelastic solution for a case's elastic solid, with the geometry it was set up on."""

    solution: Solution              # its ops carry the model class and the dry modes
    deadrise_deg: float
    span_m: float
    origin_m: np.ndarray            # where the arc length s along the plate starts (keel / lower edge)
    reversed_: bool                 # s runs against the plate's own direction
    ends: tuple[str, str]


def elastic_model(case: Case, end_time_s: float | None = None) -> ElasticModel:
    """Solve the case's elastic solid with the hydroelastic Wagner model (case.theory's options)."""
    if case.fluid is None or not case.solids:
        raise NoTheory("no elastic solid in water")
    solid = case.solids[0]
    vx, vy = solid.carrier_velocity_m_per_s
    if abs(vx) > 1e-12 or vy >= 0.0:
        raise NoTheory(f"solid '{solid.name}': the theory needs a carrier moving straight down, got {(vx, vy)} m/s")
    if solid.carrier_mass_kg_per_m is not None:
        raise NoTheory(f"solid '{solid.name}': the theory needs a carrier at constant velocity, not a free one")
    opt = case.theory
    cls, beta, span, thick, origin, reversed_ = _elastic_geometry(solid)
    ends = _end_conditions(solid, solid.mesh.kind, reversed_)
    mat = solid.material
    strip = Strip(span, thick, mat.density_kg_per_m3, mat.youngs_modulus_Pa, mat.poisson_ratio, opt.stiffness)
    modes = dry_modes(strip, opt.modes, ends, opt.beam_theory)
    ops = cls(modes, beta, case.fluid.density_kg_per_m3, opt.geometry)
    V = -vy
    end = end_time_s if end_time_s is not None else case.time.end_time_s
    dt = opt.dt_s
    interval = opt.output_interval_s or 5 * (dt or default_step_s(ops, V))
    correction = None
    if opt.modal_load == "gw":
        if cls is not SymmetricWedge:
            raise NoTheory(f"solid '{solid.name}': theory.modal_load = gw is for the symmetric wedge only")
        correction = gw_load_correction(ops, V)
    sol = solve(ops, V, end_time_s=end, dt_s=dt, output_interval_s=interval, after_wetting=opt.after_wetting,
                load_correction=correction)
    return ElasticModel(sol, beta, span, origin, reversed_, ends)


def elastic_theory(case: Case, end_time_s: float | None = None) -> TheoryResult:
    m = elastic_model(case, end_time_s)
    sol, beta, span, origin, reversed_, ends = m.solution, m.deadrise_deg, m.span_m, m.origin_m, m.reversed_, m.ends
    cls, modes = type(sol.ops), sol.ops.modes
    solid, opt, V = case.solids[0], case.theory, m.solution.speed_m_per_s
    d = sol.derived()
    cols = {"time_s": sol.t_s, "contact_half_width_m": sol.c_m, "contact_speed_m_per_s": d["cdot_m_per_s"],
            f"{solid.name}_force_y_N_per_m": d["force_N_per_m"]}
    b = math.radians(beta)
    notes = []
    for probe in case.probes:
        if getattr(probe, "solid", None) != solid.name or probe.kind not in ("deflection", "solid_pressure"):
            continue
        p = np.array([probe.x_m, probe.y_m]) - origin
        if cls is SymmetricWedge:
            side = 1.0 if p[0] >= 0.0 else -1.0
            tangent, inward = np.array([side * math.cos(b), math.sin(b)]), np.array([-side * math.sin(b), math.cos(b)])
            s = float(p @ tangent)
        else:
            inc = math.radians(solid.mesh.inclination_deg)
            tangent, inward = np.array([math.cos(inc), math.sin(inc)]), np.array([-math.sin(inc), math.cos(inc)])
            s = float(p @ tangent)
            s = span - s if reversed_ else s
        if not -1e-9 <= s <= span * (1 + 1e-9):
            notes.append(f"probe {probe.name}: outside the plate span (s = {s:.4g} m); skipped")
            continue
        if probe.kind == "deflection":
            sign = float(np.dot(probe.direction, inward) / np.linalg.norm(probe.direction))
            if abs(sign) < 0.9:
                notes.append(f"probe {probe.name}: direction not normal to the plate; skipped")
                continue
            cols[probe.column] = np.sign(sign) * sol.deflection_m(min(max(s, 0.0), span))
        else:
            forms = sol.pressure_Pa(s * math.cos(b))
            cols[probe.column] = forms[opt.pressure_form]
            for form, values in forms.items():
                cols[f"{probe.name}_pressure_{form}_Pa"] = values
    model = "symmetric elastic wedge" if cls is SymmetricWedge else "one-sided elastic panel"
    driven = "" if opt.modal_load == "outer" else ", modes driven by the GW pressure"
    info = {"label": f"hydroelastic Wagner theory ({model}, {opt.stiffness}, {opt.beam_theory}, {opt.modes} modes{driven})",
            "options": opt.model_dump(), "solid": solid.name, "ends": list(ends), "entry_speed_m_per_s": V,
            "deadrise_deg": beta, "span_m": span, "dry_frequencies_Hz": modes.frequencies_Hz.tolist(),
            "dt_s": sol.dt_s, "stop_time_s": sol.stop_time_s, "stop_reason": sol.stop_reason,
            "full_wetting_time_s": sol.wetting_time_s, "min_wagner_margin": sol.min_margin,
            "x_end_m": sol.ops.x_end_m, "notes": notes}
    return TheoryResult(model=model, columns=cols, info=info)


def heeled_wedge_theory(case: Case, probes: list, wedges: dict, end_time_s: float | None) -> TheoryResult:
    """A heeled wedge at a constant downward velocity: the generalized Wagner model for unequal faces
    (analysis/asymmetric_wagner.py) up to the first chine's wetting, in the body_motion columns
    (force, moment about the outline's centroid, keel depth), and the linear Wagner force and moment."""
    if len(probes) != 1:
        raise NoTheory("one body_motion probe on the heeled wedge; run theory per body")
    probe = probes[0]
    body = wedges[probe.body]
    m, shape = body.motion, body.shape
    if not (m.kind == "prescribed" and m.velocity_m_per_s is not None and m.velocity_m_per_s[0] == 0.0
            and m.velocity_m_per_s[1] < 0.0 and m.angular_velocity_rad_per_s == 0.0):
        raise NoTheory(f"body '{body.name}': a heeled wedge's theory needs a constant, straight-down velocity")
    heel = body.heel_rad()
    entry = AsymmetricWedgeEntry(shape.deadrise_deg - body.heel_deg, shape.deadrise_deg + body.heel_deg,
                                 -m.velocity_m_per_s[1], case.fluid.density_kg_per_m3)
    alpha, beta = entry.wetting_rates()
    chines = np.array(body.start_vertices())[[1, -1]]          # right and left chines, from the keel
    wetting = min(-chines[1, 0] / alpha, chines[0, 0] / beta)
    end = min(end_time_s if end_time_s is not None else case.time.end_time_s, wetting)
    t = np.linspace(0.0, end, 201)
    cx, cy = polygon_mass_properties(body.body_vertices())[1]
    centre = (math.cos(heel) * cx - math.sin(heel) * cy, math.sin(heel) * cx + math.cos(heel) * cy)
    loads = np.array([entry.loads(ti, centre, "gw") for ti in t])
    linear = np.array([entry.loads(ti, centre, "wagner") for ti in t])
    n = probe.name
    cols = {"time_s": t, f"{n}_force_x_N_per_m": loads[:, 0], f"{n}_force_y_N_per_m": loads[:, 1],
            f"{n}_moment_N_m_per_m": loads[:, 2], f"{n}_penetration_m": entry.speed_m_per_s * t,
            f"{n}_force_y_wagner_N_per_m": linear[:, 1], f"{n}_moment_wagner_N_m_per_m": linear[:, 2]}
    info = {"label": "generalized Wagner theory for unequal faces (Zhao et al. 1996's pressure, two Wagner conditions)",
            "stop_time_s": float(end),
            "stop_reason": "chine wetting" if end == wetting else "end time",
            "bodies": {body.name: {"entry_speed_m_per_s": entry.speed_m_per_s, "wetting_rates_m_per_s": [alpha, beta],
                                   "faces_deg": [entry.left_deadrise_deg, entry.right_deadrise_deg],
                                   "chine_wetting_time_s": float(wetting)}}}
    return TheoryResult(model="heeled rigid wedge", columns=cols, info=info)


def rigid_wedge_theory(case: Case, end_time_s: float | None = None) -> TheoryResult:
    wedges = {b.name: b for b in case.bodies if b.shape.kind == "wedge"}
    probes = [p for p in case.probes if p.kind == "body_motion" and p.body in wedges]
    if not probes:
        raise NoTheory("no body_motion probe on a wedge body")
    if any(wedges[p.body].heel_deg != 0.0 for p in probes):
        return heeled_wedge_theory(case, probes, wedges, end_time_s)
    cols, info = {}, {"label": "generalized Wagner theory (Zhao, Faltinsen & Aarsnes 1996)", "bodies": {}}
    for probe in probes:
        body = wedges[probe.body]
        g = case.fluid.gravity_m_per_s2
        if body.motion.kind == "free_fall" and body.heel_deg == 0.0:
            v0 = -body.motion.initial_velocity_y_m_per_s
            speed = math.sqrt(max(v0, 0.0) ** 2 + 2.0 * g * max(body.start_gap_m, 0.0))   # at first contact
            mass = body.motion.mass_kg_per_m
        elif body.motion.kind == "prescribed" and body.motion.velocity_m_per_s is not None \
                and body.motion.velocity_m_per_s[1] < 0.0 and body.heel_deg == 0.0 \
                and body.motion.angular_velocity_rad_per_s == 0.0:
            speed, mass = -body.motion.velocity_m_per_s[1], None
        else:
            raise NoTheory(f"body '{body.name}': the theory needs free fall or a constant downward velocity")
        drop = st.WedgeDrop(body.shape.deadrise_deg, 0.5 * body.shape.breadth_m, speed,
                            case.fluid.density_kg_per_m3, mass, g)
        end = end_time_s if end_time_s is not None else case.time.end_time_s
        curves = {m: st.solve(drop, m, t_end_s=None) for m in st.MODELS}
        gw = curves["gw"]
        keep = gw["t_s"] <= end + 1e-12
        t = gw["t_s"][keep]
        if not cols:
            cols["time_s"] = t
        elif cols["time_s"].size != t.size:
            raise NoTheory("two wedge bodies with different chine-wetting times; run theory per body")
        cols[f"{probe.name}_force_y_N_per_m"] = gw["F_N_per_m"][keep]
        cols[f"{probe.name}_velocity_y_m_per_s"] = -gw["V_m_per_s"][keep]
        cols[f"{probe.name}_penetration_m"] = gw["zeta_m"][keep]
        for m in ("wagner", "vonkarman"):
            cols[f"{probe.name}_force_y_{m}_N_per_m"] = np.interp(t, curves[m]["t_s"], curves[m]["F_N_per_m"],
                                                                    right=np.nan)
        info["bodies"][body.name] = {"entry_speed_m_per_s": speed, "mass_kg_per_m": mass,
                                     "chine_wetting_time_s": float(gw["t_s"][-1])}
    info["stop_time_s"] = float(cols["time_s"][-1])
    info["stop_reason"] = "chine wetting" if cols["time_s"][-1] < (end_time_s or case.time.end_time_s) else "end time"
    return TheoryResult(model="rigid wedge", columns=cols, info=info)


def reference_errors_of(loaded, result: TheoryResult) -> list[dict]:
    """The theory's errors against the case's reference curves (the digitized curves)."""
    from ..reference import compare, load_curve

    out = []
    for ref in loaded.case.references:
        if ref.column not in result.columns:
            continue
        curve = load_curve(loaded.directory / ref.file, ref.label, ref.time_column, ref.value_column,
                           ref.time_scale_s, ref.value_scale)
        if ref.window_s is not None:
            curve = curve.window(*ref.window_s)
        values = result.columns[ref.column]
        keep = np.isfinite(values)
        out.append({"column": ref.column, **compare(result.columns["time_s"][keep], values[keep], curve)})
    return out


# Theories solved in this process, by what they are solved from: the case without its
# discretisation and output (no model here reads them), and the end time. A spacing sweep, or a
# notebook re-running a case, solves its theory once (case 3's hydroelastic model: 7 s a run).
_SOLVED: dict[str, TheoryResult] = {}
_SOLVED_KEPT = 8


def theory_for_case(case: Case, end_time_s: float | None = None) -> TheoryResult:
    """The model that fits the case: elastic wedge or panel first, else a rigid wedge. Each call
    gets its own result (its columns and info may be changed without touching a later call's)."""
    if not case.theory.enabled:
        raise NoTheory("theory.enabled is false in the case")
    inputs = case.model_dump(mode="json", exclude={"discretisation", "output"})
    key = json.dumps([inputs, end_time_s], sort_keys=True)
    if key not in _SOLVED:
        if case.solids:
            solved = elastic_theory(case, end_time_s)
        elif case.bodies:
            solved = rigid_wedge_theory(case, end_time_s)
        else:
            raise NoTheory("no wedge body or elastic solid in the case")
        while len(_SOLVED) >= _SOLVED_KEPT:
            _SOLVED.pop(next(iter(_SOLVED)))
        _SOLVED[key] = solved
    kept = _SOLVED[key]
    return TheoryResult(kept.model, {name: values.copy() for name, values in kept.columns.items()}, copy.deepcopy(kept.info))
