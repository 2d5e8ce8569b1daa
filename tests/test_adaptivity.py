"""Splitting and merging in a run (docs/NUMERICS-notes.md item 29): a pass splits and merges what it
should and counts it, mass and momentum kept to round-off; a run through a refined box keeps the
water at the map's spacing; the case file refuses it without a map."""

from __future__ import annotations

import math
from types import SimpleNamespace

import h5py
import numpy as np
import pytest

from wcsph_spim.adaptivity import SplitMerge
from wcsph_spim.case.loader import load_case
from wcsph_spim.core import FluidParameters
from wcsph_spim.fluid.solver import FluidSolver
from wcsph_spim.resolution import Resolution, ResolutionMap
from wcsph_spim.runner import _build, run_case
from wcsph_spim.state import ParticleState

from tests.conftest import CASES
from wcsph_spim.errors import CaseError

COARSE, FINE, H_RATIO = 0.04, 0.02, 1.3


def solver_with(x, y, spacing, n_dummy: int = 5) -> FluidSolver:
    """Fluid at (x, y) of the given spacings, moving, and a few tank dummies after it."""
    nf = x.size
    rng = np.random.default_rng(0)
    dx_ = np.linspace(0.1, 2.9, n_dummy)
    xs, ys = np.concatenate([x, dx_]), np.concatenate([y, np.full(n_dummy, -0.02)])
    s = np.concatenate([spacing, np.full(n_dummy, COARSE)])
    state = ParticleState(x=xs, y=ys, vx=np.concatenate([rng.normal(0, 2, nf), np.zeros(n_dummy)]),
                          vy=np.concatenate([rng.normal(0, 2, nf), np.zeros(n_dummy)]),
                          rho=np.full(xs.size, 1000.0), p=np.zeros(xs.size), mass=1000.0 * s ** 2,
                          group=np.concatenate([np.full(nf, -1, np.int32), np.zeros(n_dummy, np.int32)]),
                          n_fluid=nf, h=H_RATIO * s)
    params = FluidParameters(rho0=1000.0, c0=20.0, h=H_RATIO * COARSE, dx=COARSE, gx=0.0, gy=-9.81, alpha=0.1,
                             delta=0.0, hydrostatic_correction=False, surface_threshold=0.0)
    return FluidSolver(params, state, 1, (-0.2, 3.2, -0.2, 3.2), np.zeros((0, 4)),
                       h_range_m=(H_RATIO * FINE, H_RATIO * COARSE))


def adapt(sm: SplitMerge, solver: FluidSolver) -> int | None:
    """A pass put in place as the time loop does; the change in the fluid count (None: no change)."""
    new = sm.adapt(solver)
    return None if new is None else solver.replace_fluid(*new)


def resolution() -> Resolution:
    box = SimpleNamespace(dx_m=FINE, x_min_m=1.0, x_max_m=2.0, y_min_m=1.0, y_max_m=2.0, band_supports=4)
    return Resolution.build(COARSE, H_RATIO, [box])


