"""The semi-analytical hydroelastic model against the values docs/HYDROELASTIC.md reproduces
(sections 7, 8 and 10) and against the digitized case-3 reference."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from wcsph_spim.analysis.hydroelastic import OneSidedPanel, Strip, SymmetricWedge, dry_modes, solve, theory_for_case
from wcsph_spim.analysis.hydroelastic.case_theory import elastic_theory
from wcsph_spim.analysis.hydroelastic.modes import (_tabulated, analytic_clamped_modes, fe_euler_bernoulli_modes,
                                                    fe_timoshenko_modes)
from wcsph_spim.analysis.hydroelastic.operators import Tabulated
from wcsph_spim.analysis.reference import load_curve, relative_l2
from wcsph_spim.case.loader import load_case
from wcsph_spim.cli import app

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "reference"
BETA = 10.0
SPAN = 0.6 / math.cos(math.radians(BETA))            # case 3, exact geometry
CASE3 = Strip(SPAN, 0.04, 2700.0, 67.5e9, 0.34)
CASE2 = Strip(0.5, 0.0095, 1956.0, 20.78e9, 0.259)


@pytest.fixture(scope="module")
def case3():
    ops = SymmetricWedge(dry_modes(CASE3, 10), BETA)
    sol = solve(ops, 30.0, output_interval_s=1e-6)
    return sol, sol.derived()


def test_dry_frequencies_are_588_9_Hz_plane_strain_and_553_8_Hz_beam():
    assert dry_modes(CASE3, 1).frequencies_Hz[0] == pytest.approx(588.9, abs=0.05)
    beam = Strip(SPAN, 0.04, 2700.0, 67.5e9, 0.34, stiffness="beam")
    assert dry_modes(beam, 1).frequencies_Hz[0] == pytest.approx(553.8, abs=0.05)


def test_finite_element_modes_match_the_analytic_clamped_modes():
    exact, fe = analytic_clamped_modes(CASE3, 8), fe_euler_bernoulli_modes(CASE3, 8)
    np.testing.assert_allclose(fe.frequencies_Hz, exact.frequencies_Hz, rtol=1e-6)
    s = np.linspace(0.0, SPAN, 1001)
    assert np.abs(fe.shape(s) - exact.shape(s)).max() <= 1e-6 * np.abs(exact.shape(s)).max()
    # mass normalisation (E5)
    psi = exact.shape(s)
    gram = np.trapezoid(CASE3.mass_per_area_kg_per_m2 * psi[:, :, None] * psi[:, None, :], s, axis=0)
    np.testing.assert_allclose(gram, np.eye(8), atol=1e-6)


def test_timoshenko_modes_match_table_7_1():
    f = fe_timoshenko_modes(CASE3, 8).frequencies_Hz
    np.testing.assert_allclose(f, [569.7, 1508.9, 2819.1, 4414.5, 6226.7, 8201.0, 10296.1, 12481.3], atol=0.06)


def test_added_mass_at_c_0_3_m_and_the_exact_heave_value():
    o = SymmetricWedge(dry_modes(CASE3, 10), BETA).operators(0.3)
    assert o.A[0, 0] == pytest.approx(0.626016, abs=2e-6)
    assert o.A[0, 2] == pytest.approx(0.367658, abs=2e-6)
    np.testing.assert_allclose(o.A, o.A.T, rtol=0, atol=1e-14)
    s = np.linspace(0.0, SPAN, 11)
    heave = _tabulated(SPAN, np.array([0.0]), s, np.full((s.size, 1), math.cos(math.radians(BETA))))  # chi = 1
    h = SymmetricWedge(heave, BETA).operators(0.3)
    assert h.A[0, 0] == pytest.approx(1000.0 * math.pi * 0.3 ** 2 / 4.0, rel=1e-12)
    assert h.B[0] == pytest.approx(1000.0 * math.pi * 0.3 ** 2 / 4.0, rel=1e-12)


@pytest.mark.parametrize("family", [SymmetricWedge, OneSidedPanel])
def test_c_derivatives_agree_with_finite_differences(family):
    ops = family(dry_modes(CASE3, 6), BETA)
    c, e = 0.3, 1e-6
    o, hi, lo = ops.operators(c), ops.operators(c + e), ops.operators(c - e)
    for exact, fd in ((o.dA, (hi.A - lo.A)), (o.dB, (hi.B - lo.B)), (o.J, (hi.I - lo.I)), (o.dG, (hi.G - lo.G))):
        assert np.abs(fd / (2 * e) - exact).max() <= 1e-7 * np.abs(exact).max()


def test_tabulated_operators_equal_the_direct_ones():
    ops = SymmetricWedge(dry_modes(CASE3, 10), BETA)
    tab = Tabulated(ops)
    for c in (0.05, 0.2345, 0.5):
        o = ops.operators(c)
        A, B = tab.added_mass_and_coupling(c)
        I, J = tab.wagner_integrals(c)
        for got, want in ((A, o.A), (B, o.B), (I, o.I), (J, o.J)):
            assert np.abs(got - want).max() <= 1e-7 * np.abs(want).max()   # 1e4 below the 1e-3 regression bar


def test_stiff_wedge_gives_the_rigid_wagner_solution():
    """E x 1e5 (2 modes): c, c', keel pressure and force within 1e-5 of rigid Wagner; the residual
    is elasticity and scales as 1/E (E x 1000 leaves 6e-4, as in HYDROELASTIC.md table 7.3)."""
    stiff = Strip(SPAN, 0.04, 2700.0, 67.5e9 * 1e5, 0.34)
    ops = SymmetricWedge(dry_modes(stiff, 2), BETA)
    sol = solve(ops, 30.0, end_time_s=2.2e-3, output_interval_s=1e-5)
    d = sol.derived()
    dc = 0.5 * math.pi * 30.0 / math.tan(math.radians(BETA))
    t = sol.t_s[1:]
    np.testing.assert_allclose(sol.c_m[1:], dc * t, rtol=1e-5)
    np.testing.assert_allclose(d["cdot_m_per_s"][1:], dc, rtol=1e-5)
    np.testing.assert_allclose(sol.pressure_Pa(0.0)["outer"][1:], 1000.0 * 30.0 * dc, rtol=1e-5)
    np.testing.assert_allclose(d["force_N_per_m"][1:], 1000.0 * math.pi * 30.0 * dc * t * dc, rtol=1e-5)


def test_case3_regression_rows_of_section_8(case3):
    sol, d = case3
    w_b = sol.deflection_m(SPAN / 2)
    p_a = sol.pressure_Pa(0.0)["outer"]
    rows = [(0.25, 0.06658, -0.005e-3, 7.823), (0.50, 0.13123, 0.123e-3, 7.134), (1.00, 0.24897, 2.899e-3, 5.067),
            (1.50, 0.35432, 7.103e-3, 6.895), (2.00, 0.47547, 10.172e-3, 6.950), (2.20, 0.53349, 11.052e-3, 8.659),
            (2.40, 0.59528, 11.897e-3, 10.271)]
    for t_ms, c, w, p in rows:
        k = int(np.argmin(np.abs(sol.t_s - t_ms * 1e-3)))
        assert sol.c_m[k] == pytest.approx(c, rel=1e-3)
        assert w_b[k] == pytest.approx(w, rel=1e-3, abs=1e-6)   # the 0.25 ms row is -5 um: 1e-3 of it is below print
        assert p_a[k] / 1e6 == pytest.approx(p, rel=5e-3)
    assert "end of the plate" in sol.stop_reason                       # the chine wets ...
    assert sol.wetting_time_s == pytest.approx(2.416e-3, abs=1e-6)       # ... at 2.416 ms
    assert sol.wetting_time_s - sol.dt_s <= sol.stop_time_s <= sol.wetting_time_s
    assert sol.min_margin == pytest.approx(0.80, abs=0.01)


def test_case3_deflection_at_b_within_1_5_percent_of_the_reference(case3):
    sol, _ = case3
    ref = load_curve(REF / "case3_deflection_B_analytical.csv", "ref").window(0.0003, 0.0022)
    assert relative_l2(sol.t_s, sol.deflection_m(SPAN / 2), ref) <= 0.015


def test_case3_contact_reaches_c_at_1_90_ms(case3):
    sol, _ = case3
    t_c = np.interp(0.45, sol.c_m, sol.t_s)
    assert t_c == pytest.approx(1.90e-3, abs=0.01e-3)


def test_rigid_panel_wets_at_four_thirds_v_t_cot_beta():
    stiff = Strip(0.5, 0.0095, 1956.0, 20.78e9 * 1e3, 0.259)
    sol = solve(OneSidedPanel(dry_modes(stiff, 4), BETA), 4.0, end_time_s=0.012)
    expected = 4.0 / 3.0 * 4.0 * sol.t_s / math.tan(math.radians(BETA))
    np.testing.assert_allclose(sol.c_m[1:], expected[1:], rtol=3e-4)


def test_clamped_panel_wets_fully_at_17_4_ms_and_peaks_11_5_mm_after():
    """HYDROELASTIC.md section 10: C-C panel, 8 modes, dt = 2 us; frozen-contact continuation (E39)."""
    sol = solve(OneSidedPanel(dry_modes(CASE2, 8), BETA), 4.0, dt_s=2e-6, end_time_s=0.025,
                output_interval_s=1e-4, after_wetting="frozen")
    w = sol.deflection_m(0.25)
    assert sol.wetting_time_s == pytest.approx(17.38e-3, abs=0.01e-3)
    for t_ms, mm in ((5, 1.43), (10, 6.09), (15, 9.60)):
        assert w[int(np.argmin(np.abs(sol.t_s - t_ms * 1e-3)))] * 1e3 == pytest.approx(mm, abs=0.01)
    k = int(np.argmax(w))
    assert (w[k] * 1e3, sol.t_s[k] * 1e3) == (pytest.approx(11.5, abs=0.05), pytest.approx(18.4, abs=0.1))


def test_case_theory_gives_the_run_probe_columns():
    scolan = theory_for_case(load_case(ROOT / "cases" / "scolan_wedge.yaml").case, end_time_s=1e-3)
    assert {"time_s", "A_pressure_Pa", "B_deflection_m", "C_pressure_Pa"} <= set(scolan.columns)
    assert scolan.info["ends"] == ["C", "C"] and scolan.columns["time_s"][-1] == pytest.approx(1e-3)
    stenius = load_case(ROOT / "cases" / "stenius_panel.yaml", ["solids.0.supports.1.kind=pinned"]).case
    panel = theory_for_case(stenius, end_time_s=2e-3)
    assert panel.model == "one-sided elastic panel" and panel.info["ends"] == ["C", "S"]
    assert panel.columns["A_deflection_m"][-1] > 0.0          # pushed into the panel
    zhao = theory_for_case(load_case(ROOT / "cases" / "zhao_wedge.yaml").case)
    assert zhao.model == "rigid wedge" and "body_force_y_N_per_m" in zhao.columns


def test_a_theory_is_solved_once_per_model_and_each_call_gets_its_own_copy():
    """A sweep over dx reuses the solved theory (the spacing is no input of it); any input of the
    model (here the plates' stiffness) gives a new solution; a caller changing its result (the
    `theory` command adds its errors to `info`) changes no later call's."""
    scolan = ROOT / "cases" / "scolan_wedge.yaml"
    first = theory_for_case(load_case(scolan, ["discretisation.dx_m=0.02"]).case, end_time_s=5e-4)
    first.info["errors"] = ["changed by the caller"]
    first.columns["B_deflection_m"][:] = 0.0
    again = theory_for_case(load_case(scolan, ["discretisation.dx_m=0.005"]).case, end_time_s=5e-4)
    fresh = elastic_theory(load_case(scolan).case, end_time_s=5e-4)
    assert "errors" not in again.info and np.array_equal(again.columns["B_deflection_m"], fresh.columns["B_deflection_m"])
    assert np.abs(fresh.columns["B_deflection_m"]).max() > 1e-4
    stiffer = theory_for_case(load_case(scolan, ["solids.0.material.youngs_modulus_Pa=1.35e11"]).case, end_time_s=5e-4)
    peaks = [np.abs(r.columns["B_deflection_m"]).max() for r in (stiffer, fresh)]
    assert abs(peaks[0] / peaks[1] - 1.0) > 0.1          # 1.19 at 0.5 ms: another solution, not the kept one


