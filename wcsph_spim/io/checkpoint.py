"""Checkpoints of a running case: an explicit, versioned HDF5 file, written atomically.

`checkpoint.h5` holds, per object of the run, the named fields listed below and nothing else (no
scratch arrays, nothing derived at the next step, no Python objects): reading one executes nothing,
whoever sent it. Its root attributes are `format` ("wcsph-spim checkpoint"), `version` and `meta`
(JSON: the resolved case, the case file and overrides, t and step). A resumed run repeats the
arithmetic of a run never stopped: its probes are bitwise the same on one thread.

Reading refuses, with a `CheckpointError` naming the file (the command line exits 2), a file that
is not HDF5, is truncated, has another format or version, or does not fit the scene being resumed
(an object or field missing, an array of another shape or type).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import h5py
import numpy as np

from ..bodies.motion import Kinematics
from ..errors import CheckpointError

FILE = "checkpoint.h5"
FORMAT = "wcsph-spim checkpoint"
VERSION = 3          # 2: particles carry their smoothing length h and start number (ident); 3: split and merge

# the state that matters, per kind of object; everything else is rebuilt from the case or
# recomputed by the next step (the level-n copy, the neighbour pack, the cell list)
LOOP_FIELDS = ("step", "n_samples", "next_sample")
SYSTEMS_FIELDS = ("rates_current", "group_impulse")
STATS_FIELDS = ("steps", "dt_min_s", "dt_max_s", "max_density_deviation", "max_density_deviation_all",
                "max_penetrations", "min_jacobian", "max_solid_substeps", "wall_time_s", "t_s")
FLUID_FIELDS = ("evaluations", "_kernel_sum_ready")
PARTICLE_FIELDS = ("x", "y", "vx", "vy", "rho", "p", "mass", "h", "ident", "group", "dummy_ax", "dummy_ay")
RATE_FIELDS = ("ax", "ay", "drho", "kernel_sum", "free_surface", "group_accel")   # an integrator may reuse them
MOTION_FIELDS = ("now",)                       # a body's kinematics; free fall also its level n
FREE_FALL_FIELDS = ("now", "_n")
SOLID_FIELDS = ("u", "v", "f_int", "t", "_started", "substeps_last", "external_work", "support_work",
                "strain_energy")
ADAPTIVITY_FIELDS = ("next_ident", "splits", "merges", "max_mass_change", "max_momentum_change")
ELASTIC_FIELDS = ("impulse_from_fluid", "impulse_received", "fluid_load")
CSV_FIELDS = ("rows",)
RECORDER_FIELDS = ("_next",)
WRITER_FIELDS = ("times",)                     # a particle writer also its particle count n


def checkpointed(loop) -> list[tuple[str, object, tuple[str, ...]]]:
    """(stable name, object, its fields) of everything whose state makes up the run."""
    out = [("loop", loop, LOOP_FIELDS), ("systems", loop.systems, SYSTEMS_FIELDS), ("stats", loop.stats, STATS_FIELDS)]
    if loop.solver is not None:
        s = loop.solver
        out += [("fluid", s, FLUID_FIELDS), ("particles", s.state, PARTICLE_FIELDS), ("rates", s.rates, RATE_FIELDS)]
    if loop.adaptivity is not None:
        out.append(("adaptivity", loop.adaptivity, ADAPTIVITY_FIELDS))
    for i, body in enumerate(loop.bodies):
        fields = FREE_FALL_FIELDS if hasattr(body.motion, "_n") else MOTION_FIELDS
        out.append((f"body{i}_motion", body.motion, fields))
    for i, solid in enumerate(loop.solids):
        out.append((f"solid{i}", solid.solver, SOLID_FIELDS))
    for i, e in enumerate(loop.elastic):
        out += [(f"elastic{i}", e, ELASTIC_FIELDS), (f"elastic{i}_solid", e.body.solver, SOLID_FIELDS)]
    for i, obs in enumerate(loop.observers):
        if hasattr(obs, "sink"):
            out.append((f"observer{i}_csv", obs.sink, CSV_FIELDS))
        if hasattr(obs, "writer"):
            writer_fields = WRITER_FIELDS + (("n",) if hasattr(obs.writer, "n") else ())
            out += [(f"observer{i}", obs, RECORDER_FIELDS), (f"observer{i}_writer", obs.writer, writer_fields)]
    return out


def _stored(value):
    """A field as HDF5 stores it: arrays as they are, kinematics as a 6-vector, lists as arrays."""
    if isinstance(value, Kinematics):
        return np.array([value.x, value.y, value.vx, value.vy, value.ax, value.ay])
    if isinstance(value, list):
        return np.asarray(value, dtype=np.float64)
    return value


def write_checkpoint(run_dir: Path, loop, meta: dict) -> Path:
    """The run's state into run_dir/checkpoint.h5, through a temporary file and a rename."""
    path = run_dir / FILE
    tmp = path.with_suffix(".h5.tmp")
    with h5py.File(tmp, "w") as h5:
        h5.attrs["format"] = FORMAT
        h5.attrs["version"] = VERSION
        h5.attrs["meta"] = json.dumps(meta)
        for name, obj, fields in checkpointed(loop):
            g = h5.create_group(name)
            for field in fields:
                g.create_dataset(field, data=_stored(getattr(obj, field)))
    with open(tmp, "rb+") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


