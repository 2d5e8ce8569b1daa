"""Slow validation, cases 2 and 3 (`make validate`): the paper's elastic cases at its resolutions.
Figures, plots and wall times: VALIDATION.md. Each bar is its own test on one run per dx; bars not
yet met are strict xfails stating the numbers (tests/conftest.py::bar_not_met, on the spacing)."""

import numpy as np
import pytest

from tests.conftest import CASES, once_per_key, spacings
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

pytestmark = pytest.mark.slow
SEMI = "semi-analytical (Scolan-type)"
DX = [0.01, 0.005]


@pytest.fixture(scope="module")
def scolan(tmp_path_factory):
    """scolan(dx) -> (dx, errors by (column, reference), probe history): one run per dx, kept."""
    def run(dx):
        out = tmp_path_factory.mktemp(f"scolan_{dx}")
        result = run_case(load_case(CASES / "scolan_wedge.yaml", [f"discretisation.dx_m={dx}",
                                                                  "output.field_interval_s=null"]), out)
        assert result.completed
        errors = {(e["column"], e["reference"]): e for e in result.summary["errors"]}
        return dx, errors, read_probe_csv(out / "probes.csv")
    return once_per_key(run)


@pytest.mark.bar(case="Scolan wedge (case 3)", quantity="B deflection, relative L2 0.3-2.2 ms", reference="semi-analytical (Scolan-type)", bar="10 %",
                 command="wcsph-spim run cases/scolan_wedge.yaml --dx DX")
@pytest.mark.parametrize("dx", spacings(DX, {
    0.01: "B relative L2 (0.3-2.2 ms) against the semi-analytical curve is 13.5 % at dx 0.01 (bar 10 %); the SPH "
          "loads converge to the generalized-Wagner pressure, the reference uses the linear one (VALIDATION.md, case 3)",
    0.005: "B relative L2 is 13.9 % at dx 0.005 (bar 10 %; VALIDATION.md, case 3)"}))
def test_scolan_mid_span_deflection_follows_the_semi_analytical_curve(scolan, dx, record_property):
    _, errors, _ = scolan(dx)
    record_property("ours", f"{errors[('B_deflection_m', SEMI)]['relative_l2']:.1%}")
    assert errors[("B_deflection_m", SEMI)]["relative_l2"] <= 0.10


@pytest.mark.bar(case="Scolan wedge (case 3)", quantity="B at 2.2 ms", reference="11.1 mm (semi-analytical)", bar="10 %",
                 command="wcsph-spim run cases/scolan_wedge.yaml --dx DX")
@pytest.mark.parametrize("dx", spacings(DX, {
    0.01: "B(2.2 ms) is 9.16 mm at dx 0.01, below the reference 11.1 mm - 10 % (VALIDATION.md, case 3)",
    0.005: "B(2.2 ms) is 9.24 mm at dx 0.005, below the reference 11.1 mm - 10 % (VALIDATION.md, case 3)"}))
def test_scolan_mid_span_deflection_at_2_2_ms(scolan, dx, record_property):
    _, _, h = scolan(dx)
    record_property("ours", f"{np.interp(0.0022, h['time_s'], h['B_deflection_m']) * 1e3:.2f} mm")
    assert np.interp(0.0022, h["time_s"], h["B_deflection_m"]) == pytest.approx(11.1e-3, rel=0.10)


@pytest.mark.bar(case="Scolan wedge (case 3)", quantity="C peak, fluid reading", reference="29.2 MPa (semi-analytical)", bar="15 %",
                 command="wcsph-spim run cases/scolan_wedge.yaml --dx DX")
@pytest.mark.parametrize("dx", spacings(DX, {
    0.005: "C's peak is 36.2 MPa at dx 0.005 (+24 %; bar 29.2 MPa +- 15 %): a spike of the first row of water "
           "at the wall (VALIDATION.md, case 3)"}))
def test_scolan_chine_pressure_peak(scolan, dx, record_property):
    _, errors, _ = scolan(dx)
    record_property("ours", f"{errors[('C_pressure_Pa', SEMI)]['peak_simulated'] / 1e6:.1f} MPa")
    assert errors[("C_pressure_Pa", SEMI)]["peak_simulated"] == pytest.approx(29.2e6, rel=0.15)


@pytest.mark.bar(case="Scolan wedge (case 3)", quantity="time of C's peak", reference="1.94 ms (semi-analytical)", bar="0.1 ms",
                 command="wcsph-spim run cases/scolan_wedge.yaml --dx DX")
@pytest.mark.parametrize("dx", spacings(DX, {
    0.01: "at dx 0.01 C's largest value in the reference window is 25.1 MPa at 2.18 ms (bar 1.94 +- 0.1 ms): the "
          "Shepard reading spikes at 20-27 MPa from 1.95 to 2.13 ms, each row of water meeting the wall; the spike's "
          "time and height move with round-off-level changes (VALIDATION.md, case 3)"}))
def test_scolan_chine_pressure_peak_time(scolan, dx, record_property):
    _, errors, _ = scolan(dx)
    record_property("ours", f"{errors[('C_pressure_Pa', SEMI)]['peak_time_simulated_s'] * 1e3:.2f} ms")
    assert errors[("C_pressure_Pa", SEMI)]["peak_time_simulated_s"] == pytest.approx(1.94e-3, abs=1e-4)


@pytest.mark.bar(case="Scolan wedge (case 3)", quantity="A mean 0.2-1.0 ms", reference="7.40 MPa (semi-analytical)", bar="15 %",
                 command="wcsph-spim run cases/scolan_wedge.yaml --dx DX")
@pytest.mark.parametrize("dx", spacings(DX))
def test_scolan_keel_pressure_mean(scolan, dx, record_property):
    _, errors, _ = scolan(dx)
    a = errors[("A_pressure_Pa", SEMI)]
    record_property("ours", f"{a['mean_simulated'] / 1e6:.2f} MPa")
    assert a["mean_simulated"] == pytest.approx(a["mean_reference"], rel=0.15)


@pytest.mark.bar(case="Stenius panel (case 2)", quantity="time of the peak deflection at A, rising then falling",
                 reference="15-25 ms (the paper)", bar="15-25 ms", command="wcsph-spim run cases/stenius_panel.yaml")
def test_stenius_panel_deflection_rises_peaks_between_15_and_25_ms_and_falls(tmp_path, record_property):
    result = run_case(load_case(CASES / "stenius_panel.yaml", ["output.field_interval_s=null"]), tmp_path)
    assert result.completed
    h = read_probe_csv(tmp_path / "probes.csv")
    t, w = h["time_s"], h["A_deflection_m"]
    i = int(np.argmax(w))
    print(f"peak deflection {w[i] * 1e3:.2f} mm at {t[i] * 1e3:.1f} ms, wall {result.summary['wall_time_s']:.0f} s")
    record_property("ours", f"{w[i] * 1e3:.2f} mm at {t[i] * 1e3:.1f} ms")
    assert 0.015 <= t[i] <= 0.025
    assert w[i] > 0.0 and w[-1] < 0.9 * w[i]           # it falls after the peak
    assert np.all(np.diff(w[: np.searchsorted(t, 0.005)]) > -1e-6)    # it rises from the start
