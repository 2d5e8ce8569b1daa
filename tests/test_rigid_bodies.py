"""Rigid bodies in water: floating at rest, constant-velocity wedge entry, momentum bookkeeping."""

import numpy as np
import pytest

from tests.conftest import CASES, bar_not_met
from wcsph_spim.analysis.slamming_theory import WedgeDrop, solve
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

G = 9.81


def running_mean(t, v, width_s):
    """Mean over a centred window: the acoustic ringing of WCSPH (period ~ depth/c0) averaged out."""
    out = np.empty_like(v)
    for i, ti in enumerate(t):
        w = np.abs(t - ti) <= 0.5 * width_s
        out[i] = v[w].mean()
    return out


# load probes on the floating box (body coordinates, bottom at y = 0, draft 0.1 m): the bottom in
# three windows that tile it, and the wetted part of the right side
BOX_LOAD_PROBES = ("[{kind: body_motion, name: box, body: box},"
                   " {kind: body_pressure, name: bottom_left, body: box, x_m: -0.1333333, y_m: 0.0, window_m: 0.1333333},"
                   " {kind: body_pressure, name: bottom_mid, body: box, x_m: 0.0, y_m: 0.0, window_m: 0.1333334},"
                   " {kind: body_pressure, name: bottom_right, body: box, x_m: 0.1333333, y_m: 0.0, window_m: 0.1333333},"
                   " {kind: body_pressure, name: side, body: box, x_m: 0.2, y_m: 0.05, window_m: 0.06},"
                   " {kind: body_pressure, name: below_water, body: box, x_m: 0.0, y_m: -0.01, measure: fluid}]")


def test_floating_box_stays_at_rest_with_force_balancing_weight_and_load_probes_reading_rho_g_depth(tmp_path):
    loaded = load_case(CASES / "floating_box.yaml", ["time.end_time_s=0.6", "output.field_interval_s=null",
                                                     f"probes={BOX_LOAD_PROBES}"])
    result = run_case(loaded, tmp_path)
    assert result.completed and result.summary["wall_penetrations"] == 0
    h = read_probe_csv(tmp_path / "probes.csv")
    weight = 40.0 * G
    late = h["time_s"] >= 0.2
    assert h["box_force_y_N_per_m"][late].mean() == pytest.approx(weight, rel=0.02)
    assert np.abs(h["box_velocity_y_m_per_s"]).max() < 0.01
    assert np.abs(h["box_penetration_m"] - 0.1).max() < 0.25 * loaded.case.discretisation.dx_m
    # the load probes read rho0 g depth to the hydrostatic bar of 2 % (measured 0.1 %; the water's own
    # pressure half a spacing under the bottom, `below_water`, reads 19 % above it: VALIDATION.md), and
    # the bottom's three windows add up to the weight they carry
    bottom = [h[f"bottom_{k}_pressure_Pa"][late].mean() for k in ("left", "mid", "right")]
    for value in bottom:
        assert value == pytest.approx(1000.0 * G * 0.1, rel=0.02)
    assert 0.4 / 3.0 * sum(bottom) == pytest.approx(weight, rel=0.02)
    assert h["side_pressure_Pa"][late].mean() == pytest.approx(1000.0 * G * 0.05, rel=0.02)


def face_windows(n_per_face=12, beta=np.radians(30.0), half_breadth=0.25):
    """body_pressure load windows that tile both faces of the Zhao wedge, keel to chine."""
    width = half_breadth / np.cos(beta) / n_per_face
    probes = []
    for side, sign in (("R", 1.0), ("L", -1.0)):
        for j in range(n_per_face):
            s = (j + 0.5) * width
            probes.append(f"{{kind: body_pressure, name: {side}{j:02d}, body: wedge, x_m: {sign * s * np.cos(beta):.12g}, "
                          f"y_m: {s * np.sin(beta):.12g}, window_m: {width:.12g}}}")
    return probes, width


FACE_WINDOWS, FACE_WINDOW_WIDTH = face_windows()


@pytest.fixture(scope="module")
def constant_velocity_wedge(tmp_path_factory):
    out = tmp_path_factory.mktemp("wedge")
    loaded = load_case(CASES / "zhao_wedge.yaml", [
        # the paper's dx: at dx = 0.01 the jet root detaches intermittently and the force dips to
        # 0.7 of the theory (VALIDATION.md)
        "discretisation.dx_m=0.005", "time.end_time_s=0.0135", "output.field_interval_s=null",
        "output.probe_interval_s=2e-5",
        "bodies.0.motion={kind: prescribed, velocity_m_per_s: [0.0, -6.15]}",
        "probes=[{kind: body_motion, name: body, body: wedge}, {kind: fluid_momentum, name: fluid},"
        " {kind: impulse, name: on_tank, target: tank}, {kind: impulse, name: on_body, target: wedge}, "
        + ", ".join(FACE_WINDOWS) + "]",
        "references=[]"])
    result = run_case(loaded, out)
    return loaded, result, read_probe_csv(out / "probes.csv")


