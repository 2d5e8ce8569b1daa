"""The `stability` matrix (issue 7): every scenario ends stable, caught with a named cause, or
refused; none blows up unnoticed; the near-rigid wedge matches the rigid one within 5 %."""

from __future__ import annotations

import csv

import pytest
from typer.testing import CliRunner

from wcsph_spim.cli import app

pytestmark = pytest.mark.slow


@pytest.mark.bar(case="stability matrix (case 3 variants)", quantity="11 stiff and extreme scenarios",
                 reference="stable, or caught by a named guard", bar="every one", command="wcsph-spim stability")
def test_stability_matrix_has_no_uncaught_blow_up(tmp_path, record_property):
    result = CliRunner().invoke(app, ["stability", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    table = (tmp_path / "stability.md").read_text()
    outcomes = [line.split("|")[3].strip().split(":")[0].split(" (")[0] for line in table.splitlines()[2:] if line.startswith("|")]
    record_property("ours", ", ".join(f"{outcomes.count(o)} {o}" for o in sorted(set(outcomes))))
    assert "UNCAUGHT" not in table
    rows = {line.split("|")[1].strip(): line for line in table.splitlines()[2:]}
    assert "caught" in rows["fixed_dt_too_large"] or "refused" in rows["fixed_dt_too_large"]
    assert "stable" in rows["baseline"] and "stable" in rows["near_rigid_E1000"]
    # the promise of the docstring, stated here and not only through the command's exit code
    with open(tmp_path / "stability.csv", newline="") as fh:
        near_rigid = next(r for r in csv.DictReader(fh) if r["scenario"] == "near_rigid_E1000")
    assert abs(float(near_rigid["rigid_difference"])) < 0.05, near_rigid
