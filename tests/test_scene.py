"""Scene building: where the water is put and where bodies and solids are put against it."""

import numpy as np
import pytest

from wcsph_spim.case.loader import load_case
from wcsph_spim.core import System
from wcsph_spim.runner import _build
from wcsph_spim.scene import build_scene

from tests.conftest import CASES

BOX = "{dx_m: 0.002375, x_min_m: 0.3, x_max_m: 1.0, y_min_m: -0.12, y_max_m: 0.12}"


@pytest.mark.parametrize("overrides", [
    ["discretisation.dx_m=0.0095"],                           # 52.6 cells deep, 252.6 wide
    ["discretisation.dx_m=0.0095", f"discretisation.refinement=[{BOX}]",
     "solids.0.mesh.node_spacing_m=0.002375"],               # graded: whole coarse cells
    ["discretisation.dx_m=0.0095", "solids.0.start_gap_m=0.01"],
])
def test_solid_starts_its_gap_above_the_surface_of_the_water_the_lattice_holds(overrides):
    # case 2's 0.5 m x 2.4 m block is not whole cells at these dx: the water fills the whole cells
    # only (never past its block or the tank's right wall), and the panel's fluid wall, half a node
    # spacing below its lowest node, lies start_gap_m above that water's surface
    loaded = load_case(CASES / "stenius_panel.yaml", overrides)
    scene, _, _ = _build(loaded)
    s, nf = scene.initial, scene.initial.n_fluid
    spacing = s.h[:nf] / loaded.case.discretisation.smoothing_length_ratio
    surface = float(np.max(s.y[:nf] + 0.5 * spacing))
    block = loaded.case.fluid.blocks[0]
    assert surface == pytest.approx(loaded.case.still_water_level_m, abs=1e-12)
    assert surface <= block.y_max_m and block.y_max_m - surface < 0.0095
    assert np.max(s.x[:nf] + 0.5 * spacing) <= loaded.case.tank.x_max_m + 1e-12
    panel = scene.elastic[0].body
    wall = panel.mesh.nodes[:, 1].min() - 0.5 * panel.node_spacing
    assert wall - surface == pytest.approx(loaded.case.solids[0].start_gap_m, abs=1e-12)
    # the hydrostatic start counts depth from that surface: the top row at half a cell
    top = s.y[:nf] > surface - 0.5 * 0.0095
    np.testing.assert_allclose(s.p[:nf][top], 1000.0 * 9.81 * (surface - s.y[:nf][top]), rtol=1e-12)


def test_rigid_body_starts_its_gap_above_the_surface_of_the_water_the_lattice_holds():
    loaded = load_case(CASES / "zhao_wedge.yaml", ["discretisation.dx_m=0.007", "bodies.0.start_gap_m=0.02"])
    scene, _, _ = _build(loaded)
    s, nf = scene.initial, scene.initial.n_fluid
    surface = float(np.max(s.y[:nf])) + 0.5 * 0.007
    assert surface == pytest.approx(loaded.case.still_water_level_m, abs=1e-12)
    assert surface < loaded.case.fluid.blocks[0].y_max_m             # not whole cells at 7 mm
    body = scene.bodies[0]
    assert -body.keel_depth(surface) == pytest.approx(0.02, abs=1e-12)


def test_each_kind_of_system_offers_the_whole_system_protocol():
    """The time loop, integrators, guards, checkpoint and summary ask every system the same things
    (core.System): a rigid body, an elastic solid in the water and a solid alone each answer all of
    them, and a scene lists each once, in one list."""
    wanted = set(System.__annotations__) | {n for n, v in vars(System).items() if callable(v) and not n.startswith("_")}
    scenes = {"body": ("zhao_wedge.yaml", ["discretisation.dx_m=0.05"]),
              "elastic": ("scolan_wedge.yaml", ["discretisation.dx_m=0.05"]),
              "solid": ("clamped_plate_vibration.yaml", [])}
    for kind, (name, overrides) in scenes.items():
        loaded = load_case(CASES / name, overrides)
        (system,) = build_scene(loaded.case, loaded.directory).systems
        assert system.kind == kind and all(hasattr(system, n) for n in wanted), (kind, wanted - set(dir(system)))
        assert (system.solid is None) == (kind == "body") and (system.group is None) == (kind == "solid")
        assert system.checkpointed_parts(kind + "0")[0][0].startswith(kind + "0")
