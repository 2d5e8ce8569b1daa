"""Case -> scene: the particles, walls and probes a run needs, and nothing it does not.

Water blocks become fluid particles on the lattice (i + 1/2) dx, at rest with hydrostatic density;
the tank becomes layers of dummy particles on the same lattice outside its inner faces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .case.schema import Case
from .state import ParticleState


@dataclass(frozen=True)
class FluidParameters:
    rho0: float
    c0: float
    h: float
    dx: float
    gx: float
    gy: float
    alpha: float
    delta: float
    hydrostatic_correction: bool
    surface_threshold: float   # <= 0: no free-surface detection


@dataclass
class Scene:
    case: Case
    params: FluidParameters
    initial: ParticleState
    group_names: list[str]
    solid_boxes: np.ndarray        # (k, 4) regions no fluid may enter: x_min, x_max, y_min, y_max
    domain: tuple[float, float, float, float]   # x_min, x_max, y_min, y_max a particle may reach


def lattice(x_min: float, x_max: float, y_min: float, y_max: float, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Points (i + 1/2) dx from the lower-left corner that fill the rectangle."""
    nx = int(round((x_max - x_min) / dx))
    ny = int(round((y_max - y_min) / dx))
    xs = x_min + (np.arange(nx) + 0.5) * dx
    ys = y_min + (np.arange(ny) + 0.5) * dx
    gx, gy = np.meshgrid(xs, ys, indexing="xy")
    return gx.ravel(), gy.ravel()


def tank_dummies(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """Wall layers on the left, right and bottom of the tank, corners filled."""
    t = case.tank
    dx = case.discretisation.dx_m
    thick = case.discretisation.resolved_wall_layers * dx
    parts = [
        lattice(t.x_min_m - thick, t.x_min_m, t.y_min_m - thick, t.y_max_m, dx),   # left + corner
        lattice(t.x_max_m, t.x_max_m + thick, t.y_min_m - thick, t.y_max_m, dx),   # right + corner
        lattice(t.x_min_m, t.x_max_m, t.y_min_m - thick, t.y_min_m, dx),           # bottom
    ]
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def build_scene(case: Case) -> Scene:
    f = case.fluid
    d = case.discretisation
    dx, h = d.dx_m, d.h_m
    rho0, c0, g = f.density_kg_per_m3, f.sound_speed_m_per_s, f.gravity_m_per_s2
    diffusion = f.density_diffusion
    params = FluidParameters(
        rho0=rho0, c0=c0, h=h, dx=dx, gx=0.0, gy=-g, alpha=f.artificial_viscosity_alpha,
        delta=diffusion.delta if diffusion else 0.0,
        hydrostatic_correction=bool(diffusion and diffusion.hydrostatic_correction),
        surface_threshold=f.free_surface_threshold if f.free_surface_threshold is not None else 0.0)

    fx, fy, frho, fp = [], [], [], []
    for block in f.blocks:
        bx, by = lattice(block.x_min_m, block.x_max_m, block.y_min_m, block.y_max_m, dx)
        depth = block.y_max_m - by
        fx.append(bx)
        fy.append(by)
        fp.append(rho0 * g * depth)                      # hydrostatic start, p = rho0 g depth
        frho.append(rho0 + rho0 * g * depth / c0 ** 2)   # inverse of p = c0^2 (rho - rho0)
    fx, fy, frho, fp = (np.concatenate(a) for a in (fx, fy, frho, fp))
    wx, wy = tank_dummies(case)
    n_fluid, n_wall = fx.size, wx.size
    x = np.concatenate([fx, wx])
    y = np.concatenate([fy, wy])
    initial = ParticleState(
        x=x, y=y, vx=np.zeros_like(x), vy=np.zeros_like(x),
        rho=np.concatenate([frho, np.full(n_wall, rho0)]), p=np.concatenate([fp, np.zeros(n_wall)]),
        mass=np.full(x.size, rho0 * dx * dx),
        group=np.concatenate([np.full(n_fluid, -1, np.int32), np.zeros(n_wall, np.int32)]),
        n_fluid=n_fluid)
    # mass from the lattice volume dx^2 and the initial density, so a particle starts at rest
    initial.mass[:n_fluid] = frho * dx * dx

    t = case.tank
    thick = d.resolved_wall_layers * dx
    # a fluid particle penetrates a wall when it crosses the wall's first layer of dummy particles
    half = 0.5 * dx
    solid_boxes = np.array([
        [t.x_min_m - thick, t.x_min_m - half, t.y_min_m - thick, t.y_max_m],
        [t.x_max_m + half, t.x_max_m + thick, t.y_min_m - thick, t.y_max_m],
        [t.x_min_m - thick, t.x_max_m + thick, t.y_min_m - thick, t.y_min_m - half],
    ])
    height = t.y_max_m - t.y_min_m
    domain = (t.x_min_m - thick - 2 * h, t.x_max_m + thick + 2 * h,
              t.y_min_m - thick - 2 * h, t.y_max_m + max(height, 1.0))
    return Scene(case=case, params=params, initial=initial, group_names=["tank"],
                 solid_boxes=solid_boxes, domain=domain)
