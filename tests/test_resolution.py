"""The graded start lattice of `discretisation.refinement` (docs/NUMERICS-notes.md item 28): what
it builds, what the case validation refuses, and that the size estimate counts it."""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial import cKDTree

from wcsph_spim.case.loader import load_case
from wcsph_spim.size import estimate_size
from wcsph_spim.resolution import Resolution
from wcsph_spim.runner import _build

from tests.conftest import CASES
from wcsph_spim.errors import CaseError

BOX = "{dx_m: %s, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}"


def graded(fine: float, coarse: float = 0.02, bands: int = 4) -> Resolution:
    box = SimpleNamespace(dx_m=fine, x_min_m=0.3, x_max_m=0.7, y_min_m=0.3, y_max_m=0.7, band_supports=bands)
    return Resolution.build(coarse, 1.3, [box])


@pytest.mark.parametrize("fine", [0.01, 0.005, 0.0025])
def test_graded_lattice_tiles_the_block_and_steps_by_at_most_two(fine):
    res = graded(fine)
    x, y, s = res.lattice(0.0, 1.0, 0.0, 1.0)
    assert np.sum(s * s) == pytest.approx(1.0, rel=1e-12)          # every coarse cell filled once
    assert s.min() == pytest.approx(fine) and s.max() == pytest.approx(0.02)
    assert np.all((x > 0) & (x < 1) & (y > 0) & (y < 1))
    # no two particles closer than half the finer one's spacing; neighbours differ by <= 2 in spacing
    i, j = cKDTree(np.column_stack([x, y])).query_pairs(2 * 1.3 * 0.02, output_type="ndarray").T
    r = np.hypot(x[i] - x[j], y[i] - y[j])
    assert np.all(r >= 0.5 * np.minimum(s[i], s[j]) - 1e-12)
    near = r < 1.5 * np.maximum(s[i], s[j])
    assert np.max(np.maximum(s[i], s[j])[near] / np.minimum(s[i], s[j])[near]) <= 2.0 + 1e-9
    counts = res.counts(0.0, 1.0, 0.0, 1.0)
    assert counts == {float(v): int(np.sum(np.isclose(s, v))) for v in np.unique(s)}


def test_each_intermediate_band_spans_its_supports():
    res = graded(0.0025)                       # levels 0.0025 (box), 0.005, 0.01, then 0.02
    widths = res.boxes[0].band_widths_m
    assert len(widths) == 2
    for width, spacing in zip(widths, (0.005, 0.01)):
        assert width >= 4 * 2 * 1.3 * spacing - 1e-12
        assert width / 0.02 == pytest.approx(round(width / 0.02), abs=1e-9)      # whole coarse cells


def test_refined_scene_has_the_estimated_particles_with_their_masses_and_h():
    loaded = load_case(CASES / "hydrostatic_tank.yaml", [f"discretisation.refinement=[{BOX % 0.01}]"])
    scene, _, solver = _build(loaded)
    s = scene.initial
    nf = s.n_fluid
    spacing = s.h[:nf] / 1.3
    assert set(np.round(spacing, 9)) == {0.01, 0.02}
    np.testing.assert_allclose(s.mass[:nf], s.rho[:nf] * spacing ** 2)     # the start density times the cell
    assert estimate_size(loaded.case).fluid == nf
    inside = (s.x[:nf] > 0.3) & (s.x[:nf] < 0.7) & (s.y[:nf] > 0.3) & (s.y[:nf] < 0.7)
    assert np.allclose(spacing[inside], 0.01)
    assert solver.grid.n_levels == 2 and solver.h_min == pytest.approx(0.013)


@pytest.mark.parametrize("entry, message", [
    ("{dx_m: 0.006, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}", "must be 2, 4, 8 or 16"),
    ("{dx_m: 0.01, x_min_m: 0.0, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}", "inside the tank"),
    ("{dx_m: 0.01, x_min_m: 0.7, x_max_m: 0.3, y_min_m: 0.3, y_max_m: 0.7}", "x_max_m > x_min_m"),
    ("{dx_m: 0.01, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7, band_supports: 2}", "band_supports"),
])
def test_a_bad_refinement_box_is_refused_naming_the_field(entry, message):
    with pytest.raises(CaseError, match=message) as info:
        load_case(CASES / "hydrostatic_tank.yaml", [f"discretisation.refinement=[{entry}]"])
    assert "discretisation.refinement" in str(info.value)


