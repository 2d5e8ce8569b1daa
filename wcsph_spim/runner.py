"""One driver for every case: case -> scene -> state -> time loop -> outputs.

`run_case` writes into the run directory: case.yaml (resolved), probes.csv, fields.xdmf/.h5 and
summary.json. A run that a guard stops still flushes its outputs, writes the offending state as
a last frame and records status and cause in the summary.
"""

from __future__ import annotations

import json
import os
import platform
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import __version__
from .analysis.run_errors import run_results
from .analysis.surface_profile import check_similarity_reference
from .case.loader import LoadedCase, resolved_yaml
from .fluid.solver import FluidSolver
from .integrators import INTEGRATORS
from .level_stepping import LevelSteps
from .io.atomic import write_text_atomic
from .io.checkpoint import FILE as CHECKPOINT_FILE
from .io.checkpoint import read_checkpoint, restore_loop, write_checkpoint
from .io.fields import ParticleFieldWriter
from .io.probes_csv import ProbeCSV
from .io.solid_fields import SolidFieldWriter
from .observers import FieldRecorder, ProbeRecorder, build_probes, build_surface_profiles
from .adaptivity import SplitMerge
from .scene import build_scene
from .timeloop import TimeLoop
from .errors import CaseError, Interrupted, MeshError, SimulationError


@dataclass
class RunResult:
    summary: dict
    out_dir: Path

    @property
    def completed(self) -> bool:
        return self.summary["status"] == "completed"


def by_spacing(spacing: np.ndarray) -> dict:
    """{"0.0025": count, ...}: particles per spacing [m], finest first."""
    levels, counts = np.unique(np.round(spacing, 12), return_counts=True)
    return {f"{s:.6g}": int(c) for s, c in zip(levels, counts)}


def fluid_summary(scene, solver: FluidSolver, stats, adaptivity=None) -> dict:
    state = solver.state
    wall = stats.wall_time_s
    return {
        "particles": {"fluid": state.n_fluid, "dummy": state.n_dummy, "total": state.n,
                      **{f"body_{b.name}": b.stop - b.start for b in scene.bodies}},
        "first_contact_s": scene.first_contact_s,
        "fluid_mass_kg_per_m": float(state.mass[: state.n_fluid].sum()),
        "dx_m": scene.params.dx,
        "h_m": scene.params.h,
        # the water's particles by their spacing (one entry when uniform; the graded lattice's levels)
        "fluid_particles_by_spacing_m": by_spacing(state.h[: state.n_fluid] / scene.resolution.h_ratio),
        "dx_min_m": scene.resolution.dx_min_m,
        # start_lattice: particles keep their start spacing; split_merge: they take the map's where they go
        "refinement_kind": ("uniform" if scene.resolution.uniform else
                            "start_lattice" if adaptivity is None else "split_merge"),
        **({"split_merge": adaptivity.summary()} if adaptivity is not None else {}),
        "max_density_deviation": stats.max_density_deviation,
        "max_density_deviation_with_free_surface": stats.max_density_deviation_all,
        "wall_penetrations": stats.max_penetrations,
        "particle_steps_per_s": state.n_fluid * stats.steps / wall if wall > 0 else None,
        "particle_rhs_evaluations_per_s": state.n_fluid * solver.evaluations / wall if wall > 0 else None,
    }


def system_summaries(members, stats) -> dict:
    """summary.json's sections of the systems (core.System.summary): `solids` (each ES-PIM solid,
    with an elastic one's momentum check and a free carrier's balance), `free_bodies` (each rigid
    body free in any degree of freedom, with its balances); a section without entries is left out."""
    sections: dict[str, list] = {"solids": [], "free_bodies": []}
    for m in members:
        for section, entry in m.summary(stats.max_solid_substeps, stats.min_jacobian).items():
            sections[section].append(entry)
    return {name: entries for name, entries in sections.items() if entries}


def _comparable(case) -> dict:
    """The case as a resumed run must find it: everything but the end time."""
    d = case.model_dump(mode="json")
    d["time"]["end_time_s"] = None
    return d


