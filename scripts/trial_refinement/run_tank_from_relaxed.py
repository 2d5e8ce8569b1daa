import sys
from pathlib import Path
import numpy as np
import wcsph_spim.runner as runner
from wcsph_spim.case.loader import load_case
xy = np.load("relaxed_start.npy")
orig = runner._build
def build(loaded):
    scene, probes, solver = orig(loaded)
    s = scene.initial; nf = s.n_fluid
    s.x[:] = xy[:, 0]; s.y[:] = xy[:, 1]
    depth = 1.0 - s.y[:nf]
    s.rho[:nf] = 1000.0 * (1 + 9.81 * depth / 50.0 ** 2)
    s.p[:nf] = 1000.0 * 9.81 * depth
    return scene, probes, solver
runner._build = build
ov = ["discretisation.dx_m=0.04", "discretisation.refinement=[{dx_m: 0.01, x_min_m: 0.35, x_max_m: 0.65, y_min_m: 0.35, y_max_m: 0.65, band_supports: 4}]"] + sys.argv[2:]
runner.run_case(load_case("cases/hydrostatic_tank.yaml", ov), Path(sys.argv[1]), overwrite=True)
