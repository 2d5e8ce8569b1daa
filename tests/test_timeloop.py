"""The time loop's integrators: second order in dt on a smooth problem, for the fluid particles and a
free-falling rigid body stepped together (NUMERICS.md section 1; integrators.py), and the rate
evaluations each takes a step.

The rates are those of two harmonic oscillators in place of the SPH equations (the fluid solver's
`evaluate` is replaced): the loop's own stages, sample hitting and body coupling are what is tested."""

import math

import numpy as np
import pytest

from wcsph_spim.bodies.free_rigid import FreeRigid
from wcsph_spim.bodies.rigid import RigidBody
from wcsph_spim.core import FluidParameters
from wcsph_spim.fluid.solver import FluidSolver
from wcsph_spim.integrators import INTEGRATORS
from wcsph_spim.state import ParticleState
from wcsph_spim.timeloop import TimeLoop

OMEGA_FLUID, OMEGA_BODY, G, MASS_BODY = 2.0 * math.pi, 3.0, 9.81, 50.0
X_EQ, Y_EQ = 0.5, 2.0


def oscillators(dt: float, integrator: str, end_s: float = 0.8):
    state = ParticleState(x=np.array([X_EQ + 0.1, 0.0]), y=np.array([0.5, Y_EQ]), vx=np.zeros(2), vy=np.zeros(2),
                          rho=np.full(2, 1000.0), p=np.zeros(2), mass=np.array([1.0, 1.0]),
                          group=np.array([-1, 1], np.int32), n_fluid=1, h=np.full(2, 0.01))
    params = FluidParameters(rho0=1000.0, c0=10.0, h=0.01, dx=0.01, gx=0.0, gy=-G, alpha=0.0, delta=0.0,
                             hydrostatic_correction=False, surface_threshold=0.0)
    solver = FluidSolver(params, state, 2, (-1.0, 1.0, -1.0, 4.0), np.zeros((0, 4)))
    motion = FreeRigid(x0=0.0, y0=Y_EQ + 0.05, theta0=0.0, com_local=(0.0, 0.0), mass=MASS_BODY, inertia=1.0, g=G,
                       fixed=(True, False, True))                 # heave only
    body = RigidBody(name="b", group=1, start=1, stop=2, local_x=np.zeros(1), local_y=np.zeros(1),
                     vertices=np.array([[-0.1, 0.0], [0.1, 0.0], [0.0, 0.1]]), motion=motion)

    def evaluate():                       # x'' = -w^2 (x - x_eq); body: F_y = M g - M w^2 (y - y_eq)
        r = solver.rates
        r.ax[0] = -OMEGA_FLUID ** 2 * (state.x[0] - X_EQ)
        r.ay[0] = 0.0
        r.drho[0] = 0.0
        force_y = MASS_BODY * G - MASS_BODY * OMEGA_BODY ** 2 * (motion.now.y - Y_EQ)
        r.group_accel[0, 1, 1] = -force_y / state.mass[0]      # group_forces = -sum_a m_a group_accel
        solver.evaluations += 1

    solver.evaluate = evaluate
    loop = TimeLoop(solver=solver, end_time_s=end_s, cfl=0.25, fixed_dt_s=dt, sample_interval_s=end_s,
                    members=[body], integrator=INTEGRATORS[integrator]())
    loop.run()
    t = loop.t_s                          # phase-space error: position and velocity / omega
    fluid_error = math.hypot(state.x[0] - (X_EQ + 0.1 * math.cos(OMEGA_FLUID * t)),
                             (state.vx[0] + 0.1 * OMEGA_FLUID * math.sin(OMEGA_FLUID * t)) / OMEGA_FLUID)
    body_error = math.hypot(motion.now.y - (Y_EQ + 0.05 * math.cos(OMEGA_BODY * t)),
                            (motion.now.vy + 0.05 * OMEGA_BODY * math.sin(OMEGA_BODY * t)) / OMEGA_BODY)
    return fluid_error, body_error, loop.stats.steps, solver.evaluations


@pytest.mark.parametrize("integrator", sorted(INTEGRATORS))
def test_each_integrator_is_second_order_for_fluid_and_rigid_body_together(integrator):
    errors = [oscillators(dt, integrator) for dt in (1 / 100, 1 / 200, 1 / 400)]
    assert [e[2] for e in errors] == [80, 160, 320]
    for k in (0, 1):
        orders = [math.log2(errors[i][k] / errors[i + 1][k]) for i in range(2)]
        assert all(1.9 < q < 2.1 for q in orders), orders
    assert errors[-1][0] < 2e-3 * 0.1 and errors[-1][1] < 2e-3 * 0.05


@pytest.mark.parametrize("integrator", sorted(INTEGRATORS))
def test_rate_evaluations_per_step(integrator):
    """PEC evaluates once a step, after the run's first evaluation; Monaghan's twice a step, except
    where the evaluation of a sample (or the start) serves as the next step's first: here the start,
    and the one sample, at the end, costs one more."""
    _, _, steps, evaluations = oscillators(1 / 100, integrator)
    expected = 1 + steps if integrator == "predict_evaluate_correct" else 2 * steps + 1
    assert evaluations == expected


