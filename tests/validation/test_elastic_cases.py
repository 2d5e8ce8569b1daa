"""Slow validation, cases 2 and 3 (`make validate`): the paper's elastic cases at its resolutions.
Figures, plots and wall times: VALIDATION.md."""

import numpy as np
import pytest

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("dx", [0.01, 0.005])
def test_scolan_wedge_matches_the_semi_analytical_solution(dx, tmp_path):
    result = run_case(load_case(CASES / "scolan_wedge.yaml", [f"discretisation.dx_m={dx}",
                                                              "output.field_interval_s=null"]), tmp_path)
    assert result.completed
    errors = {(e["column"], e["reference"]): e for e in result.summary["errors"]}
    b = errors[("B_deflection_m", "semi-analytical (Scolan-type)")]
    c = errors[("C_pressure_Pa", "semi-analytical (Scolan-type)")]
    a = errors[("A_pressure_Pa", "semi-analytical (Scolan-type)")]
    h = read_probe_csv(tmp_path / "probes.csv")
    print(f"dx = {dx}: B L2 {b['relative_l2']:.3f}, C peak {c['peak_simulated']:.3g} at "
          f"{c['peak_time_simulated_s']:.5f} s, mean A {a['mean_simulated']:.3g}")
    assert b["relative_l2"] <= 0.10
    assert np.interp(0.0022, h["time_s"], h["B_deflection_m"]) == pytest.approx(11.1e-3, rel=0.10)
    assert c["peak_simulated"] == pytest.approx(29.2e6, rel=0.15)
    assert c["peak_time_simulated_s"] == pytest.approx(1.94e-3, abs=1e-4)
    assert a["mean_simulated"] == pytest.approx(a["mean_reference"], rel=0.15)


def test_stenius_panel_deflection_rises_peaks_between_15_and_25_ms_and_falls(tmp_path):
    result = run_case(load_case(CASES / "stenius_panel.yaml", ["output.field_interval_s=null"]), tmp_path)
    assert result.completed
    h = read_probe_csv(tmp_path / "probes.csv")
    t, w = h["time_s"], h["A_deflection_m"]
    i = int(np.argmax(w))
    print(f"peak deflection {w[i] * 1e3:.2f} mm at {t[i] * 1e3:.1f} ms, wall {result.summary['wall_time_s']:.0f} s")
    assert 0.015 <= t[i] <= 0.025
    assert w[i] > 0.0 and w[-1] < 0.9 * w[i]           # it falls after the peak
    assert np.all(np.diff(w[: np.searchsorted(t, 0.005)]) > -1e-6)    # it rises from the start