def read_checkpoint(run_dir: Path) -> dict:
    """{"meta": dict, "state": {object: {field: array or number}}}; CheckpointError if unusable."""
    path = run_dir / FILE
    try:
        with h5py.File(path, "r") as h5:
            if h5.attrs.get("format") != FORMAT:
                raise CheckpointError(f"{path}: not a wcsph-spim checkpoint (format {h5.attrs.get('format')!r})")
            version = int(h5.attrs.get("version", -1))
            if version != VERSION:
                raise CheckpointError(f"{path}: checkpoint version {version}; this wcsph-spim reads version "
                                      f"{VERSION} (finish the run with the version that wrote it, or start it again)")
            meta = json.loads(h5.attrs["meta"])
            state = {name: {field: ds[()] for field, ds in group.items()} for name, group in h5.items()}
    except CheckpointError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:      # truncated, corrupted, not HDF5
        raise CheckpointError(f"{path}: not a readable checkpoint ({type(exc).__name__}: {exc})") from None
    return {"meta": meta, "state": state}


def _restored(path: Path, where: str, current, saved):
    """The saved value in the form the live field has, or CheckpointError when it does not fit."""
    if isinstance(current, np.ndarray):
        if not isinstance(saved, np.ndarray) or saved.shape != current.shape or saved.dtype != current.dtype:
            got = f"{saved.dtype}{list(saved.shape)}" if isinstance(saved, np.ndarray) else type(saved).__name__
            raise CheckpointError(f"{path}: {where} is {got} where this scene has "
                                  f"{current.dtype}{list(current.shape)}: the checkpoint does not fit the case")
        return saved
    if isinstance(current, Kinematics):
        if np.shape(saved) != (6,):
            raise CheckpointError(f"{path}: {where} is not a body's kinematics (6 numbers)")
        return Kinematics(*(float(v) for v in saved))
    if isinstance(current, list):
        return [float(v) for v in np.atleast_1d(saved)]
    if np.ndim(saved) != 0:
        raise CheckpointError(f"{path}: {where} should be one number")
    for kind in (bool, int, float):          # bool first: it is an int too
        if isinstance(current, kind):
            return kind(saved)
    return float(saved)


def restore_loop(loop, payload: dict, path: Path) -> None:
    """Put the checkpoint's state into a loop built from the same case (arrays copied in place, so
    views other objects hold stay views)."""
    state = payload["state"]
    if loop.adaptivity is not None and "particles" in state:      # splitting and merging changed the count
        saved_fluid = int(np.count_nonzero(state["particles"]["group"] == -1))
        s = loop.solver.state
        if saved_fluid != s.n_fluid:
            placeholder = {name: np.zeros(saved_fluid, getattr(s, name).dtype) for name in s.FLUID_FIELDS}
            loop.replace_fluid(placeholder, np.zeros(saved_fluid))
    entries = checkpointed(loop)
    extra = sorted(set(state) - {name for name, _, _ in entries})
    if extra:
        raise CheckpointError(f"{path}: objects {extra} are not in this scene: the checkpoint does not fit the case")
    for name, obj, fields in entries:
        if name not in state:
            raise CheckpointError(f"{path}: no '{name}' state: the checkpoint does not fit the case")
        for field in fields:
            if field not in state[name]:
                raise CheckpointError(f"{path}: '{name}' has no field '{field}'")
            current = getattr(obj, field)
            value = _restored(path, f"{name}.{field}", current, state[name][field])
            if isinstance(current, np.ndarray):
                np.copyto(current, value)
            else:
                setattr(obj, field, value)
