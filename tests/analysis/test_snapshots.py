"""Field snapshots and the GIF: off-screen pyvista pictures of a tiny elastic-wedge run."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from wcsph_spim.analysis.snapshots import parse_times
from wcsph_spim.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def wedge_run(tmp_path_factory):
    from tests.conftest import CASES

    out = tmp_path_factory.mktemp("snap") / "run"
    result = runner.invoke(app, ["run", str(CASES / "scolan_wedge.yaml"), "--dx", "0.04", "--end-time", "5e-4",
                                 "--set", "output.field_interval_s=2.5e-4", "--out", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    return out


def test_parse_times_needs_units():
    assert parse_times("1.0ms, 2e-3s,500us") == pytest.approx([1e-3, 2e-3, 5e-4])
    with pytest.raises(ValueError, match="unit"):
        parse_times("1.0")


def test_snapshots_and_gif_are_pictures_of_the_requested_size(wedge_run):
    result = runner.invoke(app, ["plot", str(wedge_run), "--at", "0.25ms,0.3ms", "--animate", "--size", "640x400"])
    assert result.exit_code == 0, result.output
    assert "nearest frame, t = 0.25 ms" in " ".join(result.output.split())           # 0.3 ms is not a frame: says which it drew
    for name in ("snapshot_0.25ms.png", "snapshot_0.3ms.png"):
        image = Image.open(wedge_run / name)
        assert image.size == (640, 400)
        assert len(np.unique(np.asarray(image.convert("L")))) > 20          # particles, mesh and colour bars, not blank
    gif = Image.open(wedge_run / "fields.gif")
    assert gif.size == (640, 400) and gif.n_frames == 3               # frames at 0, 0.25 and 0.5 ms


@pytest.mark.parametrize("option", [["--at", "1.0"], ["--region", "1,0,0,1"], ["--size", "10x10"]])
def test_bad_snapshot_options_exit_2_naming_the_option(wedge_run, option):
    result = runner.invoke(app, ["plot", str(wedge_run), *option])
    assert result.exit_code == 2 and option[0] in result.output
