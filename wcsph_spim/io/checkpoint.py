"""Checkpoints of a running case, written atomically, and their restoration.

A checkpoint holds every numeric attribute (arrays, numbers, flags, small dataclasses such as a
body's kinematics, lists and dicts of those) of the objects that carry the run's state: the time
loop and its statistics, the fluid solver with its particles, rates and cell list, each rigid body
and its motion, each solid and elastic body, and the observers. Constants are saved too; that is
simpler than listing what changes, and it makes a resumed run repeat the same arithmetic: the
probes of a resumed run equal those of a run never stopped (bitwise with one thread).

Restoring copies arrays in place where shape and type agree, so that views other objects hold
(e.g. a mass column) stay views. The resumed scene is rebuilt from the run's resolved case.yaml.
"""

from __future__ import annotations

import dataclasses
import os
import pickle
from pathlib import Path

import numpy as np

FILE = "checkpoint.pkl"
_SCALARS = (bool, int, float, complex, str, type(None), np.number, np.bool_)


def _numeric(value):
    """A copy of value if it is state we save, else a sentinel."""
    if isinstance(value, np.ndarray):
        return value.copy()
    if isinstance(value, _SCALARS):
        return value
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
        if all(isinstance(v, _SCALARS) for v in fields.values()):
            return value      # a small immutable-style record (e.g. Kinematics): replaced whole
        return _SKIP
    if isinstance(value, list) and all(isinstance(v, (_SCALARS, np.ndarray)) for v in value):
        return [v.copy() if isinstance(v, np.ndarray) else v for v in value]
    if isinstance(value, dict) and all(isinstance(v, (_SCALARS, np.ndarray)) for v in value.values()):
        return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in value.items()}
    return _SKIP


_SKIP = object()


def capture(obj) -> dict:
    out = {}
    for name, value in vars(obj).items():
        saved = _numeric(value)
        if saved is not _SKIP:
            out[name] = saved
    return out


def restore(obj, saved: dict) -> None:
    for name, value in saved.items():
        current = getattr(obj, name, None)
        if isinstance(value, np.ndarray) and isinstance(current, np.ndarray) \
                and current.shape == value.shape and current.dtype == value.dtype:
            np.copyto(current, value)
        elif isinstance(value, dict) and isinstance(current, dict):
            for k, v in value.items():
                if isinstance(v, np.ndarray) and isinstance(current.get(k), np.ndarray) \
                        and current[k].shape == v.shape:
                    np.copyto(current[k], v)
                else:
                    current[k] = v
        else:
            setattr(obj, name, value)


def stateful_objects(loop) -> dict[str, object]:
    """Every object whose attributes make up the run's state, by a stable name."""
    objs: dict[str, object] = {"loop": loop, "stats": loop.stats}
    if loop.solver is not None:
        s = loop.solver
        objs.update({"fluid": s, "particles": s.state, "rates": s.rates, "grid": s.grid})
    for i, body in enumerate(loop.bodies):
        objs[f"body{i}"] = body
        objs[f"body{i}.motion"] = body.motion
    for i, solid in enumerate(loop.solids):
        objs[f"solid{i}"] = solid
        objs[f"solid{i}.solver"] = solid.solver
    for i, e in enumerate(loop.elastic):
        objs[f"elastic{i}"] = e
        objs[f"elastic{i}.body"] = e.body
        objs[f"elastic{i}.solver"] = e.body.solver
    for i, obs in enumerate(loop.observers):
        objs[f"observer{i}"] = obs
        for j, probe in enumerate(getattr(obs, "probes", [])):
            objs[f"observer{i}.probe{j}"] = probe
        for attr in ("sink", "writer"):
            if hasattr(obs, attr):
                objs[f"observer{i}.{attr}"] = getattr(obs, attr)
    return objs


def write_checkpoint(run_dir: Path, loop, meta: dict) -> Path:
    """All state to run_dir/checkpoint.pkl through a temporary file and a rename."""
    payload = {"meta": meta, "state": {name: capture(obj) for name, obj in stateful_objects(loop).items()}}
    path = run_dir / FILE
    tmp = path.with_suffix(".pkl.tmp")
    with open(tmp, "wb") as fh:
        pickle.dump(payload, fh, protocol=pickle.HIGHEST_PROTOCOL)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


def read_checkpoint(run_dir: Path) -> dict:
    with open(run_dir / FILE, "rb") as fh:
        return pickle.load(fh)


def restore_loop(loop, payload: dict) -> None:
    objs = stateful_objects(loop)
    state = payload["state"]
    missing = sorted(set(state) ^ set(objs))
    if missing:
        raise ValueError(f"checkpoint does not fit this scene (objects differ: {missing})")
    for name, obj in objs.items():
        restore(obj, state[name])