def test_shifting_with_refinement_is_refused():
    with pytest.raises(CaseError, match="shifting is not available with discretisation.refinement"):
        load_case(CASES / "hydrostatic_tank.yaml", [f"discretisation.refinement=[{BOX % 0.01}]", "fluid.shifting={}"])


def test_solid_nodes_coarser_than_the_water_beside_them_are_refused():
    box = "{dx_m: 0.0025, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.2, y_max_m: 0.3}"
    loaded = load_case(CASES / "scolan_wedge.yaml", ["discretisation.dx_m=0.02", f"discretisation.refinement=[{box}]"])
    with pytest.raises(CaseError, match=r"solids.0.mesh.node_spacing_m = 0.0049\d* m is coarser than the water next to the solid \(0.0025 m"):
        _build(loaded)


FOLLOWING = "{dx_m: 0.02, x_min_m: -0.4, x_max_m: 0.4, y_min_m: -0.2, y_max_m: 0.2, follows: wedge}"
ZHAO_REFINED = ["discretisation.dx_m=0.04", "discretisation.split_merge={}", "references=[]",
                "probes=[{kind: pressure, name: deep, x_m: 0.0, y_m: -0.32}]"]


def test_a_probe_in_a_following_box_reads_with_the_h_of_the_box_where_it_is_now():
    """The wedge's box has moved 0.15 m down over the probe: the probe's kernel is the box's fine h,
    and it reads what the same probe reads inside a fixed box at the moved place."""
    loaded = load_case(CASES / "zhao_wedge.yaml", ZHAO_REFINED + [f"discretisation.refinement=[{FOLLOWING}]"])
    scene, probes, solver = _build(loaded)
    wedge = scene.bodies[0]
    point = probes.rows[0]
    assert point.h_m[0] == pytest.approx(1.3 * 0.04)                     # below the box at the start
    solver.state.y[wedge.start:wedge.stop] -= 0.15
    solver.evaluate()
    assert scene.resolution_map.h_at(point.x_m, point.y_m, solver.state)[0] == pytest.approx(1.3 * 0.02)
    moved = FOLLOWING.replace("y_min_m: -0.2, y_max_m: 0.2, follows: wedge", "y_min_m: -0.35, y_max_m: 0.05")
    fixed = load_case(CASES / "zhao_wedge.yaml", ZHAO_REFINED + [f"discretisation.refinement=[{moved}]"])
    fixed_probe = _build(fixed)[1].rows[0]
    assert fixed_probe.h_m[0] == pytest.approx(1.3 * 0.02)
    assert point.measure(solver) == fixed_probe.measure(solver)
    assert point.measure(solver)[0] > 1000.0                            # in the water, 0.32 m deep


def test_a_following_box_that_would_leave_the_tank_is_refused():
    """Zhao's wedge falls at 6.15 m/s: over 0.12 s its box would fall 0.81 m (in air), through the
    tank's bottom at -1 m."""
    loaded = load_case(CASES / "zhao_wedge.yaml", ZHAO_REFINED + [f"discretisation.refinement=[{FOLLOWING}]",
                                                               "time.end_time_s=0.12"])
    with pytest.raises(CaseError, match=r"refinement.0 follows 'wedge', which takes it .* down to y -1.009 m by "
                                        r"time.end_time_s = 0.12 s: it must stay inside the tank"):
        _build(loaded)


def test_the_front_counts_half_the_spacing_of_the_front_particle():
    """With fine water at the block's right edge the front at the start is that edge, not half a
    coarse spacing beyond it."""
    box = "{dx_m: 0.02, x_min_m: 0.6, x_max_m: 1.4, y_min_m: 0.3, y_max_m: 1.2}"
    loaded = load_case(CASES / "dam_break.yaml", ["discretisation.dx_m=0.04", f"discretisation.refinement=[{box}]"])
    _, probes, solver = _build(loaded)
    front = next(p for p in probes.rows if type(p).__name__ == "FrontPositionProbe")
    assert front.measure(solver)[0] == pytest.approx(1.0, abs=1e-12)
