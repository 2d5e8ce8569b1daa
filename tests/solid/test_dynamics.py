"""ES-PIM explicit dynamics: the clamped plate against beam theory, energy, stability limit."""

import numpy as np
import pytest
import scipy.linalg

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case
from wcsph_spim.solid.carrier import Carrier
from wcsph_spim.solid.espim import Material
from wcsph_spim.solid.mesh import plate
from wcsph_spim.solid.solver import ElasticSolid

E, NU, RHO, T, L, Q = 67.5e9, 0.34, 2700.0, 0.04, 0.6093, 1.0e6
E_PS = E / (1 - NU ** 2)          # plane-strain modulus
G = E / (2 * (1 + NU))
KAPPA = 5.0 / 6.0


def timoshenko_clamped_first_frequency(n=400):
    """First natural frequency [Hz] of a clamped-clamped Timoshenko beam: 2-node elements with
    one-point (reduced) shear integration, consistent mass with rotary inertia; converged at n = 400."""
    h = L / n
    EI, kGA, rA, rI = E_PS * T ** 3 / 12, KAPPA * G * T, RHO * T, RHO * T ** 3 / 12
    K = np.zeros((2 * n + 2, 2 * n + 2))
    M = np.zeros_like(K)
    for e in range(n):
        d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]          # (w, theta) at both ends
        kb = EI / h * np.array([[0, 0, 0, 0], [0, 1, 0, -1], [0, 0, 0, 0], [0, -1, 0, 1]])
        B = np.array([-1 / h, -0.5, 1 / h, -0.5])            # gamma = w' - theta at the midpoint
        ks = kGA * h * np.outer(B, B)
        mw = rA * h / 6 * np.array([[2, 1], [1, 2]])
        mt = rI * h / 6 * np.array([[2, 1], [1, 2]])
        me = np.zeros((4, 4))
        me[np.ix_([0, 2], [0, 2])] = mw
        me[np.ix_([1, 3], [1, 3])] = mt
        K[np.ix_(d, d)] += kb + ks
        M[np.ix_(d, d)] += me
    free = np.arange(2, 2 * n)
    w2 = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True, subset_by_index=[0, 0])[0]
    return np.sqrt(w2) / (2 * np.pi)


@pytest.fixture(scope="module")
def plate_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("plate")
    loaded = load_case(CASES / "clamped_plate_vibration.yaml", ["output.field_interval_s=null"])
    result = run_case(loaded, out)
    return result, read_probe_csv(out / "probes.csv")


def test_clamped_plate_mean_deflection_matches_static_timoshenko(plate_run):
    result, h = plate_run
    assert result.completed
    D = E_PS * T ** 3 / 12
    static = Q * L ** 4 / (384 * D) + Q * L ** 2 / (8 * KAPPA * G * T)
    assert h["mid_deflection_m"].mean() == pytest.approx(static, rel=0.05)


def test_clamped_plate_oscillates_at_the_first_timoshenko_frequency(plate_run):
    _, h = plate_run
    t, w = h["time_s"], h["mid_deflection_m"]
    x = w - w.mean()
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    measured = 1.0 / np.diff(crossings).mean()
    expected = timoshenko_clamped_first_frequency()
    assert 560.0 < expected < 580.0          # CASES.md: about 570 Hz with shear
    assert measured == pytest.approx(expected, rel=0.05)


def test_clamped_plate_conserves_energy_once_loaded(plate_run):
    _, h = plate_run
    total = h["plate_kinetic_J_per_m"] + h["plate_strain_J_per_m"] - h["plate_external_work_J_per_m"]
    loaded = h["time_s"] > 0.0
    assert np.abs(total[loaded] - total[loaded][0]).max() < 0.005 * h["plate_strain_J_per_m"].max()


def free_vibration(factor, steps=3000):
    mesh = plate(0.2, 0.02, 0.005)
    solid = ElasticSolid(mesh=mesh, material=Material(RHO, E, NU), fixed_nodes=mesh.node_sets["left_end"])
    rng = np.random.default_rng(1)
    solid.v[solid.free] = rng.standard_normal((solid.free.sum(), 2))      # every mode excited
    zero = np.zeros_like(solid.u)
    start = solid.kinetic_energy
    with np.errstate(over="ignore", invalid="ignore"):      # the unstable case overflows on purpose
        for _ in range(steps):
            solid.step(factor * solid.critical_dt, zero)
            if not np.isfinite(solid.u).all():
                return np.inf, solid
    return (solid.kinetic_energy + solid.strain_energy) / start, solid


def test_stepping_above_the_reported_stable_dt_diverges_and_below_stays_bounded():
    grown, solid = free_vibration(1.1)
    assert grown > 1e6
    bounded, _ = free_vibration(0.9)
    assert 0.5 < bounded < 2.0
    # the eigenvalue limit is the sharper one: NUMERICS.md's 0.9 l_min/c_d is below it
    assert solid.length_bound_dt() < solid.critical_dt


def test_advance_subcycles_at_the_stable_step():
    mesh = plate(0.2, 0.02, 0.005)
    solid = ElasticSolid(mesh=mesh, material=Material(RHO, E, NU), fixed_nodes=mesh.node_sets["left_end"])
    n = solid.advance(10.5 * solid.stable_dt, np.zeros_like(solid.u))
    assert n == 11 and solid.t == pytest.approx(10.5 * solid.stable_dt)


