import numpy as np
from scipy.spatial import cKDTree
from wcsph_spim.case.loader import load_case
from wcsph_spim.runner import _build
from wcsph_spim.fluid.kernel import NORM_2D

def zeroth(x, y, h, vol, movable):
    tree = cKDTree(np.column_stack([x, y]))
    pairs = tree.query_pairs(2.0 * h.max(), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx, dy = x[i] - x[j], y[i] - y[j]
    r = np.hypot(dx, dy); hab = np.maximum(h[i], h[j]); q = r / hab
    ok = q < 2.0
    i, j, dx, dy, r, hab, q = i[ok], j[ok], dx[ok], dy[ok], r[ok], hab[ok], q[ok]
    f = -5.0 * NORM_2D / hab ** 4 * (1 - 0.5 * q) ** 3        # grad_i W = f * (dx, dy)
    zx = np.zeros(x.size); zy = np.zeros(x.size)
    np.add.at(zx, i, vol[j] * f * dx); np.add.at(zy, i, vol[j] * f * dy)
    np.add.at(zx, j, -vol[i] * f * dx); np.add.at(zy, j, -vol[i] * f * dy)
    return zx, zy

ov = ["discretisation.dx_m=0.04", "discretisation.refinement=[{dx_m: 0.01, x_min_m: 0.35, x_max_m: 0.65, y_min_m: 0.35, y_max_m: 0.65, band_supports: 4}]"]
scene, probes, solver = _build(load_case("cases/hydrostatic_tank.yaml", ov))
s = scene.initial; nf = s.n_fluid
vol = s.mass / s.rho
sp = s.h / 1.3
d = np.maximum.reduce([0.35 - s.x, s.x - 0.65, 0.35 - s.y, s.y - 0.65, np.zeros(s.n)])
movable = (np.arange(s.n) < nf) & (d < 0.32) & (s.y < 0.9)
x, y = s.x.copy(), s.y.copy()
for it in range(101):
    zx, zy = zeroth(x, y, s.h, vol, movable)
    if it % 100 == 0:
        print(it, "max |Z| h over movable", np.max(np.hypot(zx, zy)[movable] * s.h[movable]), "mean", np.mean(np.hypot(zx, zy)[movable] * s.h[movable]))
    step = 0.05 * s.h ** 2
    x[movable] -= (step * zx)[movable]; y[movable] -= (step * zy)[movable]
print("max displacement / spacing", np.max(np.hypot(x - s.x, y - s.y)[movable] / sp[movable]))
np.save("relaxed_start.npy", np.column_stack([x, y]))
