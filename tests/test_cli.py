"""The command line as a user meets it: exit codes, messages, and what is (not) written."""

import csv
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
    import yaml
    raw = yaml.safe_load((cases_dir / case_file).read_text())
    refined = raw.get("discretisation", {}).get("refinement", [])
    boxes = [a for i in range(len(refined)) for a in ("--set", f"discretisation.refinement.{i}.dx_m=0.025")]
    # a few steps: 2 ms, or a quarter of a short slam (at dx 0.05 a 30 m/s body crosses a spacing in 1.7 ms)
    end_s = min(2e-3, 0.25 * raw["time"]["end_time_s"])
    result = runner.invoke(app, ["run", str(cases_dir / case_file), "--dx", "0.05", "--end-time", str(end_s),
                                 "--out", str(out), "--quiet", *boxes])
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


def _tree(folder):
    return {p.relative_to(folder): p.stat().st_mtime_ns for p in folder.rglob("*")} if folder.exists() else {}


def test_a_second_run_into_the_same_folder_is_refused_naming_overwrite_and_resume(cases_dir, tmp_path):
    out = tmp_path / "run"
    args = ["run", str(cases_dir / "dam_break.yaml"), "--dx", "0.1", "--end-time", "0.02", "--out", str(out), "--quiet"]
    assert runner.invoke(app, args).exit_code == 0
    before = _tree(out)
    again = runner.invoke(app, args)
    text = " ".join(again.output.split())
    assert again.exit_code == 2 and "--overwrite" in text and "--resume" in text
    assert _tree(out) == before                                   # nothing touched
    replaced = runner.invoke(app, args + ["--overwrite"])
    assert replaced.exit_code == 0 and "replacing the earlier run" in " ".join(replaced.output.split())


def test_an_oversized_case_is_refused_with_its_size_before_anything_is_allocated(cases_dir, tmp_path):
    out = tmp_path / "huge"
    result = runner.invoke(app, ["run", str(cases_dir / "scolan_wedge.yaml"), "--dx", "0.0002", "--out", str(out)])
    text = " ".join(result.output.split())
    assert result.exit_code == 2, result.output
    assert "330,000,000 fluid" in text and "GiB" in text and "--allow-large" in text and "dx_m" in text
    assert not out.exists()
    shown = runner.invoke(app, ["validate", str(cases_dir / "scolan_wedge.yaml"), "--dx", "0.02"])
    assert shown.exit_code == 0 and "size: about 33,000 fluid" in " ".join(shown.output.split())


def test_the_particle_estimate_matches_the_scene_that_is_built(cases_dir):
    from wcsph_spim.case.loader import load_case
    from wcsph_spim.size import estimate_size
    from wcsph_spim.scene import build_scene

    for name, dx in (("dam_break", 0.05), ("zhao_wedge", 0.02), ("scolan_wedge", 0.04), ("stenius_panel", 0.02)):
        loaded = load_case(cases_dir / f"{name}.yaml", [f"discretisation.dx_m={dx}"])
        size, scene = estimate_size(loaded.case), build_scene(loaded.case, loaded.directory)
        assert scene.initial.n_fluid <= size.fluid <= 1.02 * scene.initial.n_fluid, name   # bodies displace water
        assert abs(size.dummy - scene.initial.n_dummy) <= 0.1 * scene.initial.n_dummy, name


def test_plot_into_an_existing_folder_writes_inside_it(cases_dir, tmp_path):
    out = tmp_path / "run"
    assert runner.invoke(app, ["run", str(cases_dir / "dam_break.yaml"), "--dx", "0.1", "--end-time", "0.02",
                               "--out", str(out), "--quiet"]).exit_code == 0
    folder = tmp_path / "figures"
    folder.mkdir()
    result = runner.invoke(app, ["plot", str(out), "--out", str(folder)])
    assert result.exit_code == 0, result.output
    assert (folder / "probes.png").is_file() and not (tmp_path / "figures.png").exists()


def test_a_run_that_ends_before_a_reference_says_so_instead_of_nan(cases_dir, tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(cases_dir / "dam_break.yaml"), "--dx", "0.1", "--end-time", "0.02",
                                 "--out", str(out), "--quiet"])
    text = " ".join(result.output.split())
    assert result.exit_code == 0 and "nan" not in text and "before the reference's window" in text
    error = json.loads((out / "summary.json").read_text())["errors"][0]
    assert error["relative_l2"] is None and "before the reference's window" in error["note"]