def test_a_pass_splits_and_merges_the_particles_it_should_and_keeps_mass_and_momentum():
    # 9 coarse particles well inside the box (split), 5 fours of water finer than any level far from
    # it (merge, into water of the box's spacing, isolated: it stays), 6 coarse particles far from it
    # and 3 of the box's spacing in it (left alone)
    cx, cy = (a.ravel() for a in np.meshgrid([1.3, 1.5, 1.7], [1.3, 1.5, 1.7]))
    quads_x = np.concatenate([q + np.array([-0.005, 0.005, -0.005, 0.005]) for q in np.linspace(0.3, 0.7, 5)])
    quads_y = np.tile(2.7 + np.array([-0.005, -0.005, 0.005, 0.005]), 5)
    x = np.concatenate([cx, quads_x, np.linspace(2.6, 2.9, 6), [1.5, 1.55, 1.6]])
    y = np.concatenate([cy, quads_y, np.full(6, 0.3), [1.5 + 0.0, 1.52, 1.54]])
    spacing = np.concatenate([np.full(9, COARSE), np.full(20, FINE / 2), np.full(6, COARSE), np.full(3, FINE)])
    solver = solver_with(x, y, spacing)
    s = solver.state
    before = {k: getattr(s, k).copy() for k in ("mass", "vx", "vy", "x", "y", "ident")}
    nf0 = s.n_fluid
    sm = SplitMerge(resolution_map=ResolutionMap(resolution()), interval_steps=10, next_ident=int(s.ident.max()) + 1)
    delta = adapt(sm, solver)
    assert (sm.splits, sm.merges) == (9, 5)
    assert delta == 9 * 3 - 5 * 3 == s.n_fluid - nf0
    nf = s.n_fluid
    m = s.mass[:nf]
    assert math.fsum(m) == pytest.approx(math.fsum(before["mass"][:nf0]), rel=1e-15, abs=0)
    scale = math.fsum(before["mass"][:nf0] * np.hypot(before["vx"][:nf0], before["vy"][:nf0]))
    for v in ("vx", "vy"):
        assert abs(math.fsum(m * getattr(s, v)[:nf]) - math.fsum(before["mass"][:nf0] * before[v][:nf0])) < 1e-15 * scale
    assert sm.max_mass_change < 1e-15 and sm.max_momentum_change < 1e-15
    # the dummies kept their data, after the new fluid; every particle's number is its own
    np.testing.assert_array_equal(s.x[nf:], before["x"][nf0:])
    np.testing.assert_array_equal(s.group[nf:], 0)
    assert np.unique(s.ident).size == s.n
    # the spacing now matches the map: the box's coarse water split, the far fine water merged
    spacing_now = s.h[:nf] / H_RATIO
    in_box = (s.x[:nf] > 1.0) & (s.x[:nf] < 2.0) & (s.y[:nf] > 1.0) & (s.y[:nf] < 2.0)
    assert np.allclose(spacing_now[in_box], FINE)
    assert np.sum(np.isclose(spacing_now, FINE / 2)) == 0
    assert np.sum(np.isclose(spacing_now, COARSE)) == 6
    assert np.sum(np.isclose(spacing_now, FINE)) == 9 * 4 + 5 + 3
    assert solver.rates.ax.size == nf and solver.grid.cell_of.size == s.n
    assert adapt(sm, solver) is None              # nothing left to do: a second pass changes nothing


def run_split_merge(out, case_file: str, dx: float, box: str, extra: list[str]):
    """(loaded case, summary) of a completed run with one refinement box and a pass every 5 steps."""
    loaded = load_case(CASES / case_file, [f"discretisation.dx_m={dx}", f"discretisation.refinement=[{box}]",
                                           "discretisation.split_merge={interval_steps: 5}", *extra])
    s = run_case(loaded, out).summary
    assert s["status"] == "completed", s["message"]
    return loaded, s


def test_dam_break_through_a_refined_box_keeps_its_mass_and_the_maps_spacing(tmp_path):
    box = "{dx_m: 0.05, x_min_m: 0.6, x_max_m: 1.6, y_min_m: 0.6, y_max_m: 1.6}"
    loaded, s = run_split_merge(tmp_path / "r", "dam_break.yaml", 0.1, box,
                                ["time.end_time_s=0.7", "output.field_interval_s=0.1"])
    assert s["refinement_kind"] == "split_merge"
    sm = s["split_merge"]
    assert sm["splits"] > 20 and sm["merges"] > 10                 # the column's water left the box and entered it
    assert sm["max_mass_change_per_pass"] < 1e-15 and sm["max_momentum_change_per_pass"] < 1e-15
    with h5py.File(tmp_path / "r" / "fields.h5") as h5:
        frames = sorted(k for k in h5 if k.startswith("frame_"))
        last = h5[frames[-1]]
        counts = [h5[f]["pressure_Pa"].shape[0] for f in frames]
        fluid = last["kind"][()] == 0
        x, y = last["position_m"][()][fluid, :2].T
        spacing = last["smoothing_length_m"][()][fluid] / 1.3
        assert len(set(counts)) > 1          # the particle count changed, and every frame says its own
        assert np.unique(last["particle_id"][()]).size == fluid.size     # every particle its own number
    scene, _, _ = _build(loaded)
    start_mass = math.fsum(scene.initial.mass[: scene.initial.n_fluid])
    assert s["fluid_mass_kg_per_m"] == pytest.approx(start_mass, rel=1e-13, abs=0)
    # deep in the box the water is fine, far from it coarse (one pass behind at most: a band's margin)
    deep = (x > 0.8) & (x < 1.4) & (y > 0.8) & (y < 1.4)
    assert np.allclose(spacing[deep], 0.05)
    assert (tmp_path / "r" / "fields.xdmf").read_text().count("connectivity") == len(frames)


def test_split_merge_without_a_refinement_map_is_refused():
    with pytest.raises(CaseError, match="discretisation.split_merge needs discretisation.refinement"):
        load_case(CASES / "dam_break.yaml", ["discretisation.split_merge={}"])


