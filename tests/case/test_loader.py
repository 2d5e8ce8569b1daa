"""Case files: validation, overrides and the messages a user sees."""

import pytest
import yaml

from wcsph_spim.case.loader import apply_override, load_case
from wcsph_spim.errors import CaseError


def write_case(tmp_path, cases_dir, edit):
    data = yaml.safe_load((cases_dir / "hydrostatic_tank.yaml").read_text())
    edit(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_every_shipped_case_validates(cases_dir):
    files = sorted(cases_dir.glob("*.yaml"))
    assert files
    for f in files:
        loaded = load_case(f)
        assert loaded.case.name == f.stem


def test_unknown_key_is_rejected_with_its_path(tmp_path, cases_dir):
    path = write_case(tmp_path, cases_dir, lambda d: d["fluid"].update(viscosity_typo=0.1))
    with pytest.raises(CaseError) as exc:
        load_case(path)
    msg = str(exc.value)
    assert str(path) in msg and "fluid.viscosity_typo" in msg and "no such field" in msg


def test_a_misspelt_key_is_refused_naming_the_field_that_was_meant(cases_dir):
    with pytest.raises(CaseError, match=r"fluid\.sound_speed = 3 \(from --set\): no such field; did you mean "
                                        r"'sound_speed_m_per_s'\?$"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["fluid.sound_speed=3"])
    # a union's member is found by its kind: a free fall's fields, not a prescribed motion's
    with pytest.raises(CaseError, match=r"no such field; did you mean 'mass_kg_per_m'\?"):
        load_case(cases_dir / "floating_box.yaml", ["bodies.0.motion.mass_kg=40"])
    with pytest.raises(CaseError, match=r"probes\.0\.x = 1 \(from --set\): no such field; did you mean 'x_m'\?"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["probes.0.x=1"])


def test_negative_density_names_the_field_value_and_range(tmp_path, cases_dir):
    path = write_case(tmp_path, cases_dir, lambda d: d["fluid"].update(density_kg_per_m3=-1000))
    with pytest.raises(CaseError) as exc:
        load_case(path)
    msg = str(exc.value)
    assert "fluid.density_kg_per_m3 = -1000" in msg
    assert ">= 500" in msg and "<= 2000" in msg and "kg/m^3" in msg


def test_wrong_type_is_rejected(tmp_path, cases_dir):
    path = write_case(tmp_path, cases_dir, lambda d: d["discretisation"].update(dx_m="fine"))
    with pytest.raises(CaseError, match=r"discretisation\.dx_m = 'fine'.*valid number"):
        load_case(path)


def test_wall_thinner_than_kernel_support_is_an_error(tmp_path, cases_dir):
    path = write_case(tmp_path, cases_dir, lambda d: d["discretisation"].update(wall_layers=2))
    with pytest.raises(CaseError, match="thinner than the kernel support"):
        load_case(path)


def test_low_sound_speed_warns(cases_dir):
    loaded = load_case(cases_dir / "hydrostatic_tank.yaml", ["fluid.sound_speed_m_per_s=20"])
    assert any("10 x the expected largest speed" in w for w in loaded.warnings)


def test_a_water_block_that_is_not_whole_cells_warns_where_its_surface_is(cases_dir):
    # the water fills the whole cells only: at dx 0.0095 the 0.5 m deep water of case 2 fills 52
    # cells, its surface 6 mm below the block's top, and stops 5.5 mm short of the right wall
    coarse = load_case(cases_dir / "stenius_panel.yaml", ["discretisation.dx_m=0.0095"])
    assert any("fluid.blocks.0: its height 0.5 m is 52.6316 x dx = 0.0095 m; the water fills 52 whole cells, "
               "0.494 m (-6 mm: its surface at y = -0.006 m, from which start_gap_m is measured)" in w
               for w in coarse.warnings)
    assert any("fluid.blocks.0: its width 2.4 m is 252.632 x dx = 0.0095 m; the water fills 252 whole cells, "
               "2.394 m (-6 mm: it ends at x = 2.394 m)" in w for w in coarse.warnings)
    assert not any("fluid.blocks" in w for w in load_case(cases_dir / "dam_break.yaml").warnings)


def test_solid_nodes_coarser_than_the_fluid_lattice_warn(cases_dir):
    # case 3 fixes its nodes at 5 mm: a finer fluid would see a wall coarser than itself
    fine = load_case(cases_dir / "scolan_wedge.yaml", ["discretisation.dx_m=0.0025"])
    assert any("solids.0.mesh.node_spacing_m = 0.005 m is coarser than discretisation.dx_m = 0.0025"
               in w for w in fine.warnings)
    assert not any("node_spacing_m" in w for w in load_case(cases_dir / "scolan_wedge.yaml").warnings)


def test_override_sets_nested_and_list_fields(cases_dir):
    loaded = load_case(cases_dir / "hydrostatic_tank.yaml",
                       ["discretisation.dx_m=0.05", "probes.0.x_m=0.25", "time.fixed_dt_s=1e-4",
                        "fluid.density_diffusion=null"])
    case = loaded.case
    assert case.discretisation.dx_m == 0.05 and case.probes[0].x_m == 0.25
    assert case.time.fixed_dt_s == 1e-4 and case.fluid.density_diffusion is None


def test_override_of_unknown_path_is_rejected(cases_dir):
    with pytest.raises(CaseError, match=r"time\.end_tme_s.*\(from --set\).*no such field; did you mean 'end_time_s'"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["time.end_tme_s=1"])
    with pytest.raises(CaseError, match="index 9 is out of range"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["probes.9.x_m=1"])
    with pytest.raises(CaseError, match="expected dotted.path=value"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["time.end_time_s"])


def test_override_value_is_validated_like_the_file(cases_dir):
    with pytest.raises(CaseError, match=r"time\.cfl = 3.*\(from --set\).*<= 1"):
        load_case(cases_dir / "hydrostatic_tank.yaml", ["time.cfl=3"])


def test_apply_override_creates_missing_sections():
    data = {"time": {}}
    apply_override(data, "output.field_interval_s=0.5")
    assert data["output"] == {"field_interval_s": 0.5}


def test_yaml_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\nfluid: [unclosed\n")
    with pytest.raises(CaseError, match=r"broken.yaml: not valid YAML at line"):
        load_case(path)


@pytest.mark.parametrize("case,overrides,words", [
    ("scolan_wedge.yaml", ["solids.0.mesh.thickness_m=-0.04"], ["thickness_m", "greater than 0"]),
    ("scolan_wedge.yaml", ["solids.0.material.poisson_ratio=0.5"], ["poisson_ratio", "less than 0.5"]),
    ("zhao_wedge.yaml", ["bodies.0.x_m=5"], ["bodies.0", "outside the tank"]),
    ("scolan_wedge.yaml", ["probes.1.x_m=2.5"], ["probes.1 (B)", "outside solid 'wedge'"]),
    ("scolan_wedge.yaml", ["probes.2.y_m=0.2"], ["probes.2 (C)", "not on the surface"]),
    ("scolan_wedge.yaml", ["probes.0.window_m=0.02"], ["probes.0", "window_m", "only used with measure: load"]),
    ("zhao_wedge.yaml", ["probes=[{kind: body_pressure, name: P, body: wedge, x_m: 0.0, y_m: -0.1}]",
                         "references=[]"], ["probes.0 (P)", "outline of body 'wedge'"]),
    ("hydrostatic_tank.yaml", ["probes.0.y_m=5"], ["probes.0", "outside the tank"]),
    ("dam_break.yaml", ["output.probe_interval_s=1e-12"], ["output.probe_interval_s", "at most 1e7"]),
])
def test_out_of_range_physics_is_refused_naming_the_field(cases_dir, case, overrides, words):
    with pytest.raises(CaseError) as exc:
        load_case(cases_dir / case, overrides)
    for w in words:
        assert w in str(exc.value)


def test_paper_formulation_steps_with_the_predictor_corrector(cases_dir):
    default = load_case(cases_dir / "scolan_wedge.yaml").case
    paper = load_case(cases_dir / "scolan_wedge.yaml", ["fluid.formulation=paper"]).case
    assert default.time.integrator == "predict_evaluate_correct"
    assert paper.time.integrator == "predictor_corrector"
    assert paper.model_dump(exclude={"fluid": {"formulation"}, "time": {"integrator"}}) == \
        default.model_dump(exclude={"fluid": {"formulation"}, "time": {"integrator"}})


@pytest.mark.parametrize("override, words", [
    ("time.integrator=predict_evaluate_correct", ["fluid.formulation 'paper'", "time.integrator"]),
    ("fluid.shifting={}", ["fluid.formulation 'paper'", "fluid.shifting"]),
    ("fluid.formulation=papr", ["fluid.formulation", "'default' or 'paper'"]),
])
def test_paper_formulation_refuses_what_the_paper_does_not_do(cases_dir, override, words):
    extra = [] if "papr" in override else ["fluid.formulation=paper"]
    with pytest.raises(CaseError) as exc:
        load_case(cases_dir / "scolan_wedge.yaml", extra + [override])
    for w in words:
        assert w in str(exc.value), str(exc.value)
