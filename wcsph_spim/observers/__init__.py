"""Observers: what a run measures at every sample time (NUMERICS.md section 4), one module a probe
family (fluid, bodies, solids, surface profiles), each registering the builders of its probe kinds
(`registry.py`). A probe is a small object with the CSV columns it fills and a `measure` that reads
the solver; a case without pressure probes builds no pressure sampling."""

from __future__ import annotations

from ..case.probe_schema import SurfaceProfileProbe
from ..scene import Scene
from . import body_probes, fluid_probes, solid_probes  # noqa: F401  (they register their builders)
from .body_probes import BodyLoadProbes, BodyPressureProbes, body_pushes  # noqa: F401
from .recorders import FieldRecorder, ProbeRecorder  # noqa: F401
from .registry import BUILDERS
from .solid_probes import SolidLoadValue, face_segments  # noqa: F401
from .surface_profiles import SurfaceProfileValue, build_surface_profiles  # noqa: F401


def build_probes(scene: Scene) -> list:
    """The observers of every probe the case declares (a surface profile has its own file:
    `build_surface_profiles`); each kind's builder gets that kind's probes together, in case order."""
    by_kind: dict[type, list] = {}
    for p in scene.case.probes:
        if isinstance(p, SurfaceProfileProbe):
            continue
        if type(p) not in BUILDERS:
            raise TypeError(f"probe '{p.name}': no observer is registered for kind {type(p).__name__}")
        by_kind.setdefault(type(p), []).append(p)
    builders = {}                         # a builder serving several kinds gets them together
    for kind, probes in by_kind.items():
        builders.setdefault(BUILDERS[kind], []).extend(probes)
    order = {id(p): i for i, p in enumerate(scene.case.probes)}
    return [o for builder, probes in builders.items() for o in builder(scene, sorted(probes, key=lambda q: order[id(q)]))]
