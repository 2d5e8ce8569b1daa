"""Surface profiles: the windows that tile a stretch, the envelope, the self-similar profile and its peak."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from wcsph_spim.analysis.surface_profile import (envelope, profile_peak, root_following_profile, running_mean,
                                                 self_similar_profile, smoothed)
from wcsph_spim.bodies.geometry import OutlineWindowSet, outline_tiles, outline_window
from wcsph_spim.case.loader import load_case
from wcsph_spim.observers import BodyLoadProbes
from wcsph_spim.runner import run_case

from ..conftest import CASES
from wcsph_spim.errors import CaseError

WEDGE = np.array([[0.0, 0.0], [0.25, 0.144338], [0.25, 0.3], [-0.25, 0.3], [-0.25, 0.144338]])


def _fake_solver(n: int, seed: int, group: int = 1):
    """Water particles beside the wedge's faces pushing on dummy group `group` with random forces."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-0.25, 0.25, n)
    y = np.abs(x) * math.tan(math.radians(30.0)) - rng.uniform(0.0, 0.01, n)
    force = rng.normal(size=(n, 2))
    state = SimpleNamespace(x=x, y=y, n_fluid=n, mass=np.ones(n))
    group_accel = np.zeros((n, group + 1, 2))
    group_accel[:, group] = -force               # readings.group_forces_by_fluid: -m_a group_accel[a, group]
    return SimpleNamespace(state=state, rates=SimpleNamespace(group_accel=group_accel)), force


@pytest.mark.parametrize("start,end", [((0.0, 0.0), (0.25, 0.144338)), ((0.0, 0.0), (-0.25, 0.144338)),
                                       ((0.05, 0.05 * 0.144338 / 0.25), (0.2, 0.2 * 0.144338 / 0.25))])
def test_tiles_read_as_the_separate_windows_and_add_up_to_one_window_over_the_stretch(start, end):
    """A surface profile's tiles, computed together, give each window's load as its own
    `body_pressure` window would, and their loads add up to that of one window over the stretch."""
    solver, _ = _fake_solver(400, 1)
    body = SimpleNamespace(group=1, vertices=WEDGE, to_body=lambda x, y: (x, y))      # at rest at the origin
    length = math.dist(start, end)

    def separate(n):
        centres = (np.arange(n) + 0.5) / n
        windows = [outline_window(WEDGE, start[0] + c * (end[0] - start[0]), start[1] + c * (end[1] - start[1]),
                                  length / n) for c in centres]
        probe = BodyLoadProbes(columns=[f"w{j}" for j in range(n)], body=body, windows=OutlineWindowSet(tuple(windows)),
                               spacing_m=0.004, n_fluid=400)
        return np.array(probe.measure(solver))

    whole = separate(1)[0] * length
    assert abs(whole) > 1.0
    for n in (7, 50, 231):
        tiles = outline_tiles(WEDGE, start, end, n, tolerance=1e-6)
        tiled = np.array(BodyLoadProbes(columns=[], body=body, windows=tiles, spacing_m=0.004, n_fluid=400).measure(solver))
        np.testing.assert_allclose(tiled, separate(n), rtol=1e-8, atol=1e-10 * abs(whole))   # window ends to round-off
        assert tiled.sum() * length / n == pytest.approx(whole, rel=1e-12)


def test_a_stretch_across_two_edges_is_refused():
    with pytest.raises(ValueError, match="does not lie along one outline edge"):
        outline_tiles(WEDGE, (0.1, 0.057735), (-0.1, 0.057735), 10, tolerance=0.005)


def test_envelope_gives_each_windows_largest_pressure_and_its_time():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    p = np.array([[1.0, 5.0], [4.0, np.nan], [2.0, 6.0], [3.0, 0.0]])
    peak, when = envelope(t, p)
    assert peak.tolist() == [4.0, 6.0] and when.tolist() == [1.0, 2.0]


def test_filtered_envelope_removes_a_one_sample_spike_and_keeps_a_root_passing_a_window():
    # case 3's scales: dx 0.005, c0 1500 m/s (filter 4 dx / c0 = 13.3 us), samples every 2 us; a
    # jet root at c' = 170 m/s passes a 10 mm window in 59 us: its peak (half-width 30 us) must stay,
    # a water-hammer spike of one particle (one sample) must go
    t = np.arange(0.0, 1e-3, 2e-6)
    root = 30e6 * np.exp(-0.5 * ((t - 5e-4) / 30e-6) ** 2)
    spiked = root.copy()
    spiked[100] += 60e6                                     # 2 us, 0.3 ms before the root
    filtered = running_mean(t, np.column_stack([root, spiked]), 4 * 0.005 / 1500.0)
    assert filtered[:, 0].max() == pytest.approx(30e6, rel=0.01)       # the root's peak kept within 1 %
    assert filtered[:, 1].max() == pytest.approx(30e6, rel=0.01)       # the spike no longer the envelope
    assert spiked.max() == pytest.approx(60e6, rel=0.01)
    # a width below the sample interval leaves the samples as they are; NaN (dry) reads as zero load
    same = running_mean(t[:4], np.array([[1.0], [np.nan], [3.0], [4.0]]), 1e-6)
    assert same[:, 0].tolist() == [1.0, 0.0, 3.0, 4.0]


