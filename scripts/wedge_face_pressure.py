"""Rigid 30 deg wedge at a constant 6.15 m/s: the face pressure against generalized Wagner, and the
face probes integrated against the force the body receives (the wall-pressure issue's measures).

    .venv/bin/python scripts/wedge_face_pressure.py --dx 0.01 --out runs/wedge_face_dx0.01 [--probes 30]
        [--measure load|fluid] [--analyse-only]
    .venv/bin/python scripts/wedge_face_pressure.py --kernel-sums      # the wall seen from the water

Runs `cases/zhao_wedge.yaml` with the free fall replaced by a prescribed -6.15 m/s, to the time the
flow would wet the chine by Wagner's c = (pi/2) V t cot(beta), with `--probes` `body_pressure`
probes tiling each face (`measure: load`, windows that meet) and an impulse probe. Prints:
- the probes' pressure integrated over both faces against the body's force (mean over 4-12.5 ms);
- the face peak Cp_max = 2 p_max / (rho V^2) and its height z / (V t) above the still water level,
  mean over 35-90 % of the time to chine wetting, against generalized Wagner (Zhao et al. 1996 / Mei et al.
  1999): Cp = k^2 + 1 and z / (V t) = (pi/2) sqrt(1 - 1/k^2) - 1, k = (pi/2) cot(beta);
- the horizontal impulse on the body over the vertical.
`--kernel-sums`: the sum of the body's dummy volumes times the kernel, half a spacing below the keel
and half a spacing off mid-face, for 10, 30 and 45 deg wedges (the wall the water sees at the keel).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from wcsph_spim.case.loader import LoadedCase, load_case
from wcsph_spim.case.schema import BodyPressureProbe, ImpulseProbe
from wcsph_spim.fluid.kernel import NORM_2D
from wcsph_spim.io.probes_csv import read_probe_csv
from wcsph_spim.runner import run_case
from wcsph_spim.scene import build_scene

ROOT = Path(__file__).resolve().parents[1]
SPEED = 6.15


def wedge_case(dx: float, deadrise_deg: float = 30.0, n_probes: int = 0, measure: str = "load", extra=()):
    loaded = load_case(ROOT / "cases" / "zhao_wedge.yaml", [
        f"discretisation.dx_m={dx}", "output.field_interval_s=null", "output.probe_interval_s=1.0e-4",
        f"bodies.0.motion={{kind: prescribed, velocity_m_per_s: [0.0, {-SPEED}]}}",
        f"bodies.0.shape.deadrise_deg={deadrise_deg}", *extra])
    case = loaded.case
    shape = case.bodies[0].shape
    beta = math.radians(shape.deadrise_deg)
    half = 0.5 * shape.breadth_m
    t_chine = half * math.tan(beta) / (0.5 * math.pi * SPEED)
    probes = []
    if n_probes:
        face = half / math.cos(beta)                    # face length, keel to chine
        width = face / n_probes
        for side, sign in (("R", 1.0), ("L", -1.0)):
            for j in range(n_probes):
                s = (j + 0.5) * width
                x, y = sign * s * math.cos(beta), s * math.sin(beta)
                if measure == "load":
                    probes.append(BodyPressureProbe(kind="body_pressure", name=f"{side}{j:02d}", body="wedge",
                                                    x_m=x, y_m=y, window_m=width))
                else:        # the water's Shepard pressure half a spacing off the face, where the wall is
                    out = 0.5 * dx
                    probes.append(BodyPressureProbe(kind="body_pressure", name=f"{side}{j:02d}", body="wedge",
                                                    x_m=x + sign * out * math.sin(beta), y_m=y - out * math.cos(beta),
                                                    measure="fluid"))
        probes.append(ImpulseProbe(kind="impulse", name="impulse", target="wedge"))
        case = case.model_copy(update={"probes": list(case.probes) + probes,
                                       "time": case.time.model_copy(update={"end_time_s": t_chine})})
    return LoadedCase(case, loaded.path, loaded.sha256, loaded.overrides), probes, beta, t_chine, width if n_probes else 0.0


def analyse(out: Path, probes, beta: float, t_chine: float, width: float) -> None:
    h = read_probe_csv(out / "probes.csv")
    t = h["time_s"]
    right = [p for p in probes if isinstance(p, BodyPressureProbe) and p.name.startswith("R")]
    left = [p for p in probes if isinstance(p, BodyPressureProbe) and p.name.startswith("L")]
    pr = np.column_stack([h[p.column] for p in right])
    pl = np.column_stack([h[p.column] for p in left])
    # inward normals of the faces (outline counter-clockwise): right face (cos b, sin b) -> (-sin b, cos b)
    n_right = np.array([-math.sin(beta), math.cos(beta)])
    n_left = np.array([math.sin(beta), math.cos(beta)])
    fx = width * (pr.sum(axis=1) * n_right[0] + pl.sum(axis=1) * n_left[0])
    fy = width * (pr.sum(axis=1) * n_right[1] + pl.sum(axis=1) * n_left[1])
    window = (t >= 4e-3) & (t <= 12.5e-3)
    body_fy = h["body_force_y_N_per_m"]
    ratio = fy[window].mean() / body_fy[window].mean()
    print(f"probes integrated over the faces / body force (mean 4-12.5 ms): {ratio:.3f} "
          f"({fy[window].mean():.0f} against {body_fy[window].mean():.0f} N/m)")
    k = 0.5 * math.pi / math.tan(beta)
    cp_gw, z_gw = k * k + 1.0, 0.5 * math.pi * math.sqrt(1.0 - 1.0 / (k * k)) - 1.0
    q = 0.5 * 1000.0 * SPEED ** 2
    heights = np.array([p.y_m for p in right])               # above the keel [m]
    late = (t >= 0.35 * t_chine) & (t <= 0.9 * t_chine) & (t > 0)
    both = 0.5 * (pr + pl)[late] / q                          # the two faces' mean, Cp
    z = heights[None, :] / (SPEED * t[late, None]) - 1.0     # above the still water level, / V t
    cp = both.max(axis=1)
    at = z[np.arange(z.shape[0]), both.argmax(axis=1)]
    print(f"face peak Cp_max, mean over 35-90 % of t_chine = {t_chine * 1e3:.2f} ms of each sample's largest "
          f"window: {cp.mean():.2f} (GW {cp_gw:.2f}: {cp.mean() / cp_gw:.3f} x) at z/(Vt) = {at.mean():.3f} "
          f"(GW {z_gw:.3f}: {(at.mean() - z_gw) / z_gw * 100:+.1f} %)")
    bins = np.linspace(-1.0, 0.8, 37)                       # the self-similar profile Cp(z / V t)
    which = np.digitize(z.ravel(), bins)
    profile = np.array([both.ravel()[which == b].mean() if np.any(which == b) else np.nan
                        for b in range(1, bins.size)])
    centres = 0.5 * (bins[1:] + bins[:-1])
    best = int(np.nanargmax(profile))
    print(f"self-similar mean profile Cp(z/Vt) peaks at {profile[best]:.2f} ({profile[best] / cp_gw:.3f} x GW) "
          f"at z/(Vt) = {centres[best]:.3f}; profile: " + " ".join(f"{c:.2f}:{v:.1f}" for c, v in
                                                                  zip(centres, profile) if np.isfinite(v)))
    ix, iy = h["impulse_impulse_x_N_s_per_m"][-1], h["impulse_impulse_y_N_s_per_m"][-1]
    print(f"horizontal / vertical impulse at t_chine: {abs(ix) / abs(iy) * 100:.3f} %")


def kernel_sums(dx: float) -> None:
    """sum_w V_w W(x - x_w) over the body's dummies, V_w = m_w / rho0 (dx^2)."""
    for deadrise in (10.0, 30.0, 45.0):
        loaded, _, beta, _, _ = wedge_case(dx, deadrise)
        scene = build_scene(loaded.case)
        body = scene.bodies[0]
        s = scene.initial
        h = scene.params.h
        k = body.motion.now
        xw, yw = s.x[body.start:body.stop], s.y[body.start:body.stop]
        vol = s.mass[body.start:body.stop] / scene.params.rho0

        def wall_sum(px, py):
            t = np.clip(1.0 - 0.5 * np.hypot(xw - px, yw - py) / h, 0.0, None)     # Wendland C2
            return float((vol * NORM_2D / h ** 2 * t ** 4 * (5.0 - 4.0 * t)).sum())  # 2q + 1 = 5 - 4t

        keel = wall_sum(k.x, k.y + body.lowest_y_local - 0.5 * dx)
        face = 0.25 * loaded.case.bodies[0].shape.breadth_m / math.cos(beta)
        mx, my = face * math.cos(beta), face * math.sin(beta)
        normal = np.array([math.sin(beta), -math.cos(beta)])            # outward, right face
        mid = wall_sum(k.x + mx + 0.5 * dx * normal[0], k.y + body.lowest_y_local + my + 0.5 * dx * normal[1])
        print(f"{deadrise:4.0f} deg, dx {dx}: wall kernel sum half a spacing below the keel {keel:.3f}, "
              f"off mid-face {mid:.3f}: {keel / mid:.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--probes", type=int, default=30, help="load windows (or fluid points) per face")
    ap.add_argument("--measure", choices=("load", "fluid"), default="load",
                    help="load: windows of the load the body receives; fluid: the water's Shepard pressure")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--analyse-only", action="store_true")
    ap.add_argument("--kernel-sums", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE", help="case override, as in run")
    args = ap.parse_args()
    if args.kernel_sums:
        kernel_sums(args.dx)
        return
    if args.out is None:
        ap.error("--out is required for a run")
    loaded, probes, beta, t_chine, width = wedge_case(args.dx, n_probes=args.probes, measure=args.measure, extra=args.set)
    if not args.analyse_only:
        result = run_case(loaded, args.out, overwrite=True)
        print(f"run: {result.summary['status']}, {result.summary['wall_time_s']:.0f} s")
    analyse(args.out, probes, beta, t_chine, width)


if __name__ == "__main__":
    main()
