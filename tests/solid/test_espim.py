"""ES-PIM on its own: patch test, consistency with the assembled stiffness, beams against theory."""

import numpy as np
import pytest
from scipy.integrate import solve_bvp
from scipy.sparse.linalg import spsolve

from wcsph_spim.solid.espim import (Material, edge_smoothing_domains, espim_stiffness, fem_t3_stiffness,
                                    internal_forces)
from wcsph_spim.solid.mesh import TriMesh, plate
from wcsph_spim.solid.solver import ElasticSolid, solve_static
from wcsph_spim.errors import MeshError

STEEL = Material(density_kg_per_m3=7800.0, youngs_modulus_Pa=2.0e11, poisson_ratio=0.3)


def forces(mesh, material, u):
    d = edge_smoothing_domains(mesh)
    lam, mu = material.lame
    f = np.zeros_like(u)
    internal_forces(u, d.nodes, d.gradients, d.areas, lam, mu, f)
    return f, d


def test_smoothing_domains_tile_the_mesh():
    mesh = plate(1.0, 0.2, 0.05, inclination_deg=17.0)
    d = edge_smoothing_domains(mesh)
    assert d.areas.sum() == pytest.approx(mesh.areas.sum(), rel=1e-12)
    # sum_I b_I^k = 0: the smoothed gradient of a constant vanishes
    assert np.abs(d.gradients.sum(axis=1)).max() < 1e-9


def test_patch_test_linear_field_gives_constant_strain_and_no_interior_force():
    mesh = plate(0.8, 0.3, 0.05, inclination_deg=23.0)
    A = np.array([[1e-3, 4e-4], [-2e-4, 7e-4]])
    u = mesh.nodes @ A.T + np.array([0.01, -0.02])
    d = edge_smoothing_domains(mesh)
    grad_u = np.einsum("ksi,ksj->kij", u[np.maximum(d.nodes, 0)] * (d.nodes >= 0)[..., None], d.gradients)
    assert np.abs(grad_u - A).max() < 1e-12           # F - I = A exactly in every smoothing domain
    f, _ = forces(mesh, STEEL, u)
    boundary = np.unique(np.concatenate([mesh.node_sets[k] for k in ("left_end", "right_end", "bottom_face", "top_face")]))
    interior = np.setdiff1d(np.arange(len(mesh.nodes)), boundary)
    assert interior.size > 50
    assert np.abs(f[interior]).max() < 1e-9 * np.abs(f).max()


def test_small_displacement_force_equals_assembled_es_fem_stiffness():
    mesh = plate(0.5, 0.1, 0.025, inclination_deg=-12.0)
    rng = np.random.default_rng(3)
    u = 1e-9 * rng.standard_normal(mesh.nodes.shape)
    f, d = forces(mesh, STEEL, u)
    K = espim_stiffness(mesh, d, STEEL)
    Ku = (K @ u.ravel()).reshape(-1, 2)
    assert np.abs(f - Ku).max() < 1e-6 * np.abs(Ku).max()


def test_inverted_and_degenerate_triangles_are_rejected():
    nodes = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [2.0, 0.0]])
    with pytest.raises(MeshError, match="inverted"):
        TriMesh(nodes=nodes, triangles=np.array([[0, 2, 1]]))
    with pytest.raises(MeshError, match="degenerate"):
        TriMesh(nodes=nodes, triangles=np.array([[0, 1, 3]]))


def timoshenko_tip_deflection(P, L, t, material):
    E_ps = material.youngs_modulus_Pa / (1.0 - material.poisson_ratio ** 2)
    G = material.youngs_modulus_Pa / (2.0 * (1.0 + material.poisson_ratio))
    return P * L ** 3 / (3.0 * E_ps * t ** 3 / 12.0) + P * L / (5.0 / 6.0 * G * t)


def tip_shear(mesh, t, total):
    """Parabolic shear traction on the right end, as lumped nodal forces summing to `total`."""
    nodes = mesh.node_sets["right_end"]
    y = mesh.nodes[nodes, 1]
    w = 1.0 - ((y - 0.5 * t) / (0.5 * t)) ** 2
    # trapezoid weights along the section
    dy = np.diff(y)
    trib = np.zeros_like(y)
    trib[:-1] += 0.5 * dy * w[:-1] + 0.0
    trib[1:] += 0.5 * dy * w[1:]
    f = np.zeros_like(mesh.nodes)
    f[nodes, 1] = total * trib / trib.sum()
    return f