def test_self_similar_profile_and_its_peak_recover_a_known_profile():
    """A pressure history built from a known Cp(z / V t) (peak 6.927 at 0.4243, as the 30 deg
    similarity solution) sampled by windows of 1.25 mm over 5-12.5 ms: the mean profile and the
    parabola through its top give the peak back to 0.2 % and its height to 0.002."""
    V, rho = 5.0, 1000.0

    def cp_exact(z):
        return 6.927 * np.exp(-((z - 0.4243) / 0.12) ** 2) + 0.5

    t = np.arange(0.005, 0.0125 + 1e-12, 1e-4)
    depth = V * t
    heights = (np.arange(231) + 0.5) * 1.25e-3 * 0.5           # window centres above the keel, 30 deg
    z = heights[None, :] / depth[:, None] - 1.0
    pressure = 0.5 * rho * V ** 2 * cp_exact(z)
    centres, cp, counts = self_similar_profile(pressure, heights, depth, np.full(t.size, V), rho, 0.01)
    assert centres[0] - 0.005 <= -1.0 + 1e-9 and counts.sum() == np.count_nonzero(z <= 2.0)
    peak, at = profile_peak(centres, cp)
    assert peak == pytest.approx(6.927 + 0.5, rel=2e-3)
    assert at == pytest.approx(0.4243, abs=2e-3)


def test_root_following_profile_keeps_a_peak_whose_place_jitters_where_the_plain_mean_flattens_it():
    """The 10 deg wedge's difficulty: a narrow peak (Cp 77.85 at 0.5556, half-width 0.02 in z / V t)
    whose place jitters by +-0.05 from sample to sample, read by 1 mm windows with noise of 5 % of the
    peak. The plain mean loses a third of it; placed on each sample's root it comes back within 5 %
    and at its mean height within 0.01."""
    rng = np.random.default_rng(7)
    V, rho = 30.0, 1000.0
    t = np.linspace(1.2e-3, 2.1e-3, 181)
    depth = V * t
    heights = (np.arange(700) + 0.5) * 1e-3 * np.tan(np.radians(10.0))      # 1 mm windows to x = 0.7 m
    z = heights[None, :] / depth[:, None] - 1.0
    where = 0.5556 + rng.uniform(-0.05, 0.05, t.size)
    cp = 77.85 * np.exp(-0.5 * ((z - where[:, None]) / 0.02) ** 2) + 5.0 + rng.normal(0.0, 0.05 * 77.85, z.shape)
    pressure = 0.5 * rho * V ** 2 * cp
    plain = profile_peak(*self_similar_profile(pressure, heights, depth, np.full(t.size, V), rho, 0.005)[:2])
    centres, mean, _, root = root_following_profile(pressure, heights, depth, np.full(t.size, V), rho, 0.005)
    peak, at = profile_peak(centres, smoothed(mean, 3))
    assert plain[0] < 0.75 * (77.85 + 5.0)
    assert peak == pytest.approx(77.85 + 5.0, rel=0.05)
    assert at == pytest.approx(np.mean(where), abs=0.01) and root == pytest.approx(np.mean(where), abs=0.01)


def test_a_stretch_off_the_body_outline_is_refused_naming_the_field():
    with pytest.raises(CaseError, match=r"probes\.1 \(right_face\) end_m at \(0\.3, 0\.144338\).*outline"):
        load_case(CASES / "wedge_similarity.yaml", ["probes.1.end_m=[0.3, 0.144338]"])


def test_a_reference_without_the_wedges_deadrise_is_refused_before_the_run(tmp_path):
    loaded = load_case(CASES / "wedge_similarity.yaml", ["bodies.0.shape.deadrise_deg=20.0",
                                                         "probes.1.end_m=[0.25, 0.0909936]",
                                                         "probes.2.end_m=[-0.25, 0.0909936]"])
    with pytest.raises(CaseError, match=r"probes\.1 \(right_face\)\.self_similar\.reference_file.*no row for "
                                        r"deadrise 20 deg"):
        run_case(loaded, tmp_path / "r")
    assert not (tmp_path / "r").exists()


COARSE = ["discretisation.dx_m=0.02", "discretisation.refinement.0.dx_m=0.01", "output.field_interval_s=null",
          "probes.1.windows=40", "probes.2.windows=40", "probes.1.self_similar.window_s=[0.001, 0.003]",
          "probes.2.self_similar.window_s=[0.001, 0.003]"]


def test_wedge_similarity_run_writes_profiles_envelopes_and_the_peak_against_the_reference(tmp_path):
    run = run_case(load_case(CASES / "wedge_similarity.yaml", COARSE + ["time.end_time_s=0.003"]), tmp_path / "r")
    assert run.completed
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    right = s["surfaces"]["right_face"]
    assert right["windows"] == 40 and right["peak_pressure_Pa"] > 0.5 * 1000 * 25   # above rho V^2 / 2
    assert 0.0 < right["peak_time_s"] <= 0.003
    entry = next(e for e in s["errors"] if e["column"] == "surface right_face: self-similar Cp peak")
    assert entry["peak_reference"] == 6.927 and entry["height_reference"] == 0.4243
    assert math.isfinite(entry["peak_simulated"]) and right["self_similar"]["entry_speed_spread"] == 0.0
    env = np.loadtxt(tmp_path / "r" / "surface_right_face_envelope.csv", delimiter=",", ndmin=2)
    assert env.shape == (40, 7) and env[:, 3].max() == pytest.approx(right["peak_pressure_Pa"])
    # the filtered envelope, 4 dx / c0 at the finest dx, beside the raw one and never above it
    assert right["filter_time_s"] == pytest.approx(4 * 0.01 / 200.0) and right["measure"] == "load"   # the box, c0
    assert env[:, 5].max() == pytest.approx(right["peak_filtered_pressure_Pa"])
    assert np.all(env[:, 5] <= env[:, 3] + 1e-6)
    # the symmetric wedge: the two faces' profiles agree in the mean
    left = s["surfaces"]["left_face"]["self_similar"]["peak_cp"]
    assert left == pytest.approx(right["self_similar"]["peak_cp"], rel=0.1)
