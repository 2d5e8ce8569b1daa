"""The Python API (wcsph_spim.load_case / run / open_run): what the command line does, as objects."""

import pytest

import wcsph_spim as w
from wcsph_spim.errors import CaseError


def test_a_run_through_the_api_reads_back_as_tables_and_frames(tmp_path):
    case = w.load_case("hydrostatic_tank", set=["discretisation.dx_m=0.05", "time.end_time_s=0.2"])
    run = w.run(case, out=tmp_path / "tank")
    assert run.completed and run.summary["case"] == "hydrostatic_tank"
    probes = run.probes
    assert probes.index.name == "time_s" and probes.index[-1] == pytest.approx(0.2)
    assert "bottom_pressure_Pa" in probes and probes["bottom_pressure_Pa"].iloc[-1] > 0.0
    frame = run.field(-1)
    assert len(frame.points) == run.summary["particles"]["total"] and "pressure_Pa" in frame.point_data
    assert run.field_times[0] == 0.0 and run.theory is None          # no theory for a still tank
    again = w.open_run(tmp_path / "tank")
    assert again.probes.equals(probes) and again.case.case.discretisation.dx_m == 0.05
    with pytest.raises(CaseError, match="holds an earlier run"):
        w.run(case, out=tmp_path / "tank")                         # refused, as on the command line


def test_the_api_refuses_what_the_command_line_refuses_naming_it(tmp_path):
    with pytest.raises(CaseError, match="did you mean 'sound_speed_m_per_s'"):
        w.load_case("hydrostatic_tank", set=["fluid.sound_speed=3"])
    with pytest.raises(CaseError, match="no such case file"):
        w.load_case(tmp_path / "missing.yaml")
    with pytest.raises(CaseError, match="not the folder of a finished run"):
        w.open_run(tmp_path)