def test_a_box_that_follows_the_wedge_refines_the_water_where_the_wedge_goes(tmp_path):
    box = "{dx_m: 0.02, x_min_m: -0.4, x_max_m: 0.4, y_min_m: -0.2, y_max_m: 0.2, follows: wedge}"
    loaded, s = run_split_merge(tmp_path / "r", "zhao_wedge.yaml", 0.04, box,
                                ["output.field_interval_s=0.03", "references=[]"])
    with h5py.File(tmp_path / "r" / "fields.h5") as h5:
        frames = sorted(k for k in h5 if k.startswith("frame_"))
        first, last = h5[frames[0]], h5[frames[-1]]
        # the wedge's dummies are the last ones (after the tank's)
        drop = [float(np.mean(f["position_m"][()][f["kind"][()] == 1, 1][-200:])) for f in (first, last)]
        fluid = last["kind"][()] == 0
        x, y = last["position_m"][()][fluid, :2].T
        spacing = last["smoothing_length_m"][()][fluid] / 1.3
    moved = drop[1] - drop[0]
    assert moved < -0.1                                   # the wedge went 0.1 m and more into the water
    # the water the box reached is fine, down to its moved bottom; well below the start box it was
    # coarse at the start and was split on the way
    reached = (np.abs(x) < 0.3) & (y > -0.2 + moved + 0.05) & (y < -0.2 - 0.02)
    assert reached.sum() > 20 and np.allclose(spacing[reached], 0.02)
    assert s["split_merge"]["splits"] > 50
    assert s["split_merge"]["max_momentum_change_per_pass"] < 1e-15


def test_a_box_that_follows_nothing_known_is_refused():
    box = "{dx_m: 0.02, x_min_m: -0.4, x_max_m: 0.4, y_min_m: -0.2, y_max_m: 0.2, follows: hull}"
    with pytest.raises(CaseError, match=r"refinement.0.follows = 'hull': must name a body or solid \(here \['wedge'\]\)"):
        load_case(CASES / "zhao_wedge.yaml", ["discretisation.dx_m=0.04", f"discretisation.refinement=[{box}]",
                                             "discretisation.split_merge={}"])


def test_a_split_or_merge_waits_while_its_new_particles_would_sit_on_water_that_stays():
    # a coarse particle in the box with a fine one where a daughter would go, and a four far from
    # the box with a coarse particle at its centre: neither changes until there is room
    x = np.array([1.5, 1.5 - 0.01, 0.3 - 0.005, 0.3 + 0.005, 0.3 - 0.005, 0.3 + 0.005, 0.3, 2.6])
    y = np.array([1.5, 1.5 - 0.01, 2.7 - 0.005, 2.7 - 0.005, 2.7 + 0.005, 2.7 + 0.005, 2.7, 0.3])
    spacing = np.array([COARSE, FINE, FINE / 2, FINE / 2, FINE / 2, FINE / 2, COARSE, COARSE])
    solver = solver_with(x, y, spacing)
    sm = SplitMerge(resolution_map=ResolutionMap(resolution()), interval_steps=10, next_ident=100)
    assert adapt(sm, solver) is None and (sm.splits, sm.merges) == (0, 0)
    solver.state.x[[1, 6]] += 0.3                       # the water moves away: now there is room
    assert adapt(sm, solver) is not None and (sm.splits, sm.merges) == (1, 1)


def test_a_step_with_a_pass_and_a_reorder_sorts_the_fluid_once(tmp_path, monkeypatch):
    """A split/merge pass that changed the water has just cell-ordered it: the reorder that falls on
    the same step would sort it again for nothing."""
    from wcsph_spim.timeloop import TimeLoop

    sorts, per_step = [0], []
    original_sort, original_step = FluidSolver.sort_fluid_by_cell, TimeLoop._one_step

    def counting_sort(self):
        sorts[0] += 1
        original_sort(self)

    def one_step(self, eps):
        before = sorts[0]
        original_step(self, eps)
        per_step.append(sorts[0] - before)

    monkeypatch.setattr(FluidSolver, "sort_fluid_by_cell", counting_sort)
    monkeypatch.setattr(TimeLoop, "_one_step", one_step)
    box = "{dx_m: 0.05, x_min_m: 0.6, x_max_m: 1.6, y_min_m: 0.6, y_max_m: 1.6}"
    _, s = run_split_merge(tmp_path / "r", "dam_break.yaml", 0.1, box,
                           ["time.end_time_s=0.3", "time.reorder_interval_steps=5", "output.field_interval_s=null"])
    assert s["split_merge"]["splits"] + s["split_merge"]["merges"] > 0     # passes changed the water
    assert max(per_step) == 1 and sum(per_step) >= len(per_step) // 5 - 1  # every fifth step sorts, once
