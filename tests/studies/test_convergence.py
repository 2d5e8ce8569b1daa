"""The convergence sweep on a tiny case: files, columns, resume, --jobs 2 = --jobs 1, order maths."""

import csv

import numpy as np
import pytest
from typer.testing import CliRunner

from wcsph_spim.studies.convergence import observed_order, peak_convergence, richardson
from wcsph_spim.cli import app

runner = CliRunner()


def test_observed_order_and_richardson_recover_a_known_order():
    h = np.array([0.04, 0.02, 0.01])
    e = 3.0 * h ** 1.7
    assert observed_order(h, e) == pytest.approx([1.7, 1.7])
    f = 2.5 + 0.8 * h ** 2
    assert richardson(h, f) == pytest.approx(2.5, rel=1e-12)


def test_richardson_refuses_differences_that_grow():
    h = np.array([0.04, 0.02, 0.01])
    assert np.isnan(richardson(h, np.array([6.19, 6.29, 6.55])))     # the 30 deg profile peaks: not asymptotic


def test_a_profile_peak_reports_its_order_against_the_exact_value_and_an_estimate():
    """Peaks against an exact value: the order of the error, and with two finest dx the
    extrapolation at that order (6.927 back from a first-order sequence)."""
    h = np.array([0.0025, 0.00125, 0.000625])
    errors = [{"column": "surface f: self-similar Cp peak", "reference": "Z&F", "peak_simulated": 6.927 - 0.5 * dx / 0.0025,
               "peak_reference": 6.927} for dx in h]
    summaries = [{"errors": [e]} for e in errors]
    text = peak_convergence(h, summaries, [0, 1, 2], "surface f: self-similar Cp peak vs Z&F")
    assert "1.00, 1.00" in text and "Richardson peak estimate 6.927" in text
    bent = [{"errors": [dict(errors[i], peak_simulated=v)]} for i, v in enumerate((6.19, 6.29, 6.55))]
    text = peak_convergence(h, bent, [0, 1, 2], "surface f: self-similar Cp peak vs Z&F")
    assert "not yet in the asymptotic range" in text and "estimate 6.81 from the two finest dx at an assumed first" in text


def sweep(cases_dir, out, jobs):
    return runner.invoke(app, ["convergence", str(cases_dir / "dam_break.yaml"), "--dx", "0.2", "--dx", "0.1",
                               "--cfl", "0.25", "--dt", "1e-3", "--set", "time.end_time_s=0.3",
                               "--set", "output.field_interval_s=null", "--jobs", str(jobs), "--out", str(out)])


def rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_convergence_sweep_writes_tables_and_picture_and_resumes(cases_dir, tmp_path):
    out = tmp_path / "sweep"
    result = sweep(cases_dir, out, 1)
    assert result.exit_code == 0, result.output
    table = rows(out / "convergence.csv")
    assert len(table) == 4
    assert {"dx_m", "step_policy", "wall_time_s", "steps",
            "front_x_m vs Koshizuka & Oka 1996 experiment [relative L2]"} <= set(table[0])
    assert "observed order" in (out / "convergence.md").read_text()
    import matplotlib.image
    image = matplotlib.image.imread(out / "error_vs_runtime.png")
    assert image.shape[:2] == (600, 900) and image.std() > 0.01
    # a second call finds every run finished and skips it
    again = sweep(cases_dir, out, 1)
    assert again.exit_code == 0 and again.output.count("skip") == 4
    # an interrupted sweep: one run's results gone, only that one runs again
    (out / "dx0.1_cfl0.25" / "summary.json").unlink()
    resumed = sweep(cases_dir, out, 1)
    assert resumed.output.count("skip") == 3 and "done" in resumed.output
    # --jobs 2 gives the same errors (no kernel's result depends on threads or processes)
    parallel = sweep(cases_dir, tmp_path / "sweep2", 2)
    assert parallel.exit_code == 0, parallel.output
    key = "front_x_m vs Koshizuka & Oka 1996 experiment [relative L2]"
    assert [r[key] for r in rows(tmp_path / "sweep2" / "convergence.csv")] == [r[key] for r in table]


def test_sweep_through_a_dask_scheduler_gives_the_same_table(cases_dir, tmp_path):
    from dask.distributed import LocalCluster

    args = ["--dx", "0.2", "--cfl", "0.25", "--set", "time.end_time_s=0.3", "--set", "output.field_interval_s=null"]
    local = runner.invoke(app, ["convergence", str(cases_dir / "dam_break.yaml"), *args, "--out", str(tmp_path / "a")])
    assert local.exit_code == 0, local.output
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = runner.invoke(app, ["convergence", str(cases_dir / "dam_break.yaml"), *args,
                                     "--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "b")])
    assert remote.exit_code == 0, remote.output
    key = "front_x_m vs Koshizuka & Oka 1996 experiment [relative L2]"
    assert [r[key] for r in rows(tmp_path / "b" / "convergence.csv")] == [r[key] for r in rows(tmp_path / "a" / "convergence.csv")]
