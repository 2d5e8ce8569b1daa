"""Every guard of the time loop, each tripped by one tiny case: the run stops with status
`failed`, the named cause, the time and step in the message, and the state at the stop as the
last field frame."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from tests.conftest import CASES
from wcsph_spim import integrators
from wcsph_spim.case.loader import load_case
from wcsph_spim.fluid.solver import FluidSolver
from wcsph_spim.runner import run_case

TANK = ["discretisation.dx_m=0.1", "time.end_time_s=0.2", "output.field_interval_s=0.05", "probes.0.y_m=0.05"]


def run_with_fault(tmp_path, monkeypatch, fault, after_evaluations: int = 6, overrides=TANK):
    """Run the hydrostatic tank; after some evaluations, `fault(solver)` breaks the state. The
    broken state is also made the step's level n, so that the integrator's final update (from level
    n, when the evaluation is a midpoint one) keeps it."""
    original = FluidSolver.evaluate

    def evaluate(self):
        if self.evaluations == after_evaluations:
            fault(self)
            for name, saved in self.level_n.arrays.items():
                saved[:] = getattr(self.state, name)[: self.state.n_fluid]
        original(self)

    monkeypatch.setattr(FluidSolver, "evaluate", evaluate)
    return run_case(load_case(CASES / "hydrostatic_tank.yaml", overrides), tmp_path / "run")


def assert_stopped(result, cause: str, words: tuple[str, ...] = ()):
    s = result.summary
    assert s["status"] == "failed" and s["cause"] == cause, s["message"]
    for w in ("t = ", "step") + words:
        assert w in s["message"], s["message"]
    with h5py.File(result.out_dir / "fields.h5") as f:
        last = sorted(k for k in f if k.startswith("frame"))[-1]
        assert f[last].attrs["time_s"] == pytest.approx(s["simulated_time_s"])


def test_non_finite_value_stops_the_run_naming_the_particle(tmp_path, monkeypatch):
    def fault(solver):
        solver.state.vx[3] = np.nan
    assert_stopped(run_with_fault(tmp_path, monkeypatch, fault), "non_finite", ("particle",))


def test_particle_leaving_the_domain_stops_the_run(tmp_path, monkeypatch):
    def fault(solver):
        solver.state.x[5] = 1e3
    result = run_with_fault(tmp_path, monkeypatch, fault)
    assert result.summary["cause"] == "particle_left_domain" and "particle 5" in result.summary["message"]


def test_wall_penetration_stops_the_run_at_the_next_sample(tmp_path, monkeypatch):
    def fault(solver):
        solver.state.y[7] = -0.12          # below the tank bottom, past the first layer of wall dummies
        solver.state.vy[7] = 0.0
    sampled_often = TANK + ["output.probe_interval_s=0.0025"]   # before the wall pushes it back out
    assert_stopped(run_with_fault(tmp_path, monkeypatch, fault, overrides=sampled_often), "wall_penetration",
                   ("a tank wall",))


def test_collapsing_time_step_stops_the_run(tmp_path, monkeypatch):
    original = integrators.stable_dt
    calls = {"n": 0}

    def stable_dt(fluid, cfl, extra_speed=0.0):     # e.g. a particle at 1e14 m/s: CFL h / (c0 + v)
        calls["n"] += 1
        return 1e-13 if calls["n"] > 5 else original(fluid, cfl, extra_speed)

    monkeypatch.setattr(integrators, "stable_dt", stable_dt)
    result = run_case(load_case(CASES / "hydrostatic_tank.yaml", TANK), tmp_path / "run")
    assert_stopped(result, "dt_collapse", ("floor",))


def test_density_deviation_stops_the_run(tmp_path, monkeypatch):
    def fault(solver):
        solver.state.rho[: solver.state.n_fluid // 2] *= 1.5
    assert_stopped(run_with_fault(tmp_path, monkeypatch, fault), "density_deviation")


def test_inverted_solid_element_stops_the_run(tmp_path):
    overrides = ["solids.0.loads.0.pressure_Pa=1e9", "solids.0.material.youngs_modulus_Pa=1e7",
                 "time.end_time_s=2e-3", "output.field_interval_s=1e-4",
                 "discretisation.dx_m=0.02"]
    result = run_case(load_case(CASES / "clamped_plate_vibration.yaml", overrides), tmp_path / "run")
    s = result.summary
    assert s["status"] == "failed" and s["cause"] == "inverted_element" and "det F" in s["message"], s["message"]
    with h5py.File(result.out_dir / "solid.h5") as f:
        last = sorted(k for k in f if k.startswith("frame"))[-1]
        assert f[last].attrs["time_s"] == pytest.approx(s["simulated_time_s"])
