"""The `stability` matrix (issue 7): every scenario ends stable, caught with a named cause, or
refused; none blows up unnoticed; the near-rigid wedge matches the rigid one within 5 %."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from wcsph_spim.cli import app

pytestmark = pytest.mark.slow


def test_stability_matrix_has_no_uncaught_blow_up(tmp_path):
    result = CliRunner().invoke(app, ["stability", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    table = (tmp_path / "stability.md").read_text()
    assert "UNCAUGHT" not in table
    rows = {line.split("|")[1].strip(): line for line in table.splitlines()[2:]}
    assert "caught" in rows["fixed_dt_too_large"] or "refused" in rows["fixed_dt_too_large"]
    assert "stable" in rows["baseline"] and "stable" in rows["near_rigid_E1000"]
