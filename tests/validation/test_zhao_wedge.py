"""Slow validation, case 1 (`make validate`): the Zhao et al. (1996) free-fall wedge at dx = 0.01 and
0.005 m against the measured force and drop velocity. Figures and wall times: VALIDATION.md."""

import numpy as np
import pytest

from tests.conftest import CASES
from tests.test_rigid_bodies import running_mean
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("dx", [0.01, 0.005])
def test_zhao_wedge_peak_force_and_velocity_match_the_experiment(dx, tmp_path):
    result = run_case(load_case(CASES / "zhao_wedge.yaml", [f"discretisation.dx_m={dx}",
                                                            "output.field_interval_s=null"]), tmp_path)
    assert result.completed
    h = read_probe_csv(tmp_path / "probes.csv")
    t = h["time_s"]
    force = running_mean(t, h["body_force_y_N_per_m"], 1e-3)   # the measured curve is a smooth by-eye reading
    i = int(np.argmax(force))
    print(f"dx = {dx}: peak {force[i]:.0f} N/m at {1e3 * t[i]:.2f} ms, V(15 ms) = "
          f"{-np.interp(0.015, t, h['body_velocity_y_m_per_s']):.3f} m/s, wall {result.summary['wall_time_s']:.0f} s")
    assert force[i] == pytest.approx(25.8e3, rel=0.10)
    assert t[i] == pytest.approx(0.0145, abs=0.002)
    assert -np.interp(0.015, t, h["body_velocity_y_m_per_s"]) == pytest.approx(5.35, abs=0.1)
