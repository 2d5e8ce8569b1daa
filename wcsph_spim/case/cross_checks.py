"""Checks across a case's sections (each section checks itself in its schema): what one part needs
of another (fluid and tank, probes and the bodies or solids they name, refinement boxes inside the
tank, references naming probe columns). `problems(case)` yields the first problem found, as the
message the loader shows with the file's name."""

from __future__ import annotations

import math
from typing import Iterator

from . import geometry_checks
from .probe_schema import BodyPressureProbe, ImpulseProbe, PressureProbe, SurfaceProfileProbe


def problems(case) -> Iterator[str]:
    """Every problem of a case across its sections, in the order a reader would fix them, as the
    message for the user (the schema raises the first)."""
    yield from _parts(case)
    yield from _output(case)
    if case.fluid is None:
        return
    for check in (_discretisation, _fluid_probes, _bodies, _references):
        yield from check(case)


def _parts(case) -> Iterator[str]:
    """Fluid and tank together; solids named once; each probe on a part the case has."""
    if (case.fluid is None) != (case.tank is None):
        yield "fluid and tank go together: give both, or neither for a solid-only case"
    if case.fluid is None and not case.solids:
        yield "a case needs fluid and tank, or at least one solid"
    if case.fluid is None and case.bodies:
        yield "rigid bodies need fluid and tank"
    if case.fluid is None and case.discretisation.time_steps_by_level:
        yield "discretisation.time_steps_by_level steps the water's levels apart: a case without fluid has none"
    solid_names = [s.name for s in case.solids]
    if len(set(solid_names)) != len(solid_names):
        yield f"solids: names must be unique, got {solid_names}"
    for i, probe in enumerate(case.probes):
        if getattr(probe, "solid", None) is not None and probe.solid not in solid_names:
            yield (f"probes.{i} ({probe.name}) observes solid '{probe.solid}', "
                   f"but the solids are {solid_names}")
        if case.fluid is None and probe.kind not in ("deflection", "solid_energy"):
            yield f"probes.{i} ({probe.name}): a '{probe.kind}' probe needs fluid"
        if probe.kind in ("deflection", "solid_pressure") or isinstance(probe, SurfaceProfileProbe) and probe.solid:
            problem = geometry_checks.solid_probe_problem(case, i, probe, case.discretisation.dx_m)
            if problem:
                yield problem


def _output(case) -> Iterator[str]:
    """The output intervals (geometry_checks.output_problem)."""
    problem = geometry_checks.output_problem(case)
    if problem:
        yield problem


def _discretisation(case) -> Iterator[str]:
    """Wall layers as thick as the kernel support; blocks and refinement boxes inside the tank."""
    d = case.discretisation
    support = 2.0 * d.h_m
    if d.resolved_wall_layers * d.dx_m < support - 1e-12:
        yield (
               f"discretisation.wall_layers: {d.resolved_wall_layers} layers x dx {d.dx_m} m = "
               f"{d.resolved_wall_layers * d.dx_m:.4g} m is thinner than the kernel support 2h = {support:.4g} m; "
               f"use at least {math.ceil(support / d.dx_m - 1e-9)} layers")
    tank_box = case.tank.box
    for i, block in enumerate(case.fluid.blocks):
        if not tank_box.contains(block):
            yield f"fluid.blocks.{i} lies outside the tank {tank_box.model_dump()}"
    for i, r in enumerate(d.refinement):
        ratio = d.dx_m / r.dx_m
        if round(ratio) not in (2, 4, 8, 16) or abs(ratio - round(ratio)) > 1e-9 * ratio:
            yield (f"discretisation.refinement.{i}.dx_m = {r.dx_m} m: dx / dx_m = {ratio:.6g} must be "
                   f"2, 4, 8 or 16 (dx = {d.dx_m} m)")
        margin = 4.0 * d.h_m          # the coarse water's support twice, between the bands and the walls
        if not (tank_box.x_min_m + margin <= r.x_min_m and r.x_max_m <= tank_box.x_max_m - margin
                and tank_box.y_min_m + margin <= r.y_min_m):
            yield (f"discretisation.refinement.{i}: the box must lie inside the tank at least "
                   f"{margin:.4g} m (two coarse kernel supports) from its walls")
        movers = [b.name for b in case.bodies] + [s.name for s in case.solids]
        if r.follows is not None and (r.follows not in movers or d.split_merge is None):
            yield (f"discretisation.refinement.{i}.follows = '{r.follows}': must name a body or solid "
                   f"(here {movers}) and needs discretisation.split_merge")
    if d.split_merge is not None and not d.refinement:
        yield "discretisation.split_merge needs discretisation.refinement (a map of finer water)"
    if d.time_steps_by_level and not d.refinement:
        yield "discretisation.time_steps_by_level needs discretisation.refinement (levels to step apart)"
    if d.time_steps_by_level and case.time.integrator != "predict_evaluate_correct":
        yield (f"discretisation.time_steps_by_level steps each level with the PEC integrator: time.integrator "
               f"must be 'predict_evaluate_correct' (got '{case.time.integrator}'; fluid.formulation "
               f"'{case.fluid.formulation}')")
    if d.time_steps_by_level and case.solids:
        yield ("discretisation.time_steps_by_level is not available with a solid coupled to the water: the solid "
               "takes the whole cycle as its coupling step, and case 3 at dx 0.04 with a 0.02 box stopped on "
               "density_deviation at 0.57 ms where one step for all completes (docs/NUMERICS-notes.md item 29a)")
    if d.time_steps_by_level and case.time.fixed_dt_s is not None:
        yield (f"discretisation.time_steps_by_level chooses each level's step: time.fixed_dt_s must be null "
               f"(got {case.time.fixed_dt_s} s)")
    if d.refinement and case.fluid.shifting is not None:
        yield "fluid.shifting is not available with discretisation.refinement (it assumes one spacing)"