def _resume_payload(loaded: LoadedCase, out_dir: Path) -> dict:
    if not (out_dir / CHECKPOINT_FILE).is_file():
        raise CaseError(f"{out_dir}: no {CHECKPOINT_FILE} to resume from (checkpoints are written every "
                        f"output.checkpoint_interval_steps steps and on SIGINT / SIGTERM)")
    payload = read_checkpoint(out_dir)
    if payload["meta"]["case"] != _comparable(loaded.case):
        raise CaseError(f"{out_dir}: the checkpoint was written for another version of the case "
                        f"(only time.end_time_s may change on --resume); case file {loaded.path}")
    if payload["meta"]["t_s"] >= loaded.case.time.end_time_s:
        raise CaseError(f"{out_dir}: the checkpoint is at t = {payload['meta']['t_s']:.6g} s, not before "
                        f"time.end_time_s = {loaded.case.time.end_time_s:g} s; give a later --end-time")
    return payload


@contextmanager
def _stop_on_signals(loop: TimeLoop):
    """SIGINT / SIGTERM ask the loop to checkpoint and stop; a second SIGINT interrupts at once."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def ask(signum, frame):
        if loop.stop_requested and signum == signal.SIGINT:
            raise KeyboardInterrupt
        loop.stop_requested = True

    old = {s: signal.signal(s, ask) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


RUN_FILES = ("summary.json", "probes.csv", "fields.xdmf", "fields.h5", "solid.xdmf", "solid.h5", CHECKPOINT_FILE)


def earlier_run(out_dir: Path) -> list[str]:
    """The outputs of an earlier run in out_dir (empty if none): solid_<name>.* and surface_<name>*.csv too."""
    if not out_dir.is_dir():
        return []
    return sorted(p.name for p in out_dir.iterdir()
                  if p.name in RUN_FILES or p.name.startswith("solid_") and p.suffix in (".xdmf", ".h5")
                  or p.name.startswith("surface_") and p.suffix == ".csv")


@dataclass
class RunProbes:
    """What a run samples: the probes.csv row's probes, and each surface profile with its own file."""

    rows: list
    surfaces: list           # (SurfaceProfileProbe, SurfaceProfileValue)


@dataclass
class Outputs:
    """The writers of a run directory and the observers that feed them."""

    csv: ProbeCSV
    surface_csvs: list           # one ProbeCSV per surface profile
    observers: list
    field_writer: ParticleFieldWriter | None
    solid_writers: list           # (SolidFieldWriter, solid body)

    def writers(self) -> list:
        return ([self.field_writer] if self.field_writer is not None else []) + [w for w, _ in self.solid_writers]

    def csvs(self) -> list[ProbeCSV]:
        return [self.csv] + self.surface_csvs


def _build(loaded: LoadedCase):
    """Case -> scene, probes and fluid solver; a bad mesh, set or probe face is a CaseError here,
    before anything is written."""
    try:
        scene = build_scene(loaded.case, loaded.directory)
        probes = RunProbes(build_probes(scene), build_surface_profiles(scene))
        for probe, _ in probes.surfaces:
            check_similarity_reference(loaded, probe)
    except (MeshError, CaseError) as exc:
        raise CaseError(f"{loaded.path}: {exc}") from None
    solver = None
    if scene.params is not None:
        r = scene.resolution
        solver = FluidSolver(scene.params, scene.initial, len(scene.group_names), scene.domain, scene.solid_boxes,
                             h_range_m=(r.h_ratio * r.dx_min_m, r.h_ratio * r.dx_m))
    return scene, probes, solver


