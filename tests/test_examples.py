"""The examples run (at a coarse spacing) and make their pictures: what a notebook user copies works."""

import importlib.util
from pathlib import Path

from tests.conftest import ROOT


def _example(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_wedge_drop_example_runs_and_plots_the_force(tmp_path):
    picture = _example("wedge_drop").main(tmp_path / "drop", dx_m=0.02, end_time_s=0.01)
    assert picture.is_file() and picture.stat().st_size > 10_000


def test_the_spacing_sweep_example_runs_each_spacing_and_plots_the_error(tmp_path):
    picture = _example("dx_sweep").main(tmp_path / "sweep", spacings_m=(0.05, 0.04))
    assert picture.is_file() and {p.name for p in (tmp_path / "sweep").iterdir()} >= {"dx_0.05", "dx_0.04"}
