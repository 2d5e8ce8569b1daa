"""Fluid physics on problems with known answers: hydrostatics and the dam break."""

import numpy as np
import pytest

from tests.conftest import bar_not_met
from wcsph_spim.analysis.reference import load_curve
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

G = 9.81
RHO0 = 1000.0


PEC_SETTLING = bar_not_met(
    "with predict_evaluate_correct the start lattice's rearrangement (peak 0.074 J/m near 2.2 s) has decayed "
    "to 3.1 % of its peak at 5 s (0.75 % with the predictor-corrector; 3.3 / 0.85 % with PEC at CFL 0.1 / "
    "0.05): the settling of this event is dt-sensitive and PEC damps it more slowly (VALIDATION.md, 'Integrators')")
SHIFTING_COARSE_TANK = bar_not_met(
    "with fluid.shifting the probe 0.25 m under the surface reads +3.9 % of rho g depth at dx 0.05 (bar 2 %); "
    "at dx 0.02 every probe is within 2 % (NUMERICS-notes D5)")


@pytest.fixture(scope="module")
def still_tank(tmp_path_factory):
    """still_tank(variant) -> (loaded, result, history): the still column with an integrator, and
    with particle shifting ("...+shifting"), one run per variant, kept."""
    from tests.conftest import CASES, once_per_key

    def run(variant):
        integrator, _, shifting = variant.partition("+")
        loaded = load_case(CASES / "hydrostatic_tank.yaml",
                           ["discretisation.dx_m=0.05", "probes.0.y_m=0.05", "output.field_interval_s=null",
                            f"time.integrator={integrator}", f"fluid.shifting={'{}' if shifting else 'null'}"])
        result = run_case(loaded, tmp_path_factory.mktemp("hydrostatic"))
        return loaded, result, read_probe_csv(result.out_dir / "probes.csv")
    return once_per_key(run)


PEC, PC, SHIFTED = "predict_evaluate_correct", "predictor_corrector", "predict_evaluate_correct+shifting"


@pytest.mark.parametrize("variant", [PEC, PC, pytest.param(SHIFTED, marks=SHIFTING_COARSE_TANK)])
def test_hydrostatic_pressure_matches_rho_g_h(still_tank, variant):
    loaded, result, history = still_tank(variant)
    assert result.completed
    surface = loaded.case.still_water_level_m
    settled = history["time_s"] >= 4.0
    for probe in loaded.case.probes:
        if probe.kind != "pressure":
            continue
        expected = RHO0 * G * (surface - probe.y_m)
        measured = history[probe.column][settled].mean()
        assert measured == pytest.approx(expected, rel=0.02), probe.name


@pytest.mark.parametrize("variant", [PEC, PC, SHIFTED])
def test_hydrostatic_column_stays_in_its_tank_at_its_density(still_tank, variant):
    _, result, _ = still_tank(variant)
    assert result.completed
    assert result.summary["wall_penetrations"] == 0
    assert result.summary["max_density_deviation"] < 0.01


@pytest.mark.parametrize("variant", [pytest.param(PEC, marks=PEC_SETTLING), PC, SHIFTED])
def test_hydrostatic_column_comes_to_rest(still_tank, variant):
    _, _, history = still_tank(variant)
    energy = history["fluid_kinetic_energy_J_per_m"]
    # the square start lattice rearranges once (peak near t = 2 s); viscosity then damps it
    t = history["time_s"]
    one_second_before = np.interp(t[-1] - 1.0, t, energy)
    assert energy[-1] < 0.01 * energy.max()
    assert energy[-1] < 0.5 * one_second_before


def test_dam_break_front_follows_koshizuka_oka(tmp_path):
    from tests.conftest import CASES, ROOT

    loaded = load_case(CASES / "dam_break.yaml", ["discretisation.dx_m=0.04", "time.end_time_s=0.58",
                                                  "output.field_interval_s=null"])
    result = run_case(loaded, tmp_path)
    assert result.completed and result.summary["wall_penetrations"] == 0
    history = read_probe_csv(tmp_path / "probes.csv")
    reference = load_curve(ROOT / "reference" / "dam_break_front_koshizuka_oka_1996.csv", "K&O",
                           time_scale_s=1.0 / np.sqrt(2 * G / 1.0))
    scaled = reference.t_s * np.sqrt(2 * G)
    window = (scaled >= 0.5) & (scaled <= 2.5)
    assert window.sum() >= 5
    simulated = np.interp(reference.t_s[window], history["time_s"], history["front_x_m"])
    relative = np.abs(simulated - reference.value[window]) / reference.value[window]
    assert relative.max() < 0.10, relative
    # the summary computes the same comparison from the case's own reference entry
    assert result.summary["errors"][0]["relative_l2"] < 0.10


def test_shifting_strength_is_its_own_not_the_time_steps_cfl(cases_dir):
    from wcsph_spim.case.loader import load_case
    from wcsph_spim.scene import fluid_parameters

    base = ["fluid.shifting={}", "time.cfl=0.1"]
    assert fluid_parameters(load_case(cases_dir / "hydrostatic_tank.yaml", base).case).shift_cfl == 0.25
    own = load_case(cases_dir / "hydrostatic_tank.yaml", base + ["fluid.shifting.cfl=0.4"]).case
    assert fluid_parameters(own).shift_cfl == 0.4