def test_constant_velocity_wedge_enters_without_penetration(constant_velocity_wedge):
    _, result, _ = constant_velocity_wedge
    assert result.completed and result.summary["wall_penetrations"] == 0


@bar_not_met("the SPH force (1 ms running mean) is 6-25 % below generalized Wagner for 0.3 <= c/b <= 0.9 at "
             "dx = 0.005 m, worst 0.75 near c/b = 0.37; up to 31 % below at dx = 0.01 m (VALIDATION.md, 'Rigid wedges')")
def test_constant_velocity_wedge_force_follows_generalized_wagner(constant_velocity_wedge):
    _, _, h = constant_velocity_wedge
    theory = solve(WedgeDrop(deadrise_deg=30.0, half_breadth_m=0.25, initial_speed_m_per_s=6.15), "gw")
    c_over_b = np.interp(h["time_s"], theory["t_s"], theory["c_m"]) / 0.25
    window = (c_over_b >= 0.3) & (c_over_b <= 0.9)
    t = h["time_s"][window]
    sph = running_mean(h["time_s"], h["body_force_y_N_per_m"], 1e-3)[window]
    gw = np.interp(t, theory["t_s"], theory["F_N_per_m"])
    assert np.max(np.abs(sph - gw) / gw) < 0.15
    # linear growth: the slope of a straight-line fit within 15 % of the theory's
    slope_sph = np.polyfit(t, h["body_force_y_N_per_m"][window], 1)[0]
    slope_gw = np.polyfit(t, gw, 1)[0]
    assert slope_sph == pytest.approx(slope_gw, rel=0.15)


def test_fluid_momentum_changes_by_weight_minus_forces_on_body_and_tank(constant_velocity_wedge):
    # d(sum m v)/dt = M g - F_body - F_tank: the fluid-fluid forces (pressure, viscosity) cancel in
    # pairs, and what the fluid exerts on dummies is exactly the reaction of what they do to it
    _, result, h = constant_velocity_wedge
    t = h["time_s"]
    weight_impulse = -result.summary["fluid_mass_kg_per_m"] * G * t
    change = h["fluid_momentum_y_kg_m_per_s_per_m"] - h["fluid_momentum_y_kg_m_per_s_per_m"][0]
    expected = weight_impulse - h["on_body_impulse_y_N_s_per_m"] - h["on_tank_impulse_y_N_s_per_m"]
    assert np.abs(h["on_body_impulse_y_N_s_per_m"][-1]) > 100.0    # the wedge has pushed the water
    assert np.max(np.abs(change - expected)) < 0.01 * np.abs(change).max()
    # horizontally the symmetric entry gives no net force
    change_x = h["fluid_momentum_x_kg_m_per_s_per_m"] - h["fluid_momentum_x_kg_m_per_s_per_m"][0]
    expected_x = -h["on_body_impulse_x_N_s_per_m"] - h["on_tank_impulse_x_N_s_per_m"]
    assert np.max(np.abs(change_x - expected_x)) < 0.01 * np.abs(change).max()


def test_load_windows_tiling_the_wedge_faces_add_up_to_the_force_on_it(constant_velocity_wedge):
    """The pressure the probes report is the pressure the body receives: twelve load windows per
    face, integrated over both faces, give the body's vertical force within the wall-pressure
    issue's 5 % (mean over 4-12.5 ms; 0.966 at dx 0.005, the rest the
    pair forces' part tangential to the faces), where the water's Shepard reading half a spacing off the face adds up to 1.16
    times it (VALIDATION.md, "Rigid wedges")."""
    _, _, h = constant_velocity_wedge
    beta = np.radians(30.0)
    right = sum(h[f"R{j:02d}_pressure_Pa"] for j in range(12))
    left = sum(h[f"L{j:02d}_pressure_Pa"] for j in range(12))
    integrated_y = FACE_WINDOW_WIDTH * np.cos(beta) * (right + left)
    window = (h["time_s"] >= 4e-3) & (h["time_s"] <= 12.5e-3)
    body = h["body_force_y_N_per_m"][window].mean()
    assert body > 1e4
    assert integrated_y[window].mean() == pytest.approx(body, rel=0.05)