@pytest.mark.parametrize("slenderness", [10, 50])
def test_cantilever_tip_deflection_within_3_percent_of_timoshenko_and_better_than_fem_t3(slenderness):
    t = 0.1
    L = slenderness * t
    mesh = plate(L, t, t / 4)                    # 4 layers through the thickness
    fixed = mesh.node_sets["left_end"]
    P = 1.0e3
    f = tip_shear(mesh, t, -P)
    d = edge_smoothing_domains(mesh)
    free = np.setdiff1d(np.arange(2 * len(mesh.nodes)), np.concatenate([2 * fixed, 2 * fixed + 1]))
    exact = timoshenko_tip_deflection(P, L, t, STEEL)
    errors = {}
    for name, K in (("ES-PIM", espim_stiffness(mesh, d, STEEL)), ("FEM-T3", fem_t3_stiffness(mesh, STEEL))):
        u = np.zeros(2 * len(mesh.nodes))
        u[free] = spsolve(K[free][:, free].tocsc(), f.ravel()[free])
        tip = -u.reshape(-1, 2)[mesh.node_sets["right_end"], 1].mean()
        errors[name] = tip / exact - 1.0
    print(f"L/t = {slenderness}: tip deflection error ES-PIM {errors['ES-PIM']:+.3%}, FEM-T3 {errors['FEM-T3']:+.3%}")
    assert abs(errors["ES-PIM"]) < 0.03
    assert abs(errors["ES-PIM"]) < abs(errors["FEM-T3"])


def elastica_tip(k):
    """theta'' = -k cos(theta), theta(0) = 0, theta'(1) = 0 on s in [0, 1]; tip (x, y) / L."""
    s = np.linspace(0.0, 1.0, 401)

    def rhs(s, y):
        return np.vstack([y[1], -k * np.cos(y[0]), np.cos(y[0]), np.sin(y[0])])

    def bc(a, b):
        return np.array([a[0], b[1], a[2], a[3]])

    guess = np.vstack([0.5 * s, 0.5 * np.ones_like(s), s, 0.1 * s])
    sol = solve_bvp(rhs, bc, s, guess, tol=1e-10, max_nodes=100000)
    assert sol.success
    return sol.y[2, -1], sol.y[3, -1]


def test_large_deflection_cantilever_matches_the_elastica_within_3_percent():
    t = 0.01
    L = 0.4
    mesh = plate(L, t, t / 4)
    mat = Material(density_kg_per_m3=1000.0, youngs_modulus_Pa=1.0e9, poisson_ratio=0.3)
    E_ps = mat.youngs_modulus_Pa / (1.0 - mat.poisson_ratio ** 2)
    EI = E_ps * t ** 3 / 12.0
    k = 2.0
    P = k * EI / L ** 2
    solid = ElasticSolid(mesh=mesh, material=mat, fixed_nodes=mesh.node_sets["left_end"])
    u = solve_static(solid, tip_shear(mesh, t, -P), load_steps=8)
    x_tip, y_tip = elastica_tip(k)               # about (0.8394, 0.4935) L for k = 2 (Bisshopp & Drucker)
    mid = mesh.node_sets["right_mid"][0]
    horizontal = -u[mid, 0] / L                  # shortening of the horizontal reach
    vertical = -u[mid, 1] / L
    assert vertical == pytest.approx(y_tip, rel=0.03)
    assert horizontal == pytest.approx(1.0 - x_tip, rel=0.03)


def test_tangent_stiffness_matches_finite_differences_of_the_internal_force():
    from wcsph_spim.solid.espim import tangent_stiffness
    mesh = plate(0.3, 0.06, 0.015)
    rng = np.random.default_rng(5)
    u = 0.02 * rng.standard_normal(mesh.nodes.shape)          # a large, rough deformation
    d = edge_smoothing_domains(mesh)
    K = tangent_stiffness(mesh, d, STEEL, u)
    v = rng.standard_normal(mesh.nodes.shape)
    eps = 1e-7
    fp, _ = forces(mesh, STEEL, u + eps * v)
    fm, _ = forces(mesh, STEEL, u - eps * v)
    fd = (fp - fm).ravel() / (2 * eps)
    assert np.abs(K @ v.ravel() - fd).max() < 1e-6 * np.abs(fd).max()
