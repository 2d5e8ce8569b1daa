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

from ..errors import CheckpointError

FILE = "checkpoint.h5"
FORMAT = "wcsph-spim checkpoint"
VERSION = 6          # 2: particles carry their smoothing length h and start number (ident); 3: split and merge;
                     # 4: bodies turn (kinematics 9-vectors, free bodies, the bodies' loads);
                     # 5: a heave-only free fall is a free body with x and rotation held (its fields);
                     # 6: a free carrier is a free rigid mass (its own part, `..._carrier_motion`)

# What is stored is what each object's `checkpoint_state()` gives (core.Checkpointed), under the
# names of `TimeLoop.checkpointed_parts()`; everything else is rebuilt from the case or recomputed by
# the next step (the level-n copy, the neighbour pack, the cell list).


def _stored(value):
    """A field as HDF5 stores it: arrays and numbers as they are, lists as float arrays."""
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
        for name, obj in loop.checkpointed_parts():
            g = h5.create_group(name)
            for field, value in obj.checkpoint_state().items():
                g.create_dataset(field, data=_stored(value))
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
    entries = loop.checkpointed_parts()
    extra = sorted(set(state) - {name for name, _ in entries})
    if extra:
        raise CheckpointError(f"{path}: objects {extra} are not in this scene: the checkpoint does not fit the case")
    for name, obj in entries:
        if name not in state:
            raise CheckpointError(f"{path}: no '{name}' state: the checkpoint does not fit the case")
        values = {}
        for field, current in obj.checkpoint_state().items():
            if field not in state[name]:
                raise CheckpointError(f"{path}: '{name}' has no field '{field}'")
            values[field] = _restored(path, f"{name}.{field}", current, state[name][field])
        obj.restore_state(values)
