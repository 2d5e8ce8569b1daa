import meshio
import numpy as np
import pytest

from wcsph_spim.solid.mesh import plate, read_mesh
from wcsph_spim.errors import MeshError


def test_plate_mesh_has_the_requested_geometry_and_node_sets():
    m = plate(0.6093, 0.04, 0.005, inclination_deg=10.0, origin=(0.0, 0.0))
    assert m.areas.sum() == pytest.approx(0.6093 * 0.04, rel=1e-12)
    assert len(m.node_sets["left_end"]) == 9                       # 8 layers
    end = m.nodes[m.node_sets["right_end"][0]]
    assert end == pytest.approx([0.6093 * np.cos(np.radians(10)), 0.6093 * np.sin(np.radians(10))])


@pytest.mark.parametrize("suffix", [".vtu", ".msh"])
def test_any_meshio_triangle_mesh_reads_back(tmp_path, suffix):
    m = plate(0.3, 0.05, 0.01)
    tris = m.triangles.copy()
    tris[::2] = tris[::2][:, [0, 2, 1]]          # half of them clockwise: must be reoriented
    path = tmp_path / f"plate{suffix}"
    kwargs = {"file_format": "gmsh22", "binary": False} if suffix == ".msh" else {}
    meshio.write(path, meshio.Mesh(np.column_stack([m.nodes, np.zeros(len(m.nodes))]), [("triangle", tris)]), **kwargs)
    back = read_mesh(path)
    assert back.areas.sum() == pytest.approx(m.areas.sum(), rel=1e-9)
    assert (back.areas > 0).all()


def test_unreadable_or_triangle_free_mesh_is_named(tmp_path):
    path = tmp_path / "lines.vtu"
    meshio.write(path, meshio.Mesh(np.zeros((2, 3)) + [[0, 0, 0], [1, 0, 0]], [("line", np.array([[0, 1]]))]))
    with pytest.raises(MeshError, match="lines.vtu: no triangle cells"):
        read_mesh(path)


def test_wedge_plates_have_the_case_3_outer_surface_and_inboard_thickness():
    from wcsph_spim.solid.mesh import wedge_plates
    m = wedge_plates(10.0, 0.6093, 0.04, 0.01)
    tan = np.tan(np.radians(10.0))
    outer = m.nodes[m.node_sets["outer_face"]]
    assert np.abs(outer[:, 1] - np.abs(outer[:, 0]) * tan).max() < 1e-12
    inner = m.nodes[m.node_sets["inner_face"]]
    assert (inner[:, 1] > np.abs(inner[:, 0]) * tan).all()          # thickness above the outer surface
    assert np.abs(outer[:, 0]).max() == pytest.approx(0.6093 * np.cos(np.radians(10.0)))   # chine at x = 0.6
    assert m.areas.sum() == pytest.approx(2 * 0.6093 * 0.04, rel=1e-12)
    assert len(m.node_sets["keel_band"]) == 2 * 2 * 5              # two columns of 5 nodes, both plates
