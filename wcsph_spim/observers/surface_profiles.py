"""Surface profiles (`surface_profile` probes): load windows tiling a stretch of a rigid body's
outline or an elastic solid's face, sampled into their own file (docs/NUMERICS-notes.md item 32;
what the run's history becomes afterwards is `analysis/surface_profile.py`)."""

from __future__ import annotations

from dataclasses import dataclass

from ..bodies.geometry import outline_tiles
from ..bodies.rigid import RigidBody
from ..case.probe_schema import SurfaceProfileProbe
from ..errors import CaseError
from ..fluid.solver import FluidSolver
from ..scene import Scene
from .body_probes import BodyLoadProbes
from .solid_probes import SolidLoadValue, face_segments


@dataclass
class SurfaceProfileValue:
    """A `surface_profile` probe's row: the load pressure of each window tiling the stretch [Pa]
    (`BodyLoadProbes` with `OutlineTiles` on a body, `SolidLoadValue`s on a solid), then a body's keel depth [m] and
    entry speed (downward positive) [m/s], which the self-similar profile scales by."""

    columns: list[str]
    windows: list            # objects with measure(solver) -> list of window pressures
    body: RigidBody | None
    still_water_level_m: float

    def measure(self, solver: FluidSolver, loop=None) -> list[float]:
        row = [v for w in self.windows for v in w.measure(solver)]
        if self.body is not None:
            row += [self.body.keel_depth(self.still_water_level_m), -float(self.body.motion.now.vy)]
        return row


def build_surface_profiles(scene: Scene) -> list[tuple[SurfaceProfileProbe, SurfaceProfileValue]]:
    """(probe, observer) of each `surface_profile` probe: its windows tile the stretch and meet."""
    case = scene.case
    out = []
    for p in case.probes:
        if not isinstance(p, SurfaceProfileProbe):
            continue
        width = p.length_m / p.windows
        _, cx, cy = p.window_centres_m()
        loads = [f"{p.name}_{c}" for c in p.profile_columns[: p.windows]]
        if p.body is not None:
            body = scene.system(p.body)
            body_h = float(scene.initial.h[body.start])
            try:
                tiles = outline_tiles(body.vertices, p.start_m, p.end_m, p.windows, case.discretisation.dx_m)
            except ValueError as exc:
                raise CaseError(f"probes.{case.probes.index(p)} ({p.name}): {exc}") from None
            windows = [BodyLoadProbes(columns=loads, body=body, windows=tiles, n_fluid=scene.initial.n_fluid,
                                      spacing_m=body_h / case.discretisation.smoothing_length_ratio)]
        else:
            body, e = None, scene.system(p.solid)
            segments = face_segments(e, p.face)
            windows = []
            for name, x, y in zip(loads, cx, cy):
                segment, nodes, weights, length = e.body.surface_window(x, y, width, segments)
                windows.append(SolidLoadValue(columns=[name], elastic=e, segment=segment, nodes=nodes,
                                              weights=weights, length_m=length))
        out.append((p, SurfaceProfileValue(columns=p.profile_columns, windows=windows, body=body,
                                           still_water_level_m=case.still_water_level_m)))
    return out