def test_symmetric_wedge_entry_gives_no_horizontal_impulse(constant_velocity_wedge):
    """The wedge, its shell, the lattice and the tank are mirror-symmetric about x = 0, so the fluid
    pushes the body as much to the left as to the right: the horizontal impulse is round-off (3.4e-12
    of the vertical one measured; 1e-3 before the shell was symmetric, NUMERICS-notes D15)."""
    _, _, h = constant_velocity_wedge
    ix, iy = h["on_body_impulse_x_N_s_per_m"], h["on_body_impulse_y_N_s_per_m"]
    assert np.abs(iy[-1]) > 100.0
    assert np.abs(ix).max() < 1e-9 * np.abs(iy).max()


def test_heeled_wedge_free_in_three_degrees_turns_and_its_balances_close(tmp_path):
    """heeled_wedge_drop.yaml, coarse and short: no water inside the turning shell, and the body's
    changes of momentum, angular momentum and kinetic energy equal the fluid's and gravity's
    impulses and work to round-off (bodies/free_rigid.py)."""
    loaded = load_case(CASES / "heeled_wedge_drop.yaml", ["discretisation.dx_m=0.02", "time.end_time_s=0.01",
                                                          "output.field_interval_s=null"])
    result = run_case(loaded, tmp_path)
    assert result.completed and result.summary["wall_penetrations"] == 0
    b = result.summary["free_bodies"][0]
    impulse = np.add(b["fluid_impulse_N_s_per_m"], b["gravity_impulse_N_s_per_m"])
    np.testing.assert_allclose(b["momentum_change_kg_m_per_s_per_m"], impulse, rtol=0,
                               atol=1e-12 * np.abs(b["fluid_impulse_N_s_per_m"]).max())
    assert b["angular_momentum_change_kg_m2_per_s_per_m"] == pytest.approx(b["fluid_angular_impulse_N_m_s_per_m"], rel=1e-10)
    assert b["kinetic_energy_change_J_per_m"] == pytest.approx(b["fluid_work_J_per_m"] + b["gravity_work_J_per_m"], rel=1e-10)
    h = read_probe_csv(tmp_path / "probes.csv")
    assert h["body_angle_deg"][0] == pytest.approx(10.0)
    assert abs(b["fluid_angular_impulse_N_m_s_per_m"]) > 0.01 and np.abs(h["body_com_velocity_x_m_per_s"]).max() > 1e-3
    # the probe's moment is the one the motion integrated: its time integral is the angular impulse
    assert np.trapezoid(h["body_moment_N_m_per_m"], h["time_s"]) == pytest.approx(b["fluid_angular_impulse_N_m_s_per_m"], rel=0.1)


def test_a_box_turned_at_a_prescribed_rate_keeps_the_water_out_and_feels_a_resisting_moment(tmp_path):
    """floating_box.yaml's box turned about the middle of its bottom at 2 rad/s (prescribed): its
    dummies follow it without water getting in, and the water's moment about its centroid works
    against the turn (negative power) once the water is moving."""
    loaded = load_case(CASES / "floating_box.yaml", [
        "bodies.0.motion={kind: prescribed, velocity_m_per_s: [0.0, 0.0], angular_velocity_rad_per_s: 2.0}",
        "time.end_time_s=0.15", "output.field_interval_s=null", "probes=[{kind: body_motion, name: box, body: box}]"])
    result = run_case(loaded, tmp_path)
    assert result.completed and result.summary["wall_penetrations"] == 0
    h = read_probe_csv(tmp_path / "probes.csv")
    assert h["box_angle_deg"][-1] == pytest.approx(np.degrees(2.0 * 0.15), rel=1e-9)
    assert h["box_angular_velocity_rad_per_s"].min() == h["box_angular_velocity_rad_per_s"].max() == 2.0
    late = h["time_s"] >= 0.05
    assert h["box_moment_N_m_per_m"][late].mean() < 0.0


def test_the_30_deg_wedge_at_constant_speed_keeps_the_force_its_spacing_study_settled(tmp_path):
    """The force on the 30 deg wedge at 5 m/s (gravity off, uniform dx 0.005, 12.5 ms) held where the
    spacing study put it, so that a change of the shell cannot move it unseen (VALIDATION.md, "Rigid
    wedges"): mean F / t over 8-12.5 ms 1.8835e6 N/(m s) at dx 0.005 (the shell before its corner rule
    was made symmetric: 1.8823e6), 1.8612e6 at 0.0025, 1.8482e6 with the case's 1.25 mm box;
    generalized Wagner 2.0903e6."""
    loaded = load_case(CASES / "wedge_similarity.yaml", ["discretisation.refinement=[]", "output.field_interval_s=null",
                                                         "probes=[{kind: body_motion, name: body, body: wedge}]"])
    assert run_case(loaded, tmp_path).completed
    h = read_probe_csv(tmp_path / "probes.csv")
    t = h["time_s"]
    late = (t >= 0.008) & (t <= 0.0125)
    assert np.mean(h["body_force_y_N_per_m"][late] / t[late]) == pytest.approx(1.8835e6, rel=0.01)
