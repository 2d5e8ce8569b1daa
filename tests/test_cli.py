"""The command line as a user meets it: exit codes, messages, and what is (not) written."""

import json
import subprocess
import sys

import pytest
import yaml
from typer.testing import CliRunner

from wcsph_spim.cli import app

runner = CliRunner()


def test_validate_prints_the_resolved_case(cases_dir):
    result = runner.invoke(app, ["validate", str(cases_dir / "dam_break.yaml"), "--dx", "0.05"])
    assert result.exit_code == 0, result.output
    resolved = yaml.safe_load(result.stdout)
    assert resolved["discretisation"]["dx_m"] == 0.05
    assert resolved["time"]["cfl"] == 0.25          # a default, filled in


def test_bad_case_exits_2_naming_the_field_and_writes_nothing(tmp_path, cases_dir):
    data = yaml.safe_load((cases_dir / "dam_break.yaml").read_text())
    data["fluid"]["density_kg_per_m3"] = -5
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    # a subprocess: what a user sees, traceback or not
    proc = subprocess.run([sys.executable, "-m", "wcsph_spim.cli", "run", str(bad), "--out", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "fluid.density_kg_per_m3 = -5" in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists()


def test_unknown_override_exits_2(cases_dir, tmp_path):
    result = runner.invoke(app, ["run", str(cases_dir / "dam_break.yaml"), "--set", "fluid.visc=1",
                                 "--out", str(tmp_path / "r")])
    assert result.exit_code == 2
    assert "fluid.visc" in result.output
    assert not (tmp_path / "r").exists()


def test_cases_lists_every_shipped_case(cases_dir):
    result = runner.invoke(app, ["cases"])
    assert result.exit_code == 0
    for f in cases_dir.glob("*.yaml"):
        assert f.stem in result.stdout
    assert "INVALID" not in result.stdout


@pytest.mark.parametrize("case_file", sorted(p.name for p in __import__("tests.conftest").conftest.CASES.glob("*.yaml")))
def test_every_shipped_case_runs_a_few_steps(case_file, cases_dir, tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(cases_dir / case_file), "--dx", "0.05", "--end-time", "2e-3",
                                 "--out", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["steps"] > 0
    assert (out / "case.yaml").exists() and (out / "probes.csv").exists()


def test_plot_writes_a_png_of_probe_histories_with_references(cases_dir, tmp_path):
    out = tmp_path / "run"
    assert runner.invoke(app, ["run", str(cases_dir / "dam_break.yaml"), "--dx", "0.1", "--end-time", "0.05",
                               "--out", str(out), "--quiet"]).exit_code == 0
    result = runner.invoke(app, ["plot", str(out), "--out", str(tmp_path / "p.png")])
    assert result.exit_code == 0, result.output
    import matplotlib.image
    image = matplotlib.image.imread(tmp_path / "p.png")
    assert image.shape[1] == 1400 and image.shape[0] > 200 and image.std() > 0.01   # not blank
    bad = runner.invoke(app, ["plot", str(out), "--column", "nope_m"])
    assert bad.exit_code == 2 and "nope_m" in bad.output


def test_unknown_node_set_exits_2_listing_the_mesh_sets_and_writes_nothing(cases_dir, tmp_path):
    result = runner.invoke(app, ["run", str(cases_dir / "clamped_plate_vibration.yaml"), "--out", str(tmp_path / "r"),
                                 "--set", "solids.0.supports.0.nodes=left_edge"])
    assert result.exit_code == 2
    assert "no node set 'left_edge'" in result.output and "left_end" in result.output
    assert not (tmp_path / "r").exists()


def test_error_messages_keep_their_bracketed_units(cases_dir):
    result = runner.invoke(app, ["validate", str(cases_dir / "dam_break.yaml"), "--set", "fluid.density_kg_per_m3=-5"])
    assert result.exit_code == 2
    assert "[kg/m^3]" in result.output           # not eaten as console markup


def test_a_run_that_blows_up_stops_with_exit_3_its_cause_and_a_last_frame(cases_dir, tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(cases_dir / "hydrostatic_tank.yaml"), "--dx", "0.1", "--end-time", "0.5",
                                 "--set", "time.fixed_dt_s=0.01", "--out", str(out), "--quiet"])
    assert result.exit_code == 3
    assert "exceeds the acoustic limit" in result.output          # warned before the run
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["cause"] == "density_deviation"
    assert "step" in summary["message"] and "t = " in summary["message"]
    import h5py
    with h5py.File(out / "fields.h5") as f:
        frames = sorted(k for k in f if k.startswith("frame"))
        assert f[frames[-1]].attrs["time_s"] == pytest.approx(summary["simulated_time_s"])