def _open_outputs(case, scene, probes, solver, out_dir: Path, resume: bool) -> Outputs:
    """Probe CSV and field writers (kept as they are on resume, to be cut back to the checkpoint)."""
    offset = scene.first_contact_s
    csv = ProbeCSV(out_dir / "probes.csv", resume=resume)
    observers = [ProbeRecorder(probes.rows, csv, [c for p in case.probes for c in p.columns], offset)]
    surface_csvs = []
    for probe, value in probes.surfaces:
        surface_csvs.append(ProbeCSV(out_dir / probe.file_name, resume=resume))
        observers.append(ProbeRecorder([value], surface_csvs[-1], value.columns, offset))
    field_writer, solid_writers = None, []
    if case.output.field_interval_s is not None:
        if solver is not None:
            field_writer = ParticleFieldWriter(out_dir, resume=resume)
            observers.append(FieldRecorder(field_writer, case.output.field_interval_s, offset))
        all_solids = [m.solid for m in scene.systems if m.solid is not None]
        for body in all_solids:
            stem = "solid" if len(all_solids) == 1 else f"solid_{body.name}"
            writer = SolidFieldWriter(out_dir, body.mesh.nodes, body.mesh.triangles, stem, resume=resume)
            solid_writers.append((writer, body))
            observers.append(FieldRecorder(writer, case.output.field_interval_s, offset,
                                           frame=lambda loop, b=body: b.solver))
    return Outputs(csv, surface_csvs, observers, field_writer, solid_writers)


def _split_merge(case, scene) -> SplitMerge | None:
    sm = case.discretisation.split_merge
    if sm is None or scene.initial is None:
        return None
    return SplitMerge.for_scene(scene.resolution_map, sm.interval_steps, scene.initial)


def _integrator(case, solver):
    """The case's integrator; with time steps by level, its PEC step at each level's own step."""
    if case.discretisation.time_steps_by_level and solver is not None:
        return LevelSteps(solver.grid.n_levels)
    return INTEGRATORS[case.time.integrator]()


def _time_loop(loaded: LoadedCase, scene, solver, outputs: Outputs, out_dir: Path, progress) -> TimeLoop:
    case = loaded.case
    loop = TimeLoop(solver=solver, end_time_s=case.time.end_time_s, cfl=case.time.cfl,
                    fixed_dt_s=case.time.fixed_dt_s, sample_interval_s=case.output.probe_interval_s,
                    observers=outputs.observers, members=scene.systems,
                    reorder_interval_steps=case.time.reorder_interval_steps, progress=progress,
                    track_impulse=any(p.kind == "impulse" for p in case.probes),
                    checkpoint_interval_steps=case.output.checkpoint_interval_steps,
                    integrator=_integrator(case, solver), adaptivity=_split_merge(case, scene))
    meta = {"case": _comparable(case), "case_file": str(loaded.path), "overrides": list(loaded.overrides)}
    loop.checkpoint = lambda lp: write_checkpoint(out_dir, lp, {**meta, "t_s": lp.t_s, "step": lp.step})
    return loop


@contextmanager
def blas_threads():
    """BLAS threads for the time loop: OPENBLAS_NUM_THREADS (the package sets 1 unless the user set
    it) whether or not numpy was imported before the package, when setting the variable no longer
    reaches an already loaded BLAS. A BLAS call's spinning threads took both cores from numba's and
    ran every kernel 2-20 x slower (BENCHMARKS.md, "Fluid evaluation")."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=int(os.environ.get("OPENBLAS_NUM_THREADS", "1")), user_api="blas"):
        yield


def _execute(loop: TimeLoop, outputs: Outputs, offset: float, out_dir: Path, resume: bool):
    """Run the loop; (status, cause, message). A guard's stop writes the offending state as a last frame."""
    status, cause, message = "completed", None, None
    try:
        with _stop_on_signals(loop), blas_threads():
            loop.run(resume=resume)
    except Interrupted as exc:
        status, cause = "interrupted", "signal"
        message = f"{exc}; checkpoint written: continue with `wcsph-spim run --resume {out_dir}`"
    except SimulationError as exc:
        status, cause, message = "failed", exc.cause, str(exc)
        if outputs.field_writer is not None:
            outputs.field_writer.write_frame(loop.t_s - offset, loop.solver.state)
        for writer, body in outputs.solid_writers:
            writer.write_frame(loop.t_s - offset, body.solver)
    finally:
        for csv in outputs.csvs():
            csv.close()
    return status, cause, message


