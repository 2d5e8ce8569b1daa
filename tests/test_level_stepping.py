"""Time steps by level (level_stepping.py): the bins each level takes, momentum kept to round-off
with two levels of boxes around a moving body, and the same water as every particle at the finest
step."""

import numpy as np
import pytest

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.errors import CaseError
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.level_stepping import level_bins
from wcsph_spim.runner import run_case

G = 9.81
BOXES = ("discretisation.refinement=[{dx_m: 0.005, x_min_m: -0.3, x_max_m: 0.3, y_min_m: -0.15, y_max_m: 0.1}]")


def test_each_level_takes_the_largest_power_of_two_step_within_its_own():
    dt0, bins = level_bins(np.array([1.0, 2.0, 4.0, 8.0]))
    assert dt0 == 1.0 and bins.tolist() == [0, 1, 2, 3]
    # a coarse level a little faster than twice the fine one keeps its bin; the finest step shrinks to fit
    dt0, bins = level_bins(np.array([1.0, 1.98, 4.0]))
    assert bins.tolist() == [0, 1, 2] and dt0 == pytest.approx(0.99)
    # neighbouring levels at most one bin apart; a level without water takes what its neighbours allow
    dt0, bins = level_bins(np.array([1.0, 1.0, 64.0, np.inf]))
    assert dt0 == 1.0 and bins.tolist() == [0, 0, 1, 2]
    dt0, bins = level_bins(np.array([np.inf, 1.0, 2.0]))
    assert bins.tolist() == [1, 0, 1]


@pytest.fixture(scope="module")
def wedge_in_two_levels(tmp_path_factory):
    """The Zhao wedge at a constant 6.15 m/s into coarse 0.02 water with a 0.005 box (levels 0.005,
    0.01, 0.02), gravity on, the tank closed: once at the finest step for all, once by level."""
    runs = {}
    for by_level in (False, True):
        out = tmp_path_factory.mktemp(f"by_level_{by_level}")
        loaded = load_case(CASES / "zhao_wedge.yaml", [
            "discretisation.dx_m=0.02", BOXES, f"discretisation.time_steps_by_level={str(by_level).lower()}",
            "time.end_time_s=0.012", "output.field_interval_s=null", "output.probe_interval_s=2e-4",
            "bodies.0.motion={kind: prescribed, velocity_m_per_s: [0.0, -6.15]}",
            "probes=[{kind: body_motion, name: body, body: wedge}, {kind: fluid_momentum, name: fluid},"
            " {kind: impulse, name: on_tank, target: tank}, {kind: impulse, name: on_body, target: wedge},"
            " {kind: kinetic_energy, name: water}]",
            "references=[]"])
        result = run_case(loaded, out)
        runs[by_level] = (result, read_probe_csv(out / "probes.csv"))
    return runs


def test_fluid_momentum_changes_by_weight_minus_wall_and_body_impulses_to_round_off(wedge_in_two_levels):
    result, h = wedge_in_two_levels[True]
    levels = result.summary["time_steps_by_level"]["levels"]
    fine, band, coarse = (lv["steps"] for lv in levels)
    assert coarse < band < fine <= 2 * band <= 4 * coarse    # each level at most twice its coarser neighbour's
    mass = result.summary["fluid_mass_kg_per_m"]
    for axis, g in (("x", 0.0), ("y", -G)):
        change = h[f"fluid_momentum_{axis}_kg_m_per_s_per_m"] - h[f"fluid_momentum_{axis}_kg_m_per_s_per_m"][0]
        expected = mass * g * h["time_s"] - h[f"on_body_impulse_{axis}_N_s_per_m"] - h[f"on_tank_impulse_{axis}_N_s_per_m"]
        scale = np.abs(h["on_tank_impulse_y_N_s_per_m"]).max()
        assert np.max(np.abs(change - expected)) < 1e-9 * scale, axis    # the probe file's 10 digits
    assert np.abs(h["on_body_impulse_y_N_s_per_m"][-1]) > 10.0          # the wedge has pushed the water


def test_levels_at_their_own_steps_give_the_force_of_every_particle_at_the_finest(wedge_in_two_levels):
    (single, a), (levels, b) = wedge_in_two_levels[False], wedge_in_two_levels[True]
    assert single.completed and levels.completed
    window = a["time_s"] > 0.004
    mean_a, mean_b = a["body_force_y_N_per_m"][window].mean(), b["body_force_y_N_per_m"][window].mean()
    assert mean_b == pytest.approx(mean_a, rel=0.02)
    assert levels.summary["time_steps_by_level"]["particle_updates"] < 0.6 * single.summary["steps"] * \
        single.summary["particles"]["fluid"]
    # the finest level takes the steps one step for all would (within the 7 % bin margin)
    assert levels.summary["time_steps_by_level"]["levels"][0]["steps"] == pytest.approx(single.summary["steps"], rel=0.08)
    assert b["water_kinetic_energy_J_per_m"][-1] == pytest.approx(a["water_kinetic_energy_J_per_m"][-1], rel=0.02)


def test_time_steps_by_level_are_refused_without_boxes_or_with_a_fixed_step():
    with pytest.raises(CaseError, match="time_steps_by_level needs discretisation.refinement"):
        load_case(CASES / "zhao_wedge.yaml", ["discretisation.time_steps_by_level=true"])
    with pytest.raises(CaseError, match="a case without fluid has none"):      # not ignored in silence
        load_case(CASES / "clamped_plate_vibration.yaml", ["discretisation.time_steps_by_level=true"])
    with pytest.raises(CaseError, match="time.fixed_dt_s must be null"):
        load_case(CASES / "zhao_wedge.yaml", ["discretisation.dx_m=0.02", BOXES, "discretisation.time_steps_by_level=true",
                                              "time.fixed_dt_s=1e-5"])


def test_time_steps_by_level_are_refused_with_a_solid_coupled_to_the_water():
    # the solid would take the whole cycle as its coupling step: unstable at twice the fluid's step
    # (case 3 at dx 0.04, a 0.02 box, nodes 0.02: density_deviation at 0.57 ms; one step completes)
    with pytest.raises(CaseError, match="not available with a solid coupled to the water"):
        load_case(CASES / "scolan_wedge.yaml", [
            "discretisation.dx_m=0.04", "solids.0.mesh.node_spacing_m=0.02",
            "discretisation.refinement=[{dx_m: 0.02, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.3, y_max_m: 0.3}]",
            "discretisation.time_steps_by_level=true"])