def test_a_mesh_held_at_every_node_has_no_step_limit_and_rides_its_carrier():
    # ARPACK refused a mesh with no free dofs (k >= N): the piston whose nodes are all clamped
    mesh = plate(0.2, 0.02, 0.005)
    solid = ElasticSolid(mesh=mesh, material=Material(RHO, E, NU), fixed_nodes=mesh.node_sets["all"],
                         carrier=Carrier(np.array([0.0, -2.0])))
    assert solid.critical_dt == np.inf
    assert solid.advance(1e-3, np.ones_like(solid.u)) == 1
    np.testing.assert_allclose(solid.u[:, 1], -2e-3, rtol=1e-12)
    np.testing.assert_allclose(solid.u[:, 0], 0.0, atol=1e-15)


def test_a_plate_riding_a_carrier_translates_rigidly_with_zero_deflection(tmp_path):
    loaded = load_case(CASES / "clamped_plate_vibration.yaml", [
        "solids.0.loads=[]", "solids.0.carrier_velocity_m_per_s=[0.0, -30.0]", "time.end_time_s=0.001",
        "output.field_interval_s=0.0005", "discretisation.dx_m=0.01"])
    result = run_case(loaded, tmp_path)
    h = read_probe_csv(tmp_path / "probes.csv")
    assert result.completed
    assert np.abs(h["mid_deflection_m"]).max() < 1e-9          # relative to the carrier: nothing
    import meshio
    with meshio.xdmf.TimeSeriesReader(tmp_path / "solid.xdmf") as reader:
        points, cells = reader.read_points_cells()
        assert cells[0].type == "triangle" and reader.num_steps == 3
        t, data, _ = reader.read_data(2)
        assert t == pytest.approx(0.001)
        # the whole plate moved 30 mm down with its supports
        assert data["displacement_m"][:, 1] == pytest.approx(-0.03, abs=1e-9)
        assert set(data) == {"displacement_m", "velocity_m_per_s", "von_mises_Pa"}


def test_damping_acts_on_the_deformation_not_on_the_carrier_motion(tmp_path):
    """Mass-proportional damping c m (v - v_carrier): a damped, unloaded plate on a 30 m/s carrier
    stays undeformed (damping the absolute velocity bent it about 4 mm in 1 ms)."""
    loaded = load_case(CASES / "clamped_plate_vibration.yaml", [
        "solids.0.loads=[]", "solids.0.carrier_velocity_m_per_s=[0.0, -30.0]", "solids.0.damping_per_s=1000",
        "time.end_time_s=0.001", "output.field_interval_s=null", "discretisation.dx_m=0.01"])
    result = run_case(loaded, tmp_path)
    h = read_probe_csv(tmp_path / "probes.csv")
    assert result.completed
    assert np.abs(h["mid_deflection_m"]).max() < 1e-7


def test_a_damped_plate_deforms_the_same_on_a_moving_and_on_a_still_carrier():
    """Galilean invariance of the damped step: the same initial deformation velocities decay to the
    same deformation whether the carrier stands still or moves at 30 m/s, and the damping does
    remove energy (c = 2000 1/s over 1.2 ms: the deformation energy falls to about a seventh)."""
    runs = []
    for carrier in (np.zeros(2), np.array([0.0, -30.0])):
        mesh = plate(0.2, 0.02, 0.005)
        solid = ElasticSolid(mesh=mesh, material=Material(RHO, E, NU), fixed_nodes=mesh.node_sets["left_end"],
                             damping_per_s=2000.0, carrier=Carrier(carrier))
        solid.v[solid.free] += np.random.default_rng(2).standard_normal((solid.free.sum(), 2))
        zero = np.zeros_like(solid.u)
        start = solid.strain_energy + 0.5 * float(np.sum(solid.mass[:, None] * (solid.v - carrier) ** 2))
        for _ in range(2000):
            solid.step(0.9 * solid.critical_dt, zero)
        end = solid.strain_energy + 0.5 * float(np.sum(solid.mass[:, None] * (solid.v - carrier) ** 2))
        runs.append((solid.u - carrier * solid.t, end / start))
    (u_still, decay_still), (u_moving, decay_moving) = runs
    assert np.abs(u_moving - u_still).max() < 1e-9 * max(np.abs(u_still).max(), 1e-12) + 1e-12
    assert decay_still < 0.2 and decay_moving == pytest.approx(decay_still, rel=1e-6)


def test_a_free_carrier_and_its_plate_fall_together_under_gravity_and_balance_momentum():
    """A plate clamped to a free 50 kg/m carrier, gravity on both and a point load on the free end:
    the rig's momentum changes by the load's and the weights' impulse to round-off; with no load
    the carrier falls at g exactly (the undeformed plate keeps no internal force)."""
    for load in (0.0, 400.0):
        mesh = plate(0.2, 0.02, 0.005)
        solid = ElasticSolid(mesh=mesh, material=Material(RHO, E, NU), fixed_nodes=mesh.node_sets["left_end"],
                             carrier=Carrier(np.array([0.0, -2.0]), 50.0, 9.81))
        f_ext = np.zeros_like(solid.u)
        f_ext[:, 1] -= 9.81 * solid.mass
        tip = mesh.node_sets["right_end"]
        f_ext[tip, 1] += load / tip.size
        p0, h = solid.momentum.copy(), 0.9 * solid.critical_dt
        for _ in range(500):
            solid.step(h, f_ext)
        np.testing.assert_allclose(solid.momentum - p0, solid.carrier.applied_impulse, rtol=1e-12, atol=1e-12)
        weight = -9.81 * (50.0 + solid.mass.sum())
        np.testing.assert_allclose(solid.carrier.applied_impulse, [0.0, (weight + load) * 499.5 * h], rtol=1e-12, atol=1e-12)
        if load == 0.0:     # staggered: v^{n+1/2} = v0 - g (n + 1/2) h
            assert solid.carrier.velocity[1] == pytest.approx(-2.0 - 9.81 * 499.5 * h, rel=1e-12)
            assert np.abs(solid.u - solid.u[0]).max() < 1e-12