def test_time_axis_says_first_contact_only_for_a_water_entry(cases_dir, tmp_path):
    from wcsph_spim.analysis.plots import time_axis_label

    for name, label in (("dam_break", "time [ms]"), ("zhao_wedge", "time from first contact [ms]"),
                        ("clamped_plate_vibration", "time [ms]")):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "case.yaml").write_text((cases_dir / f"{name}.yaml").read_text())
        assert time_axis_label(folder) == label


def test_a_shipped_case_runs_by_name_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["validate", "hydrostatic_tank", "--dx", "0.1"])
    assert result.exit_code == 0 and "name: hydrostatic_tank" in result.output
    missing = runner.invoke(app, ["validate", "no_such_case"])
    assert missing.exit_code == 2 and "scolan_wedge" in missing.output
    # a field error in a case found by name is about the field, not about which cases there are
    wrong = runner.invoke(app, ["validate", "hydrostatic_tank", "--set", "fluid.sound_speed=3"])
    assert wrong.exit_code == 2 and "sound_speed_m_per_s" in wrong.output and "scolan_wedge" not in wrong.output


def test_convergence_takes_an_end_time(cases_dir, tmp_path):
    result = runner.invoke(app, ["convergence", str(cases_dir / "hydrostatic_tank.yaml"), "--dx", "0.1",
                                 "--end-time", "0.01", "--out", str(tmp_path / "sweep")])
    assert result.exit_code == 0, result.output
    summary = json.loads(next((tmp_path / "sweep").glob("dx*/summary.json")).read_text())
    assert summary["simulated_time_s"] == pytest.approx(0.01)


def test_a_wheel_carries_the_cases_and_the_reference_data_they_name(tmp_path):
    import zipfile

    from tests.conftest import ROOT
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path), str(ROOT)], check=True, capture_output=True)
    names = zipfile.ZipFile(next(tmp_path.glob("*.whl"))).namelist()
    cases = {n for n in names if n.startswith("wcsph_spim/cases/") and n.endswith(".yaml")}
    assert len(cases) == len(list((ROOT / "cases").glob("*.yaml")))
    for case in (ROOT / "cases").glob("*.yaml"):
        for ref in yaml.safe_load(case.read_text()).get("references") or []:
            assert "wcsph_spim/reference/" + ref["file"].split("/")[-1] in names, (case.name, ref["file"])


def test_convergence_sweeps_the_refinement_boxes_fine_spacing(cases_dir, tmp_path):
    box = "discretisation.refinement=[{dx_m: 0.025, x_min_m: 0.3, x_max_m: 0.7, y_min_m: 0.3, y_max_m: 0.7}]"
    result = runner.invoke(app, ["convergence", str(cases_dir / "hydrostatic_tank.yaml"), "--set", "discretisation.dx_m=0.05",
                                 "--set", box, "--fine-dx", "0.025", "--fine-dx", "0.0125", "--end-time", "0.005",
                                 "--set", "output.field_interval_s=null", "--out", str(tmp_path / "sweep")])
    assert result.exit_code == 0, result.output
    with open(tmp_path / "sweep" / "convergence.csv") as fh:
        table = list(csv.DictReader(fh))
    assert [float(r["fine_dx_m"]) for r in table] == [0.025, 0.0125]
    levels = table[1]["fluid_particles_by_spacing_m"]
    assert levels == "1024@0.0125 1344@0.025"          # the 0.025 band fills the rest of this small tank
    summary = json.loads((tmp_path / "sweep" / "fine0.0125_cfl0.25" / "summary.json").read_text())
    assert summary["dx_m"] == pytest.approx(0.05) and summary["dx_min_m"] == pytest.approx(0.0125)
    uniform = runner.invoke(app, ["convergence", str(cases_dir / "hydrostatic_tank.yaml"), "--fine-dx", "0.01",
                                  "--out", str(tmp_path / "no_box")])
    assert uniform.exit_code == 2 and "has no refinement box" in uniform.output
    both = runner.invoke(app, ["convergence", str(cases_dir / "hydrostatic_tank.yaml"), "--dx", "0.1", "--fine-dx", "0.05"])
    assert both.exit_code == 2 and "one of the two" in both.output