def test_the_time_loop_runs_on_one_blas_thread_even_when_numpy_was_imported_first():
    """The package's one-BLAS-thread setting reaches a BLAS numpy loaded before the package did (the
    environment variable alone does not): checked in a fresh process, numpy imported first."""
    import os
    import subprocess
    import sys

    code = (
        "import numpy, threadpoolctl\n"
        "before = max(i['num_threads'] for i in threadpoolctl.threadpool_info() if i['user_api'] == 'blas')\n"
        "from wcsph_spim.runner import blas_threads\n"
        "with blas_threads():\n"
        "    inside = max(i['num_threads'] for i in threadpoolctl.threadpool_info() if i['user_api'] == 'blas')\n"
        "print(before, inside)\n")
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    before, inside = (int(v) for v in out.split())
    assert inside == 1
    assert before > 1 or os.cpu_count() == 1       # numpy first: the variable alone would leave it at the default


def free_body_oscillators(dt: float, integrator: str, end_s: float = 0.8):
    """A body free in x, y and roll on three springs (force and moment fed through its two dummies'
    pair forces, as the fluid's would be), beside the fluid oscillator: the phase-space error of each
    degree of freedom at the end."""
    from wcsph_spim.bodies.free_rigid import FreeRigid

    w = {"x": 2.0, "y": 3.0, "theta": 4.0}
    mass, inertia, x_eq, y_eq, theta_eq = 20.0, 0.5, 0.3, Y_EQ, 0.1
    start = {"x": x_eq + 0.02, "y": y_eq + 0.05, "theta": theta_eq + 0.2}
    state = ParticleState(x=np.array([X_EQ + 0.1, 0.0, 0.0]), y=np.array([0.5, 0.0, 0.0]), vx=np.zeros(3),
                          vy=np.zeros(3), rho=np.full(3, 1000.0), p=np.zeros(3), mass=np.ones(3),
                          group=np.array([-1, 1, 1], np.int32), n_fluid=1, h=np.full(3, 0.01))
    params = FluidParameters(rho0=1000.0, c0=10.0, h=0.01, dx=0.01, gx=0.0, gy=-G, alpha=0.0, delta=0.0,
                             hydrostatic_correction=False, surface_threshold=0.0)
    solver = FluidSolver(params, state, 2, (-1.0, 1.0, -1.0, 4.0), np.zeros((0, 4)))
    motion = FreeRigid(x0=start["x"], y0=start["y"], theta0=start["theta"], com_local=(0.0, 0.0), mass=mass,
                       inertia=inertia, g=G)
    body = RigidBody(name="b", group=1, start=1, stop=3, local_x=np.array([0.1, -0.1]), local_y=np.zeros(2),
                     vertices=np.array([[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05]]), motion=motion)
    body.place(state)

    def evaluate():
        r, k = solver.rates, motion.com
        r.ax[0] = -OMEGA_FLUID ** 2 * (state.x[0] - X_EQ)
        r.ay[0] = r.drho[0] = 0.0
        force = np.array([-mass * w["x"] ** 2 * (k.x - x_eq), mass * G - mass * w["y"] ** 2 * (k.y - y_eq)])
        moment = -inertia * w["theta"] ** 2 * (k.theta - theta_eq)
        lever = np.array([state.x[1] - k.x, state.y[1] - k.y])        # the first dummy's, from G
        q = moment / (2.0 * lever @ lever) * np.array([-lever[1], lever[0]])
        r.dummy_force[0], r.dummy_force[1] = 0.5 * force + q, 0.5 * force - q
        r.group_accel[0, 1] = -force / state.mass[0]
        solver.evaluations += 1

    solver.evaluate = evaluate
    loop = TimeLoop(solver=solver, end_time_s=end_s, cfl=0.25, fixed_dt_s=dt, sample_interval_s=end_s,
                    members=[body], integrator=INTEGRATORS[integrator]())
    loop.run()
    t, k = loop.t_s, motion.com
    errors = []
    for name, value, rate, eq in (("x", k.x, k.vx, x_eq), ("y", k.y, k.vy, y_eq), ("theta", k.theta, k.omega, theta_eq)):
        a, om = start[name] - eq, w[name]
        errors.append(math.hypot(value - (eq + a * math.cos(om * t)), (rate + a * om * math.sin(om * t)) / om) / a)
    return errors


@pytest.mark.parametrize("integrator", sorted(INTEGRATORS))
def test_each_integrator_is_second_order_for_a_body_free_in_three_degrees(integrator):
    """Surge, heave and roll, the moment summed from the dummies' shares as in a run."""
    errors = [free_body_oscillators(dt, integrator) for dt in (1 / 100, 1 / 200, 1 / 400)]
    for k in range(3):
        orders = [math.log2(errors[i][k] / errors[i + 1][k]) for i in range(2)]
        assert all(1.9 < q < 2.1 for q in orders), (k, orders)
    assert max(errors[-1]) < 5e-3