def _fluid_probes(case) -> Iterator[str]:
    """Probe names unique; point probes inside the tank; fields on the probe sampling grid."""
    tank_box = case.tank.box
    names = [p.name for p in case.probes]
    if len(set(names)) != len(names):
        yield f"probes: names must be unique, got {names}"
    for i, probe in enumerate(case.probes):
        if isinstance(probe, PressureProbe):
            if not (tank_box.x_min_m <= probe.x_m <= tank_box.x_max_m
                    and tank_box.y_min_m <= probe.y_m <= tank_box.y_max_m):
                yield f"probes.{i} ({probe.name}) at ({probe.x_m}, {probe.y_m}) m is outside the tank"
    fi, pi = case.output.field_interval_s, case.output.probe_interval_s
    if fi is not None and abs(fi / pi - round(fi / pi)) > 1e-6:
        yield (f"output.field_interval_s ({fi} s) must be a whole multiple of "
               f"output.probe_interval_s ({pi} s)")


def _bodies(case) -> Iterator[str]:
    """Bodies named once and inside the tank; body probes on a body the case has."""
    tank_box = case.tank.box
    body_names = [b.name for b in case.bodies]
    if len(set(body_names)) != len(body_names):
        yield f"bodies: names must be unique, got {body_names}"
    for i, body in enumerate(case.bodies):
        xs = [body.x_m + v[0] for v in body.start_vertices()]
        if min(xs) <= tank_box.x_min_m or max(xs) >= tank_box.x_max_m:
            yield (f"bodies.{i} ({body.name}) spans x = {min(xs):.4g} .. {max(xs):.4g} m, "
                   f"outside the tank's {tank_box.x_min_m:g} .. {tank_box.x_max_m:g} m")
    for i, probe in enumerate(case.probes):
        if getattr(probe, "body", None) is not None and probe.body not in body_names:
            yield (f"probes.{i} ({probe.name}) observes body '{probe.body}', "
                   f"but the bodies are {body_names}")
        if isinstance(probe, (BodyPressureProbe, SurfaceProfileProbe)) and probe.body in body_names:
            problem = geometry_checks.body_probe_problem(case, i, probe)
            if problem:
                yield problem
        if isinstance(probe, ImpulseProbe) and probe.target not in ["tank"] + body_names:
            yield f"probes.{i}.target = '{probe.target}': must be 'tank' or one of the bodies {body_names}"


def _references(case) -> Iterator[str]:
    """Each reference curve compares a probe column the case writes."""
    columns = {c for p in case.probes for c in p.columns}
    for i, ref in enumerate(case.references):
        if ref.column not in columns:
            yield (f"references.{i}.column '{ref.column}' is not a probe column; "
                   f"the probes give {sorted(columns)}")
