"""Slow validation of `discretisation.refinement` (VALIDATION.md, "Refinement"): a refined run against
the uniform run at its fine spacing, and the still tank with a band. A bar not met is its own test,
marked `bar_not_met` with the numbers (tests/conftest.py)."""

import numpy as np
import pytest

from tests.conftest import CASES, bar_not_met
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

pytestmark = pytest.mark.slow
WEDGE_BOX = "[{dx_m: %s, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.2, y_max_m: 0.3}]"
TANK_BOX = "[{dx_m: 0.01, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}]"


def run(tmp_path_factory, case, overrides):
    out = tmp_path_factory.mktemp(case.split(".")[0])
    result = run_case(load_case(CASES / case, overrides + ["output.field_interval_s=null"]), out)
    assert result.completed and result.summary["wall_penetrations"] == 0
    return result.summary, read_probe_csv(out / "probes.csv")


@pytest.fixture(scope="module")
def scolan_pair(tmp_path_factory):
    """Case 3 at dx 0.02 far and 0.01 within 0.1 m of the wedge, and uniform at 0.01."""
    refined = run(tmp_path_factory, "scolan_wedge.yaml",
                  ["discretisation.dx_m=0.02", f"discretisation.refinement={WEDGE_BOX % 0.01}"])
    uniform = run(tmp_path_factory, "scolan_wedge.yaml", ["discretisation.dx_m=0.01"])
    return refined, uniform


@pytest.mark.bar(case="refinement, case 3 (0.02 far, 0.01 box)", quantity="B history against uniform 0.01", reference="uniform run", bar="2 % L2", command="wcsph-spim run cases/scolan_wedge.yaml --dx 0.02 --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.2, y_max_m: 0.3}]\" --out A; wcsph-spim run cases/scolan_wedge.yaml --dx 0.01 --out B; wcsph-spim compare A B")
def test_refined_slam_reproduces_the_uniform_run_at_its_fine_spacing(scolan_pair, record_property):
    """B's history within 2 % of the uniform run's (issue 17's bar, here at a fine spacing the fast
    machine can afford twice), with at most half its particles."""
    (s_ref, h_ref), (s_uni, h_uni) = scolan_pair
    t = h_uni["time_s"]
    b_ref = np.interp(t, h_ref["time_s"], h_ref["B_deflection_m"])
    diff = np.sqrt(np.mean((b_ref - h_uni["B_deflection_m"]) ** 2) / np.mean(h_uni["B_deflection_m"] ** 2))
    record_property("ours", f"{diff:.2%} L2, {s_ref['particles']['fluid'] / s_uni['particles']['fluid']:.2f} of the particles")
    print(f"B history refined vs uniform: {diff:.4f}; particles {s_ref['particles']['fluid']} / "
          f"{s_uni['particles']['fluid']}; wall {s_ref['wall_time_s']:.1f} / {s_uni['wall_time_s']:.1f} s")
    assert diff < 0.02
    assert s_ref["particles"]["fluid"] < 0.5 * s_uni["particles"]["fluid"]
    assert set(s_ref["fluid_particles_by_spacing_m"]) == {"0.01", "0.02"}


@pytest.mark.bar(case="refinement, case 3 (0.02 far, 0.01 box)", quantity="A load mean 0.2-1 ms against uniform", reference="uniform run", bar="2 %", command="wcsph-spim run cases/scolan_wedge.yaml --dx 0.02 --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.2, y_max_m: 0.3}]\" --out A; wcsph-spim run cases/scolan_wedge.yaml --dx 0.01 --out B; wcsph-spim compare A B")
def test_refined_slam_load_at_a_matches_the_uniform_run(scolan_pair, record_property):
    """Issue 17's bar: the load at A, mean over the reference window 0.2-1 ms, within 2 % of the
    uniform run's."""
    (_, h_ref), (_, h_uni) = scolan_pair
    window = (h_uni["time_s"] >= 2e-4) & (h_uni["time_s"] <= 1e-3)
    ratio = (np.interp(h_uni["time_s"][window], h_ref["time_s"], h_ref["A_load_pressure_Pa"]).mean()
             / h_uni["A_load_pressure_Pa"][window].mean())
    record_property("ours", f"{ratio:.3f}")
    print(f"A load mean refined / uniform: {ratio:.4f}")
    assert ratio == pytest.approx(1.0, abs=0.02)


@pytest.mark.bar(case="refinement, case 3 (0.02 far, 0.01 box)", quantity="C load peak against uniform", reference="uniform run", bar="2 %", command="wcsph-spim run cases/scolan_wedge.yaml --dx 0.02 --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.2, y_max_m: 0.3}]\" --out A; wcsph-spim run cases/scolan_wedge.yaml --dx 0.01 --out B; wcsph-spim compare A B")
@bar_not_met("the C load peak of the 0.02 / 0.01 run is 0.928 of the "
             "uniform 0.01 run's (bar 2 %; 0.980 at 0.01 / 0.005 against uniform 0.005, 1.004 at "
             "0.01 / 0.0025 against uniform 0.0025: VALIDATION.md, 'Refinement')")
