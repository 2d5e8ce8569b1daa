"""Explicit dynamics of an ES-PIM solid (NUMERICS.md section 2).

Central difference with lumped mass: v^{n+1/2} = v^{n-1/2} + dt (f_ext - f_int - c m (v - v_c))/m,
u^{n+1} = u^n + dt v^{n+1/2}. `advance(dt, f_ext)` covers dt in equal substeps no longer than
`safety x critical_dt`, so the coupling can call it once per fluid step. The damping acts on the
velocity relative to the carrier v_c (the supports' rigid motion).

The supports ride on a carrier (carrier.py): at a constant velocity, or free (a mass moved by the
support reactions and gravity, stepped inside the same substeps).

Stable step: NUMERICS.md bounds it by 0.9 l_min / c_d. We compute instead the critical step of the
linearised mesh itself, 2 / omega_max with omega_max^2 the largest eigenvalue of M^-1 K on the free
dofs (scipy eigsh), and step at 0.9 of it. tests/solid/test_dynamics.py shows 1.1 x critical_dt
diverges and 0.9 x stays bounded; the l_min bound is reported beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from .espim import (Material, SmoothingDomains, domain_von_mises, edge_smoothing_domains, espim_stiffness,
                    internal_forces, lumped_masses, tangent_stiffness)
from .mesh import TriMesh
from ..errors import SolidStepError
from ..core import Checkpointed
from .carrier import Carrier


@dataclass
class ElasticSolid(Checkpointed):
    CHECKPOINT_FIELDS = ('u', 'v', 'f_int', 't', '_started', 'substeps_last', 'external_work', 'support_work',
                         'strain_energy')

    mesh: TriMesh
    material: Material
    fixed_nodes: np.ndarray                 # nodes held at the carrier's rigid motion
    damping_per_s: float = 0.0              # mass-proportional damping c
    safety: float = 0.9
    carrier: Carrier = field(default_factory=lambda: Carrier(np.zeros(2)))   # what the supports ride on
    domains: SmoothingDomains = field(init=False)

    def __post_init__(self) -> None:
        self.domains = edge_smoothing_domains(self.mesh)
        self.lam, self.mu = self.material.lame
        n = len(self.mesh.nodes)
        self.mass = lumped_masses(self.mesh, self.material.density_kg_per_m3)
        self.u = np.zeros((n, 2))          # displacement from the reference position [m]
        self.v = np.zeros((n, 2))          # velocity, staggered half a step [m/s]
        self.v[:] = self.carrier.velocity  # the whole solid starts moving with its carrier
        self.f_int = np.zeros((n, 2))
        self._a = np.zeros((n, 2))             # scratch: acceleration of a step
        self._du = np.zeros((n, 2))            # scratch: displacement increment
        self._mass_column = self.mass[:, None]
        self.t = 0.0
        self.fixed_nodes = np.asarray(self.fixed_nodes, dtype=np.int64)
        self.free = np.ones(n, bool)
        self.free[self.fixed_nodes] = False
        self.carrier.hold(float(self.mass[self.fixed_nodes].sum()))
        self.strain_energy = internal_forces(self.u, self.domains.nodes, self.domains.gradients,
                                             self.domains.areas, self.lam, self.mu, self.f_int)
        self.critical_dt = critical_dt(self.mesh, self.domains, self.material, self.free, self.mass)
        self._momentum0 = self.momentum.copy()
        self.substeps_last = 0
        self.external_work = 0.0           # work of the applied (fluid, pressure, point) loads [J/m]
        self.support_work = 0.0            # work of the support reactions (a moving carrier) [J/m]
        self._started = False

    # -- stability -------------------------------------------------------------------------
    def length_bound_dt(self) -> float:
        """NUMERICS.md bound 0.9 l_min / c_d, for comparison."""
        return 0.9 * self.mesh.smallest_height() / self.material.dilatational_wave_speed

    @property
    def stable_dt(self) -> float:
        return self.safety * self.critical_dt

    # -- stepping --------------------------------------------------------------------------
    def _forces(self) -> None:
        self.strain_energy = internal_forces(self.u, self.domains.nodes, self.domains.gradients,
                                             self.domains.areas, self.lam, self.mu, self.f_int)

    def step(self, h: float, f_ext: np.ndarray) -> None:
        """One central-difference step of size h (no stability check); no allocation."""
        a = self._a
        np.subtract(f_ext, self.f_int, out=a)
        a /= self._mass_column
        if self.carrier.free:
            self.carrier.step(h if self._started else 0.5 * h, h, f_ext, self.f_int, self.fixed_nodes)
        # mass-proportional damping c m (v - v_carrier): it damps the deformation, not the rigid
        # motion the supports impose (damping the absolute velocity bends a plate on a moving carrier)
        c = self.damping_per_s
        if not self._started:               # v^{1/2} = v^0 + h/2 a^0, damping taken at v^0
            if c > 0.0:
                a -= c * (self.v - self.carrier.velocity)
            self.v += 0.5 * h * a
            self._started = True
        elif c > 0.0:                       # at mid-step: semi-implicit, unconditionally stable
            self.v -= self.carrier.velocity
            self.v *= 1.0 - 0.5 * h * c
            self.v += h * a
            self.v /= 1.0 + 0.5 * h * c
            self.v += self.carrier.velocity
        else:
            self.v += h * a
        self.v[~self.free] = self.carrier.velocity
        du = self._du
        np.multiply(self.v, h, out=du)
        # element-wise products and sums, not BLAS dot products: BLAS threads woken here every
        # substep slowed the fluid's numba kernels 2-20 x (wcsph_spim/__init__.py)
        self.external_work += float((f_ext * du).sum())
        fixed = self.fixed_nodes                # the supports' reaction f_int - f_ext does work too
        self.support_work += float(((self.f_int[fixed] - f_ext[fixed]) * du[fixed]).sum())
        self.u += du
        self.t += h
        self._forces()

    def advance(self, dt: float, f_ext: np.ndarray) -> int:
        """Advance by dt with the external nodal forces held; returns the number of substeps."""
        n = max(1, math.ceil(dt / self.stable_dt - 1e-9))
        h = dt / n
        for _ in range(n):
            self.step(h, f_ext)
        self.substeps_last = n
        return n

    # -- observed quantities ---------------------------------------------------------------
    @property
    def kinetic_energy(self) -> float:
        return 0.5 * float(np.sum(self.mass[:, None] * self.v ** 2))

    @property
    def momentum(self) -> np.ndarray:
        """The solid's momentum plus a free carrier's [kg m/s per m] (staggered velocities)."""
        return (self.mass[:, None] * self.v).sum(axis=0) + self.carrier.momentum

    def carrier_balance(self) -> dict:
        return self.carrier.balance(self.momentum - self._momentum0)

    def positions(self) -> np.ndarray:
        return self.mesh.nodes + self.u

    def frame_fields(self) -> dict:
        """The nodal fields of a solid frame (io/solid_fields.py), in SI units."""
        return {"position_m": self.positions(), "displacement_m": self.u, "velocity_m_per_s": self.v,
                "von_mises_Pa": nodal_von_mises(self)}

def critical_dt(mesh: TriMesh, domains: SmoothingDomains, material: Material, free: np.ndarray,
                mass: np.ndarray) -> float:
    """2 / omega_max of the free dofs (NUMERICS-notes item 17): the largest eigenvalue of
    M^-1/2 K M^-1/2 by ARPACK, from a fixed start vector (a random one makes the step differ in the
    last digits between runs). A mesh held at every node moves with its carrier alone: no step limit."""
    free_dofs = np.flatnonzero(np.repeat(free, 2))
    if free_dofs.size == 0:
        return math.inf
    K = espim_stiffness(mesh, domains, material)
    Kf = K[free_dofs][:, free_dofs]
    m = np.repeat(mass, 2)[free_dofs]
    s = sp.diags(1.0 / np.sqrt(m))
    A = (s @ Kf @ s).tocsc()
    if A.shape[0] < 3:                      # ARPACK needs more dofs than eigenvalues + 1
        return 2.0 / math.sqrt(float(np.linalg.eigvalsh(A.toarray()).max()))
    start = np.linspace(1.0, 2.0, A.shape[0])
    w2 = eigsh(A, k=1, which="LA", return_eigenvectors=False, tol=1e-8, v0=start)[0]
    return 2.0 / math.sqrt(w2)


def smallest_jacobian(solid: ElasticSolid) -> float:
    """The smallest det F over the triangles (area now over area at rest); <= 0: an inverted element."""
    x = solid.positions()[solid.mesh.triangles]
    X = solid.mesh.nodes[solid.mesh.triangles]
    cur = (x[:, 1, 0] - x[:, 0, 0]) * (x[:, 2, 1] - x[:, 0, 1]) - (x[:, 2, 0] - x[:, 0, 0]) * (x[:, 1, 1] - x[:, 0, 1])
    ref = (X[:, 1, 0] - X[:, 0, 0]) * (X[:, 2, 1] - X[:, 0, 1]) - (X[:, 2, 0] - X[:, 0, 0]) * (X[:, 1, 1] - X[:, 0, 1])
    return float((cur / ref).min())


def nodal_von_mises(solid: ElasticSolid) -> np.ndarray:
    """Von Mises stress at the nodes: area-weighted mean of the adjacent smoothing domains [Pa]."""
    d = solid.domains
    per_domain = np.empty(len(d.areas))
    domain_von_mises(solid.u, d.nodes, d.gradients, solid.lam, solid.mu, solid.material.plane == "strain", per_domain)
    num = np.zeros(len(solid.mesh.nodes))
    den = np.zeros(len(solid.mesh.nodes))
    for s in range(4):
        nodes = d.nodes[:, s]
        ok = nodes >= 0
        np.add.at(num, nodes[ok], per_domain[ok] * d.areas[ok])
        np.add.at(den, nodes[ok], d.areas[ok])
    return num / np.maximum(den, 1e-300)


def solve_static(solid: ElasticSolid, f_ext: np.ndarray, load_steps: int = 10, tol: float = 1e-8,
                 max_iterations: int = 30) -> np.ndarray:
    """Static equilibrium f_int(u) = f_ext (dead load) with the fixed nodes held: Newton with the
    consistent tangent over `load_steps` equal load increments. Used by tests and static checks."""
    from scipy.sparse.linalg import spsolve

    d = solid.domains
    free_dofs = np.flatnonzero(np.repeat(solid.free, 2))
    u = np.zeros((len(solid.mesh.nodes), 2))
    f_int = np.zeros_like(u)
    scale = np.abs(f_ext).max()
    for step in range(1, load_steps + 1):
        load = step / load_steps * f_ext
        for _ in range(max_iterations):
            internal_forces(u, d.nodes, d.gradients, d.areas, solid.lam, solid.mu, f_int)
            r = (load - f_int).ravel()[free_dofs]
            if np.abs(r).max() <= tol * scale:
                break
            K = tangent_stiffness(solid.mesh, d, solid.material, u)
            du = spsolve(K[free_dofs][:, free_dofs].tocsc(), r)
            u.ravel()[free_dofs] += du
        else:
            raise SolidStepError("static_no_convergence", f"Newton did not converge at load step {step}: "
                                 f"residual {np.abs(r).max() / scale:.3g} of the load")
    return u
