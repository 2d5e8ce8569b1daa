"""`wcsph-spim compare` and `wcsph-spim theory RUN_DIR`: what the scripts of earlier sessions did by
hand, as commands, checked on short runs."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from wcsph_spim.cli import app
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.studies.compare import compare_runs

runner = CliRunner()


@pytest.fixture(scope="module")
def two_dam_breaks(tmp_path_factory):
    from tests.conftest import CASES

    root = tmp_path_factory.mktemp("compare")
    runs = []
    for dx in (0.05, 0.04):
        out = root / f"dx{dx}"
        result = runner.invoke(app, ["run", str(CASES / "dam_break.yaml"), "--dx", str(dx), "--end-time", "0.1",
                                     "--out", str(out), "--quiet", "--set", "output.field_interval_s=null"])
        assert result.exit_code == 0, result.output
        runs.append(out)
    return runs


def test_a_run_compared_with_itself_differs_by_nothing(two_dam_breaks):
    a = two_dam_breaks[0]
    _, rows = compare_runs(a, a)
    assert rows and all(r.relative_l2 == 0.0 and r.peak_ratio == pytest.approx(1.0) for r in rows if r.peak_b)


def test_compare_reports_the_relative_l2_of_one_history_against_the_other(two_dam_breaks):
    a, b = two_dam_breaks
    _, rows = compare_runs(a, b, ["front_x_m"])
    ha, hb = read_probe_csv(a / "probes.csv"), read_probe_csv(b / "probes.csv")
    a_on_b = np.interp(hb["time_s"], ha["time_s"], ha["front_x_m"])
    expected = np.sqrt(np.mean((a_on_b - hb["front_x_m"]) ** 2)) / np.sqrt(np.mean(hb["front_x_m"] ** 2))
    assert rows[0].relative_l2 == pytest.approx(expected, rel=1e-12) and rows[0].relative_l2 > 0


def test_compare_command_prints_both_runs_and_refuses_an_unknown_column(two_dam_breaks):
    a, b = two_dam_breaks
    result = runner.invoke(app, ["compare", str(a), str(b)])
    assert result.exit_code == 0, result.output
    assert "front_x_m" in result.stdout and str(a) in result.stdout and "A / B: particles" in result.stdout
    result = runner.invoke(app, ["compare", str(a), str(b), "--column", "no_such_column"])
    assert result.exit_code == 2 and "no_such_column" in result.output


def test_theory_beside_a_finished_run_rewrites_its_theory_and_the_errors_its_summary_has(cases_dir, tmp_path):
    out = tmp_path / "zhao"
    result = runner.invoke(app, ["run", str(cases_dir / "zhao_wedge.yaml"), "--dx", "0.05", "--end-time", "0.004",
                                 "--out", str(out), "--quiet", "--set", "output.field_interval_s=null"])
    assert result.exit_code == 0, result.output
    written = (out / "theory.csv").read_text()
    (out / "theory.csv").unlink()
    result = runner.invoke(app, ["theory", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "theory.csv").read_text() == written
    summary = json.loads((out / "summary.json").read_text())
    theory_errors = [e for e in summary["errors"] if e.get("source") == "theory"]
    assert theory_errors
    for e in theory_errors:
        assert f"{e['column']} vs" in result.output
    result = runner.invoke(app, ["theory", str(out), "--modes", "4"])
    assert result.exit_code == 2 and "run directories alone" in result.output


def test_compare_and_the_summary_read_one_peak_largest_magnitude_sign_kept_on_a_falling_signal(tmp_path):
    """A negative-going history (a falling body's velocity): `compare` and the summary's reference
    errors (analysis/reference.py) both take the sample of largest magnitude, with its sign."""
    from wcsph_spim.analysis.reference import Curve, compare, peak

    t = np.linspace(0.0, 1.0, 101)
    v = -6.15 + 2.0 * t - 3.0 * np.sin(np.pi * t)          # from -6.15 down to about -7.4, then back
    value, when = peak(t, v)
    assert value == pytest.approx(v.min()) and when == pytest.approx(t[np.argmin(v)])
    errors = compare(t, v, Curve(t, v, "itself", "-"))
    assert errors["peak_simulated"] == pytest.approx(v.min()) and errors["peak_relative_error"] == 0.0
    for name in ("a", "b"):                               # two run folders holding the same history
        (tmp_path / name).mkdir()
        np.savetxt(tmp_path / name / "probes.csv", np.column_stack([t, v]), delimiter=",", header="time_s,body_velocity_y_m_per_s",
                   comments="")
        (tmp_path / name / "summary.json").write_text(json.dumps({"errors": []}))
    _, rows = compare_runs(tmp_path / "a", tmp_path / "b")
    assert rows[0].peak_a == pytest.approx(value) and rows[0].peak_time_a_s == pytest.approx(when)
