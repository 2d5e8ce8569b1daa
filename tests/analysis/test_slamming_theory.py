"""The package's slamming theory against curves computed independently for this project."""

import numpy as np
import pytest

from tests.conftest import ROOT
from wcsph_spim.analysis.reference import read_reference_csv
from wcsph_spim.analysis.slamming_theory import WedgeDrop, solve

FILES = {
    ("vonkarman", False): "case1_theory_vonkarman_constV.csv",
    ("wagner", False): "case1_theory_wagner_constV.csv",
    ("gw", False): "case1_theory_gw_constV.csv",
    ("vonkarman", True): "case1_theory_vonkarman_freefall_M241perm.csv",
    ("wagner", True): "case1_theory_wagner_freefall_M241perm.csv",
    ("gw", True): "case1_theory_gw_freefall_M241perm.csv",
}


@pytest.mark.parametrize("model,free_fall", sorted(FILES))
def test_wedge_theory_matches_independent_curves_within_one_percent(model, free_fall):
    ref = read_reference_csv(ROOT / "reference" / FILES[(model, free_fall)])
    drop = WedgeDrop(deadrise_deg=30.0, half_breadth_m=0.25, initial_speed_m_per_s=6.15,
                     mass_kg_per_m=241.0 if free_fall else None)
    ours = solve(drop, model, dt_s=1e-5)
    t_ref = ref[:, 0]
    inside = t_ref <= ours["t_s"][-1]
    assert inside.sum() > 50
    for col, key in ((1, "zeta_m"), (2, "V_m_per_s"), (3, "c_m"), (4, "F_N_per_m")):
        theirs = ref[inside, col]
        mine = np.interp(t_ref[inside], ours["t_s"], ours[key])
        scale = np.max(np.abs(theirs))
        assert np.max(np.abs(mine - theirs)) <= 0.01 * scale, key
    # the peaks of CASES.md (free fall): GW 28.0 kN/m at 13.1 ms, Wagner 34.4 at 11.5, vK 22.5 at 18.4
    if free_fall:
        peak = {"gw": (28.0e3, 0.0131), "wagner": (34.4e3, 0.0115), "vonkarman": (22.5e3, 0.0184)}[model]
        i = int(np.argmax(ours["F_N_per_m"]))
        assert ours["F_N_per_m"][i] == pytest.approx(peak[0], rel=0.01)
        assert ours["t_s"][i] == pytest.approx(peak[1], abs=3e-4)