def test_theory_command_writes_csv_and_json(tmp_path):
    out = tmp_path / "th"
    result = CliRunner().invoke(app, ["theory", str(ROOT / "cases" / "scolan_wedge.yaml"), "--out", str(out),
                                      "--end-time", "0.0005", "--modes", "4"])
    assert result.exit_code == 0, result.output
    header = (out / "theory.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time_s" and "B_deflection_m" in header
    import json
    info = json.loads((out / "theory.json").read_text())
    assert info["options"]["modes"] == 4 and info["stop_reason"].startswith("end time")
    bad = CliRunner().invoke(app, ["theory", str(ROOT / "cases" / "hydrostatic_tank.yaml"), "--out", str(out)])
    assert bad.exit_code == 2 and "no theory" in bad.output


def test_espim_wedge_under_the_theory_pressure_deflects_as_the_theory_beam():
    # the case-3 solid, dry, given the theory's (outer) pressure: B within 5 % of the theory's
    # Euler-Bernoulli beam (2.6 % relative L2 and -2.4 % at 2.2 ms with 1 us chunks; the continuum's
    # shear is worth 3-4 %, CASES.md). With 20 mm nodes it reads -12.8 % at 2.2 ms.
    from tests.analysis.dry_solid import dry_wedge_response
    loaded = load_case(ROOT / "cases" / "scolan_wedge.yaml")
    r = dry_wedge_response(loaded.case, loaded.directory, chunk_s=5e-6, points=4)
    window = (r.theory_t_s >= 0.3e-3) & (r.theory_t_s <= 2.2e-3)
    ours = np.interp(r.theory_t_s[window], r.t_s, r.deflection_m)
    theirs = r.theory_deflection_m[window]
    assert np.sqrt(np.sum((ours - theirs) ** 2) / np.sum(theirs ** 2)) < 0.05
    assert np.interp(2.2e-3, r.t_s, r.deflection_m) == pytest.approx(
        np.interp(2.2e-3, r.theory_t_s, r.theory_deflection_m), rel=0.05)


def test_outer_pressure_integrated_over_the_plate_is_the_modal_force_the_model_uses(case3):
    # E23 integrated against chi_j by quadrature equals a'' + K a of E17 / E18 (unit modal masses)
    from wcsph_spim.analysis.hydroelastic.load_forms import WettedQuadrature
    sol, d = case3
    quad = WettedQuadrature(sol.ops, sol.speed_m_per_s)
    K = sol.ops.modes.omega_rad_per_s ** 2
    for k in np.searchsorted(sol.t_s, [0.5e-3, 1.0e-3, 2.0e-3]):
        force = quad.outer_force(float(sol.c_m[k]), sol.a[k], d["adot"][k])
        assert force == pytest.approx(d["addot"][k] + K * sol.a[k], rel=1e-6, abs=1e-6 * np.abs(force).max())


def test_gw_loading_lowers_b_and_a_zero_correction_changes_nothing(case3):
    from wcsph_spim.analysis.hydroelastic.load_forms import gw_load_correction
    ops, V = case3[0].ops, case3[0].speed_m_per_s
    plain = solve(ops, V, end_time_s=1.0e-3, dt_s=2e-6)
    zero = solve(ops, V, end_time_s=1.0e-3, dt_s=2e-6, load_correction=lambda t, c, a, adot: np.zeros_like(a))
    assert np.array_equal(plain.a, zero.a)
    gw = solve(ops, V, end_time_s=1.0e-3, dt_s=2e-6, load_correction=gw_load_correction(ops, V, 48))
    arc = 0.5 * ops.modes.span_m
    # 2.35 against 2.90 mm at 1 ms with the study's settings (`wcsph-spim theory cases/scolan_wedge.yaml --modal-load gw`)
    assert 0.7 < gw.deflection_m(arc)[-1] / plain.deflection_m(arc)[-1] < 0.9


def test_case_theory_can_drive_the_modes_with_the_gw_pressure():
    sets = ["theory.dt_s=2e-6", "theory.output_interval_s=1e-5"]
    outer = theory_for_case(load_case(ROOT / "cases" / "scolan_wedge.yaml", sets).case, end_time_s=1e-3)
    gw = theory_for_case(load_case(ROOT / "cases" / "scolan_wedge.yaml", sets + ["theory.modal_load=gw"]).case,
                         end_time_s=1e-3)
    assert "GW pressure" in gw.info["label"] and "GW" not in outer.info["label"]
    assert 0.7 < gw.columns["B_deflection_m"][-1] / outer.columns["B_deflection_m"][-1] < 0.9
