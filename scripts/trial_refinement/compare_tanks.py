import sys, json, numpy as np, h5py
from wcsph_spim.io.probes_csv import read_probe_csv
for run in sys.argv[1:]:
    h = read_probe_csv(f"{run}/probes.csv"); t = h["time_s"]; s = t >= 4.0
    out = []
    for name, y in (("bottom", 0.02), ("depth_0p75m", 0.25), ("depth_0p50m", 0.5), ("depth_0p25m", 0.75)):
        col = [c for c in h if c.startswith(name)][0]
        out.append(f"{name} {h[col][s].mean() / (1000 * 9.81 * (1.0 - y)):.4f}")
    ke = h["fluid_kinetic_energy_J_per_m"]
    d = json.load(open(f"{run}/summary.json"))
    print(run, " ".join(out), f"KE(5s) {ke[-1]:.3e} peak {ke.max():.3e}", d["particles"], f"{d['wall_time_s']:.1f} s",
          d["wall_penetrations"])