def run_case(loaded: LoadedCase, out_dir: Path, progress: Callable[[float, int], None] | None = None,
             resume: bool = False, overwrite: bool = False) -> RunResult:
    """Run a case into out_dir; `resume` continues from out_dir's checkpoint (same case, any end time).
    A folder that holds an earlier run is refused (CaseError, nothing written) unless `overwrite`."""
    case = loaded.case
    started = time.time()
    if not resume and not overwrite and earlier_run(out_dir):
        raise CaseError(f"{out_dir} holds an earlier run ({', '.join(earlier_run(out_dir))}): give --overwrite to "
                        f"replace it, --resume {out_dir} to continue it, or another --out")
    payload = _resume_payload(loaded, out_dir) if resume else None
    scene, probes, solver = _build(loaded)
    out_dir.mkdir(parents=True, exist_ok=True)
    if not resume:                       # every output of an earlier run, solid_<name>.* too
        for stale in earlier_run(out_dir):
            (out_dir / stale).unlink(missing_ok=True)
    outputs = _open_outputs(case, scene, probes, solver, out_dir, resume)
    loop = _time_loop(loaded, scene, solver, outputs, out_dir, progress)
    if payload is not None:
        restore_loop(loop, payload, out_dir / CHECKPOINT_FILE)     # refuses a checkpoint that does not fit
        loop.end_time_s, loop.stop_requested = case.time.end_time_s, False
        for csv in outputs.csvs():
            csv.reopen()
        for writer in outputs.writers():
            writer.reopen()
    write_text_atomic(out_dir / "case.yaml", resolved_yaml(case))
    for stale in ("summary.json", "theory.csv", "theory.json"):
        (out_dir / stale).unlink(missing_ok=True)
    status, cause, message = _execute(loop, outputs, scene.first_contact_s, out_dir, resume)
    summary = _summary(loaded, scene, solver, loop, outputs.csv.rows, out_dir, started, payload)
    summary.update(status=status, cause=cause, message=message)
    write_text_atomic(out_dir / "summary.json", json.dumps(_finite(summary), indent=2) + "\n")
    return RunResult(summary=summary, out_dir=out_dir)


def _summary(loaded: LoadedCase, scene, solver, loop: TimeLoop, csv_rows: int, out_dir: Path, started: float,
             payload: dict | None) -> dict:
    case, stats = loaded.case, loop.stats
    probes_csv = out_dir / "probes.csv" if csv_rows > 1 else None
    results = run_results(loaded, out_dir, case.time.end_time_s - scene.first_contact_s, probes_csv)
    return {
        "case": case.name,
        "case_file": str(loaded.path),
        "case_sha256": loaded.sha256,
        "overrides": list(loaded.overrides),
        "package_version": __version__,
        "python": platform.python_version(),
        "status": None,
        "resumed_from_s": payload["meta"]["t_s"] if payload is not None else None,
        "cause": None,
        "message": None,
        "started_unix_s": started,
        "wall_time_s": stats.wall_time_s,
        "simulated_time_s": stats.t_s,
        "steps": stats.steps,
        "integrator": loop.integrator.name,
        "rhs_evaluations": solver.evaluations if solver is not None else 0,
        "dt_min_s": stats.dt_min_s if stats.steps else None,
        "dt_max_s": stats.dt_max_s if stats.steps else None,
        **(fluid_summary(scene, solver, stats, loop.adaptivity) if solver is not None else {}),
        **({"time_steps_by_level": loop.integrator.summary(solver, stats.wall_time_s)}
           if isinstance(loop.integrator, LevelSteps) else {}),
        **system_summaries(loop.members, stats),
        "warnings": list(loaded.warnings),
        "errors": results["errors"],
        "theory": results["theory"],
        **({"surfaces": results["surfaces"]} if results["surfaces"] else {}),
    }


def _finite(obj):
    """JSON has no NaN or inf: write them as null."""
    if isinstance(obj, float):
        return obj if np.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj
