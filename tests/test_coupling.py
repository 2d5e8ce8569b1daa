"""Two-way fluid-solid coupling: an exact static answer, a thin plate that must seal, the
momentum balance between fluid and solid, and a coarse run of the paper's elastic wedge."""

import numpy as np
import pytest

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.coupling import node_dummy_volumes
from wcsph_spim.observers import SolidLoadValue, face_segments
from wcsph_spim.solid.body import face_forces
from wcsph_spim.fluid.kernel import wendland_w
from wcsph_spim.solid.mesh import plate, wedge_plates
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case
from wcsph_spim.scene import build_scene
from wcsph_spim.errors import CaseError

G = 9.81


def timoshenko_clamped_midspan(q, L, t, E, nu):
    D = E * t ** 3 / (12 * (1 - nu ** 2))
    Gs = E / (2 * (1 + nu))
    return q * L ** 4 / (384 * D) + q * L ** 2 / (8 * 5 / 6 * Gs * t)


@pytest.fixture(scope="module")
def plate_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("hydrostatic_plate")
    loaded = load_case(CASES / "hydrostatic_plate.yaml", ["time.end_time_s=0.8",
                                                          "output.field_interval_s=null"])
    return loaded, run_case(loaded, out), read_probe_csv(out / "probes.csv")


def test_water_column_on_elastic_plate_settles_to_timoshenko_deflection(plate_run):
    loaded, result, h = plate_run
    assert result.completed and result.summary["wall_penetrations"] == 0
    solid = loaded.case.solids[0]
    # q: the weight of the water actually on the plate, plus the plate's own (gravity acts on it)
    q = result.summary["fluid_mass_kg_per_m"] * G / solid.mesh.length_m \
        + solid.material.density_kg_per_m3 * G * solid.mesh.thickness_m
    expected = timoshenko_clamped_midspan(q, solid.mesh.length_m, solid.mesh.thickness_m,
                                          solid.material.youngs_modulus_Pa, solid.material.poisson_ratio)
    settled = h["time_s"] >= 0.4
    assert h["mid_deflection_m"][settled].mean() == pytest.approx(expected, rel=0.05)


def test_wall_pressure_and_plate_load_of_the_settled_column_are_its_weight_per_area(plate_run):
    # both measures of the pressure on the plate: the water at the wall (Shepard) and the load the
    # plate's nodes receive per unit length (measure: load); in equilibrium both carry the column
    loaded, result, h = plate_run
    weight_per_area = result.summary["fluid_mass_kg_per_m"] * G / loaded.case.solids[0].mesh.length_m
    settled = h["time_s"] >= 0.4
    assert h["mid_water_pressure_Pa"][settled].mean() == pytest.approx(weight_per_area, rel=0.03)
    assert h["mid_load_pressure_Pa"][settled].mean() == pytest.approx(weight_per_area, rel=0.03)


def test_solid_receives_exactly_the_force_the_fluid_feels(plate_run):
    _, result, _ = plate_run
    solid = result.summary["solids"][0]
    assert np.linalg.norm(solid["impulse_from_fluid_N_s_per_m"]) > 1e3
    assert solid["momentum_mismatch"] < 0.01


THIN = ["solids.0.mesh.thickness_m=0.0125", "solids.0.mesh.origin_m=[0.0, -0.0125]"]


def test_thin_plate_without_dry_layers_leaks_and_the_guard_names_it(tmp_path):
    """Without dry-side layers a 12.5 mm plate (2 node rows; 2h = 65 mm) under 2 m of water leaks
    (at t = 0.07 s, a particle 5.7 mm into the plate near the clamped corner): the reason for
    dry_layers. The run must stop on the penetration guard, not for another reason."""
    result = run_case(thin_plate_case([]), tmp_path)
    assert result.summary["status"] == "failed" and result.summary["cause"] == "wall_penetration", result.summary
    assert result.summary["simulated_time_s"] < 0.3


def test_thin_plate_with_dry_layers_seals_the_water_above_it(tmp_path):
    thin_plate_seals(tmp_path, ["solids.0.dry_face=bottom_face", "solids.0.dry_layers=3"])


def thin_plate_case(extra):
    # 12.5 mm plate (two node rows), kernel support 2h = 65 mm: the fluid sees through it
    loaded = load_case(CASES / "hydrostatic_plate.yaml", THIN + extra + [
        "solids.0.material.youngs_modulus_Pa=1.0e11", "probes.0.y_m=-0.00625", "time.end_time_s=0.3",
        "output.field_interval_s=0.3"])
    assert 2 * 1.3 * loaded.case.discretisation.dx_m > loaded.case.solids[0].mesh.thickness_m
    return loaded


def thin_plate_seals(tmp_path, extra):
    result = run_case(thin_plate_case(extra), tmp_path)
    assert result.completed, result.summary["message"]
    import h5py
    with h5py.File(tmp_path / "fields.h5") as f:
        last = f[sorted(k for k in f if k.startswith("frame"))[-1]]
        fluid = last["kind"][:] == 0
        y = last["position_m"][:, 1][fluid]
    assert y.min() > 0.0          # no fluid particle below the plate's top face


def dummy_density(nodes, volume, point, h):
    """sum_J V_J W(point - x_J): the share of the kernel support a fluid particle there sees as wall."""
    w = np.array([wendland_w(r, h) for r in np.linalg.norm(nodes - point, axis=1)])
    return float(volume @ w)


def test_fluid_at_the_keel_sees_one_wall_where_the_wedge_plates_overlap():
    # the two plates of case 3 cross at the keel; a fluid particle half a spacing below it must see
    # about the wall a particle sees at mid-span (a little less: the keel is a 160 deg corner)
    dx, beta = 0.01, np.radians(10.0)
    m = wedge_plates(10.0, 0.6093, 0.04, dx)
    volume = node_dummy_volumes(m, dx)
    hidden = volume == 0.0
    assert 0 < hidden.sum() <= 10 and np.abs(m.nodes[hidden]).max() < 0.05      # only at the keel
    assert np.all(volume[~hidden] == dx * dx)
    keel = np.array([0.0, -0.5 * dx])
    mid = np.array([0.3, 0.3 * np.tan(beta)]) + 0.5 * dx * np.array([np.sin(beta), -np.cos(beta)])
    ratio = dummy_density(m.nodes, volume, keel, 1.3 * dx) / dummy_density(m.nodes, volume, mid, 1.3 * dx)
    assert 0.85 < ratio < 1.0
    doubled = dummy_density(m.nodes, np.full(len(volume), dx * dx), keel, 1.3 * dx) \
        / dummy_density(m.nodes, volume, mid, 1.3 * dx)
    assert doubled > 1.4                     # what the fluid saw before: one and a half walls
    assert np.all(node_dummy_volumes(plate(1.0, 0.05, 0.0125), 0.0125) == 0.0125 ** 2)   # one part


@pytest.mark.parametrize("x_m, window_m", [(0.5, 0.1), (0.03, 0.1), (0.0, 0.05), (1.0, 0.0625)])
def test_surface_load_probe_reads_a_uniform_pressure_anywhere_on_the_plate(x_m, window_m):
    # a uniform 1 MPa on the top face, as the follower tractions give it to the nodes, read back by
    # the load window in the middle, near and at the clamped ends (where the window is clipped)
    scene = build_scene(load_case(CASES / "hydrostatic_plate.yaml").case, CASES)
    e = scene.elastic[0]
    top = face_segments(e, "top_face")
    e.fluid_load[:] = 0.0
    face_forces(e.body.solver.positions(), top, 1.0e6, e.fluid_load)
    segment, nodes, weights, length = e.body.surface_window(x_m, 0.0, window_m, top)
    probe = SolidLoadValue(columns=["p"], elastic=e, segment=segment, nodes=nodes, weights=weights, length_m=length)
    assert length == pytest.approx(min(x_m + window_m / 2, 1.0) - max(x_m - window_m / 2, 0.0))
    assert probe.measure(None)[0] == pytest.approx(1.0e6, rel=1e-9)


def test_a_probe_on_a_face_the_mesh_lacks_stops_the_run_before_it_writes(tmp_path):
    loaded = load_case(CASES / "scolan_wedge.yaml", ["discretisation.dx_m=0.04", "probes.3.face=keel_face"])
    with pytest.raises(CaseError, match="no face 'keel_face'"):
        run_case(loaded, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_scenes_build_only_what_they_use():
    rigid = build_scene(load_case(CASES / "zhao_wedge.yaml", ["discretisation.dx_m=0.05"]).case, CASES)
    assert [m.kind for m in rigid.systems] == ["body"]      # no solid solver
    elastic = build_scene(load_case(CASES / "scolan_wedge.yaml", ["discretisation.dx_m=0.04"]).case, CASES)
    assert [m.kind for m in elastic.systems] == ["elastic"]   # no rigid dynamics
    solid_only = build_scene(load_case(CASES / "clamped_plate_vibration.yaml").case, CASES)
    assert solid_only.params is None and solid_only.initial is None    # no particles
    assert [m.kind for m in solid_only.systems] == ["solid"]


def coarse_wedge(tmp_path, dx):
    loaded = load_case(CASES / "scolan_wedge.yaml", [f"discretisation.dx_m={dx}", "time.end_time_s=0.0005",
                                                     "output.field_interval_s=null"])
    result = run_case(loaded, tmp_path)
    assert result.completed, result.summary["message"]
    assert result.summary["solids"][0]["momentum_mismatch"] < 1e-9
    h = read_probe_csv(tmp_path / "probes.csv")
    return h["A_pressure_Pa"][h["time_s"] >= 0.0002]


def test_coarse_elastic_wedge_runs_stable_and_conserves_momentum(tmp_path):
    keel = coarse_wedge(tmp_path, 0.02)
    assert np.isfinite(keel).all() and 0.0 < keel.mean() < 12e6


def test_coarse_elastic_wedge_keel_pressure_is_4_to_12_MPa_after_0p2_ms(tmp_path):
    # 6.1-8.9 MPa, mean 8.0 (rigid Wagner: 8.02). Before the keel overlap was hidden from the fluid
    # (node_dummy_volumes) it dipped to 2.2 MPa at 0.2 ms and held 4.6-6.6 MPa
    keel = coarse_wedge(tmp_path, 0.02)
    assert keel.min() > 4e6 and keel.max() < 12e6, (keel.min(), keel.max())


@pytest.mark.parametrize("integrator", ["predict_evaluate_correct", "predictor_corrector"])
def test_the_midpoint_evaluation_sees_the_elastic_wall_at_the_midpoint(integrator):
    """The predictor stage puts the fluid at t_n + dt/2; the solid's nodes go there too (at their
    velocity), so the evaluation whose rates move the fluid and load the solid sees both at one time."""
    from wcsph_spim.integrators import INTEGRATORS
    from wcsph_spim.runner import _build
    from wcsph_spim.timeloop import TimeLoop

    loaded = load_case(CASES / "scolan_wedge.yaml", ["discretisation.dx_m=0.04", f"time.integrator={integrator}"])
    scene, _, solver = _build(loaded)
    elastic = scene.elastic[0]
    nodes = slice(elastic.start, elastic.start + elastic.n_nodes)
    seen = []                                 # (dummy y - node y) / node vy at each evaluation
    evaluate = solver.evaluate

    def recording_evaluate():
        pos, v = elastic.body.solver.positions(), elastic.body.solver.v
        seen.append((solver.state.y[nodes] - pos[:, 1]) / v[:, 1])
        evaluate()

    solver.evaluate = recording_evaluate
    steps = []
    integ = INTEGRATORS[integrator]()
    step = integ.step
    integ.step = lambda systems, t_n, dt: (steps.append(dt), step(systems, t_n, dt))[1]
    loop = TimeLoop(solver=solver, end_time_s=3e-5, cfl=0.25, fixed_dt_s=None, sample_interval_s=1.0,
                    members=scene.systems, integrator=integ)
    loop.run()
    assert len(steps) >= 3 and all(np.abs(elastic.body.solver.v[:, 1]) > 1.0)
    ahead = [float(np.median(s)) for s in seen]
    for s, a in zip(seen, ahead):
        np.testing.assert_allclose(s, a, atol=1e-12)          # every node the same time ahead
    midpoints = [a for a in ahead if a > 0.0]
    np.testing.assert_allclose(midpoints, 0.5 * np.array(steps[-len(midpoints):]), rtol=1e-9)
    assert len(midpoints) == len(steps)                       # one midpoint evaluation a step


def test_a_free_carrier_slows_under_the_water_and_the_rig_momentum_balance_closes(tmp_path):
    """Case 3's plates on a free 2000 kg/m carrier (elastic_wedge_drop.yaml, coarse): the carrier
    decelerates, the momentum of plates plus carrier changes by the applied loads and its weight to
    round-off, and the solid receives what the fluid feels."""
    loaded = load_case(CASES / "elastic_wedge_drop.yaml", ["discretisation.dx_m=0.04", "solids.0.mesh.node_spacing_m=0.02",
                                                           "time.end_time_s=0.0006", "output.field_interval_s=null"])
    result = run_case(loaded, tmp_path)
    assert result.completed, result.summary["message"]
    solid = result.summary["solids"][0]
    carrier = solid["carrier"]
    impulse = np.array(carrier["applied_impulse_N_s_per_m"])
    assert impulse[1] > 50.0                                         # the water pushes up: it slows
    assert carrier["rig_momentum_mismatch_N_s_per_m"] < 1e-10 * abs(impulse[1])
    assert solid["momentum_mismatch"] < 1e-9
    h = read_probe_csv(tmp_path / "probes.csv")
    v = h["rig_velocity_y_m_per_s"]
    assert v[0] == -30.0 and -30.0 < v[-1] < -29.0 and (np.diff(v) >= -1e-9).all()
    moved = np.trapezoid(h["rig_velocity_y_m_per_s"], h["time_s"])   # the displacement it reports
    assert h["rig_displacement_y_m"][-1] == pytest.approx(moved, rel=1e-3)
