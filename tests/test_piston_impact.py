"""A wall with an exact answer under impact: a piston started impulsively at V into still water, as a
rigid body's shell and as an elastic solid's nodes (cases/piston_impact*.yaml). Behind the front, which
runs at U = V/2 + sqrt(c0^2 + V^2/4) (the jump of p = c0^2 (rho - rho0)), the water is at rest
relative to the piston at rho0 U V, uniform up to the wall: the first water row may carry no more
than the rows behind it, and the load the wall receives is that pressure (docs/NUMERICS-notes.md
item 22 and D16)."""

import h5py
import numpy as np
import pytest

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

V, C0, RHO0 = 1.0, 50.0, 1000.0
CROSSING_S = 0.010            # the front crosses the first half of the 1 m column
ROWS = 6                      # the first water row and five behind it


def exact_pressure() -> float:
    front_speed = 0.5 * V + np.sqrt(C0 ** 2 + 0.25 * V ** 2)
    return RHO0 * front_speed * V


def row_pressures(fields: str, dx: float) -> np.ndarray:
    """Mean pressure of each water row below the piston's face, |x| < 0.3 m, over the frames up to
    CROSSING_S at which the front has passed the row by four spacings [Pa]."""
    total, count = np.zeros(ROWS), np.zeros(ROWS)
    with h5py.File(fields) as h5:
        for name in (k for k in h5 if k.startswith("frame_")):
            frame = h5[name]
            t = frame.attrs["time_s"]
            if t > CROSSING_S + 1e-9:
                continue
            water = frame["kind"][:] == 0
            xy, p = frame["position_m"][:][water], frame["pressure_Pa"][:][water]
            depth = -V * t - xy[:, 1]                # below the face, which started at y = 0
            row = np.floor(depth / dx).astype(int)
            use = (np.abs(xy[:, 0]) < 0.3) & (depth >= 0.0) & (row < ROWS) & (depth < C0 * t - 4 * dx)
            np.add.at(total, row[use], p[use])
            np.add.at(count, row[use], 1)
    assert count.min() > 50
    return total / count


@pytest.fixture(scope="module", params=[("piston_impact", 0.01), ("piston_impact", 0.005),
                                        ("piston_impact_elastic", 0.01), ("piston_impact_elastic", 0.005)],
                ids=lambda p: f"{p[0]}-dx{p[1]}")
def piston_run(request, tmp_path_factory):
    case, dx = request.param
    out = tmp_path_factory.mktemp(f"{case}_{dx}")
    result = run_case(load_case(CASES / f"{case}.yaml", [f"discretisation.dx_m={dx}"]), out)
    assert result.completed, result.summary["message"]
    return dx, out


def test_impulsive_piston_pressure_is_rho0_U_V_in_the_first_row_and_the_rows_behind(piston_run):
    # measured (rigid and elastic alike): 1.001-1.017 x rho0 U V at dx 0.01, 0.999-1.007 at 0.005
    dx, out = piston_run
    rows = row_pressures(str(out / "fields.h5"), dx) / exact_pressure()
    np.testing.assert_allclose(rows, 1.0, atol=0.02)
    assert rows[0] <= rows[1:].max() + 0.01              # the first row carries no more than those behind


def test_impulsive_piston_load_on_the_wall_is_rho0_U_V(piston_run):
    # the load window's lattice sum of the kernel gradient: -1.3 % at dx 0.01, -2.1 % at 0.005 (both walls)
    dx, out = piston_run
    h = read_probe_csv(out / "probes.csv")
    behind = (h["time_s"] > 0.001) & (h["time_s"] <= CROSSING_S + 1e-9)
    assert h["mid_load_pressure_Pa"][behind].mean() == pytest.approx(exact_pressure(), rel=0.025)
    assert h["mid_pressure_Pa"][behind].mean() == pytest.approx(exact_pressure(), rel=0.02)
