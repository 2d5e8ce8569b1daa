"""Edge-based smoothed point interpolation (ES-PIM = ES-FEM with linear T3 interpolation),
total Lagrangian, Saint Venant-Kirchhoff (NUMERICS.md section 2; Liu, Nguyen-Thoi & Lam 2009).

Smoothing domain of edge k: the edge's two nodes and the centroids of its one or two triangles,
A_k = sum_{e ∋ k} A_e / 3; smoothed gradient (paper eq. 5) b_I^k = (1/A_k) sum_{e ∋ k} (A_e/3) grad N_I^e.
Per domain (paper eq. 6): F = I + sum_I u_I ⊗ b_I, E = (F^T F - I)/2, S = lambda tr(E) I + 2 mu E,
P = F S, f_I^int = sum_k A_k P b_I^k.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit

from .mesh import TriMesh


@dataclass(frozen=True)
class Material:
    density_kg_per_m3: float
    youngs_modulus_Pa: float
    poisson_ratio: float
    plane: str = "strain"          # "strain" or "stress"

    @property
    def lame(self) -> tuple[float, float]:
        """(lambda, mu) of the 2D model: plane strain, or plane stress lambda* = 2 lambda mu/(lambda + 2 mu)."""
        E, nu = self.youngs_modulus_Pa, self.poisson_ratio
        mu = E / (2.0 * (1.0 + nu))
        lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
        if self.plane == "stress":
            lam = 2.0 * lam * mu / (lam + 2.0 * mu)
        return lam, mu

    @property
    def dilatational_wave_speed(self) -> float:
        lam, mu = self.lame
        return float(np.sqrt((lam + 2.0 * mu) / self.density_kg_per_m3))


def triangle_gradients(mesh: TriMesh) -> np.ndarray:
    """(m, 3, 2) constant gradients of the three linear shape functions of each triangle."""
    p = mesh.nodes[mesh.triangles]
    x, y = p[:, :, 0], p[:, :, 1]
    two_a = 2.0 * mesh.areas
    # grad N_i = (y_j - y_k, x_k - x_j) / 2A over the cyclic (i, j, k)
    g = np.empty((len(mesh.triangles), 3, 2))
    for i, (j, k) in enumerate(((1, 2), (2, 0), (0, 1))):
        g[:, i, 0] = (y[:, j] - y[:, k]) / two_a
        g[:, i, 1] = (x[:, k] - x[:, j]) / two_a
    return g


@dataclass(frozen=True)
class SmoothingDomains:
    """Per edge: up to 4 nodes (-1 padded), their smoothed gradients, and the domain area."""

    nodes: np.ndarray       # (n_edges, 4) int64
    gradients: np.ndarray   # (n_edges, 4, 2)
    areas: np.ndarray       # (n_edges,)
    edges: np.ndarray       # (n_edges, 2) the edge's own two nodes


def edge_smoothing_domains(mesh: TriMesh) -> SmoothingDomains:
    """Paper eq. 5, for every edge at once: slots 0 and 1 hold the edge's own nodes, slot 2 the
    vertex opposite it in its first triangle, slot 3 the one in its second (-1 on the boundary);
    b_I^k = (1/A_k) sum_{e at k} (A_e/3) grad N_I^e, A_k = sum_{e at k} A_e/3."""
    tri = mesh.triangles
    grads = triangle_gradients(mesh)
    third = mesh.areas / 3.0
    n_tri = len(tri)
    local_edges = np.array([[0, 1], [1, 2], [2, 0]])
    pairs = np.concatenate([tri[:, le] for le in local_edges])          # (3 n_tri, 2), edge-major
    owner = np.tile(np.arange(n_tri), 3)
    opposite_local = np.repeat([2, 0, 1], n_tri)                          # the vertex not on the edge
    edges, inverse = np.unique(np.sort(pairs, axis=1), axis=0, return_inverse=True)
    inverse = inverse.ravel()
    n_edges = len(edges)
    counts = np.bincount(inverse, minlength=n_edges)
    if counts.max() > 2:
        raise ValueError("an edge is shared by more than two triangles: the mesh is not a manifold")
    order = np.argsort(inverse, kind="stable")
    first = np.zeros(len(inverse), bool)
    first[order[np.r_[True, inverse[order][1:] != inverse[order][:-1]]]] = True
    nodes = np.full((n_edges, 4), -1, np.int64)
    nodes[:, :2] = edges
    opposite = tri[owner, opposite_local]
    opposite_slot = np.where(first, 2, 3)
    nodes[inverse, opposite_slot] = opposite
    gradients = np.zeros((n_edges, 4, 2))
    for local in range(3):                   # each vertex of each (edge, triangle) pair
        node = tri[owner, local]
        slot = np.where(node == edges[inverse, 0], 0, np.where(node == edges[inverse, 1], 1, opposite_slot))
        np.add.at(gradients, (inverse, slot), third[owner, None] * grads[owner, local])
    areas = np.bincount(inverse, weights=third[owner], minlength=n_edges)
    gradients /= areas[:, None, None]
    return SmoothingDomains(nodes=nodes, gradients=gradients, areas=areas, edges=edges)


@njit(cache=True, inline="always")
def _domain_state(u, dom_nodes, dom_grad, k, lam, mu):
    """F, Green strain E and SVK stress S of smoothing domain k (paper eq. 6)."""
    f11 = 1.0
    f12 = 0.0
    f21 = 0.0
    f22 = 1.0
    for s in range(4):
        i = dom_nodes[k, s]
        if i < 0:
            continue
        bx = dom_grad[k, s, 0]
        by = dom_grad[k, s, 1]
        f11 += u[i, 0] * bx
        f12 += u[i, 0] * by
        f21 += u[i, 1] * bx
        f22 += u[i, 1] * by
    # Green strain E = (F^T F - I)/2
    e11 = 0.5 * (f11 * f11 + f21 * f21 - 1.0)
    e22 = 0.5 * (f12 * f12 + f22 * f22 - 1.0)
    e12 = 0.5 * (f11 * f12 + f21 * f22)
    tr = e11 + e22
    # Saint Venant-Kirchhoff: S = lambda tr(E) I + 2 mu E
    s11 = lam * tr + 2.0 * mu * e11
    s22 = lam * tr + 2.0 * mu * e22
    s12 = 2.0 * mu * e12
    return f11, f12, f21, f22, e11, e22, e12, tr, s11, s22, s12


@njit(cache=True)
def internal_forces(u, dom_nodes, dom_grad, dom_area, lam, mu, f_int):
    """f_int (n, 2) from displacements u (n, 2); returns the strain energy [J/m]. Serial scatter:
    a solid has 1e3-1e4 nodes, and this loop costs tens of nanoseconds per edge."""
    f_int[:] = 0.0
    energy = 0.0
    for k in range(dom_nodes.shape[0]):
        f11, f12, f21, f22, e11, e22, e12, tr, s11, s22, s12 = _domain_state(u, dom_nodes, dom_grad, k, lam, mu)
        # first Piola-Kirchhoff P = F S
        p11 = f11 * s11 + f12 * s12
        p12 = f11 * s12 + f12 * s22
        p21 = f21 * s11 + f22 * s12
        p22 = f21 * s12 + f22 * s22
        a = dom_area[k]
        energy += a * (0.5 * lam * tr * tr + mu * (e11 * e11 + e22 * e22 + 2.0 * e12 * e12))
        for s in range(4):
            i = dom_nodes[k, s]
            if i < 0:
                continue
            bx = dom_grad[k, s, 0]
            by = dom_grad[k, s, 1]
            f_int[i, 0] += a * (p11 * bx + p12 * by)
            f_int[i, 1] += a * (p21 * bx + p22 * by)
    return energy


@njit(cache=True)
def domain_von_mises(u, dom_nodes, dom_grad, lam, mu, plane_strain, out):
    """Von Mises stress of the Cauchy stress sigma = P F^T / J in every smoothing domain [Pa]."""
    for k in range(dom_nodes.shape[0]):
        f11, f12, f21, f22, e11, e22, e12, tr, s11, s22, s12 = _domain_state(u, dom_nodes, dom_grad, k, lam, mu)
        j = f11 * f22 - f12 * f21
        # sigma = F S F^T / J
        a11 = f11 * s11 + f12 * s12
        a12 = f11 * s12 + f12 * s22
        a21 = f21 * s11 + f22 * s12
        a22 = f21 * s12 + f22 * s22
        sxx = (a11 * f11 + a12 * f12) / j
        syy = (a21 * f21 + a22 * f22) / j
        sxy = (a11 * f21 + a12 * f22) / j
        szz = lam * tr / j if plane_strain else 0.0
        out[k] = np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3.0 * sxy * sxy)


def _assemble(n_nodes, node_lists, grad_lists, areas, material: Material) -> sp.csr_matrix:
    lam, mu = material.lame
    D = np.array([[lam + 2 * mu, lam, 0.0], [lam, lam + 2 * mu, 0.0], [0.0, 0.0, mu]])
    rows, cols, vals = [], [], []
    for nodes, grads, a in zip(node_lists, grad_lists, areas):
        keep = nodes >= 0
        nodes, grads = nodes[keep], grads[keep]
        B = np.zeros((3, 2 * len(nodes)))
        B[0, 0::2] = grads[:, 0]
        B[1, 1::2] = grads[:, 1]
        B[2, 0::2] = grads[:, 1]
        B[2, 1::2] = grads[:, 0]
        ke = a * B.T @ D @ B
        dofs = np.stack([2 * nodes, 2 * nodes + 1], axis=1).ravel()
        rows.append(np.repeat(dofs, len(dofs)))
        cols.append(np.tile(dofs, len(dofs)))
        vals.append(ke.ravel())
    n = 2 * n_nodes
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))


def espim_stiffness(mesh: TriMesh, domains: SmoothingDomains, material: Material) -> sp.csr_matrix:
    """Small-displacement ES-FEM stiffness K = sum_k A_k B_k^T D B_k, dofs (u0x, u0y, u1x, ...)."""
    return _assemble(len(mesh.nodes), domains.nodes, domains.gradients, domains.areas, material)


def fem_t3_stiffness(mesh: TriMesh, material: Material) -> sp.csr_matrix:
    """Plain linear-triangle FEM stiffness on the same mesh (for comparison: it locks in bending)."""
    return _assemble(len(mesh.nodes), mesh.triangles, triangle_gradients(mesh), mesh.areas, material)


def tangent_stiffness(mesh: TriMesh, domains: SmoothingDomains, material: Material, u: np.ndarray) -> sp.csr_matrix:
    """Consistent tangent of f_int at u: sum_k A_k (B_k^T D B_k + G_k), with the nonlinear
    strain-displacement matrix B of dE = sym(F^T dF) and the geometric part G_IJ = (b_I . S b_J) I."""
    lam, mu = material.lame
    D = np.array([[lam + 2 * mu, lam, 0.0], [lam, lam + 2 * mu, 0.0], [0.0, 0.0, mu]])
    nodes, grads, areas = domains.nodes, domains.gradients, domains.areas
    valid = nodes >= 0
    uu = np.where(valid[..., None], u[np.maximum(nodes, 0)], 0.0)
    Fm = np.eye(2)[None] + np.einsum("ksi,ksj->kij", uu, grads)        # F_ij = delta_ij + u_i b_j
    E = 0.5 * (np.einsum("kji,kjl->kil", Fm, Fm) - np.eye(2)[None])
    tr = E[:, 0, 0] + E[:, 1, 1]
    S = 2.0 * mu * E
    S[:, 0, 0] += lam * tr
    S[:, 1, 1] += lam * tr
    bx, by = grads[..., 0], grads[..., 1]
    F11, F12, F21, F22 = (Fm[:, i, j][:, None] for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    B = np.zeros((len(areas), 3, 8))
    B[:, 0, 0::2] = F11 * bx
    B[:, 0, 1::2] = F21 * bx
    B[:, 1, 0::2] = F12 * by
    B[:, 1, 1::2] = F22 * by
    B[:, 2, 0::2] = F11 * by + F12 * bx
    B[:, 2, 1::2] = F21 * by + F22 * bx
    Kmat = np.einsum("k,kai,ab,kbj->kij", areas, B, D, B)
    Gs = np.einsum("k,ksa,kab,ktb->kst", areas, grads, S, grads)
    Kmat[:, 0::2, 0::2] += Gs
    Kmat[:, 1::2, 1::2] += Gs
    dofs = np.stack([2 * nodes, 2 * nodes + 1], axis=2).reshape(len(areas), 8)
    ok = np.repeat(valid, 2, axis=1)
    rows = np.broadcast_to(dofs[:, :, None], Kmat.shape)
    cols = np.broadcast_to(dofs[:, None, :], Kmat.shape)
    mask = ok[:, :, None] & ok[:, None, :]
    n = 2 * len(mesh.nodes)
    return sp.csr_matrix((Kmat[mask], (rows[mask], cols[mask])), shape=(n, n))


def lumped_masses(mesh: TriMesh, density: float) -> np.ndarray:
    """m_I = sum_{e ∋ I} rho_s A_e / 3 [kg/m]."""
    m = np.zeros(len(mesh.nodes))
    np.add.at(m, mesh.triangles.ravel(), np.repeat(density * mesh.areas / 3.0, 3))
    return m