def test_refined_slam_load_peak_at_c_matches_the_uniform_run(scolan_pair, record_property):
    (_, h_ref), (_, h_uni) = scolan_pair
    ratio = h_ref["C_load_pressure_Pa"].max() / h_uni["C_load_pressure_Pa"].max()
    record_property("ours", f"{ratio:.3f}")
    print(f"C load peak refined / uniform: {ratio:.4f}")
    assert ratio == pytest.approx(1.0, abs=0.02)


@pytest.fixture(scope="module")
def following_box(scolan_pair, tmp_path_factory):
    """A smaller box that moves with the wedge (split on the way, NUMERICS-notes item 29)."""
    box = "[{dx_m: 0.01, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.12, y_max_m: 0.3, follows: wedge}]"
    return run(tmp_path_factory, "scolan_wedge.yaml", ["discretisation.dx_m=0.02", f"discretisation.refinement={box}",
                                                       "discretisation.split_merge={interval_steps: 10}"])


def test_a_box_that_follows_the_wedge_splits_water_keeping_mass_and_momentum(following_box):
    s_fol, _ = following_box
    sm = s_fol["split_merge"]
    assert sm["splits"] > 0 and sm["max_mass_change_per_pass"] < 1e-15 and sm["max_momentum_change_per_pass"] < 1e-15


@pytest.mark.bar(case="refinement, case 3, box following the wedge", quantity="B history against uniform 0.01", reference="uniform run", bar="2 % L2", command="wcsph-spim run cases/scolan_wedge.yaml --dx 0.02 --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: -0.7, x_max_m: 0.7, y_min_m: -0.12, y_max_m: 0.3, follows: wedge}]\" --set \"discretisation.split_merge={interval_steps: 10}\" --out A; wcsph-spim run cases/scolan_wedge.yaml --dx 0.01 --out B; wcsph-spim compare A B")
@bar_not_met("with the box following the wedge (split on the way) B's history is 2.53 % (L2) off the uniform "
             "0.01 run's (2.86 % before splits waited for room), against 0.89 % for the fixed box: VALIDATION.md, "
             "'Refinement'")
def test_slam_in_a_box_that_follows_the_wedge_reproduces_the_uniform_run(following_box, scolan_pair, record_property):
    """B's history within 2 % of the uniform 0.01 run's."""
    s_fol, h_fol = following_box
    _, (s_uni, h_uni) = scolan_pair
    b = np.interp(h_uni["time_s"], h_fol["time_s"], h_fol["B_deflection_m"])
    diff = np.sqrt(np.mean((b - h_uni["B_deflection_m"]) ** 2) / np.mean(h_uni["B_deflection_m"] ** 2))
    record_property("ours", f"{diff:.2%} L2")
    print(f"B history following box vs uniform: {diff:.4f}; particles {s_fol['particles']['fluid']} / "
          f"{s_uni['particles']['fluid']}")
    assert diff < 0.02


@pytest.fixture(scope="module")
def tanks(tmp_path_factory):
    refined = run(tmp_path_factory, "hydrostatic_tank.yaml",
                  ["discretisation.dx_m=0.02", f"discretisation.refinement={TANK_BOX}"])
    uniform = run(tmp_path_factory, "hydrostatic_tank.yaml", ["discretisation.dx_m=0.02"])
    return refined, uniform


@pytest.mark.bar(case="refinement, still tank (0.02, a 0.01 box)", quantity="kinetic energy at 5 s", reference="uniform tank", bar="at most the uniform's", command="wcsph-spim run cases/hydrostatic_tank.yaml --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}]\"")
def test_still_tank_with_a_band_settles_at_least_as_well_as_the_uniform_tank(tanks, record_property):
    (_, h_ref), (_, h_uni) = tanks
    ke_ref, ke_uni = h_ref["fluid_kinetic_energy_J_per_m"][-1], h_uni["fluid_kinetic_energy_J_per_m"][-1]
    record_property("ours", f"{ke_ref:.2g} against {ke_uni:.2g} J/m")
    print(f"KE at 5 s: refined {ke_ref:.3e}, uniform {ke_uni:.3e} J/m")
    assert ke_ref <= ke_uni


@pytest.mark.bar(case="refinement, still tank (0.02, a 0.01 box)", quantity="probes against rho0 g depth", reference="rho0 g depth", bar="1 %", command="wcsph-spim run cases/hydrostatic_tank.yaml --set \"discretisation.refinement=[{dx_m: 0.01, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}]\"")
@bar_not_met("with a factor-two box (coarse dx 0.02) the probes read "
             "1.015 / 0.999 / 1.020 (box centre) / 0.994 of rho g depth at 0.98 / 0.75 / 0.50 / 0.25 m "
             "(bar 1 %; the uniform tank 1.010 / 1.009 / 1.002 / 1.006): VALIDATION.md, 'Refinement'")
def test_still_tank_with_a_band_reads_rho_g_depth_within_one_percent(tanks, record_property):
    (_, h_ref), _ = tanks
    settled = h_ref["time_s"] >= 4.0
    worst = 0.0
    for name, y in (("bottom", 0.02), ("depth_0p75m", 0.25), ("depth_0p50m", 0.5), ("depth_0p25m", 0.75)):
        ratio = h_ref[f"{name}_pressure_Pa"][settled].mean() / (1000.0 * 9.81 * (1.0 - y))
        worst = max(worst, abs(ratio - 1.0))
    record_property("ours", f"within {worst:.1%}")
    assert worst < 0.01
