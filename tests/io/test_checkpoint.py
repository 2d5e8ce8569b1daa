"""Checkpoints and restart: a resumed run repeats the run never stopped; a signal checkpoints and
stops; a killed run leaves readable outputs."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np
import pytest
from typer.testing import CliRunner

from tests.conftest import CASES
from wcsph_spim.case.loader import load_case
from wcsph_spim.cli import app
from wcsph_spim.io.checkpoint import read_checkpoint
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case

runner = CliRunner()
DAM = CASES / "dam_break.yaml"
WEDGE = CASES / "scolan_wedge.yaml"


def final_state(run_dir: Path) -> dict:
    return read_checkpoint(run_dir)["state"]


def assert_same_state(a: dict, b: dict, rtol: float) -> None:
    """Every saved array and number equal (rtol 0: bitwise), wall time aside."""
    assert a.keys() == b.keys()
    for obj in a:
        assert a[obj].keys() == b[obj].keys(), obj
        for name, x in a[obj].items():
            if obj == "stats" and name == "wall_time_s":
                continue
            y = b[obj][name]
            if np.asarray(x).dtype.kind == "f":
                np.testing.assert_allclose(y, x, rtol=rtol, atol=0, err_msg=f"{obj}.{name}")
            else:
                assert np.array_equal(x, y), f"{obj}.{name}"


def split_run(case: Path, overrides: list[str], t_mid: float, t_end: float, root: Path):
    """One run to t_end, and one to t_mid resumed to t_end (checkpoint every 7 steps)."""
    sets = overrides + ["output.checkpoint_interval_steps=7"]
    whole = run_case(load_case(case, sets + [f"time.end_time_s={t_end}"]), root / "whole")
    first = run_case(load_case(case, sets + [f"time.end_time_s={t_mid}"]), root / "split")
    resumed = run_case(load_case(case, sets + [f"time.end_time_s={t_end}"]), root / "split", resume=True)
    return whole, first, resumed


@pytest.mark.parametrize("case,overrides,t_mid,t_end", [
    (DAM, ["discretisation.dx_m=0.1"], 0.1, 0.2),
    (WEDGE, ["discretisation.dx_m=0.04", "output.field_interval_s=1e-4"], 2e-4, 4e-4),   # fluid + elastic solid
    (CASES / "heeled_wedge_drop.yaml", ["discretisation.dx_m=0.02", "output.field_interval_s=null"],  # 3 DOF
     0.004, 0.008),
    (CASES / "elastic_wedge_drop.yaml", ["discretisation.dx_m=0.04", "solids.0.mesh.node_spacing_m=0.02",  # free carrier
                                         "output.field_interval_s=1e-4"], 2e-4, 4e-4),
    (DAM, ["discretisation.dx_m=0.1", "discretisation.split_merge={interval_steps: 5}",    # the count changes
           "discretisation.refinement=[{dx_m: 0.05, x_min_m: 0.6, x_max_m: 1.6, y_min_m: 0.6, y_max_m: 1.6}]",
           "output.field_interval_s=0.1"], 0.3, 0.6),
    (DAM, ["discretisation.dx_m=0.1", "discretisation.split_merge={interval_steps: 5}",    # ... with steps by level
           "discretisation.refinement=[{dx_m: 0.025, x_min_m: 0.6, x_max_m: 1.6, y_min_m: 0.6, y_max_m: 1.6}]",
           "discretisation.time_steps_by_level=true", "output.field_interval_s=0.1"], 0.15, 0.3),
    (CASES / "heeled_wedge_drop.yaml", ["discretisation.dx_m=0.04", "output.field_interval_s=null",  # 3 DOF, by level
                                        "discretisation.refinement=[{dx_m: 0.01, x_min_m: -0.4, x_max_m: 0.4, "
                                        "y_min_m: -0.3, y_max_m: 0.1}]", "discretisation.time_steps_by_level=true"],
     0.004, 0.008),
])
def test_resumed_run_equals_the_run_never_stopped_bitwise_on_one_thread(case, overrides, t_mid, t_end, tmp_path):
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        whole, first, resumed = split_run(case, overrides, t_mid, t_end, tmp_path)
    finally:
        numba.set_num_threads(threads)
    assert first.summary["status"] == resumed.summary["status"] == "completed"
    assert resumed.summary["resumed_from_s"] == pytest.approx(t_mid)
    assert (tmp_path / "whole" / "probes.csv").read_text() == (tmp_path / "split" / "probes.csv").read_text()
    for surface in (tmp_path / "whole").glob("surface_*.csv"):        # case 3's design envelope too
        assert surface.read_text() == (tmp_path / "split" / surface.name).read_text(), surface.name
    assert_same_state(final_state(tmp_path / "whole"), final_state(tmp_path / "split"), rtol=0.0)
    assert resumed.summary["steps"] == whole.summary["steps"]


def test_resumed_run_on_all_threads_agrees_to_1e_10(tmp_path):
    split_run(DAM, ["discretisation.dx_m=0.1"], 0.1, 0.2, tmp_path)
    a, b = read_probe_csv(tmp_path / "whole" / "probes.csv"), read_probe_csv(tmp_path / "split" / "probes.csv")
    for column in a:
        np.testing.assert_allclose(b[column], a[column], rtol=1e-10, atol=1e-12)
    assert_same_state(final_state(tmp_path / "whole"), final_state(tmp_path / "split"), rtol=1e-10)


def test_resume_refuses_a_changed_case_or_a_folder_without_checkpoint(tmp_path):
    run_dir = tmp_path / "r"
    ok = runner.invoke(app, ["run", str(DAM), "--dx", "0.1", "--end-time", "0.05", "--out", str(run_dir), "--quiet"])
    assert ok.exit_code == 0, ok.output
    changed = runner.invoke(app, ["run", "--resume", str(run_dir), "--set", "fluid.artificial_viscosity_alpha=0.2"])
    assert changed.exit_code == 2 and "only --end-time" in changed.output
    early = runner.invoke(app, ["run", "--resume", str(run_dir), "--end-time", "0.01"])
    assert early.exit_code == 2 and "later --end-time" in " ".join(early.output.split())
    empty = runner.invoke(app, ["run", "--resume", str(tmp_path)])
    assert empty.exit_code == 2 and "nothing to resume" in " ".join(empty.output.split())


def _start(run_dir: Path, end_time: str, env_threads: str = "1") -> subprocess.Popen:
    env = {**os.environ, "NUMBA_NUM_THREADS": env_threads}
    return subprocess.Popen([sys.executable, "-m", "wcsph_spim", "run", str(DAM), "--dx", "0.04",
                             "--end-time", end_time, "--set", "output.field_interval_s=0.02", "--quiet",
                             "--out", str(run_dir)], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def _wait_for_rows(path: Path, rows: int, proc: subprocess.Popen, timeout_s: float = 120.0) -> None:
    t0 = time.time()
    while time.time() - t0 < timeout_s:
        if path.is_file() and len(path.read_text().splitlines()) > rows:
            return
        assert proc.poll() is None, proc.stdout.read().decode()
        time.sleep(0.1)
    raise AssertionError(f"{path}: fewer than {rows} rows after {timeout_s} s")


def test_sigint_checkpoints_and_stops_and_resume_finishes_the_run(tmp_path):
    run_dir = tmp_path / "run"
    proc = _start(run_dir, "0.5")
    _wait_for_rows(run_dir / "probes.csv", 20, proc)
    proc.send_signal(signal.SIGINT)
    out = proc.communicate(timeout=120)[0].decode()
    assert proc.returncode == 130, out
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "interrupted" and "--resume" in summary["message"]
    t_stop = read_checkpoint(run_dir)["meta"]["t_s"]
    assert 0.0 < t_stop < 0.5
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    resumed = subprocess.run([sys.executable, "-m", "wcsph_spim", "run", "--resume", str(run_dir), "--quiet"],
                             env=env, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    whole = tmp_path / "whole"
    assert _start(whole, "0.5").wait(timeout=300) == 0
    assert (whole / "probes.csv").read_text() == (run_dir / "probes.csv").read_text()   # one thread: bitwise
    import meshio
    with meshio.xdmf.TimeSeriesReader(str(run_dir / "fields.xdmf")) as reader:
        _, _ = reader.read_points_cells()
        assert reader.num_steps == 26                                           # 0, 0.02, ..., 0.5 s, no duplicates


def test_killed_run_leaves_readable_outputs(tmp_path):
    run_dir = tmp_path / "run"
    proc = _start(run_dir, "0.6", env_threads="2")
    _wait_for_rows(run_dir / "probes.csv", 30, proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    history = read_probe_csv(run_dir / "probes.csv")
    assert history["time_s"].size >= 30 and np.all(np.diff(history["time_s"]) > 0)
    import h5py
    import meshio
    with meshio.xdmf.TimeSeriesReader(str(run_dir / "fields.xdmf")) as reader:
        points, _ = reader.read_points_cells()
        for k in range(reader.num_steps):
            t, data, _ = reader.read_data(k)
            assert np.isfinite(data["pressure_Pa"]).all()
    with h5py.File(run_dir / "fields.h5", "r") as h5:
        assert sum(1 for k in h5 if k.startswith("frame_")) >= reader.num_steps


def test_a_run_folder_holds_no_pickle_and_its_checkpoint_is_versioned_hdf5(tmp_path):
    import h5py

    run_case(load_case(DAM, ["discretisation.dx_m=0.1", "time.end_time_s=0.02"]), tmp_path / "r")
    assert not list((tmp_path / "r").glob("*.pkl"))
    with h5py.File(tmp_path / "r" / "checkpoint.h5", "r") as h5:
        assert h5.attrs["format"] == "wcsph-spim checkpoint" and h5.attrs["version"] == 6
        assert set(h5["particles"]) == {"x", "y", "vx", "vy", "rho", "p", "mass", "h", "ident", "group", "dummy_ax", "dummy_ay"}
        assert "_neighbour_pack" not in h5["fluid"]          # scratch is not state


def _damaged(run_dir: Path, how: str) -> None:
    import h5py

    path = run_dir / "checkpoint.h5"
    if how == "truncated":
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif how == "garbage":
        path.write_bytes(b"\x80\x04\x95 this is a pickle, not HDF5" * 10)
    elif how == "foreign":
        with h5py.File(path, "w") as h5:
            h5.attrs["format"] = "some other program"
    elif how == "newer":
        with h5py.File(path, "a") as h5:
            h5.attrs["version"] = 99
    elif how == "misfit":
        with h5py.File(path, "a") as h5:
            del h5["particles/x"]
            h5["particles"].create_dataset("x", data=np.zeros(3))


@pytest.mark.parametrize("how,says", [("truncated", "not a readable checkpoint"), ("garbage", "not a readable checkpoint"),
                                      ("foreign", "not a wcsph-spim checkpoint"), ("newer", "version 99"),
                                      ("misfit", "particles.x")])
def test_a_damaged_or_foreign_checkpoint_is_refused_with_exit_2_naming_the_file(how, says, tmp_path):
    run_dir = tmp_path / "r"
    ok = runner.invoke(app, ["run", str(DAM), "--dx", "0.1", "--end-time", "0.02", "--out", str(run_dir), "--quiet"])
    assert ok.exit_code == 0, ok.output
    before = {p.name: p.read_bytes() for p in run_dir.iterdir() if p.name != "checkpoint.h5"}
    _damaged(run_dir, how)
    result = runner.invoke(app, ["run", "--resume", str(run_dir), "--end-time", "0.04"])
    text = " ".join(result.output.split())
    assert result.exit_code == 2, result.output
    assert "checkpoint.h5" in text and says in text and "Traceback" not in text
    after = {p.name: p.read_bytes() for p in run_dir.iterdir() if p.name != "checkpoint.h5"}
    assert after == before                                   # nothing rewritten


def test_checkpoint_holds_each_state_objects_own_fields_in_the_version_6_layout(tmp_path):
    """The groups and fields of a checkpoint are what each object's CHECKPOINT_FIELDS name
    (core.Checkpointed), in the layout of checkpoint version 6 (version 3's, with the bodies' loads
    and the carriers; 5 changed a free fall's motion, 6 the carrier's: a free one's rigid mass is its
    own part, `elastic0_carrier_motion`): an elastic wedge with probes and fields, so every kind of
    part is there."""
    run_case(load_case(WEDGE, ["discretisation.dx_m=0.05", "time.end_time_s=0.0002",
                                "output.field_interval_s=0.0001"]), tmp_path)
    state = final_state(tmp_path)
    layout = {name: sorted(fields) for name, fields in state.items()}
    expected = {
        "loop": ["n_samples", "next_sample", "step"],
        "systems": ["body_load", "group_impulse", "loads_current", "rates_current"],
        "stats": sorted(["steps", "dt_min_s", "dt_max_s", "max_density_deviation", "max_density_deviation_all",
                         "max_penetrations", "min_jacobian", "max_solid_substeps", "wall_time_s", "t_s"]),
        "fluid": ["_kernel_sum_ready", "evaluations"],
        "particles": sorted(["x", "y", "vx", "vy", "rho", "p", "mass", "h", "ident", "group", "dummy_ax", "dummy_ay"]),
        "rates": sorted(["ax", "ay", "drho", "kernel_sum", "free_surface", "group_accel"]),
        "elastic0": ["fluid_load", "impulse_from_fluid", "impulse_received"],
        "elastic0_solid": sorted(["u", "v", "f_int", "t", "_started", "substeps_last", "external_work",
                                  "support_work", "strain_energy"]),
        "elastic0_carrier": ["acceleration", "applied_impulse"],
    }
    for name, fields in expected.items():
        assert layout.pop(name) == fields, name
    for name, fields in layout.items():          # the observers: probe CSVs, field recorders, writers
        assert fields in (["rows"], ["_next"], ["n", "times"], ["times"]), (name, fields)
    assert any(f == ["rows"] for f in layout.values()) and any(f == ["n", "times"] for f in layout.values())
